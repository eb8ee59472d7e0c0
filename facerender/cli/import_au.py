"""``facerender import-au FILE.csv --out S.scr``: an OpenFace / py-feat AU track as a script.

Each AU the rig has drives its zippers (intensity 0-5 through the FACS A-E levels);
rows without a tracked face or below --min-confidence are skipped and counted; the rest
are resampled to --fps. ``render`` and ``export`` take the CSV directly too.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError
from ..files.tokens import existing_file
from ..limits import MAX_CSV_BYTES

HELP = "an OpenFace 2.x or py-feat AU CSV as a .scr script (resampled, low-confidence frames dropped)"


def add_track_arguments(p):
    """The options that read a CSV track (import-au, and render / export given a .csv)."""
    from ..exchange.au_tracks import DEFAULT_FPS, DEFAULT_MIN_CONFIDENCE

    g = p.add_argument_group("AU tracks (.csv from OpenFace 2.x or py-feat)")
    g.add_argument("--fps", type=float, default=DEFAULT_FPS, help=f"frames a second (default {DEFAULT_FPS:g})")
    g.add_argument("--min-confidence", type=float, default=DEFAULT_MIN_CONFIDENCE, metavar="C",
                   help=f"skip rows tracked with less confidence (default {DEFAULT_MIN_CONFIDENCE:g})")
    g.add_argument("--source-fps", type=float, default=None, metavar="F",
                   help="the analysed video's frame rate (py-feat files have no time stamps)")


def script_from_args(path: Path, rig, args, quiet: bool = False):
    """The Script of a .scr file, of a FACS timeline (.toml, compiled:
    :func:`facerender.timing.compile_timeline`), or of an AU track (.csv) with its report
    printed."""
    from ..files.scr import read_script

    existing_file(path, "script", MAX_CSV_BYTES)
    if path.suffix.lower() == ".toml":
        from ..files.timeline import read_timeline
        from ..timing import compile_timeline

        return compile_timeline(read_timeline(path), rig)
    if path.suffix.lower() != ".csv":
        return read_script(path, rig)
    from ..exchange.au_tracks import script_from_csv

    script, report = script_from_csv(path, rig, args.fps, args.min_confidence, args.source_fps)
    if not quiet:
        for line in report.lines():
            print(f"{path}: {line}", file=sys.stderr)
    return script


def add_arguments(p):
    p.add_argument("csv", type=Path, metavar="FILE.csv", help="OpenFace 2.x or py-feat per-frame output")
    p.add_argument("--out", type=Path, required=True, metavar="S.scr", help="the script to write")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    add_track_arguments(p)


def run(args) -> int:
    from ..files.rig import load_rig
    from ..files.scr import write_script

    if args.csv.suffix.lower() != ".csv":
        raise InputError(f"expected a .csv file, got {args.csv.name!r}")
    if args.out.suffix.lower() != ".scr":
        raise InputError(f"--out must end in .scr, got {args.out.name!r}")
    from ..atomic import output_file

    output_file(args.out)
    if args.rig is not None:
        existing_file(args.rig, "rig name file")
    script = script_from_args(args.csv, load_rig(args.rig), args)
    write_script(args.out, script)
    print(f"wrote {args.out} ({script.num_frames} frames with frame 0)")
    return 0
