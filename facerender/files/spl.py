"""The ``.spl`` spline patch file: our ASCII grammar for the thesis' SplinePatch.

The thesis prints no grammar for its patch files, so we define one from the
``SplinePatch`` / ``ControlPt`` / ``Hole`` structures (Appendix A.1). Values are separated
by whitespace; ``#`` starts a comment; keywords make a truncated or shuffled file fail at
the line where it goes wrong::

    facerender-spl 1
    name default
    grid 12 16                      # rows columns
    order 4 4                       # v (rows) and u (columns) order; 4 = cubic
    uknots 20                       # columns + 4 values, non-decreasing in [0, 1]
      0.0 0.0 0.0 0.0 0.0909 ...
    vknots 16                       # rows + 4 values
      ...
    points                          # rows x columns lines, row-major: row col x y z
      0 0 -0.69 0.45 0.78
      ...
    ties 14                         # doubled points: row col follows row2 col2
      5 10 5 9
      ...
    holes 5                         # trimming curves (periodic B-splines in (u, v))
      hole eye_l 4 12               # name order count, then count lines of u v
        0.61 0.36
        ...
    eyes 2                          # eye globes: name x y z radius
      eye eye_l 0.31 0.05 -0.06 0.17
    end

:func:`write_spl` writes floats in their shortest exact form, so ``read_spl(write_spl(p))``
equals ``p`` and writing what was read gives the same text.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..limits import MAX_COORDINATE
from ..skin.patch import MIN_EXTENT, EyeGlobe, SplinePatch, TrimCurve, net_extent
from ..skin.trim import check_trims
from .tokens import Tokens, format_float, number_text

__all__ = ["MAGIC", "read_spl", "write_spl", "format_spl"]

MAGIC = "facerender-spl"
VERSION = 1
# Tied points must coincide to this (mask units) in a file.
_TIE_ATOL = 1e-9


def _keyword(tok: Tokens, keyword: str) -> int:
    word, line = tok.word(f"the keyword '{keyword}'")
    if word != keyword:
        raise tok.error(f"expected the keyword '{keyword}', got {word!r}", line)
    return line


def _knots(tok: Tokens, keyword: str, n_points: int) -> np.ndarray:
    _keyword(tok, keyword)
    line = tok.line()
    count = tok.int(f"the number of {keyword}")
    if count != n_points + 4:
        raise tok.error(f"expected {n_points + 4} {keyword} (points + 4 for a cubic), got {count}", line)
    knots = np.array([tok.float(f"{keyword}[{i}]", 0.0, 1.0) for i in range(count)])
    if np.any(np.diff(knots) < 0) or knots[0] < 0 or knots[-1] > 1:
        raise tok.error(f"expected {keyword} non-decreasing in [0, 1]", line)
    if np.any(knots[:4] != knots[0]) or np.any(knots[-4:] != knots[-1]):
        raise tok.error(f"expected clamped {keyword} (the first four and the last four equal)", line)
    return knots


def read_spl(path: str | Path) -> SplinePatch:
    """Read a ``.spl`` file; InputError with file and line on any problem."""
    tok = Tokens(path, what="spline patch file")
    line = tok.line()
    magic = tok.text(f"'{MAGIC}'")
    if magic != MAGIC:
        raise tok.error(f"expected '{MAGIC} {VERSION}' on the first line, got {magic!r}", line)
    tok.int("the format version", VERSION, VERSION)
    _keyword(tok, "name")
    name = tok.name("the patch name")
    _keyword(tok, "grid")
    rows = tok.int("rows", 4, 64)
    cols = tok.int("columns", 4, 64)
    _keyword(tok, "order")
    tok.int("the v order (only 4, cubic, is supported)", 4, 4)
    tok.int("the u order (only 4, cubic, is supported)", 4, 4)
    u_knots = _knots(tok, "uknots", cols)
    v_knots = _knots(tok, "vknots", rows)

    points_line = _keyword(tok, "points")
    P = np.zeros((rows, cols, 3))
    for r in range(rows):
        for c in range(cols):
            line = tok.line()
            if tok.at_end():
                raise tok.error(f"expected {rows * cols} control points, found {r * cols + c} (the file ends)")
            rr, cc = tok.int("a control point row"), tok.int("a control point column")
            if (rr, cc) != (r, c):
                raise tok.error(f"expected control point ({r}, {c}) next (row-major order), got ({rr}, {cc})", line)
            P[r, c] = tok.vector(f"control point ({r}, {c})")

    width, height = net_extent(P)
    if not (width >= MIN_EXTENT and height >= MIN_EXTENT):
        raise tok.error(f"the control points span {number_text(width)} x {number_text(height)} mask units (mean "
                        f"row and column lengths); a mask spans at least {MIN_EXTENT:g} each way", points_line)
    _keyword(tok, "ties")
    ties = []
    for _ in range(tok.int("the number of ties", 0, rows * cols)):
        line = tok.line()
        a = (tok.int("a tie row", 0, rows - 1), tok.int("a tie column", 0, cols - 1))
        b = (tok.int("a tie twin row", 0, rows - 1), tok.int("a tie twin column", 0, cols - 1))
        if a == b:
            raise tok.error(f"control point {a} is tied to itself", line)
        if not np.allclose(P[a], P[b], rtol=0, atol=_TIE_ATOL):
            raise tok.error(f"tied control points {a} and {b} must coincide", line)
        ties.append((a, b))

    _keyword(tok, "holes")
    holes = []
    for _ in range(tok.int("the number of holes", 0, 32)):
        _keyword(tok, "hole")
        hname = tok.name("the hole name")
        line = tok.line()
        order = tok.int("the trim curve order (2 linear or 4 cubic)", 2, 4)
        if order == 3:
            raise tok.error("expected the trim curve order 2 (linear) or 4 (cubic), got 3", line)
        count = tok.int(f"the number of points of hole {hname}", 3, 256)
        pts = np.array([tok.vector(f"hole {hname} point {i}", 2) for i in range(count)])
        if np.any(pts <= 0) or np.any(pts >= 1):
            raise tok.error(f"expected hole {hname}'s points strictly inside (0, 1)", line)
        holes.append(TrimCurve(hname, pts, order, where=(tok.path, line)))

    _keyword(tok, "eyes")
    eyes = []
    for _ in range(tok.int("the number of eyes", 0, 8)):
        _keyword(tok, "eye")
        ename = tok.name("the eye name")
        center = np.array(tok.vector(f"eye {ename} centre"))
        radius = tok.float(f"the radius of eye {ename}", 0.0, MAX_COORDINATE, open_lo=True)
        eyes.append(EyeGlobe(ename, center, radius))
    _keyword(tok, "end")
    tok.expect_end("patch file")
    check_trims(holes)
    return SplinePatch(name, P, u_knots, v_knots, tuple(ties), tuple(holes), tuple(eyes))


def format_spl(patch: SplinePatch) -> str:
    """The text of ``patch`` as a ``.spl`` file."""
    f = format_float
    rows, cols = patch.shape
    out = [
        f"{MAGIC} {VERSION}",
        "# facerender spline patch: grammar in docs/spl-format.md",
        f"name {patch.name}",
        f"grid {rows} {cols}  # rows columns",
        "order 4 4  # v u (cubic)",
        f"uknots {len(patch.u_knots)}",
        "  " + " ".join(f(k) for k in patch.u_knots),
        f"vknots {len(patch.v_knots)}",
        "  " + " ".join(f(k) for k in patch.v_knots),
        "points  # row col x y z",
    ]
    for r in range(rows):
        for c in range(cols):
            x, y, z = patch.control_points[r, c]
            out.append(f"  {r} {c} {f(x)} {f(y)} {f(z)}")
    out.append(f"ties {len(patch.ties)}  # row col follows row2 col2")
    out += [f"  {a[0]} {a[1]} {b[0]} {b[1]}" for a, b in patch.ties]
    out.append(f"holes {len(patch.holes)}")
    for h in patch.holes:
        out.append(f"  hole {h.name} {h.order} {len(h.points)}  # name order count; u v")
        out += [f"    {f(u)} {f(v)}" for u, v in h.points]
    out.append(f"eyes {len(patch.eyes)}  # name x y z radius")
    for e in patch.eyes:
        out.append(f"  eye {e.name} {' '.join(f(v) for v in e.center)} {f(e.radius)}")
    out.append("end")
    return "\n".join(out) + "\n"


def write_spl(patch: SplinePatch, path: str | Path) -> Path:
    """Write ``patch`` to ``path`` (atomically: a temporary file, then a rename)."""
    return write_text(path, format_spl(patch))
