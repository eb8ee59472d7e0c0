"""Views of the face: the scene's own camera turned about the vertical axis (stimulus sets).

A yaw of ``a`` degrees turns the camera about the world's z axis through the framing
target; positive yaws bring the camera round to the face's left (+x), so the left
cheek shows. A scene with ``framing = "fit"`` is framed again from the turned direction
(:func:`~facerender.render.scene.fit_camera`), so the face fills the frame from every
view; a fixed camera turns about its target.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..camera import Camera
from .scene import SceneSpec, fit_camera

__all__ = ["turn", "view_camera"]


def turn(v, yaw: float) -> np.ndarray:
    """``v`` (3,) turned by ``yaw`` degrees about z (counter-clockwise seen from above).

    >>> turn([0.0, 1.0, 0.0], 90).round(12).tolist()
    [-1.0, 0.0, 0.0]
    """
    a = math.radians(float(yaw))
    c, s = math.cos(a), math.sin(a)
    x, y, z = (float(t) for t in v)
    return np.array([c * x - s * y, s * x + c * y, z])


def view_camera(spec: SceneSpec, bounds: np.ndarray, aspect: float, yaw: float) -> Camera:
    """The scene's camera for ``bounds`` ((2, 3) min, max), turned by ``yaw`` degrees."""
    cam = dict(spec.data["camera"])
    if cam.get("framing", "fit") == "fit":
        cam["direction"] = turn(cam["direction"], yaw).tolist()
        return fit_camera(replace(spec, data={**spec.data, "camera": cam}), bounds, aspect)
    base = fit_camera(spec, bounds, aspect)
    target = np.asarray(base.target, float)
    origin = target + turn(np.asarray(base.origin, float) - target, yaw)
    return Camera(tuple(origin), base.target, base.up, base.fov)
