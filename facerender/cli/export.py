"""``facerender export --out FILE [--script S | --expr E]``: the face for other tools.

USD (.usda / .usdc / .usdz) or glTF (.gltf / .glb), by the suffix: every part of the
Face as its own mesh, a blendshape per zipper with A-E in-betweens, and with --script the
animation (exact points and blendshape weights in USD, morph weights in glTF).
See docs/interop.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError

HELP = "the face as USD or glTF: a blendshape per zipper (A-E in-betweens), a script's animation"

_FORMATS = {".usda": "usd", ".usdc": "usd", ".usdz": "usd", ".gltf": "gltf", ".glb": "gltf"}


def add_arguments(p):
    from .import_au import add_track_arguments

    p.add_argument("--out", type=Path, required=True, metavar="FILE",
                   help="FILE.usda, .usdc, .usdz (USD) or FILE.gltf, .glb (glTF)")
    p.add_argument("--format", choices=("usd", "gltf"), help="usd or gltf (default: from the suffix)")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--script", type=Path, metavar="S", help="a .scr script (or an OpenFace/py-feat .csv): animate")
    what.add_argument("--expr", metavar="E", help="one pose in FACS notation (1+2, L12C); default neutral")
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    p.add_argument("--density", type=int, default=None, metavar="N", help="skin vertices, about (default 45000)")
    p.add_argument("--arkit", action="store_true", help="add ARKit-52 named blendshapes where an AU maps to one")
    p.add_argument("--check", action="store_true",
                   help="run the format's validator on the file (usdchecker's checks; the Khronos glTF-Validator)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_track_arguments(p)


def _format(args) -> str:
    suffix = args.out.suffix.lower()
    if suffix not in _FORMATS:
        raise InputError(f"--out must end in .usda, .usdc, .usdz, .gltf or .glb, got {args.out.name!r}")
    if args.format and args.format != _FORMATS[suffix]:
        raise InputError(f"--format {args.format} does not match --out {args.out.name!r} ({_FORMATS[suffix]})")
    from ..atomic import output_file

    output_file(args.out)
    return _FORMATS[suffix]


def _check(fmt: str, path: Path) -> int:
    from ..exchange.validate import check_gltf, check_usd

    if fmt == "usd":
        findings = check_usd(path)
        errors = [f for f in findings if f.severity == "error"]
        for f in findings:
            print(f"{path}: {f}", file=sys.stderr)
        print(f"usdchecker's validators: {len(errors)} errors, {len(findings) - len(errors)} other findings",
              file=sys.stderr)
        return 1 if errors else 0
    report = check_gltf(path)["issues"]
    for m in report["messages"]:
        if m["severity"] <= 1:
            print(f"{path}: {m['code']} at {m.get('pointer', '')}: {m['message']}", file=sys.stderr)
    print(f"glTF-Validator: {report['numErrors']} errors, {report['numWarnings']} warnings", file=sys.stderr)
    return 1 if report["numErrors"] else 0


def run(args) -> int:
    from ..exchange.build import asset_from_face, blend_error
    from .import_au import script_from_args
    from .options import load_face

    from ..skin.tessellate import check_density

    fmt = _format(args)
    density = None if args.density is None else check_density(args.density, "--density")
    face = load_face(args.rig, density)
    poses, still, comment = None, None, "facerender export, neutral"
    if args.script is not None:
        from ..motion import Timeline

        timeline = Timeline(script_from_args(args.script, face.rig, args), face.rig)
        poses = [timeline.pose(k) for k in range(len(timeline))]
        comment = f"facerender export of {args.script.name}"
    elif args.expr is not None:
        still = face.pose(args.expr)
        comment = f"facerender export, FACS {args.expr}"
    asset = asset_from_face(face, poses=poses, fps=args.fps, still=still, arkit=args.arkit, comment=comment,
                            progress=not args.quiet)
    if fmt == "usd":
        from ..exchange.usd import write_usd

        write_usd(args.out, asset)
    else:
        from ..exchange.gltf import write_gltf

        write_gltf(args.out, asset)
    zippers = len({b.name for b in asset.blendshapes if b.name not in asset.aliases})
    frames = f", {asset.animation.num_frames} frames at {args.fps:g} fps" if asset.animation else ""
    print(f"wrote {args.out}: {len(asset.parts)} parts, {zippers} zipper blendshapes"
          f"{f', {len(asset.aliases)} ARKit aliases' if asset.aliases else ''}{frames}")
    if asset.animation is not None:
        err, frame, part = blend_error(asset)
        print(f"linear blend with in-betweens vs the rig: max vertex error {err:.3g} mask units "
              f"(frame {frame}, {part or '-'})")
    return _check(fmt, args.out) if args.check else 0
