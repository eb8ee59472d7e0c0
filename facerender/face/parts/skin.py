"""The skin: the trimmed B-spline mask, tessellated once, evaluated every frame."""

from __future__ import annotations

import numpy as np

from ...skin.tessellate import SkinMesh, tessellate
from ..geometry import MeshShape
from .base import Frame, Part

__all__ = ["SkinPart"]


class SkinPart(Part):
    """The mask's surface: ``vertices = B @ P`` for the frame's control points.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    density : int, optional
        Tessellation vertices (default :data:`facerender.skin.tessellate.DEFAULT_DENSITY`).
    mesh : SkinMesh, optional
        A tessellation of ``mask`` to reuse (the topology depends only on the knots and
        the trimming curves, not on the control points).
    """

    name = "skin"
    material = "skin"

    def __init__(self, mask, density: int | None = None, mesh: SkinMesh | None = None):
        self.mask = mask
        self.density = density
        self.mesh = mesh if mesh is not None else tessellate(mask, density)

    def shape(self, frame: Frame) -> MeshShape:
        positions, normals = self.mesh.evaluate(frame.control_points)
        return MeshShape(positions, normals, self.mesh.uv, self.mesh.faces)

    def for_mask(self, mask) -> "SkinPart":
        same = (np.array_equal(mask.u_knots, self.mask.u_knots) and np.array_equal(mask.v_knots, self.mask.v_knots)
                and len(mask.holes) == len(self.mask.holes)
                and all(a.order == b.order and np.array_equal(a.points, b.points)
                        for a, b in zip(mask.holes, self.mask.holes)))
        return SkinPart(mask, self.density, self.mesh if same else None)

