"""The regression manifest: a TOML file of cases, with golden EXRs kept per variant beside it.

A manifest (``tests/regress.toml``)::

    [defaults]            # every key may also be given per case
    scene = "facs"        # a scene name (scenes/NAME.toml) or a path to a scene file
    res = [64, 64]        # width, height in pixels (or one number: square)
    spp = 8
    seed = 0
    flip_max = 0.01       # largest mean FLIP error that passes
    delta_e_max = 0.25    # largest mean CIEDE2000 difference that passes

    [[case]]
    name = "au12"         # the golden is goldens/<variant>/au12.exr
    expr = "12"           # FACS notation (facerender.muscles.facs) ...

    [[case]]
    name = "demo-f10"
    script = "data/scripts/demo.scr"   # ... or one frame of a script
    frame = 10

Relative paths (``script``, ``scene`` files, ``rig``, ``goldens``) are read against the
manifest's folder first, then against the checkout (or install) root, so ``data/...``
means the bundled data.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..errors import InputError, shorten
from ..files.tomlfile import shown
from ..paths import data_dir, scenes_dir

__all__ = ["Case", "Manifest", "read_manifest", "golden_path", "resolve_path", "with_changes", "DEFAULTS"]

DEFAULTS = {
    "scene": "facs",
    "res": [64, 64],
    "spp": 8,
    "seed": 0,
    "flip_max": 0.01,
    "delta_e_max": 0.25,
}
_CASE_KEYS = {"name", "expr", "script", "frame", "rig", *DEFAULTS}
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


@dataclass(frozen=True)
class Case:
    """One regression image: what to pose, how to render it, and how close it must stay.

    Exactly one of ``expr`` (FACS notation) and ``script`` (+ ``frame``) is set.
    ``res`` is (width, height) in pixels; thresholds are means over the image.
    """

    name: str
    expr: str | None = None
    script: Path | None = None
    frame: int | None = None
    scene: str = "facs"
    res: tuple[int, int] = (64, 64)
    spp: int = 8
    seed: int = 0
    rig: Path | None = None
    flip_max: float = 0.01
    delta_e_max: float = 0.25
    line: int | None = field(default=None, compare=False)

    @property
    def what(self) -> str:
        """A short description: ``expr 1+2`` or ``demo.scr frame 10``."""
        return f"expr {self.expr}" if self.expr is not None else f"{self.script.name} frame {self.frame}"


@dataclass(frozen=True)
class Manifest:
    path: Path
    goldens: Path
    cases: tuple[Case, ...]

    def golden(self, case: Case, variant: str) -> Path:
        return golden_path(self.goldens, variant, case.name)


def golden_path(goldens: Path, variant: str, name: str) -> Path:
    """``goldens/<variant>/<name>.exr``."""
    return Path(goldens) / variant / f"{name}.exr"


def resolve_path(value: str | Path, base: Path) -> Path:
    """An absolute path for a manifest entry: as given, else under ``base``, else the data root."""
    p = Path(value).expanduser()
    if p.is_absolute():
        return p
    for root in (base, data_dir().parent):
        if (root / p).exists():
            return (root / p).resolve()
    return (base / p).resolve()


def _case_lines(text: str) -> list[int]:
    """1-based line numbers of each ``[[case]]`` header, in order."""
    return [i + 1 for i, line in enumerate(text.splitlines()) if re.match(r"^\s*\[\[\s*case\s*\]\]", line)]


def _check(cond, path, line, message):
    if not cond:
        raise InputError(message, path, line)


def _res(value, path, line):
    if isinstance(value, int) and not isinstance(value, bool):
        value = [value, value]
    ok = isinstance(value, list) and len(value) == 2 and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 16384 for v in value)
    _check(ok, path, line, f"res: expected a size in pixels, WIDTH or [WIDTH, HEIGHT], got {value!r}")
    return (value[0], value[1])


def _settings(table: dict, path: Path, line, base: Path) -> dict:
    out = {}
    for key in ("spp", "seed"):
        if key in table:
            v = table[key]
            lo = 1 if key == "spp" else 0
            _check(isinstance(v, int) and not isinstance(v, bool) and v >= lo, path, line, f"{key}: expected an integer >= {lo}, got {shown(v)}")
            out[key] = v
    for key in ("flip_max", "delta_e_max"):
        if key in table:
            v = table[key]
            _check(isinstance(v, (int, float)) and not isinstance(v, bool) and v >= 0, path, line, f"{key}: expected a number >= 0, got {shown(v)}")
            out[key] = float(v)
    if "res" in table:
        out["res"] = _res(table["res"], path, line)
    if "scene" in table:
        v = table["scene"]
        _check(isinstance(v, str) and v, path, line, f"scene: expected a scene name or file, got {shown(v)}")
        # A name ("facs") stays a name; anything that looks like a file is resolved here.
        # Either must be there now (the scene chooses the case's camera: facs is the front,
        # three_quarter and profile the side views), not only once the renders begin.
        if "/" in v or v.endswith(".toml"):
            scene = resolve_path(v, base)
            _check(scene.is_file(), path, line, f"scene: no scene file {shown(v)}")
            out["scene"] = str(scene)
        else:
            names = sorted(q.stem for q in scenes_dir().glob("*.toml"))
            _check(v in names, path, line, f"scene: no scene {shown(v)}; expected a bundled scene "
                                           f"({', '.join(names)}) or a .toml scene file")
            out["scene"] = v
    if "rig" in table:
        v = table["rig"]
        _check(isinstance(v, str) and v, path, line, f"rig: expected a name file (.file), got {shown(v)}")
        out["rig"] = resolve_path(v, base)
    return out


def read_manifest(path: str | Path, goldens: str | Path | None = None) -> Manifest:
    """Read and check a regression manifest.

    Parameters
    ----------
    path : str or Path
        The TOML manifest.
    goldens : str or Path, optional
        The goldens folder; default: the manifest's ``goldens`` key, else
        ``goldens/`` beside the manifest.

    Raises
    ------
    InputError
        The file is missing, is not TOML, or a case is malformed (with the case's line).
    """
    from ..files.tomlfile import TomlFile

    path = Path(path)
    if not path.exists():
        raise InputError("no such manifest; expected a TOML file of [[case]] tables (see docs/lookdev.md)", path)
    f = TomlFile(path, "manifest")
    text, data = f.text, f.data
    base = path.resolve().parent
    unknown = set(data) - {"defaults", "case", "goldens"}
    first = sorted(map(str, unknown))[0] if unknown else ""
    _check(not unknown, path, f.key_line(first) or f.table_line(first) or 1,
           f"unknown top-level key(s) {shorten(str(sorted(map(str, unknown))), 200)}; expected [defaults], goldens "
           "and [[case]] tables")
    defaults_table = data.get("defaults", {})
    dline = f.table_line("defaults") or f.key_line("defaults") or 1
    _check(isinstance(defaults_table, dict), path, dline, "defaults: expected a table")
    bad = set(defaults_table) - set(DEFAULTS) - {"rig"}
    _check(not bad, path, dline, f"[defaults]: unknown key(s) {shorten(str(sorted(map(str, bad))), 200)}; expected "
                                 f"some of {sorted(DEFAULTS) + ['rig']}")
    defaults = _settings(defaults_table, path, dline, base)

    cases_data = data.get("case", [])
    _check(isinstance(cases_data, list) and cases_data, path, 1, "no cases; expected one or more [[case]] tables")
    lines = _case_lines(text)
    cases, seen = [], {}
    for i, table in enumerate(cases_data):
        line = lines[i] if i < len(lines) else None
        bad = set(table) - _CASE_KEYS
        _check(not bad, path, line, f"case: unknown key(s) {sorted(bad)}; expected some of {sorted(_CASE_KEYS)}")
        name = table.get("name")
        _check(isinstance(name, str) and _NAME.match(name or ""), path, line,
               f"case: expected name = a file-safe name (letters, digits, _ . + -), got {name!r}")
        _check(name not in seen, path, line, f"case {name!r} is already defined on line {seen.get(name)}")
        seen[name] = line
        has_expr, has_script = "expr" in table, "script" in table
        _check(has_expr != has_script, path, line, f"case {name!r}: expected exactly one of expr = \"...\" or script = \"FILE.scr\"")
        fields = dict(defaults)
        fields.update(_settings(table, path, line, base))
        if has_expr:
            _check(isinstance(table["expr"], str) and table["expr"].strip(), path, line, f"case {name!r}: expr: expected FACS notation such as \"1+2\"")
            _check("frame" not in table, path, line, f"case {name!r}: frame goes with script, not expr")
            fields["expr"] = table["expr"].strip()
        else:
            frame = table.get("frame")
            _check(isinstance(frame, int) and not isinstance(frame, bool) and frame >= 0, path, line,
                   f"case {name!r}: expected frame = an integer >= 0 with script")
            _check(isinstance(table["script"], str), path, line, f"case {name!r}: script: expected a .scr file name")
            script = resolve_path(table["script"], base)
            _check(script.is_file(), path, line, f"case {name!r}: script {table['script']!r} not found")
            fields.update(script=script, frame=frame)
        cases.append(Case(name=name, line=line, **fields))
    if goldens is None:
        g = data.get("goldens", "goldens")
        _check(isinstance(g, str) and g, path, f.key_line("goldens") or 1, f"goldens: expected a folder name, got {g!r}")
        goldens = base / g
    return Manifest(path=path, goldens=Path(goldens), cases=tuple(cases))


def with_changes(case: Case, **changes) -> Case:
    """A copy of ``case`` with some fields replaced (for experiments and tests)."""
    return replace(case, **changes)
