"""FACS notation for poses: ``"1+2+4"``, ``"L12"``, ``"R12C"``, ``"1B+2B+4"``, ``"neutral"``.

A term is ``[L|R]<AU number>[A-E]`` (an ``AU`` before the number is allowed, case does
not matter): ``L``/``R`` pulls the left (side 0) / right (side 1) zipper only, no prefix
pulls every zipper of the AU; the intensity letter sets the length as a fraction of the
AU's zipmax, A-E = 15, 30, 55, 85, 100 % (the levels HapFACS uses), and a bare number
means E. ``"neutral"`` or ``"0"`` is the rest face. An emotion's name (``happiness``,
:mod:`facerender.muscles.emotions`) stands for its prototype's terms.

Asking one side of an AU whose symmetry is ON, or a side of a MEDIAL AU, is an
InputError: the rig cannot do what the notation says.

>>> INTENSITY["C"]
0.55
"""

from __future__ import annotations

import re
from typing import Mapping

from dataclasses import dataclass

from ..errors import InputError
from .emotions import PROTOTYPES, expand, is_emotion
from .model import Symmetry

__all__ = ["Term", "parse_terms", "parse_facs", "format_facs", "INTENSITY"]

#: FACS intensity letters as fractions of zipmax (HapFACS' levels; SPEC.md section 5).
INTENSITY = {"A": 0.15, "B": 0.30, "C": 0.55, "D": 0.85, "E": 1.00}

_TERM = re.compile(r"(?P<side>[LR])?(?:AU)?(?P<number>[0-9]+)(?P<level>[A-E])?", re.IGNORECASE | re.ASCII)
_NEUTRAL = ("neutral", "0")


@dataclass(frozen=True)
class Term:
    """One term of a FACS expression: ``"L12B"`` -> side ``"L"``, number 12, level ``"B"``.

    ``side`` is ``"L"``, ``"R"`` or None (every zipper of the AU); ``level`` A-E, or None
    when the term has no letter (which means E). A term of an emotion's prototype names
    the ``emotion``; its lid and lip terms are ``optional``
    (:data:`facerender.muscles.emotions.PART_AUS`).
    """

    text: str
    side: str | None
    number: int
    level: str | None
    emotion: str | None = None  # the emotion prototype the term comes from
    optional: bool = False  # a lid or lip term of a prototype: left out when the rig lacks it

    @property
    def fraction(self) -> float:
        """The intensity as a fraction of zipmax (:data:`INTENSITY`; no letter is E)."""
        return INTENSITY[self.level or "E"]


def parse_terms(expr: str) -> list[Term]:
    """The terms of a FACS expression, without a rig; [] for ``"neutral"`` / ``"0"``.

    The one reader of the notation's grammar (the rig's poses and the lookdev drawings
    use it).

    >>> [(t.side, t.number, t.level) for t in parse_terms("L12C+1")]
    [('L', 12, 'C'), (None, 1, None)]

    Raises
    ------
    InputError
        An empty expression, a term that is not ``[L|R]<AU number>[A-E]``, or
        ``neutral`` beside other terms.
    """
    text = str(expr).strip()
    if text.lower() in _NEUTRAL:
        return []
    if not text:
        raise InputError("empty FACS expression; expected e.g. '1+2', 'L12B' or 'neutral'")
    terms = []
    for raw in text.split("+"):
        term = raw.strip()
        if term.lower() in _NEUTRAL:
            raise InputError(f"{term!r} in FACS expression {_short(expr)}: neutral ('0') stands alone")
        if is_emotion(term):
            terms += expand(term)
            continue
        m = _TERM.fullmatch(term)
        if m is None:
            raise InputError(f"{_short(term)} in FACS expression {_short(expr)}: expected [L|R]<AU number>[A-E], "
                             f"e.g. 'L12B', or an emotion ({', '.join(PROTOTYPES)})")
        terms.append(Term(term, m["side"].upper() if m["side"] else None, int(m["number"]),
                          m["level"].upper() if m["level"] else None))
    return terms


def _short(text: str, limit: int = 60) -> str:
    """``repr`` of ``text``, cut to ``limit`` characters (a message stays one short line)."""
    text = str(text)
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} characters)"


def parse_facs(expr: str, rig) -> dict:
    """The pose a FACS expression names.

    Parameters
    ----------
    expr : str
        ``"1+2+4"``, ``"L12"``, ``"R12C"``, ``"1B+2B+4D"``, ``"neutral"`` / ``"0"``, an
        emotion (``"happiness"``, ``"sadness+L12"``): its prototype's lid and lip terms
        are left out when the rig lacks their AU (:func:`~facerender.muscles.emotions.left_out`).
    rig : facerender.muscles.Rig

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
    named: dict = {}
    for term in parse_terms(expr):
        name = f"AU{term.number}"
        if term.optional and name not in rig.units.au_names():
            continue  # a lid or lip term of an emotion the rig cannot make yet (emotions.left_out)
        try:
            au = rig.action_unit(name)
        except InputError:
            of = f" (in {term.emotion}: {PROTOTYPES[term.emotion]})" if term.emotion else ""
            raise InputError(f"unknown AU {term.number} in FACS expression {_short(expr)}{of}; "
                             f"this rig has {', '.join(rig.au_names())}") from None
        if term.side is not None and au.symmetry == Symmetry.MEDIAL:
            raise InputError(f"{term.text!r}: {name} is MEDIAL (one zipper); write it without L or R")
        if term.side is not None and au.symmetry == Symmetry.ON:
            raise InputError(f"{term.text!r}: {name} has symmetry ON, so one side cannot move alone; "
                             f"write {term.text[1:]!r}, or set symmetry OFF in its .au file")
        sides = au.sides if term.side is None else ((0,) if term.side == "L" else (1,))
        for s in sides:
            key = (name, s)
            if key in named:
                raise InputError(f"{term.text!r}: {name} side {s} is already given by {named[key]!r} in {_short(expr)}")
            named[key] = term.emotion or term.text
            pose[key] = term.fraction * au.zipmax
    return pose


def _letter(fraction: float) -> str:
    return min(INTENSITY, key=lambda k: abs(INTENSITY[k] - fraction))


def format_facs(pose: Mapping, rig) -> str:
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
