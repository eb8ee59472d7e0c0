"""The renderer's looks as physically based materials (UsdPreviewSurface, glTF PBR).

The skin's Phong preset (:data:`facerender.render.materials.SKIN`) becomes a base colour
(its kd) and a roughness: the Phong exponent n matches a Beckmann width
``alpha = sqrt(2 / (n + 2))`` (Walter et al. 2007, eq. 33, as the renderer's scalar
stand-in uses), and glTF's perceptual roughness is ``sqrt(alpha)``. The eye keeps the
renderer's sclera, iris and pupil as a base-colour texture in v (the globe's mesh maps
v = theta / pi from the pole, as Mitsuba's sphere does). A material name the table does
not know gets a neutral grey, with a warning, so a new part still exports.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..render.materials import (BROW_ALBEDO, CARUNCLE_ALBEDO, CAVITY_ALBEDO, LASH_ALBEDO, MOUTH, SKIN, eye_texture,
                                iris_degrees)
from ..render.phong import phong_to_beckmann
from ..color import to_srgb8
from .asset import Material

__all__ = ["material_for", "phong_roughness", "EYE_TEXTURE_SIZE"]

_GREY = (0.5, 0.5, 0.5)
#: (rows, columns) of the eye's texture: rows are v = theta / pi, columns do not matter.
EYE_TEXTURE_SIZE = (256, 8)
#: The cornea is smooth and wet: a sharp highlight.
_EYE_ROUGHNESS = 0.08


def phong_roughness(exponent: float) -> float:
    """glTF roughness for a Phong exponent.

    >>> round(phong_roughness(18.0), 3)
    0.562
    """
    return math.sqrt(phong_to_beckmann(exponent))


def material_for(name: str, shape=None) -> Material:
    """The PBR material for a part's material name (``"skin"``, ``"lid"``, ``"tear"``,
    ``"eye"``, ``"cavity"``, ``"caruncle"``, ``"brow"``, ``"lash"`` and the mouth's).

    ``shape``: the part's shape (an eye's sphere sets the iris' angular size).
    """
    if name in ("skin", "lid", "tear"):  # the lids are skin, the tear line wet skin
        return Material(name, tuple(SKIN["kd"]), phong_roughness(SKIN["exponent"]))
    if name in ("brow", "lash"):
        return Material(name, BROW_ALBEDO if name == "brow" else LASH_ALBEDO, 0.5)
    if name == "eye":
        rows, cols = EYE_TEXTURE_SIZE
        radius = getattr(shape, "radius", None)
        kw = {} if radius is None else {"iris_deg": iris_degrees(float(radius))}
        linear = eye_texture(height=rows, **kw)[:, :1]
        image = np.repeat(to_srgb8(linear), cols, axis=1)
        return Material(name, (1.0, 1.0, 1.0), _EYE_ROUGHNESS, base_color_texture=image)
    if name == "cavity":
        return Material(name, CAVITY_ALBEDO, 1.0)
    if name == "caruncle":
        return Material(name, CARUNCLE_ALBEDO, 0.2)
    if name in MOUTH:
        return Material(name, tuple(MOUTH[name]["kd"]), phong_roughness(MOUTH[name]["exponent"]))
    warnings.warn(f"no PBR look for material {name!r}: exported grey", stacklevel=2)
    return Material(name, _GREY, 0.6)
