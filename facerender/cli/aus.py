"""``facerender aus``: the table of every Action Unit in the rig."""

from __future__ import annotations

from pathlib import Path

HELP = "the rig's Action Units: number, FACS name, muscles, sides, zipmax, affectors, appendix or ours"


def add_arguments(p):
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    p.add_argument("--markdown", action="store_true", help="a Markdown table (as docs/aus.md shows it)")


def run(args) -> int:
    from ..errors import InputError
    from ..files.rig import load_rig
    from ..muscles.catalog import au_table, format_table

    if args.rig is not None and not args.rig.is_file():
        raise InputError("rig name file not found", args.rig)
    rig = load_rig(args.rig)
    print(format_table(au_table(rig), markdown=args.markdown), end="")
    return 0
