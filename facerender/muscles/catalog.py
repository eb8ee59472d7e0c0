"""What the FACS manual calls each Action Unit, the muscles under it, and a rig's table of them.

The names are the FACS manual's (Ekman & Friesen 1978; Ekman, Friesen & Hager 2002,
where 13 became "Cheek Puffer": we keep the thesis' 1978 name); the muscles are thesis
chapter 3's attributions where it gives them (its "zygomaticus minor" for 10 and 11),
else the manual's. :func:`au_table` is what ``facerender aus`` prints.

>>> FACS_NAMES[26]
'Jaw Drop'
>>> from facerender.files.rig import load_rig
>>> row = au_table(load_rig())[0]
>>> row.number, row.name, row.sides, row.data
(1, 'Inner Brow Raiser', 'L R', 'appendix')
"""

from __future__ import annotations

from dataclasses import dataclass

from .model import Hinge, Sphincter, Symmetry

__all__ = ["FACS_NAMES", "MUSCLES", "APPENDIX_AUS", "AURow", "au_table", "format_table"]

FACS_NAMES = {
    1: "Inner Brow Raiser", 2: "Outer Brow Raiser", 4: "Brow Lowerer", 5: "Upper Lid Raiser",
    6: "Cheek Raiser", 7: "Lid Tightener", 9: "Nose Wrinkler", 10: "Upper Lip Raiser",
    11: "Nasolabial Furrow Deepener", 12: "Lip Corner Puller", 13: "Sharp Lip Puller", 14: "Dimpler",
    15: "Lip Corner Depressor", 16: "Lower Lip Depressor", 17: "Chin Raiser", 18: "Lip Pucker",
    20: "Lip Stretcher", 22: "Lip Funneler", 23: "Lip Tightener", 24: "Lip Pressor", 25: "Lips Part",
    26: "Jaw Drop", 27: "Mouth Stretch", 28: "Lip Suck", 38: "Nostril Dilator", 39: "Nostril Compressor",
    41: "Lid Droop", 42: "Slit", 43: "Eyes Closed", 44: "Squint", 45: "Blink", 46: "Wink",
    61: "Eyes Turn Left", 62: "Eyes Turn Right", 63: "Eyes Up", 64: "Eyes Down",
}

MUSCLES = {
    1: "frontalis, pars medialis", 2: "frontalis, pars lateralis",
    4: "corrugator supercilii, depressor supercilii, procerus", 5: "levator palpebrae superioris",
    6: "orbicularis oculi, pars orbitalis", 7: "orbicularis oculi, pars palpebralis",
    9: "levator labii superioris alaeque nasi", 10: "zygomaticus minor", 11: "zygomaticus minor",
    12: "zygomaticus major", 13: "levator anguli oris (caninus)", 14: "buccinator, orbicularis oris",
    15: "depressor anguli oris", 16: "depressor labii inferioris", 17: "mentalis", 18: "incisivii labii",
    20: "risorius, platysma", 22: "orbicularis oris", 23: "orbicularis oris", 24: "orbicularis oris",
    25: "depressor labii inferioris, mentalis relaxed", 26: "masseter, temporalis relaxed (the jaw)",
    27: "pterygoids, digastric (the jaw)", 28: "orbicularis oris", 38: "nasalis, pars alaris",
    39: "nasalis, pars transversa; depressor septi", 41: "levator palpebrae superioris relaxed",
    42: "orbicularis oculi", 43: "levator palpebrae superioris relaxed, orbicularis oculi",
    44: "orbicularis oculi, pars palpebralis", 45: "orbicularis oculi, levator palpebrae relaxed",
    46: "orbicularis oculi, levator palpebrae relaxed",
    61: "lateral rectus (left eye), medial rectus (right eye)",
    62: "medial rectus (left eye), lateral rectus (right eye)",
    63: "superior rectus, inferior oblique", 64: "inferior rectus, superior oblique",
}

#: The AUs the thesis implemented (section 3.4), whose files Appendix A.2.2 prints and the
#: bundled rig ships verbatim.
APPENDIX_AUS = frozenset({1, 2, 4, 12})


@dataclass(frozen=True)
class AURow:
    """One line of ``facerender aus``."""

    number: int | None
    au: str
    name: str
    muscles: str
    sides: str
    symmetry: str
    zipmax: float
    affectors: str
    data: str


def _affectors(au) -> str:
    """``"2: 5 muscles, 1 hinge"``: the affectors of one side and what they hold (muscles,
    hinges, sphincters)."""
    zipper = au.zippers[0]
    strands = [m for a in zipper.affectors for m in a.muscles]
    hinges = sum(isinstance(m, Hinge) for m in strands)
    rings = sum(isinstance(a, Sphincter) for a in zipper.affectors)
    plural = lambda n, word: f"{n} {word}{'s' if n != 1 else ''}"
    kinds = [plural(len(strands) - hinges, "muscle")] if len(strands) > hinges else []
    kinds += [plural(hinges, "hinge")] if hinges else []
    kinds += [plural(rings, "sphincter")] if rings else []
    return f"{len(zipper.affectors)}: {', '.join(kinds)}"


def au_table(rig) -> list[AURow]:
    """A row per AU of ``rig``, by FACS number."""
    rows = []
    order = sorted(rig.action_units, key=lambda au: (au.number is None, au.number or 0, au.name))
    for au in order:
        n = au.number
        sides = "medial" if au.symmetry == Symmetry.MEDIAL else "L R"
        rows.append(AURow(n, au.name, FACS_NAMES.get(n, "?"), MUSCLES.get(n, "?"), sides, au.symmetry.name,
                          au.zipmax, _affectors(au), "appendix" if n in APPENDIX_AUS else "ours"))
    return rows


def format_table(rows, markdown: bool = False) -> str:
    """The rows as aligned text (or a Markdown table)."""
    head = ("AU", "FACS name", "muscles", "sides", "symmetry", "zipmax", "affectors (a side)", "data")
    cells = [(r.au, r.name, r.muscles, r.sides, r.symmetry, f"{r.zipmax:g}", r.affectors, r.data) for r in rows]
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        return "\n".join(lines + ["| " + " | ".join(c) + " |" for c in cells]) + "\n"
    widths = [max(len(x) for x in col) for col in zip(head, *cells)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join(fmt.format(*row).rstrip() for row in [head, *cells]) + "\n"
