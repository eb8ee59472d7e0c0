"""``facerender info``: versions, Mitsuba variants, the chosen variant and libLLVM, data paths."""

from __future__ import annotations

import sys

HELP = "show versions, Mitsuba variants, the chosen variant and libLLVM, and the data paths"


def add_arguments(p):
    p.add_argument("--variant", metavar="NAME", help="show what this variant choice would give")


def run(args) -> int:
    from .. import __version__, paths
    from ..render.scene import scene_names
    from ..render.setup import libllvm
    from ..render.variant import choose_variant

    llvm = libllvm()  # before drjit is imported
    import drjit as dr
    import mitsuba as mi

    _, why = choose_variant(args.variant, llvm)
    rows = [
        ("facerender", __version__),
        ("python", sys.version.split()[0]),
        ("mitsuba", mi.__version__),
        ("drjit", dr.__version__),
        ("variants", ", ".join(mi.variants())),
        ("chosen", why),
        ("libLLVM", llvm or "none >= 16 found (LLVM variants unusable)"),
        ("data", str(paths.data_dir())),
        ("rig", str(paths.default_rig())),
        ("mask", str(paths.default_mask())),
        ("scenes", f"{paths.scenes_dir()}  ({', '.join(scene_names())})"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    return 0
