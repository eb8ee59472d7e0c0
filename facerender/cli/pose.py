"""``facerender pose EXPR --out FILE``: one face, as a mesh or as a rendered still."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError

HELP = "one pose in FACS notation ('neutral', '1+2', 'L12', '4B') as .obj/.ply mesh or .exr/.png still"

_STILLS = (".exr", ".png")


def add_arguments(p):
    p.add_argument("expr", metavar="EXPR", help="FACS notation: neutral, 1+2+4, L12, R12C, 1B+4E")
    p.add_argument("--out", type=Path, required=True, help="FILE.obj, FILE.ply (mesh) or FILE.exr, FILE.png (still)")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    p.add_argument("--density", type=int, default=None, metavar="N", help="mesh vertices, about (default 45000)")
    p.add_argument("--control-points", type=Path, metavar="FILE.json", help="also write the control grid as JSON")
    g = p.add_argument_group("still options (.exr, .png)")
    g.add_argument("--scene", default="studio", metavar="NAME|PATH", help="studio (default), facs, or a .toml scene")
    g.add_argument("--res", default="512x512", metavar="WxH")
    g.add_argument("--spp", type=int, default=64)
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    g.add_argument("--aov", metavar="LIST", help="extra EXR layers: depth,normal,albedo")


def run(args) -> int:
    from ..meshio import MESH_FORMATS, write_control_points, write_mesh
    from ..muscles import load_rig
    from ..muscles.facs import parse_facs

    suffix = args.out.suffix.lower()
    if suffix not in MESH_FORMATS + _STILLS:
        raise InputError(f"--out must end in .obj, .ply, .exr or .png, got {args.out.name!r}")
    if args.density is not None and args.density < 64:
        raise InputError(f"--density must be at least 64, got {args.density}")
    rig = load_rig(args.rig)
    pose = parse_facs(args.expr, rig)
    control_points = rig.control_points(pose)
    if args.control_points:
        write_control_points(args.control_points, control_points)
    if suffix in MESH_FORMATS:
        from ..skin.tessellate import tessellate

        skin = tessellate(rig.mask, args.density)
        positions, normals = skin.evaluate(control_points)
        write_mesh(args.out, positions, normals, skin.uv, skin.faces)
        print(f"wrote {args.out} ({skin.n_vertices} vertices, {len(skin.faces)} triangles)")
        return 0
    from ..render.pipeline import render_still
    from ..render.variant import select_variant

    # render_still checks --res, --spp, --seed and the AOV names (RenderSettings).
    aovs = tuple(a for a in (args.aov or "").split(",") if a)
    select_variant(args.variant)
    render_still(rig, pose, args.out, scene=args.scene, res=args.res, spp=args.spp, seed=args.seed, aovs=aovs,
                 quiet=False)
    print(f"wrote {args.out}")
    return 0
