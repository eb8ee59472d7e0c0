"""Action Unit files (.au), Appendix A.2.1 and A.2.2.

The A.2.1 grammar has a five-line head::

    name                  the AU number (integer 1..9999; "AU<name>" is the AU's name)
    r g b                 zipper colour (3 floats in [0, 1])
    symmetry              OFF = 0, ON = 1, MEDIAL = 2
    zipmax                the longest a zipper may be pulled (float in (0, 100])
    num_aff               number of affectors on each side (integer)

The files Appendix A.2.2 prints (and that we ship in data/rig/) have a four-line head,
``1`` / ``r g b`` / ``zipmax`` / ``num_aff``: the "1" is a placeholder for the AU number
("Fill in the Action Unit number", checked as the five-line head's first value is, then
unused) and there is no symmetry line. Both are read; the
full five-line head is written. For a four-line head the AU name comes from the file
name (``au12.au`` -> ``AU12``) and the symmetry is OFF, as section 5.3 sets it for AU2.

Then, for each side (left first; one side only for MEDIAL)::

    origin                3 floats (mask units, each in [-100, 100])
    zipper                3 floats (the moving end of the strip)
    label                 one word (printable, at most 64 characters)
    loc.x loc.y           label position (2 floats, screen VDC)
    then num_aff affectors:
        lmin lmax         active range of the zipper length (2 floats)
        num_mus           number of muscles (integer)
        mus_file          num_mus muscle file names
      or a sphincter (the draw-string bag, facerender.muscles.model.Sphincter):
        lmin lmax
        sphincter         the keyword, where a plain affector has num_mus
        cx cy cz          centre (3 floats, mask units)
        ax ay az          axis: normal of the plane the curve contracts in (3 floats,
                          at least 1e-6 long)
        mobility          how far the farthest point moves per unit contraction (float
                          in [-100, 100])
        num_pts           points on the closed curve (integer, 3..64)
        row col           num_pts control points, in order round the curve, none twice

Muscle file names resolve against the folder of the .au file, a leading ``data/``
dropped (:func:`facerender.files.tokens.resolve_reference`). A name ending in
``.hinge`` names a hinge (our affector kind for the jaw, :mod:`facerender.files.hinge`)
in a muscle's place; the thesis' files name only ``.mus`` files and read as before.
Pulled to zipmax, one zipper may move a control point by at most
:data:`facerender.limits.MAX_REACH` (its affectors' ranges times their muscles'
mobilities; a hinge's arc, its turn times the point's distance from the axis).

Which head a file has is decided by its shape. In the four-line head the value after
``num_aff`` starts a line of three (the origin vector); in the five-line head the three
values after the colour (symmetry, zipmax, num_aff) stand alone on their lines before the
origin's line of three. When the line layout is neither (everything on one line, or one
value a line), the 13th value decides: a number (the zipper vector's z) means the
five-line head, a word (the left label) the four-line one.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..errors import shorten
from ..limits import MAX_COORDINATE, MAX_MOBILITY, MAX_REACH
from ..muscles.model import MAX_SPHINCTER_POINTS, ActionUnit, Affector, Hinge, Sphincter, Symmetry, Zipper
from .hinge import HINGE_SUFFIX, format_hinge, parse_hinge
from .mus import THESIS_GRID, format_mus, parse_mus
from .tokens import Tokens, format_float, is_integer, is_number, number_text, resolve_reference

__all__ = ["read_au", "write_au", "format_au", "MAX_AU_NUMBER"]

_AU_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,31}")
#: The largest AU number a file may give (FACS numbers run to the 90s).
MAX_AU_NUMBER = 9999


def _five_line_head(tok: Tokens) -> bool:
    lines = [item[1] if item else None for item in (tok.peek(i) for i in range(10))]
    if None not in lines:
        # Four-line head: tokens 6, 7, 8 (0-based) are the origin, on one line.
        if lines[4] != lines[5] != lines[6] and lines[6] == lines[7] == lines[8]:
            return False
        # Five-line head: symmetry, zipmax, num_aff alone on their lines, then the origin.
        if lines[4] != lines[5] != lines[6] != lines[7] and lines[7] == lines[8] == lines[9]:
            return True
    nth = tok.peek(12)
    return nth is not None and is_number(nth[0])


def _name_from_file(path: Path) -> str:
    m = re.fullmatch(r"au([0-9]{1,9})", path.stem, flags=re.IGNORECASE)
    return f"AU{int(m.group(1))}" if m else path.stem


def read_au(path: str | Path, grid: tuple[int, int] = THESIS_GRID) -> ActionUnit:
    """Read an Action Unit file and every muscle file it names.

    Parameters
    ----------
    path : str or Path
    grid : (rows, cols)
        The control grid the muscles' indices must lie in (the mask's shape).

    Returns
    -------
    ActionUnit

    Raises
    ------
    InputError
        ``FILE:LINE: what was expected``: a value that is not a number, a wrong count,
        a missing muscle file (reported at the line naming it), a bad muscle file
        (reported in that file).
    """
    path = Path(path)
    tok = Tokens(path, "AU file")
    cache: dict[Path, object] = {}
    if _five_line_head(tok):
        name = _au_name(tok, "the AU number")
        color = _color(tok)
        symmetry = Symmetry(tok.int("symmetry (OFF = 0, ON = 1, MEDIAL = 2)", 0, 2))
    else:
        _au_name(tok, "the AU number placeholder")  # read as the five-line head's, then unused
        name = _name_from_file(path)
        color = _color(tok)
        symmetry = Symmetry.OFF
    zipmax = tok.float("zipmax", 0.0, MAX_COORDINATE, open_lo=True)
    num_aff = tok.int("the number of affectors", 1)
    zippers = []
    for side in range(1 if symmetry == Symmetry.MEDIAL else 2):
        zippers.append(_read_side(tok, path, side, zipmax, num_aff, grid, cache))
    tok.expect_end("AU file (the right side is complete)" if len(zippers) == 2 else "AU file")
    return ActionUnit(name, color, zipmax, symmetry, tuple(zippers))


def _au_name(tok: Tokens, what: str) -> str:
    """The head's first value: an AU number (1..MAX_AU_NUMBER, ``12`` -> ``"AU12"``) or
    an AU name (ASCII letters, digits and ``_``)."""
    nxt = tok.peek()
    if nxt is not None and is_integer(nxt[0]):
        return f"AU{tok.int(what, 1, MAX_AU_NUMBER)}"
    name, line = tok.word(what)
    if not _AU_NAME.fullmatch(name):
        raise tok.error(f"expected {what} (an integer such as 12) or an AU name (ASCII letters, "
                        f"digits and _, at most 32), got {shorten(name)}", line)
    return name


def _color(tok: Tokens) -> tuple:
    return tuple(tok.float(f"the zipper colour ({c})", 0.0, 1.0) for c in "rgb")


def _check_reach(tok: Tokens, where: str, affectors, lines) -> None:
    """InputError unless pulling the zipper to zipmax moves every control point by at
    most :data:`~facerender.limits.MAX_REACH` (each affector's reach at a point, its
    range times its pull there, summed: the triangle inequality), at the line of the
    affector that moves the point most."""
    reach: dict = {}
    for a, aff in enumerate(affectors):
        for rc, share in aff.reach().items():
            total, parts = reach.get(rc, (0.0, []))
            reach[rc] = (total + share, parts + [(share, a)])
    for rc, (total, parts) in reach.items():
        if total > MAX_REACH:
            share, a = max(parts)
            aff = affectors[a]
            if isinstance(aff, Sphincter):
                what = "the sphincter's mobility"
            else:
                what = "the mobility of " + ", ".join(shorten(f) for f, m in zip(aff.files, aff.muscles)
                                                      if rc in m.points)
            raise tok.error(f"the {where} zipper can move control point {rc} by {total:.6g} mask units; "
                            f"at most {MAX_REACH:g} (lmax - lmin times {what})", lines[a])


def _read_sphincter(tok: Tokens, lmin: float, lmax: float, what: str, grid) -> Sphincter:
    """The body of a ``sphincter`` affector (after its ``lmin lmax`` and the keyword)."""
    rows, cols = grid
    centre = tok.vector(f"the centre of the {what}")
    axis = tok.direction(f"the axis of the {what}")
    mobility = tok.float(f"the mobility of the {what}", -MAX_MOBILITY, MAX_MOBILITY)
    n = tok.int(f"the number of points on the {what}'s curve", 3, MAX_SPHINCTER_POINTS)
    points = []
    for i in range(n):
        line = tok.line()
        r = tok.int(f"the row of point {i + 1} of the {what}", high=None)
        c = tok.int(f"the column of point {i + 1} of the {what}", high=None)
        if not (0 <= r < rows and 0 <= c < cols):
            raise tok.error(f"control point ({r}, {c}) outside the {rows} x {cols} grid", line)
        if (r, c) in points:
            raise tok.error(f"control point ({r}, {c}) twice on the {what}'s curve", line)
        points.append((r, c))
    return Sphincter(lmin, lmax, centre, axis, mobility, tuple(points))


#: Affector kinds after ``lmin lmax``, by keyword (a plain affector has its muscle count
#: there instead): keyword -> reader(tokens, lmin, lmax, what, grid) -> affector.
AFFECTOR_KINDS = {"sphincter": _read_sphincter}


def _read_side(tok, path, side, zipmax, num_aff, grid, cache) -> Zipper:
    where = ("left", "right")[side]
    origin = tok.vector(f"the {where} origin")
    point = tok.vector(f"the {where} zipper vector")
    label = tok.name(f"the {where} label")
    label_pos = tok.vector(f"the {where} label position", 2)
    affectors, lines = [], []
    for a in range(num_aff):
        what = f"{where} affector {a + 1} of {num_aff}"
        line = tok.line()
        lines.append(line)
        lmin = tok.float(f"lmin of the {what}")
        lmax = tok.float(f"lmax of the {what}")
        if not 0.0 <= lmin <= lmax <= zipmax:
            raise tok.error(f"expected 0 <= lmin <= lmax <= zipmax ({number_text(zipmax)}) for the {what}, "
                            f"got {number_text(lmin)} {number_text(lmax)}", line)
        kind = tok.peek()
        if kind is not None and not is_number(kind[0]):
            word, kline = tok.word(f"the number of muscles of the {what} (or an affector kind: "
                                   f"{', '.join(AFFECTOR_KINDS)})")
            if word not in AFFECTOR_KINDS:
                raise tok.error(f"expected the number of muscles of the {what}, or an affector kind "
                                f"({', '.join(AFFECTOR_KINDS)}), got {shorten(word)}", kline)
            affectors.append(AFFECTOR_KINDS[word](tok, lmin, lmax, what, grid))
            continue
        num_mus = tok.int(f"the number of muscles of the {what}", 1)
        files, muscles = [], []
        for m in range(num_mus):
            ref, target = tok.reference(path.parent, "muscle file", num_mus, m, f" for the {what}")
            if target not in cache:
                if target.suffix.lower() == HINGE_SUFFIX:
                    cache[target] = parse_hinge(Tokens(target, "hinge file"), grid, zipmax)
                else:
                    cache[target] = parse_mus(Tokens(target, "muscle file"), grid)
            files.append(ref)
            muscles.append(cache[target])
        affectors.append(Affector(lmin, lmax, tuple(muscles), tuple(files)))
    _check_reach(tok, where, affectors, lines)
    return Zipper(origin, point, label, label_pos, tuple(affectors))


def format_au(au: ActionUnit) -> str:
    """The text of a .au file for ``au``, with the full five-line head of A.2.1."""
    f = format_float
    name = str(au.number) if au.number is not None and au.name == f"AU{au.number}" else au.name
    lines = [name, " ".join(f(x) for x in au.color), str(int(au.symmetry)), f(au.zipmax),
             str(len(au.zippers[0].affectors))]
    for zipper in au.zippers:
        lines += ["", " ".join(f(x) for x in zipper.origin), " ".join(f(x) for x in zipper.point),
                  zipper.label, " ".join(f(x) for x in zipper.label_pos), ""]
        for aff in zipper.affectors:
            if isinstance(aff, Sphincter):
                lines += [f"{f(aff.lmin)} {f(aff.lmax)}", "sphincter", " ".join(f(x) for x in aff.centre),
                          " ".join(f(x) for x in aff.axis), f(aff.mobility), str(len(aff.points)),
                          *(f"{r} {c}" for r, c in aff.points)]
                continue
            lines += [f"{f(aff.lmin)} {f(aff.lmax)}", str(len(aff.muscles)), *aff.files]
    return "\n".join(lines) + "\n"


def write_au(path: str | Path, au: ActionUnit, muscles: bool = True) -> None:
    """Write ``au`` to ``path`` (five-line head); with ``muscles``, also write each muscle
    file it names, where :func:`read_au` will look for it (beside ``path``, a leading
    ``data/`` dropped). :func:`read_au` then reads back an equal ActionUnit."""
    path = Path(path)
    if muscles:
        written: dict[Path, object] = {}
        for zipper in au.zippers:
            for aff in zipper.affectors:
                for ref, mus in zip(getattr(aff, "files", ()), getattr(aff, "muscles", ())):
                    target = resolve_reference(path.parent, ref)
                    if isinstance(mus, Hinge) != (target.suffix.lower() == HINGE_SUFFIX):
                        raise ValueError(f"{au.name}: {ref!r} must end in {HINGE_SUFFIX} exactly when it holds a hinge")
                    if written.setdefault(target, mus) != mus:
                        raise ValueError(f"{au.name}: two different muscles would be written to {target}")
        for target, mus in written.items():
            write_text(target, format_hinge(mus) if isinstance(mus, Hinge) else format_mus(mus))
    write_text(path, format_au(au))
