"""The view: a camera bound to a sphere, and the 3D cursor's ray arithmetic (thesis 4.3).

Pure numpy; the editor's page sends rays and camera poses, these functions turn them
into picks, constant-depth drags and zipper lengths.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
positions, rays        mask units, object space (x = face's left, y = depth,
                       +y into the head, z = up)
rho                    mask units, > 0: distance from the camera to its target
theta                  degrees, azimuth about +z; 0 = in front of the face
                       (camera on -y looking along +y), +90 = on the face's
                       left (+x)
phi                    degrees, elevation in [-89, 89]; + = above
fov                    degrees, vertical field of view
=====================  =======================================================
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..camera import Camera
from ..camera import project as _project

__all__ = [
    "SphereCamera",
    "ray_distances",
    "constant_depth_point",
    "ray_line_parameter",
    "project",
]

_PHI_LIMIT = 89.0


@dataclass(frozen=True)
class SphereCamera:
    """A camera on a sphere of radius ``rho`` around ``target`` (the thesis' Scamera).

    Examples
    --------
    >>> cam = SphereCamera(rho=2.0, theta=0.0, phi=0.0, target=(0.0, 0.0, 0.0))
    >>> cam.position().round(12).tolist()
    [0.0, -2.0, 0.0]
    >>> (cam.forward().round(12) + 0.0).tolist()
    [0.0, 1.0, 0.0]
    """

    rho: float = 3.0
    theta: float = 0.0
    phi: float = 0.0
    target: tuple = (0.0, 0.0, 0.0)
    fov: float = 40.0

    def __post_init__(self):
        if not np.isfinite(self.rho) or self.rho <= 0:
            raise ValueError(f"rho must be a positive distance, got {self.rho!r}")
        object.__setattr__(self, "phi", float(np.clip(self.phi, -_PHI_LIMIT, _PHI_LIMIT)))
        object.__setattr__(self, "target", tuple(float(t) for t in self.target))

    def _direction(self) -> np.ndarray:
        """Unit vector from the target to the camera."""
        t, p = np.radians(self.theta), np.radians(self.phi)
        return np.array([np.cos(p) * np.sin(t), -np.cos(p) * np.cos(t), np.sin(p)])

    def position(self) -> np.ndarray:
        """(3,) float64: where the camera is."""
        return np.asarray(self.target) + self.rho * self._direction()

    def forward(self) -> np.ndarray:
        """(3,) float64: unit view direction (the view plane's normal)."""
        return -self._direction()

    def up(self) -> np.ndarray:
        """(3,) float64: unit up vector, orthogonal to the view direction (d/dphi)."""
        t, p = np.radians(self.theta), np.radians(self.phi)
        return np.array([-np.sin(p) * np.sin(t), np.sin(p) * np.cos(t), np.cos(p)])

    def render_camera(self) -> tuple:
        """``(origin, target, up, fov)`` as ``render_still`` takes it."""
        return (tuple(self.position()), tuple(self.target), tuple(self.up()), float(self.fov))

    def moved(self, **changes) -> "SphereCamera":
        return replace(self, **changes)

    @classmethod
    def looking(cls, position, target, fov: float = 40.0) -> "SphereCamera":
        """The sphere camera at ``position`` looking at ``target``."""
        d = np.asarray(position, float) - np.asarray(target, float)
        rho = float(np.linalg.norm(d))
        if rho == 0:
            raise ValueError("camera position equals its target")
        d = d / rho
        phi = float(np.degrees(np.arcsin(np.clip(d[2], -1.0, 1.0))))
        theta = float(np.degrees(np.arctan2(d[0], -d[1])))
        return cls(rho=rho, theta=theta, phi=phi, target=tuple(target), fov=fov)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0:
        raise ValueError(f"expected a non-zero direction, got {v.tolist()}")
    return v / n


def ray_distances(ray_origin, ray_direction, points) -> np.ndarray:
    """Distance of each point from the cursor ray's line, ignoring depth (thesis 4.3).

    Parameters
    ----------
    ray_origin : (3,) float64
    ray_direction : (3,) float64, any non-zero length
    points : (..., 3) float64

    Returns
    -------
    (...,) float64
        Perpendicular distance from the ray; points behind the ray's origin get +inf
        (they are behind the camera).
    """
    o = np.asarray(ray_origin, dtype=np.float64)
    d = _unit(ray_direction)
    rel = np.asarray(points, dtype=np.float64) - o
    along = rel @ d
    perp = np.linalg.norm(rel - along[..., None] * d, axis=-1)
    return np.where(along > 0, perp, np.inf)


def constant_depth_point(point, view_forward, ray_origin, ray_direction) -> np.ndarray:
    """Where the cursor ray meets the plane through ``point`` parallel to the view plane.

    This is the spline-molder's drag: the point follows the cursor while its depth
    (its distance along the view direction) is held constant (thesis 4.3).

    Parameters
    ----------
    point : (3,) float64
        The grabbed point where the drag began.
    view_forward : (3,) float64
        The camera's view direction (the view plane's normal).
    ray_origin, ray_direction : (3,) float64
        The current cursor ray.

    Returns
    -------
    (3,) float64
        The new position; ``point`` itself if the ray runs parallel to the plane.
    """
    p = np.asarray(point, dtype=np.float64)
    f = _unit(view_forward)
    o = np.asarray(ray_origin, dtype=np.float64)
    d = _unit(ray_direction)
    denom = float(d @ f)
    if abs(denom) < 1e-9:
        return p.copy()
    t = float((p - o) @ f) / denom
    return o + t * d


def ray_line_parameter(line_origin, line_direction, ray_origin, ray_direction) -> float:
    """Parameter s of the point ``line_origin + s * unit(line_direction)`` nearest the ray.

    Used to slide a zipper marker along its strip: the marker goes where the strip passes
    closest to the cursor ray. Falls back to projecting the ray's origin when the ray
    runs parallel to the line.
    """
    a = np.asarray(line_origin, dtype=np.float64)
    u = _unit(line_direction)
    o = np.asarray(ray_origin, dtype=np.float64)
    d = _unit(ray_direction)
    w = a - o
    b = float(u @ d)
    denom = 1.0 - b * b
    if denom < 1e-9:
        return float(-(w @ u))
    return float((b * (w @ d) - (w @ u)) / denom)


def project(points, camera_position, camera_forward, camera_up, fov_deg, width, height) -> np.ndarray:
    """Pixel coordinates of points seen by the page's camera (for tests and screenshots).

    The page's camera given by position and view direction, projected by
    :func:`facerender.camera.project` (x right, y down, pixels from the top-left corner).

    >>> project([0.0, 0.0, 0.0], [0, -3, 0], [0, 1, 0], [0, 0, 1], 40.0, 800, 600).round(9).tolist()
    [400.0, 300.0]
    """
    pos = np.asarray(camera_position, dtype=np.float64)
    cam = Camera(tuple(pos), tuple(pos + _unit(camera_forward)), tuple(camera_up), float(fov_deg))
    return _project(cam, points, (width, height))
