"""``facerender regress [--manifest FILE] [--update]``: regression images against goldens."""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from ..errors import InputError

HELP = "render the manifest's cases and compare them with their golden EXRs (FLIP, CIEDE2000); exit 1 on a difference"

DEFAULT_MANIFEST = Path("tests") / "regress.toml"


def add_arguments(p):
    p.add_argument("--manifest", type=Path, default=DEFAULT_MANIFEST, metavar="FILE",
                   help=f"the TOML manifest of cases (default {DEFAULT_MANIFEST})")
    p.add_argument("--update", action="store_true", help="rewrite the goldens from the renders (and say which)")
    p.add_argument("--goldens", type=Path, metavar="DIR",
                   help="the goldens folder (default: the manifest's, else goldens/ beside it); kept per variant")
    p.add_argument("--out", type=Path, default=Path("out") / "regress", metavar="DIR",
                   help="where a failing case leaves its render, golden and heat maps (default out/regress)")
    p.add_argument("--case", action="append", metavar="NAME", help="run only this case (repeatable)")
    p.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    from .cluster_options import add_cluster_arguments

    add_cluster_arguments(p)


def run(args) -> int:
    from ..lookdev.manifest import Manifest, read_manifest
    from ..lookdev.regress import run_manifest
    from ..lookdev.batch import render_cases
    from ..lookdev.stills import read_rgba
    from .cluster_options import cluster_from_args

    path = args.manifest
    if path == DEFAULT_MANIFEST and not path.exists():
        # Run from elsewhere than the checkout's root: the checkout's own suite.
        from ..paths import data_dir

        candidate = data_dir().parent / DEFAULT_MANIFEST
        path = candidate if candidate.exists() else path
    manifest = read_manifest(path, goldens=args.goldens)
    if args.case:
        unknown = [n for n in args.case if n not in {c.name for c in manifest.cases}]
        if unknown:
            raise InputError(f"--case {unknown[0]!r}: no such case; the manifest has "
                             f"{', '.join(c.name for c in manifest.cases)}", manifest.path)
        manifest = Manifest(manifest.path, manifest.goldens, tuple(c for c in manifest.cases if c.name in args.case))

    scheduler, workers = cluster_from_args(args)
    from ..render import setup

    variant = setup(args.variant)
    n = len(manifest.cases)
    done = []

    def report(outcome):
        done.append(outcome)
        print(f"[{len(done)}/{n}] {outcome.line()}", flush=True)

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="facerender-regress-") as work:
        # Every case through the job layer (here, or on the cluster), then judged in order.
        renders = render_cases(manifest, variant, Path(work), scheduler=scheduler, workers=workers)
        outcomes = run_manifest(manifest, variant, render=lambda case, exr: read_rgba(renders[case.name]),
                                read=read_rgba, work_dir=Path(work), update=args.update, out_dir=args.out,
                                report=report)
    seconds = time.perf_counter() - t0
    if args.update:
        print(f"updated {len(outcomes)} golden(s) for {variant} in {manifest.goldens / variant} ({seconds:.1f} s)")
        return 0
    failed = [o for o in outcomes if not o.ok]
    if failed:
        print(f"{len(failed)} of {n} case(s) failed ({variant}, {seconds:.1f} s): "
              f"{', '.join(o.case.name for o in failed)}; renders, goldens and heat maps in {args.out}",
              file=sys.stderr)
        return 1
    print(f"all {n} case(s) match their goldens ({variant}, {seconds:.1f} s)")
    return 0
