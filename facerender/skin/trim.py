"""Trimming curves: closed B-spline curves in the patch's parameter space (section 4.2).

A curve is the uniform *periodic* B-spline over a closed control polygon in (u, v), so it
is closed and C2 all round; order 2 gives the polygon itself (the thesis' LINEAR order).
"""

from __future__ import annotations

import numpy as np

from .bspline import M_S

__all__ = ["curve_points", "curve_tangents", "sample_curve", "point_in_polygon", "check_trims", "TRIM_BORDER_MARGIN", "TRIM_MIN_GAP",
           "TRIM_MIN_AREA"]

#: A trimming curve keeps this far (in u and v) from the patch's border: the border's
#: lattice points must stay, or the surface would lose its edge.
TRIM_BORDER_MARGIN = 0.02
#: Two trimming curves keep at least this far apart (in (u, v)).
TRIM_MIN_GAP = 0.01
#: The smallest opening a trimming curve may cut, in (u, v) area (the default mask's
#: nostrils are 9.5e-4).
TRIM_MIN_AREA = 1e-4
# Samples per curve for the checks: the default mask's curves turn by less than 2 degrees
# between samples, so a crossing is found unless it is thinner than that.
_CHECK_SAMPLES = 256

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


def curve_tangents(control: np.ndarray, t: np.ndarray, order: int = 4) -> np.ndarray:
    """(M, 2) float64: the derivative of the closed curve with respect to ``t`` (one turn
    per unit) at parameters ``t``, exactly (the derivative of :func:`curve_points`)."""
    control = np.asarray(control, dtype=np.float64)
    K = len(control)
    s = np.mod(np.asarray(t, dtype=np.float64), 1.0) * K
    seg = np.minimum(np.floor(s).astype(int), K - 1)
    w = s - seg
    if order == 2:
        return (control[(seg + 1) % K] - control[seg]) * K
    if order != 4:
        raise ValueError(f"trim curve order must be 2 or 4, got {order}")
    dU = np.stack([3 * w**2, 2 * w, np.ones_like(w), np.zeros_like(w)], axis=1)
    idx = (seg[:, None] + np.arange(-1, 3)[None, :]) % K
    return K * np.einsum("ma,mad->md", dU @ M_S, control[idx])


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


def _segments_cross(a0, a1, b0, b1) -> np.ndarray:
    """(n, m) bool: segment a_i properly crosses segment b_j (shared end points do not)."""

    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    A0, A1 = a0[:, None], a1[:, None]
    B0, B1 = b0[None, :], b1[None, :]
    d1, d2 = orient(A0, A1, B0), orient(A0, A1, B1)
    d3, d4 = orient(B0, B1, A0), orient(B0, B1, A1)
    return (d1 * d2 < 0) & (d3 * d4 < 0)


def _fail(hole, message):
    from ..errors import InputError

    path, line = getattr(hole, "where", (None, None))
    return InputError(f"hole {hole.name}: {message}", path, line)


def check_trims(holes) -> None:
    """Check that trimming curves cut clean openings; InputError at the curve's line.

    Each curve must be simple (it does not cross itself), enclose at least
    :data:`TRIM_MIN_AREA`, keep :data:`TRIM_BORDER_MARGIN` from the patch border, and keep
    :data:`TRIM_MIN_GAP` from every other curve without lying inside it. A mask that
    passes tessellates at every density (:func:`facerender.skin.tessellate.tessellate`).

    Parameters
    ----------
    holes : iterable of facerender.skin.patch.TrimCurve
        ``hole.where`` (path, line) locates the error.
    """
    t = np.linspace(0.0, 1.0, _CHECK_SAMPLES, endpoint=False)
    polys = []
    for hole in holes:
        pts = np.asarray(hole.points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3 or not np.all(np.isfinite(pts)):
            raise _fail(hole, "expected at least 3 finite (u, v) points")
        c = curve_points(pts, t, hole.order)
        lo, hi = c.min(axis=0), c.max(axis=0)
        if lo.min() < TRIM_BORDER_MARGIN or hi.max() > 1.0 - TRIM_BORDER_MARGIN:
            raise _fail(hole, f"the curve reaches (u, v) = ({lo[0]:.3f}..{hi[0]:.3f}, {lo[1]:.3f}..{hi[1]:.3f}); "
                              f"keep it {TRIM_BORDER_MARGIN} inside the patch border, in "
                              f"[{TRIM_BORDER_MARGIN}, {1 - TRIM_BORDER_MARGIN}]")
        if np.prod(hi - lo) < TRIM_MIN_AREA:
            raise _fail(hole, f"the curve spans only {hi[0] - lo[0]:.2g} x {hi[1] - lo[1]:.2g} in (u, v) and so "
                              f"encloses an area under {TRIM_MIN_AREA:g} (are its points collapsed?)")
        nxt = np.roll(c, -1, axis=0)
        cross = _segments_cross(c, nxt, c, nxt)
        if cross.any():
            i, j = np.argwhere(cross)[0]
            raise _fail(hole, f"the curve crosses itself near (u, v) = ({c[i, 0]:.3f}, {c[i, 1]:.3f}); "
                              "order its points round the opening")
        area = 0.5 * abs(np.dot(c[:, 0], np.roll(c[:, 1], -1)) - np.dot(c[:, 1], np.roll(c[:, 0], -1)))
        if area < TRIM_MIN_AREA:
            raise _fail(hole, f"the curve encloses an area of {area:.2g} in (u, v); an opening needs at least "
                              f"{TRIM_MIN_AREA:g} (are its points collapsed?)")
        polys.append((hole, c))
    for a in range(len(polys)):
        for b in range(a + 1, len(polys)):
            (ha, ca), (hb, cb) = polys[a], polys[b]
            if np.any(ca.min(axis=0) - cb.max(axis=0) > TRIM_MIN_GAP) or \
                    np.any(cb.min(axis=0) - ca.max(axis=0) > TRIM_MIN_GAP):
                continue  # boxes apart by more than the gap: neither crossing nor too close
            if _segments_cross(ca, np.roll(ca, -1, 0), cb, np.roll(cb, -1, 0)).any() \
                    or point_in_polygon(ca[:1], cb)[0] or point_in_polygon(cb[:1], ca)[0]:
                raise _fail(hb, f"the curve crosses or lies inside hole {ha.name}'s; openings must be apart")
            gap = float(np.sqrt(((ca[:, None] - cb[None]) ** 2).sum(axis=2)).min())
            if gap < TRIM_MIN_GAP:
                raise _fail(hb, f"the curve comes {gap:.4f} from hole {ha.name}'s; keep openings at least "
                                f"{TRIM_MIN_GAP} apart in (u, v)")
