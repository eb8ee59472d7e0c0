"""Stimulus designs (TOML): factors crossed into cells, one image or clip each.

::

    res = [256, 256]           # or one number; default 256
    spp = 64                   # default 64
    seed = 0
    rig = "my.file"            # optional: the rig's name file (default: the bundled rig)
    density = 16000            # optional: tessellation density

    [factors]
    aus = [1, 2, 4]            # single AUs ...
    facs = ["1+2", "4+L12"]    # ... and/or FACS expressions ...
    emotions = ["sadness"]     # ... and/or emotion prototypes (muscles.emotions)
    intensities = ["C", "E"]   # A-E, for every term without its own letter (default ["E"])
    sides = ["L", "R"]         # L, R, both: for every term without its own side (default ["both"])
    views = ["front", 30]      # front (0), left (30), right (-30) or a yaw in degrees (default ["front"])
    scenes = ["facs"]          # scene names or .toml files (default ["facs"])
    identities = ["default", "long"]   # facial types (default ["default"])
    kinds = ["still"]          # still and/or clip (default ["still"])

    [identity.long]            # conformation factors (facerender.skin.conform), 1.0 = as is
    nose_length = 1.2

    [clip]                     # the envelope of every clip (facerender.timing)
    fps = 24
    onset = 0.5                # seconds; defaults: timing.POSED
    apex = 1.0
    offset = 0.7
    lead = 0.25                # rest before the onset and after the offset
    tail = 0.25

A yaw turns the camera about the vertical axis through the face: positive yaws show
the face's left side. The cells are the product of the factors, in the order above
(expressions slowest, kinds fastest); a neutral expression takes no intensity or side,
and cells that come out identical are kept once. A cell's ``side`` is what its FACS
string does (``R12`` stays ``R`` whatever the sides factor says; ``4+L12`` is ``mixed``).
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, fields
from pathlib import Path

from ..errors import InputError
from ..files.timeline import parse_au_name
from ..files.tomlfile import TomlFile, shown
from ..limits import MAX_SPP
from ..skin.tessellate import MAX_DENSITY
from ..muscles.facs import INTENSITY, parse_terms
from ..skin.conform import RANGES, Conformation
from ..timing import POSED, Phases
from ..muscles.emotions import PROTOTYPES

__all__ = ["View", "Identity", "Clip", "Cell", "Design", "read_design", "check_design", "VIEWS"]

#: The most cells one design may cross into.
MAX_CELLS = 100_000
#: Named views: yaw in degrees (positive: the camera on the face's left).
VIEWS = {"front": 0.0, "left": 30.0, "right": -30.0}
_TOP = {"res", "spp", "seed", "rig", "density", "factors", "identity", "clip"}
_FACTORS = {"aus", "facs", "emotions", "intensities", "sides", "views", "scenes", "identities", "kinds"}
_CLIP = {"fps", "onset", "apex", "offset", "lead", "tail"}
_SAFE = re.compile(r"[^A-Za-z0-9+.-]+")


@dataclass(frozen=True)
class View:
    label: str
    yaw: float


@dataclass(frozen=True)
class Identity:
    name: str
    conformation: Conformation = Conformation()

    def factors(self) -> dict:
        """The conformation factors that differ from 1.0."""
        return {f.name: getattr(self.conformation, f.name) for f in fields(self.conformation)
                if getattr(self.conformation, f.name) != 1.0}


@dataclass(frozen=True)
class Clip:
    """A clip's envelope: rest for ``lead`` s, the expression's onset, apex, offset, rest for ``tail`` s."""

    fps: float = 24.0
    phases: Phases = POSED
    lead: float = 0.25
    tail: float = 0.25


@dataclass(frozen=True)
class Cell:
    """One stimulus: what the face does, how it is seen, and what is made of it.

    ``facs`` is the full FACS string (the design's intensity and side applied to every
    term: ``"L1C+L2C"``); ``intensity`` and ``side`` are the factors' levels ("" for
    neutral); ``kind`` is ``still`` (EXR + PNG) or ``clip`` (frames + MP4).
    """

    name: str
    expression: str
    facs: str
    intensity: str
    side: str
    view: View
    scene: str
    identity: Identity
    kind: str


@dataclass(frozen=True)
class Design:
    path: Path
    cells: tuple
    res: tuple = (256, 256)
    spp: int = 64
    seed: int = 0
    rig: Path | None = None
    density: int | None = None
    clip: Clip = Clip()
    lines: dict = None  # factor -> line, for errors found against a rig


def _label(text: str) -> str:
    return _SAFE.sub("-", text.strip()).strip("-") or "x"


def _apply(expr: str, letter: str, side: str) -> str:
    """The FACS string of ``expr`` with ``letter`` and ``side`` on every term that has none."""
    terms = parse_terms(expr)
    if not terms:
        return "neutral"
    prefix = "" if side == "both" else side
    return "+".join(f"{t.side or prefix}{t.number}{t.level or letter}" for t in terms)


def _side_of(facs: str) -> str:
    """``L`` or ``R`` when every term is one-sided that way, ``both`` when none is, else ``mixed``."""
    sides = {t.side or "both" for t in parse_terms(facs)}
    return sides.pop() if len(sides) == 1 else "mixed"


def _expressions(f: TomlFile, table: dict, line) -> list[tuple[str, str, str]]:
    """(label, FACS expression, factor key) of every expression the factors list."""
    out = []
    if "aus" in table:
        for v in f.items(table, "aus", line, (int, str)):
            name = parse_au_name(v)
            if name is None:
                raise f.error(f"aus: expected AU numbers such as 12, got {shown(v)}", f.key_line("aus", line))
            out.append((name.lower(), name[2:], "aus"))
    if "facs" in table:
        for v in f.items(table, "facs", line):
            try:
                terms = parse_terms(v)
            except InputError as exc:
                raise f.error(f"facs: {exc.message}", f.key_line("facs", line)) from None
            out.append((_label(v) if terms else "neutral", v.strip(), "facs"))
    if "emotions" in table:
        for v in f.items(table, "emotions", line):
            if v.lower() not in PROTOTYPES:
                raise f.error(f"emotions: unknown emotion {shown(v)}; expected one of {', '.join(PROTOTYPES)}",
                              f.key_line("emotions", line))
            out.append((v.lower(), PROTOTYPES[v.lower()], "emotions"))
    if not out:
        raise f.error("[factors]: expected aus, facs and/or emotions (the expressions to render)", line)
    return out


def _views(f, table, line) -> list[View]:
    out = []
    for v in f.items(table, "views", line, (int, float, str)) if "views" in table else ["front"]:
        if isinstance(v, str):
            if v not in VIEWS:
                raise f.error(f"views: expected {', '.join(VIEWS)} or a yaw in degrees, got {shown(v)}",
                              f.key_line("views", line))
            out.append(View(v, VIEWS[v]))
        elif -90 <= v <= 90:
            out.append(View(f"yaw{v:g}", float(v)))
        else:
            raise f.error(f"views: a yaw must be in [-90, 90] degrees, got {shown(v)}", f.key_line("views", line))
    return out


def _identities(f, data, table, line) -> list[Identity]:
    tables = data.get("identity", {})
    if not isinstance(tables, dict):
        raise f.error("identity: expected [identity.NAME] tables of conformation factors")
    known = {"default": Identity("default")}
    for name, t in tables.items():
        tline = f.table_line(f"identity.{name}")
        if not isinstance(t, dict):
            raise f.error(f"identity.{name}: expected a table of conformation factors", tline)
        f.check_keys(t, RANGES, f"[identity.{name}]", tline)
        values = {k: f.number(t, k, tline, *RANGES[k]) for k in t}
        known[name] = Identity(_label(name), Conformation(**values))
    names = f.items(table, "identities", line) if "identities" in table else ["default"]
    for n in names:
        if n not in known:
            raise f.error(f"identities: no [identity.{n}] table; defined: {', '.join(known)}",
                          f.key_line("identities", line))
    return [known[n] for n in names]


def _clip(f, data) -> Clip:
    t = data.get("clip", {})
    line = f.table_line("clip")
    if not isinstance(t, dict):
        raise f.error("clip: expected a [clip] table", line)
    f.check_keys(t, _CLIP, "[clip]", line)
    phases = Phases(*(f.number(t, k, line, 0, 60, open_lo=(k != "apex"), default=getattr(POSED, k))
                      for k in ("onset", "apex", "offset")))
    return Clip(f.number(t, "fps", line, 0, 1000, open_lo=True, default=24.0), phases,
                f.number(t, "lead", line, 0, 60, default=0.25), f.number(t, "tail", line, 0, 60, default=0.25))


def read_design(path: str | Path) -> Design:
    """Read a design and cross its factors into cells (not yet checked against a rig).

    Raises
    ------
    InputError
        ``FILE:LINE: ...``: unknown keys, a value out of range, an unknown emotion, view,
        intensity or identity, a malformed FACS expression.
    """
    f = TomlFile(path, "stimulus design")
    data = f.data
    f.check_keys(data, _TOP, "design", None)
    base = f.path.resolve().parent
    res = data.get("res", 256)
    res = [res, res] if isinstance(res, int) and not isinstance(res, bool) else res
    if not (isinstance(res, list) and len(res) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                             and 1 <= v <= 16384 for v in res)):
        line = f.key_line("res")
        raise f.error(f"res: expected WIDTH or [WIDTH, HEIGHT] in pixels, got {f.given('res', line, data.get('res'))}",
                      line)
    spp = f.integer(data, "spp", None, 1, MAX_SPP, default=64)
    seed = f.integer(data, "seed", None, 0, 2**32 - 1, default=0)
    density = f.integer(data, "density", None, 100, MAX_DENSITY, default=0) or None
    rig = None
    if "rig" in data:
        rig = (base / f.string(data, "rig", None)).resolve()
        if not rig.is_file():
            raise f.error(f"rig: name file {data['rig']!r} not found", f.key_line("rig"))
    table = data.get("factors")
    line = f.table_line("factors")
    if not isinstance(table, dict):
        raise f.error("missing [factors] table (aus, facs or emotions, and the levels to cross)")
    f.check_keys(table, _FACTORS, "[factors]", line)
    expressions = _expressions(f, table, line)
    letters = [v.upper() for v in f.items(table, "intensities", line)] if "intensities" in table else ["E"]
    bad = [v for v in letters if v not in INTENSITY]
    if bad:
        raise f.error(f"intensities: expected letters A-E, got {shown(bad[0])}", f.key_line("intensities", line))
    sides = f.items(table, "sides", line) if "sides" in table else ["both"]
    bad = [v for v in sides if v not in ("L", "R", "both")]
    if bad:
        raise f.error(f"sides: expected L, R or both, got {shown(bad[0])}", f.key_line("sides", line))
    views = _views(f, table, line)
    scenes = f.items(table, "scenes", line) if "scenes" in table else ["facs"]
    scenes = [str((base / s).resolve()) if s.endswith(".toml") else s for s in scenes]
    identities = _identities(f, data, table, line)
    kinds = f.items(table, "kinds", line) if "kinds" in table else ["still"]
    bad = [v for v in kinds if v not in ("still", "clip")]
    if bad:
        raise f.error(f"kinds: expected still or clip, got {shown(bad[0])}", f.key_line("kinds", line))
    count = math.prod(map(len, (expressions, letters, sides, views, scenes, identities, kinds)))
    if count > MAX_CELLS:
        raise f.error(f"the factors cross into {count} cells; a design has at most {MAX_CELLS}", line)
    cells, seen = [], set()
    for (label, expr, _), letter, side, view, scene, ident, kind in itertools.product(
            expressions, letters, sides, views, scenes, identities, kinds):
        facs = _apply(expr, letter, side)
        neutral = facs == "neutral"
        key = (facs, view, scene, ident, kind)
        if key in seen:
            continue
        seen.add(key)
        side = _side_of(facs)
        parts = [label] if neutral else [label, letter, side]
        parts += [view.label, Path(scene).stem, ident.name] + (["clip"] if kind == "clip" else [])
        cells.append(Cell("_".join(_label(p) for p in parts), label, facs, "" if neutral else letter,
                          "" if neutral else side, view, scene, ident, kind))
    lines = {k: f.key_line(k, line) for k in ("aus", "facs", "emotions")}
    return Design(f.path, tuple(cells), tuple(res), spp, seed, rig, density, _clip(f, data), lines)


def check_design(design: Design, rig) -> dict:
    """``{cell name: pose}`` for every cell; InputError (with the factor's line) for an
    expression this rig cannot make: an AU it lacks, a side an AU cannot move alone."""
    from ..muscles.facs import parse_facs

    poses = {}
    for cell in design.cells:
        try:
            poses[cell.name] = parse_facs(cell.facs, rig)
        except InputError as exc:
            line = next((v for k, v in (design.lines or {}).items() if v is not None and k in _origin(cell)), None)
            raise InputError(f"{cell.expression} ({cell.facs}): {exc.message}", design.path, line) from None
    return poses


def _origin(cell: Cell) -> tuple:
    """The factor keys a cell's expression may have come from (for the error's line)."""
    if cell.expression in PROTOTYPES:
        return ("emotions",)
    if cell.expression.startswith("au") and cell.expression[2:].isdigit():
        return ("aus",)
    return ("facs",)
