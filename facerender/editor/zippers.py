"""The zippers of the editor: lengths (the pose), symmetry per AU, markers on strips.

A drag slides a marker along its strip only (SPEC.md section 4): the cursor ray is taken
to the point of the strip's line nearest it, clamped to [0, zipmax].

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
positions, rays        mask units, object space
zipper length z        mask units, in [0, zipmax]
=====================  =======================================================
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..muscles.model import Symmetry
from .view import ray_line_parameter

__all__ = ["ZipperBoard", "key_label", "parse_length"]


def key_label(rig, key) -> str:
    """The zipper's label as its .au file gives it (``"AU1L"``)."""
    return rig.zipper(key).label


def parse_length(text, what: str, zipmax: float) -> float:
    """A zipper length typed by the user: a plain decimal number in [0, zipmax].

    Nothing is guessed: ``"0,05"`` (a decimal comma), ``"1e309"`` (infinite), ``""`` and
    ``"nan"`` are refused, and so is a number outside the range (it is not clamped).

    >>> parse_length("0.05", "AU1L", 0.2)
    0.05
    >>> parse_length("0,05", "AU1L", 0.2)
    Traceback (most recent call last):
    ...
    facerender.errors.InputError: AU1L: expected a number like 0.05 in [0, 0.2], got '0,05'
    """
    if isinstance(text, bool):
        raise InputError(f"{what}: expected a number like 0.05 in [0, {zipmax:g}], got {text!r}")
    if isinstance(text, (int, float)):
        z = float(text)
    else:
        s = str(text).strip()
        try:
            z = float(s) if s and all(ch in "0123456789.+-eE" for ch in s) else math.nan
        except ValueError:
            z = math.nan
        if not math.isfinite(z):
            raise InputError(f"{what}: expected a number like 0.05 in [0, {zipmax:g}], got {text!r}")
    if not (math.isfinite(z) and 0.0 <= z <= zipmax):
        raise InputError(f"{what}: {z:g} is outside [0, {zipmax:g}]")
    return z


class ZipperBoard:
    """The zipper lengths of one rig, with symmetry switchable per AU.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    """

    def __init__(self, rig):
        self.rig = rig
        self.lengths = rig.rest_pose()
        self.symmetry_on = {au.name: au.symmetry == Symmetry.ON for au in rig.action_units}

    # -- geometry of the strips ------------------------------------------------------
    def keys(self) -> list:
        return self.rig.zipper_keys()

    def zipmax(self, key) -> float:
        return self.rig.zipmax(key)

    def direction(self, key) -> np.ndarray:
        """(3,) float64: unit(origin - zipper point), the way the marker slides."""
        z = self.rig.zipper(key)
        d = np.subtract(z.origin, z.point)
        return d / np.linalg.norm(d)

    def strip(self, key) -> tuple[np.ndarray, np.ndarray]:
        """The strip's two ends: the zipper point and the marker's end of travel.

        The strip runs toward the origin for ``max(|origin - zipper|, zipmax)`` so the
        marker never leaves it (AU2's zipmax passes its origin).
        """
        z = self.rig.zipper(key)
        start = np.asarray(z.point, dtype=np.float64)
        reach = max(float(np.linalg.norm(np.subtract(z.origin, z.point))), self.zipmax(key))
        return start, start + reach * self.direction(key)

    def marker(self, key) -> np.ndarray:
        """(3,) float64: ``zipper + z * unit(origin - zipper)`` at the current length."""
        return self.rig.marker(key, self.lengths[key])

    # -- changing lengths ------------------------------------------------------------
    def partner(self, key):
        """The other side's key when the AU's symmetry is on, else None."""
        name, side = key
        if self.symmetry_on.get(name) and len(self.rig.action_unit(name).zippers) == 2:
            return (name, 1 - side)
        return None

    def set_length(self, key, z: float) -> dict:
        """Set zipper ``key`` to ``z`` clamped to [0, zipmax] (and its partner when the
        symmetry is on). Returns ``{key: length}`` of the zippers that changed.

        Raises
        ------
        InputError
            An unknown key or a length that is not a finite number.
        """
        self.rig.zipper(key)  # InputError for an unknown key
        try:
            z = float(z)
        except (TypeError, ValueError):
            raise InputError(f"{key_label(self.rig, key)}: expected a length, got {z!r}") from None
        if not np.isfinite(z):
            raise InputError(f"{key_label(self.rig, key)}: expected a finite length, got {z}")
        z = float(np.clip(z, 0.0, self.zipmax(key)))
        changed = {}
        for k in (key, self.partner(key)):
            if k is not None and self.lengths[k] != z:
                self.lengths[k] = z
                changed[k] = z
        return changed

    def drag(self, key, ray_origin, ray_direction) -> dict:
        """Slide ``key``'s marker to where its strip passes nearest the cursor ray.

        The marker stays on the strip: the length is the ray's closest point projected
        onto the strip's line, clamped to [0, zipmax].
        """
        s = ray_line_parameter(self.rig.zipper(key).point, self.direction(key), ray_origin, ray_direction)
        return self.set_length(key, s)

    def set_symmetry(self, au_name: str, on: bool) -> dict:
        """Switch an AU's symmetry; switching it on brings the right side to the left's
        length. Returns the zippers that changed. A MEDIAL AU has no symmetry to switch."""
        au = self.rig.action_unit(au_name)
        if au.symmetry == Symmetry.MEDIAL:
            raise InputError(f"{au_name} is MEDIAL: it has one zipper and no symmetry to switch")
        self.symmetry_on[au_name] = bool(on)
        if on:
            return self.set_length((au_name, 0), self.lengths[(au_name, 0)])  # partner follows
        return {}

    def set_pose(self, pose) -> dict:
        """Set every zipper from ``pose`` (keys not given go to 0), ignoring symmetry."""
        full = self.rig.check_pose(pose)
        changed = {k: v for k, v in full.items() if self.lengths[k] != v}
        self.lengths.update(full)
        return changed

    def reset(self) -> dict:
        """Every zipper back to 0: the rest face."""
        return self.set_pose({})

    def pose(self) -> dict:
        """A copy of the current pose ``{(au_name, side): length}``."""
        return dict(self.lengths)
