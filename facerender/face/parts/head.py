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

Per frame A and B move with the mask, and the guides under the chin and over the jaw's
ramus turn with the jaw joint by a share fading toward the throat (AU26/AU27: the skin
under the chin follows the jaw down, without folds). The neck ring is where the head ends
(under the frame of every bundled camera) and never moves.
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
VIA_BACK = (0.25, 0.8)
#: The neck's bottom ring: height, centre depth and semi-axes (x, y), mask units.
NECK_Z, NECK_Y, NECK_RX, NECK_RY = -2.5, 1.0, 0.56, 0.60
#: Where on the neck ring (alpha: 0 the throat, pi the nape) the curves from the mask's
#: lower and upper corners end.
NECK_CORNERS = (np.radians(75.0), np.radians(150.0))
#: The chin's curves: their guides' plan fractions of the way to the neck ring (the
#: others run down the neck), how far round (radians, below the lower corners) they blend
#: into the sides' curves, and each guide's share of the jaw's turn.
UNDER_JAW = (0.2, 0.42, 0.64, 0.86)
JAW_BLEND = 0.35
JAW_SHARE = (0.85, 0.6, 0.35, 0.15, 0.0, 0.0)
#: The sides' curves take a share of the jaw's turn too, fading from the lower corners up
#: to this height (the ramus, below the ear).
SIDE_JAW_SHARE = (0.7, 0.4, 0.15, 0.0, 0.0, 0.0)
SIDE_JAW_TOP = -0.45
#: Below this height the head is the neck (the guides there run down it, off the rest head).
NECK_TOP = -1.45


def _superellipsoid(p, centre, axes, e=2.0):
    q = np.abs((p - centre) / axes)
    return ((q**e).sum(axis=-1)) ** (1.0 / e) - 1.0


def smooth_min(a, b, k):
    """Polynomial smooth minimum of ``a`` and ``b`` over a blend width ``k`` (Quilez)."""
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b + (a - b) * h - k * h * (1.0 - h)


#: The rest head's pieces (mask units): a cranium (a superellipsoid: flatter sides and
#: top than an ellipsoid), a jaw (an ellipsoid) and the neck (a cylinder), fitted by least
#: squares so that the mask's border and its outward tangent lie on the rest head (the
#: curves then leave the mask and follow the head without turning: no crease beside the
#: seam) while the crown, the back of the head, the parietal sides, the mastoids and the
#: underside of the chin stay near their anthropometric places (1 cm is about 0.107).
CRANIUM = dict(centre=(0.0, 0.919, 0.109), axes=(0.951, 0.988, 1.2), e=2.904)
JAW = dict(centre=(0.0, 0.192, -0.817), axes=(0.454, 0.4, 0.8))
BLEND_JAW, BLEND_NECK = 0.5, 0.5


def head_implicit(p: np.ndarray) -> np.ndarray:
    """Approximate signed distance (negative inside, mask units) of the rest head at
    points ``p`` (..., 3): a cranium, a jaw and a neck, smoothly joined (polynomial
    smooth minimum, Quilez)."""
    ca = np.array(CRANIUM["axes"])
    cranium = _superellipsoid(p, np.array(CRANIUM["centre"]), ca, CRANIUM["e"]) * ca.min()
    ja = np.array(JAW["axes"])
    jaw = _superellipsoid(p, np.array(JAW["centre"]), ja) * ja.min()
    q = (p[..., [0, 1]] - [0.0, NECK_Y]) / [NECK_RX, NECK_RY]
    neck = (np.sqrt((q * q).sum(axis=-1)) - 1.0) * min(NECK_RX, NECK_RY)
    neck = np.maximum(neck, p[..., 2] - 0.2)  # the neck ends inside the cranium
    return smooth_min(smooth_min(cranium, jaw, BLEND_JAW), neck, BLEND_NECK)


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


def _under_jaw(A: np.ndarray, neck: np.ndarray) -> np.ndarray:
    """(GUIDES - 1, K, 3) guides from border points ``A`` back under the jaw to the neck's
    front and down it to the ring points ``neck``: straight in plan (x, y) from A toward the
    ring point, at the rest head's underside there (bisection down a vertical), then two
    points down the neck's front."""
    t = np.array(UNDER_JAW)[:, None, None]
    xy = A[None, :, :2] + t * (neck[None, :, :2] - A[None, :, :2])
    lo = np.full(xy.shape[:2], NECK_Z)
    hi = np.full(xy.shape[:2], -0.9)  # inside the jaw
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        inside = head_implicit(np.concatenate([xy, mid[..., None]], axis=-1)) < 0
        hi = np.where(inside, mid, hi)
        lo = np.where(inside, lo, mid)
    under = np.concatenate([xy, hi[..., None]], axis=-1)
    zt = under[-1, :, 2]
    down = [np.concatenate([neck[:, :2], (zt + f * (NECK_Z - zt))[:, None]], axis=1) for f in (0.3, 0.65)]
    return np.concatenate([under, np.stack(down)], axis=0)


def _onto_head(g: np.ndarray) -> np.ndarray:
    """``g`` (..., 3) moved onto the rest head along its gradient (Newton), where above
    :data:`NECK_TOP` (below it the guides run down the neck as they are)."""
    g = g.copy()
    on = g[..., 2] > NECK_TOP
    p = g[on]
    h = 1e-6
    for _ in range(30):
        f = head_implicit(p)
        grad = np.stack([(head_implicit(p + h * e) - head_implicit(p - h * e)) / (2 * h) for e in np.eye(3)], axis=-1)
        p = p - (f / np.maximum((grad * grad).sum(axis=-1), 1e-12))[:, None] * grad
    g[on] = p
    return g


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
        K = len(loop)
        # Guide points: from each border vertex's direction to its neck-ring point.
        phi = np.arctan2(A[:, 2] - c[2], A[:, 0] - c[0])  # 0 = the face's left, pi/2 = up
        # Where each curve ends on the neck ring, alpha: 0 at the throat (front), pi at the
        # nape. The chin's edge spreads over the front of the neck, the sides down its
        # sides and the top edge over its back, each as far round as its corners: the sides'
        # curves, which pass behind the ears, then end behind the jaw's (no crossing, no fold).
        corner = lambda cu, cv: np.flatnonzero((skin_uv[loop] == [cu, cv]).all(axis=1))
        phi_r = np.arctan2(A[:, 2] - c[2], np.abs(A[:, 0] - c[0]))  # -pi/2 chin .. pi/2 top, either side
        bottom = float(np.mean([phi_r[corner(u, 1.0)].mean() for u in (0.0, 1.0)]))
        top = float(np.mean([phi_r[corner(u, 0.0)].mean() for u in (0.0, 1.0)]))
        alpha = np.interp(phi_r, [-np.pi / 2, bottom, top, np.pi / 2], [0.0, NECK_CORNERS[0], NECK_CORNERS[1], np.pi])
        side = np.where(A[:, 0] - c[0] < 0, -1.0, 1.0)
        neck = np.stack([side * NECK_RX * np.sin(alpha), NECK_Y - NECK_RY * np.cos(alpha), np.full_like(alpha, NECK_Z)], 1)
        d0 = A - HEAD_CENTRE
        d0 /= np.linalg.norm(d0, axis=1, keepdims=True)
        d1 = neck - HEAD_CENTRE
        d1 /= np.linalg.norm(d1, axis=1, keepdims=True)
        # Over the back of the head, not through the face: by way of each direction turned
        # back (the crown above the forehead, behind the ear at the sides, under the chin).
        via = np.stack([np.cos(phi), np.interp(phi_r, [bottom, top], VIA_BACK), np.sin(phi)], axis=1)
        via /= np.linalg.norm(via, axis=1, keepdims=True)
        t = np.linspace(0.0, 2.0, 2 * GUIDES + 1)[2:-1:2]  # GUIDES - 1 steps, none at A
        dirs = np.concatenate([_slerp(d0, via, t[t <= 1]), _slerp(via, d1, t[t > 1] - 1)])
        dirs /= np.linalg.norm(dirs, axis=-1, keepdims=True)
        guides = _on_head(dirs.reshape(-1, 3)).reshape(dirs.shape)  # (GUIDES - 1, K, 3)
        # The chin's edge instead runs back under the jaw to the throat and down the front
        # of the neck (seen from the centre, those directions would cut through the neck);
        # its curves blend into the sides' over JAW_BLEND below the lower corners.
        under = _under_jaw(A, neck)
        w = np.clip((phi_r - (bottom - JAW_BLEND)) / JAW_BLEND, 0.0, 1.0)
        w = (w * w * (3 - 2 * w))[None, :, None]  # 0: under the jaw, 1: the sides' way
        guides = _onto_head(w * guides + (1 - w) * under)
        guides = np.concatenate([guides, neck[None]], axis=0)  # ends on the neck ring
        # how much each guide turns with the jaw (AU26/AU27): under the chin, fading to the throat
        # and over the jaw's ramus, the sides' curves below the lower corner's height band
        low = np.clip((A[:, 2] - SIDE_JAW_TOP) / (A[corner(1.0, 1.0), 2].mean() - SIDE_JAW_TOP), 0.0, 1.0)
        low = (low * low * (3 - 2 * low))[None, :, None]
        jaw_share = ((1 - w) * np.array(JAW_SHARE)[:, None, None]
                     + w * low * np.array(SIDE_JAW_SHARE)[:, None, None])[..., 0]
        jaw_share = np.concatenate([jaw_share, np.zeros((1, K))], axis=0)
        knots = knot_vector(2 + len(guides))
        tt = np.linspace(0.0, 1.0, RINGS)
        basis = basis_matrix(knots, tt)  # (RINGS, n_ctrl)
        dbasis = basis_matrix(knots, tt, derivative=1)
        i, j = np.meshgrid(np.arange(RINGS - 1), np.arange(K), indexing="ij")
        a = i * K + j
        b = i * K + (j + 1) % K
        quads = np.stack([a, b, b + K, a + K], axis=-1).reshape(-1, 4)
        v, u = np.meshgrid(tt, np.arange(K) / K, indexing="ij")
        return dict(
            loop=loop, inner=inner, guides=guides, jaw_share=jaw_share,
            jaw_cols=np.flatnonzero((jaw_share > 0).any(axis=0)),
            b_guides=basis[:, 2:].astype(np.float32), db_guides=dbasis[:, 2:].astype(np.float32),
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

    def _shape(self, skin, jaw=None) -> MeshShape:
        """The head for a skin :class:`MeshShape` of this frame (and the jaw's
        :class:`~facerender.muscles.JointPose`, which carries the skin under the chin)."""
        f = self._setup_for(skin)
        p = np.asarray(skin.positions)
        dtype = p.dtype
        A = p[f["loop"]].astype(np.float32)
        out = A - p[f["inner"]]
        out /= np.maximum(np.sqrt(np.einsum("ij,ij->i", out, out)), 1e-12)[:, None]
        B = A + np.float32(TANGENT_STEP) * out
        K = len(A)
        # Only A and B move: rings = basis[:, :2] (A, B) + the guides' fixed share.
        AB = np.stack([A, B]).reshape(2, K * 3)
        rings = (f["b_ab"] @ AB).reshape(RINGS, K, 3) + f["fixed"]
        dv = (f["db_ab"] @ AB).reshape(RINGS, K, 3) + f["fixed_dv"]
        if jaw is not None and jaw.angle != 0.0:
            cols = f["jaw_cols"]  # the curves whose guides turn with the jaw
            g = f["guides"][:, cols]
            share = f["jaw_share"][:, cols, None]
            delta = ((jaw.apply(g.reshape(-1, 3)).reshape(g.shape) - g) * share).reshape(len(g), -1).astype(np.float32)
            rings[:, cols] += (f["b_guides"] @ delta).reshape(RINGS, len(cols), 3)
            dv[:, cols] += (f["db_guides"] @ delta).reshape(RINGS, len(cols), 3)
        rings[0] = A  # exactly the skin's border: no crack
        du = np.empty_like(rings)
        du[:, 1:-1] = rings[:, 2:] - rings[:, :-2]
        du[:, 0] = rings[:, 1] - rings[:, -1]
        du[:, -1] = rings[:, 0] - rings[:, -2]
        n = np.empty_like(rings)
        n[..., 0] = du[..., 1] * dv[..., 2] - du[..., 2] * dv[..., 1]
        n[..., 1] = du[..., 2] * dv[..., 0] - du[..., 0] * dv[..., 2]
        n[..., 2] = du[..., 0] * dv[..., 1] - du[..., 1] * dv[..., 0]
        n /= np.maximum(np.sqrt(np.einsum("...i,...i->...", n, n)), 1e-12)[..., None]  # outward (the loop runs clockwise seen from the front)
        return MeshShape(rings.reshape(-1, 3).astype(dtype, copy=False), n.reshape(-1, 3).astype(dtype, copy=False),
                         f["uv"], f["faces"])

    def shape(self, frame: Frame) -> MeshShape:
        return self._shape(frame.shapes["skin"], (getattr(frame, "joints", None) or {}).get("jaw"))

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
