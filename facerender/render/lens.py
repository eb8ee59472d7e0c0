"""The film camera: focal length, sensor size and f-number in the units a camera has.

A scene's ``[camera]`` may give ``focal_length`` (mm) and ``sensor_width`` (mm, the
gate's width: Super 35 is 24.89): then the vertical field of view is the sensor's height
(its width over the image's aspect) seen through that lens, ``2 atan(h / 2 f)``, and
``fov`` is ignored. ``mask_unit_mm`` (default 94: the default mask is 1.97 units from
hairline to chin, a face ~185 mm) turns millimetres into mask units. With an f-number N
(``--fstop``, or the scene's ``fstop``) the camera is Mitsuba's ``thinlens``: an aperture
of diameter f / N, focused on the eyes (the corneal apices' mean, along the optical axis)
unless the scene gives ``focus_distance`` (mask units).

Notes
-----
=================  ====================================================
quantity           unit
=================  ====================================================
focal_length       mm (default 85: a portrait lens)
sensor_width       mm (default 24.89: Super 35)
mask_unit_mm       mm per mask unit
aperture radius    mask units, ``focal_length / (2 N) / mask_unit_mm``
=================  ====================================================
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["film_fov", "Lens", "lens_for", "FOCAL_LENGTH", "SENSOR_WIDTH", "MASK_UNIT_MM"]

FOCAL_LENGTH = 85.0
SENSOR_WIDTH = 24.89
MASK_UNIT_MM = 94.0


def film_fov(camera_table: dict, aspect: float) -> float | None:
    """The vertical fov (degrees) of a scene's film camera, or None (the scene gives ``fov``).

    >>> round(film_fov({"focal_length": 85.0, "sensor_width": 24.89}, 2048 / 1080), 3)
    8.83
    """
    if "focal_length" not in camera_table and "sensor_width" not in camera_table:
        return None
    f = float(camera_table.get("focal_length", FOCAL_LENGTH))
    w = float(camera_table.get("sensor_width", SENSOR_WIDTH))
    return math.degrees(2.0 * math.atan(w / aspect / (2.0 * f)))


class Lens:
    """A thin lens: ``aperture_radius`` and ``focus_distance`` in mask units."""

    def __init__(self, aperture_radius: float, focus_distance: float):
        self.aperture_radius = float(aperture_radius)
        self.focus_distance = float(focus_distance)

    def sensor_keys(self) -> dict:
        return {"aperture_radius": self.aperture_radius, "focus_distance": self.focus_distance}


def lens_for(camera_table: dict, fstop: float | None, camera, eyes) -> Lens | None:
    """The thin lens of a scene's camera at ``fstop`` (None: a pinhole, no lens).

    ``camera`` is the :class:`facerender.camera.Camera` it frames with, ``eyes`` the
    (k, 3) corneal apices to focus on (k may be 0: then the camera's target).
    """
    fstop = camera_table.get("fstop") if fstop is None else fstop
    if fstop is None:
        return None
    f = float(camera_table.get("focal_length", FOCAL_LENGTH))
    unit = float(camera_table.get("mask_unit_mm", MASK_UNIT_MM))
    origin, target = np.asarray(camera.origin, float), np.asarray(camera.target, float)
    axis = (target - origin) / np.linalg.norm(target - origin)
    if "focus_distance" in camera_table:
        focus = float(camera_table["focus_distance"])
    else:
        point = np.mean(np.asarray(eyes, float), axis=0) if len(eyes) else target
        focus = float(np.dot(point - origin, axis))
    return Lens(f / (2.0 * float(fstop)) / unit, focus)
