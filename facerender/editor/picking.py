"""Which marker a press takes: nearest on screen, ties toward the drag's direction.

Markers are drawn where the zippers' strips lie on the skin. Two AUs may rest within a
few pixels (AU1's and AU4's zipper points nearly coincide), so :func:`spread` moves
overlapping markers apart on screen, and :func:`pick` takes the marker nearest the press
among the spread positions; markers about as near as the nearest (within ``TIE_PX``) are
told apart by the drag's first movement: the one whose strip continues that way wins.

Notes
-----
==============  ===============================================================
quantity        unit / convention
==============  ===============================================================
screen points   pixels, x right, y down, origin at the canvas' top-left
directions      pixels; a strip's is the way its marker moves as z grows
==============  ===============================================================
"""

from __future__ import annotations

import numpy as np

__all__ = ["spread", "pick", "MIN_SEPARATION_PX", "PICK_RADIUS_PX", "TIE_PX"]

#: Markers closer than this on screen are spread apart to it (a marker is ~10 px wide).
MIN_SEPARATION_PX = 16.0
#: A press farther than this from every marker picks none (the view orbits).
PICK_RADIUS_PX = 14.0
#: Markers within this of the nearest one's distance are a tie, broken by direction.
TIE_PX = 6.0


def spread(points, directions, min_sep: float = MIN_SEPARATION_PX, rounds: int = 12) -> np.ndarray:
    """Screen offsets that move markers at least ``min_sep`` apart (where they overlap).

    Parameters
    ----------
    points : (M, 2) float
        The markers' projected positions.
    directions : (M, 2) float
        Their strips' screen directions: coincident markers step apart along the
        difference of these.

    Returns
    -------
    (M, 2) float64
        Offsets to add; zero for markers with room.

    >>> off = spread([[100, 100], [103, 100], [300, 100]], [[0, -1], [0, 1], [1, 0]])
    >>> bool(np.linalg.norm((np.array([103, 100]) + off[1]) - (np.array([100, 100]) + off[0])) >= 15.99)
    True
    >>> off[2].tolist()
    [0.0, 0.0]
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    u = np.asarray(directions, dtype=np.float64).reshape(-1, 2)
    off = np.zeros_like(p)
    for _ in range(rounds):
        q = p + off
        moved = False
        for i in range(len(q)):
            for j in range(i + 1, len(q)):
                d = q[i] - q[j]
                dist = float(np.hypot(*d))
                if dist >= min_sep - 1e-9:
                    continue
                if dist < 1e-6:
                    d = u[i] - u[j]
                    if np.hypot(*d) < 1e-9:
                        d = np.array([1.0, 0.0])
                    dist_d = float(np.hypot(*d))
                    d, dist = d / dist_d, 0.0
                else:
                    d = d / dist
                push = (min_sep - dist) / 2 * d
                off[i] += push
                off[j] -= push
                q = p + off
                moved = True
        if not moved:
            break
    return off


def pick(points, directions, lengths, zipmax, press, move=None, radius: float = PICK_RADIUS_PX,
         tie: float = TIE_PX) -> int | None:
    """The marker a press at ``press`` takes, or None.

    Parameters
    ----------
    points : (M, 2) float
        Markers as drawn (after :func:`spread`).
    directions : (M, 2) float
        Screen direction of each strip (growing z).
    lengths, zipmax : (M,) float
        Each zipper's length and range: a marker at 0 can only move forward, one at
        zipmax only back.
    press : (2,) float
    move : (2,) float, optional
        The drag's first movement (pixels); breaks ties.

    Returns
    -------
    int or None
        Index into ``points``.

    >>> pts, dirs = [[0, 0], [4, 0]], [[0, -1], [1, 0]]
    >>> pick(pts, dirs, [0, 0], [1, 1], (2, 0), move=(5, 0)), pick(pts, dirs, [0, 0], [1, 1], (2, 0), move=(0, -5))
    (1, 0)
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not len(p):
        return None
    dist = np.hypot(*(p - np.asarray(press, dtype=np.float64)).T)
    near = np.flatnonzero(dist <= radius)
    if not len(near):
        return None
    best = float(dist[near].min())
    ties = near[dist[near] <= best + tie]
    m = None if move is None else np.asarray(move, dtype=np.float64)
    if len(ties) == 1 or m is None or np.hypot(*m) < 1e-9:
        return int(ties[np.argmin(dist[ties])])
    m = m / np.hypot(*m)
    u = np.asarray(directions, dtype=np.float64).reshape(-1, 2)
    z, zmax = np.asarray(lengths, dtype=np.float64), np.asarray(zipmax, dtype=np.float64)

    def alignment(i):
        n = np.hypot(*u[i])
        if n < 1e-9:
            return -1.0
        c = float(u[i] @ m) / n
        ways = ([c] if z[i] < zmax[i] else []) + ([-c] if z[i] > 0 else [])
        return max(ways) if ways else -1.0

    score = [(alignment(i), -dist[i]) for i in ties]
    return int(ties[max(range(len(ties)), key=lambda k: score[k])])
