"""Plain numpy geometry for the parts' tests: rays against triangles and spheres (what a
camera sees), and the distance from a point to triangles (how close a sheet comes).

Independent of the renderer on purpose: the tests check the geometry the parts make, and
that Mitsuba draws it is the render tests' business.
"""

from __future__ import annotations

import numpy as np

__all__ = ["first_triangle_hit", "sphere_hit", "point_triangle_distance", "triangles_near", "triangles_in_cone"]


def first_triangle_hit(origins: np.ndarray, directions: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
                       chunk: int = 256) -> np.ndarray:
    """The nearest hit distance t > 0 of each ray with any triangle (Moller & Trumbore 1997,
    edges inclusive, either side), inf where none.

    origins, directions : (R, 3) float64 (directions unit length)
    vertices : (V, 3); faces : (F, 3) int
    Returns (R,) float64.
    """
    v0, v1, v2 = (np.asarray(vertices, np.float64)[np.asarray(faces)[:, i]] for i in range(3))
    e1, e2 = v1 - v0, v2 - v0
    out = np.full(len(origins), np.inf)
    for a in range(0, len(origins), chunk):
        o, d = origins[a:a + chunk, None, :], directions[a:a + chunk, None, :]
        p = np.cross(d, e2[None])
        det = (e1[None] * p).sum(-1)
        ok = np.abs(det) > 1e-14
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        s = o - v0[None]
        u = (s * p).sum(-1) * inv
        q = np.cross(s, e1[None])
        v = (d * q).sum(-1) * inv
        t = (e2[None] * q).sum(-1) * inv
        eps = 1e-9
        hit = ok & (u >= -eps) & (v >= -eps) & (u + v <= 1 + eps) & (t > 1e-9)
        out[a:a + chunk] = np.where(hit, t, np.inf).min(axis=1)
    return out


def sphere_hit(origins: np.ndarray, directions: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """(R,) the nearest t > 0 where each ray meets the sphere, inf where it misses."""
    oc = origins - centre
    b = (oc * directions).sum(-1)
    c = (oc * oc).sum(-1) - radius**2
    disc = b * b - c
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0) & (t > 0), t, np.inf)


def point_triangle_distance(point: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F,) the exact distance from ``point`` (3,) to each triangle (Ericson, Real-Time
    Collision Detection 5.1.5: the closest point by Voronoi region)."""
    a, b, c = (np.asarray(vertices, np.float64)[np.asarray(faces)[:, i]] for i in range(3))
    p = np.asarray(point, np.float64)[None]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp = p - b
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    cp = p - c
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = np.where(denom != 0, vb / denom, 0.0)
        w = np.where(denom != 0, vc / denom, 0.0)
        q = a + ab * v[:, None] + ac * w[:, None]  # interior
        # edges
        t_ab = np.clip(np.where((ab * ab).sum(1) > 0, d1 / (ab * ab).sum(1), 0.0), 0, 1)
        t_ac = np.clip(np.where((ac * ac).sum(1) > 0, d2 / (ac * ac).sum(1), 0.0), 0, 1)
        bc = c - b
        t_bc = np.clip(np.where((bc * bc).sum(1) > 0, (bc * bp).sum(1) / (bc * bc).sum(1), 0.0), 0, 1)
    cands = [q, a + ab * t_ab[:, None], a + ac * t_ac[:, None], b + bc * t_bc[:, None]]
    inside = (va >= 0) & (vb >= 0) & (vc >= 0) & (denom > 0)
    dist = np.min([np.linalg.norm(x - p, axis=1) for x in cands[1:]], axis=0)
    return np.where(inside, np.minimum(np.linalg.norm(q - p, axis=1), dist), dist)


def triangles_near(vertices: np.ndarray, faces: np.ndarray, centre: np.ndarray, reach: float) -> np.ndarray:
    """The faces with a vertex within ``reach`` of ``centre`` (a region's triangles)."""
    near = np.linalg.norm(np.asarray(vertices, np.float64) - centre, axis=1) < reach
    return faces[near[faces].any(axis=1)]


def triangles_in_cone(vertices: np.ndarray, faces: np.ndarray, origin: np.ndarray, centre: np.ndarray,
                      radius: float) -> np.ndarray:
    """The faces that can lie between ``origin`` and the sphere (centre, radius): those
    with a vertex inside the cone from the origin around the sphere (widened by a degree),
    and any with an edge longer than the radius (it could straddle the cone)."""
    v = np.asarray(vertices, np.float64) - origin
    axis = (centre - origin) / np.linalg.norm(centre - origin)
    cos_cone = np.cos(np.arcsin(min(1.0, radius / np.linalg.norm(centre - origin))) + np.radians(1.0))
    inside = (v @ axis) / np.linalg.norm(v, axis=1) > cos_cone
    tri = np.asarray(faces)
    edge = np.max([np.linalg.norm(v[tri[:, i]] - v[tri[:, (i + 1) % 3]], axis=1) for i in range(3)], axis=0)
    return tri[inside[tri].any(axis=1) | (edge > radius)]
