"""Denoising with Intel Open Image Denoise (the ``pyoidn`` package, CPU).

OIDN's ``RT`` filter (a U-Net trained on path-traced images; Áfra et al., Intel 2019-2025)
takes the noisy HDR beauty with the albedo and normal AOVs as guides, so edges, texture
and wrinkles the guides show stay sharp while the Monte Carlo noise goes. The guides come
from the aov pass (:meth:`facerender.render.renderer.FaceRenderer.render_aovs`) at
``aov_spp`` samples; they are noisy only at edges, so OIDN prefilters them
(``clean_aux = False``). Alpha is left as rendered. The raw beauty is kept beside the
result (the EXR's ``raw`` layer), so a compositor can denoise it another way.
"""

from __future__ import annotations

import numpy as np

__all__ = ["denoise"]


def denoise(rgba: np.ndarray, albedo: np.ndarray, normal: np.ndarray, quality: str = "high") -> np.ndarray:
    """The denoised beauty.

    Parameters
    ----------
    rgba : (H, W, 4) float32
        Scene-linear beauty (HDR).
    albedo : (H, W, 3) float
        In [0, 1] (clipped).
    normal : (H, W, 3) float
        World-space shading normals in [-1, 1].
    quality : {"high", "balanced", "fast"}

    Returns
    -------
    (H, W, 4) float32: the denoised RGB (finite, >= 0) and the original alpha.
    """
    import pyoidn

    rgba = np.asarray(rgba, np.float32)
    color = np.ascontiguousarray(np.maximum(np.nan_to_num(rgba[..., :3]), 0.0))
    alb = np.ascontiguousarray(np.clip(np.nan_to_num(albedo), 0.0, 1.0), np.float32)
    nrm = np.ascontiguousarray(np.clip(np.nan_to_num(normal), -1.0, 1.0), np.float32)
    out = pyoidn.denoise(color, alb, nrm, hdr=True, clean_aux=False, quality=quality)
    res = np.empty_like(rgba)
    res[..., :3] = np.maximum(np.nan_to_num(np.asarray(out, np.float32)), 0.0)
    res[..., 3] = rgba[..., 3]
    return res
