"""Reference photographs: reading them, and finding the face in them by simple image analysis.

The photographs (the FACS Manual's, a client's) are the user's; nothing here ships any.
A face is found as the largest region that differs from the background, the background
being the colour of the image's border. Renders are handled the same way, through their
alpha channel when it has one.

Notes
-----
Pixel coordinates are continuous, x to the right and y down, with pixel (row i, column j)
covering [j, j+1) x [i, i+1). A :class:`Box` is (x0, y0, x1, y1) in those units.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, shorten

__all__ = ["Box", "read_photo", "face_mask", "face_box", "parse_eyes"]

# A pixel belongs to the face when its colour differs from the border's median by more
# than this (display-referred values in [0, 1]), or by 4 border MADs if the border is noisy.
BACKGROUND_THRESHOLD = 0.08
# The share of the image's width / height read as border.
BORDER_SHARE = 0.02
# Alpha above which a rendered pixel is face.
ALPHA_THRESHOLD = 0.5
#: The largest photograph read (a 100-megapixel TIFF is 300 MB).
MAX_PHOTO_BYTES = 512 * 2**20


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in pixel units: (x0, y0) top left, (x1, y1) bottom right."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        return self.y1 - self.y0

    @property
    def center(self) -> np.ndarray:
        return np.array([(self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2])

    def scaled(self, s: float) -> "Box":
        return Box(self.x0 * s, self.y0 * s, self.x1 * s, self.y1 * s)

    def shifted(self, dx: float, dy: float) -> "Box":
        return Box(self.x0 + dx, self.y0 + dy, self.x1 + dx, self.y1 + dy)

    def as_tuple(self) -> tuple[float, float, float, float]:
        return (self.x0, self.y0, self.x1, self.y1)


def read_photo(path: str | Path) -> np.ndarray:
    """A photograph as display-referred RGB(A) floats in [0, 1]: (H, W, 3 or 4) float32.

    Raises
    ------
    InputError
        The file is missing or is not an image Pillow can read.
    """
    from PIL import Image, UnidentifiedImageError

    from PIL import Image as _Image

    from ..files.tokens import regular_file

    path = Path(path)
    if not path.exists():
        raise InputError("no such photograph", path)
    regular_file(path, "photograph", MAX_PHOTO_BYTES)
    try:
        with Image.open(path) as im:
            im.load()
            mode = "RGBA" if ("A" in im.getbands() or "transparency" in im.info) else "RGB"
            arr = np.asarray(im.convert(mode), dtype=np.float32) / 255.0
    except FileNotFoundError:
        raise InputError("no such photograph", path) from None
    except (UnidentifiedImageError, OSError, ValueError) as exc:
        raise InputError(f"not an image Pillow can read (PNG, JPEG, TIFF, ...): {shorten(str(exc), 200)}", path) from None
    except _Image.DecompressionBombError as exc:
        raise InputError(f"too large an image: {exc}", path) from None
    return arr


def _largest_component(mask: np.ndarray) -> np.ndarray:
    from scipy import ndimage

    labels, n = ndimage.label(mask)
    if n <= 1:
        return mask
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    return labels == int(np.argmax(sizes))


def face_mask(image) -> np.ndarray:
    """(H, W) bool: the largest region of ``image`` that is not background.

    With a non-constant alpha channel, the face is where alpha > ``ALPHA_THRESHOLD``;
    otherwise it is where the colour differs from the border's median colour.
    """
    a = np.asarray(image, dtype=np.float32)
    if a.ndim == 2:
        a = a[..., None]
    h, w = a.shape[:2]
    if a.shape[2] == 4 and a[..., 3].min() < ALPHA_THRESHOLD < a[..., 3].max():
        mask = a[..., 3] > ALPHA_THRESHOLD
    else:
        rgb = a[..., :3] if a.shape[2] >= 3 else a
        bh, bw = max(1, round(h * BORDER_SHARE)), max(1, round(w * BORDER_SHARE))
        border = np.ones((h, w), bool)
        border[bh:h - bh, bw:w - bw] = False
        bg = np.median(rgb[border], axis=0)
        dist = np.abs(rgb - bg).max(axis=-1)
        mad = float(np.median(dist[border]))
        mask = dist > max(BACKGROUND_THRESHOLD, 4.0 * 1.4826 * mad)
    return _largest_component(mask)


def face_box(image, what: str = "image") -> Box:
    """The bounding :class:`Box` of :func:`face_mask`.

    Raises
    ------
    InputError
        No face region stands out from the background (``what`` names the image).
    """
    mask = face_mask(image)
    if not mask.any():
        raise InputError(f"{what}: found no face region that differs from the background; give the eye centres with --eyes X1,Y1,X2,Y2")
    rows, cols = np.nonzero(mask)
    return Box(float(cols.min()), float(rows.min()), float(cols.max() + 1), float(rows.max() + 1))


def parse_eyes(text: str) -> np.ndarray:
    """``"x1,y1,x2,y2"`` (pixels) -> (2, 2) float64, sorted left to right in the image.

    >>> parse_eyes("140,100, 60,102").tolist()
    [[60.0, 102.0], [140.0, 100.0]]
    """
    parts = [p for p in text.replace(" ", "").split(",") if p]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 4 or not all(np.isfinite(values)):
        raise InputError(f"--eyes {text!r}: expected four pixel coordinates X1,Y1,X2,Y2 (the two eye centres)")
    eyes = np.array(values, dtype=np.float64).reshape(2, 2)
    if np.allclose(eyes[0], eyes[1]):
        raise InputError(f"--eyes {text!r}: the two eye centres coincide")
    return eyes[np.argsort(eyes[:, 0], kind="stable")]
