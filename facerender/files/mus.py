"""Muscle files (.mus), Appendix A.2.1::

    dir.x dir.y dir.z     direction of pull (3 floats, each in [-100, 100], at least 1e-6
                          long; normalised on use)
    mobility              float in [-100, 100] (facerender.limits.MAX_MOBILITY)
    numpts                number of control points, 1..10 (integer)
    row col               numpts pairs of control point indices (integers)

Example (AU2L.mus as Appendix A.2.2 prints it)::

    0.0 0.008 0.9908
    1.0
    4
    3 11
    3 10
    4 11
    4 10
"""

from __future__ import annotations

from pathlib import Path

from ..atomic import write_text
from ..limits import MAX_MOBILITY
from ..muscles.model import MAX_MUSCLE_POINTS, Muscle
from .tokens import Tokens, format_float

__all__ = ["read_mus", "write_mus", "THESIS_GRID"]

THESIS_GRID = (12, 16)  # rows x columns of the thesis' mask (figure 4.11)


def read_mus(path: str | Path, grid: tuple[int, int] = THESIS_GRID) -> Muscle:
    """Read one muscle file.

    Parameters
    ----------
    path : str or Path
    grid : (rows, cols)
        The control grid the indices must lie in (the mask's shape).

    Returns
    -------
    Muscle

    Raises
    ------
    InputError
        ``FILE:LINE: what was expected`` for a missing file, a value that is not a
        number, a count that does not match, or an index outside the grid.
    """
    tok = Tokens(path, "muscle file")
    return parse_mus(tok, grid)


def parse_mus(tok: Tokens, grid: tuple[int, int] = THESIS_GRID) -> Muscle:
    """Read a muscle from a token stream that holds exactly one (see :func:`read_mus`)."""
    direction = tok.direction("the muscle direction")
    mobility = tok.float("mobility", -MAX_MOBILITY, MAX_MOBILITY)
    n = tok.int("the number of control points", 1, MAX_MUSCLE_POINTS)
    points = [parse_point(tok, i, n, grid)[0] for i in range(n)]
    if not tok.at_end():
        extra = tok.remaining()
        raise tok.error(f"expected {n} control points, found {n + (extra + 1) // 2}")
    return Muscle(direction, mobility, tuple(points))


def parse_point(tok: Tokens, i: int, n: int, grid: tuple[int, int]) -> tuple[tuple[int, int], int]:
    """The ``i``-th (0-based) of ``n`` control points, ``row col`` inside ``grid``, and its
    line (the muscle's and the hinge's files list them alike)."""
    rows, cols = grid
    if tok.at_end():
        raise tok.error(f"expected {n} control points, found {i}")
    line = tok.line()
    r = tok.int(f"the row of control point {i + 1}", high=None)
    c = tok.int(f"the column of control point {i + 1}", high=None)
    if not (0 <= r < rows and 0 <= c < cols):
        raise tok.error(f"control point ({r}, {c}) outside the {rows} x {cols} grid", line)
    return (r, c), line


def format_mus(muscle: Muscle) -> str:
    """The text of a .mus file for ``muscle`` (the layout of A.2.1)."""
    lines = [" ".join(format_float(x) for x in muscle.direction), format_float(muscle.mobility), str(len(muscle.points))]
    lines += [f"{r} {c}" for r, c in muscle.points]
    return "\n".join(lines) + "\n"


def write_mus(path: str | Path, muscle: Muscle) -> None:
    """Write ``muscle`` to ``path``; :func:`read_mus` reads back an equal Muscle."""
    write_text(path, format_mus(muscle))
