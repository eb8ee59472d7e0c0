"""A closed shell around an open mesh: the surface, an inward copy, and walls between.

A participating medium needs a closed surface to live in (a ray tracer tracks which
medium a ray is in by the surfaces it crosses). The skin is an open surface: its border
(hairline, jaw) and the openings its trims cut (eyes, nostrils, mouth) are edges that
belong to one triangle only. :func:`solidify` makes it a shell ``thickness`` thick, as a
modelling package's "solidify" does:

- the **outer** surface is the mesh itself (its vertices, uv and normals as they are);
- the **inner** surface is a copy moved ``thickness`` along minus the vertex normal, its
  triangles reversed (so it faces into the head);
- the **walls**: every boundary edge ``a -> b`` (as its triangle runs it) gets the quad
  ``b, a, a', b'`` between the two copies, with its own vertices so that its shading
  normals are the wall's (the mean of the adjacent quads' normals at each rim vertex),
  not the surfaces'.

Vertices that share a position (a seam of a rolled-up part, a pole) are welded once, on
the rest shape (:meth:`ShellTopology.of`): the boundary is found on the welded
triangles, and a welded group is offset along its mean normal, so its inner copies
coincide too. Triangles that collapse when welded (zero area) are left out. The topology
is fixed per part; each frame moves only positions and normals (:meth:`ShellTopology.solidify`).

The shell is watertight on welded vertices (:attr:`ShellTopology.weld`): every edge
belongs to exactly two triangles, which run it in opposite directions, and it faces out
(positive signed volume; ``tests/test_face_shell.py``). Where the surface curves tighter
than ``thickness`` (a radius under it, convex), the inner copy folds over itself; keep
the thickness under the smallest convex radius of the part.

Notes
-----
==========  ==============================================================
quantity    unit / convention
==========  ==============================================================
positions   mask units (as the mesh's)
thickness   mask units (a scene's ``mask_unit_mm`` turns mm into them)
normals     the mesh's point out of the surface; the shell's point out of it
faces       counter-clockwise seen from outside (as the mesh's)
==========  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import MeshShape

__all__ = ["ShellTopology", "solidify", "WELD_TOL"]

#: Vertices closer than this (mask units) are one vertex of the shell.
WELD_TOL = 1e-7


@dataclass(frozen=True, eq=False)
class ShellTopology:
    """What is fixed about the shell of one part (computed once, from a rest shape).

    Attributes
    ----------
    n_vertices : int
        The open mesh's vertex count N.
    group : (N,) int64
        Each vertex's weld group (0 .. G-1).
    faces : (F', 3) int32
        The mesh's triangles that stay triangles when welded.
    rim : (R,) int64
        A vertex of each weld group on the boundary (one per rim vertex).
    rim_of_group : (G,) int64
        A group's index in ``rim`` (-1 off the boundary).
    edges : (E, 2) int64
        The boundary's directed edges ``a -> b`` as their triangles run them, as indices
        into ``rim``.
    """

    n_vertices: int
    group: np.ndarray
    faces: np.ndarray
    rim: np.ndarray
    rim_of_group: np.ndarray
    edges: np.ndarray

    @classmethod
    def of(cls, shape: MeshShape, tol: float = WELD_TOL) -> "ShellTopology":
        """The topology of ``shape``'s shell (weld, boundary); ValueError where the welded
        mesh is not a manifold with boundary (an edge of three triangles, or two that run
        it the same way)."""
        p = np.asarray(shape.positions, np.float64)
        n = len(p)
        _, group = np.unique(np.round(p / tol).astype(np.int64), axis=0, return_inverse=True)
        group = group.ravel().astype(np.int64)
        faces = np.asarray(shape.faces, np.int64)
        g = group[faces]
        keep = (g[:, 0] != g[:, 1]) & (g[:, 1] != g[:, 2]) & (g[:, 2] != g[:, 0])
        faces, g = faces[keep], g[keep]
        directed = np.concatenate([g[:, [0, 1]], g[:, [1, 2]], g[:, [2, 0]]])
        pairs, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
        if counts.max(initial=0) > 2:
            raise ValueError(f"cannot shell: {int((counts > 2).sum())} edges belong to more than two triangles")
        d, dcount = np.unique(directed, axis=0, return_counts=True)
        if dcount.max(initial=0) > 1:
            raise ValueError(f"cannot shell: {int((dcount > 1).sum())} edges are run the same way by two "
                             "triangles (the mesh is not consistently oriented)")
        single = {tuple(e) for e in pairs[counts == 1]}
        boundary = np.array([e for e in directed if (min(e), max(e)) in single], np.int64).reshape(-1, 2)
        rim_groups = np.unique(boundary)
        rim_of_group = np.full(int(group.max()) + 1, -1, np.int64)
        rim_of_group[rim_groups] = np.arange(len(rim_groups))
        first = np.full(int(group.max()) + 1, -1, np.int64)
        first[group[::-1]] = np.arange(n)[::-1]  # the first vertex of each group
        return cls(n, group, faces.astype(np.int32), first[rim_groups], rim_of_group, rim_of_group[boundary])

    @property
    def weld(self) -> np.ndarray:
        """(M,) int64: each shell vertex's welded index (outer group g -> g, inner -> G + g,
        a wall vertex -> its rim vertex's): on it the shell is watertight."""
        G = len(self.rim_of_group)
        rim_g = self.group[self.rim]
        return np.concatenate([self.group, G + self.group, rim_g, G + rim_g])

    def solidify(self, shape: MeshShape, thickness: float) -> MeshShape:
        """The shell of ``shape`` (this topology's part in one frame), ``thickness`` thick.

        Returns
        -------
        MeshShape with ``2 N + 2 R`` vertices (outer, inner, the walls' outer and inner
        rims) and ``2 F' + 2 E`` triangles, in the input's dtype; uv copied (the walls
        take their rim vertex's).
        """
        N, R = self.n_vertices, len(self.rim)
        p = np.asarray(shape.positions, np.float64)
        nrm = np.asarray(shape.normals, np.float64)
        if p.shape != (N, 3) or nrm.shape != (N, 3):
            raise ValueError(f"expected ({N}, 3) positions and normals, got {p.shape} and {nrm.shape}")
        # One offset direction a weld group: its vertices' mean normal.
        G = len(self.rim_of_group)
        mean = np.zeros((G, 3))
        np.add.at(mean, self.group, nrm)
        mean /= np.maximum(np.linalg.norm(mean, axis=1, keepdims=True), 1e-12)
        inner = p - float(thickness) * mean[self.group]
        # The walls: quad (b, a, a', b') for each boundary edge a -> b.
        a, b = self.edges[:, 0], self.edges[:, 1]
        pa, pb = p[self.rim[a]], p[self.rim[b]]
        qa = inner[self.rim[a]]
        quad_n = np.cross(pa - pb, qa - pb)
        wall_n = np.zeros((R, 3))
        np.add.at(wall_n, a, quad_n)
        np.add.at(wall_n, b, quad_n)
        wall_n /= np.maximum(np.linalg.norm(wall_n, axis=1, keepdims=True), 1e-12)
        o_in, o_wo, o_wi = N, 2 * N, 2 * N + R  # offsets of inner, wall-outer, wall-inner
        f = self.faces.astype(np.int64)
        walls = np.concatenate([np.stack([o_wo + b, o_wo + a, o_wi + a], 1),
                                np.stack([o_wo + b, o_wi + a, o_wi + b], 1)])
        faces = np.concatenate([f, o_in + f[:, ::-1], walls]).astype(np.int32)
        positions = np.concatenate([p, inner, p[self.rim], inner[self.rim]])
        normals = np.concatenate([nrm, -mean[self.group], wall_n, wall_n])
        uv = np.asarray(shape.uv)
        uv = np.concatenate([uv, uv, uv[self.rim], uv[self.rim]])
        dtype = np.asarray(shape.positions).dtype
        return MeshShape(positions.astype(dtype), normals.astype(dtype), uv, faces)


def solidify(shape: MeshShape, thickness: float, topology: ShellTopology | None = None) -> MeshShape:
    """``shape`` made a closed shell ``thickness`` thick (see the module's notes).

    Parameters
    ----------
    shape : MeshShape
        An open, consistently oriented mesh, normals out of it.
    thickness : float
        Mask units.
    topology : ShellTopology, optional
        ``ShellTopology.of(rest shape)``, computed once per part; None computes it from
        ``shape``.

    Examples
    --------
    A square of two triangles becomes a closed slab (2 + 2 faces, 4 edges x 2 walls):

    >>> sq = MeshShape(np.array([[0., 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]), np.tile([0., 0, 1], (4, 1)),
    ...                np.zeros((4, 2)), np.array([[0, 1, 2], [0, 2, 3]], np.int32))
    >>> slab = solidify(sq, 0.1)
    >>> len(slab.faces), float(slab.positions[:, 2].min())
    (12, -0.1)
    """
    topology = ShellTopology.of(shape) if topology is None else topology
    return topology.solidify(shape, thickness)
