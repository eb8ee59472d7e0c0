"""``facerender validate FILE...``: read any input file with the loader's own checks.

Each file goes through exactly the reader every command uses, so "ok" means every
command accepts it: a .spl is read with its trimming curves checked (the skin's
:func:`~facerender.skin.trim.check_trims`), a .file loads the whole rig, a .mus or
.hinge is read again as part of each .au beside it that names it (and an AU in the rig
that lists it: ``--rig``, default the bundled one), and a .scr, a
timeline or an AU track is checked against the rig it would play on (``--rig``, default
the bundled one). A .toml is a scene (it has ``[camera]``), a FACS timeline (``fps``,
``[[event]]``), a stimulus design (``[factors]``, checked against its rig) or a
regression manifest (``[[case]]``).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError, shorten

HELP = ("check .spl, .au, .mus, .hinge, .file, .scr, .toml (scene, timeline, design) and .csv (AU track) files "
        "with the loaders' own checks; print FILE:LINE: what was expected")

SUFFIXES = (".spl", ".au", ".mus", ".hinge", ".file", ".scr", ".toml", ".csv")


def add_arguments(p):
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE",
                   help="the rig a .scr, timeline or AU track is checked against (default: the bundled rig)")
    p.add_argument("--source-fps", type=float, default=None, metavar="F",
                   help="a py-feat AU track's video frame rate (as render and import-au take it)")


def _read_toml(path: Path, rig_path: Path | None):
    from ..files.tomlfile import TomlFile

    data = TomlFile(path, "TOML file").data
    if "camera" in data:
        from ..render.scene import load_scene

        return load_scene(path)
    if "factors" in data:
        from ..files.rig import load_rig
        from ..stimuli.design import check_design, read_design

        design = read_design(path)
        check_design(design, load_rig(design.rig or rig_path))
        return design
    if "case" in data:
        from ..lookdev.manifest import read_manifest

        return read_manifest(path)
    if "fps" in data or "event" in data:
        from ..files.rig import load_rig
        from ..files.timeline import read_timeline
        from ..timing import compile_timeline

        return compile_timeline(read_timeline(path), load_rig(rig_path))
    raise InputError("expected a scene ([camera]), a FACS timeline (fps, [[event]]), a stimulus design "
                     "([factors]) or a regression manifest ([[case]])", path, 1)


def read_any(path: Path, rig_path: Path | None = None, source_fps: float | None = None):
    """Read ``path`` with the reader its suffix names; InputError if it is unknown or bad."""
    suffix = path.suffix.lower()
    if suffix == ".toml":
        return _read_toml(path, rig_path)
    if suffix == ".csv":
        from ..exchange.au_tracks import DEFAULT_FPS, DEFAULT_MIN_CONFIDENCE, script_from_csv
        from ..files.rig import load_rig

        return script_from_csv(path, load_rig(rig_path), DEFAULT_FPS, DEFAULT_MIN_CONFIDENCE, source_fps)[0]
    if suffix == ".spl":
        from ..files.spl import read_spl

        mask = read_spl(path)
        _in_its_rig(path, rig_path)
        return mask
    if suffix == ".au":
        from ..files.au import read_au

        au = read_au(path)
        _in_its_rig(path, rig_path)
        return au
    if suffix in (".mus", ".hinge"):
        from ..files.au import read_au
        from ..files.hinge import read_hinge
        from ..files.mus import read_mus

        affector = (read_mus if suffix == ".mus" else read_hinge)(path)
        aus = _aus_naming(path)
        for au in aus:  # what the file may hold depends on its AU (zipmax, reach)
            read_au(au)
        for au in aus[:1]:
            _in_its_rig(au, rig_path)
        return affector
    if suffix == ".file":
        from ..files.rig import load_rig

        return load_rig(path)
    if suffix == ".scr":
        from ..files.rig import load_rig
        from ..files.scr import read_script

        return read_script(path, load_rig(rig_path))
    raise InputError(f"unknown file type {shorten(path.suffix)}; expected one of {', '.join(SUFFIXES)}", path)


def _aus_naming(path: Path) -> list[Path]:
    """The .au files beside ``path`` that name it (a muscle or hinge file is read as part
    of its AU: a hinge's turn is bounded by the AU's zipmax, a muscle's mobility by what
    its zipper may move)."""
    from ..limits import MAX_INPUT_BYTES

    found = []
    for au in sorted(path.parent.glob("*.au")):
        try:
            if not au.is_file() or au.stat().st_size > MAX_INPUT_BYTES:
                continue
            words = au.read_text(encoding="utf-8", errors="replace").split()
        except OSError:
            continue
        if any(Path(w).name == path.name for w in words):
            found.append(au)
    return found


def _in_its_rig(au: Path, rig_path: Path | None) -> None:
    """Load the rig (``--rig``, default the bundled one) when it lists ``au`` (an AU file,
    or the mask): what only the whole rig shows (the hinges of two AUs on one joint must
    share its axis; the AUs' points in the mask's grid) is checked too. A rig that does not list it, or whose name file is unreadable (that is
    the name file's error, which ``validate`` of it reports), is left alone."""
    from ..files.names import read_names
    from ..files.rig import load_rig
    from ..paths import default_rig

    rig = Path(rig_path) if rig_path is not None else default_rig()
    try:
        names = read_names(rig)
        listed = {p.resolve() for p in (*names.au_paths(), names.patch_path())}
    except (InputError, OSError):
        return
    if au.resolve() in listed:
        load_rig(rig)


def run(args) -> int:
    for path in args.files:
        read_any(path, args.rig, args.source_fps)
        print(f"{path}: ok")
    return 0
