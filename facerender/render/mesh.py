"""The mesh bridge: the face built once as an in-memory ``mi.Mesh``, updated in place.

Per frame only the positions and normals change (the topology and uv come from the
:class:`~facerender.skin.tessellate.SkinMesh`, computed once per mask). The update goes
through ``mi.traverse(scene)``: ``vertex_positions`` and ``vertex_normals`` are set
together and ``params.update()`` rebuilds the acceleration structure. The scene is never
reloaded per frame (reloading leaks, and costs far more; see ``bench/bench_render.py``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["FaceMesh", "mesh_bounds"]


def mesh_bounds(positions: np.ndarray) -> np.ndarray:
    """(2, 3) float64: the min and max corner of ``positions (N, 3)``."""
    p = np.asarray(positions, float)
    return np.stack([p.min(axis=0), p.max(axis=0)])


class FaceMesh:
    """The face as a Mitsuba mesh.

    Parameters
    ----------
    uv : (N, 2) float
    faces : (F, 3) int
    positions, normals : (N, 3) float
        The first frame's shape.
    bsdf : dict
        A ``mi.load_dict`` BSDF dict for the skin.
    name : str
        The mesh's id in the scene (its parameters are ``<name>.vertex_positions``...).
    """

    def __init__(self, uv, faces, positions, normals, bsdf: dict, name: str = "face"):
        import mitsuba as mi

        uv = np.asarray(uv, np.float32)
        faces = np.ascontiguousarray(faces, np.uint32)
        n, f = len(uv), len(faces)
        if faces.size and int(faces.max()) >= n:
            raise ValueError(f"face index {int(faces.max())} out of range for {n} vertices")
        props = mi.Properties()
        props["bsdf"] = mi.load_dict(bsdf)
        self.name = name
        self.vertex_count = n
        self.mesh = mi.Mesh(name, n, f, props=props, has_vertex_normals=True, has_vertex_texcoords=True)
        params = mi.traverse(self.mesh)
        # The buffers' own types: mi.Float / mi.UInt32 in JIT variants, dynamic arrays
        # (drjit.scalar.ArrayXf / ArrayXu) in scalar ones.
        self._float = type(params["vertex_positions"])
        params["faces"] = type(params["faces"])(faces.ravel())
        params["vertex_texcoords"] = self._float(uv.ravel())
        params["vertex_positions"] = self._float(self._flat(positions))
        params["vertex_normals"] = self._float(self._flat(normals))
        params.update()
        self._mi = mi
        self._params = None

    def _flat(self, a) -> np.ndarray:
        a = np.asarray(a, np.float32)
        if a.shape != (self.vertex_count, 3):
            raise ValueError(f"expected ({self.vertex_count}, 3) positions or normals, got {a.shape}")
        return np.ascontiguousarray(a).ravel()

    def attach(self, scene) -> None:
        """Bind to the loaded scene holding this mesh (updates then go through the scene)."""
        params = self._mi.traverse(scene)
        keys = [f"{self.name}.vertex_positions", f"{self.name}.vertex_normals"]
        missing = [k for k in keys if k not in params]
        if missing:
            raise RuntimeError(f"scene has no parameters {missing}: is the face mesh in it under {self.name!r}?")
        params.keep(keys)
        self._params = params

    def update(self, positions, normals) -> None:
        """Set this frame's positions and normals together, then rebuild (one update)."""
        if self._params is None:
            raise RuntimeError("FaceMesh.update before attach(scene)")
        p = self._params
        p[f"{self.name}.vertex_positions"] = self._float(self._flat(positions))
        p[f"{self.name}.vertex_normals"] = self._float(self._flat(normals))
        p.update()
