"""Tessellate a trimmed patch once; re-evaluate positions and normals every frame.

The topology (which (u, v) points, which triangles) depends only on the mask's knots and
trimming curves, so it is computed once per mask. A frame then only evaluates
``vertices = B @ P`` and the exact partial derivatives for the normals.

Layout of the vertices, chosen for speed:

- a **lattice** of ``nu x nv`` parameter points (uniform in u and v) minus those inside an
  orifice or too close to its curve. On a lattice the tensor-product basis separates, so
  positions are two small dense products ``Bu (Bv P)`` (BLAS) instead of a sparse product
  with 16 weights a vertex — about 5x faster at 40,000 vertices (bench/bench_skin.py);
- the **trim vertices**: samples of each trimming curve at about one lattice step apart,
  evaluated with a sparse basis matrix (16 weights a row). They are the hole edges, so
  the edges lie exactly on the curves: no staircase of dropped cells.

A constrained Delaunay triangulation (Shewchuk's Triangle, no Steiner points) of both sets,
with the curves and the patch border as segments and the orifices as holes, joins them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import triangle
from threadpoolctl import ThreadpoolController

from .bspline import DEGREE, basis_functions, basis_matrix
from .patch import MIN_EXTENT, SplinePatch, net_extent
from .trim import check_trims, point_in_polygon, sample_curve

__all__ = ["DEFAULT_DENSITY", "MIN_DENSITY", "MAX_DENSITY", "SkinMesh", "surface_basis", "tessellate",
           "check_density"]

#: Default target vertex count: a smooth silhouette at film resolution.
DEFAULT_DENSITY = 45_000
#: The density range: below 64 vertices the lattice cannot hold the trims; above 4 M the
#: per-frame buffers pass a gigabyte.
MIN_DENSITY = 64
MAX_DENSITY = 4_000_000

# The per-frame products are small (a few hundred rows): BLAS threads only contend here,
# badly so on a loaded two-core machine (80 ms instead of 3 ms measured), so each
# evaluation runs BLAS on one thread.
_BLAS = ThreadpoolController()

# Lattice points closer than this to a trimming curve (in lattice steps) are dropped, so the
# curve samples never crowd a lattice point into a sliver.
_CLEARANCE = 0.6


@dataclass(frozen=True)
class SkinMesh:
    """A tessellated patch: fixed topology, per-frame evaluation.

    Attributes
    ----------
    uv : (N, 2) float64
        Parameters of each vertex (u across the columns, v down the rows).
    faces : (F, 3) int32
        Triangles, counter-clockwise seen from outside the face (normals point to -y).
    grid_shape : (R, C)
    lattice_u, lattice_v : (nu,), (nv,) float64
    lattice_index : (L,) int64
        Flat index ``i * nv + j`` into the lattice of each of the first L vertices.
    Bu, dBu : (nu, C) float64;  Bv, dBv : (nv, R) float64
    trim_B, trim_Bu, trim_Bv : (N - L, R * C) sparse CSR
        Basis rows of the trim vertices (16 non-zeros each).
    trim_curve : (N - L,) int
        Which hole each trim vertex lies on; ``trim_t`` its curve parameter.

    The basis matrices, and so :meth:`evaluate`'s results, are in the ``dtype`` given to
    :func:`tessellate`: float32 by default (what the renderer takes; half the memory
    traffic of float64, about 1.5x faster here), float64 for exact comparisons.
    """

    uv: np.ndarray
    faces: np.ndarray
    grid_shape: tuple
    lattice_u: np.ndarray
    lattice_v: np.ndarray
    lattice_index: np.ndarray
    Bu: np.ndarray
    dBu: np.ndarray
    Bv: np.ndarray
    dBv: np.ndarray
    trim_B: sp.csr_matrix
    trim_Bu: sp.csr_matrix
    trim_Bv: sp.csr_matrix
    trim_curve: np.ndarray
    trim_t: np.ndarray

    @property
    def dtype(self):
        """The precision of the per-frame evaluation (that of the basis matrices)."""
        return self.Bu.dtype

    @property
    def n_vertices(self) -> int:
        return len(self.uv)

    def evaluate(self, control_points: np.ndarray):
        """Positions and unit normals of every vertex for these control points.

        Parameters
        ----------
        control_points : (R, C, 3) float

        Returns
        -------
        positions : (N, 3) of :attr:`dtype`
        normals : (N, 3) of :attr:`dtype`
            ``normalize(S_v x S_u)``: out of the face, toward the camera (-y).
        """
        with _BLAS.limit(limits=1, user_api="blas"):
            positions, Su, Sv = self._evaluate(control_points)
        # The partials are component-major (3, N), so the cross product runs on contiguous
        # rows (np.cross on (N, 3) columns costs several times more at this size).
        n0 = Sv[1] * Su[2] - Sv[2] * Su[1]
        n1 = Sv[2] * Su[0] - Sv[0] * Su[2]
        n2 = Sv[0] * Su[1] - Sv[1] * Su[0]
        inv = 1.0 / np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        normals = np.empty((self.n_vertices, 3), self.dtype)
        np.multiply(n0, inv, out=normals[:, 0])
        np.multiply(n1, inv, out=normals[:, 1])
        np.multiply(n2, inv, out=normals[:, 2])
        return positions, normals

    def evaluate_derivatives(self, control_points: np.ndarray):
        """Positions and the exact partials S_u, S_v at every vertex, each (N, 3)."""
        with _BLAS.limit(limits=1, user_api="blas"):
            positions, Su, Sv = self._evaluate(control_points)
        return positions, Su.T.copy(), Sv.T.copy()

    def _evaluate(self, control_points):
        """Positions (N, 3) and the partials S_u, S_v component-major, (3, N) each."""
        R, C = self.grid_shape
        P = np.ascontiguousarray(control_points, dtype=self.dtype).reshape(R, C * 3)
        nu, nv = len(self.lattice_u), len(self.lattice_v)
        L = len(self.lattice_index)
        flat = P.reshape(R * C, 3)
        # Contract the rows first (nv x R @ R x 3C), then the columns (nu x C @ C x 3nv).
        T = (self.Bv @ P).reshape(nv, C, 3)
        positions = np.empty((self.n_vertices, 3), self.dtype)
        lattice = self.Bu @ T.transpose(1, 0, 2).reshape(C, nv * 3)  # (nu, nv, 3)
        np.take(lattice.reshape(nu * nv, 3), self.lattice_index, axis=0, out=positions[:L])
        positions[L:] = self.trim_B @ flat
        return (positions, *self._partials_soa(P, flat, T))

    def _partials_soa(self, P, flat, T):
        C = self.grid_shape[1]
        nv = len(self.lattice_v)
        L = len(self.lattice_index)
        T_soa = T.transpose(1, 2, 0).reshape(C, 3 * nv)  # (C, 3, nv)
        Tv_soa = (self.dBv @ P).reshape(nv, C, 3).transpose(1, 2, 0).reshape(C, 3 * nv)
        out = []
        for lattice, trim in ((self.dBu @ T_soa, self.trim_Bu), (self.Bu @ Tv_soa, self.trim_Bv)):
            a = np.empty((3, self.n_vertices), self.dtype)
            a[:, :L] = lattice.ravel().take(self._soa_index)
            a[:, L:] = (trim @ flat).T
            out.append(a)
        return out

    @property
    def _soa_index(self) -> np.ndarray:
        # (3, L) flat indices of the lattice vertices in a (nu, 3, nv) product.
        cached = self.__dict__.get("_soa_index_cache")
        if cached is None:
            nv = len(self.lattice_v)
            i, j = np.divmod(self.lattice_index, nv)
            base = i * 3 * nv + j
            cached = base[None, :] + (np.arange(3) * nv)[:, None]
            object.__setattr__(self, "_soa_index_cache", cached)
        return cached

    def boundary_loops(self) -> list[np.ndarray]:
        """Closed loops of boundary vertices (edges used by one triangle only)."""
        e = np.sort(np.concatenate([self.faces[:, [0, 1]], self.faces[:, [1, 2]], self.faces[:, [2, 0]]]), axis=1)
        uniq, counts = np.unique(e, axis=0, return_counts=True)
        bnd = uniq[counts == 1]
        nxt: dict[int, list[int]] = {}
        for a, b in bnd:
            nxt.setdefault(int(a), []).append(int(b))
            nxt.setdefault(int(b), []).append(int(a))
        seen: set[int] = set()
        loops = []
        for start in nxt:
            if start in seen:
                continue
            loop, prev, cur = [start], -1, start
            seen.add(start)
            while True:
                cand = [w for w in nxt[cur] if w != prev]
                if not cand:
                    break
                prev, cur = cur, cand[0]
                if cur == start:
                    break
                seen.add(cur)
                loop.append(cur)
            loops.append(np.array(loop))
        return loops


def surface_basis(patch: SplinePatch, uv: np.ndarray):
    """(B, Bu, Bv): sparse (M, R*C) basis rows at parameter points ``uv`` (M, 2).

    ``B @ P.reshape(-1, 3)`` is the surface at ``uv``; ``Bu @ ...`` and ``Bv @ ...`` its exact
    partial derivatives. Each row has the 16 weights of a bicubic patch.
    """
    R, C = patch.shape
    su, bu = basis_functions(patch.u_knots, uv[:, 0], derivatives=1)
    sv, bv = basis_functions(patch.v_knots, uv[:, 1], derivatives=1)
    M = len(uv)
    a = np.arange(DEGREE + 1)
    rows_idx = sv[:, None] - DEGREE + a[None, :]  # (M, 4) control rows
    cols_idx = su[:, None] - DEGREE + a[None, :]  # (M, 4) control columns
    flat = (rows_idx[:, :, None] * C + cols_idx[:, None, :]).reshape(M, 16)
    r = np.repeat(np.arange(M), 16)

    def mat(wv, wu):
        w = (wv[:, :, None] * wu[:, None, :]).reshape(M, 16)
        return sp.csr_matrix((w.ravel(), (r, flat.ravel())), shape=(M, R * C))

    return mat(bv[0], bu[0]), mat(bv[0], bu[1]), mat(bv[1], bu[0])


def check_density(density, what: str = "density") -> int:
    """``density`` as an int in [MIN_DENSITY, MAX_DENSITY]; InputError naming ``what``
    (``--density``) otherwise. The one check of a tessellation density."""
    from ..errors import InputError

    try:
        n = int(density)
    except (TypeError, ValueError):
        raise InputError(f"{what}: expected a whole number of vertices, got {density!r}") from None
    if n != density or not MIN_DENSITY <= n <= MAX_DENSITY:
        raise InputError(f"{what} must be a whole number of vertices in [{MIN_DENSITY}, {MAX_DENSITY}], got {density!r}")
    return n


def _lattice_size(density: int, patch: SplinePatch) -> tuple[int, int]:
    # Aspect from the rest mask's extent, so lattice steps are about square on the face.
    from ..errors import InputError

    width, height = net_extent(patch.control_points)
    if not (width >= MIN_EXTENT and height >= MIN_EXTENT):
        raise InputError(f"the mask's control net spans {width:.3g} x {height:.3g} mask units; a surface needs "
                         f"at least {MIN_EXTENT:g} each way")
    aspect = width / height
    nv = int(round(np.sqrt(density / aspect)))
    nu = int(round(density / nv))
    return max(nu, 8), max(nv, 8)


def tessellate(patch: SplinePatch, density: int | None = None, dtype=np.float32, *,
               pixels_per_unit: float | None = None, tolerance_px: float | None = None) -> SkinMesh:
    """Triangulate ``patch`` with about ``density`` vertices, conforming to its holes.

    Parameters
    ----------
    patch : SplinePatch
    density : int, optional
        Target vertex count of the lattice (default :data:`DEFAULT_DENSITY`; the result is
        within a few percent, less the orifices).
    dtype : numpy float type
        Precision of the per-frame evaluation: float32 (default) or float64.
    pixels_per_unit : float, optional
        The face's screen size (pixels per mask unit, :func:`~facerender.skin.adaptive.pixels_per_unit`).
        Given, the tessellation is adaptive: of the lattice it keeps the points that the
        curvature at this scale needs (:mod:`facerender.skin.adaptive`), every trim and
        border vertex stays. None: the uniform lattice.
    tolerance_px : float, optional
        The adaptive chord tolerance on screen (default ``adaptive.TOLERANCE_PX``).

    Returns
    -------
    SkinMesh
    """
    density = DEFAULT_DENSITY if density is None else check_density(density)
    check_trims(patch.holes)
    nu, nv = _lattice_size(density, patch)
    lu = np.linspace(0.0, 1.0, nu)
    lv = np.linspace(0.0, 1.0, nv)
    scale = np.array([nu - 1.0, nv - 1.0])  # (u, v) -> lattice steps
    I, J = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    lat_uv = np.stack([lu[I.ravel()], lv[J.ravel()]], axis=1)
    keep = np.ones(len(lat_uv), dtype=bool)

    trim_uv, trim_curve, trim_t, segments, hole_seeds, trim_steps = [], [], [], [], [], []
    offset = 0
    for h, hole in enumerate(patch.holes):
        t, pts = sample_curve(hole.points, spacing=1.0, scale=scale, order=hole.order)
        poly = pts * scale
        lat = lat_uv * scale
        lo, hi = poly.min(0) - 2, poly.max(0) + 2
        near = np.all((lat >= lo) & (lat <= hi), axis=1)
        sub = lat[near]
        inside = point_in_polygon(sub, poly)
        a, b = poly, np.roll(poly, -1, axis=0)
        ab = b - a
        w = np.clip(np.einsum("nsk,sk->ns", sub[:, None, :] - a[None], ab) / np.einsum("sk,sk->s", ab, ab), 0, 1)
        dist = np.linalg.norm(sub[:, None, :] - (a[None] + w[..., None] * ab[None]), axis=2).min(axis=1)
        keep[np.flatnonzero(near)[inside | (dist < _CLEARANCE)]] = False
        m = len(pts)
        trim_uv.append(pts)
        trim_curve.append(np.full(m, h))
        trim_t.append(t)
        segments.append(np.stack([np.arange(m), (np.arange(m) + 1) % m], axis=1) + offset)
        hole_seeds.append(poly.mean(axis=0))
        trim_steps.append(poly)
        offset += m
    if pixels_per_unit is not None:
        from .adaptive import adaptive_keep, required_spacing

        spacing = required_spacing(patch, lu, lv, float(pixels_per_unit), tolerance_px,
                                   trim_points=np.concatenate(trim_steps) if trim_steps else None)
        keep &= adaptive_keep(spacing).ravel()

    # The border's lattice points always stay: they are the surface's edge, and the trims
    # keep TRIM_BORDER_MARGIN from it (check_trims), so none lies inside an opening.
    on_border = (I.ravel() == 0) | (I.ravel() == nu - 1) | (J.ravel() == 0) | (J.ravel() == nv - 1)
    keep[on_border] = True
    lattice_index = np.flatnonzero(keep)
    L = len(lattice_index)
    trim_uv = np.concatenate(trim_uv) if trim_uv else np.zeros((0, 2))
    uv = np.concatenate([lat_uv[lattice_index], trim_uv])

    # Outer border: the lattice's edge, walked once round (all border points are kept).
    vid = np.full(nu * nv, -1)
    vid[lattice_index] = np.arange(L)
    ring = (
        [i * nv + 0 for i in range(nu)]
        + [(nu - 1) * nv + j for j in range(1, nv)]
        + [i * nv + (nv - 1) for i in range(nu - 2, -1, -1)]
        + [0 * nv + j for j in range(nv - 2, 0, -1)]
    )
    ring_ids = vid[np.array(ring)]
    border = np.stack([ring_ids, np.roll(ring_ids, -1)], axis=1)
    seg = np.concatenate([border] + [s + L for s in segments]) if segments else border

    tri_in = {"vertices": uv * scale, "segments": seg}
    if hole_seeds:
        tri_in["holes"] = np.array(hole_seeds)
    out = triangle.triangulate(tri_in, "pYYQ")
    if len(out["vertices"]) != len(uv) or "triangles" not in out:
        raise RuntimeError(f"triangulating the mask at density {density} failed although its trims passed "
                           "check_trims: a bug, please report it with the .spl file")
    faces = out["triangles"][:, [0, 2, 1]].astype(np.int32)  # CCW in (u, v) -> outward (-y)

    trim_B, trim_Bu, trim_Bv = (m.astype(dtype) for m in surface_basis(patch, trim_uv))
    return SkinMesh(
        uv=uv,
        faces=faces,
        grid_shape=patch.shape,
        lattice_u=lu,
        lattice_v=lv,
        lattice_index=lattice_index,
        Bu=basis_matrix(patch.u_knots, lu).astype(dtype),
        dBu=basis_matrix(patch.u_knots, lu, derivative=1).astype(dtype),
        Bv=basis_matrix(patch.v_knots, lv).astype(dtype),
        dBv=basis_matrix(patch.v_knots, lv, derivative=1).astype(dtype),
        trim_B=trim_B,
        trim_Bu=trim_Bu,
        trim_Bv=trim_Bv,
        trim_curve=np.concatenate(trim_curve) if trim_curve else np.zeros(0, int),
        trim_t=np.concatenate(trim_t) if trim_t else np.zeros(0),
    )
