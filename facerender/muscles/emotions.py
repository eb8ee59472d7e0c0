"""Emotion prototypes: the AU combinations that portray the basic emotions, as named expressions.

The one table of them (:data:`PROTOTYPES`), from the FACS Investigator's Guide (Ekman,
Friesen & Hager 2002, table 10-1), which gathers the prototypes of EMFACS (Friesen & Ekman
1983) after the FACS manual (Ekman & Friesen 1978); FACS-based generators use them too
(FACSGen, Roesch et al. 2011; HapFACS, Amini, Lisetti & Ruiz 2015). An emotion's name
stands wherever FACS notation does (``facerender pose happiness``, ``"sadness+L12"``, a
stimulus design's ``emotions``): :func:`facerender.muscles.facs.parse_terms` expands it.

A prototype's terms of the lids and lips (AU 5, 41-43, 45, 46 and 18, 22-25, 28, which
come with the face's parts) are *optional*: a rig without them poses the rest (surprise is 1+2+26
without AU5) and :func:`left_out` says what was dropped. The bundled rig has them all: it
poses every prototype whole. Every other term is
required: a rig without AU15 cannot pose sadness (an InputError names the AU).

>>> PROTOTYPES["sadness"]
'1+4+15'
>>> [t.text for t in expand("surprise")]
['1', '2', '5B', '26']
"""

from __future__ import annotations

__all__ = ["PROTOTYPES", "PART_AUS", "SOURCE", "is_emotion", "expand", "left_out"]

#: The prototypes, FACS notation (a letter is the prototype's own intensity; terms without
#: one take the caller's, E for a pose).
PROTOTYPES = {
    "happiness": "6+12+25",  # the smile with the lips parted, EMFACS' 6+12+25 (the Guide's is 6+12)
    "sadness": "1+4+15",
    "surprise": "1+2+5B+26",
    "fear": "1+2+4+5+7+20+26",
    "anger": "4+5+7+23",
    "disgust": "9+15+16",
    "contempt": "R12A+R14A",
}

#: AUs of the lids and lips (SPEC.md section 9: the face-parts issue), optional in a
#: prototype until the rig has them.
PART_AUS = frozenset({5, 41, 42, 43, 45, 46, 18, 22, 23, 24, 25, 28})

SOURCE = ("Ekman, Friesen & Hager (2002), FACS Investigator's Guide, table 10-1 (the EMFACS prototypes of "
          "Friesen & Ekman 1983, after Ekman & Friesen 1978)")


def is_emotion(word: str) -> bool:
    """Whether ``word`` names a prototype (case does not matter)."""
    return str(word).strip().lower() in PROTOTYPES


def expand(name: str) -> list:
    """The :class:`~facerender.muscles.facs.Term` s of emotion ``name``, each marked with
    the emotion and whether it is optional (:data:`PART_AUS`)."""
    from dataclasses import replace

    from .facs import parse_terms

    key = str(name).strip().lower()
    return [replace(t, emotion=key, optional=t.number in PART_AUS) for t in parse_terms(PROTOTYPES[key])]


def left_out(expr: str, rig) -> list:
    """The optional terms of the emotions in ``expr`` that ``rig`` cannot make (its AU is
    missing), as ``(emotion, term)`` pairs: what :func:`facerender.muscles.parse_facs` drops.

    >>> from facerender.files.rig import load_rig
    >>> from facerender.muscles import Rig
    >>> full = load_rig()
    >>> without_lids = Rig(full.mask, [au for au in full.action_units if au.name != "AU5"])
    >>> [(e, t.text) for e, t in left_out("surprise", without_lids)]
    [('surprise', '5B')]
    """
    from .facs import parse_terms

    names = set(rig.au_names())
    return [(t.emotion, t) for t in parse_terms(expr) if t.optional and f"AU{t.number}" not in names]
