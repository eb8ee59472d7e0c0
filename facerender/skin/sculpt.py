"""The default mask, sculpted from a table of control-point roles.

The thesis molded its masks by hand in spline-molder; we sculpt ours in code so that
every number has a reason and the mask can be rebuilt (``python -m facerender.skin.sculpt``
writes ``data/masks/default.spl``). The layout follows SPEC.md section 2 and table 4.15:

- rows 0-1 forehead, 2-4 brows and eye cover fold, the eye openings between rows 4 and 5,
  row 5 the infraorbital furrow, rows 5-8 beside the nose, row 8 the nasolabial furrow,
  rows 9-10 the lips and lip corners (the mouth between them), rows 10-11 the chin;
- columns 8-15 the face's left (+x), column c mirrors 15 - c;
- landmarks where the appendix zipper vectors put them: inner brow (+-0.15, -0.10, 0.10),
  outer brow (+-0.40, -0.12, 0.18), root of the nose (+-0.07, -0.10, -0.05), mouth corners
  (+-0.22, -0.11, -0.87).

For each control point the table gives where the *surface* should pass (x and z per row
and column, depth from a head profile plus features). The control points are then solved so
the surface interpolates those targets at the Greville points (a B-spline lies inside its
control polygon; placing the points on the targets would shrink every feature), and the
furrows' doubled points are tied together.
"""

from __future__ import annotations

import numpy as np

from .bspline import basis_matrix, greville, knot_vector
from .orifices import seat_eyes
from .patch import SplinePatch, TrimCurve, enforce_ties

__all__ = ["ROWS", "COLS", "FURROW_ROWS", "CREASE_COLS", "default_ties", "sculpt_default", "grid_to_uv"]

ROWS, COLS = 12, 16
#: Rows whose doubled points make the infraorbital (5) and nasolabial (8) furrows; the
#: knot below each gets multiplicity 2 (C1 between rows r and r + 1).
FURROW_ROWS = (5, 8)
#: Columns of the nose creases (6 and 9, figure 4.11); double knots between 5|6 and 9|10.
CREASE_COLS = (5, 9)

# Surface x of the face's left half (columns 8..15) for each row, mask units. The inner
# brow points (column 8 of rows 2-4) stand 0.11 from the midline: AU4 draws them 0.111
# toward it (au4.au, verbatim), and nearer than that the two brows pass through each
# other at the glabella.
_X_LEFT = np.array(
    [
        [0.05, 0.15, 0.27, 0.38, 0.49, 0.58, 0.65, 0.70],  # 0 hairline
        [0.05, 0.15, 0.27, 0.39, 0.51, 0.61, 0.68, 0.74],  # 1 forehead
        [0.11, 0.16, 0.28, 0.40, 0.52, 0.62, 0.70, 0.76],  # 2 upper brow
        [0.11, 0.16, 0.28, 0.41, 0.52, 0.62, 0.70, 0.76],  # 3 brow
        [0.11, 0.16, 0.28, 0.41, 0.52, 0.62, 0.70, 0.76],  # 4 eye cover fold
        [0.07, 0.17, 0.17, 0.36, 0.36, 0.55, 0.55, 0.75],  # 5 infraorbital furrow (doubled)
        [0.08, 0.16, 0.27, 0.38, 0.49, 0.59, 0.67, 0.74],  # 6 nose side / cheek
        [0.07, 0.15, 0.26, 0.37, 0.48, 0.58, 0.66, 0.72],  # 7 nostrils / cheek
        [0.06, 0.15, 0.15, 0.32, 0.32, 0.52, 0.52, 0.70],  # 8 nasolabial furrow (doubled)
        [0.04, 0.10, 0.16, 0.22, 0.34, 0.46, 0.57, 0.66],  # 9 upper lip, corner at col 11
        [0.04, 0.10, 0.16, 0.22, 0.33, 0.44, 0.54, 0.62],  # 10 lower lip, corner at col 11
        [0.04, 0.10, 0.16, 0.22, 0.30, 0.38, 0.45, 0.52],  # 11 chin
    ]
)
# Surface z of each row (the face's horizontals), mask units. Rows 1-2 leave AU2 room:
# it raises the brow rows 3-4 by 0.258 (au2.au, verbatim), and with row 2 lower than 0.40
# the brow passes it and the forehead folds into a shelf.
_Z_ROW = np.array([0.78, 0.58, 0.40, 0.16, 0.04, -0.19, -0.36, -0.52, -0.66, -0.80, -0.94, -1.20])
# Depth (at x = 0) of each row without the nose: forehead, brow ridge, cheeks, lips, chin.
_Y_PROFILE = np.array([0.05, -0.07, -0.11, -0.12, -0.09, -0.08, -0.09, -0.10, -0.12, -0.15, -0.14, -0.10])
# How far back the face turns toward its sides, per row (y gained at |x| = 0.76); the front
# is flat to |x| = _X_FLAT (the appendix puts brow and forehead at y ~ -0.12 out to x = 0.4).
_X_FLAT = 0.30
_Y_SIDE = np.array([0.40, 0.42, 0.44, 0.45, 0.46, 0.44, 0.42, 0.42, 0.44, 0.48, 0.52, 0.56])


def _feature_depth(r: int, c: int, x: float) -> float:
    """Depth offsets of the features on top of the head's curve (negative = forward)."""
    left = c >= COLS // 2
    k = c if left else COLS - 1 - c  # the mirrored left-side column, 8..15
    d = 0.0
    # Nose: the columns beside the midline come forward from the root down to the tip;
    # the next columns out make its sides and the nostril wings.
    nose = {8: {4: -0.02, 5: -0.10, 6: -0.19, 7: -0.25, 8: -0.07}, 9: {5: -0.02, 6: -0.05, 7: -0.08, 8: -0.02}}
    d += nose.get(k, {}).get(r, 0.0)
    # Eye sockets: the openings sit back from the brow and the cheek.
    if r in (4, 5) and k in (9, 10, 11, 12):
        d += {9: 0.05, 10: 0.08, 11: 0.08, 12: 0.05}[k] * (0.8 if r == 4 else 1.0)
    # Cheekbones.
    if r in (6, 7) and k in (11, 12, 13):
        d += -0.05
    # Lips come forward of the cheeks; the mouth corners tuck in.
    if r in (9, 10) and k in (8, 9, 10):
        d += -0.02
    if r in (9, 10) and k == 11:
        d += 0.02
    # Chin boss.
    if r == 11 and k in (8, 9):
        d += -0.03
    return d


def _targets() -> np.ndarray:
    """(12, 16, 3) surface targets, one per control point role."""
    T = np.zeros((ROWS, COLS, 3))
    for r in range(ROWS):
        for c in range(COLS):
            k = c if c >= COLS // 2 else COLS - 1 - c
            x = _X_LEFT[r, k - COLS // 2] * (1 if c >= COLS // 2 else -1)
            s = (max(abs(x) - _X_FLAT, 0.0) / (0.76 - _X_FLAT)) ** 2
            y = _Y_PROFILE[r] + _Y_SIDE[r] * s + _feature_depth(r, c, x)
            T[r, c] = (x, y, _Z_ROW[r])
    return T


def default_ties() -> tuple:
    """The doubled points: in rows 5 and 8 columns 10, 12, 14 follow 9, 11, 13 (mirrored
    5, 3, 1 follow 6, 4, 2), the thesis' 10 originals + 6 doublings; and the nose creases,
    (7, 9) follows (6, 9) and (7, 6) follows (6, 6)."""
    ties = []
    for r in FURROW_ROWS:
        for c in (9, 11, 13):
            ties.append(((r, c + 1), (r, c)))
            ties.append(((r, COLS - 2 - c), (r, COLS - 1 - c)))
    ties += [((7, 9), (6, 9)), ((7, 6), (6, 6))]
    return tuple(ties)


def grid_to_uv(rows, cols, u_knots, v_knots) -> np.ndarray:
    """Fractional (row, col) grid positions -> (u, v) by the Greville abscissae."""
    gu, gv = greville(u_knots), greville(v_knots)
    u = np.interp(cols, np.arange(len(gu)), gu)
    v = np.interp(rows, np.arange(len(gv)), gv)
    return np.stack([u, v], axis=-1)


def _almond(center_rc, half_w, half_h, n=12, droop=0.0, pinch=0.6):
    """Control polygon (row, col) of an almond-shaped opening."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    col = center_rc[1] + half_w * np.cos(a)
    row = center_rc[0] + half_h * np.sin(a) * (1 - pinch * np.cos(a) ** 4)
    row = row + droop * np.cos(a)
    return np.stack([row, col], axis=1)


def _holes(u_knots, v_knots) -> tuple:
    shapes = {
        # the eyes between rows 4 and 5, over columns 9..12 (and 3..6); the inner corner
        # (toward the nose) a little lower than the outer
        "eye_l": _almond((4.5, 10.6), 1.1, 0.3, droop=-0.05, pinch=0.7),
        "eye_r": _almond((4.5, 4.4), 1.1, 0.3, droop=0.05, pinch=0.7),
        "nostril_l": _almond((7.55, 8.45), 0.30, 0.22, n=8, pinch=0.2),
        "nostril_r": _almond((7.55, 6.55), 0.30, 0.22, n=8, pinch=0.2),
        # the mouth between rows 9 and 10, its corners next to columns 4 and 11
        "mouth": _almond((9.5, 7.5), 3.45, 0.26, n=16, pinch=0.7),
    }
    holes = []
    for name, rc in shapes.items():
        holes.append(TrimCurve(name, grid_to_uv(rc[:, 0], rc[:, 1], u_knots, v_knots)))
    return tuple(holes)


def sculpt_default() -> SplinePatch:
    """The default mask: a 12 x 16 grid sculpted into a face, mirror-symmetric about x = 0."""
    u_knots = knot_vector(COLS, doubled=CREASE_COLS)
    v_knots = knot_vector(ROWS, doubled=FURROW_ROWS)
    T = _targets()
    # x and z are the roles' layout itself, so the grid keeps its order (section 4.4,
    # step III: adjacencies fixed in the xz-plane). Depth is solved so the surface
    # interpolates the target depths at the Greville points, Bv Y Bu^T = T_y: a B-spline
    # lies inside its control polygon, and placing the points on the targets would flatten
    # the nose and the brow. (Solving x and z too would fold the grid at the furrows.)
    Bu = basis_matrix(u_knots, greville(u_knots))
    Bv = basis_matrix(v_knots, greville(v_knots))
    P = T.copy()
    # One damped step toward interpolation (P = T + (T - B T)), not the exact solve: the
    # exact inverse rings around the nose and leaves vertical ripples down the cheeks.
    P[..., 1] = 2 * T[..., 1] - Bv @ T[..., 1] @ Bu.T
    ties = default_ties()
    # Doubled points: each pair meets at its mean.
    for (r, c), (r2, c2) in ties:
        P[r2, c2] = P[r, c] = 0.5 * (P[r, c] + P[r2, c2])
    # Exact mirror symmetry (x odd, y and z even about column 7.5).
    M = P[:, ::-1].copy()
    M[..., 0] *= -1
    P = enforce_ties(0.5 * (P + M), ties)
    patch = SplinePatch("default", P, u_knots, v_knots, ties, _holes(u_knots, v_knots))
    from dataclasses import replace

    return replace(patch, eyes=seat_eyes(patch))


if __name__ == "__main__":  # pragma: no cover
    from ..files.spl import write_spl
    from ..paths import default_mask

    write_spl(sculpt_default(), default_mask())
    print(f"wrote {default_mask()}")
