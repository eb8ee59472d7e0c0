"""Points on the skin the page evaluates itself: the mesh's vertices, the zipper strips.

The page is sent the skin's topology and, for every vertex, its bicubic basis once per
mask; each change then sends only the 12 x 16 control points, and the page's vertex
shader evaluates ``S(u, v) = sum_ab Nv_a(v) Nu_b(u) P[sv - 3 + a, su - 3 + b]`` and the
exact partials for the normal (thesis eqs. 4.4-4.8, NURBS Book A2.3 for the basis). That
is the fast path of the page: 2.3 kB a change instead of the mesh.

:class:`SurfacePoints` is that packed basis and its numpy twin :meth:`evaluate` (the
tests compare it with :meth:`facerender.skin.tessellate.SkinMesh.evaluate`). The zipper
strips are drawn *on* the skin: each strip's line is projected along the depth axis onto
the rest skin (:func:`strip_points`), and its samples ride the surface as it moves.

Notes
-----
==============  ===============================================================
quantity        unit / convention
==============  ===============================================================
uv              patch parameters in [0, 1]: u across the columns, v down the rows
positions       mask units
normals         unit, ``normalize(S_v x S_u)``: out of the face (toward -y)
==============  ===============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..skin.bspline import DEGREE, basis_functions

__all__ = ["SurfacePoints", "strip_points", "STRIP_SAMPLES", "STRIP_LIFT"]

#: Samples along a zipper strip.
STRIP_SAMPLES = 25
#: Strips and markers are drawn this far off the skin along its normal (mask units).
STRIP_LIFT = 0.006


@dataclass(frozen=True)
class SurfacePoints:
    """Points of the skin given by their (u, v), with the basis the page evaluates.

    Attributes
    ----------
    uv : (N, 2) float64
    span : (N, 2) int32
        First control column and row of each point's 4 x 4 block (``su - 3``, ``sv - 3``).
    weights : (N, 16) float32
        ``Nu_0..3(u), Nv_0..3(v), Nu'_0..3(u), Nv'_0..3(v)``.
    grid_shape : (R, C)
    """

    uv: np.ndarray
    span: np.ndarray
    weights: np.ndarray
    grid_shape: tuple

    @classmethod
    def at(cls, patch, uv) -> "SurfacePoints":
        uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
        su, bu = basis_functions(patch.u_knots, uv[:, 0], derivatives=1)
        sv, bv = basis_functions(patch.v_knots, uv[:, 1], derivatives=1)
        span = np.stack([su - DEGREE, sv - DEGREE], axis=1).astype(np.int32)
        weights = np.concatenate([bu[0], bv[0], bu[1], bv[1]], axis=1).astype(np.float32)
        return cls(uv, span, weights, tuple(patch.shape))

    def __len__(self) -> int:
        return len(self.uv)

    def evaluate(self, control_points, lift: float = 0.0):
        """Positions and unit normals (N, 3) float64 for ``control_points`` (R, C, 3):
        what the page computes, ``lift`` along the normal."""
        P = np.asarray(control_points, dtype=np.float64)
        a = np.arange(DEGREE + 1)
        rows = self.span[:, 1, None] + a  # (N, 4)
        cols = self.span[:, 0, None] + a
        block = P[rows[:, :, None], cols[:, None, :]]  # (N, 4, 4, 3): [point, row a, col b]
        w = self.weights.astype(np.float64)
        wu, wv, dwu, dwv = w[:, 0:4], w[:, 4:8], w[:, 8:12], w[:, 12:16]
        pos = np.einsum("na,nb,nabk->nk", wv, wu, block)
        su = np.einsum("na,nb,nabk->nk", wv, dwu, block)
        sv = np.einsum("na,nb,nabk->nk", dwv, wu, block)
        n = np.cross(sv, su)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return pos + lift * n, n

    def packed(self) -> np.ndarray:
        """(N, 18) float32: span (2) then weights (16), as the page's attributes."""
        return np.concatenate([self.span.astype(np.float32), self.weights], axis=1)


def strip_points(rig, skin_mesh, rest_positions, patch=None, control_points=None) -> dict:
    """Each zipper strip projected along depth onto the rest skin.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    skin_mesh : facerender.skin.tessellate.SkinMesh
    rest_positions : (N, 3) float
        The skin's vertices at rest.
    patch, control_points : SplinePatch, (R, C, 3), optional
        The rest mask (default ``rig.mask`` and its points): the samples are refined
        from the nearest vertex to the exact surface point by Newton's method.

    Returns
    -------
    dict {zipper key: (STRIP_SAMPLES, 2) float64 uv}
        Sample i lies on the skin where the strip's point at length
        ``i / (STRIP_SAMPLES - 1) * reach`` lands seen along y; reach is the strip's length, ``max(|origin - zipper|, zipmax)``.
    """
    from scipy.spatial import cKDTree

    patch = rig.mask if patch is None else patch
    control_points = patch.control_points if control_points is None else control_points
    xz = np.asarray(rest_positions, dtype=np.float64)[:, [0, 2]]
    tree = cKDTree(xz)
    out = {}
    for key in rig.zipper_keys():
        z = rig.zipper(key)
        start = np.asarray(z.point, dtype=np.float64)
        d = np.subtract(z.origin, z.point)
        reach = max(float(np.linalg.norm(d)), rig.zipmax(key))
        s = np.linspace(0.0, reach, STRIP_SAMPLES)
        line = start + s[:, None] * (d / np.linalg.norm(d))
        _, idx = tree.query(line[:, [0, 2]])
        out[key] = _solve_xz(patch, control_points, skin_mesh.uv[idx], line[:, [0, 2]])
    return out


def _solve_xz(patch, control_points, uv, xz, steps: int = 6) -> np.ndarray:
    """Newton's method on ``S(u, v)[x, z] = xz`` from ``uv`` (the nearest vertices): the
    exact point of the skin seen along y, clamped to the patch."""
    from ..skin.tessellate import surface_basis

    P = np.asarray(control_points, dtype=np.float64).reshape(-1, 3)
    uv = np.array(uv, dtype=np.float64)
    for _ in range(steps):
        B, Bu, Bv = surface_basis(patch, uv)
        r = (B @ P)[:, [0, 2]] - xz
        J = np.stack([(Bu @ P)[:, [0, 2]], (Bv @ P)[:, [0, 2]]], axis=2)  # (M, 2, 2): d(x, z)/d(u, v)
        ok = np.abs(np.linalg.det(J)) > 1e-12
        step = np.zeros_like(uv)
        step[ok] = np.linalg.solve(J[ok], r[ok][:, :, None])[:, :, 0]
        uv = np.clip(uv - np.clip(step, -0.05, 0.05), 0.0, 1.0)
    return uv
