"""``facerender stimuli DESIGN.toml --out DIR``: a stimulus set, every cell of a design."""

from __future__ import annotations

import sys
from pathlib import Path

HELP = "render a stimulus design (AUs x intensities x sides x views x scenes x facial types) with stimuli.csv"


def add_arguments(p):
    p.add_argument("design", type=Path, metavar="DESIGN", help="the design's .toml (docs/stimuli.md)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    from .cluster_options import add_cluster_arguments

    add_cluster_arguments(p)


def run(args) -> int:
    from ..stimuli.run import render_design
    from .cluster_options import cluster_from_args

    from ..atomic import output_folder

    output_folder(args.out)
    scheduler, workers = cluster_from_args(args)
    result = render_design(args.design, args.out, scheduler=scheduler, workers=workers, variant=args.variant,
                           progress=not args.quiet)
    print(f"facerender stimuli: {len(result.cells)} stimuli in {args.out}: {len(result.rendered)} rendered "
          f"({result.images} images), {len(result.skipped)} already complete; see {args.out / 'stimuli.csv'}",
          file=sys.stderr)
    return 0
