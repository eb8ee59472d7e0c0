"""Previews beside the EXRs: sRGB PNGs, a contact sheet and an MP4 of the sequence.

The EXRs are scene-linear; previews are display-referred: linear RGB clipped to [0, 1]
and encoded with the sRGB transfer function (``colour.cctf_encoding``, IEC 61966-2-1,
tabulated once), 8 bits. RGB is used as is (Mitsuba's film gives it over black; the backdrop covers the
frame in both bundled looks).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["to_srgb8", "write_png", "contact_sheet", "write_mp4"]


def _colour():
    import warnings

    with warnings.catch_warnings():  # "Matplotlib related API features are not available"
        warnings.simplefilter("ignore")
        import colour
    return colour


_LUT_SIZE = 65536
_lut = None


def _srgb_lut() -> np.ndarray:
    """(65536,) uint8: ``colour.cctf_encoding`` of [0, 1] at 1/65535 steps, rounded.

    A table is 10x faster than encoding every pixel (150 ms a 512x512 frame); at this
    size its input step moves the output by at most 0.05 of a code value (the curve's
    slope is at most 12.92), so a pixel is at most one code value off (a rounding tie).
    """
    global _lut
    if _lut is None:
        enc = _colour().cctf_encoding(np.linspace(0.0, 1.0, _LUT_SIZE), function="sRGB")
        _lut = np.round(np.clip(enc, 0.0, 1.0) * 255.0).astype(np.uint8)
    return _lut


def to_srgb8(rgba: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 sRGB from scene-linear (H, W, 3 or 4) float."""
    rgb = np.asarray(rgba, np.float32)[..., :3]  # Mitsuba's RGB is already over black
    rgb = np.clip(np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    return _srgb_lut()[(rgb * (_LUT_SIZE - 1) + 0.5).astype(np.int32)]


def write_png(path, rgba: np.ndarray) -> Path:
    """Write the sRGB preview of a linear frame; returns the path."""
    from PIL import Image

    path = Path(path)
    tmp = path.with_name(f".{path.name}.partial")
    Image.fromarray(to_srgb8(rgba)).save(tmp, format="PNG", compress_level=1)  # 4x faster than 6
    tmp.replace(path)
    return path


def contact_sheet(pngs, path, columns: int | None = None, thumb: int = 160) -> Path | None:
    """Tile the preview PNGs into one labelled sheet; None if there are none."""
    from PIL import Image, ImageDraw

    pngs = [Path(p) for p in pngs]
    if not pngs:
        return None
    columns = columns or min(len(pngs), max(1, math.ceil(math.sqrt(len(pngs) * 16 / 9))))
    rows = math.ceil(len(pngs) / columns)
    first = Image.open(pngs[0])
    tw, th = thumb, max(1, round(thumb * first.height / first.width))
    sheet = Image.new("RGB", (columns * tw, rows * (th + 14)), (24, 24, 24))
    draw = ImageDraw.Draw(sheet)
    for i, p in enumerate(pngs):
        im = Image.open(p).convert("RGB").resize((tw, th), Image.LANCZOS)
        x, y = (i % columns) * tw, (i // columns) * (th + 14)
        sheet.paste(im, (x, y))
        draw.text((x + 3, y + th + 1), p.stem, fill=(220, 220, 220))
    path = Path(path)
    sheet.save(path)
    return path


def write_mp4(pngs, path, fps: int = 24) -> Path | None:
    """Encode the preview PNGs as an H.264 MP4 (imageio-ffmpeg); None if there are none."""
    import imageio_ffmpeg
    from PIL import Image

    pngs = [Path(p) for p in pngs]
    if not pngs:
        return None
    first = np.asarray(Image.open(pngs[0]).convert("RGB"))
    h, w = first.shape[:2]
    # yuv420p needs even sizes: pad by one row/column when odd.
    H, W = h + h % 2, w + w % 2
    path = Path(path)
    writer = imageio_ffmpeg.write_frames(str(path), (W, H), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                         quality=8, macro_block_size=1, ffmpeg_log_level="error")
    writer.send(None)
    for p in pngs:
        a = np.asarray(Image.open(p).convert("RGB"))
        if a.shape[:2] != (H, W):
            a = np.pad(a, ((0, H - a.shape[0]), (0, W - a.shape[1]), (0, 0)), mode="edge")
        writer.send(np.ascontiguousarray(a))
    writer.close()
    return path
