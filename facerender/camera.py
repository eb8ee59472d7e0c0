"""The pinhole camera: one definition for the renderer, the editor and lookdev framing.

A :class:`Camera` is Mitsuba's ``look_at`` + ``perspective`` sensor with ``fov_axis = "y"``:
it sits at ``origin``, looks at ``target``, ``up`` fixes the roll, ``fov`` is the vertical
field of view in degrees. :func:`project` maps world points to pixels exactly as that
sensor does; :func:`fit` places a camera so given bounds fill the frame.

Notes
-----
=============  ================================================================
quantity       unit / convention
=============  ================================================================
positions      mask units; x = face's left, y = depth (+y into the head), z = up
fov            degrees, vertical
pixels         (x right, y down), origin at the image's top-left corner, pixel
               edges on integers (pixel centres at k + 0.5)
=============  ================================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Camera", "basis", "project", "ray", "fit"]


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: ``origin`` looks at ``target``; ``fov`` vertical, in degrees."""

    origin: tuple
    target: tuple
    up: tuple = (0.0, 0.0, 1.0)
    fov: float = 28.0

    def __post_init__(self):
        for name in ("origin", "target", "up"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3 or not all(math.isfinite(x) for x in v):
                raise ValueError(f"camera {name} must be 3 finite numbers, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        object.__setattr__(self, "fov", float(self.fov))
        if not 0.0 < self.fov < 180.0:
            raise ValueError(f"camera fov must be in (0, 180) degrees, got {self.fov}")
        if np.allclose(self.origin, self.target):
            raise ValueError("camera origin equals its target")


def basis(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(forward, right, up) unit vectors of ``camera``, each (3,) float64.

    >>> f, r, u = basis(Camera((0, -5, 0), (0, 0, 0)))
    >>> f.tolist(), r.tolist(), u.tolist()
    ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    """
    o = np.asarray(camera.origin, dtype=np.float64)
    d = np.asarray(camera.target, dtype=np.float64) - o
    d /= np.linalg.norm(d)
    right = np.cross(d, np.asarray(camera.up, dtype=np.float64))
    n = np.linalg.norm(right)
    if n == 0:
        raise ValueError("camera up is parallel to its view direction")
    right /= n
    return d, right, np.cross(right, d)


def project(camera: Camera, points, size: tuple[int, int]) -> np.ndarray:
    """Pixel coordinates of world points seen by ``camera``: (..., 2) float64.

    Parameters
    ----------
    camera : Camera
    points : (..., 3) float
        World (mask) coordinates.
    size : (int, int)
        The image's width and height in pixels.

    Examples
    --------
    >>> cam = Camera((0, -5, 0), (0, 0, 0), fov=90.0)
    >>> (project(cam, [[0, 0, 0], [5, 0, 5]], (100, 100)).round(9) + 0.0).tolist()
    [[50.0, 50.0], [100.0, 0.0]]
    """
    w, h = size
    d, right, up = basis(camera)
    rel = np.asarray(points, dtype=np.float64) - np.asarray(camera.origin, dtype=np.float64)
    depth = rel @ d
    t = math.tan(math.radians(camera.fov) / 2)
    x = (rel @ right) / depth / (t * w / h)
    y = (rel @ up) / depth / t
    return np.stack([(x + 1) * w / 2, (1 - y) * h / 2], axis=-1)


def ray(camera: Camera, pixel, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The ray through ``pixel`` (x right, y down): the inverse of :func:`project`.

    Returns
    -------
    origin, direction : (3,) float64 each; direction unit length.

    >>> cam = Camera((0, -5, 0), (0, 0, 0), fov=90.0)
    >>> o, d = ray(cam, (100, 0), (100, 100))
    >>> (project(cam, o + 7 * d, (100, 100)).round(9) + 0.0).tolist()
    [100.0, 0.0]
    """
    w, h = size
    d, right, up = basis(camera)
    t = math.tan(math.radians(camera.fov) / 2)
    x = (2 * float(pixel[0]) / w - 1) * t * w / h
    y = (1 - 2 * float(pixel[1]) / h) * t
    v = d + x * right + y * up
    return np.asarray(camera.origin, dtype=np.float64), v / np.linalg.norm(v)


def fit(direction, bounds, up=(0.0, 0.0, 1.0), fov: float = 28.0, aspect: float = 1.0,
        margin: float = 1.15) -> Camera:
    """The camera looking along ``direction`` whose frame holds ``bounds`` with ``margin``.

    It looks at the centre of the bounds ((2, 3): min, max corner), from the distance at
    which the bounds' projected extent times ``margin`` fills the vertical fov (or the
    horizontal one, ``fov * aspect``, if the bounds are wider than the frame).

    >>> cam = fit((0, 1, 0), [[-1, -1, -1], [1, 1, 1]], fov=90.0, margin=1.0)
    >>> [round(x, 9) + 0.0 for x in cam.origin]
    [0.0, -2.0, 0.0]
    """
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    right = np.cross(d, np.asarray(up, float))
    right /= np.linalg.norm(right)
    up2 = np.cross(right, d)
    lo, hi = np.asarray(bounds, float)
    c = (lo + hi) / 2
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) - c
    hw = np.abs(corners @ right).max()
    hh = np.abs(corners @ up2).max()
    front = -(corners @ d).min()
    t = math.tan(math.radians(fov) / 2)
    dist = max(hh, hw / aspect) * margin / t + front
    return Camera(tuple(c - d * dist), tuple(c), tuple(up2), fov)
