"""Command-line values shared by the subcommands: ``--res``, ``--frames``, the rig."""

from __future__ import annotations

from ..errors import InputError

__all__ = ["parse_res", "parse_frames", "load_face", "add_combine_argument", "add_film_arguments", "film_settings",
           "parse_aovs"]


def parse_res(text: str) -> tuple[int, int]:
    """``"640x480"`` -> (640, 480); InputError for anything else (``0x10`` included).

    >>> parse_res("640x480")
    (640, 480)
    """
    try:
        w, h = (int(t) for t in str(text).lower().split("x"))
    except ValueError:
        raise InputError(f"--res expects WIDTHxHEIGHT such as 512x512, got {text!r}") from None
    if w <= 0 or h <= 0:
        raise InputError(f"--res {text}: width and height must be at least 1 pixel")
    return w, h


def parse_frames(text: str | None, count: int) -> range:
    """``--frames A:B`` (inclusive; ``A:`` to the end, ``:B`` from 0, ``K`` one frame).

    >>> parse_frames("3:5", 10)
    range(3, 6)

    Raises InputError when the range is malformed, reversed or outside 0..count-1.
    """
    if text is None:
        return range(count)
    s = str(text).strip()
    try:
        if ":" in s:
            a, b = s.split(":", 1)
            lo = int(a) if a.strip() else 0
            hi = int(b) if b.strip() else count - 1
        else:
            lo = hi = int(s)
    except ValueError:
        raise InputError(f"--frames expects A:B (inclusive frame numbers), got {text!r}") from None
    if lo < 0 or hi < lo:
        raise InputError(f"--frames {text}: need 0 <= A <= B, got A={lo}, B={hi}")
    if hi >= count:
        raise InputError(f"--frames {text}: the script has {count} frames (0..{count - 1})")
    return range(lo, hi + 1)


def add_combine_argument(p) -> None:
    """``--combine RULE``: how different AUs' pulls on one point combine (docs/muscles.md)."""
    from ..muscles.combine import DEFAULT_RULE, RULES

    p.add_argument("--combine", choices=RULES, default=DEFAULT_RULE, metavar="RULE",
                   help=f"how AUs pulling one point combine: {' or '.join(RULES)} (the thesis' magnitude-weighted "
                        f"average); default {DEFAULT_RULE}")


def load_face(rig_path=None, density: int | None = None, rule: str | None = None):
    """The :class:`facerender.face.Face` of ``--rig`` (default the bundled rig), its AUs
    combined by ``rule`` (``--combine``; default the rig's default)."""
    from ..face import Face
    from ..files.rig import load_rig
    from ..files.tokens import existing_file
    from ..muscles.combine import DEFAULT_RULE

    if rig_path is not None:
        existing_file(rig_path, "rig name file")
    return Face(load_rig(rig_path, rule or DEFAULT_RULE), density)


#: What ``--mattes`` asks for: every matte and AOV layer a compositor uses.
MATTE_LAYERS = ("depth", "normal", "albedo", "position", "cryptomatte")


def parse_aovs(text: str | None) -> tuple | None:
    """``--aov depth,normal`` -> ("depth", "normal"); None when not given (names are
    checked by :class:`facerender.render.settings.RenderSettings`)."""
    if text is None:
        return None
    return tuple(a.strip() for a in str(text).split(",") if a.strip())


def add_film_arguments(p, shutter: bool = True) -> None:
    """The film options of ``render`` and ``pose``: --denoise, --fstop, --mattes, --view
    (and --shutter for sequences)."""
    p.add_argument("--denoise", action="store_true",
                   help="Open Image Denoise with the albedo and normal AOVs (the raw beauty is kept as the raw layer)")
    p.add_argument("--fstop", type=float, metavar="N",
                   help="depth of field: a thin lens at f/N focused on the eyes (the scene's focal length)")
    p.add_argument("--mattes", action="store_true",
                   help="Cryptomatte (object, material) and depth, normal, albedo, position layers")
    if shutter:
        p.add_argument("--shutter", type=float, metavar="FRACTION",
                       help="motion blur: the shutter open this fraction of a frame (0.5 = 180 degrees)")
    p.add_argument("--view", default=None, metavar="NAME",
                   help="preview display transform: aces (ACES 2.0 SDR, default), aces1 (ACES 1.0 SDR), srgb (clip)")


def film_settings(args, base: dict) -> dict:
    """``base`` (RenderSettings keywords) with the film options of ``args`` applied."""
    out = dict(base)
    if getattr(args, "denoise", False):
        out["denoise"] = True
    if getattr(args, "fstop", None) is not None:
        out["fstop"] = args.fstop
    if getattr(args, "shutter", None) is not None:
        out["shutter"] = args.shutter
    if getattr(args, "mattes", False):
        have = tuple(out.get("aovs", ()))
        out["aovs"] = have + tuple(a for a in MATTE_LAYERS if a not in have)
    return out
