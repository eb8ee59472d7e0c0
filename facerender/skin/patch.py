"""The spline patch: a bicubic B-spline control grid with ties, trimming curves and eyes.

Mirrors the thesis' ``SplinePatch`` / ``ControlPt`` / ``Hole`` structures (Appendix A.1)
as frozen values; bulk geometry is numpy arrays.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
control_points         mask units; x = face's left (+x), y = depth (+y into the
                       head), z = up (SPEC.md section 2)
(row, col) indices     row 0 hairline .. R-1 chin; column c mirrors C-1-c;
                       the face's left (+x) is columns C/2 .. C-1
(u, v) parameters      u across the columns, v down the rows, both in [0, 1]
=====================  =======================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["TrimCurve", "EyeGlobe", "SplinePatch", "net_extent", "MIN_EXTENT"]

#: The least a mask's control net may span across and down (mean polyline lengths, mask
#: units): a net collapsed to a point or a line has no surface to tessellate.
MIN_EXTENT = 1e-3


@dataclass(frozen=True)
class TrimCurve:
    """A closed (periodic) B-spline curve in parameter space that cuts one orifice.

    Attributes
    ----------
    name : str
        ``eye_l``, ``eye_r``, ``nostril_l``, ``nostril_r`` or ``mouth`` for the default mask.
    points : (K, 2) float64
        Control polygon in (u, v); the curve is the uniform periodic B-spline of
        ``order`` over it (order 4 = cubic, 2 = linear).
    order : int
    where : (Path or None, int or None)
        The file and line the curve was read from (errors name them; not compared).
    """

    name: str
    points: np.ndarray
    order: int = 4
    #: (path, line) of the file that gave the curve: where an error about it points.
    where: tuple = field(default=(None, None), compare=False, repr=False)


@dataclass(frozen=True)
class EyeGlobe:
    """A sphere seated behind an eye opening; a separate object that does not stretch."""

    name: str
    center: np.ndarray  # (3,) float64, mask units
    radius: float


@dataclass(frozen=True)
class SplinePatch:
    """A bicubic B-spline patch molded into a mask.

    Attributes
    ----------
    name : str
    control_points : (R, C, 3) float64
    u_knots : (C + 4,) float64
        Knot vector across the columns (cubic: order 4), non-decreasing, in [0, 1].
    v_knots : (R + 4,) float64
        Knot vector down the rows.
    ties : tuple of ((r, c), (r2, c2))
        Doubled control points: (r, c) is tied to (r2, c2) and stays coincident with it
        under every deformation (``ControlPt.shared`` / ``tie``).
    holes : tuple of TrimCurve
    eyes : tuple of EyeGlobe
    """

    name: str
    control_points: np.ndarray
    u_knots: np.ndarray
    v_knots: np.ndarray
    ties: tuple = ()
    holes: tuple = ()
    eyes: tuple = ()
    comments: tuple = field(default=(), compare=False)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) of the control grid."""
        return self.control_points.shape[:2]

    def with_points(self, control_points: np.ndarray) -> "SplinePatch":
        """The same patch with other control point positions (ties enforced)."""
        from dataclasses import replace

        return replace(self, control_points=enforce_ties(control_points, self.ties))


def net_extent(control_points) -> tuple[float, float]:
    """(width, height): the mean length of the control net's rows (across the columns)
    and of its columns (down the rows), mask units; the tessellation's aspect.

    >>> P = np.zeros((4, 5, 3)); P[..., 0] = np.arange(5); P[..., 2] = -np.arange(4)[:, None]
    >>> net_extent(P)
    (4.0, 3.0)
    """
    P = np.asarray(control_points, dtype=np.float64)
    width = float(np.linalg.norm(np.diff(P, axis=1), axis=2).sum(axis=1).mean())
    height = float(np.linalg.norm(np.diff(P, axis=0), axis=2).sum(axis=0).mean())
    return width, height


def tie_roots(ties, shape) -> np.ndarray:
    """(R*C,) int64: for every flat point index ``r * C + c``, its tie group's leader.

    The one definition of tie groups (the muscles, the spline-molder and the patch use
    it): a group is a connected set of points joined by ties, whatever the order and
    direction of the pairs; its leader is the member that follows no other point (a tie
    ``(a, b)`` makes a follow b), the first such in row-major order, or the first member
    when every member follows another (a cycle). Every member takes the leader's
    position (:func:`enforce_ties`).

    Parameters
    ----------
    ties : iterable of ((r, c), (r2, c2))
        (r, c) follows (r2, c2).
    shape : (R, C)

    Examples
    --------
    >>> tie_roots([((0, 0), (0, 1)), ((0, 2), (0, 1))], (1, 3)).tolist()
    [1, 1, 1]
    >>> tie_roots([((0, 0), (0, 1)), ((0, 1), (0, 0))], (1, 3)).tolist()
    [0, 0, 2]
    """
    rows, cols = shape
    parent = np.arange(rows * cols)

    def find(p):
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    follows = np.zeros(rows * cols, dtype=bool)
    for (r, c), (r2, c2) in ties:
        a, b = int(r) * cols + int(c), int(r2) * cols + int(c2)
        if a == b:
            continue
        follows[a] = True
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    group = np.array([find(p) for p in range(rows * cols)])
    roots = np.arange(rows * cols)
    for g in np.unique(group):
        members = np.flatnonzero(group == g)
        if len(members) > 1:
            leaders = members[~follows[members]]
            roots[members] = leaders[0] if len(leaders) else members[0]
    return roots


def tie_groups(ties, shape) -> dict:
    """(r, c) -> sorted tuple of every point tied with it (itself included), for every
    point of the grid; the groups of :func:`tie_roots`."""
    rows, cols = shape
    roots = tie_roots(ties, shape)
    members: dict = {}
    for p, root in enumerate(roots):
        members.setdefault(int(root), []).append(divmod(p, cols))
    return {p: tuple(g) for g in members.values() for p in g}


def enforce_ties(control_points: np.ndarray, ties) -> np.ndarray:
    """Give every tied point its group leader's position, so doubled points coincide.

    Parameters
    ----------
    control_points : (R, C, 3) float64
    ties : iterable of ((r, c), (r2, c2))
        (r, c) follows (r2, c2) (:func:`tie_roots`).

    Returns
    -------
    (R, C, 3) float64
        A new array.
    """
    P = np.array(control_points, dtype=np.float64, copy=True)
    R, C = P.shape[:2]
    flat = P.reshape(R * C, -1)
    flat[:] = flat[tie_roots(ties, (R, C))]
    return P
