"""Plain numpy geometry for the parts' tests: rays against triangles (what a camera sees).

Independent of the renderer on purpose: the tests check the geometry the parts make, and
that Mitsuba draws it is the render tests' business.
"""

from __future__ import annotations

import numpy as np

__all__ = ["first_triangle_hit", "camera_rays"]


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


def camera_rays(origin, targets: np.ndarray):
    """(origins (R, 3), unit directions (R, 3)) from one eye point to ``targets`` (R, 3)."""
    o = np.broadcast_to(np.asarray(origin, np.float64), targets.shape).copy()
    d = targets - o
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)
