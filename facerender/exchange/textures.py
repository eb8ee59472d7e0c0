"""Texture images as PNG: bytes for a glTF buffer, files beside (or inside) a USD stage
(written atomically by :func:`facerender.color.save_image`)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

__all__ = ["png_bytes", "write_png"]


def png_bytes(image: np.ndarray) -> bytes:
    """The PNG encoding of an (H, W, 3) uint8 image.

    >>> png_bytes(np.zeros((2, 2, 3), np.uint8))[:4]
    b'\\x89PNG'
    """
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8), "RGB").save(buf, format="PNG")
    return buf.getvalue()


def write_png(path: Path, image: np.ndarray) -> Path:
    """Write an (H, W, 3) uint8 image as a PNG file."""
    from ..color import save_image

    return save_image(Path(path), np.ascontiguousarray(image, dtype=np.uint8))
