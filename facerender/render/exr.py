"""EXR frames: scene-linear RGBA with chromaticities, metadata and optional AOV layers.

Written with the openexr package (``OpenEXR.File``), which writes the ``chromaticities``
attribute that ``mi.Bitmap`` cannot. Each file appears complete or not at all: it is
written to a hidden temporary file in the same folder and renamed over the target
(:mod:`facerender.atomic`).

Header attributes (besides the standard ones)

==================  ======  ===================================================
name                type    meaning
==================  ======  ===================================================
chromaticities      8 f     Rec.709 / sRGB primaries, D65 white (Mitsuba's RGB)
frame               int     frame number (0 is the script's initial state)
script              string  the script file
zipper.<AU>.<side>  float   every zipper length, mask units (side 0 left, 1 right)
variant             string  Mitsuba variant
spp, seed           int     samples per pixel, sampler seed
settingsHash        string  hash of everything that shapes the frame (--resume)
software            string  ``facerender <version> / Mitsuba <version>``
==================  ======  ===================================================

Layers (OpenEXR's ``layer.channel`` convention, which Nuke and Blender's compositor read
as layers): ``R G B A`` (beauty; denoised with ``--denoise``), ``raw.R/G/B/A`` (the beauty
before denoising), ``depth.Z`` (distance along the ray; Nuke's depth layer),
``normal.X/Y/Z`` (shading normal, world space), ``albedo.R/G/B``, ``position.X/Y/Z``
(world space, mask units), and Cryptomatte's ``CryptoObject00.R/G/B/A`` ...
``CryptoMaterial02.R/G/B/A`` (rank pairs, :mod:`facerender.render.cryptomatte`) with their
``cryptomatte/<key>/...`` header attributes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..atomic import atomic_path
from ..limits import check_finite

__all__ = ["REC709_CHROMATICITIES", "write_exr", "read_exr", "read_header", "is_complete", "zipper_attr"]

REC709_CHROMATICITIES = (0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290)
_LAYER_CHANNELS = {"depth": ("Z",), "normal": ("X", "Y", "Z"), "albedo": ("R", "G", "B"), "position": ("X", "Y", "Z"),
                   "raw": ("R", "G", "B", "A")}


def layer_channels(name: str, k: int) -> tuple:
    """The channel names of layer ``name`` with ``k`` channels (RGBA for Cryptomatte's)."""
    if name in _LAYER_CHANNELS:
        return _LAYER_CHANNELS[name]
    if name.startswith("Crypto"):
        return ("R", "G", "B", "A")[:k]
    return tuple("XYZW"[:k])


def zipper_attr(key) -> str:
    """Header name of a zipper length: ``("AU12", 0)`` -> ``"zipper.AU12.0"``."""
    au, side = key
    return f"zipper.{au}.{int(side)}"


def write_exr(path, rgba: np.ndarray, attributes: dict | None = None, layers: dict | None = None) -> Path:
    """Write one frame atomically.

    Parameters
    ----------
    path : str or Path
    rgba : (H, W, 4) float
        Scene-linear RGBA.
    attributes : dict of str -> int | float | str
        Extra header attributes.
    layers : dict of str -> (H, W, k) float, optional
        AOV and matte layers by name (``depth`` k=1, ``normal``/``albedo``/``position`` k=3,
        ``raw`` and ``Crypto*`` k=4).
    """
    import OpenEXR

    path = Path(path)
    rgba = np.ascontiguousarray(rgba, np.float32)
    if rgba.ndim != 3 or rgba.shape[2] != 4:
        raise ValueError(f"expected (H, W, 4) RGBA, got {rgba.shape}")
    check_finite(rgba, f"{path}: pixels (not written)")
    for name, arr in (layers or {}).items():
        check_finite(arr, f"{path}: {name} layer (not written)")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
              "chromaticities": REC709_CHROMATICITIES}
    for k, v in (attributes or {}).items():
        header[k] = v if isinstance(v, (int, str)) else float(v)
    channels = {"RGBA": rgba}
    for name, arr in (layers or {}).items():
        arr = np.asarray(arr, np.float32)
        if arr.ndim == 2:
            arr = arr[..., None]
        names = layer_channels(name, arr.shape[2])
        for i, ch in enumerate(names):
            channels[f"{name}.{ch}"] = np.ascontiguousarray(arr[..., i])
    with atomic_path(path) as tmp, OpenEXR.File(header, channels) as f:
        f.write(str(tmp))
    return path


def read_header(path) -> dict:
    """The header attributes of an EXR file as a plain dict."""
    import OpenEXR

    with OpenEXR.File(str(path)) as f:
        h = f.header()
        return {k: h[k] for k in h}


def read_exr(path) -> tuple[np.ndarray, dict, dict]:
    """(rgba (H, W, 4) float32, header dict, layers {name: (H, W, k) float32})."""
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as f:
        h = f.header()
        header = {k: h[k] for k in h}
        chans = {k: np.asarray(c.pixels, np.float32) for k, c in f.channels().items()}
    rgba = np.stack([chans.pop(c) for c in "RGBA"], axis=-1)
    groups: dict[str, list] = {}
    for name in chans:
        base, _, ch = name.rpartition(".")
        groups.setdefault(base, []).append(ch)
    layers = {}
    for base, chs in groups.items():
        order = layer_channels(base, len(chs)) if (base in _LAYER_CHANNELS or base.startswith("Crypto")) \
            else tuple(sorted(chs))
        layers[base] = np.stack([chans[f"{base}.{c}"] for c in order if c in chs], axis=-1)
    return rgba, header, layers


def is_complete(path, settings_hash: str) -> bool:
    """True if ``path`` is a readable frame rendered with ``settings_hash``."""
    path = Path(path)
    if not path.is_file():
        return False
    try:
        rgba, header, _ = read_exr(path)
    except Exception:  # truncated or foreign file: render it again
        return False
    return header.get("settingsHash") == settings_hash and rgba.ndim == 3
