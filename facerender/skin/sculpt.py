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

__all__ = ["ROWS", "COLS", "FURROW_ROWS", "CREASE_COLS", "default_ties", "sculpt_default", "grid_to_uv", "surface_uv",
           "mouth_trim", "LIPS_UPPER_OUTER", "LIPS_LOWER_OUTER", "MOUTH_SAMPLES"]

ROWS, COLS = 12, 16
#: Rows whose doubled points make the infraorbital (5) and nasolabial (8) furrows; the
#: knot below each gets multiplicity 2 (C1 between rows r and r + 1).
FURROW_ROWS = (5, 8)
#: Columns of the nose creases (6 and 9, figure 4.11); double knots between 5|6 and 9|10.
CREASE_COLS = (5, 9)

# Surface x of the face's left half (columns 8..15) for each row, mask units. The scale
# is MediaPipe's canonical face at S_IOD mask units per inter-ocular distance (see
# canonical_points): eyes at x = +-0.343, eye corners 0.20 and 0.48, mouth corners 0.27,
# the nose wings 0.175, the face's side (in front of the ear) 0.83. The inner brow points
# (column 8 of rows 2-4) stand 0.11 from the midline, not the canonical 0.06: AU4 draws
# them 0.111 toward it (au4.au, verbatim), and nearer than that the two brows pass through
# each other at the glabella (800 triangles turned over at AU4E).
_X_LEFT = np.array(
    [
        [0.06, 0.17, 0.29, 0.41, 0.53, 0.64, 0.74, 0.82],  # 0 hairline
        [0.06, 0.17, 0.30, 0.43, 0.56, 0.68, 0.79, 0.87],  # 1 forehead
        [0.11, 0.17, 0.31, 0.44, 0.57, 0.70, 0.81, 0.90],  # 2 upper brow
        [0.11, 0.16, 0.30, 0.44, 0.57, 0.69, 0.80, 0.89],  # 3 brow
        [0.11, 0.17, 0.30, 0.43, 0.56, 0.68, 0.80, 0.90],  # 4 eye cover fold
        [0.07, 0.19, 0.19, 0.40, 0.40, 0.63, 0.63, 0.91],  # 5 infraorbital furrow (doubled)
        [0.08, 0.17, 0.29, 0.41, 0.54, 0.68, 0.81, 0.93],  # 6 nose side / cheek
        [0.07, 0.17, 0.28, 0.40, 0.53, 0.67, 0.80, 0.92],  # 7 nostrils / cheek
        [0.06, 0.17, 0.17, 0.35, 0.35, 0.59, 0.59, 0.86],  # 8 nasolabial furrow (doubled)
        [0.045, 0.12, 0.19, 0.27, 0.39, 0.52, 0.66, 0.81],  # 9 upper lip, corner at col 11
        [0.045, 0.12, 0.19, 0.27, 0.38, 0.50, 0.62, 0.75],  # 10 lower lip, corner at col 11
        [0.045, 0.12, 0.19, 0.27, 0.36, 0.46, 0.57, 0.67],  # 11 chin and jaw line
    ]
)
# Surface z of each row (the face's horizontals), mask units: eye centres at -0.086, the
# base of the nose -0.60, the mouth -0.84, the chin boss -1.33 (canonical_points). Rows 1-2
# stand higher than the canonical 0.46 and 0.30 to leave AU2 room: it raises the brow rows
# 3-4 by 0.258 (au2.au, verbatim), and past row 2 the forehead folds into a shelf (570
# triangles turned over at AU2E with row 2 at 0.30, none from 0.38 up).
_Z_ROW = np.array([0.72, 0.54, 0.40, 0.14, 0.02, -0.19, -0.36, -0.50, -0.63, -0.74, -0.91, -1.46])
# Row 11 is the mask's lower border: the chin in the middle, rising along the jaw line.
_Z_JAW = np.array([-1.46, -1.45, -1.43, -1.39, -1.33, -1.26, -1.17, -1.07])

#: The canonical face's scale in the mask: mask units per inter-ocular distance, and the
#: eye centres' height and depth. Least squares over SPEC.md section 2's landmarks (inner
#: brow, outer brow, nose root, mouth corners) against their canonical counterparts
#: (landmarks 285/336, 282/334, 417/351, 291); every landmark lies within 0.05 of its
#: zipper (the mouth corners 0.048 wider and 0.024 higher than AU12's zipper).
S_IOD, Z_EYE, Y_EYE = 0.686, -0.086, 0.038


def canonical_points() -> np.ndarray:
    """(468, 3) float64: MediaPipe's canonical face (data/reference) in mask units and axes.

    Its inter-ocular distance (eye centres: landmarks 33/133 and 263/362) becomes
    :data:`S_IOD`, the eye centres sit at height :data:`Z_EYE` and depth :data:`Y_EYE`.
    """
    from ..lookdev.canonical import read_obj_vertices, inter_ocular, EYE_CORNERS
    from ..paths import data_dir

    V = read_obj_vertices(data_dir() / "reference" / "canonical_face_model.obj")
    eye = V[[i for pair in EYE_CORNERS for i in pair]].mean(axis=0)
    c = (V - eye) / inter_ocular(V)
    return np.stack([S_IOD * c[:, 0], Y_EYE - S_IOD * c[:, 2], Z_EYE + S_IOD * c[:, 1]], axis=1)


def _canonical_depth(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The canonical face's depth y at (x, z), linear over its frontal triangulation;
    outside it (above the forehead, beyond the cheeks) the nearest edge's depth, turning
    back as the cranium does (0.8 per unit squared of distance)."""
    from scipy.interpolate import LinearNDInterpolator
    from scipy.spatial import cKDTree

    V = canonical_points()
    xz = V[:, [0, 2]]
    q = np.stack([x, z], axis=-1)
    y = LinearNDInterpolator(xz, V[:, 1])(q)
    out = ~np.isfinite(y)
    if out.any():
        d, k = cKDTree(xz).query(q[out])
        y[out] = V[k, 1] + 0.8 * d**2
    return y


def _targets() -> np.ndarray:
    """(12, 16, 3) surface targets, one per control point role: x and z from the tables,
    depth from the canonical face."""
    T = np.zeros((ROWS, COLS, 3))
    for c in range(COLS):
        k = c if c >= COLS // 2 else COLS - 1 - c
        T[:, c, 0] = _X_LEFT[:, k - COLS // 2] * (1 if c >= COLS // 2 else -1)
        T[:, c, 2] = _Z_ROW
        T[-1, c, 2] = _Z_JAW[k - COLS // 2]
    T[..., 1] = _canonical_depth(T[..., 0], T[..., 2])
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


#: The vermilion border, the outline of the mouth's opening in the mask (the lips are their
#: own patches, tied to its rim: facerender/face/parts/lips.py): canonical landmarks from
#: the left corner to the midline, MediaPipe's lipsUpperOuter / lipsLowerOuter contours.
LIPS_UPPER_OUTER = (291, 409, 270, 269, 267, 0)
LIPS_LOWER_OUTER = (291, 375, 321, 405, 314, 17)
#: Points of the mouth's trimming curve (half round the lower edge, half the upper); the
#: curve interpolates the outline at its knots, the corners at t = 0 (left) and t = 1/2.
MOUTH_SAMPLES = 32


def surface_uv(patch: SplinePatch, xz: np.ndarray, guess: np.ndarray, steps: int = 30) -> np.ndarray:
    """(M, 2) (u, v) where the rest surface passes the points ``xz`` (M, 2) (x and z, mask
    units), by Newton's method on (S_x, S_z) from ``guess`` (M, 2) (u, v)."""
    from .tessellate import surface_basis

    uv = np.array(guess, dtype=np.float64)
    flat = patch.control_points.reshape(-1, 3)[:, [0, 2]]
    for _ in range(steps):
        B, Bu, Bv = surface_basis(patch, np.clip(uv, 0.0, 1.0))
        r = B @ flat - xz
        J = np.stack([Bu @ flat, Bv @ flat], axis=2)  # (M, 2 [x, z], 2 [u, v])
        uv = uv - np.linalg.solve(J, r[..., None])[..., 0]
    return np.clip(uv, 0.0, 1.0)


def mouth_trim(patch: SplinePatch) -> TrimCurve:
    """The mouth's trimming curve: the vermilion border (the canonical face's outer lip
    contour, :data:`LIPS_UPPER_OUTER` and :data:`LIPS_LOWER_OUTER`) on ``patch``'s rest
    surface. Its control polygon is solved so the periodic cubic passes through the outline
    at ``t = k / MOUTH_SAMPLES``: t = 0 is the left corner, t in (0, 1/2) the lower edge
    (left to right), t = 1/2 the right corner, t in (1/2, 1) the upper edge (back to the left)."""
    V = canonical_points()
    n = MOUTH_SAMPLES // 2

    def edge(landmarks):
        p = V[list(landmarks)][:, [0, 2]]  # (x, z) from the corner to the midline
        x = p[0, 0] * np.cos(np.linspace(0.0, np.pi / 2, n // 2 + 1))  # corner .. midline, denser at the corner
        z = np.interp(x, p[::-1, 0], p[::-1, 1])
        half = np.stack([x, z], axis=1)
        mirrored = half[-2::-1] * [-1.0, 1.0]
        return np.concatenate([half, mirrored])  # left corner .. right corner, n + 1 points

    lower, upper = edge(LIPS_LOWER_OUTER), edge(LIPS_UPPER_OUTER)
    xz = np.concatenate([lower[:-1], upper[::-1][:-1]])  # round: lower left->right, upper right->left
    # a first guess from the grid's own layout: the column by x along row 9.5, the row by z
    cols = np.interp(xz[:, 0], np.concatenate([-_X_LEFT[9][::-1], _X_LEFT[9]]),
                     np.arange(COLS))
    rows = np.interp(-xz[:, 1], -_Z_ROW, np.arange(ROWS))
    uv = surface_uv(patch, xz, grid_to_uv(rows, cols, patch.u_knots, patch.v_knots))
    # interpolation: (P[k-1] + 4 P[k] + P[k+1]) / 6 = uv[k], a circulant system
    K = len(uv)
    A = (np.eye(K) * 4 + np.roll(np.eye(K), 1, axis=1) + np.roll(np.eye(K), -1, axis=1)) / 6.0
    return TrimCurve("mouth", np.linalg.solve(A, uv))


def _almond(center_rc, half_w, half_h, n=12, droop=0.0, pinch=0.6, half_up=None):
    """Control polygon (row, col) of an almond-shaped opening: ``half_h`` rows below its
    centre line and ``half_up`` (default ``half_h``) above it."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    col = center_rc[1] + half_w * np.cos(a)
    s = np.sin(a)
    h = np.where(s < 0, half_h if half_up is None else half_up, half_h)
    row = center_rc[0] + h * s * (1 - pinch * np.cos(a) ** 4)
    row = row + droop * np.cos(a)
    return np.stack([row, col], axis=1)


def _holes(u_knots, v_knots) -> tuple:
    shapes = {
        # the eyes' orbital openings between rows 4 and 5, over columns 9..12 (and 3..6):
        # from the upper lid crease under the eye cover fold (0.8 rows up) to the lower
        # lid's junction with the cheek (0.6 rows down); the inner corner (toward the
        # nose) a little lower than the outer. The lids fill them (face/parts/lids.py):
        # the eye's aperture is the lids', not the skin's.
        "eye_l": _almond((4.5, 10.6), 1.1, 0.6, n=16, droop=-0.05, pinch=0.7, half_up=0.8),
        "eye_r": _almond((4.5, 4.4), 1.1, 0.6, n=16, droop=0.05, pinch=0.7, half_up=0.8),
        # the nostrils on the nose's underside, longer than wide (the alar rims hang on
        # them: face/parts/nose.py); the mouth's opening is the vermilion border (mouth_trim)
        "nostril_l": _almond((7.62, 8.50), 0.34, 0.27, n=8, pinch=0.2, droop=0.06),
        "nostril_r": _almond((7.62, 6.50), 0.34, 0.27, n=8, pinch=0.2, droop=-0.06),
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

    patch = replace(patch, holes=(*patch.holes, mouth_trim(patch)))
    return replace(patch, eyes=seat_eyes(patch))


if __name__ == "__main__":  # pragma: no cover
    from ..files.spl import write_spl
    from ..paths import default_mask

    write_spl(sculpt_default(), default_mask())
    print(f"wrote {default_mask()}")
