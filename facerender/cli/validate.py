"""``facerender validate FILE...``: read a thesis file and report the first error in it."""

from __future__ import annotations

import importlib
from pathlib import Path

from ..errors import InputError

HELP = "check .spl, .au, .mus, .file and .scr files; print FILE:LINE: what was expected"

# suffix -> "module:function"; each reader raises InputError on bad input.
READERS = {
    ".spl": "facerender.files.spl:read_spl",
    ".au": "facerender.files.au:read_au",
    ".mus": "facerender.files.mus:read_mus",
    ".file": "facerender.muscles:load_rig",  # the whole rig: its mask, AUs and muscles
    ".scr": "facerender.files.scr:read_script",
}


def add_arguments(p):
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")


def read_any(path: Path):
    """Read ``path`` with the reader its suffix names; InputError if it is unknown or bad."""
    target = READERS.get(path.suffix.lower())
    if target is None:
        raise InputError(f"unknown file type {path.suffix!r}; expected one of {', '.join(READERS)}", path)
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)(path)


def run(args) -> int:
    for path in args.files:
        read_any(path)
        print(f"{path}: ok")
    return 0
