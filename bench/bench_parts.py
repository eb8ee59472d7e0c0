"""Pose -> every part's geometry, per part, at the default density.

For a handful of expressions (lids, gaze, brows, lips, jaw), the median time of each
part's ``shape(frame)`` (the parts in the face's order, each seeing the ones before it:
the lids read the skin and the globes, the lips the teeth; their collision constraints
run inside), and of the whole ``Face.shape``, with the mouth's parts' and the hair
strands' (brows, lashes) share of it. Then the two collision constraints' least
clearances over the sweeps the tests make, at this density:

- the lids (caruncles, tear lines) from the globes (every lid and gaze AU alone and in
  pairs at A-E): the exact distance from each globe's centre to every triangle;
- the lips from the teeth (every lip and jaw AU alone and in pairs at A-E): the exact
  distance of every lip triangle from every crown (a certified lower bound).

Both are :mod:`facerender.face.clearance`, the measure and the sweeps the tests use.

Target for the whole face: 10 ms a pose.
"""

import time

import numpy as np

from .timing import median_ms

EXPRESSIONS = ("neutral", "1+2+5", "43", "61+63", "4+42", "L46", "12", "18", "25+26", "27", "23+24", "28")
#: The mouth's parts (their share of a frame).
MOUTH_PARTS = ("teeth_upper", "teeth_lower", "gums_upper", "gums_lower", "tongue", "lips", "cavity_mouth")
#: The hair strands' parts (brows and lashes).
STRAND_PARTS = ("brow_l", "brow_r", "lashes_upper_l", "lashes_lower_l", "lashes_upper_r", "lashes_lower_r")


def _clearances(face, rig):
    """The least clearances over the tests' sweeps (tests/test_face_collisions.py), on the
    whole face: ``[(what, Clearance, pose, poses, seconds)]``."""
    from facerender.face.clearance import lid_clearances, lid_sweep_aus, lip_clearances, mouth_sweep_aus, sweep, sweep_clearance

    out = []
    for what, aus, measure in (("lids", lid_sweep_aus(rig), lid_clearances),
                               ("lips", mouth_sweep_aus(rig), lambda s: lip_clearances(face, s))):
        poses = sweep(aus)
        t = time.perf_counter()
        worst, where, _ = sweep_clearance(face, poses, measure)
        out.append((what, worst, where, len(poses), time.perf_counter() - t))
    return out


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
    for what, worst, where, n, seconds in _clearances(face, rig):
        print(f"{what}' least clearance over {n} poses ({'lid and gaze' if what == 'lids' else 'lip and jaw'} AUs "
              f"alone and in pairs at A-E): {worst} mask units at {where} ({seconds:.0f} s)")


if __name__ == "__main__":
    main()
