"""Eye globes: spheres seated behind the eye openings (separate objects; they do not
stretch with the skin). Their place is the mask's (``SplinePatch.eyes``); they turn about
their centres for the gaze AUs 61-64 (:mod:`facerender.face.parts.eyerig`)."""

from __future__ import annotations

import numpy as np

from ..geometry import SphereShape
from .base import Frame, Part
from .eyerig import EyeDrive, eye_side, gaze_direction

__all__ = ["EyePart"]


class EyePart(Part):
    """One eye globe, looking out of the face, turned by the gaze AUs.

    Parameters
    ----------
    globe : facerender.skin.EyeGlobe
        Its centre and radius (mask units) and its opening's name (``eye_l``).
    drive : EyeDrive, optional
        The zippers that turn it (:meth:`EyeDrive.from_rig`); None: it never turns.
    """

    material = "eye"

    def __init__(self, globe, drive: EyeDrive | None = None):
        self.globe = globe
        self.name = globe.name
        self.drive = drive or EyeDrive()
        self.moves = bool(self.drive.gaze)
        self._rest = SphereShape(np.asarray(globe.center, np.float64), float(globe.radius))

    @classmethod
    def for_rig(cls, globe, rig) -> "EyePart":
        """The globe turned by whatever gaze AUs ``rig`` has, on its side."""
        return cls(globe, EyeDrive.from_rig(rig, eye_side(globe.name)))

    def angles(self, pose) -> tuple[float, float]:
        """(yaw, pitch) in degrees: yaw toward the face's left (+x), pitch up."""
        return self.drive.gaze_angles(pose)

    def shape(self, frame: Frame) -> SphereShape:
        yaw, pitch = self.angles(frame.pose)
        if yaw == 0.0 and pitch == 0.0:
            return self._rest
        forward, up = gaze_direction(yaw, pitch)
        return SphereShape(self._rest.center, self._rest.radius, tuple(forward), tuple(up))

    def for_mask(self, mask) -> "EyePart":
        for globe in mask.eyes:
            if globe.name == self.globe.name:
                return EyePart(globe, self.drive)
        raise ValueError(f"the mask has no eye {self.globe.name!r}")
