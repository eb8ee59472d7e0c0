"""The face's parts as Mitsuba shapes: each geometry kind to its own shape.

- :class:`~facerender.face.geometry.MeshShape` -> an in-memory ``mi.Mesh``
  (:class:`~facerender.render.mesh.SceneMesh`), updated in place when the part moves;
- :class:`~facerender.face.geometry.SphereShape` -> Mitsuba's exact ``sphere``, its pole
  (local +z) turned to ``forward``;
- :class:`~facerender.face.geometry.CardShape` -> a ``rectangle`` facing ``forward``.
"""

from __future__ import annotations

import numpy as np

from ..face.geometry import CardShape, MeshShape, SphereShape
from .mesh import SceneMesh
from .scene import look_at

__all__ = ["part_shape"]


def part_shape(name: str, shape, bsdf: dict):
    """A ``mi.load_dict`` shape (a dict, or a :class:`SceneMesh`'s ``mi.Mesh``) for one
    part's ``shape``; returns ``(entry, scene_mesh or None)``."""
    import mitsuba as mi

    if isinstance(shape, MeshShape):
        m = SceneMesh(name, shape.uv, shape.faces, shape.positions, shape.normals, bsdf)
        return m.mesh, m
    c = np.asarray(shape.center, float)
    to = c + np.asarray(shape.forward, float)
    frame = look_at(c, to, shape.up)
    if isinstance(shape, SphereShape):
        return {"type": "sphere", "to_world": frame @ mi.ScalarTransform4f().scale(float(shape.radius)),
                "bsdf": bsdf}, None
    if isinstance(shape, CardShape):
        hx, hz = shape.half_size
        return {"type": "rectangle", "to_world": frame @ mi.ScalarTransform4f().scale([hx, hz, 1.0]), "bsdf": bsdf}, None
    raise TypeError(f"part {name!r}: no Mitsuba shape for {type(shape).__name__}")
