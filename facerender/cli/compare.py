"""``facerender compare --photo P --expr E [--photo ... --expr ...] --out SHEET.png``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InputError

HELP = "lookdev sheet: each expression rendered and framed beside its FACS photograph, labelled with its code"

_SHEET_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".webp")


class _PairAction(argparse.Action):
    """--photo and --expr open a pair (a new one when the open pair has that field already);
    --eyes and --label belong to the pair opened last."""

    def __call__(self, parser, namespace, value, option_string=None):
        pairs = getattr(namespace, "pairs", None)
        if pairs is None:
            pairs = []
            setattr(namespace, "pairs", pairs)
        field = self.dest
        if field in ("photo", "expr"):
            if not pairs or field in pairs[-1]:
                pairs.append({})
        elif not pairs:
            parser.error(f"{option_string} must follow the --photo (or --expr) it belongs to")
        elif field in pairs[-1]:
            parser.error(f"{option_string} given twice for one pair; give each pair its own --photo")
        pairs[-1][field] = value


def add_arguments(p):
    g = p.add_argument_group("pairs (repeat, one --photo and one --expr a pair, in order)")
    g.add_argument("--photo", dest="photo", action=_PairAction, type=Path, metavar="IMAGE",
                   help="a reference photograph (PNG, JPEG, ...; yours: none are shipped)")
    g.add_argument("--expr", dest="expr", action=_PairAction, metavar="EXPR",
                   help="FACS notation to render beside it: neutral, 1, 4B, 1+4E, L12")
    g.add_argument("--eyes", dest="eyes", action=_PairAction, metavar="X1,Y1,X2,Y2",
                   help="the eye centres in this photograph (pixels); without it the face box is fitted")
    g.add_argument("--label", dest="caption", action=_PairAction, metavar="TEXT",
                   help="a caption under this pair's FACS code, e.g. '(7.4) AU4, partial'")
    p.add_argument("--out", type=Path, required=True, metavar="SHEET.png",
                   help="the sheet (PNG for viewing); the renders go to SHEET-renders/*.exr, the layout to SHEET.json")
    p.add_argument("--renders", type=Path, metavar="DIR", help="where the EXR renders go (default SHEET-renders/)")
    p.add_argument("--title", default="", help="a title over the sheet")
    p.add_argument("--columns", type=int, metavar="N", help="pairs a row (default up to 4)")
    p.add_argument("--cell-height", type=int, default=320, metavar="PX", help="height of each picture (default 320)")
    r = p.add_argument_group("render options (as facerender pose)")
    r.add_argument("--rig", type=Path, metavar="NAMEFILE", help="the rig's .file (default: the bundled rig)")
    r.add_argument("--scene", default="facs", metavar="NAME|PATH", help="facs (default), studio, or a .toml scene")
    r.add_argument("--res", default="512x512", metavar="WxH")
    r.add_argument("--spp", type=int, default=64)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--variant", metavar="NAME", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")


def requests_from_args(args):
    """The :class:`~facerender.lookdev.compare.Request` list of the parsed pairs; InputError if incomplete."""
    from ..lookdev.compare import Request
    from ..lookdev.photo import parse_eyes

    pairs = getattr(args, "pairs", None) or []
    if not pairs:
        raise InputError("no pairs: give at least one --photo IMAGE --expr EXPR")
    out = []
    for i, d in enumerate(pairs, 1):
        for need in ("photo", "expr"):
            if need not in d:
                other = "--expr" if need == "photo" else "--photo"
                raise InputError(f"pair {i} ({other} {d.get('expr') or d.get('photo')}) has no --{need}; "
                                 "give one --photo and one --expr a pair")
        eyes = parse_eyes(d["eyes"]) if "eyes" in d else None
        out.append(Request(Path(d["photo"]), d["expr"], eyes, d.get("caption", "")))
    return out


def run(args) -> int:
    from tqdm import tqdm

    from ..lookdev.compare import make_sheet, render_name, render_pairs, write_layout
    from ..lookdev.stills import StillRenderer
    from ..render import setup
    from ..render.scene import load_scene
    from .options import parse_res

    requests = requests_from_args(args)
    if args.out.suffix.lower() not in _SHEET_SUFFIXES:
        raise InputError(f"--out {args.out.name!r}: the sheet is a picture; end it in .png (or {', '.join(_SHEET_SUFFIXES[1:])})")
    from ..atomic import output_file

    output_file(args.out)
    res = parse_res(args.res)
    if args.spp < 1:
        raise InputError(f"--spp must be at least 1, got {args.spp}")
    if args.cell_height < 16:
        raise InputError(f"--cell-height must be at least 16 pixels, got {args.cell_height}")
    if args.columns is not None and args.columns < 1:
        raise InputError(f"--columns must be at least 1, got {args.columns}")
    load_scene(args.scene)  # a bad --scene fails before any work
    renders = args.renders or args.out.with_name(f"{args.out.stem}-renders")
    variant = setup(args.variant)
    stills = StillRenderer.shared(variant)
    face = stills.face(args.rig)
    bar = tqdm(total=len(requests), unit="still", desc="compare", file=sys.stderr, disable=len(requests) < 2)

    def progress(i, req):
        if i:
            bar.update(1)
        bar.set_postfix_str(req.expr)

    pairs = render_pairs(requests, stills, face, scene=args.scene, res=res, spp=args.spp, seed=args.seed,
                         renders_dir=renders, progress=progress)
    bar.update(1)
    bar.close()
    placements = make_sheet(pairs, args.out, args.cell_height, args.columns, args.title)
    layout = write_layout(args.out.with_suffix(".json"), requests, pairs, placements, renders)
    for i, (req, p) in enumerate(zip(requests, placements)):
        how = "eyes" if req.eyes is not None else "face box"
        print(f"{p.code:10s} beside {req.photo} (framed by {how}): {renders / render_name(i, req.expr)}")
    print(f"wrote {args.out} ({len(pairs)} pairs; renders in {renders}; layout {layout})")
    return 0
