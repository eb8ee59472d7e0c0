"""What a part of the face is, in one frame: a triangle mesh, a sphere or a card.

The renderer turns each kind into its own Mitsuba shape (a sphere stays an exact sphere);
exporters that only know triangles call :meth:`to_mesh`. Shapes are values: a part makes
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

__all__ = ["MeshShape", "SphereShape", "CardShape", "bounds_of", "check_part"]

#: The geometry a shape may carry, and whether it is bounded by MAX_GEOMETRY (positions,
#: sizes) or only finite (directions). A new kind's fields go here.
GEOMETRY_FIELDS = {"positions": True, "center": True, "radius": True, "half_size": True, "points": True,
                   "normals": False, "forward": False, "up": False}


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
