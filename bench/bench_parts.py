"""Pose -> every part's geometry, per part, at the default density.

For a handful of expressions (lids, gaze, brows, lips, jaw), the median time of each
part's ``shape(frame)`` (the parts in the face's order, each seeing the ones before it:
the lids read the skin and the globes, the lips the teeth; their collision constraints
run inside), and of the whole ``Face.shape``, with the mouth's parts' and the hair
strands' (brows, lashes) share of it. Then the two collision constraints' least
clearances over the sweeps the tests make, at this density:

- the lids from the globes (every lid and gaze AU alone and in pairs at A-E): the exact
  distance from each globe's centre to every lid triangle;
- the lips from the teeth (every lip and jaw AU alone and in pairs at A-E): the analytic
  distance from every lip vertex, edge midpoint and triangle centroid to the nearest crown.

Target for the whole face: 10 ms a pose.
"""

import itertools
import time

import numpy as np

from .timing import median_ms

EXPRESSIONS = ("neutral", "1+2+5", "43", "61+63", "4+42", "L46", "12", "18", "25+26", "27", "23+24", "28")
#: The mouth's Action Units the lips' sweep takes (those the rig has).
MOUTH_AUS = ("18", "22", "23", "24", "25", "26", "27", "28")
#: The mouth's parts (their share of a frame).
MOUTH_PARTS = ("teeth_upper", "teeth_lower", "gums_upper", "gums_lower", "tongue", "lips", "cavity_mouth")
#: The hair strands' parts (brows and lashes).
STRAND_PARTS = ("brow_l", "brow_r", "lashes_upper_l", "lashes_lower_l", "lashes_upper_r", "lashes_lower_r")


def _clearance(face, rig, levels) -> tuple[float, str, int]:
    """The least distance from any lid (caruncle, tear line) triangle to its globe, over the sweep."""
    from facerender.face.geometry import point_triangle_distance
    from facerender.face.parts.eyerig import GAZE_ACTIONS, LID_ACTIONS

    names = [n[2:] for n in rig.au_names() if n in LID_ACTIONS or n in GAZE_ACTIONS]
    pairs = [(k, k) for k in levels] + [(levels[0], levels[-1]), (levels[-1], levels[0])]
    poses = [f"{n}{k}" for n in names for k in levels]
    poses += [f"{a}{ka}+{b}{kb}" for a, b in itertools.combinations(names, 2) for ka, kb in pairs]
    worst, where = np.inf, None
    for expr in poses:
        shape = face.shape(expr)
        for g in rig.mask.eyes:
            for part in ("lid", "caruncle", "tearline"):
                m = shape[f"{part}_{g.name[-1]}"]
                c = float(point_triangle_distance(g.center, m.positions, m.faces).min()) - g.radius
                if c < worst:
                    worst, where = c, f"{expr} ({part})"
    return worst, where, len(poses)


def _mouth_clearance(face, rig, levels) -> tuple[float, str, int]:
    """The least distance from the lips (vertices, edge midpoints, centroids) to a crown."""
    from facerender.face.parts import Frame
    from facerender.face.parts.jaw import jaw_motion

    names = [n for n in MOUTH_AUS if f"AU{n}" in rig.au_names()]
    poses = [f"{n}{k}" for k in levels for n in names]
    poses += [f"{a}{k}+{b}{k}" for k in levels for a, b in itertools.combinations(names, 2)]
    lips = face.part("lips")
    dent = lips.dentition
    worst, where = np.inf, None
    for expr in poses:
        pose = face.pose(expr)
        frame = Frame(pose, rig.control_points(pose), {}, rig.joints(pose))
        jaw = jaw_motion(frame, rig.mask.control_points)
        m = lips.shape(frame)
        p, f = np.asarray(m.positions, np.float64), m.faces
        a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
        pts = np.concatenate([p, (a + b) / 2, (b + c) / 2, (c + a) / 2, (a + b + c) / 3])
        d = min(dent.distance(pts, "upper")[0].min(), dent.distance(pts, "lower", jaw)[0].min())
        if d < worst:
            worst, where = d, expr
    return worst, where, len(poses)


def main(repeat: int = 100):
    from facerender.face import Face
    from facerender.face.parts import Frame
    from facerender.files.rig import load_rig

    rig = load_rig()
    t = time.perf_counter()
    face = Face(rig)
    face.shape(None)
    print(f"default face: {len(face.parts)} parts, skin {face.skin.n_vertices} vertices "
          f"(built in {time.perf_counter() - t:.2f} s)")
    names = [p.name for p in face.parts]
    exprs = [e for e in EXPRESSIONS if all(f"AU{n.lstrip('LR')}" in rig.au_names()
                                           for n in e.replace("neutral", "").split("+") if n)]
    print(f"{'expression':<10} " + " ".join(f"{n[:11]:>11}" for n in names) + f" {'Face.shape':>11}   "
          f"(median ms of {repeat})")
    wholes, rows = [], []
    for expr in exprs:
        pose = face.pose(expr)
        frame = Frame(dict(pose), rig.control_points(pose), {}, rig.joints(pose))
        row = []
        for part in face.parts:
            row.append(median_ms(lambda: part.shape(frame), repeat))
            frame.shapes[part.name] = part.shape(frame)
        whole = median_ms(lambda: face.shape(pose), repeat)
        wholes.append(whole)
        rows.append(row)
        print(f"{expr:<10} " + " ".join(f"{v:11.3f}" for v in row) + f" {whole:11.3f}")
    def share(group):
        cols = [i for i, n in enumerate(names) if n in group]
        return float(np.median([sum(r[i] for i in cols) for r in rows]))

    strands = sum(len(face.shape(None)[n].points) for n in STRAND_PARTS if n in names)
    print(f"pose -> every part (Face.shape): {np.median(wholes):.2f} ms/pose (median over expressions)  "
          f"[target <= 10 ms]; the mouth's parts {share(MOUTH_PARTS):.2f} ms of it, the brows' and lashes' "
          f"{strands} strands {share(STRAND_PARTS):.2f} ms")
    t = time.perf_counter()
    worst, where, n = _clearance(face, rig, "ABCDE")
    print(f"lids' (caruncles', tear lines') least clearance from the globes over {n} poses (lid and gaze AUs alone and in pairs at A-E): "
          f"{worst:.5f} mask units at {where} ({time.perf_counter() - t:.0f} s)")
    t = time.perf_counter()
    worst, where, n = _mouth_clearance(face, rig, "ABCDE")
    print(f"lips' least clearance from the teeth over {n} poses (lip and jaw AUs alone and in pairs at A-E): "
          f"{worst:.5f} mask units at {where} ({time.perf_counter() - t:.0f} s)")


if __name__ == "__main__":
    main()
