"""Which lattice points an adaptive tessellation keeps: many where the face curves, few where
it is flat, all along the trims and the border.

:func:`~facerender.skin.tessellate.tessellate` lays a uniform lattice of ``nu x nv``
parameter points. With a screen scale (pixels per mask unit, from the camera) it keeps
only a hierarchical subset of it: the lattice points on a coarse grid of ``2^K`` steps
always, and a point of a finer level ``k`` (its indices divisible by ``2^k``, not both by
``2^(k+1)``) where the coarser grid would be too coarse within ``2^(k+1)`` steps of it
(Hoppe-style hierarchical refinement of a regular grid, with the local spacing below).

The spacing a point needs, in lattice steps, is the smallest of

- the **chord** criterion: linear interpolation over a triangle of circumradius R
  deviates from a surface of curvature at most kappa by at most ``kappa R^2 / 2``; for the
  lattice's right triangles of legs ``l``, R = l / sqrt(2), so ``kappa l^2 / 4``, which in
  pixels (``* pixels_per_unit``) must stay under ``tolerance_px``. kappa is the larger
  principal curvature, from the first and second fundamental forms of the rest surface
  (do Carmo 1976, section 3-3), so the bound holds in every direction, silhouettes
  included;
- the **normal** criterion: the normal turns by at most ``max_angle`` along an edge, so
  interpolated normals (the shading) stay close to the surface's;
- **grading**: near a trimming curve or the patch border the spacing grows at most by
  ``GRADE`` steps a step away from it, down to one step on it: the trim and border
  vertices are the uniform tessellation's, so holes and outline are unchanged, and the
  triangles that meet them stay well shaped. Creases (doubled knots, thesis section 4.2)
  need no band of their own: the curvature on either side of one sets the spacing there.

Every kept point is a lattice point, so the separable per-frame evaluation of
:class:`~facerender.skin.tessellate.SkinMesh` stays as it is. The constrained Delaunay
triangulation of the kept points (one mesh) has no T-junctions, so no cracks.

Notes
-----
=================  ==========================  ======================================
quantity           unit                        meaning
=================  ==========================  ======================================
pixels_per_unit    pixels / mask unit          screen size of the face (camera, film)
tolerance_px       pixels                      largest chord deviation on screen
max_angle          radians                     largest normal turn along an edge
=================  ==========================  ======================================
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import minimum_filter
from scipy.spatial import cKDTree

from .bspline import basis_matrix
from .patch import SplinePatch

__all__ = ["LEVELS", "GRADE", "TOLERANCE_PX", "MAX_ANGLE", "LATTICE_PPU", "principal_curvature",
           "required_spacing", "adaptive_keep", "pixels_per_unit", "lattice_density"]

#: The coarsest grid keeps every 2^LEVELS-th lattice point in u and v.
LEVELS = 4
#: Spacing growth away from trims and the border (lattice steps per step).
GRADE = 1.0
#: Default chord deviation on screen, pixels.
TOLERANCE_PX = 0.5
#: Default largest normal turn along an edge, radians (about 17 degrees).
MAX_ANGLE = 0.3


#: The screen scale up to which the default lattice is fine enough: one lattice step is
#: about 4 pixels there, and the sharpest curvature of the default mask (90 / unit) needs
#: about one step at 0.5 px. Above it the lattice grows with the square of the scale.
LATTICE_PPU = 500.0


def lattice_density(density: int | None, pixels_per_unit: float) -> int:
    """The lattice an adaptive tessellation thins: ``density`` (default the skin's), grown
    as (pixels_per_unit / LATTICE_PPU)^2 above LATTICE_PPU, so film resolutions get finer
    triangles where they need them.

    >>> lattice_density(None, 200.0), lattice_density(None, 1000.0)
    (45000, 180000)
    """
    from .tessellate import DEFAULT_DENSITY

    base = DEFAULT_DENSITY if density is None else int(density)
    return int(round(base * max(1.0, (float(pixels_per_unit) / LATTICE_PPU) ** 2)))


def pixels_per_unit(height_px: int, fov_deg: float, distance: float) -> float:
    """Pixels per mask unit at ``distance`` from a pinhole of vertical ``fov_deg``.

    >>> round(pixels_per_unit(512, 28.0, 5.0), 1)
    205.4
    """
    return float(height_px / 2 / np.tan(np.radians(fov_deg) / 2) / distance)


def principal_curvature(patch: SplinePatch, lu: np.ndarray, lv: np.ndarray):
    """The larger |principal curvature| (1 / mask unit) and the step lengths on the lattice.

    Returns
    -------
    kappa : (nu, nv) float64
    step_u, step_v : (nu, nv) float64
        World length of one lattice step along u and along v (mask units).
    """
    P = np.asarray(patch.control_points, float)
    R, C, _ = P.shape
    Bu = [basis_matrix(patch.u_knots, lu, d) for d in (0, 1, 2)]
    Bv = [basis_matrix(patch.v_knots, lv, d) for d in (0, 1, 2)]
    rows = [(b @ P.reshape(R, C * 3)).reshape(len(lv), C, 3) for b in Bv]  # (nv, C, 3) each

    def surf(du, dv):  # (nu, nv, 3): the (du, dv) partial derivative on the lattice (two BLAS products)
        return np.tensordot(Bu[du], rows[dv], axes=([1], [1]))

    Su, Sv = surf(1, 0), surf(0, 1)
    n = np.cross(Sv, Su)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    E, F, G = (np.einsum("ijx,ijx->ij", a, b) for a, b in ((Su, Su), (Su, Sv), (Sv, Sv)))
    L, M, N = (np.einsum("ijx,ijx->ij", surf(*d), n) for d in ((2, 0), (1, 1), (0, 2)))
    det = E * G - F * F
    H = (E * N - 2 * F * M + G * L) / (2 * det)  # mean curvature
    K = (L * N - M * M) / det  # Gaussian curvature
    kappa = np.abs(H) + np.sqrt(np.maximum(H * H - K, 0.0))
    return kappa, np.sqrt(E) / (len(lu) - 1), np.sqrt(G) / (len(lv) - 1)


def required_spacing(patch: SplinePatch, lu, lv, pixels_per_unit: float, tolerance_px: float | None = None,
                     max_angle: float | None = None, trim_points=None) -> np.ndarray:
    """(nu, nv) float64: the spacing each lattice point needs, in lattice steps (>= 1).

    ``tolerance_px``, ``max_angle``: None takes :data:`TOLERANCE_PX`, :data:`MAX_ANGLE`.
    ``trim_points``: (M, 2) trim-curve samples in lattice-step coordinates (grading).
    """
    tolerance_px = TOLERANCE_PX if tolerance_px is None else float(tolerance_px)
    max_angle = MAX_ANGLE if max_angle is None else float(max_angle)
    kappa, su, sv = principal_curvature(patch, lu, lv)
    step = np.maximum(su, sv)
    with np.errstate(divide="ignore"):
        chord = np.sqrt(4.0 * tolerance_px / (pixels_per_unit * kappa)) / step
        angle = max_angle / (kappa * step)
    h = np.minimum(chord, angle)
    nu, nv = len(lu), len(lv)
    I, J = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    near = np.minimum.reduce([I, nu - 1 - I, J, nv - 1 - J]).astype(float)  # to the border
    if trim_points is not None and len(trim_points):
        d, _ = cKDTree(trim_points).query(np.stack([I.ravel(), J.ravel()], 1))
        near = np.minimum(near, d.reshape(nu, nv))
    h = np.minimum(h, 1.0 + GRADE * near)
    return np.clip(h, 1.0, float(2 ** LEVELS))


def adaptive_keep(spacing: np.ndarray) -> np.ndarray:
    """(nu, nv) bool: the hierarchical subset of the lattice that meets ``spacing``.

    A point of level k is kept where the least required spacing within 2^k steps is
    below 2^(k+1) (the grid of the next coarser level would be too coarse there); the
    coarsest level and the border are always kept.
    """
    nu, nv = spacing.shape

    def level(n):  # the 2-adic valuation of each index, capped at LEVELS (0 counts as LEVELS)
        i = np.arange(n)
        lv = np.zeros(n, int)
        for k in range(1, LEVELS + 1):
            lv[i % (2 ** k) == 0] = k
        return lv

    lev = np.minimum(level(nu)[:, None], level(nv)[None, :])
    keep = lev >= LEVELS
    for k in range(LEVELS):
        w = 2 ** (k + 1)
        local = minimum_filter(spacing, size=w + 1, mode="nearest")
        keep |= (lev == k) & (local < w)
    keep[[0, -1], :] = True
    keep[:, [0, -1]] = True
    return keep
