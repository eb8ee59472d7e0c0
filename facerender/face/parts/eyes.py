"""Eye globes: spheres seated behind the eye openings (separate objects; they do not
stretch with the skin). Their place is the mask's (``SplinePatch.eyes``)."""

from __future__ import annotations

import numpy as np

from ..geometry import SphereShape
from .base import Frame, Part

__all__ = ["EyePart"]


class EyePart(Part):
    """One eye globe, looking out of the face.

    Parameters
    ----------
    globe : facerender.skin.EyeGlobe
        Its centre and radius (mask units) and its opening's name (``eye_l``).
    """

    material = "eye"
    moves = False

    def __init__(self, globe):
        self.globe = globe
        self.name = globe.name
        self._shape = SphereShape(np.asarray(globe.center, np.float64), float(globe.radius))

    def shape(self, frame: Frame) -> SphereShape:
        return self._shape

    def for_mask(self, mask) -> "EyePart":
        for globe in mask.eyes:
            if globe.name == self.globe.name:
                return EyePart(globe)
        raise ValueError(f"the mask has no eye {self.globe.name!r}")
