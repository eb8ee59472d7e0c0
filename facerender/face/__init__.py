"""The face: a rig and its parts, shaped per frame (files -> model -> **shape per frame**).

:class:`Face` turns a pose into every part's geometry (:class:`FaceShape`); the parts are
in :mod:`facerender.face.parts`, their geometry kinds in :mod:`facerender.face.geometry`.
"""

from .face import Face, FaceShape, default_parts
from .geometry import CardShape, MeshShape, SphereShape

__all__ = ["Face", "FaceShape", "default_parts", "MeshShape", "SphereShape", "CardShape"]
