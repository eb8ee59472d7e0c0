"""FACS notation for poses: ``"1+2+4"``, ``"L12"``, ``"R12C"``, ``"1B+2B+4"``, ``"neutral"``.

A term is ``[L|R]<AU number>[A-E]`` (an ``AU`` before the number is allowed, case does
not matter): ``L``/``R`` pulls the left (side 0) / right (side 1) zipper only, no prefix
pulls every zipper of the AU; the intensity letter sets the length as a fraction of the
AU's zipmax, A-E = 15, 30, 55, 85, 100 % (the levels HapFACS uses), and a bare number
means E. ``"neutral"`` or ``"0"`` is the rest face.

Asking one side of an AU whose symmetry is ON, or a side of a MEDIAL AU, is an
InputError: the rig cannot do what the notation says.

>>> INTENSITY["C"]
0.55
"""

from __future__ import annotations

import re
from typing import Mapping

from ..errors import InputError
from .model import Rig, Symmetry

__all__ = ["parse_facs", "format_facs", "split_facs", "INTENSITY"]

INTENSITY = {"A": 0.15, "B": 0.30, "C": 0.55, "D": 0.85, "E": 1.00}

_TERM = re.compile(r"(?P<side>[LR])?(?:AU)?(?P<number>\d+)(?P<level>[A-E])?", re.IGNORECASE)
_NEUTRAL = ("neutral", "0")


def parse_facs(expr: str, rig: Rig) -> dict:
    """The pose a FACS expression names.

    Parameters
    ----------
    expr : str
        ``"1+2+4"``, ``"L12"``, ``"R12C"``, ``"1B+2B+4D"``, ``"neutral"`` / ``"0"``.
    rig : Rig

    Returns
    -------
    dict {(au_name, side): length}
        Every zipper of the rig; those not named are 0.

    Raises
    ------
    InputError
        A term that is not FACS notation, an AU the rig lacks (naming the rig's AUs), a
        side an AU cannot move alone, or a zipper named twice.
    """
    pose = rig.rest_pose()
    text = expr.strip()
    if text.lower() in _NEUTRAL:
        return pose
    if not text:
        raise InputError("empty FACS expression; expected e.g. '1+2', 'L12B' or 'neutral'")
    named: dict = {}
    for raw in text.split("+"):
        term = raw.strip()
        if term.lower() in _NEUTRAL:
            raise InputError(f"{term!r} in FACS expression {expr!r}: neutral ('0') stands alone")
        m = _TERM.fullmatch(term)
        if m is None:
            raise InputError(f"{term!r} in FACS expression {expr!r}: expected [L|R]<AU number>[A-E], e.g. 'L12B'")
        name = f"AU{int(m['number'])}"
        try:
            au = rig.action_unit(name)
        except InputError:
            raise InputError(f"unknown AU {int(m['number'])} in FACS expression {expr!r}; "
                             f"this rig has {', '.join(rig.au_names())}") from None
        side = m["side"].upper() if m["side"] else None
        if side is not None and au.symmetry == Symmetry.MEDIAL:
            raise InputError(f"{term!r}: {name} is MEDIAL (one zipper); write it without L or R")
        if side is not None and au.symmetry == Symmetry.ON:
            raise InputError(f"{term!r}: {name} has symmetry ON, so one side cannot move alone; "
                             f"write {term[1:]!r}, or set symmetry OFF in its .au file")
        sides = au.sides if side is None else ((0,) if side == "L" else (1,))
        level = (m["level"] or "E").upper()
        for s in sides:
            key = (name, s)
            if key in named:
                raise InputError(f"{term!r}: {name} side {s} is already given by {named[key]!r} in {expr!r}")
            named[key] = term
            pose[key] = INTENSITY[level] * au.zipmax
    return pose


def _letter(fraction: float) -> str:
    return min(INTENSITY, key=lambda k: abs(INTENSITY[k] - fraction))


def format_facs(pose: Mapping, rig: Rig) -> str:
    """A FACS label for a pose: ``"1+2"``, ``"L12B"``, ``"4C+L12+R12B"``, ``"neutral"``.

    Each non-zero zipper gets the intensity letter nearest its length / zipmax (E is
    left out, as a bare number means E). ``parse_facs(format_facs(p, rig), rig) == p``
    for every pose that parse_facs makes.
    """
    full = rig.check_pose(pose)
    terms = []
    order = sorted(rig.action_units, key=lambda au: (au.number is None, au.number or 0, au.name))
    for au in order:
        number = au.number if au.number is not None else au.name
        letters = {}
        for s in au.sides:
            z = full[(au.name, s)]
            if z > 0:
                letter = _letter(z / au.zipmax)
                letters[s] = "" if letter == "E" else letter
        if not letters:
            continue
        if len(letters) == len(au.sides) and len(set(letters.values())) == 1:
            terms.append(f"{number}{letters[au.sides[0]]}")
        else:
            terms += [f"{'LR'[s]}{number}{letter}" for s, letter in letters.items()]
    return "+".join(terms) if terms else "neutral"


def split_facs(expr: str) -> list[tuple[str | None, int, str | None]]:
    """The terms of a FACS expression as (side "L"/"R" or None, AU number, letter or None).

    The grammar only (no rig): ``[]`` for neutral; InputError for a term that is not
    ``[L|R]<AU number>[A-E]``. ``"+".join(f"{s or ''}{n}{l or ''}" ...)`` writes it back.

    >>> split_facs("1+R12c")
    [(None, 1, None), ('R', 12, 'C')]
    """
    text = expr.strip()
    if text.lower() in _NEUTRAL:
        return []
    terms = []
    for raw in text.split("+"):
        m = _TERM.fullmatch(raw.strip())
        if m is None:
            raise InputError(f"{raw.strip()!r} in FACS expression {expr!r}: expected [L|R]<AU number>[A-E], e.g. 'L12B'")
        terms.append((m["side"].upper() if m["side"] else None, int(m["number"]),
                      m["level"].upper() if m["level"] else None))
    return terms
