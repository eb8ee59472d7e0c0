"""What a part of the face is, in one frame: a triangle mesh, a sphere, a card or strands.

The renderer turns each kind into its own Mitsuba shape (a sphere stays an exact sphere,
strands are curves); exporters that only know triangles call :meth:`to_mesh`. Shapes are values: a part makes
a new one every frame it moves.

Notes
-----
==============  ===============================================================
quantity        unit / convention
==============  ===============================================================
positions       mask units; x = face's left, y = depth (+y into the head), z = up
normals         unit length, out of the surface (toward the camera for the skin)
uv              the part's own texture parameters in [0, 1]; for the skin the
                patch's (u, v): u across the columns, v down the rows
faces           (F, 3) int32 vertex indices, counter-clockwise seen from outside
==============  ===============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..limits import MAX_GEOMETRY, check_finite

__all__ = ["MeshShape", "SphereShape", "CardShape", "StrandShape", "bounds_of", "check_part", "point_triangle_distance"]

#: The geometry a shape may carry, and whether it is bounded by MAX_GEOMETRY (positions,
#: sizes) or only finite (directions). A new kind's fields go here.
GEOMETRY_FIELDS = {"positions": True, "center": True, "radius": True, "half_size": True, "points": True,
                   "radii": True, "normals": False, "forward": False, "up": False}


@dataclass(frozen=True, eq=False)
class MeshShape:
    """A triangle mesh.

    Attributes
    ----------
    positions : (N, 3) float32 or float64
    normals : (N, 3) same dtype, unit length
    uv : (N, 2) float64
    faces : (F, 3) int32
        Fixed per part: only positions and normals change from frame to frame.
    """

    positions: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    faces: np.ndarray

    def to_mesh(self) -> "MeshShape":
        return self

    def bounds(self) -> np.ndarray:
        """(2, 3) float64: min and max corner."""
        p = np.asarray(self.positions, np.float64)
        return np.stack([p.min(axis=0), p.max(axis=0)])


def _frame(forward, up) -> np.ndarray:
    """(3, 3) columns right, up, forward: an orthonormal frame whose +z is ``forward``."""
    f = np.asarray(forward, np.float64)
    f = f / np.linalg.norm(f)
    r = np.cross(np.asarray(up, np.float64), f)
    r /= np.linalg.norm(r)
    return np.stack([r, np.cross(f, r), f], axis=1)


@dataclass(frozen=True, eq=False)
class SphereShape:
    """A sphere whose pole (local +z, texture v = 0) looks along ``forward``.

    Attributes
    ----------
    center : (3,) float64
    radius : float
    forward : (3,) float64
        The pole's direction (an eye's line of sight); default out of the face (-y).
    up : (3,) float64
        Fixes the roll about ``forward``.
    """

    center: np.ndarray
    radius: float
    forward: tuple = (0.0, -1.0, 0.0)
    up: tuple = (0.0, 0.0, 1.0)

    def bounds(self) -> np.ndarray:
        c, r = np.asarray(self.center, np.float64), float(self.radius)
        return np.stack([c - r, c + r])

    def to_mesh(self, rings: int = 24, segments: int = 48) -> MeshShape:
        """A UV sphere with v = theta / pi from the pole (as Mitsuba's sphere maps it)."""
        th = np.linspace(0.0, np.pi, rings + 1)
        ph = np.linspace(0.0, 2 * np.pi, segments + 1)
        t, p = np.meshgrid(th, ph, indexing="ij")
        local = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
        normals = local @ _frame(self.forward, self.up).T
        positions = np.asarray(self.center, np.float64) + float(self.radius) * normals
        uv = np.stack([p / (2 * np.pi), t / np.pi], -1).reshape(-1, 2)
        m = segments + 1
        i, j = np.meshgrid(np.arange(rings), np.arange(segments), indexing="ij")
        a = (i * m + j).ravel()
        # counter-clockwise seen from outside: (theta, phi) -> (theta + d, phi) -> (theta, phi + d)
        faces = np.concatenate([np.stack([a, a + m, a + 1], 1), np.stack([a + 1, a + m, a + m + 1], 1)])
        return MeshShape(positions, normals, uv, faces.astype(np.int32))


@dataclass(frozen=True, eq=False)
class CardShape:
    """A flat rectangle facing ``forward`` (a dark card behind an opening).

    Attributes
    ----------
    center : (3,) float64
    half_size : (2,) float
        Half its width (along right) and height (along up), mask units.
    forward : (3,) float64
        The side it faces; default the camera's (-y).
    up : (3,) float64
    """

    center: np.ndarray
    half_size: tuple
    forward: tuple = (0.0, -1.0, 0.0)
    up: tuple = (0.0, 0.0, 1.0)

    def bounds(self) -> np.ndarray:
        m = self.to_mesh().positions
        return np.stack([m.min(axis=0), m.max(axis=0)])

    def to_mesh(self) -> MeshShape:
        R = _frame(self.forward, self.up)
        hx, hz = self.half_size
        corners = np.array([[-hx, -hz, 0.0], [hx, -hz, 0.0], [hx, hz, 0.0], [-hx, hz, 0.0]])
        positions = np.asarray(self.center, np.float64) + corners @ R.T
        normals = np.repeat(R[:, 2][None], 4, axis=0)
        uv = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
        return MeshShape(positions, normals, uv, np.array([[0, 1, 2], [0, 2, 3]], np.int32))


@dataclass(frozen=True, eq=False)
class StrandShape:
    """Hair strands (brows, lashes): polylines of K points each, with a radius at every
    point, root first. The renderer draws them as Mitsuba curves; OBJ export writes them as
    line elements (:meth:`polylines`); exporters that only know triangles get thin tubes
    (:meth:`to_mesh`).

    Attributes
    ----------
    points : (S, K, 3) float64
        S strands of K points, mask units; ``points[:, 0]`` are the roots.
    radii : (S, K) float64
        The strand's radius at each point, mask units.

    Examples
    --------
    >>> s = StrandShape(np.array([[[0.0, 0, 0], [0, 0, 0.1], [0, 0, 0.2]]]), np.full((1, 3), 0.01))
    >>> [p.shape for p in s.polylines()], s.to_mesh(sides=4).positions.shape
    ([(3, 3)], (12, 3))
    """

    points: np.ndarray
    radii: np.ndarray

    def polylines(self) -> list:
        """The strands as a list of (K, 3) arrays, root first."""
        return list(np.asarray(self.points, np.float64))

    def bounds(self) -> np.ndarray:
        p = np.asarray(self.points, np.float64).reshape(-1, 3)
        r = float(np.max(self.radii)) if np.size(self.radii) else 0.0
        return np.stack([p.min(axis=0) - r, p.max(axis=0) + r])

    def to_mesh(self, sides: int = 3) -> MeshShape:
        """Each strand as a tube of ``sides`` faces, its radius the strand's, open at the
        ends. uv: u round the tube, v from the root (0) to the tip (1)."""
        P = np.asarray(self.points, np.float64)
        S, K, _ = P.shape
        t = np.gradient(P, axis=1)
        t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-12)
        # a frame carried along each strand without twisting (the double reflection
        # method: Wang, Juttler, Zheng & Liu 2008, "Computation of rotation minimizing
        # frames"), started from any vector across the root's tangent
        ref = np.where(np.abs(t[:, 0, 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
        a = np.empty_like(P)
        a[:, 0] = np.cross(t[:, 0], ref)
        a[:, 0] /= np.linalg.norm(a[:, 0], axis=-1, keepdims=True)
        for k in range(K - 1):
            v1 = P[:, k + 1] - P[:, k]
            c1 = np.maximum((v1 * v1).sum(-1, keepdims=True), 1e-30)
            aL = a[:, k] - 2 / c1 * (v1 * a[:, k]).sum(-1, keepdims=True) * v1
            tL = t[:, k] - 2 / c1 * (v1 * t[:, k]).sum(-1, keepdims=True) * v1
            v2 = t[:, k + 1] - tL
            c2 = np.maximum((v2 * v2).sum(-1, keepdims=True), 1e-30)
            a[:, k + 1] = aL - 2 / c2 * (v2 * aL).sum(-1, keepdims=True) * v2
        a /= np.maximum(np.linalg.norm(a, axis=-1, keepdims=True), 1e-12)
        b = np.cross(t, a)
        ang = 2 * np.pi * np.arange(sides) / sides
        normals = np.cos(ang)[None, None, :, None] * a[:, :, None] + np.sin(ang)[None, None, :, None] * b[:, :, None]
        positions = P[:, :, None] + np.asarray(self.radii, np.float64)[:, :, None, None] * normals
        k, j = np.meshgrid(np.arange(K - 1), np.arange(sides), indexing="ij")
        base = (k * sides + j).ravel()
        nxt = (k * sides + (j + 1) % sides).ravel()
        quads = np.stack([base, nxt, nxt + sides, base + sides], axis=1)  # counter-clockwise from outside
        offsets = (np.arange(S) * K * sides)[:, None, None]
        quads = (quads[None] + offsets).reshape(-1, 4)
        faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
        uv = np.stack(np.broadcast_arrays(np.arange(sides)[None, None, :] / sides,
                                          np.linspace(0.0, 1.0, K)[None, :, None] + np.zeros((S, 1, 1))), -1)
        return MeshShape(positions.reshape(-1, 3), normals.reshape(-1, 3), uv.reshape(-1, 2), faces)


def bounds_of(shapes) -> np.ndarray:
    """(2, 3) float64: the box around every shape's :meth:`bounds`."""
    boxes = [s.bounds() for s in shapes]
    return np.stack([np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)])


def check_part(shape, what: str, path=None, line=None) -> None:
    """InputError unless every coordinate of ``shape`` is finite and within
    :data:`~facerender.limits.MAX_GEOMETRY` (directions: finite); ``what`` names the
    part and the pose, ``path`` the input that made it.

    >>> check_part(SphereShape(np.zeros(3), 0.1), "eye_l")
    >>> check_part(SphereShape(np.array([0.0, np.inf, 0.0]), 0.1), "eye_l")
    Traceback (most recent call last):
    ...
    facerender.errors.InputError: eye_l: center: 1 of 3 values are infinite (the first at index 1)
    """
    for name, bounded in GEOMETRY_FIELDS.items():
        value = getattr(shape, name, None)
        if value is not None:
            check_finite(value, f"{what}: {name}", path, line, bound=MAX_GEOMETRY if bounded else None)


def point_triangle_distance(point: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F,) float64: the exact distance from ``point`` (3,) to each triangle of a mesh
    (``vertices (V, 3)``, ``faces (F, 3)``): the nearer of the projection into the
    triangle, where it falls inside, and the nearest point of its three edges (Ericson,
    Real-Time Collision Detection 5.1.5). How close a part comes to another (the lids to
    a globe) is its least value.

    >>> tri = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> point_triangle_distance([0.25, 0.25, 2.0], tri, np.array([[0, 1, 2]])).tolist()
    [2.0]
    """
    a, b, c = (np.asarray(vertices, np.float64)[np.asarray(faces)[:, i]] for i in range(3))
    p = np.asarray(point, np.float64)[None]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp = p - b
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    cp = p - c
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = np.where(denom != 0, vb / denom, 0.0)
        w = np.where(denom != 0, vc / denom, 0.0)
        q = a + ab * v[:, None] + ac * w[:, None]  # interior
        # edges
        t_ab = np.clip(np.where((ab * ab).sum(1) > 0, d1 / (ab * ab).sum(1), 0.0), 0, 1)
        t_ac = np.clip(np.where((ac * ac).sum(1) > 0, d2 / (ac * ac).sum(1), 0.0), 0, 1)
        bc = c - b
        t_bc = np.clip(np.where((bc * bc).sum(1) > 0, (bc * bp).sum(1) / (bc * bc).sum(1), 0.0), 0, 1)
    cands = [q, a + ab * t_ab[:, None], a + ac * t_ac[:, None], b + bc * t_bc[:, None]]
    inside = (va >= 0) & (vb >= 0) & (vc >= 0) & (denom > 0)
    dist = np.min([np.linalg.norm(x - p, axis=1) for x in cands[1:]], axis=0)
    return np.where(inside, np.minimum(np.linalg.norm(q - p, axis=1), dist), dist)
