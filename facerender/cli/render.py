"""``facerender render SCRIPT --out DIR``: a script's frames as EXRs (or meshes) and previews."""

from __future__ import annotations

import sys
from pathlib import Path

HELP = "render a .scr script (or a .toml FACS timeline) to EXR frames (or OBJ/PLY meshes) with previews"


def add_arguments(p):
    from .import_au import add_track_arguments
    from .options import add_film_arguments

    p.add_argument("script", type=Path, metavar="SCRIPT",
                   help="the .scr script, a .toml FACS timeline (docs/timing.md), or an OpenFace 2.x / py-feat "
                        "AU track (.csv)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--format", choices=("exr", "obj", "ply"), default="exr",
                   help="exr frames (default), or one obj/ply mesh a frame")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    p.add_argument("--scene", default=None, metavar="NAME|PATH", help="studio (default), facs, or a .toml scene")
    p.add_argument("--preset", choices=("preview", "final", "film", "4k"), default=None,
                   help="preview: 320x320, 16 spp, box filter; final: 1024x1024, 256 spp, Gaussian, AOVs; "
                        "film: 2048x1080 (DCI 2K, 24 fps), denoised, 180-degree shutter, f/2.8, mattes; "
                        "4k: the same at 4096x2160")
    p.add_argument("--res", metavar="WxH", help="image size, e.g. 512x512 (overrides the preset)")
    p.add_argument("--spp", type=int, help="samples per pixel (overrides the preset)")
    p.add_argument("--seed", type=int, default=None, help="sampler seed (default 0)")
    p.add_argument("--filter", choices=("box", "gaussian"), default=None,
                   help="reconstruction filter; box + a fixed seed is bit-identical run to run")
    p.add_argument("--density", type=int, default=None, metavar="N",
                   help="skin mesh vertices, about (default: the preset's, else 45000)")
    p.add_argument("--frames", metavar="A:B", help="frames A through B (inclusive); A: or :B or K")
    p.add_argument("--resume", action="store_true", help="skip frames already complete with the same settings")
    p.add_argument("--aov", metavar="LIST",
                   help="extra EXR layers: depth,normal,albedo,position (an aov pass), cryptomatte")
    p.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    p.add_argument("--no-preview", action="store_true", help="no PNGs, contact sheet or MP4")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_film_arguments(p)
    from .options import add_combine_argument

    add_combine_argument(p)
    add_track_arguments(p)
    from .cluster_options import add_cluster_arguments

    add_cluster_arguments(p)


def settings_from_args(args):
    """RenderSettings from the preset, the scene file's [render] table and the options."""
    from ..render.scene import load_scene
    from ..render.settings import PRESETS, RenderSettings
    from .options import film_settings, parse_aovs, parse_res

    scene = args.scene or "studio"
    spec = load_scene(scene)
    base = {k: v for k, v in spec.render.items() if k in ("width", "height", "spp", "max_depth")}
    if "filter" in spec.render:
        base["rfilter"] = spec.render["filter"]
    if args.preset:
        base.update(PRESETS[args.preset])
    if args.res:
        base["width"], base["height"] = parse_res(args.res)
    if args.spp is not None:
        base["spp"] = args.spp
    if args.seed is not None:
        base["seed"] = args.seed
    if args.filter:
        base["rfilter"] = args.filter
    if args.aov is not None:
        base["aovs"] = parse_aovs(args.aov)
    base = film_settings(args, base)
    if args.variant:
        base["variant"] = args.variant
    if getattr(args, "density", None) is not None:
        from ..skin.tessellate import check_density

        base["density"] = check_density(args.density, "--density")
    return RenderSettings(scene=scene, **base)


def run(args) -> int:
    from ..atomic import output_folder
    from ..errors import InputError
    from ..files.tokens import existing_file
    from ..limits import MAX_CSV_BYTES
    from ..jobs.render import render_frames
    from ..motion import Timeline
    from .cluster_options import cluster_from_args
    from .import_au import script_from_args
    from .options import load_face, parse_frames

    existing_file(args.script, "script", MAX_CSV_BYTES)
    settings = settings_from_args(args)
    if args.view is not None:
        from ..color import VIEWS

        if args.view not in VIEWS:
            raise InputError(f"--view must be one of {', '.join(VIEWS)}, got {args.view!r}")
    output_folder(args.out)  # a file, a read-only folder: said now, before any work
    scheduler, workers = cluster_from_args(args)
    if args.frames is not None:
        parse_frames(args.frames, 1 << 62)  # syntax and order now; the range once the script is read
    if args.format == "exr":
        from ..render import setup

        setup(settings.variant)  # an unusable --variant fails before the rig is read
    face = load_face(args.rig, settings.density, args.combine)
    timeline = Timeline(script_from_args(args.script, face.rig, args), face.rig)
    frames = parse_frames(args.frames, len(timeline))
    result = render_frames(face, timeline, args.out, settings=settings, frames=frames, fmt=args.format,
                           resume=args.resume, previews=not args.no_preview, progress=not args.quiet,
                           script=str(args.script), view=args.view,
                           script_text=args.script.read_text(encoding="utf-8", errors="replace"),
                           scheduler=scheduler, workers=workers)
    what = "meshes" if args.format != "exr" else "frames"
    skipped = f", {len(result.skipped)} already complete" if result.skipped else ""
    remade = len(result.remade_previews)
    if remade:
        skipped += f" ({remade} preview{'s' if remade > 1 else ''} made again from {'their EXRs' if remade > 1 else 'its EXR'})"
    print(f"facerender render: {len(result.rendered)} {what} written to {args.out}{skipped}", file=sys.stderr)
    return 0
