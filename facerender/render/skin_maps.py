"""Procedural skin maps in the mask's (u, v): colour zones, an oil (specular) map, pores.

Made at load from the mask (:func:`skin_maps`), cached in memory and on disk
(:func:`cached_skin_maps`), and fed to the film skin material
(:mod:`facerender.render.film`):

- **albedo**: a base skin colour with the face's colour zones (after the regional skin
  colour measurements of Weyrich et al. 2006, "Analysis of human faces using a
  measurement-based skin reflectance model", and the make-up artist's map of the face):
  redder cheeks and nose (more blood near the surface), lips their own colour, a bluish
  beard zone and a darker, bluish under-eye; a low-frequency mottle over all of it;
- **oil**: 0 (dry) .. 1 (oily): the T-zone (forehead, nose, chin) is oilier: there the
  sharper of the two specular lobes takes more weight and the specular is stronger;
- **pores**: a small *tileable* tangent-space normal map, repeated over the face
  (``pore_repeat`` times in u and v), so its detail holds at film resolution without a
  film-size texture.

Everything is numpy; the noise is periodic (filtered in the Fourier domain), so a tile
repeats without seams.

Notes
-----
==================  ==========================================================
map                 unit / range
==================  ==========================================================
albedo              (H, W, 3) float32, linear Rec.709, in (0, 1)
oil                 (H, W) float32 in [0, 1]
pores               (T, T, 3) float32 tangent-space normal encoded n / 2 + 1/2
pore_repeat         (ru, rv): tiles across u and down v
==================  ==========================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .surface_grid import Landmarks, SurfaceGrid, distance_to, landmarks, surface_grid

__all__ = ["SkinMaps", "skin_maps", "cached_skin_maps", "periodic_noise", "height_to_normal", "zone_weights",
           "BASE_ALBEDO", "LIP_ALBEDO", "ZONE_TINTS", "PORE_SPACING", "MAP_SIZE", "PORE_TILE"]

#: The base skin colour (linear Rec.709): the thesis-faithful preset's kd, so both looks
#: share a complexion.
BASE_ALBEDO = (0.62, 0.43, 0.36)
#: The lips' colour (vermilion: thin epidermis over dense capillaries).
LIP_ALBEDO = (0.47, 0.20, 0.20)
#: zone -> (RGB multiplier at full weight). Cheeks and nose redder (haemoglobin), the beard
#: zone bluish-grey (hair follicles under the skin), the under-eye darker and bluish
#: (thin skin over the orbicularis and its veins), the forehead a touch yellower.
ZONE_TINTS = {
    "cheek": (1.02, 0.82, 0.82),
    "nose": (1.03, 0.84, 0.84),
    "beard": (0.90, 0.94, 1.02),
    "under_eye": (0.84, 0.80, 0.90),
    "forehead": (1.02, 1.00, 0.94),
}
#: Texels a side of the albedo and oil maps (the zones are smooth: 1024 holds at 4K).
MAP_SIZE = 1024
#: Texels a side of the pore tile.
PORE_TILE = 512
#: Mean distance between pores, mask units (one mask unit is about 9.5 cm: ~0.7 mm).
PORE_SPACING = 0.007
#: The pore tile's side in mask units (so ~36 pores a side).
PORE_TILE_SIZE = 0.25
#: Largest tilt of the pore normals (radians): subtle, as skin is seen from a metre.
PORE_TILT = 0.35
#: The albedo mottle: relative amplitude, and its feature size in mask units.
MOTTLE = (0.025, 0.03)


@dataclass(frozen=True, eq=False)
class SkinMaps:
    """The film skin's maps for one mask (see the module's notes for units)."""

    albedo: np.ndarray
    oil: np.ndarray
    pores: np.ndarray
    pore_repeat: tuple
    zones: dict = field(default_factory=dict)


def periodic_noise(shape, feature: float, seed: int) -> np.ndarray:
    """Tileable Gaussian noise: white noise low-passed in the Fourier domain (so periodic).

    Parameters
    ----------
    shape : (H, W)
    feature : float
        Feature size in texels (the Gaussian filter's sigma).
    seed : int

    Returns
    -------
    (H, W) float64 with mean 0 and standard deviation 1.

    >>> n = periodic_noise((32, 32), 3.0, 0)
    >>> round(float(n.std()), 6), bool(abs(n[0] - n[-1]).mean() < abs(n[0] - n[16]).mean())
    (1.0, True)
    """
    h, w = shape
    white = np.random.default_rng(seed).standard_normal((h, w))
    ky = np.fft.fftfreq(h)[:, None]
    kx = np.fft.rfftfreq(w)[None, :]
    filt = np.exp(-2.0 * (np.pi * feature) ** 2 * (kx**2 + ky**2))
    n = np.fft.irfft2(np.fft.rfft2(white) * filt, s=(h, w))
    n -= n.mean()
    return n / (n.std() or 1.0)


def height_to_normal(height: np.ndarray, texel_u, texel_v, flip_v: bool = False) -> np.ndarray:
    """A tangent-space normal map from a height field, periodic differences.

    Parameters
    ----------
    height : (H, W) float, mask units (positive: out of the skin)
    texel_u, texel_v : float or (H, W)
        Mask units a texel spans along u and along v.
    flip_v : bool
        The tangent frame's second axis runs against +v (see :mod:`.film`).

    Returns
    -------
    (H, W, 3) float32: ``n / 2 + 1/2`` with ``n = normalize(-dh/ds, -dh/dt, 1)``.
    """
    dhu = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) / (2 * texel_u)
    dhv = (np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) / (2 * texel_v)
    if flip_v:
        dhv = -dhv
    n = np.stack([-dhu, -dhv, np.ones_like(dhu)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return (0.5 * n + 0.5).astype(np.float32)


def _smooth(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def zone_weights(points: np.ndarray, lm: Landmarks) -> dict:
    """{zone: (...,) float64 in [0, 1]} at rest-surface ``points (..., 3)``.

    Zones: ``lips``, ``cheek``, ``nose``, ``beard``, ``under_eye``, ``forehead`` and
    ``tzone`` (the oily T: forehead centre, nose, chin). Distances are in mask units.
    """
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    ax = abs(x)
    eye_x = float(abs(lm.eyes[:, 0]).mean())
    eye_z = float(lm.eyes[:, 2].mean())
    nos_z = float(lm.nostrils[:, 2].mean())
    mouth_z = float(lm.mouth[2])
    # Lips: a band round the mouth's opening, fuller below, tapering at the corners.
    d_mouth = distance_to(points, lm.mouth_rim)
    above = z > mouth_z
    band = np.where(above, 0.055, 0.075) * (1.0 - 0.6 * _smooth(0.5, 1.05, ax / lm.mouth_half_width))
    lips = 1.0 - _smooth(0.7 * band, band, d_mouth)
    # Cheeks: a soft disc below and inside the eye, on the cheekbone's front.
    cheek_c = np.array([eye_x * 1.05, (eye_z + nos_z) / 2 - 0.02])
    r2 = ((ax - cheek_c[0]) / 0.20) ** 2 + ((z - cheek_c[1]) / 0.17) ** 2
    cheek = np.exp(-r2 * 1.6)
    # Nose: the tip and the alae.
    tip = lm.nose_tip
    d_tip = np.sqrt((x - tip[0]) ** 2 + ((z - tip[2]) / 1.2) ** 2 + (y - tip[1]) ** 2)
    d_ala = np.min([np.linalg.norm(points - n, axis=-1) for n in lm.nostrils], axis=0)
    nose = np.maximum(np.exp(-(d_tip / 0.09) ** 2), 0.8 * np.exp(-(d_ala / 0.07) ** 2))
    # Under the eyes: a band below each opening's rim.
    d_eye = np.min([distance_to(points, rim) for rim in lm.eye_rims], axis=0)
    under_eye = (1.0 - _smooth(0.015, 0.08, d_eye)) * _smooth(eye_z + 0.01, eye_z - 0.05, z)
    # Beard: below the nostrils to the jaw, not the lips, fading out to the sides.
    beard = _smooth(nos_z - 0.02, nos_z - 0.10, z) * (1.0 - lips) * (1.0 - _smooth(0.34, 0.54, ax))
    forehead = _smooth(lm.brow_z - 0.02, lm.brow_z + 0.10, z)
    t_fore = forehead * (1.0 - _smooth(0.22, 0.42, ax))
    t_nose = _smooth(0.14, 0.07, ax) * _smooth(nos_z - 0.04, nos_z + 0.04, z) * _smooth(eye_z + 0.10, eye_z, z)
    t_chin = _smooth(mouth_z - 0.10, mouth_z - 0.18, z) * _smooth(0.24, 0.12, ax)
    tzone = np.clip(np.maximum.reduce([t_fore, t_nose, t_chin]), 0.0, 1.0)
    return {"lips": lips, "cheek": cheek * (1.0 - lips), "nose": nose * (1.0 - lips), "beard": beard,
            "under_eye": under_eye, "forehead": forehead, "tzone": tzone}


def _albedo(grid: SurfaceGrid, zones: dict, seed: int) -> np.ndarray:
    h, w = grid.shape
    rgb = np.broadcast_to(np.asarray(BASE_ALBEDO, np.float64), (h, w, 3)).copy()
    for name, tint in ZONE_TINTS.items():
        wgt = zones[name][..., None]
        rgb *= 1.0 + wgt * (np.asarray(tint) - 1.0)
    lips = zones["lips"][..., None]
    rgb = rgb * (1.0 - lips) + np.asarray(LIP_ALBEDO) * lips
    # Mottle: melanin (all channels) and haemoglobin (red against green and blue).
    tu, tv = grid.texel_size()
    feature = MOTTLE[1] / float(np.mean(np.concatenate([tu.ravel(), tv.ravel()])))
    mel = periodic_noise((h, w), feature, seed)
    hem = periodic_noise((h, w), feature * 0.6, seed + 1)
    amp = MOTTLE[0]
    rgb *= (1.0 + amp * mel)[..., None]
    rgb *= (1.0 + 0.5 * amp * hem[..., None] * np.array([1.0, -0.6, -0.6]))
    return np.clip(rgb, 0.01, 0.95).astype(np.float32)


def _pore_tile(size: int, seed: int, flip_v: bool) -> np.ndarray:
    """A periodic field of pores (Gaussian dimples at jittered sites) plus fine relief."""
    rng = np.random.default_rng(seed)
    texel = PORE_TILE_SIZE / size
    n = int(round(PORE_TILE_SIZE / PORE_SPACING))
    cells = (np.arange(n) + 0.5) / n
    cy, cx = np.meshgrid(cells, cells, indexing="ij")
    jitter = rng.uniform(-0.4, 0.4, (2, n, n)) / n
    sites = ((np.stack([cy, cx]) + jitter) % 1.0 * size).astype(int).reshape(2, -1)
    impulses = np.zeros((size, size))
    np.add.at(impulses, (sites[0], sites[1]), -rng.uniform(0.5, 1.0, sites.shape[1]))
    sigma = 0.18 * PORE_SPACING / texel
    ky = np.fft.fftfreq(size)[:, None]
    kx = np.fft.rfftfreq(size)[None, :]
    blur = np.exp(-2.0 * (np.pi * sigma) ** 2 * (kx**2 + ky**2))
    pores = np.fft.irfft2(np.fft.rfft2(impulses) * blur, s=(size, size))
    relief = periodic_noise((size, size), 1.2, seed + 7)
    hgt = pores / (abs(pores).max() or 1.0) + 0.15 * relief / abs(relief).max()
    # Scale heights so the steepest slope tilts the normal by PORE_TILT.
    g = np.hypot(np.roll(hgt, -1, 1) - np.roll(hgt, 1, 1), np.roll(hgt, -1, 0) - np.roll(hgt, 1, 0)) / (2 * texel)
    hgt *= np.tan(PORE_TILT) / (np.percentile(g, 99.5) or 1.0)
    return height_to_normal(hgt, texel, texel, flip_v)


def skin_maps(mask, size: int = MAP_SIZE, pore_tile: int = PORE_TILE, seed: int = 1, flip_v: bool = False) -> SkinMaps:
    """The film skin's maps for ``mask`` (see the module's notes).

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
    size : int
        Texels a side of the albedo and oil maps.
    pore_tile : int
        Texels a side of the pore tile.
    seed : int
        The noise's seed (the same seed makes the same skin).
    flip_v : bool
        Whether the renderer's tangent frame runs against +v (:mod:`.film` says).
    """
    grid = surface_grid(mask, size)
    lm = landmarks(mask, grid)
    zones = zone_weights(grid.points, lm)
    albedo = _albedo(grid, zones, seed)
    oil = np.clip(0.25 + 0.75 * zones["tzone"] - 0.15 * zones["cheek"], 0.0, 1.0).astype(np.float32)
    tu, tv = grid.texel_size()
    extent_u, extent_v = float(np.median(tu)) * size, float(np.median(tv)) * size
    repeat = (max(1, round(extent_u / PORE_TILE_SIZE)), max(1, round(extent_v / PORE_TILE_SIZE)))
    return SkinMaps(albedo, oil, _pore_tile(pore_tile, seed, flip_v), repeat,
                    {k: v.astype(np.float32) for k, v in zones.items()})


def cached_skin_maps(mask, size: int = MAP_SIZE, pore_tile: int = PORE_TILE, seed: int = 1,
                     flip_v: bool = False) -> SkinMaps:
    """:func:`skin_maps`, made once per mask and kept (:func:`.map_cache.cached_arrays`)."""
    from .map_cache import cached_arrays

    def make():
        m = skin_maps(mask, size, pore_tile, seed, flip_v)
        return {"albedo": m.albedo, "oil": m.oil, "pores": m.pores, "repeat": np.array(m.pore_repeat),
                **{f"zone_{k}": v for k, v in m.zones.items()}}

    key = (mask, size, pore_tile, seed, flip_v, BASE_ALBEDO, LIP_ALBEDO, ZONE_TINTS, MOTTLE, PORE_TILT)
    a = cached_arrays("skin_maps", key, make)
    zones = {k[5:]: v for k, v in a.items() if k.startswith("zone_")}
    return SkinMaps(a["albedo"], a["oil"], a["pores"], tuple(int(r) for r in a["repeat"]), zones)
