"""``facerender timeline TIMELINE.toml --out FILE.scr``: FACS events in seconds to a thesis script."""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError

HELP = "compile a FACS timeline (TOML: AU events with onset, apex, offset in seconds) to a .scr script"


def add_arguments(p):
    p.add_argument("timeline", type=Path, metavar="TIMELINE", help="the .toml timeline (docs/timing.md)")
    p.add_argument("--out", type=Path, required=True, metavar="FILE.scr", help="the script to write")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")


def run(args) -> int:
    from ..files.rig import load_rig
    from ..files.tokens import existing_file
    from ..files.scr import write_script
    from ..files.timeline import read_timeline
    from ..timing import compile_timeline

    if args.out.suffix.lower() != ".scr":
        raise InputError(f"--out: expected a .scr file name, got {args.out.name!r}")
    from ..atomic import output_file

    output_file(args.out)
    if args.rig is not None:
        existing_file(args.rig, "rig name file")
    script = compile_timeline(read_timeline(args.timeline), load_rig(args.rig))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_script(args.out, script)
    print(f"facerender timeline: {script.num_frames} frames in {len(script.scenes)} scenes written to {args.out}",
          file=sys.stderr)
    return 0
