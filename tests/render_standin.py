"""A stand-in rig for the render tests: the real default mask, one fake two-sided AU.

The render tests need only what a Face uses of a Rig (``mask``, ``rest_pose``,
``check_pose``, ``control_points``, ``zipper_keys``), so they do not depend on the muscle
files. The fake AU "AU99" lifts the top four rows of the grid (side 0 the face's left
half, side 1 the right) by its length.
"""

from __future__ import annotations

import functools

import numpy as np

from facerender.errors import InputError

ZIPMAX = 0.2

# Named tolerances of the render tests (to move into tests/tolerances.py, which the
# render tests do not own).
# Significance level of mitsuba.chi2's goodness-of-fit test of BSDF sampling.
CHI2_SIGNIFICANCE = 0.01
# A Monte Carlo albedo estimate of a BSDF may exceed 1 by at most this (sampling noise).
ALBEDO_SLACK = 1e-2
# Smallest mean linear radiance of the lit face in a tiny test render ("not black").
MIN_FACE_RADIANCE = 0.02


class StandInRig:
    def __init__(self, mask):
        self.mask = mask
        self._keys = [("AU99", 0), ("AU99", 1)]

    def zipper_keys(self):
        return list(self._keys)

    def rest_pose(self):
        return {k: 0.0 for k in self._keys}

    def check_pose(self, pose):
        full = self.rest_pose()
        for k, z in pose.items():
            if k not in full:
                raise InputError(f"unknown zipper {k!r}")
            if not 0.0 <= float(z) <= ZIPMAX:
                raise InputError(f"zipper {k!r}: length {z} outside [0, {ZIPMAX}]")
            full[k] = float(z)
        return full

    def control_points(self, pose):
        P = np.array(self.mask.control_points, dtype=np.float64, copy=True)
        C = P.shape[1]
        P[:4, C // 2:, 2] += float(pose.get(("AU99", 0), 0.0))
        P[:4, : C // 2, 2] += float(pose.get(("AU99", 1), 0.0))
        return P


@functools.lru_cache(maxsize=1)
def standin():
    """A Face of the stand-in rig with a coarse tessellation, shared by a session's tests."""
    from facerender.face import Face
    from facerender.skin.sculpt import sculpt_default

    return Face(StandInRig(sculpt_default()), density=3000)


def poses(n=4):
    """n poses: the left brow lifting from 0 to ZIPMAX."""
    return [{("AU99", 0): ZIPMAX * k / max(1, n - 1), ("AU99", 1): 0.0} for k in range(n)]
