"""The face's parts, one module each: a new part (teeth, lids, brows) is a new module
here and one line in :func:`facerender.face.face.default_parts`."""

from .base import Frame, Part
from .cavities import CavityPart, cavity_parts
from .eyes import EyePart
from .skin import SkinPart

__all__ = ["Frame", "Part", "SkinPart", "EyePart", "CavityPart", "cavity_parts"]
