"""``facerender pose EXPR --out FILE``: one face, as a mesh or as a rendered still."""

from __future__ import annotations

from pathlib import Path

import sys

from ..errors import InputError
from ..muscles.emotions import PROTOTYPES, left_out
from .options import add_combine_argument

HELP = ("one pose in FACS notation ('neutral', '1+2', 'L12', '4B', 'happiness') as .obj/.ply mesh or .exr/.png "
        "still")

_STILLS = (".exr", ".png")


def add_arguments(p):
    p.add_argument("expr", metavar="EXPR", help="FACS notation: neutral, 1+2+4, L12, R12C, 1B+4E, or an emotion "
                                                "(happiness, sadness, surprise, fear, anger, disgust, contempt)")
    p.add_argument("--out", type=Path, required=True, help="FILE.obj, FILE.ply (mesh) or FILE.exr, FILE.png (still)")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    p.add_argument("--density", type=int, default=None, metavar="N", help="mesh vertices, about (default 45000)")
    p.add_argument("--control-points", type=Path, metavar="FILE.json", help="also write the control grid as JSON")
    add_combine_argument(p)
    g = p.add_argument_group("still options (.exr, .png)")
    g.add_argument("--scene", default="studio", metavar="NAME|PATH", help="studio (default), facs, or a .toml scene")
    g.add_argument("--res", default="512x512", metavar="WxH")
    g.add_argument("--spp", type=int, default=64)
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    g.add_argument("--aov", metavar="LIST", help="extra EXR layers: depth,normal,albedo,position,cryptomatte")
    from .options import add_film_arguments

    add_film_arguments(g, shutter=False)


def run(args) -> int:
    from ..atomic import output_file
    from ..meshio import MESH_FORMATS, write_control_points, write_shape
    from ..skin.tessellate import check_density
    from .options import load_face, parse_res

    suffix = args.out.suffix.lower()
    if suffix not in MESH_FORMATS + _STILLS:
        raise InputError(f"--out must end in .obj, .ply, .exr or .png, got {args.out.name!r}")
    density = None if args.density is None else check_density(args.density, "--density")
    output_file(args.out)
    if args.control_points:
        output_file(args.control_points, "--control-points")
    if suffix in _STILLS:
        from ..render.scene import load_scene
        from ..render.settings import RenderSettings

        load_scene(args.scene)  # a bad scene file stops here, before any work
        from .options import film_settings, parse_aovs

        w, h = parse_res(args.res)
        base = dict(width=w, height=h, spp=args.spp, seed=args.seed, scene=args.scene,
                    aovs=parse_aovs(args.aov) or (), variant=args.variant, density=density)
        settings = RenderSettings(**film_settings(args, base))
    face = load_face(args.rig, density, args.combine)
    pose = face.pose(args.expr)
    for emotion, term in left_out(args.expr, face.rig):
        print(f"facerender pose: {emotion} is {PROTOTYPES[emotion]}; this rig has no AU{term.number}, so "
              f"{term.text} is left out (it comes with the lids and lips)", file=sys.stderr)
    if args.control_points:
        write_control_points(args.control_points, face.rig.control_points(pose))
    if suffix in MESH_FORMATS:
        shape = face.shape(pose)
        write_shape(args.out, shape)
        skin = shape["skin"]
        parts = f", {len(face.parts)} parts" if suffix == ".obj" else " (the skin)"
        print(f"wrote {args.out} ({len(skin.positions)} skin vertices, {len(skin.faces)} triangles{parts})")
        return 0
    from ..render import setup
    from ..render.still import render_still

    setup(args.variant)
    from ..color import DEFAULT_VIEW

    render_still(face, pose, args.out, settings, view=args.view or DEFAULT_VIEW)
    print(f"wrote {args.out}")
    return 0
