"""What the Action Units do to the eyes: how far each one closes or raises a lid, and how
far each one turns a globe.

The lid and gaze AUs are thesis-format data like every other AU (``data/rig/auN/``: a
zipper, and muscles that move the skin around the eye a little); what their zippers do
to the *parts* (the globes turn, the lid margins slide over them) is this table, read by
:class:`~facerender.face.parts.eyes.EyePart` and :class:`~facerender.face.parts.lids.LidPart`
from ``frame.pose`` every frame. An AU acts in proportion to its zipper's fraction
``a = z / zipmax`` in [0, 1]; an AU the rig does not have acts not at all.

Combination, for one eye (docs/muscles.md, "Lids and gaze"):

- **closing**: each AU closes a lid by a fraction ``w a`` of the way to the closure line
  (where the two margins meet); several combine as independent closures,
  ``k = 1 - prod(1 - w_i a_i)`` (continuous, order-free, never past 1: 43 + 45 is closed,
  not "more than closed");
- **raising** (AU5): degrees added to the upper margin's height, ``sum(r_i a_i)``;
- **gaze**: degrees of yaw (toward the face's left, +x) and pitch (up) add up,
  ``sum(angle_i a_i)``: 61 + 62 at equal lengths looks straight ahead.

FACS (Ekman, Friesen & Hager 2002): 5 upper lid raiser, 41 lid droop, 42 slit, 43 eyes
closed, 45 blink, 46 wink; 6 cheek raiser and 7 lid tightener (44 squint, its extreme)
raise the lower lid over the eye; 61-64 eyes left, right, up, down.

Notes
-----
=============  ====================================================
quantity       unit / range
=============  ====================================================
close_*        fraction of the way to closed at zipmax, [0, 1]
raise_upper    degrees at zipmax
yaw, pitch     degrees at zipmax; yaw > 0 toward +x, pitch > 0 up
=============  ====================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LidAction", "GazeAction", "LID_ACTIONS", "GAZE_ACTIONS", "EyeDrive", "LidState", "eye_side",
           "gaze_direction", "look_angles", "gaze_terms"]


@dataclass(frozen=True)
class LidAction:
    """What one AU does to the lids of an eye at its zipmax."""

    close_upper: float = 0.0
    close_lower: float = 0.0
    raise_upper: float = 0.0


@dataclass(frozen=True)
class GazeAction:
    """How far one AU turns a globe at its zipmax (degrees)."""

    yaw: float = 0.0
    pitch: float = 0.0


_CLOSED = LidAction(close_upper=1.0, close_lower=1.0)

#: AU name -> its action on the lids. 41-43 are FACS' closing series (droop, slit,
#: closed); the lower lid moves little in a closure (it meets the upper one below the
#: middle of the eye). 6, 7 and 44 raise the lower lid "up over the eyeball" (thesis 3.1);
#: 6 mostly through its skin, the cheek pushing the lower lid up (aperture.py, CARRY).
LID_ACTIONS = {
    "AU5": LidAction(raise_upper=16.0),
    "AU41": LidAction(close_upper=0.35),
    "AU42": LidAction(close_upper=0.8, close_lower=0.4),
    "AU43": _CLOSED,
    "AU45": _CLOSED,
    "AU46": _CLOSED,
    "AU6": LidAction(close_lower=0.1),
    "AU7": LidAction(close_upper=0.08, close_lower=0.5),
    "AU44": LidAction(close_upper=0.4, close_lower=0.65),
}

#: AU name -> its turn of the globes at zipmax. People turn their eyes up to about 45
#: degrees but rarely past 30 before the head follows.
GAZE_ACTIONS = {
    "AU61": GazeAction(yaw=30.0),
    "AU62": GazeAction(yaw=-30.0),
    "AU63": GazeAction(pitch=22.0),
    "AU64": GazeAction(pitch=-25.0),
}


def eye_side(name: str) -> int:
    """The zipper side of an eye part or globe: ``eye_l`` (the face's left) is side 0,
    ``eye_r`` side 1.

    >>> eye_side("eye_l"), eye_side("lid_r")
    (0, 1)
    """
    if name.endswith("_l"):
        return 0
    if name.endswith("_r"):
        return 1
    raise ValueError(f"{name!r} names no side (expected a name ending in _l or _r)")


@dataclass(frozen=True)
class LidState:
    """One eye's lids in one frame: the closing of each (0 open .. 1 closed) and the
    upper margin's raise (degrees)."""

    close_upper: float = 0.0
    close_lower: float = 0.0
    raise_upper: float = 0.0


@dataclass(frozen=True)
class EyeDrive:
    """The zippers of a rig that act on one eye.

    Attributes
    ----------
    lids : tuple of ((au_name, side), zipmax, LidAction)
    gaze : tuple of ((au_name, side), zipmax, GazeAction)
        A MEDIAL AU (one zipper) acts on both eyes through its side 0.
    """

    lids: tuple = ()
    gaze: tuple = ()

    @classmethod
    def from_rig(cls, rig, side: int) -> "EyeDrive":
        """The lid and gaze AUs ``rig`` has, for the eye on ``side`` (0 left, 1 right)."""
        lids, gaze = [], []
        for au in getattr(rig, "action_units", ()):
            key = (au.name, side if len(au.zippers) > 1 else 0)
            if au.name in LID_ACTIONS:
                lids.append((key, float(au.zipmax), LID_ACTIONS[au.name]))
            if au.name in GAZE_ACTIONS:
                gaze.append((key, float(au.zipmax), GAZE_ACTIONS[au.name]))
        return cls(tuple(lids), tuple(gaze))

    @staticmethod
    def _fraction(pose, key, zipmax) -> float:
        return min(max(float(pose.get(key, 0.0)), 0.0), zipmax) / zipmax

    def gaze_angles(self, pose) -> tuple[float, float]:
        """(yaw, pitch) in degrees for ``pose``."""
        yaw = pitch = 0.0
        for key, zipmax, act in self.gaze:
            a = self._fraction(pose, key, zipmax)
            yaw += act.yaw * a
            pitch += act.pitch * a
        return yaw, pitch

    def lid_state(self, pose) -> LidState:
        """The lids' :class:`LidState` for ``pose``."""
        open_u = open_l = 1.0
        raise_u = 0.0
        for key, zipmax, act in self.lids:
            a = self._fraction(pose, key, zipmax)
            open_u *= 1.0 - act.close_upper * a
            open_l *= 1.0 - act.close_lower * a
            raise_u += act.raise_upper * a
        return LidState(1.0 - open_u, 1.0 - open_l, raise_u)


def gaze_direction(yaw: float, pitch: float) -> tuple[np.ndarray, np.ndarray]:
    """The line of sight and the up vector, (3,) float64 each, of a globe turned by
    ``yaw`` degrees toward +x and ``pitch`` degrees up from straight ahead (-y).

    >>> f, u = gaze_direction(0.0, 0.0)
    >>> f.tolist(), u.tolist()
    ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0])
    """
    y, p = np.radians(yaw), np.radians(pitch)
    forward = np.array([np.sin(y) * np.cos(p), -np.cos(y) * np.cos(p), np.sin(p)])
    up = np.array([-np.sin(y) * np.sin(p), np.cos(y) * np.sin(p), np.cos(p)])
    return forward + 0.0, up + 0.0


def look_angles(centre, target) -> tuple[float, float]:
    """(yaw, pitch) in degrees that turn a globe at ``centre`` to look at ``target`` (both
    (3,), mask units): :func:`gaze_direction` of them points from the one to the other.

    >>> [round(a, 9) for a in look_angles((0.0, 0.0, 0.0), (1.0, -1.0, 0.0))]
    [45.0, 0.0]
    """
    v = np.asarray(target, np.float64) - np.asarray(centre, np.float64)
    return float(np.degrees(np.arctan2(v[0], -v[1]))), float(np.degrees(np.arctan2(v[2], np.hypot(v[0], v[1]))))


def gaze_terms(rig, target) -> list:
    """The gaze zippers that turn each of ``rig``'s globes to ``target``: a list of
    ``(au_name, side, fraction of zipmax, degrees wanted)``, one term per eye and axis
    that turns (61 or 62 for yaw, 63 or 64 for pitch). Each eye turns on its own, so a
    near target makes the eyes converge.

    Raises
    ------
    ValueError
        The target is not in front of the eyes, the rig has no gaze AU for a direction,
        or an eye would turn further than its AU reaches (the message says which).
    """
    names = set(rig.au_names())
    out = []
    for globe in rig.mask.eyes:
        side = eye_side(globe.name)
        if target[1] >= globe.center[1] - globe.radius:
            raise ValueError(f"the look target {tuple(float(x) for x in target)} is not in front of {globe.name} "
                             f"(its y must be below {globe.center[1] - globe.radius:.3g})")
        for axis, angle in zip(("yaw", "pitch"), look_angles(globe.center, target)):
            if abs(angle) < 1e-12:
                continue
            choices = [(n, getattr(a, axis)) for n, a in GAZE_ACTIONS.items()
                       if n in names and getattr(a, axis) * angle > 0]
            if not choices:
                raise ValueError(f"looking there turns {globe.name} {'left' if axis == 'yaw' and angle > 0 else ''}"
                                 f"{'right' if axis == 'yaw' and angle < 0 else ''}"
                                 f"{'up' if axis == 'pitch' and angle > 0 else ''}"
                                 f"{'down' if axis == 'pitch' and angle < 0 else ''}, and the rig has no gaze AU "
                                 "for that (AU61-64)")
            name, reach = choices[0]
            fraction = angle / reach
            if fraction > 1.0 + 1e-12:
                raise ValueError(f"looking there turns {globe.name} {abs(angle):.1f} degrees "
                                 f"{'sideways' if axis == 'yaw' else 'up or down'}; {name} reaches {abs(reach):g}")
            au = next(a for a in rig.action_units if a.name == name)
            out.append((name, side if len(au.zippers) > 1 else 0, min(fraction, 1.0), angle))
    return out
