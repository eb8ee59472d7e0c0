"""Hinge files (.hinge): our affector kind for the jaw, named in a .au like a muscle file.

An affector of a .au file lists muscle files; a name ending in ``.hinge`` names a hinge
instead (docs/formats.md). The thesis' files name only ``.mus`` files, so they read as
before. The layout follows the .mus file's::

    joint                 the joint's name, one word (jaw)
    a.x a.y a.z           one end of the hinge axis (the right jaw joint), mask units
    b.x b.y b.z           the other end (the left jaw joint); the axis runs a -> b
    rate                  degrees of turn per unit contraction (right-hand rule about a -> b)
    numpts                number of control points, >= 1 (integer)
    row col weight        numpts triples: a control point and its fall-off weight in (0, 1]

Example (the jaw of AU26)::

    jaw
    -0.62 0.30 -0.42
    0.62 0.30 -0.42
    80.0
    2
    11 8 1.0
    9 12 0.3
"""

from __future__ import annotations

import math
from pathlib import Path

from ..atomic import write_text
from ..limits import MIN_DIRECTION
from ..muscles.model import MAX_HINGE_DEGREES, Hinge
from .mus import THESIS_GRID, parse_point
from .tokens import Tokens, format_float

__all__ = ["read_hinge", "parse_hinge", "format_hinge", "write_hinge", "HINGE_SUFFIX"]

HINGE_SUFFIX = ".hinge"
#: The largest |rate| a hinge file may give, degrees per mask unit of contraction (a turn of
#: 90 degrees over a zipper of 0.025); with its zipper's range, |rate| * zipmax <= 90.
MAX_HINGE_RATE = 3600.0


def read_hinge(path: str | Path, grid: tuple[int, int] = THESIS_GRID, zipmax: float | None = None) -> Hinge:
    """Read one hinge file.

    Parameters
    ----------
    path : str or Path
    grid : (rows, cols)
        The control grid the indices must lie in (the mask's shape).
    zipmax : float, optional
        The zipper range it serves: then ``|rate| * zipmax`` may not exceed
        :data:`facerender.muscles.model.MAX_HINGE_DEGREES`.

    Raises
    ------
    InputError
        ``FILE:LINE: what was expected``: a missing value, a zero-length axis, a point
        outside the grid or listed twice, a weight outside (0, 1], a turn too large.
    """
    return parse_hinge(Tokens(path, "hinge file"), grid, zipmax)


def parse_hinge(tok: Tokens, grid: tuple[int, int] = THESIS_GRID, zipmax: float | None = None) -> Hinge:
    """A hinge from a token stream that holds exactly one (see :func:`read_hinge`)."""
    rows, cols = grid
    joint = tok.name("the joint name")
    line = tok.line()
    a = tok.vector("the hinge axis' first point")
    b = tok.vector("the hinge axis' second point")
    if math.dist(a, b) < MIN_DIRECTION:
        raise tok.error(f"expected two distinct points on the hinge axis (at least {MIN_DIRECTION:g} apart)", line)
    line = tok.line()
    rate = tok.float("the rate (degrees per unit contraction)", -MAX_HINGE_RATE, MAX_HINGE_RATE)
    if zipmax is not None and abs(rate) * zipmax > MAX_HINGE_DEGREES:
        raise tok.error(f"expected |rate| * zipmax <= {MAX_HINGE_DEGREES} degrees, got {abs(rate) * zipmax:g}", line)
    n = tok.int("the number of control points", 1, rows * cols)
    points, weights = [], []
    for i in range(n):
        (r, c), line = parse_point(tok, i, n, grid)
        w = tok.float(f"the weight of control point {i + 1}", 0.0, 1.0, open_lo=True)
        if (r, c) in points:
            raise tok.error(f"control point ({r}, {c}) listed twice", line)
        points.append((r, c))
        weights.append(w)
    tok.expect_end("hinge file")
    return Hinge(joint, a, b, rate, tuple(points), tuple(weights))


def format_hinge(hinge: Hinge) -> str:
    """The text of a .hinge file for ``hinge``; :func:`read_hinge` reads it back equal."""
    f = format_float
    lines = [hinge.joint, " ".join(f(x) for x in hinge.a), " ".join(f(x) for x in hinge.b), f(hinge.rate),
             str(len(hinge.points))]
    lines += [f"{r} {c} {f(w)}" for (r, c), w in zip(hinge.points, hinge.weights)]
    return "\n".join(lines) + "\n"


def write_hinge(path: str | Path, hinge: Hinge) -> None:
    write_text(path, format_hinge(hinge))
