"""The head: the skin continued past the mask's border over a cranium, the jaw line, under
the chin and down a neck, so no view shows a cut edge (thesis 7.5, "accurate cranial
measurements"; 7.6: the mask alone is a shell).

The head is a *skinned* surface swept from the mask's border loop. For every vertex of
the skin's outer boundary, a cubic B-spline curve (clamped, The NURBS Book A3.1) runs
from that border vertex to a ring at the bottom of the neck through the control points

    A   the border vertex itself (this frame's skin: the head is C0-tied to the mask),
    B   A plus a fixed length along the skin's outward tangent there (this frame's
        skin: the head leaves the mask tangent to it, so the seam does not crease),
    G1 .. Gm  guide points on a rest head (a smooth union of a cranium, a jaw and a
        neck), along the arc of directions from A to the neck ring, seen from the head's
        centre; fixed.

Per frame only A and B move, with the mask: a jaw drop lowers the chin and the skin
under it stretches to the throat. The neck ring is where the head ends (under the
frame of every bundled camera).
"""

from __future__ import annotations

import numpy as np

from ...skin.bspline import basis_matrix, knot_vector
from ..geometry import MeshShape
from .base import Frame, Part

__all__ = ["HeadPart", "head_implicit", "HEAD_CENTRE"]

#: The centre the guide directions are seen from, mask units.
HEAD_CENTRE = np.array([0.0, 0.75, -0.35])
#: Length of the tangent step B - A (mask units).
TANGENT_STEP = 0.12
#: Guide points per curve, and curve samples (vertex rings) per border vertex.
GUIDES, RINGS = 7, 28
#: How far back (y) the waypoint direction of each curve turns (see HeadPart).
VIA_BACK = 0.8
#: The neck's bottom ring: height, centre depth and semi-axes (x, y), mask units.
NECK_Z, NECK_Y, NECK_RX, NECK_RY = -2.5, 0.85, 0.50, 0.55
#: Below this height the head is the neck (where the curves still cross: a known fold).
NECK_TOP = -1.45


def _ellipsoid(p, centre, axes):
    q = (p - centre) / axes
    return np.sqrt((q * q).sum(axis=-1)) - 1.0


def head_implicit(p: np.ndarray) -> np.ndarray:
    """Approximate signed distance (negative inside, mask units) of the rest head at
    points ``p`` (..., 3): a cranium, a jaw and a neck, smoothly joined (polynomial
    smooth minimum, Quilez)."""
    cranium = _ellipsoid(p, np.array([0.0, 0.80, 0.15]), np.array([0.86, 1.02, 1.05])) * 0.9
    jaw = _ellipsoid(p, np.array([0.0, 0.48, -0.85]), np.array([0.66, 0.60, 0.58])) * 0.6
    q = (p[..., [0, 1]] - [0.0, NECK_Y]) / [NECK_RX, NECK_RY]
    neck = (np.sqrt((q * q).sum(axis=-1)) - 1.0) * 0.5
    neck = np.maximum(neck, p[..., 2] - 0.2)  # the neck ends inside the cranium

    def smin(a, b, k):
        h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
        return b + (a - b) * h - k * h * (1.0 - h)

    return smin(smin(cranium, jaw, 0.25), neck, 0.3)


def _on_head(directions: np.ndarray) -> np.ndarray:
    """Where rays from :data:`HEAD_CENTRE` along ``directions`` (K, 3) leave the rest
    head (bisection on :func:`head_implicit`), or reach the neck's bottom ring's height."""
    lo = np.zeros(len(directions))
    # no further than the neck's bottom ring (a ray straight down the neck never leaves it)
    down = np.minimum(directions[:, 2], -1e-9)
    hi = np.where(directions[:, 2] < 0, np.minimum(4.0, (NECK_Z - HEAD_CENTRE[2]) / down), 4.0)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        inside = head_implicit(HEAD_CENTRE + mid[:, None] * directions) < 0
        lo = np.where(inside, mid, lo)
        hi = np.where(inside, hi, mid)
    return HEAD_CENTRE + lo[:, None] * directions


def _slerp(a, b, t):
    """Unit directions from ``a`` to ``b`` (K, 3), at fractions ``t`` (M,): (M, K, 3)."""
    dot = np.clip((a * b).sum(axis=1), -1.0, 1.0)
    om = np.arccos(dot)[None, :, None]
    t = np.asarray(t)[:, None, None]
    s = np.sin(om)
    small = s < 1e-6
    w0 = np.where(small, 1.0 - t, np.sin((1.0 - t) * om) / np.where(small, 1.0, s))
    w1 = np.where(small, t, np.sin(t * om) / np.where(small, 1.0, s))
    return w0 * a[None] + w1 * b[None]


class HeadPart(Part):
    """The head around the skin (a :class:`~facerender.face.parts.skin.SkinPart`).

    Parameters
    ----------
    skin : SkinPart
        Its tessellation gives the border loop; its shape each frame gives A and B.
    """

    name = "head"
    material = "skin"
    frames_camera = False

    def __init__(self, skin):
        self.skin = skin
        mesh = skin.mesh
        loop = self._border_loop(mesh)
        rest, _ = mesh.evaluate(skin.mask.control_points)
        rest = np.asarray(rest, np.float64)
        # Run the loop counter-clockwise seen from the front (x right, z up).
        c = rest[loop].mean(axis=0)
        ang = np.unwrap(np.arctan2(rest[loop, 2] - c[2], rest[loop, 0] - c[0]))
        if ang[-1] < ang[0]:
            loop = loop[::-1]
        self.loop = loop
        self.inner = self._inner_neighbours(mesh, loop)
        # Guide points: from each border vertex's direction to its neck-ring point.
        A = rest[loop]
        phi = np.arctan2(A[:, 2] - c[2], A[:, 0] - c[0])  # 0 = the face's left, pi/2 = up
        alpha = phi + np.pi / 2  # 0 at the throat (front), pi at the nape
        neck = np.stack([NECK_RX * np.sin(alpha), NECK_Y - NECK_RY * np.cos(alpha), np.full_like(alpha, NECK_Z)], 1)
        d0 = A - HEAD_CENTRE
        d0 /= np.linalg.norm(d0, axis=1, keepdims=True)
        d1 = neck - HEAD_CENTRE
        d1 /= np.linalg.norm(d1, axis=1, keepdims=True)
        # Over the back of the head, not through the face: by way of each direction turned
        # back (the crown above the forehead, behind the ear at the sides, under the chin).
        via = np.stack([np.cos(phi), np.full_like(phi, VIA_BACK), np.sin(phi)], axis=1)
        via /= np.linalg.norm(via, axis=1, keepdims=True)
        t = np.linspace(0.0, 2.0, 2 * GUIDES + 1)[2:-1:2]  # GUIDES - 1 steps, none at A
        dirs = np.concatenate([_slerp(d0, via, t[t <= 1]), _slerp(via, d1, t[t > 1] - 1)])
        dirs /= np.linalg.norm(dirs, axis=-1, keepdims=True)
        guides = _on_head(dirs.reshape(-1, 3)).reshape(dirs.shape)  # (GUIDES - 1, K, 3)
        self.guides = np.concatenate([guides, neck[None]], axis=0)  # ends on the neck ring
        n_ctrl = 2 + len(self.guides)
        knots = knot_vector(n_ctrl)
        t = np.linspace(0.0, 1.0, RINGS)
        basis = basis_matrix(knots, t)  # (RINGS, n_ctrl)
        dbasis = basis_matrix(knots, t, derivative=1)
        self._b_ab, self._db_ab = basis[:, :2].astype(np.float32), dbasis[:, :2].astype(np.float32)
        self._fixed = np.einsum("tc,ckd->tkd", basis[:, 2:], self.guides).astype(np.float32)
        self._fixed_dv = np.einsum("tc,ckd->tkd", dbasis[:, 2:], self.guides).astype(np.float32)
        K = len(loop)
        i, j = np.meshgrid(np.arange(RINGS - 1), np.arange(K), indexing="ij")
        a = i * K + j
        b = i * K + (j + 1) % K
        quads = np.stack([a, b, b + K, a + K], axis=-1).reshape(-1, 4)
        self.faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
        tt, ss = np.meshgrid(t, np.arange(K) / K, indexing="ij")
        self.uv = np.stack([ss.ravel(), tt.ravel()], axis=1)
        self._orient = 1.0
        shape = self._shape(rest)
        out = (shape.positions - HEAD_CENTRE) * shape.normals
        if np.sum(out) < 0:
            self._orient = -1.0

    @staticmethod
    def _lattice_vertex(mesh) -> np.ndarray:
        """(nu * nv,) int: the vertex of each lattice point, -1 where it was dropped."""
        nu, nv = len(mesh.lattice_u), len(mesh.lattice_v)
        where = np.full(nu * nv, -1)
        where[mesh.lattice_index] = np.arange(len(mesh.lattice_index))
        return where

    @classmethod
    def _border_loop(cls, mesh) -> np.ndarray:
        """The lattice vertices on the patch's edge, once around (they always stay)."""
        nu, nv = len(mesh.lattice_u), len(mesh.lattice_v)
        i = np.concatenate([np.arange(nu - 1), np.full(nv - 1, nu - 1), np.arange(nu - 1, 0, -1), np.zeros(nv - 1, int)])
        j = np.concatenate([np.zeros(nu - 1, int), np.arange(nv - 1), np.full(nu - 1, nv - 1), np.arange(nv - 1, 0, -1)])
        loop = cls._lattice_vertex(mesh)[i * nv + j]
        if np.any(loop < 0):
            raise ValueError("the skin's tessellation dropped a border lattice point: the head needs them all")
        return loop

    @classmethod
    def _inner_neighbours(cls, mesh, loop):
        """For each border vertex (a lattice point on the patch's edge), the lattice vertex
        one step inside, across the border (diagonally at the corners)."""
        nu, nv = len(mesh.lattice_u), len(mesh.lattice_v)
        where = cls._lattice_vertex(mesh)
        i, j = np.divmod(mesh.lattice_index[loop], nv)
        i2 = i + (i == 0) - (i == nu - 1)
        j2 = j + (j == 0) - (j == nv - 1)
        inner = where[i2 * nv + j2]
        if np.any(inner < 0):
            raise ValueError("a lattice point next to the mask's border was dropped: the head needs it")
        return inner

    def _shape(self, skin_positions) -> MeshShape:
        dtype = np.asarray(skin_positions).dtype
        p = np.asarray(skin_positions)
        A = p[self.loop].astype(np.float32)
        out = A - p[self.inner]
        out /= np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)
        B = A + np.float32(TANGENT_STEP) * out
        K = len(A)
        # Only A and B move: rings = basis[:, :2] (A, B) + the guides' fixed share.
        AB = np.stack([A, B]).reshape(2, K * 3)
        rings = (self._b_ab @ AB).reshape(RINGS, K, 3) + self._fixed
        rings[0] = A  # exactly the skin's border: no crack
        dv = (self._db_ab @ AB).reshape(RINGS, K, 3) + self._fixed_dv
        du = np.empty_like(rings)
        du[:, 1:-1] = rings[:, 2:] - rings[:, :-2]
        du[:, 0] = rings[:, 1] - rings[:, -1]
        du[:, -1] = rings[:, 0] - rings[:, -2]
        n = np.empty_like(rings)
        n[..., 0] = du[..., 1] * dv[..., 2] - du[..., 2] * dv[..., 1]
        n[..., 1] = du[..., 2] * dv[..., 0] - du[..., 0] * dv[..., 2]
        n[..., 2] = du[..., 0] * dv[..., 1] - du[..., 1] * dv[..., 0]
        n *= self._orient / np.maximum(np.sqrt((n * n).sum(axis=-1, keepdims=True)), 1e-12)
        return MeshShape(rings.reshape(-1, 3).astype(dtype, copy=False), n.reshape(-1, 3).astype(dtype, copy=False),
                         self.uv, self.faces)

    def shape(self, frame: Frame) -> MeshShape:
        return self._shape(frame.shapes["skin"].positions)

    def for_mask(self, mask) -> "HeadPart":
        return self
