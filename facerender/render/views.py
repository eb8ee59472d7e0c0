"""Views of the face for stimulus sets: the whole look turned about the face.

A view of yaw ``a`` degrees turns the scene's camera, lights and backdrop together about
the vertical axis through the mask's origin (x = y = 0): the face is seen from the side
in the same light, as if it had turned its head by ``-a`` in the studio. Positive yaws
bring the camera round to the face's left (+x), so the left cheek shows. (Turning the
camera alone would put it behind the bundled looks' light panels, which stand beside the
camera.) A camera with ``framing = "fit"`` frames the face again from the turned
direction, so it fills the frame from every view.
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np

from .scene import SceneSpec

__all__ = ["turn", "turned_scene"]


def turn(v, yaw: float) -> np.ndarray:
    """``v`` (3,) turned by ``yaw`` degrees about z (counter-clockwise seen from above).

    >>> turn([0.0, 1.0, 0.0], 90).round(12).tolist()
    [-1.0, 0.0, 0.0]
    """
    a = math.radians(float(yaw))
    c, s = math.cos(a), math.sin(a)
    x, y, z = (float(t) for t in v)
    return np.array([c * x - s * y, s * x + c * y, z])


def turned_scene(spec: SceneSpec, yaw: float) -> SceneSpec:
    """``spec`` with its camera, lights and backdrop turned by ``yaw`` degrees about z."""
    if float(yaw) == 0.0:
        return spec
    data = copy.deepcopy(spec.data)
    cam = data["camera"]
    if cam.get("framing", "fit") == "fit":
        cam["direction"] = turn(cam["direction"], yaw).tolist()
    else:
        cam["origin"] = turn(cam["origin"], yaw).tolist()
        cam["target"] = turn(cam["target"], yaw).tolist()
    for light in data.get("light", []):
        light["position"] = turn(light["position"], yaw).tolist()
        if "target" in light:
            light["target"] = turn(light["target"], yaw).tolist()
    if "backdrop" in data:
        b = data["backdrop"]
        b["position"] = turn(b["position"], yaw).tolist()
        # its face turns too (the scene's default faces -y, the front camera): at a yaw of
        # 90 an unturned backdrop stood edge-on across the frame
        b["normal"] = turn(b.get("normal", [0.0, -1.0, 0.0]), yaw).tolist()
    return replace(spec, data=data)
