"""Trimming curves: closed B-spline curves in the patch's parameter space (section 4.2).

A curve is the uniform *periodic* B-spline over a closed control polygon in (u, v), so it
is closed and C2 all round; order 2 gives the polygon itself (the thesis' LINEAR order).
"""

from __future__ import annotations

import numpy as np

from .bspline import M_S

__all__ = ["curve_points", "sample_curve", "point_in_polygon"]

_M_LINEAR = np.array([[-1.0, 1.0], [1.0, 0.0]])


def curve_points(control: np.ndarray, t: np.ndarray, order: int = 4) -> np.ndarray:
    """Points of the closed curve at parameters ``t`` in [0, 1) (one turn).

    Parameters
    ----------
    control : (K, 2) float64
        Closed control polygon (the first point is not repeated).
    t : (M,) float64
    order : int
        4 (cubic, eq. 4.6 periodic) or 2 (linear).

    Returns
    -------
    (M, 2) float64
    """
    control = np.asarray(control, dtype=np.float64)
    K = len(control)
    s = np.mod(np.asarray(t, dtype=np.float64), 1.0) * K
    seg = np.minimum(np.floor(s).astype(int), K - 1)
    w = s - seg
    if order == 2:
        return control[seg] * (1 - w)[:, None] + control[(seg + 1) % K] * w[:, None]
    if order != 4:
        raise ValueError(f"trim curve order must be 2 or 4, got {order}")
    U = np.stack([w**3, w**2, w, np.ones_like(w)], axis=1)
    weights = U @ M_S  # (M, 4) for points seg-1 .. seg+2
    idx = (seg[:, None] + np.arange(-1, 3)[None, :]) % K
    return np.einsum("ma,mad->md", weights, control[idx])


def sample_curve(control: np.ndarray, spacing: float, scale=(1.0, 1.0), order: int = 4):
    """Parameters and points that walk the curve at about ``spacing`` apart.

    Distances are measured after scaling (u, v) by ``scale`` (the tessellation works in
    lattice units, where u and v steps differ). Returns ``(t (M,), points (M, 2))``.
    """
    scale = np.asarray(scale, dtype=np.float64)
    fine = np.linspace(0.0, 1.0, 4096, endpoint=False)
    pts = curve_points(control, fine, order) * scale
    seg = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    count = max(8, int(np.ceil(arc[-1] / spacing)))
    t = np.interp(np.linspace(0.0, arc[-1], count, endpoint=False), arc, np.append(fine, 1.0))
    return t, curve_points(control, t, order)


def point_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd test of each point against a closed polygon; (N,) bool."""
    x, y = points[:, 0][:, None], points[:, 1][:, None]
    x0, y0 = polygon[:, 0][None, :], polygon[:, 1][None, :]
    x1, y1 = np.roll(polygon[:, 0], -1)[None, :], np.roll(polygon[:, 1], -1)[None, :]
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.logical_and(crosses, x < xc).sum(axis=1) % 2 == 1
