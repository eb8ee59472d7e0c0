"""How close the parts that must never touch come to each other, in one frame: the lids
(and the caruncle and tear line in the eye's corner) to their globe, and the lips to the
teeth's crowns. The lids' and the lips' collision constraints
(:func:`~facerender.face.parts.lids.clear_of_globe`, the rho clamp in
:meth:`~facerender.face.parts.lids.LidPart.shape`,
:func:`~facerender.face.parts.lips.keep_off_teeth`) act on vertices; this module measures
whole triangles, so a triangle that cut a globe or a crown between its vertices counts.

- **A lid and its globe** (:func:`sphere_clearance`): the exact distance from the globe's
  centre to the nearest point of every triangle (the projection into the triangle where
  it falls inside, else the nearest point of its edges; Ericson, *Real-Time Collision
  Detection* 5.1.5), less the radius. A sphere is cut by a triangle exactly when that is
  negative.
- **The lips and a crown** (:func:`crown_clearance`): a crown is a rounded box, the points
  within its rounding radius ``r`` of an inner box, so a triangle's least clearance from
  it is its distance from the inner box less ``r``. Two disjoint convex polytopes are
  nearest at a vertex of one and the other or at an edge of each, so that distance is
  the least of the triangle's corners to the box, the box's corners to the triangle and
  every edge to every edge (exact, no iteration); the plane through the nearest pair,
  which the box lies behind, certifies it: no point of the triangle lies nearer the box
  than the triangle's least height over it. The value reported is that height (a lower
  bound, equal to the distance to rounding when they are apart: it never says a lip is
  clear when it is not), the pair's distance an upper bound beside it.

Both first screen the triangles with cheap bounds (a triangle lies within its
bounding sphere; a signed distance changes no faster than the point moves), and measure
exactly only those that could hold the least clearance.

>>> from facerender.face import Face
>>> from facerender.files.rig import load_rig
>>> face = Face(load_rig(), density=2000)
>>> c = least(frame_clearances(face, face.shape("43")))
>>> c.value > 0, c.part in ("lid_l", "lid_r", "caruncle_l", "caruncle_r", "tearline_l", "tearline_r", "lips")
(True, True)

Notes
-----
=============  ==============================================================
quantity       unit / convention
=============  ==============================================================
clearance      mask units; the least distance from a triangle to the solid,
               negative where the triangle reaches into it
=============  ==============================================================
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .parts.base import Frame
from .parts.jaw import jaw_motion

__all__ = ["Clearance", "sphere_clearance", "crown_clearance", "lid_clearances", "lip_clearances",
           "frame_clearances", "least", "closest_on_triangles", "sweep", "lid_sweep_aus", "mouth_sweep_aus",
           "sweep_clearance", "AROUND_GLOBE", "NEAR", "MOUTH_AUS", "LEVELS"]

#: The parts round each globe that must keep out of it (``{part}_{side}`` against ``eye_{side}``).
AROUND_GLOBE = ("lid", "caruncle", "tearline")
#: How far from a crown :func:`crown_clearance` measures: triangles further than this from
#: every crown count as this far (mask units; the lips keep 0.005 off the crowns).
NEAR = 0.02

#: The mouth's Action Units the lips' sweep takes (those the rig has): the lips' and the jaw's.
MOUTH_AUS = ("AU18", "AU22", "AU23", "AU24", "AU25", "AU26", "AU27", "AU28")
#: The FACS intensities a sweep takes.
LEVELS = "ABCDE"


@dataclass(frozen=True)
class Clearance:
    """The least clearance of one part from one solid in a frame.

    Attributes
    ----------
    part : str
        The part measured (``"lid_l"``, ``"lips"``).
    against : str
        What it keeps off (``"eye_l"``, ``"teeth_upper"``).
    value : float
        The least distance of the part's triangles from the solid (mask units; negative:
        a triangle reaches into it). For a globe exact; for the crowns a lower bound.
    triangle : int
        The triangle (row of the part's faces) where it is least; -1 when none came within
        the measuring range.
    upper : float
        A distance actually attained there (equal to ``value`` for a globe; for the crowns
        the nearest pair of points found: the true least lies in [value, upper]).
    """

    part: str
    against: str
    value: float
    triangle: int = -1
    upper: float = None

    def __str__(self) -> str:
        return f"{self.part} from {self.against}: {self.value:.5f}"


# -- the geometry -------------------------------------------------------------------------
def closest_on_triangles(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(N, 3): the nearest point of triangle ``(a[i], b[i], c[i])`` to ``p[i]`` (all (N, 3),
    or ``p`` (3,) for one point against every triangle): the projection onto the
    triangle's plane where it falls inside, else the nearest point of its three edges
    (a degenerate triangle is its edges).

    >>> t = [np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]])]
    >>> closest_on_triangles(np.array([0.25, 0.25, 2.0]), *t).tolist(), closest_on_triangles(np.array([2.0, 2.0, 0.0]), *t).tolist()
    ([[0.25, 0.25, 0.0]], [[0.5, 0.5, 0.0]])
    """
    p = np.broadcast_to(np.asarray(p, np.float64), a.shape)
    ab, ac = b - a, c - a
    ap, bp, cp = p - a, p - b, p - c
    d1, d2 = _dot(ab, ap), _dot(ac, ap)
    d3, d4 = _dot(ab, bp), _dot(ac, bp)
    d5, d6 = _dot(ab, cp), _dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = va + vb + vc
    inside = (va >= 0) & (vb >= 0) & (vc >= 0) & (denom > 0)
    best = _on_segment(p, a, ab)
    bc = c - b
    for q in (_on_segment(p, a, ac), _on_segment(p, b, bc)):
        nearer = _dot(q - p, q - p) < _dot(best - p, best - p)
        best = np.where(nearer[:, None], q, best)
    if inside.any():
        safe = np.where(inside, denom, 1.0)
        q = a + ab * (vb / safe)[:, None] + ac * (vc / safe)[:, None]
        best = np.where(inside[:, None], q, best)
    return best


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1] + u[:, 2] * v[:, 2]


def _on_segment(p, a, d):
    """The nearest point to ``p`` of the segments ``a + t d``, t in [0, 1] (N, 3)."""
    dd = _dot(d, d)
    t = np.clip(_dot(p - a, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    return a + d * t[:, None]


def _corners(positions, faces):
    p = np.asarray(positions, np.float64)
    f = np.asarray(faces)
    return p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]


def _bounding_spheres(a, b, c):
    """Each triangle's centroid and the radius round it that holds the triangle."""
    m = (a + b + c) / 3.0
    rho = np.sqrt(np.max([_dot(v - m, v - m) for v in (a, b, c)], axis=0))
    return m, rho


def sphere_clearance(positions: np.ndarray, faces: np.ndarray, centre, radius: float) -> tuple[float, int]:
    """(least clearance, its triangle): the least distance from the sphere's ``centre`` to
    any triangle of the mesh, less ``radius``; exact. The nearest point of a mesh lies
    inside a triangle (where the centre's projection onto its plane falls inside it) or on
    an edge: the least of the inside projections' distances and every edge's (each once).

    >>> tri = np.array([[-1.0, 0.5, -1.0], [1.0, 0.5, -1.0], [0.0, 0.5, 1.0]])
    >>> sphere_clearance(tri, np.array([[0, 1, 2]]), np.zeros(3), 0.4)  # vertices 1.1 away, the face 0.5
    (0.09999999999999998, 0)
    """
    p = np.asarray(centre, np.float64)[None]
    v = np.asarray(positions, np.float64)
    f = np.asarray(faces)
    if not len(f):
        return np.inf, -1
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    e0, e1, w = b - a, c - a, p - a
    d00, d01, d11, d20, d21 = _dot(e0, e0), _dot(e0, e1), _dot(e1, e1), _dot(w, e0), _dot(w, e1)
    denom = d00 * d11 - d01 * d01
    ok = denom > 0
    safe = np.where(ok, denom, 1.0)
    beta, gamma = (d11 * d20 - d01 * d21) / safe, (d00 * d21 - d01 * d20) / safe
    inside = np.flatnonzero(ok & (beta >= 0) & (gamma >= 0) & (beta + gamma <= 1))
    best, where = np.inf, -1
    if len(inside):
        q = w[inside] - e0[inside] * beta[inside, None] - e1[inside] * gamma[inside, None]
        d = _dot(q, q)
        i = int(np.argmin(d))
        best, where = float(d[i]), int(inside[i])
    start, end, owner = _edges(f)
    q = _on_segment(p, v[start], v[end] - v[start]) - p
    d = _dot(q, q)
    i = int(np.argmin(d))
    if d[i] < best:
        best, where = float(d[i]), int(owner[i])
    return float(np.sqrt(best)) - float(radius), where


_EDGE_CACHE: dict = {}


def _edges(faces: np.ndarray):
    """(start, end, triangle) (E,) each: every edge of a mesh once, and a triangle it
    bounds; kept for the last few face arrays (a part's faces are fixed per topology)."""
    hit = _EDGE_CACHE.get(id(faces))
    if hit is not None and hit[0] is faces:
        return hit[1]
    pairs = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    owner = np.tile(np.arange(len(faces)), 3)
    key = np.sort(pairs, axis=1)
    _, first = np.unique(key, axis=0, return_index=True)
    out = (key[first, 0], key[first, 1], owner[first])
    if len(_EDGE_CACHE) >= 16:
        _EDGE_CACHE.clear()
    _EDGE_CACHE[id(faces)] = (faces, out)
    return out


def crown_clearance(positions: np.ndarray, faces: np.ndarray, dentition, which: str, jaw=None,
                    near: float = NEAR) -> tuple[float, float, int]:
    """(lower bound, upper bound, triangle): the least clearance of a mesh's triangles from
    the crowns of one set of ``dentition`` ("upper", or "lower" moved by ``jaw`` = (R, t);
    :class:`~facerender.face.parts.teeth.Dentition`), capped at ``near`` (both bounds are
    ``near`` and the triangle -1 when no triangle comes that close).

    Per triangle and crown within reach: the distance from the crown's inner box (the
    rounded box less its rounding), less the rounding (:func:`_triangle_box`).
    """
    a, b, c = _corners(positions, faces)
    if jaw is not None:  # into the jaw's rest pose, where the lower set is built
        R, t = jaw
        a, b, c = ((v - t) @ R for v in (a, b, c))
    return _crown_clearance(a, b, c, dentition, which, near)


def _crown_clearance(a, b, c, dentition, which, near):
    """:func:`crown_clearance` of the triangles (a, b, c) (F, 3) each, in the set's frame."""
    centres, frames, half, rounding, _, _ = dentition._stack(which)
    m, rho = _bounding_spheres(a, b, c)
    # the set's box first (the crowns' corners'), then crown by crown (their bounding spheres)
    box = centres[:, None] + np.einsum("kij,cj->kci", frames, _CORNERS) * half[:, None]
    lo, hi = box.min(axis=(0, 1)) - near, box.max(axis=(0, 1)) + near
    some = np.flatnonzero(((m + rho[:, None] >= lo) & (m - rho[:, None] <= hi)).all(axis=1))
    reach = np.sqrt((half * half).sum(axis=1))  # a crown lies within its box's corner
    ms = m[some]
    d2 = (ms * ms).sum(axis=1)[:, None] + (centres * centres).sum(axis=1)[None] - 2.0 * ms @ centres.T
    tri, k = np.nonzero(d2 < (rho[some][:, None] + reach[None] + near) ** 2)
    tri = some[tri]
    if not len(tri):
        return near, near, -1
    # in each crown's own frame (columns: along, labial, root), centred on it
    F, origin = frames[k], centres[k]

    def to_local(v):
        d = v[tri] - origin
        return d[:, 0, None] * F[:, 0] + d[:, 1, None] * F[:, 1] + d[:, 2, None] * F[:, 2]

    inner, r = half[k] - rounding[k][:, None], rounding[k]
    M = to_local(m)
    corners = [to_local(v) for v in (a, b, c)]
    out = np.maximum(np.abs(M) - inner, 0.0)
    dist = np.sqrt(_dot(out, out))
    # screen: the centroid's clearance is one the triangle attains; and the distance from
    # a convex solid is a convex function, so over the triangle it is nowhere below its
    # tangent plane at the centroid (nor, as it changes no faster than the point, below
    # the centroid's less the bounding radius)
    upper = dist - r
    g = out * np.sign(M) / np.where(dist > 0, dist, 1.0)[:, None]
    tangent = np.min([_dot(v - M, g) for v in corners], axis=0)
    lower = np.where(dist > 0, upper + np.maximum(tangent, -rho[tri]), -np.inf)
    live = np.flatnonzero(lower < min(float(upper.min()), near))
    if len(live):
        lo, hi = _triangle_box(*(v[live] for v in corners), inner[live])
        lower[live] = lo - r[live]
        upper[live] = np.minimum(upper[live], hi - r[live])
    i = int(np.argmin(lower))
    if lower[i] >= near:
        return near, near, -1
    return float(lower[i]), float(min(upper.min(), near)), int(tri[i])


def _box_distance(p: np.ndarray, inner: np.ndarray) -> np.ndarray:
    """(N,): distance of ``p`` from the boxes |x_i| <= inner_i (0 inside)."""
    q = np.maximum(np.abs(p) - inner, 0.0)
    return np.sqrt(_dot(q, q))


def _segments(p1, d1, p2, d2):
    """The nearest points of the segments ``p1 + s d1`` and ``p2 + t d2`` (s, t in [0, 1];
    (N, 3) each, either may be a point; Ericson 5.1.9)."""
    r = p1 - p2
    a, e, f = _dot(d1, d1), _dot(d2, d2), _dot(d2, r)
    c, b = _dot(d1, r), _dot(d1, d2)
    one = lambda x: np.where(x > 0, x, 1.0)
    denom = a * e - b * b
    s = np.where((a > 0) & (e > 0) & (denom > 0), np.clip((b * f - c * e) / one(denom), 0.0, 1.0), 0.0)
    s = np.where((a > 0) & (e <= 0), np.clip(-c / one(a), 0.0, 1.0), s)
    t = np.where(e > 0, (b * s + f) / one(e), 0.0)
    # t outside [0, 1]: clamp it and take s anew for it
    s = np.where((t < 0) & (a > 0), np.clip(-c / one(a), 0.0, 1.0), s)
    s = np.where((t > 1) & (a > 0), np.clip((b - c) / one(a), 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    return p1 + d1 * s[:, None], p2 + d2 * t[:, None]


#: The corners of the unit box (8, 3), and its edges as (corner, direction) pairs (12).
_CORNERS = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
_EDGE_STARTS = np.array([c for i in range(3) for c in _CORNERS if c[i] < 0])
_EDGE_AXES = np.array([2.0 * np.eye(3)[i] for i in range(3) for c in _CORNERS if c[i] < 0])


def _triangle_box(A, B, C, inner):
    """(lower, upper) (N,): the distance between each triangle and its box (|y_i| <=
    inner_i), exactly: two disjoint convex polytopes are nearest at a vertex of one and
    the other, or at an edge of each. So the nearest of: the triangle's corners to the box,
    the box's corners to the triangle, every edge of the one to every edge of the other.
    Lower: the triangle's least height over the plane through that pair's box point,
    normal to it, which the box lies behind (equal to the distance when they are disjoint;
    0 or less when they meet)."""
    n = len(A)
    # the triangle's corners to the box (3, N, 3)
    X1 = np.stack([A, B, C])
    Y1 = np.clip(X1, -inner, inner)
    # the box's corners to the triangle (8, N, 3)
    Y2 = _CORNERS[:, None, :] * inner[None]
    rep = lambda v, k: np.broadcast_to(v, (k, n, 3)).reshape(-1, 3)
    X2 = closest_on_triangles(Y2.reshape(-1, 3), rep(A, 8), rep(B, 8), rep(C, 8)).reshape(8, n, 3)
    # every edge to every edge (3 x 12, N, 3)
    P = np.stack([A, B, C])
    Dt = np.stack([B - A, C - B, A - C])
    Q = _EDGE_STARTS[:, None, :] * inner[None]
    Db = _EDGE_AXES[:, None, :] * inner[None]
    shape = (3, 12, n, 3)
    X3, Y3 = _segments(*(np.broadcast_to(v, shape).reshape(-1, 3) for v in
                         (P[:, None], Dt[:, None], Q[None], Db[None])))
    X = np.concatenate([X1, X2, X3.reshape(36, n, 3)])
    Y = np.concatenate([Y1, Y2, Y3.reshape(36, n, 3)])
    G = X - Y
    D = np.sqrt((G * G).sum(axis=-1))
    best = np.argmin(D, axis=0)
    rows = np.arange(n)
    g, upper = G[best, rows], D[best, rows]
    normal = g / np.where(upper > 0, upper, 1.0)[:, None]
    support = (np.abs(normal) * inner).sum(axis=1)
    height = np.min([_dot(v, normal) for v in (A, B, C)], axis=0) - support
    lower = np.where(upper > 0, np.minimum(height, upper), 0.0)
    return lower, upper


# -- a frame of a face ---------------------------------------------------------------------
def lid_clearances(shape) -> list[Clearance]:
    """Every lid, caruncle and tear line of a :class:`~facerender.face.FaceShape` against
    its globe (``lid_l`` against ``eye_l``: :data:`AROUND_GLOBE`), exact."""
    out = []
    for name, globe in shape.parts.items():
        if not name.startswith("eye_") or not hasattr(globe, "radius"):
            continue
        side = name[len("eye_"):]
        for part in AROUND_GLOBE:
            mesh = shape.parts.get(f"{part}_{side}")
            if mesh is None:
                continue
            value, tri = sphere_clearance(mesh.positions, mesh.faces, globe.center, globe.radius)
            out.append(Clearance(f"{part}_{side}", name, value, tri, value))
    return out


def lip_clearances(face, shape, near: float = NEAR) -> list[Clearance]:
    """The lips of a :class:`~facerender.face.FaceShape` of ``face`` against both sets of
    crowns (the lower moved by the jaw of the shape's pose), a lower bound each; none for
    a face without lips."""
    try:
        lips = face.part("lips")
    except KeyError:
        return []
    mesh = shape.parts["lips"]
    dent = lips.dentition
    frame = Frame(shape.pose, shape.control_points, {}, face.rig.joints(shape.pose) if hasattr(face.rig, "joints") else {})
    R, t = jaw_motion(frame, face.mask.control_points)
    corners = _corners(mesh.positions, mesh.faces)
    out = []
    for which, (a, b, c) in (("upper", corners), ("lower", [(v - t) @ R for v in corners])):
        lo, hi, tri = _crown_clearance(a, b, c, dent, which, near)
        out.append(Clearance("lips", f"teeth_{which}", lo, tri, hi))
    return out


def frame_clearances(face, shape) -> list[Clearance]:
    """:func:`lid_clearances` and :func:`lip_clearances` of one shape of ``face``."""
    return lid_clearances(shape) + lip_clearances(face, shape)


def least(clearances) -> Clearance:
    """The least of some :class:`Clearance` values (by ``value``)."""
    return min(clearances, key=lambda c: c.value)


# -- the sweeps ----------------------------------------------------------------------------
def lid_sweep_aus(rig) -> list[str]:
    """The rig's AUs that move the lids or turn the globes
    (:data:`~facerender.face.parts.eyerig.LID_ACTIONS`, ``GAZE_ACTIONS``), in its order."""
    from .parts.eyerig import GAZE_ACTIONS, LID_ACTIONS

    return [n for n in rig.au_names() if n in LID_ACTIONS or n in GAZE_ACTIONS]


def mouth_sweep_aus(rig) -> list[str]:
    """The rig's lip and jaw AUs (:data:`MOUTH_AUS`)."""
    names = set(rig.au_names())
    return [n for n in MOUTH_AUS if n in names]


def sweep(aus, levels: str = LEVELS, grid: bool = False) -> list[str]:
    """FACS expressions: every AU of ``aus`` alone at every level, and every pair of them
    at every level together (``"43C+61C"``) and crossed at the extremes (A with E, E with
    A); with ``grid``, every pair at every combination of levels.

    >>> sweep(["AU5", "AU61"], "AE")
    ['5A', '5E', '61A', '61E', '5A+61A', '5E+61E', '5A+61E', '5E+61A']
    >>> len(sweep(["AU5", "AU61", "AU43"], grid=True))
    90
    """
    names = [a[2:] if a.upper().startswith("AU") else a for a in aus]
    if grid:
        pairs = [(x, y) for x in levels for y in levels]
    else:
        pairs = [(k, k) for k in levels] + ([(levels[0], levels[-1]), (levels[-1], levels[0])] if len(levels) > 1 else [])
    out = [f"{n}{k}" for n in names for k in levels]
    out += [f"{a}{ka}+{b}{kb}" for a, b in itertools.combinations(names, 2) for ka, kb in pairs]
    return out


def sweep_clearance(face, poses, measure) -> tuple[Clearance, str, list]:
    """(the least clearance, the pose where, every pose's least): ``measure(shape)`` (a list
    of :class:`Clearance`, :func:`lid_clearances` or ``lambda s: lip_clearances(face, s)``)
    over ``face.shape`` of every pose of ``poses``."""
    worst, where, each = None, None, []
    for expr in poses:
        c = least(measure(face.shape(expr)))
        each.append(c)
        if worst is None or c.value < worst.value:
            worst, where = c, expr
    return worst, where, each
