"""The face's parts as Mitsuba shapes: each geometry kind to its own shape.

- :class:`~facerender.face.geometry.MeshShape` -> an in-memory ``mi.Mesh``
  (:class:`~facerender.render.mesh.SceneMesh`), updated in place when the part moves;
- :class:`~facerender.face.geometry.SphereShape` -> Mitsuba's exact ``sphere``, its pole
  (local +z) turned to ``forward`` (:class:`~facerender.render.mesh.SceneSphere`: its
  transform set per frame when the part moves, a globe turning with the gaze);
- :class:`~facerender.face.geometry.CardShape` -> a ``rectangle`` facing ``forward``;
- :class:`~facerender.face.geometry.StrandShape` -> a ``linearcurve``
  (:class:`~facerender.render.mesh.SceneCurves`: its control points set per frame).
"""

from __future__ import annotations

import numpy as np

from ..face.geometry import CardShape, MeshShape, SphereShape, StrandShape
from .mesh import SceneCurves, SceneMesh, SceneSphere
from .scene import look_at

__all__ = ["part_shape", "sphere_transform"]


def sphere_transform(shape: SphereShape):
    """``mi.ScalarTransform4f``: the unit sphere to ``shape``, its pole along ``forward``."""
    import mitsuba as mi

    c = np.asarray(shape.center, float)
    return look_at(c, c + np.asarray(shape.forward, float), shape.up) @ mi.ScalarTransform4f().scale(float(shape.radius))


def part_shape(name: str, shape, bsdf: dict):
    """A ``mi.load_dict`` shape (a dict, or a :class:`SceneMesh`'s ``mi.Mesh``) for one
    part's ``shape``; returns ``(entry, mover)``, the mover setting the shape's
    parameters per frame (:class:`SceneMesh`, :class:`SceneSphere`) or None (a card
    never moves)."""
    import mitsuba as mi

    if isinstance(shape, MeshShape):
        m = SceneMesh(name, shape.uv, shape.faces, shape.positions, shape.normals, bsdf)
        return m.mesh, m
    if isinstance(shape, SphereShape):
        return {"type": "sphere", "to_world": sphere_transform(shape), "bsdf": bsdf}, SceneSphere(name, sphere_transform)
    if isinstance(shape, StrandShape):
        c = SceneCurves(name, shape, bsdf)
        return c.shape, c
    if isinstance(shape, CardShape):
        c = np.asarray(shape.center, float)
        frame = look_at(c, c + np.asarray(shape.forward, float), shape.up)
        hx, hz = shape.half_size
        return {"type": "rectangle", "to_world": frame @ mi.ScalarTransform4f().scale([hx, hz, 1.0]), "bsdf": bsdf}, None
    raise TypeError(f"part {name!r}: no Mitsuba shape for {type(shape).__name__}")
