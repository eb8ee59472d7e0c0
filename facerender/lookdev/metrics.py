"""Image differences for regression renders: NVIDIA's FLIP and the mean CIEDE2000.

Both take scene-linear sRGB images, the way the renderer writes them.

Notes
-----
============  ==========================  =====================================
name          shape / dtype               unit and range
============  ==========================  =====================================
image         (H, W, 3 or 4) float        linear sRGB (Rec. 709 primaries, D65),
                                          >= 0; a fourth (alpha) channel is
                                          ignored
FLIP map      (H, W) float32              [0, 1], 0 = indistinguishable
Delta E map   (H, W) float64              CIEDE2000 units, >= 0 (about 1 is
                                          a just noticeable difference)
============  ==========================  =====================================
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

__all__ = ["Difference", "flip_map", "delta_e_map", "linear_srgb_to_lab", "difference", "heat_map"]

# FLIP's default observer: 0.7 m from a 0.7 m wide, 3840 pixel display (67 pixels a degree).
FLIP_PPD = 67.0


def _rgb(image) -> np.ndarray:
    a = np.asarray(image, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"expected an (H, W, 3) or (H, W, 4) image, got shape {a.shape}")
    rgb = a[..., :3]
    # Negative or non-finite samples would make both metrics meaningless: count them as black.
    return np.where(np.isfinite(rgb), np.maximum(rgb, 0.0), 0.0).astype(np.float32)


def _same_shape(reference, test):
    ref, tst = _rgb(reference), _rgb(test)
    if ref.shape != tst.shape:
        raise ValueError(f"images differ in size: {ref.shape[1]}x{ref.shape[0]} against {tst.shape[1]}x{tst.shape[0]}")
    return ref, tst


def flip_map(reference, test) -> np.ndarray:
    """HDR-FLIP error map of ``test`` against ``reference`` (Andersson et al. 2021).

    Parameters
    ----------
    reference, test : (H, W, 3 or 4) float
        Linear sRGB images of the same size.

    Returns
    -------
    (H, W) float32
        Per-pixel FLIP error in [0, 1]; its mean is the usual one-number summary.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.full((8, 8, 3), 0.5, np.float32)
    >>> float(flip_map(a, a).max())
    0.0
    """
    import flip_evaluator

    ref, tst = _same_shape(reference, test)
    params = {"ppd": FLIP_PPD}
    if not np.any(ref > 0):
        # FLIP picks its exposure range from the reference; an all-black one has none.
        peak = float(tst.max()) if np.any(tst > 0) else 1.0
        params.update(startExposure=float(-np.log2(peak)) - 1.0, stopExposure=float(-np.log2(peak)) + 1.0, numExposures=2)
    error, _, _ = flip_evaluator.evaluate(ref, tst, "HDR", applyMagma=False, computeMeanError=False, parameters=params)
    return np.asarray(error, dtype=np.float32)[..., 0]


def linear_srgb_to_lab(image) -> np.ndarray:
    """CIE L*a*b* (D65) of a linear sRGB image; (H, W, 3) float64, L* in [0, 100] for [0, 1] input.

    >>> import numpy as np
    >>> lab = linear_srgb_to_lab(np.ones((1, 1, 3)))
    >>> [round(float(v), 3) for v in lab[0, 0]]
    [100.0, 0.0, 0.0]
    """
    colour = _colour()
    space = colour.RGB_COLOURSPACES["sRGB"]
    xyz = colour.RGB_to_XYZ(_rgb(image).astype(np.float64), space, apply_cctf_decoding=False)
    # The white of the conversion itself, so that RGB (1, 1, 1) is exactly neutral.
    white = colour.XYZ_to_xy(colour.RGB_to_XYZ(np.ones(3), space, apply_cctf_decoding=False))
    return colour.XYZ_to_Lab(xyz, white)


def delta_e_map(reference, test) -> np.ndarray:
    """Per-pixel CIEDE2000 difference, on L*a*b* from linear sRGB; (H, W) float64.

    >>> import numpy as np
    >>> a = np.full((4, 4, 3), 0.2)
    >>> float(delta_e_map(a, a).max())
    0.0
    """
    ref, tst = _same_shape(reference, test)
    return np.asarray(_colour().delta_E(linear_srgb_to_lab(ref), linear_srgb_to_lab(tst), method="CIE 2000"), dtype=np.float64)


@dataclass(frozen=True)
class Difference:
    """The two summaries a regression case is judged by, and the maps behind them."""

    flip_mean: float
    delta_e_mean: float
    flip: np.ndarray
    delta_e: np.ndarray

    @property
    def identical(self) -> bool:
        return self.flip_mean == 0.0 and self.delta_e_mean == 0.0


def difference(reference, test) -> Difference:
    """FLIP and CIEDE2000 maps of ``test`` against ``reference`` and their means."""
    f = flip_map(reference, test)
    d = delta_e_map(reference, test)
    return Difference(float(f.mean()), float(d.mean()), f, d)


def heat_map(values, vmax: float = 1.0) -> np.ndarray:
    """Colour a (H, W) error map for viewing: (H, W, 3) uint8, black -> red -> yellow -> white.

    ``values`` are scaled by ``vmax`` (0 black, ``vmax`` and above white).

    >>> heat_map([[0.0, 1.0]]).tolist()
    [[[0, 0, 0], [255, 255, 255]]]
    """
    t = np.clip(np.asarray(values, dtype=np.float64) / max(vmax, 1e-12), 0.0, 1.0)
    rgb = np.stack([np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)], axis=-1)
    return np.round(rgb * 255).astype(np.uint8)


_COLOUR = None


def _colour():
    global _COLOUR
    if _COLOUR is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # colour warns that matplotlib is absent; we plot nothing
            import colour
        _COLOUR = colour
    return _COLOUR
