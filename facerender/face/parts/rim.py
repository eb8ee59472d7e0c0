"""What lies at an opening's rim: the skin mesh's own edge round it, and surfaces tied to it.

**The skin's edge as a loop** (:func:`hole_loop`, :func:`boundary_loops`): a part that continues the skin at an opening (the lids at the eyes) takes this loop from
the skin's shape of each frame, so the two meet without a crack on any tessellation
(uniform or adaptive): the loop is found from the mesh's topology (the edges only one
triangle uses) and computed once per tessellation.

**Rim surfaces** (:class:`RimSurface`: the lips on the mouth's rim, the alar rims on the
nostrils'): a patch ``X(s, w)`` hung on a trimming curve of the mask (SPEC.md section 9:
"their own patches tied to the mask with C0"). ``s`` runs along the rim, ``w`` across the
surface from the rim (w = 0) inward. Across, it is a clamped cubic B-spline (The NURBS
Book A3.1) of control points given in the rim's moving frame,

    Q_0(s) = rim(s)                                      (this frame's mask: C0, exactly)
    Q_k(s) = rim(s) + a_k(s) T(s) + b_k(s) D(s) + c_k(s) N(s),   k >= 1

with T along the rim, N the skin's outward normal there and D = across the rim into the
opening. The offsets (a, b, c) are fixed per mask (sculpted at rest, then
:meth:`RimSurface.fit`); the frame moves with the skin, so every AU that moves the mask
round the opening carries, stretches and turns the surface with it. The rim is the
trimming curve itself, evaluated on the frame's control points, so it meets the skin on
any tessellation (the skin's edge is that curve's samples: chords of one curve).

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
layout         (G, S, ...): G groups of S samples along the rim (the lips: upper,
               lower), then W across
=============  ==============================================================
"""

from __future__ import annotations

import numpy as np

from ...skin.bspline import basis_matrix, knot_vector
from ...skin.tessellate import surface_basis
from ...skin.trim import curve_points, curve_tangents, point_in_polygon

__all__ = ["boundary_loops", "hole_loop", "RimSurface", "rim_frames", "cross"]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` over the last axis (3): ``np.cross`` without its axis shuffling, which
    costs more than the products on arrays this small."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def rim_frames(R, dR, Su, Sv, side):
    """Unit T (along s), D (into the opening: ``side * N x T``) and N (the skin's outward
    normal, ``S_v x S_u`` as :meth:`~facerender.skin.tessellate.SkinMesh.evaluate`'s), all
    (G, S, 3), from the rim ``R``, its derivative along s ``dR`` and the surface's partials."""
    N = cross(Sv, Su)
    N /= np.maximum(np.sqrt((N * N).sum(-1, keepdims=True)), 1e-300)
    T = dR - (dR * N).sum(-1, keepdims=True) * N
    T /= np.maximum(np.sqrt((T * T).sum(-1, keepdims=True)), 1e-300)
    D = np.asarray(side, np.float64).reshape(-1, 1, 1) * cross(N, T)
    return T, D, N


class RimSurface:
    """The rim frames and the profile across, on one trimming curve of a mask.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    hole : facerender.skin.TrimCurve
    t : (G, S) float64
        The curve parameters of the samples along the rim, per group.
    along : (G,) float
        +1 where s runs with the curve's t, -1 where against it.
    side : (G,) float
        +1 or -1: the sign that makes ``side * N x T`` point into the opening.
    profile : int
        Control points across (K).
    across : int
        Samples across (W).
    """

    def __init__(self, mask, hole, t, along, side, profile: int, across: int):
        t = np.asarray(t, np.float64)
        self.shape = t.shape
        uv = curve_points(hole.points, t.ravel(), hole.order)
        duv = curve_tangents(hole.points, t.ravel(), hole.order).reshape(*t.shape, 2)
        self._duv = duv * np.asarray(along, np.float64).reshape(-1, 1, 1)
        self._side = np.asarray(side, np.float64)
        # the rims' basis rows (surface, d/du, d/dv) stacked, dense on the columns they
        # use: one small product a frame
        stacked = np.vstack([m.toarray() for m in surface_basis(mask, uv)])
        self._cols = np.flatnonzero(np.abs(stacked).sum(axis=0))
        self._basis = np.ascontiguousarray(stacked[:, self._cols])
        self.w = np.linspace(0.0, 1.0, across)
        self.Nw = basis_matrix(knot_vector(profile), self.w)  # (W, K)
        self.offsets = np.zeros((*t.shape, profile, 3))

    def frames(self, control_points):
        """(R, T, D, N), each (G, S, 3): the rim and its frame on ``control_points``
        ((R, C, 3) or flat (R*C, 3))."""
        flat = np.asarray(control_points, np.float64).reshape(-1, 3)[self._cols]
        R, Su, Sv = (self._basis @ flat).reshape(3, *self.shape, 3)
        dR = Su * self._duv[..., :1] + Sv * self._duv[..., 1:]
        return (R, *rim_frames(R, dR, Su, Sv, self._side))

    def fit(self, Q: np.ndarray, frames) -> None:
        """Take the control points ``Q`` (G, S, K, 3), sculpted on the rest mask whose
        ``frames`` are given, as the offsets in the rim's frame (Q_0 is the rim itself)."""
        R, T, D, N = frames
        rel = Q - R[:, :, None]
        self.offsets = np.stack([(rel * T[:, :, None]).sum(-1), (rel * D[:, :, None]).sum(-1),
                                 (rel * N[:, :, None]).sum(-1)], axis=-1)
        self.offsets[:, :, 0] = 0.0

    def controls(self, frames) -> np.ndarray:
        """(G, S, K, 3): the control points across on a frame's rim."""
        R, T, D, N = frames
        o = self.offsets
        return R[:, :, None] + o[..., :1] * T[:, :, None] + o[..., 1:2] * D[:, :, None] + o[..., 2:] * N[:, :, None]

    def surface(self, frames) -> np.ndarray:
        """(G, S, W, 3): the surface on a frame's rim."""
        return self.curve(self.controls(frames))

    def curve(self, Q: np.ndarray) -> np.ndarray:
        """(G, S, W, 3): the profiles across of control points ``Q`` (G, S, K, 3)."""
        return np.matmul(self.Nw, Q)


def boundary_loops(faces: np.ndarray) -> list[np.ndarray]:
    """Every closed loop of boundary edges of a triangle mesh, each (K,) int64 in the
    direction the triangles' winding gives it.

    >>> [loop.tolist() for loop in boundary_loops(np.array([[0, 1, 2], [0, 2, 3]]))]
    [[0, 1, 2, 3]]
    """
    f = np.asarray(faces, np.int64)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    n = int(f.max()) + 1
    key = np.minimum(e[:, 0], e[:, 1]) * n + np.maximum(e[:, 0], e[:, 1])
    _, inv, counts = np.unique(key, return_inverse=True, return_counts=True)
    b = e[counts[inv] == 1]
    nxt = dict(zip(b[:, 0].tolist(), b[:, 1].tolist()))
    loops, seen = [], set()
    for start in b[:, 0].tolist():
        if start in seen:
            continue
        loop, v = [], start
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = nxt[v]
        loops.append(np.array(loop, np.int64))
    return loops


def hole_loop(uv: np.ndarray, faces: np.ndarray, hole) -> np.ndarray:
    """(K,) int64: the vertices of a skin mesh on the edge of ``hole`` (a TrimCurve), in
    order around it.

    Raises
    ------
    ValueError
        The mesh has no boundary loop around that opening.
    """
    outline = curve_points(hole.points, np.linspace(0.0, 1.0, 128, endpoint=False), hole.order)
    uv = np.asarray(uv, np.float64)
    lo, hi = outline.min(axis=0) - 0.01, outline.max(axis=0) + 0.01
    for loop in boundary_loops(faces):
        p = uv[loop]
        if (len(loop) >= 3 and np.all((p >= lo) & (p <= hi))
                and point_in_polygon(p.mean(axis=0)[None], outline)[0]):
            return loop
    raise ValueError(f"the skin mesh has no edge around the opening {hole.name!r}")
