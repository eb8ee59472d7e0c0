"""Stand-in "FACS photographs", drawn: for the tests and the docs' sample sheet.

FACS photographs are not ours to ship. These drawings have what the comparison needs
(a face region on a plain background, eyes at known places) and show the thesis' four
AUs crudely: AU1 lifts the inner brow, AU2 the outer brow, AU4 lowers and knits the
brows, AU12 pulls the lip corners up and out, each by its intensity letter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..muscles.facs import parse_terms
from .photo import Box

__all__ = ["Drawing", "draw_photo", "au_intensities"]

def au_intensities(expr: str) -> dict:
    """``"1+4B"`` -> {(1, "both"): 1.0, (4, "both"): 0.3}; "neutral"/"0" -> {}.

    Sides are "both", "L" or "R" (the subject's left / right); the grammar is
    :func:`facerender.muscles.facs.parse_terms`'.

    >>> au_intensities("L12C+1")
    {(12, 'L'): 0.55, (1, 'both'): 1.0}
    """
    return {(t.number, t.side or "both"): t.fraction for t in parse_terms(expr)}


@dataclass(frozen=True)
class Drawing:
    """A drawn photograph and where its face is.

    image : (H, W, 3) float32, display-referred [0, 1]
    face : the head's bounding box (pixels)
    eyes : (2, 2) float64, the eye centres, left to right in the image
    """

    image: np.ndarray
    face: Box
    eyes: np.ndarray


def draw_photo(expr: str, size=(240, 300), face=None, eyes=(0.29, 0.43, 0.71, 0.43), background=(0.78, 0.78, 0.76),
               skin=(0.80, 0.62, 0.52), seed: int = 0) -> Drawing:
    """Draw a frontal face making ``expr``.

    Parameters
    ----------
    size : (int, int)
        Width and height in pixels.
    face : (x0, y0, x1, y1), optional
        The head's box; default: centred, 60 % of the height, 0.76 wide for 1 tall (the mask v2 box).
    eyes : (u1, v1, u2, v2)
        Eye centres as fractions of the head box.
    seed : int
        A little sensor noise, seeded.
    """
    from PIL import Image, ImageDraw

    w, h = size
    if face is None:
        fh = 0.6 * h
        fw = 0.76 * fh
        face = ((w - fw) / 2, (h - fh) / 2, (w + fw) / 2, (h + fh) / 2)
    box = Box(*map(float, face))
    au = au_intensities(expr)
    k = 4  # draw at 4x and downsample: smooth edges
    im = Image.new("RGB", (w * k, h * k), tuple(round(c * 255) for c in background))
    d = ImageDraw.Draw(im)
    d.ellipse([box.x0 * k, box.y0 * k, box.x1 * k - 1, box.y1 * k - 1], fill=tuple(round(c * 255) for c in skin))
    fw, fh = box.width, box.height

    def at(u, v):
        return ((box.x0 + u * fw) * k, (box.y0 + v * fh) * k)

    def amount(n, side):
        return max(au.get((n, "both"), 0.0), au.get((n, side), 0.0))

    ink = (60, 40, 35)
    eye_px = []
    for i, (u, v) in enumerate(((eyes[0], eyes[1]), (eyes[2], eyes[3]))):
        side = "R" if i == 0 else "L"  # the image's left eye is the subject's right
        outward = -1 if i == 0 else 1
        cx, cy = at(u, v)
        rx, ry = 0.085 * fw * k, 0.035 * fh * k
        d.ellipse([cx - rx, cy - ry, cx + rx, cy + ry], fill=(240, 236, 230), outline=ink, width=k)
        d.ellipse([cx - ry, cy - ry, cx + ry, cy + ry], fill=(70, 45, 30))
        eye_px.append((cx / k, cy / k))
        # Brows: inner and outer ends, raised by AU1 (inner) / AU2 (outer), lowered by AU4.
        base = v - 0.085
        lower = 0.035 * amount(4, side)
        inner = (u - outward * 0.08, base - 0.05 * amount(1, side) + lower)
        outer = (u + outward * 0.10, base - 0.05 * amount(2, side) + 0.5 * lower)
        inner = (inner[0] + outward * 0.025 * amount(4, side), inner[1])
        d.line([at(*inner), at(*outer)], fill=ink, width=3 * k)
    # Nose and mouth: AU12 lifts each corner and pulls it out.
    d.line([at(0.5, 0.5), at(0.46, 0.66), at(0.54, 0.66)], fill=ink, width=k)
    left_c = (0.34 - 0.05 * amount(12, "R"), 0.80 - 0.06 * amount(12, "R"))
    right_c = (0.66 + 0.05 * amount(12, "L"), 0.80 - 0.06 * amount(12, "L"))
    sag = 0.01 + 0.02 * (amount(12, "L") + amount(12, "R"))
    t = np.linspace(0.0, 1.0, 24)
    lips = [at(left_c[0] + (right_c[0] - left_c[0]) * s_, left_c[1] + (right_c[1] - left_c[1]) * s_ + 4 * sag * s_ * (1 - s_))
            for s_ in t]
    d.line(lips, fill=(150, 60, 60), width=3 * k, joint="curve")
    im = im.resize((w, h), Image.Resampling.LANCZOS)
    arr = np.asarray(im, dtype=np.float32) / 255.0
    arr = np.clip(arr + np.random.default_rng(seed).normal(0.0, 0.006, arr.shape).astype(np.float32), 0, 1)
    return Drawing(arr, box, np.array(eye_px, dtype=np.float64))
