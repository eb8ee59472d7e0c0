"""``facerender validate FILE...``: read a thesis file with the loader's own checks.

Each file goes through exactly the reader every command uses, so "ok" means every
command accepts it: a .spl is read with its trimming curves checked (the skin's
:func:`~facerender.skin.trim.check_trims`), a .file loads the whole rig, and a .scr is
checked against the rig it would play on (``--rig``, default the bundled one).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError

HELP = "check .spl, .au, .mus, .hinge, .file and .scr files with the loaders' own checks; print FILE:LINE: what was expected"

SUFFIXES = (".spl", ".au", ".mus", ".hinge", ".file", ".scr")


def add_arguments(p):
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE",
                   help="the rig a .scr is checked against (default: the bundled rig)")


def read_any(path: Path, rig_path: Path | None = None):
    """Read ``path`` with the reader its suffix names; InputError if it is unknown or bad."""
    suffix = path.suffix.lower()
    if suffix == ".spl":
        from ..files.spl import read_spl

        return read_spl(path)
    if suffix == ".au":
        from ..files.au import read_au

        return read_au(path)
    if suffix == ".mus":
        from ..files.mus import read_mus

        return read_mus(path)
    if suffix == ".hinge":
        from ..files.hinge import read_hinge

        return read_hinge(path)
    if suffix == ".file":
        from ..files.rig import load_rig

        return load_rig(path)
    if suffix == ".scr":
        from ..files.rig import load_rig
        from ..files.scr import read_script

        return read_script(path, load_rig(rig_path))
    raise InputError(f"unknown file type {path.suffix!r}; expected one of {', '.join(SUFFIXES)}", path)


def run(args) -> int:
    for path in args.files:
        read_any(path, args.rig)
        print(f"{path}: ok")
    return 0
