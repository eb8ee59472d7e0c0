"""``facerender mask``: make a facial type from a mask by its conformation parameters."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

from ..errors import InputError
from ..files.spl import read_spl, write_spl
from ..paths import default_mask
from ..skin.conform import RANGES, Conformation, conform

HELP = "re-proportion a mask (eye separation, nose length, ...) and write it as .spl"


def add_arguments(p):
    p.add_argument("--from", dest="source", type=Path, default=None, help="mask to start from (default: the bundled mask)")
    p.add_argument("--out", type=Path, required=True, help="the .spl file to write")
    p.add_argument("--name", default=None, help="name of the new mask")
    for f in fields(Conformation):
        lo, hi = RANGES[f.name]
        p.add_argument(_option(f.name), type=float, default=1.0, metavar="F", help=f"factor in [{lo}, {hi}] (1 = unchanged)")


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def run(args) -> int:
    from dataclasses import replace

    if args.out.suffix.lower() != ".spl":
        raise InputError(f"--out must name a .spl file, got {args.out}")
    from ..atomic import output_file

    output_file(args.out)
    for f in fields(Conformation):
        lo, hi = RANGES[f.name]
        value = getattr(args, f.name)
        if not lo <= value <= hi:  # NaN fails too
            raise InputError(f"{_option(f.name)} must be in [{lo}, {hi}], got {value}")
    k = Conformation(**{f.name: getattr(args, f.name) for f in fields(Conformation)})
    patch = conform(read_spl(args.source or default_mask()), k)
    if args.name:
        patch = replace(patch, name=args.name)
    write_spl(patch, args.out)
    print(f"wrote {args.out}")
    return 0
