"""A sheet of labelled photograph / render pairs, like the thesis' figures 7.1-7.8.

Each pair shows the photograph at a common height with the render beside it, resampled
into the photograph's frame (:mod:`facerender.lookdev.framing`), and the pair's FACS
code (with an optional caption) under it.

Notes
-----
Photographs are display-referred RGB in [0, 1]; renders are scene-linear RGBA, shown
through the sRGB transfer curve, clipped to [0, 1], over black. Beyond the render's own
frame its background goes on in the median colour of its border.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..color import to_srgb8
from . import framing

__all__ = ["Pair", "Placement", "layout_sheet", "CELL_HEIGHT", "GAP", "MARGIN"]

CELL_HEIGHT = 256  # pixels: every photograph is shown this tall
GAP = 8            # pixels between a photograph and its render, and between pairs
MARGIN = 16        # pixels round the sheet
BACKGROUND = (40, 40, 40)
INK = (235, 235, 235)


@dataclass(frozen=True)
class Pair:
    """One comparison: a photograph, its render and how the render maps onto it.

    photo : (H, W, 3 or 4) float, display-referred [0, 1]
    render : (h, w, 4) float, linear RGBA
    transform : (2, 3) float64, render pixels -> photograph pixels
    code : the FACS code printed under the pair ("1+4E")
    caption : an optional second line ("(7.8) AU1 + AU4, maximal")
    """

    photo: np.ndarray
    render: np.ndarray
    transform: np.ndarray
    code: str
    caption: str = ""


@dataclass(frozen=True)
class Placement:
    """Where a pair landed on the sheet: rectangles are (x, y, width, height) in sheet pixels."""

    code: str
    photo_rect: tuple[int, int, int, int]
    render_rect: tuple[int, int, int, int]
    scale: float  # sheet pixels per photograph pixel


def _display_photo(photo: np.ndarray, height: int):
    from PIL import Image

    rgb = np.clip(np.asarray(photo, dtype=np.float32)[..., :3], 0, 1)
    im = Image.fromarray(np.round(rgb * 255).astype(np.uint8), "RGB")
    scale = height / im.height
    width = max(1, round(im.width * scale))
    return im.resize((width, height), Image.Resampling.LANCZOS), width / im.width


def _display_render(pair: Pair, size: tuple[int, int], scale: float):
    from PIL import Image

    r = np.asarray(pair.render, dtype=np.float32)
    rgb = r[..., :3]  # Mitsuba's RGBA is premultiplied by coverage: over black it is RGB itself
    # Where the photograph's frame reaches past the render's, the render's background
    # continues as its border's median colour (repeating the noisy edge would streak).
    border = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]])
    cell = framing.warp(rgb, framing.compose_scale(pair.transform, scale), size, fill=np.median(border, axis=0))
    return Image.fromarray(to_srgb8(cell), "RGB")


def _font(size: int):
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


def layout_sheet(pairs: list[Pair], cell_height: int = CELL_HEIGHT, columns: int | None = None, title: str = ""):
    """Lay out ``pairs`` in rows of ``columns`` (default: up to 4 a row).

    Returns
    -------
    (PIL.Image.Image, list[Placement])
        The RGB sheet and, per pair, where its photograph and render lie on it.
    """
    from PIL import Image, ImageDraw

    if not pairs:
        raise ValueError("a sheet needs at least one pair")
    columns = columns or min(len(pairs), 4)
    shown = [_display_photo(p.photo, cell_height) for p in pairs]
    pair_w = max(2 * im.width + GAP for im, _ in shown)
    code_font, cap_font, title_font = _font(max(12, cell_height // 10)), _font(max(10, cell_height // 18)), _font(max(12, cell_height // 9))
    label_h = code_font.size + (cap_font.size + 4 if any(p.caption for p in pairs) else 0) + 10
    title_h = title_font.size + 12 if title else 0
    rows = -(-len(pairs) // columns)
    width = 2 * MARGIN + columns * pair_w + (columns - 1) * 2 * GAP
    height = 2 * MARGIN + title_h + rows * (cell_height + label_h) + (rows - 1) * GAP
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    if title:
        draw.text((width / 2, MARGIN), title, fill=INK, font=title_font, anchor="mt")
    placements = []
    for i, (pair, (photo_im, scale)) in enumerate(zip(pairs, shown)):
        row, col = divmod(i, columns)
        x = MARGIN + col * (pair_w + 2 * GAP) + (pair_w - (2 * photo_im.width + GAP)) // 2
        y = MARGIN + title_h + row * (cell_height + label_h + GAP)
        size = (photo_im.width, photo_im.height)
        sheet.paste(photo_im, (x, y))
        sheet.paste(_display_render(pair, size, scale), (x + size[0] + GAP, y))
        cx = x + size[0] + GAP // 2
        draw.text((cx, y + cell_height + 4), pair.code, fill=INK, font=code_font, anchor="mt")
        if pair.caption:
            draw.text((cx, y + cell_height + 8 + code_font.size), pair.caption, fill=INK, font=cap_font, anchor="mt")
        placements.append(Placement(pair.code, (x, y, *size), (x + size[0] + GAP, y, *size), scale))
    return sheet, placements
