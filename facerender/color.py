"""Display images: scene-linear RGB to 8-bit sRGB, and writing them (atomically).

Frames are scene-linear (Rec.709 primaries); previews, sheets and heat maps are
display-referred. This is the one place that encodes them: linear RGB clipped to [0, 1]
and encoded with the sRGB transfer function (``colour.cctf_encoding``, IEC 61966-2-1,
tabulated once), 8 bits (:func:`to_srgb8`: lookdev's sheets and metrics), or through an
ACES output transform of OpenColorIO's built-in configs (:func:`display8`: the render
previews, selectable with ``--view``).

Notes
-----
==============  =========================================================
quantity        unit / range
==============  =========================================================
linear RGB      scene-linear, Rec.709 / sRGB primaries, float, any range
sRGB8           uint8 code values 0..255 (IEC 61966-2-1 encoding)
==============  =========================================================
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import atomic_path

__all__ = ["to_srgb8", "display8", "save_image", "write_png", "VIEWS", "DEFAULT_VIEW"]

#: Preview display transforms: name -> (OpenColorIO built-in config, display, view), or
#: None for the bare sRGB clip. Frames stay scene-linear Rec.709; only previews are viewed.
VIEWS = {
    "aces": ("ocio://cg-config-v4.0.0_aces-v2.0_ocio-v2.5", "sRGB - Display", "ACES 2.0 - SDR 100 nits (Rec.709)"),
    "aces1": ("ocio://cg-config-v2.2.0_aces-v1.3_ocio-v2.4", "sRGB - Display", "ACES 1.0 - SDR Video"),
    "srgb": None,
}
DEFAULT_VIEW = "aces"
#: The frames' colour space in those configs.
_SCENE_LINEAR = "Linear Rec.709 (sRGB)"

_LUT_SIZE = 65536
_lut = None


def _colour():
    import warnings

    with warnings.catch_warnings():  # "Matplotlib related API features are not available"
        warnings.simplefilter("ignore")
        import colour
    return colour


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
    """(H, W, 3) uint8 sRGB from scene-linear (H, W, 3 or 4) float.

    NaN becomes 0 and +inf 255 (the pipeline never lets them through; a preview of a
    foreign image must still not crash).

    >>> to_srgb8(np.array([[[0.0, 0.18, 1.0]]])).tolist()
    [[[0, 118, 255]]]
    """
    rgb = np.asarray(rgba, np.float32)[..., :3]  # Mitsuba's RGB is already over black
    rgb = np.clip(np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    return _srgb_lut()[(rgb * (_LUT_SIZE - 1) + 0.5).astype(np.int32)]


_processors: dict = {}


def _processor(view: str):
    if view not in _processors:
        import PyOpenColorIO as ocio

        config, display, name = VIEWS[view]
        cfg = ocio.Config.CreateFromFile(config)
        t = ocio.DisplayViewTransform(src=_SCENE_LINEAR, display=display, view=name)
        _processors[view] = cfg.getProcessor(t).getDefaultCPUProcessor()
    return _processors[view]


def display8(rgba: np.ndarray, view: str = DEFAULT_VIEW) -> np.ndarray:
    """(H, W, 3) uint8 display RGB of a scene-linear frame through ``view`` (:data:`VIEWS`):
    ``aces`` is ACES 2.0's SDR output transform for an sRGB display (OpenColorIO's built-in
    CG config: a filmic tone scale that rolls highlights off instead of clipping them),
    ``aces1`` ACES 1.0's, ``srgb`` the bare clip (:func:`to_srgb8`).

    >>> px = np.array([[[0.18, 0.18, 0.18], [4.0, 4.0, 4.0]]])
    >>> a = display8(px); int(a[0, 0, 0]) < int(to_srgb8(px)[0, 0, 0]), int(a[0, 1, 0]) < 255
    (True, True)
    """
    from .errors import InputError

    if view not in VIEWS:
        raise InputError(f"--view must be one of {', '.join(VIEWS)}, got {view!r}")
    if VIEWS[view] is None:
        return to_srgb8(rgba)
    rgb = np.ascontiguousarray(np.nan_to_num(np.asarray(rgba, np.float32)[..., :3], nan=0.0, posinf=1e4, neginf=0.0))
    flat = rgb.reshape(-1, 3).copy()
    _processor(view).applyRGB(flat)
    return np.round(np.clip(flat.reshape(rgb.shape), 0.0, 1.0) * 255.0).astype(np.uint8)


def save_image(path: str | Path, image, **options) -> Path:
    """Write a PIL image or a uint8 array atomically; the format follows the suffix.

    ``options`` go to ``PIL.Image.save`` (``compress_level=1`` for fast PNGs).
    """
    from PIL import Image

    path = Path(path)
    if not isinstance(image, Image.Image):
        image = Image.fromarray(np.asarray(image))
    fmt = Image.registered_extensions().get(path.suffix.lower())
    if fmt is None:
        from .errors import InputError

        raise InputError(f"cannot write images as {path.suffix!r}; use .png, .jpg or .tif", path)
    with atomic_path(path) as tmp:
        image.save(tmp, format=fmt, **options)
    return path


def write_png(path: str | Path, rgba: np.ndarray, view: str = "srgb") -> Path:
    """Write the preview of a scene-linear frame through ``view`` (:func:`display8`; the
    bare sRGB clip by default), with fast PNG compression; its pixels must be finite
    (:func:`facerender.limits.check_finite`)."""
    from .limits import check_finite

    check_finite(np.asarray(rgba)[..., :3], f"{path}: pixels (not written)")
    return save_image(path, display8(rgba, view), compress_level=1)  # level 1: 4x faster than 6
