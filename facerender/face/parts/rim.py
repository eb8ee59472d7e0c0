"""The skin's edge around an opening, as an ordered loop of the skin mesh's own vertices.

A part that continues the skin at an opening (the lids at the eyes) takes this loop from
the skin's shape of each frame, so the two meet without a crack on any tessellation
(uniform or adaptive): the loop is found from the mesh's topology (the edges only one
triangle uses) and computed once per tessellation.
"""

from __future__ import annotations

import numpy as np

from ...skin.trim import curve_points, point_in_polygon

__all__ = ["boundary_loops", "hole_loop"]


def boundary_loops(faces: np.ndarray) -> list[np.ndarray]:
    """Every closed loop of boundary edges of a triangle mesh, each (K,) int64 in the
    direction the triangles' winding gives it.

    >>> [loop.tolist() for loop in boundary_loops(np.array([[0, 1, 2], [0, 2, 3]]))]
    [[0, 1, 2, 3]]
    """
    f = np.asarray(faces, np.int64)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    n = int(f.max()) + 1
    key = np.minimum(e[:, 0], e[:, 1]) * n + np.maximum(e[:, 0], e[:, 1])
    _, inv, counts = np.unique(key, return_inverse=True, return_counts=True)
    b = e[counts[inv] == 1]
    nxt = dict(zip(b[:, 0].tolist(), b[:, 1].tolist()))
    loops, seen = [], set()
    for start in b[:, 0].tolist():
        if start in seen:
            continue
        loop, v = [], start
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = nxt[v]
        loops.append(np.array(loop, np.int64))
    return loops


def hole_loop(uv: np.ndarray, faces: np.ndarray, hole) -> np.ndarray:
    """(K,) int64: the vertices of a skin mesh on the edge of ``hole`` (a TrimCurve), in
    order around it.

    Raises
    ------
    ValueError
        The mesh has no boundary loop around that opening.
    """
    outline = curve_points(hole.points, np.linspace(0.0, 1.0, 128, endpoint=False), hole.order)
    uv = np.asarray(uv, np.float64)
    lo, hi = outline.min(axis=0) - 0.01, outline.max(axis=0) + 0.01
    for loop in boundary_loops(faces):
        p = uv[loop]
        if (len(loop) >= 3 and np.all((p >= lo) & (p <= hi))
                and point_in_polygon(p.mean(axis=0)[None], outline)[0]):
            return loop
    raise ValueError(f"the skin mesh has no edge around the opening {hole.name!r}")
