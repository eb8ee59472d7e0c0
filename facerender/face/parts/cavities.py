"""Dark cups behind the mouth and nostrils: the mask is a shell (thesis 4.2), so through
its openings one would otherwise see whatever lies behind the head.

Each cup hangs from its opening's rim *as posed*: it is rebuilt every frame from the
moved control points, so it follows the lips when the jaw drops (AU26, AU27) and stays
behind the skin when the skin beside a nostril moves (a card placed once from the rest
mask showed through as black pits at AU12).
"""

from __future__ import annotations

import numpy as np

from ...skin.tessellate import surface_basis
from ...skin.trim import curve_points
from ..geometry import MeshShape
from .base import Frame, Part

__all__ = ["CavityPart", "cavity_parts"]

#: Rim samples of a cup, and its shape: the mouth of the cup sits RIM_DEPTH behind the
#: rim (into the head, along the opening's mean inward normal) and RIM_MARGIN outside it
#: (seen along that normal), its bottom BOTTOM_DEPTH further in and BOTTOM_SCALE as wide
#: (mask units, fractions).
RIM_SAMPLES = 48
RIM_DEPTH = 0.015
RIM_MARGIN = 0.008
BOTTOM_DEPTH = 0.05
BOTTOM_SCALE = 0.55


class CavityPart(Part):
    """The cup behind one opening of the mask (any hole that is not an eye).

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    hole : str
        The opening's name (``"mouth"``, ``"nostril_l"``).
    """

    material = "cavity"
    frames_camera = False

    def __init__(self, mask, hole: str):
        self.mask = mask
        self.hole = hole
        self.name = f"cavity_{hole}"
        (trim,) = [h for h in mask.holes if h.name == hole]
        uv = curve_points(trim.points, np.linspace(0.0, 1.0, RIM_SAMPLES, endpoint=False), trim.order)
        # the rim's basis rows (surface, d/du, d/dv) stacked, dense on the columns they use:
        # one small product a frame
        stacked = np.vstack([m.toarray() for m in surface_basis(mask, uv)])
        self._cols = np.flatnonzero(np.abs(stacked).sum(axis=0))
        self._basis = np.ascontiguousarray(stacked[:, self._cols])
        n = RIM_SAMPLES
        i = np.arange(n)
        j = (i + 1) % n
        walls = np.concatenate([np.stack([i, j, n + j], 1), np.stack([i, n + j, n + i], 1)])
        bottom = np.stack([n + i, n + j, np.full(n, 2 * n)], 1)
        self._faces = np.concatenate([walls, bottom]).astype(np.int32)
        self._uv = np.zeros((2 * n + 1, 2))
        # wind the triangles counter-clockwise seen from outside the face, as the skin's
        # (the trimming curve may run either way round)
        rest = self.shape(Frame({}, mask.control_points, {}))
        p, f = rest.positions, self._faces
        facing = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]) @ rest.normals[0]
        if facing.sum() < 0:
            self._faces = self._faces[:, ::-1].copy()

    def shape(self, frame: Frame) -> MeshShape:
        flat = np.asarray(frame.control_points, np.float64).reshape(-1, 3)[self._cols]
        rim, su, sv = (self._basis @ flat).reshape(3, RIM_SAMPLES, 3)
        out = np.cross(sv, su)  # the skin's outward normal (SkinMesh.evaluate)
        out /= np.linalg.norm(out, axis=1, keepdims=True)
        axis = out.mean(axis=0)
        axis /= np.linalg.norm(axis)
        centre = rim.mean(axis=0)
        # outward across the rim, in the plane seen along the axis
        across = np.cross(np.roll(rim, -1, axis=0) - np.roll(rim, 1, axis=0), axis)
        across /= np.linalg.norm(across, axis=1, keepdims=True)
        across *= np.sign(((rim - centre) * across).sum())
        ring = rim + RIM_MARGIN * across - RIM_DEPTH * axis
        inner = centre + BOTTOM_SCALE * (ring - centre) - BOTTOM_DEPTH * axis
        positions = np.concatenate([ring, inner, (centre - (BOTTOM_DEPTH + RIM_DEPTH) * axis)[None]])
        normals = np.repeat(-axis[None], len(positions), axis=0)  # toward the camera; two-sided
        return MeshShape(positions, normals, self._uv, self._faces)

    def for_mask(self, mask) -> "CavityPart":
        if not any(h.name == self.hole for h in mask.holes):
            raise ValueError(f"the mask has no opening {self.hole!r}")
        return CavityPart(mask, self.hole)


def cavity_parts(mask) -> list[CavityPart]:
    """One cup for every opening of ``mask`` that is not an eye."""
    return [CavityPart(mask, h.name) for h in mask.holes if not h.name.startswith("eye")]
