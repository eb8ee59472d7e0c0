"""Pose -> every part's geometry, per part, at the default density.

For a handful of expressions (lids, gaze, brows), the median time of each part's
``shape(frame)`` (the parts in the face's order, each seeing the ones before it: the lids
read the skin and the globes, and their collision constraint runs inside), and of the
whole ``Face.shape``. Then the lids' least clearance from the globes over the sweep the
tests make (every lid and gaze AU alone and in pairs at A-E), at this density: the
exact distance from each globe's centre to every lid triangle. Target for the whole
face: 10 ms a pose.
"""

import itertools
import time

import numpy as np

from .timing import median_ms

EXPRESSIONS = ("neutral", "1+2+5", "43", "61+63", "4+42", "L46")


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
    print(f"{'expression':<10} " + " ".join(f"{n[:11]:>11}" for n in names) + f" {'Face.shape':>11}   (median ms of {repeat})")
    wholes = []
    for expr in EXPRESSIONS:
        pose = face.pose(expr)
        frame = Frame(dict(pose), rig.control_points(pose), {})
        row = []
        for part in face.parts:
            row.append(median_ms(lambda: part.shape(frame), repeat))
            frame.shapes[part.name] = part.shape(frame)
        whole = median_ms(lambda: face.shape(pose), repeat)
        wholes.append(whole)
        print(f"{expr:<10} " + " ".join(f"{v:11.3f}" for v in row) + f" {whole:11.3f}")
    print(f"pose -> every part (Face.shape): {np.median(wholes):.2f} ms/pose (median over expressions)  "
          "[target <= 10 ms]")
    t = time.perf_counter()
    worst, where, n = _clearance(face, rig, "ABCDE")
    print(f"lids' (caruncles', tear lines') least clearance from the globes over {n} poses (lid and gaze AUs alone and in pairs at A-E): "
          f"{worst:.5f} mask units at {where} ({time.perf_counter() - t:.0f} s)")


if __name__ == "__main__":
    main()
