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
    """The head around the skin.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        The rest mask: its border gives the curves' starts and the guides.

    The border loop is taken from the skin's shape in each frame (its vertices with u or
    v at 0 or 1, once around), so the head fits whatever tessellation the skin has (the
    uniform lattice, or the renderer's adaptive one): what is fixed per tessellation (the
    loop, the guides, the bases) is computed on first sight of it and kept.
    """

    name = "head"
    material = "skin"
    frames_camera = False

    def __init__(self, mask):
        self.mask = mask
        self._topology = None  # (skin faces array, its setup)

    def setup(self, skin_uv: np.ndarray) -> dict:
        """What is fixed for a skin tessellation with vertex parameters ``skin_uv``."""
        from scipy.spatial import cKDTree

        from ...skin.tessellate import surface_basis

        loop = border_loop(skin_uv)
        interior = np.flatnonzero((skin_uv.min(axis=1) > 0) & (skin_uv.max(axis=1) < 1))
        _, k = cKDTree(skin_uv[interior]).query(skin_uv[loop])
        inner = interior[k]
        B = surface_basis(self.mask, skin_uv[loop])[0]
        A = B @ self.mask.control_points.reshape(-1, 3)
        c = A.mean(axis=0)
        # Guide points: from each border vertex's direction to its neck-ring point.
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
        guides = np.concatenate([guides, neck[None]], axis=0)  # ends on the neck ring
        knots = knot_vector(2 + len(guides))
        tt = np.linspace(0.0, 1.0, RINGS)
        basis = basis_matrix(knots, tt)  # (RINGS, n_ctrl)
        dbasis = basis_matrix(knots, tt, derivative=1)
        K = len(loop)
        i, j = np.meshgrid(np.arange(RINGS - 1), np.arange(K), indexing="ij")
        a = i * K + j
        b = i * K + (j + 1) % K
        quads = np.stack([a, b, b + K, a + K], axis=-1).reshape(-1, 4)
        v, u = np.meshgrid(tt, np.arange(K) / K, indexing="ij")
        return dict(
            loop=loop, inner=inner, guides=guides,
            b_ab=basis[:, :2].astype(np.float32), db_ab=dbasis[:, :2].astype(np.float32),
            fixed=np.einsum("tc,ckd->tkd", basis[:, 2:], guides).astype(np.float32),
            fixed_dv=np.einsum("tc,ckd->tkd", dbasis[:, 2:], guides).astype(np.float32),
            faces=np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32),
            uv=np.stack([u.ravel(), v.ravel()], axis=1),
        )

    def _setup_for(self, skin) -> dict:
        if self._topology is None or self._topology[0] is not skin.faces:
            self._topology = (skin.faces, self.setup(np.asarray(skin.uv)))
        return self._topology[1]

    def _shape(self, skin) -> MeshShape:
        """The head for a skin :class:`MeshShape` of this frame."""
        f = self._setup_for(skin)
        p = np.asarray(skin.positions)
        dtype = p.dtype
        A = p[f["loop"]].astype(np.float32)
        out = A - p[f["inner"]]
        out /= np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)
        B = A + np.float32(TANGENT_STEP) * out
        K = len(A)
        # Only A and B move: rings = basis[:, :2] (A, B) + the guides' fixed share.
        AB = np.stack([A, B]).reshape(2, K * 3)
        rings = (f["b_ab"] @ AB).reshape(RINGS, K, 3) + f["fixed"]
        rings[0] = A  # exactly the skin's border: no crack
        dv = (f["db_ab"] @ AB).reshape(RINGS, K, 3) + f["fixed_dv"]
        du = np.empty_like(rings)
        du[:, 1:-1] = rings[:, 2:] - rings[:, :-2]
        du[:, 0] = rings[:, 1] - rings[:, -1]
        du[:, -1] = rings[:, 0] - rings[:, -2]
        n = np.empty_like(rings)
        n[..., 0] = du[..., 1] * dv[..., 2] - du[..., 2] * dv[..., 1]
        n[..., 1] = du[..., 2] * dv[..., 0] - du[..., 0] * dv[..., 2]
        n[..., 2] = du[..., 0] * dv[..., 1] - du[..., 1] * dv[..., 0]
        n /= np.maximum(np.sqrt((n * n).sum(axis=-1, keepdims=True)), 1e-12)  # outward (the loop runs clockwise seen from the front)
        return MeshShape(rings.reshape(-1, 3).astype(dtype, copy=False), n.reshape(-1, 3).astype(dtype, copy=False),
                         f["uv"], f["faces"])

    def shape(self, frame: Frame) -> MeshShape:
        return self._shape(frame.shapes["skin"])

    def for_mask(self, mask) -> "HeadPart":
        return HeadPart(mask)


def border_loop(uv: np.ndarray) -> np.ndarray:
    """(K,) int: the vertices on the patch's edge (u or v at 0 or 1) once around it: the
    top edge (v = 0) by rising u, the side u = 1 down, the bottom back, the side u = 0 up.

    >>> border_loop(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.5, 0]])).tolist()
    [0, 5, 1, 2, 3]
    """
    uv = np.asarray(uv, np.float64)
    u, v = uv[:, 0], uv[:, 1]
    on = (uv.min(axis=1) <= 0) | (uv.max(axis=1) >= 1)
    # perimeter coordinate: 0..1 top, 1..2 right side, 2..3 bottom, 3..4 left side
    s = np.where(v <= 0, u, np.where(u >= 1, 1 + v, np.where(v >= 1, 3 - u, 4 - v)))
    idx = np.flatnonzero(on)
    return idx[np.argsort(s[idx] % 4, kind="stable")]
