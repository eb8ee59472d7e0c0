"""Plain numpy geometry for the parts' tests: rays against triangles and spheres (what a
camera sees).

Independent of the renderer on purpose: the tests check the geometry the parts make, and
that Mitsuba draws it is the render tests' business.
"""

from __future__ import annotations

import numpy as np

__all__ = ["first_triangle_hit", "sphere_hit", "triangles_near", "triangles_in_cone", "camera_rays"]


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


def camera_rays(origin, targets: np.ndarray):
    """(origins (R, 3), unit directions (R, 3)) from one eye point to ``targets`` (R, 3)."""
    o = np.broadcast_to(np.asarray(origin, np.float64), targets.shape).copy()
    d = targets - o
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)
