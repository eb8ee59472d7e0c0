"""Teeth and gums: separate objects (thesis 7.6: "the eye globes and teeth are best
represented by separate polygonal objects"), the upper set fixed to the skull, the lower
riding the jaw (:mod:`facerender.face.parts.jaw`).

The dentition is built from the rest mask's mouth (:func:`dentition_for`): the dental arch
is an ellipse in the occlusal plane whose front lies :data:`LIP_DEPTH` behind the upper
lip's vermilion border and whose width follows the mouth corners, so a conformed mask
(``facerender mask``) gets teeth of its own proportions. Each crown is a *rounded box*
(a box of half extents ``h`` with edges rounded by ``r``) along the arch, the incisors
proclined. A rounded box has an exact signed distance (Quilez, "distance functions"):
``|max(q, 0)| + min(max(q), 0) - r`` with ``q = |p| - (h - r)`` in the tooth's frame, so
the lips' collision constraint (:mod:`facerender.face.parts.lips`) measures against the
very solids the meshes are cut from; each mesh is its solid's surface sampled along rays
from the centre (a convex solid: its triangles lie inside it, so a point outside the
solid is outside the mesh).

Notes
-----
==============  ==============================================================
quantity        unit / convention
==============  ==============================================================
positions       mask units; x = face's left, y = depth (+y into the head), z = up
Tooth.frame     (3, 3) columns: along the arch (toward -x at the front), labial
                (out of the mouth), occlusal-to-root (up for the upper set)
widths          mesio-distal crown widths of one side, centre to back, in mm,
                scaled by :data:`MM` (mask units per millimetre) and the arch
==============  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import MeshShape
from .base import Frame, Part
from .jaw import jaw_motion

__all__ = ["Tooth", "Dentition", "dentition_for", "TeethPart", "GumsPart", "rounded_box_distance", "MM",
           "LIP_DEPTH"]

#: Mask units per millimetre: S_IOD (0.686) over the canonical face's 63 mm inter-ocular distance.
MM = 0.0109
#: How far the upper incisors' labial faces lie behind the vermilion border at the midline.
LIP_DEPTH = 0.13
#: The arch's depth from the incisors to the ellipse's centre (the widest, at the molars).
ARCH_DEPTH = 0.36
#: The arch's half width at the molars, in mouth half widths (corner x).
ARCH_WIDTH = 1.2
#: The lower incisors stand this far behind the upper's lingual faces (overjet's gap).
OVERJET_GAP = 0.004
#: How far the incisors and canines overlap vertically (overbite), mask units.
OVERBITE = 0.022
#: Per tooth, one side, from the midline back: (name, width, labio-lingual depth, crown
#: height) in mm and the proclination in degrees. Upper, then lower.
UPPER = (("incisor1", 8.5, 3.6, 10.5, 16), ("incisor2", 6.5, 3.4, 9.0, 14), ("canine", 7.5, 5.5, 10.0, 0),
         ("premolar1", 7.0, 8.0, 8.0, 0), ("premolar2", 6.5, 8.0, 7.5, 0), ("molar1", 10.0, 9.5, 7.0, 0),
         ("molar2", 9.0, 9.0, 6.5, 0))
LOWER = (("incisor1", 5.5, 3.4, 9.0, 10), ("incisor2", 6.0, 3.4, 9.5, 8), ("canine", 7.0, 5.5, 11.0, 0),
         ("premolar1", 7.0, 7.0, 8.0, 0), ("premolar2", 7.0, 7.5, 8.0, 0), ("molar1", 11.0, 9.5, 7.5, 0),
         ("molar2", 10.5, 9.0, 7.0, 0))
#: How far from a crown's bounding sphere :meth:`Dentition.distance` still measures.
NEAR = 0.05
#: The envelope round a set (:meth:`Dentition.envelope`): angular bins, and how many
#: neighbours either side each bin takes in.
ENVELOPE_BINS, ENVELOPE_SPREAD = 720, 2
#: Rounding radius of a crown's edges, as a fraction of its smallest half extent.
ROUNDING = 0.55
#: Mesh resolution of one crown (rings from pole to pole, segments round), and of a gum.
CROWN_RINGS, CROWN_SEGMENTS = 10, 16
GUM_ALONG, GUM_ACROSS = 96, 9


@dataclass(frozen=True, eq=False)
class Tooth:
    """One crown: a rounded box.

    Attributes
    ----------
    name : str
        ``"upper_incisor1_l"``.
    centre : (3,) float64
    frame : (3, 3) float64
        Orthonormal columns: along the arch, labial, toward the root.
    half : (3,) float64
        Half extents along those axes.
    radius : float
        Edge rounding, < min(half).
    """

    name: str
    centre: np.ndarray
    frame: np.ndarray
    half: np.ndarray
    radius: float


def rounded_box_distance(local: np.ndarray, half: np.ndarray, radius):
    """Signed distance (negative inside) and its unit gradient, for points ``local``
    (..., 3) in a rounded box's frame (half extents ``half`` (..., 3), rounding ``radius``).

    >>> d, g = rounded_box_distance(np.array([[0.0, 0.0, 2.0]]), np.array([1.0, 1.0, 1.0]), 0.2)
    >>> round(float(d[0]), 9), g[0].tolist()
    (1.0, [0.0, 0.0, 1.0])
    """
    inner = np.asarray(half) - np.asarray(radius)[..., None]
    q = np.abs(local) - inner
    pos = np.maximum(q, 0.0)
    out = np.sqrt((pos * pos).sum(axis=-1))
    qmax = q.max(axis=-1)
    d = out + np.minimum(qmax, 0.0) - radius
    axis = np.argmax(q, axis=-1)
    face = np.zeros_like(q)
    np.put_along_axis(face, axis[..., None], 1.0, axis=-1)
    g = np.where((out > 0)[..., None], pos / np.maximum(out, 1e-300)[..., None], face) * np.sign(local + 1e-300)
    return d, g


@dataclass(frozen=True, eq=False)
class Dentition:
    """Both sets of teeth at rest, and the arch they stand on.

    Attributes
    ----------
    upper, lower : tuple of Tooth
        The lower set in the jaw's rest pose (a frame moves it by :func:`jaw_motion`).
    arch : dict
        ``{"upper": (W, y_c, D, z_cervical(sigma)), ...}``: the ellipses (half width W,
        centre depth y_c, depth D from the front) and the gum lines, for the gums.
    occlusal : float
        Height of the occlusal plane.
    """

    upper: tuple
    lower: tuple
    arch: dict
    occlusal: float

    def teeth(self, which: str) -> tuple:
        return self.upper if which == "upper" else self.lower

    def _stack(self, which):
        """The set as arrays: centres (T, 3), frames (T, 3, 3), half extents (T, 3), radii
        (T,), bounding-sphere radii grown by :data:`NEAR` (T,), and the box round those."""
        key = f"_stack_{which}"
        if key not in self.__dict__:
            teeth = self.teeth(which)
            c = np.array([t.centre for t in teeth])
            h = np.array([t.half for t in teeth])
            reach = np.sqrt((h * h).sum(axis=1)) + NEAR
            box = np.stack([(c - reach[:, None]).min(axis=0), (c + reach[:, None]).max(axis=0)])
            self.__dict__[key] = (c, np.array([t.frame for t in teeth]), h, np.array([t.radius for t in teeth]),
                                  reach, box)
        return self.__dict__[key]

    def distance(self, points: np.ndarray, which: str, jaw=None, nearest: bool = False, near: float = None):
        """Signed distance of ``points`` (M, 3) to the nearest crown of the ``which`` set
        ("upper" or "lower", the latter moved by ``jaw`` = (R, t)), and its unit gradient
        (M, 3). Far points (beyond every crown's bounding sphere by ``near``, default
        :data:`NEAR`) get +inf.
        With ``nearest``, also the (M,) index of the nearest crown (-1 for far points)."""
        c, F, h, r, reach, box = self._stack(which)
        if near is not None:  # a tighter reach than the one precomputed
            reach = reach - NEAR + near
            box = np.stack([box[0] + (NEAR - near), box[1] - (NEAR - near)])
        p = np.asarray(points, np.float64)
        if jaw is not None:
            R, t = jaw
            p = (p - t) @ R  # into the jaw's rest pose: R^T (p - t)
        dist = np.full(len(p), np.inf)
        grad = np.zeros_like(p)
        which_crown = np.full(len(p), -1)
        inside = np.flatnonzero(((p >= box[0]) & (p <= box[1])).all(axis=1))
        if len(inside):
            q = p[inside]
            d2 = (q * q).sum(axis=1)[:, None] + (c * c).sum(axis=1)[None] - 2.0 * q @ c.T  # (M', T)
            m, k = np.nonzero(d2 < reach[None] ** 2)
            if len(m):
                local = np.einsum("nji,nj->ni", F[k], q[m] - c[k])
                d, g = rounded_box_distance(local, h[k], r[k])
                g = np.einsum("nij,nj->ni", F[k], g)
                order = np.lexsort((d, m))  # per point, the nearest crown first
                m, d, g = m[order], d[order], g[order]
                first = np.r_[True, m[1:] != m[:-1]]
                dist[inside[m[first]]] = d[first]
                grad[inside[m[first]]] = g[first]
                which_crown[inside[m[first]]] = k[order][first]
        if jaw is not None:
            grad = grad @ jaw[0].T
        return (dist, grad, which_crown) if nearest else (dist, grad)

    def envelope(self, which: str) -> dict:
        """The set's crowns and gum as a band round the arch, tabulated by the angle round
        the arch's centre: for each of :data:`ENVELOPE_BINS` angles, the furthest any of
        their vertices reaches out of the mouth (the radius in the arch's own scaled
        coordinates, where the arch is the unit circle) and the heights they span; each
        bin takes its neighbours' (:data:`ENVELOPE_SPREAD` either side), so the band
        covers the triangles between the vertices too."""
        key = f"_envelope_{which}"
        if key not in self.__dict__:
            arch = self.arch[which][0]
            verts = np.concatenate([self.mesh(which).positions, _gum_mesh(self, which).positions])
            th, r = arch.polar(verts)
            b = np.clip(((th + np.pi) / (2 * np.pi) * ENVELOPE_BINS).astype(int), 0, ENVELOPE_BINS - 1)
            r_out = np.full(ENVELOPE_BINS, -np.inf)
            z_lo = np.full(ENVELOPE_BINS, np.inf)
            z_hi = np.full(ENVELOPE_BINS, -np.inf)
            np.maximum.at(r_out, b, r)
            np.minimum.at(z_lo, b, verts[:, 2])
            np.maximum.at(z_hi, b, verts[:, 2])
            k = ENVELOPE_SPREAD
            pad = lambda a, v: np.concatenate([np.full(k, v), a, np.full(k, v)])
            win = lambda a, v, f: f(np.stack([pad(a, v)[i:i + ENVELOPE_BINS] for i in range(2 * k + 1)]), axis=0)
            self.__dict__[key] = dict(r_out=win(r_out, -np.inf, np.max), z_lo=win(z_lo, np.inf, np.min),
                                      z_hi=win(z_hi, -np.inf, np.max), z_span=(verts[:, 2].min(), verts[:, 2].max()))
        return self.__dict__[key]

    def push_out(self, points: np.ndarray, which: str, jaw=None, clearance: float = 0.0,
                 among: np.ndarray | None = None) -> np.ndarray:
        """Move, in place, every point of ``points`` (M, 3) that lies within the set's
        :meth:`envelope` (its crowns and gum, within their heights, less than ``clearance``
        outside their furthest reach) straight out of the mouth, away from the arch's
        centre, to ``clearance`` beyond it. Returns the (K,) indices moved.

        A soft surface draped over the teeth (the lips) goes where it belongs, in front of
        them, and neighbouring points alike: the band is smooth round the arch, so a lip is
        never pushed into the gaps between crowns, nor sent to opposite faces of a thin
        incisor (as the nearest-surface direction would). ``among``: only these indices
        are looked at (default all).
        """
        arch = self.arch[which][0]
        env = self.envelope(which)
        p = np.asarray(points if among is None else points[np.asarray(among)], np.float64)
        if jaw is not None:
            R, t = jaw
            p = (p - t) @ R
        # first the heights the band spans at all (cheap), then round the arch
        lo, hi = env["z_span"]
        keep = np.flatnonzero((p[:, 2] >= lo - clearance) & (p[:, 2] <= hi + clearance))
        among, p = (keep if among is None else np.asarray(among)[keep]), p[keep]
        th, r = arch.polar(p)
        b = np.clip(((th + np.pi) / (2 * np.pi) * ENVELOPE_BINS).astype(int), 0, ENVELOPE_BINS - 1)
        step = clearance / min(arch.W, arch.D)  # clearance in the scaled coordinates (at least)
        target = env["r_out"][b] + step
        within = (p[:, 2] >= env["z_lo"][b] - clearance) & (p[:, 2] <= env["z_hi"][b] + clearance)
        sel = np.flatnonzero(within & (r < target * (1.0 - 1e-9)) & (r > 1e-9))  # pushed already: not again
        idx = among[sel]
        if not len(idx):
            return idx
        q = p[sel]
        scale = (target[sel] / r[sel])[:, None]
        centre = np.array([0.0, arch.y_c])
        q[:, :2] = centre + (q[:, :2] - centre) * scale
        if jaw is not None:
            q = q @ jaw[0].T + jaw[1]
        points[idx] = q
        return idx

    def mesh(self, which: str) -> MeshShape:
        """Every crown of a set at rest, one mesh."""
        parts = [_crown_mesh(t) for t in self.teeth(which)]
        return _concat(parts)


def _crown_mesh(tooth: Tooth) -> MeshShape:
    """The rounded box's surface, sampled along rays from its centre (a UV sphere's
    directions; bisection on the signed distance), with the distance's gradient as normal."""
    th = np.linspace(0.0, np.pi, CROWN_RINGS + 1)[1:-1]
    ph = np.linspace(0.0, 2 * np.pi, CROWN_SEGMENTS, endpoint=False)
    t, p = np.meshgrid(th, ph, indexing="ij")
    dirs = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    dirs = np.concatenate([[[0.0, 0.0, 1.0]], dirs, [[0.0, 0.0, -1.0]]])
    dirs = dirs * tooth.half  # rays spread like the box, so samples spread over its faces
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    lo, hi = np.zeros(len(dirs)), np.full(len(dirs), float(np.linalg.norm(tooth.half)) * 1.01)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        d, _ = rounded_box_distance(mid[:, None] * dirs, tooth.half, tooth.radius)
        lo, hi = np.where(d < 0, mid, lo), np.where(d < 0, hi, mid)
    local = lo[:, None] * dirs
    _, g = rounded_box_distance(local, tooth.half, tooth.radius)
    n, m = CROWN_RINGS - 1, CROWN_SEGMENTS
    ring = lambda i, j: 1 + i * m + j % m
    faces = [[0, ring(0, j + 1), ring(0, j)] for j in range(m)]
    for i in range(n - 1):
        for j in range(m):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            faces += [[a, b, c], [a, c, d]]
    last = 1 + n * m
    faces += [[last, ring(n - 1, j), ring(n - 1, j + 1)] for j in range(m)]
    faces = np.array(faces, np.int32)
    positions = tooth.centre + local @ tooth.frame.T
    normals = g @ tooth.frame.T
    faces = _outward(positions, normals, faces)
    uv = np.zeros((len(positions), 2))
    return MeshShape(positions, normals, uv, faces)


def _outward(positions, normals, faces):
    """``faces`` wound counter-clockwise seen from where the normals point."""
    p = positions
    cross = np.cross(p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]])
    facing = (cross * normals[faces].mean(axis=1)).sum(axis=1)
    return faces if facing.sum() >= 0 else np.ascontiguousarray(faces[:, ::-1])


def _concat(meshes) -> MeshShape:
    offset, faces = 0, []
    for m in meshes:
        faces.append(m.faces + offset)
        offset += len(m.positions)
    return MeshShape(np.concatenate([m.positions for m in meshes]), np.concatenate([m.normals for m in meshes]),
                     np.concatenate([m.uv for m in meshes]), np.concatenate(faces).astype(np.int32))


class _Ellipse:
    """The arch: x = W sin(theta), y = y_c - D cos(theta) in the occlusal plane, theta = 0
    at the midline; positions by arc length sigma from the midline (toward +x)."""

    def __init__(self, W, y_c, D):
        self.W, self.y_c, self.D = W, y_c, D
        th = np.linspace(0.0, np.pi / 2, 2049)
        step = np.hypot(W * np.cos(th), D * np.sin(th))
        self._th = th
        self._sigma = np.concatenate([[0.0], np.cumsum(0.5 * (step[1:] + step[:-1]) * np.diff(th))])

    def polar(self, points: np.ndarray):
        """(theta (M,), r (M,)): ``points`` (M, 3) round the ellipse's centre in its scaled
        coordinates (x / W, (y_c - y) / D), where the arch is the unit circle; theta = 0
        straight out of the mouth, positive to the face's left."""
        u, v = points[:, 0] / self.W, (self.y_c - points[:, 1]) / self.D
        return np.arctan2(u, v), np.hypot(u, v)

    @property
    def quarter(self) -> float:
        return float(self._sigma[-1])

    def at(self, sigma):
        """Points (K, 2), unit tangents (K, 2) toward growing sigma, outward normals (K, 2)."""
        s = np.asarray(sigma, np.float64)
        th = np.interp(np.abs(s), self._sigma, self._th) * np.sign(s)
        p = np.stack([self.W * np.sin(th), self.y_c - self.D * np.cos(th)], -1)
        tan = np.stack([self.W * np.cos(th), self.D * np.sin(th)], -1)
        tan /= np.linalg.norm(tan, axis=-1, keepdims=True)
        out = np.stack([np.sin(th) / self.W, -np.cos(th) / self.D], -1)
        out /= np.linalg.norm(out, axis=-1, keepdims=True)
        return p, tan, out


def _set(which, table, arch: _Ellipse, z_edge: np.ndarray):
    """The crowns of one set: ``z_edge[i]`` the height of tooth i's biting edge."""
    widths = np.array([w for _, w, _, _, _ in table]) * MM
    scale = min(1.0, 0.97 * arch.quarter / widths.sum())  # the set fits the quarter arch
    widths = widths * scale
    ends = np.concatenate([[0.0], np.cumsum(widths)])
    mid = 0.5 * (ends[1:] + ends[:-1])
    up = 1.0 if which == "upper" else -1.0  # toward the root
    teeth, cervical = [], []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        p, tan, out = arch.at(sign * mid)
        for i, (name, _, depth, height, procline) in enumerate(table):
            half = np.array([0.5 * widths[i], 0.5 * depth * MM, 0.5 * height * MM])
            a = np.radians(procline)
            along = np.array([*(-sign * tan[i]), 0.0])  # toward -x at the front, as the lips' s
            labial = np.array([*out[i], 0.0])
            root = np.array([0.0, 0.0, up])
            # proclined: turned in the (labial, root) plane so the biting edge leans out
            labial, root = np.cos(a) * labial + np.sin(a) * root, np.cos(a) * root - np.sin(a) * labial
            F = np.stack([along, labial, root], axis=1)
            edge = np.array([*p[i], z_edge[i]])  # the labial face's edge point on the arch
            centre = edge - half[1] * labial + half[2] * root
            r = ROUNDING * half.min()
            teeth.append(Tooth(f"{which}_{name}_{side}", centre, F, half, r))
            cervical.append((sign * ends[i], sign * ends[i + 1], centre[2] + up * half[2]))
    return tuple(teeth), cervical


def dentition_for(mask) -> Dentition:
    """The teeth for a rest ``mask``: placed from its mouth opening's rim (the hole named
    ``mouth``): the stomion height and depth at the midline and the corners' width."""
    from ...skin.orifices import rim_points

    (hole,) = [h for h in mask.holes if h.name == "mouth"]
    rim = rim_points(mask, hole, 256)
    mid = np.abs(rim[:, 0]) < 0.02
    top, bottom = rim[mid][np.argmax(rim[mid][:, 2])], rim[mid][np.argmin(rim[mid][:, 2])]
    corner_x = float(np.abs(rim[:, 0]).max())
    z_c = top[2] + 0.44 * (bottom[2] - top[2])  # the stomion
    occlusal = z_c - 0.012
    y_front = top[1] + LIP_DEPTH
    upper_arch = _Ellipse(ARCH_WIDTH * corner_x, y_front + ARCH_DEPTH, ARCH_DEPTH)
    front = np.array([1.0, 1.0, 0.3, 0.0, 0.0, 0.0, 0.0])  # the incisors overlap (overbite)
    upper, cerv_u = _set("upper", UPPER, upper_arch, occlusal + 0.002 - front * OVERBITE / 2)
    # the lower incisors' labial faces just behind the upper's lingual faces where they
    # overlap (the upper's biting edge, and above it as far as the overbite reaches)
    t = upper[0]
    lingual = t.centre - t.half[1] * t.frame[:, 1] - t.half[2] * t.frame[:, 2]
    slope = abs(t.frame[1, 2] / t.frame[2, 2])  # depth gained per height up the lingual face
    y_front_l = lingual[1] + OVERBITE * slope + OVERJET_GAP
    lower_arch = _Ellipse(ARCH_WIDTH * corner_x - 0.025, y_front + ARCH_DEPTH, y_front + ARCH_DEPTH - y_front_l)
    lower, cerv_l = _set("lower", LOWER, lower_arch, occlusal - 0.002 + front * OVERBITE / 2)
    return Dentition(upper, lower, {"upper": (upper_arch, cerv_u), "lower": (lower_arch, cerv_l)}, occlusal)


def _gum_mesh(dent: Dentition, which: str) -> MeshShape:
    """The gum of one set: a ridge over the arch from cheek side to tongue side, its
    margin scalloped round each crown's neck (the papillae between the teeth)."""
    arch, cervical = dent.arch[which]
    up = 1.0 if which == "upper" else -1.0
    teeth = dent.teeth(which)
    spans = sorted((min(a, b), max(a, b), z) for a, b, z in cervical)
    last = max(b for _, b, _ in spans)
    sigma = np.linspace(-last, last, GUM_ALONG)
    p, tan, out = arch.at(sigma)
    # the neck height and depth (labio-lingual) under each point, and the scallop
    zc = np.empty_like(sigma)
    depth = np.empty_like(sigma)
    papilla = np.empty_like(sigma)
    names = [(min(a, b), max(a, b), t) for (a, b, _), t in zip(cervical, teeth)]
    for k, s in enumerate(sigma):
        for a, b, t in names:
            if a - 1e-12 <= s <= b + 1e-12:
                zc[k] = t.centre[2] + up * t.half[2]
                depth[k] = 2 * t.half[1]
                phase = (s - a) / (b - a)
                papilla[k] = (1.0 - np.sin(np.pi * phase)) ** 2
                break
    margin = zc - up * (0.004 + 0.018 * papilla)  # the gum comes down (up) between the teeth
    # cross-section: labial margin, labial, crest, lingual, lingual margin (offsets along the
    # outward normal, heights above the margin toward the root)
    across = np.array([[0.004, 0.0], [0.010, 0.02], [0.012, 0.045], [0.0, 0.07], [-0.5, 0.085],
                       [-1.0, 0.07], [-1.0, 0.045], [-1.0, 0.02], [-1.0, 0.0]])
    assert len(across) == GUM_ACROSS
    n_off = np.where(across[:, 0] >= 0, across[:, 0], 0.0)[None] + np.where(
        across[:, 0] < 0, across[:, 0], 0.0)[None] * (depth[:, None] + 0.012)
    h = across[None, :, 1] * (1.0 - 0.2 * papilla[:, None])
    xy = p[:, None, :] + n_off[..., None] * out[:, None, :]
    z = margin[:, None] + up * h
    positions = np.concatenate([xy, z[..., None]], axis=-1).reshape(-1, 3)
    A, C = GUM_ALONG, GUM_ACROSS
    i, j = np.meshgrid(np.arange(A - 1), np.arange(C - 1), indexing="ij")
    a = (i * C + j).ravel()
    quads = np.stack([a, a + C, a + C + 1, a + 1], 1)
    faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
    grid = positions.reshape(A, C, 3)
    dA = np.gradient(grid, axis=0)
    dC = np.gradient(grid, axis=1)
    normals = np.cross(dC, dA)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    # outward: at the labial margin the normal points out of the mouth
    if (normals[A // 2, 1] * np.array([*out[A // 2], 0.0])).sum() < 0:
        normals = -normals
    normals = normals.reshape(-1, 3)
    uv = np.stack(np.meshgrid(np.linspace(0, 1, A), np.linspace(0, 1, C), indexing="ij"), -1).reshape(-1, 2)
    return MeshShape(positions, normals, uv, _outward(positions, normals, faces))


def _moved(rest: MeshShape, jaw) -> MeshShape:
    R, t = jaw
    return MeshShape(rest.positions @ R.T + t, rest.normals @ R.T, rest.uv, rest.faces)


class TeethPart(Part):
    """One set of teeth: ``which`` is "upper" (fixed to the skull) or "lower" (on the jaw).

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        The rest mask (the arch is placed from its mouth, :func:`dentition_for`).
    which : str
    dentition : Dentition, optional
        Shared with the other mouth parts (default: built from ``mask``).
    """

    material = "teeth"
    frames_camera = False

    def __init__(self, mask, which: str, dentition: Dentition | None = None):
        self.mask, self.which = mask, which
        self.name = f"teeth_{which}"
        self.moves = which == "lower"
        self.dentition = dentition if dentition is not None else dentition_for(mask)
        self._rest = self.dentition.mesh(which)

    def shape(self, frame: Frame) -> MeshShape:
        if not self.moves:
            return self._rest
        return _moved(self._rest, jaw_motion(frame, self.mask.control_points))

    def for_mask(self, mask) -> "TeethPart":
        return TeethPart(mask, self.which)


class GumsPart(TeethPart):
    """The gum of one set of teeth (``gums_upper``, ``gums_lower``)."""

    material = "gums"

    def __init__(self, mask, which: str, dentition: Dentition | None = None):
        self.mask, self.which = mask, which
        self.name = f"gums_{which}"
        self.moves = which == "lower"
        self.dentition = dentition if dentition is not None else dentition_for(mask)
        self._rest = _gum_mesh(self.dentition, which)

    def for_mask(self, mask) -> "GumsPart":
        return GumsPart(mask, self.which)
