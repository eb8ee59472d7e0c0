"""The moving parts: built once as Mitsuba shapes, updated in place per frame.

Per frame only what moves changes: a mesh's positions and normals (its topology and uv
are fixed per part), a sphere's transform (a globe turning with the gaze), curves'
control points (brows and lashes). The update goes through ``mi.traverse(scene)``: every
moving part sets its parameters (``<name>.vertex_positions`` and ``.vertex_normals``;
``<name>.to_world``; ``<name>.control_points``), then one
``params.update()`` rebuilds the acceleration structure. The scene is never reloaded
per frame (reloading leaks, and costs far more; see ``bench/bench_render.py``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["SceneMesh", "SceneSphere", "SceneCurves", "MeshUpdater", "mesh_bounds"]


def mesh_bounds(positions: np.ndarray) -> np.ndarray:
    """(2, 3) float64: the min and max corner of ``positions (N, 3)``."""
    p = np.asarray(positions, float)
    return np.stack([p.min(axis=0), p.max(axis=0)])


class SceneMesh:
    """One part's triangle mesh as a Mitsuba mesh.

    Parameters
    ----------
    name : str
        The mesh's id in the scene (its parameters are ``<name>.vertex_positions``...).
    uv : (N, 2) float
    faces : (F, 3) int
    positions, normals : (N, 3) float
        The first frame's shape.
    bsdf : dict
        A ``mi.load_dict`` BSDF dict.
    interior : dict, optional
        A medium's ``mi.load_dict`` dict: the mesh is a closed surface around it
        (:mod:`.sss`).
    """

    def __init__(self, name: str, uv, faces, positions, normals, bsdf: dict, interior: dict | None = None):
        import mitsuba as mi

        uv = np.asarray(uv, np.float32)
        faces = np.ascontiguousarray(faces, np.uint32)
        n, f = len(uv), len(faces)
        if faces.size and int(faces.max()) >= n:
            raise ValueError(f"face index {int(faces.max())} out of range for {n} vertices")
        props = mi.Properties()
        props["bsdf"] = mi.load_dict(bsdf)
        if interior is not None:
            props["interior"] = mi.load_dict(interior)
        self.name = name
        self.vertex_count = n
        self.mesh = mi.Mesh(name, n, f, props=props, has_vertex_normals=True, has_vertex_texcoords=True)
        params = mi.traverse(self.mesh)
        # The buffers' own types: mi.Float / mi.UInt32 in JIT variants, dynamic arrays
        # (drjit.scalar.ArrayXf / ArrayXu) in scalar ones.
        self.float_type = type(params["vertex_positions"])
        params["faces"] = type(params["faces"])(faces.ravel())
        params["vertex_texcoords"] = self.float_type(uv.ravel())
        params["vertex_positions"] = self.float_type(self.flat(positions))
        params["vertex_normals"] = self.float_type(self.flat(normals))
        params.update()

    def flat(self, a) -> np.ndarray:
        """``a`` as the contiguous float32 (N * 3,) buffer Mitsuba takes."""
        a = np.asarray(a, np.float32)
        if a.shape != (self.vertex_count, 3):
            raise ValueError(f"{self.name}: expected ({self.vertex_count}, 3) positions or normals, got {a.shape}")
        return np.ascontiguousarray(a).ravel()

    def keys(self) -> list:
        """The scene parameters a frame sets."""
        return [f"{self.name}.vertex_positions", f"{self.name}.vertex_normals"]

    def set(self, params, shape) -> None:
        """Put ``shape`` (a MeshShape of this part) into ``params`` (not yet updated)."""
        params[f"{self.name}.vertex_positions"] = self.float_type(self.flat(shape.positions))
        params[f"{self.name}.vertex_normals"] = self.float_type(self.flat(shape.normals))


class SceneSphere:
    """A sphere part that moves (a globe turning): its ``to_world`` set per frame.

    Parameters
    ----------
    name : str
        The shape's id in the scene.
    transform : callable
        ``transform(shape) -> mi.ScalarTransform4f`` (:func:`facerender.render.parts.sphere_transform`).
    """

    def __init__(self, name: str, transform):
        self.name = name
        self.transform = transform

    def keys(self) -> list:
        return [f"{self.name}.to_world"]

    def set(self, params, shape) -> None:
        params[f"{self.name}.to_world"] = self.transform(shape)


#: Every ``linearcurve`` holds a multiple of this many segments (the rest are hidden
#: stubs). Mitsuba's linearcurve bakes its segment count into the render kernel as a
#: constant, and Dr.Jit's merging of the shapes' look-alike intersection routines then
#: varies from render to render when the counts differ (brows 1,600 segments, lashes 400
#: and 200): the kernel differed on every frame of one pose and LLVM compiled it again,
#: ~2.2 s a frame. With one count the kernel is one kernel.
CURVE_SEGMENTS = 2048


class SceneCurves:
    """Strands (a :class:`~facerender.face.geometry.StrandShape`) as one Mitsuba
    ``linearcurve`` shape: straight segments between the strands' points, round, the radius
    varying along them. Linear, not ``bsplinecurve``: a linear curve passes through its
    points, so a strand's root is its skin point (a uniform B-spline's does not pass
    through its first control point) and the exported polylines are the curves drawn.

    Mitsuba reads curves only from a file: the first frame's strands are written to a
    temporary file, loaded and the file deleted; per frame ``<name>.control_points``
    (x, y, z, radius per point) is set in place. The shape's segments are padded to a
    multiple of :data:`CURVE_SEGMENTS` with one-segment stubs of radius 0 at the first
    strand's root (no ray hits them).

    Parameters
    ----------
    name : str
    shape : StrandShape
    bsdf : dict
        Its BSDF (the ``hair`` plugin for brows and lashes).
    """

    def __init__(self, name: str, shape, bsdf: dict):
        import os
        import tempfile

        import mitsuba as mi

        self.name = name
        points = np.asarray(shape.points, np.float64)
        self.strands, self.per_strand = points.shape[:2]
        segments = self.strands * (self.per_strand - 1)
        self.stubs = -segments % CURVE_SEGMENTS
        self.count = self.strands * self.per_strand + 2 * self.stubs
        with tempfile.TemporaryDirectory(prefix="facerender-curves-") as d:
            path = os.path.join(d, f"{name}.txt")
            with open(path, "w", encoding="ascii") as f:
                for strand, radii in zip(points, np.asarray(shape.radii, np.float64)):
                    np.savetxt(f, np.column_stack([strand, radii]), fmt="%.9g")
                    f.write("\n")
                root = " ".join(f"{x:.9g}" for x in points[0, 0])
                f.write(f"{root} 0\n{root} 0\n\n" * self.stubs)  # the stubs, one block written once
            self.shape = mi.load_dict({"type": "linearcurve", "id": name, "filename": path, "bsdf": bsdf})
        self.float_type = type(mi.traverse(self.shape)["control_points"])

    def keys(self) -> list:
        return [f"{self.name}.control_points"]

    def set(self, params, shape) -> None:
        pr = np.concatenate([np.asarray(shape.points, np.float32), np.asarray(shape.radii, np.float32)[..., None]],
                            axis=-1)
        if pr.shape[:2] != (self.strands, self.per_strand):
            raise ValueError(f"{self.name}: expected {self.strands} strands of {self.per_strand} points, "
                             f"got {pr.shape[0]} of {pr.shape[1]}")
        stubs = np.zeros((2 * self.stubs, 4), np.float32)
        stubs[:, :3] = pr[0, 0, :3]
        params[f"{self.name}.control_points"] = self.float_type(np.concatenate([pr.reshape(-1, 4), stubs]).ravel())


class MeshUpdater:
    """Sets the moving parts of a loaded scene from a frame's shapes, in one update.

    Parameters
    ----------
    scene : mi.Scene
        The loaded scene holding ``meshes``.
    meshes : iterable of SceneMesh, SceneSphere, ...
        The parts whose shape changes with the pose: each names the parameters it sets
        (``keys()``) and sets them from its part's shape (``set(params, shape)``).
    """

    def __init__(self, scene, meshes):
        import mitsuba as mi

        self.meshes = list(meshes)
        params = mi.traverse(scene)
        keys = [k for m in self.meshes for k in m.keys()]
        missing = [k for k in keys if k not in params]
        if missing:
            raise RuntimeError(f"scene has no parameters {missing}: are the moving parts in it under their names?")
        params.keep(keys)
        self._params = params

    def update(self, shapes: dict) -> None:
        """Set every moving part from ``shapes`` {part name: shape}, then rebuild once."""
        if not self.meshes:
            return
        p = self._params
        for m in self.meshes:
            m.set(p, shapes[m.name])
        p.update()
