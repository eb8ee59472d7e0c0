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
    pixels_per_unit : float, optional
        Tessellate adaptively for this screen scale (:mod:`facerender.skin.adaptive`):
        triangles where the face curves, few where it is flat; None: the uniform lattice.
    """

    name = "skin"
    material = "skin"

    def __init__(self, mask, density: int | None = None, mesh: SkinMesh | None = None,
                 pixels_per_unit: float | None = None):
        self.mask = mask
        self.density = density
        self.pixels_per_unit = pixels_per_unit
        if mesh is None:
            if pixels_per_unit is not None:
                from ...skin.adaptive import lattice_density

                density = lattice_density(density, pixels_per_unit)
            mesh = tessellate(mask, density, pixels_per_unit=pixels_per_unit)
        self.mesh = mesh

    def shape(self, frame: Frame) -> MeshShape:
        positions, normals = self.mesh.evaluate(frame.control_points)
        return MeshShape(positions, normals, self.mesh.uv, self.mesh.faces)

    def for_mask(self, mask) -> "SkinPart":
        same = (np.array_equal(mask.u_knots, self.mask.u_knots) and np.array_equal(mask.v_knots, self.mask.v_knots)
                and len(mask.holes) == len(self.mask.holes)
                and all(a.order == b.order and np.array_equal(a.points, b.points)
                        for a, b in zip(mask.holes, self.mask.holes)))
        return SkinPart(mask, self.density, self.mesh if same else None, self.pixels_per_unit)

    def for_screen(self, pixels_per_unit: float) -> "SkinPart":
        return SkinPart(self.mask, self.density, pixels_per_unit=float(pixels_per_unit))

