"""Wrinkles the Action Units make: normal maps in (u, v), blended per frame by the zippers.

FACS describes each AU by its appearance changes (Ekman, Friesen & Hager 2002, the FACS
manual): the furrows it deepens and the bulges it raises. The mask's relief moves with the
muscles (thesis ch. 5), but fine lines are far below its 12 x 16 control grid, so they
are painted here as height fields on the rest face (in object space, placed from the
mask's own landmarks, :mod:`.surface_grid`) and blended in frame by frame:

==========  ===============================================================
AU          appearance change painted
==========  ===============================================================
AU1         horizontal forehead lines, central (the frontalis' medial part)
AU2         horizontal forehead lines, lateral, arching down to the sides
AU4         vertical glabellar lines between the brows, the nose-root bulge
AU6         crow's feet fanning from the outer eye corner, the lower-lid furrow
AU9         horizontal creases across the root of the nose
AU11/AU12   the nasolabial fold, from the nose wing past the mouth corner
AU17        the chin boss' dimpling (peau d'orange) and the mentolabial furrow
==========  ===============================================================

A wrinkle's weight is its AU's intensity ``z / zipmax`` on its side, eased in
(``smoothstep``: wrinkles show once the muscle really pulls); a wrinkle made by two AUs
(the fold: 11 or 12) takes the stronger. AUs the rig lacks are skipped (the maps are keyed
by AU name, so an AU that arrives later wrinkles as soon as its folder is in the rig).
Per frame only the weights change: the total height gradient is ``sum_k w_k grad h_k``
over each wrinkle's bounding box, normalised into a tangent-space normal map
(:meth:`WrinkleMaps.normal_map`).

Notes
-----
==============  =====================================================
quantity        unit / range
==============  =====================================================
heights         mask units (negative: a furrow), on the rest surface
weights         [0, 1] per wrinkle
normal map      (H, W, 3) float32, ``n / 2 + 1/2``; flat is (0.5, 0.5, 1)
==============  =====================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .surface_grid import Landmarks, SurfaceGrid, landmarks, surface_grid

__all__ = ["Wrinkle", "WrinkleMaps", "WRINKLES", "WRINKLE_MAP_SIZE", "wrinkle_weight"]

#: Texels a side of the wrinkle maps (forehead lines ~30 texels apart, crow's feet ~8).
WRINKLE_MAP_SIZE = 1024
#: Heights below this (mask units) are outside a wrinkle's box.
_SUPPORT = 1e-6


def _smooth(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def _groove(d, width):
    """A furrow's cross-section: -1 at its floor, 0 away from it (Gaussian)."""
    return -np.exp(-(d / width) ** 2)


def _side_mask(x, side):
    """Soft half of the face: side 0 the left (+x), 1 the right, None both."""
    if side is None:
        return np.ones_like(x)
    s = 1.0 if side == 0 else -1.0
    return _smooth(-0.02, 0.02, s * x)


# -- the height fields -----------------------------------------------------------------
# Each takes the rest points (..., 3) and the landmarks and returns heights (mask units).

def _forehead_lines(p, lm, lateral: bool):
    x, z = p[..., 0], p[..., 2]
    ax = abs(x)
    eye_x = float(abs(lm.eyes[:, 0]).mean())
    if lateral:  # AU2: the outer forehead, arching down toward the temples
        region = _smooth(0.10, 0.22, ax) * (1.0 - _smooth(eye_x + 0.12, eye_x + 0.25, ax))
        arch = -0.10 * ((ax - 0.12) / 0.4) ** 2
    else:  # AU1: the centre, lines curving up a little in the middle
        region = 1.0 - _smooth(0.16, 0.30, ax)
        arch = 0.025 * (1.0 - (ax / 0.3) ** 2)
    h = np.zeros_like(x)
    for k in range(5):
        zk = lm.brow_z + 0.07 + 0.062 * k + arch
        h += (1.0 - 0.12 * k) * _groove(z - zk, 0.009)
    fade = _smooth(lm.brow_z + 0.02, lm.brow_z + 0.06, z) * (1.0 - _smooth(lm.brow_z + 0.30, lm.brow_z + 0.40, z))
    return 0.0035 * h * region * fade


def _glabella(p, lm):
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    eye_z = float(lm.eyes[:, 2].mean())
    vertical = np.zeros_like(x)
    for xk, depth in ((0.035, 1.0), (0.075, 0.6)):
        vertical += depth * _groove(abs(x) - xk, 0.006)
    span = _smooth(eye_z + 0.03, eye_z + 0.07, z) * (1.0 - _smooth(lm.brow_z + 0.02, lm.brow_z + 0.09, z))
    bulge = np.exp(-(x / 0.07) ** 2 - ((z - (eye_z + 0.01)) / 0.035) ** 2)
    creases = _groove(z - (eye_z + 0.005), 0.005) * (1.0 - _smooth(0.04, 0.08, abs(x)))
    return 0.004 * vertical * span + 0.006 * bulge + 0.002 * creases


def _crows_feet(p, lm, side):
    x, z = p[..., 0], p[..., 2]
    s = 1.0 if side == 0 else -1.0
    rim = lm.eye_rims[0 if side == 0 else 1]
    corner = rim[np.argmax(s * rim[:, 0])]
    dx, dz = s * (x - corner[0]), z - corner[2]
    r = np.hypot(dx, dz)
    theta = np.arctan2(dz, np.maximum(dx, 1e-9))
    h = np.zeros_like(x)
    for k, ang in enumerate(np.radians([-38, -22, -8, 6, 20, 34])):
        d = r * np.sin(theta - ang)  # distance from the ray
        along = r * np.cos(theta - ang)
        h += _groove(d, 0.0045) * _smooth(0.015, 0.035, along) * (1.0 - _smooth(0.07 + 0.01 * (k % 2), 0.12, along))
    h *= dx > 0
    eye_z = float(rim[:, 2].mean())
    furrow = _groove(z - (rim[:, 2].min() - 0.035), 0.008)
    furrow *= np.exp(-((x - rim[:, 0].mean()) / 0.08) ** 2) * (z < eye_z)
    return 0.003 * h + 0.003 * furrow


def _nose_root(p, lm):
    x, z = p[..., 0], p[..., 2]
    eye_z = float(lm.eyes[:, 2].mean())
    h = np.zeros_like(x)
    for k in range(4):
        zk = eye_z - 0.03 - 0.028 * k
        h += _groove(z - zk - 0.01 * (x / 0.08) ** 2, 0.006)
    region = 1.0 - _smooth(0.06, 0.11, abs(x))
    side = _groove(abs(x) - 0.07 + 0.4 * (z - (eye_z - 0.1)), 0.008) * _smooth(eye_z - 0.2, eye_z - 0.12, z) \
        * (1.0 - _smooth(eye_z - 0.06, eye_z - 0.02, z))
    return 0.003 * h * region + 0.0025 * side


def _nasolabial(p, lm, side):
    x, z = p[..., 0], p[..., 2]
    s = 1.0 if side == 0 else -1.0
    n = lm.nostrils[0 if side == 0 else 1]
    a = np.array([abs(n[0]) + 0.05, n[2] + 0.03])
    c = np.array([lm.mouth_half_width + 0.07, lm.mouth[2] - 0.09])
    b = np.array([c[0] + 0.02, (a[1] + c[1]) / 2 + 0.04])
    t = np.linspace(0, 1, 64)[:, None]
    curve = (1 - t) ** 2 * a + 2 * (1 - t) * t * b + t**2 * c
    q = np.stack([s * x, z], axis=-1)
    d2 = ((q[..., None, :] - curve) ** 2).sum(-1)
    i = np.argmin(d2, axis=-1)
    d = np.sqrt(np.take_along_axis(d2, i[..., None], -1)[..., 0])
    depth = _smooth(0.0, 0.15, t[i, 0]) * (1.0 - 0.6 * t[i, 0])
    outside = s * x > curve[i, 0]  # the cheek side of the fold bulges
    h = depth * (_groove(d, 0.012) + 0.6 * outside * np.exp(-((d - 0.03) / 0.02) ** 2))
    return 0.008 * h * (s * x > 0)


def _chin(p, lm):
    x, z = p[..., 0], p[..., 2]
    boss = np.exp(-(x / 0.13) ** 2 - ((z - (lm.mouth[2] + lm.chin_z) / 2 - 0.02) / 0.09) ** 2)
    rng = np.random.default_rng(17)
    pits = np.zeros_like(x)
    for cx, cz in rng.uniform([-0.15, lm.mouth[2] - 0.28], [0.15, lm.mouth[2] - 0.08], (70, 2)):
        pits += _groove(np.hypot(x - cx, z - cz), 0.011)
    furrow = _groove(z - (lm.mouth[2] - 0.085) - 0.25 * x**2, 0.012) * (1.0 - _smooth(0.12, 0.22, abs(x)))
    return 0.0025 * pits * boss + 0.004 * furrow


@dataclass(frozen=True)
class Wrinkle:
    """One wrinkle: the AUs that make it, its side (0 left, 1 right, None medial) and its
    height field ``height(points, landmarks) -> heights`` (mask units)."""

    name: str
    aus: tuple
    side: int | None
    height: object


def _both(name, aus, fn):
    return [Wrinkle(f"{name}_l", aus, 0, fn(0)), Wrinkle(f"{name}_r", aus, 1, fn(1))]


#: Every wrinkle the film skin knows (per side where the AU has sides).
WRINKLES = (
    *_both("forehead_central", ("AU1",), lambda s: lambda p, lm: _forehead_lines(p, lm, False) * _side_mask(p[..., 0], s)),
    *_both("forehead_lateral", ("AU2",), lambda s: lambda p, lm: _forehead_lines(p, lm, True) * _side_mask(p[..., 0], s)),
    *_both("glabella", ("AU4",), lambda s: lambda p, lm: _glabella(p, lm) * _side_mask(p[..., 0], s)),
    *_both("crows_feet", ("AU6",), lambda s: lambda p, lm: _crows_feet(p, lm, s)),
    *_both("nose_root", ("AU9",), lambda s: lambda p, lm: _nose_root(p, lm) * _side_mask(p[..., 0], s)),
    *_both("nasolabial", ("AU11", "AU12"), lambda s: lambda p, lm: _nasolabial(p, lm, s)),
    *_both("chin", ("AU17",), lambda s: lambda p, lm: _chin(p, lm) * _side_mask(p[..., 0], s)),
)


def _sides(rig) -> dict:
    """{AU name: [its sides]} from the rig's zipper keys."""
    out: dict = {}
    for au, side in rig.zipper_keys():
        out.setdefault(au, []).append(side)
    return out


def wrinkle_weight(wrinkle: Wrinkle, pose: dict, rig) -> float:
    """The wrinkle's weight in ``pose``: its strongest AU's eased intensity on its side.

    A MEDIAL AU (one zipper, side 0) drives both sides' wrinkles; AUs the rig lacks count 0.

    >>> from facerender.files.rig import load_rig
    >>> rig = load_rig()
    >>> w = WRINKLES[0]
    >>> wrinkle_weight(w, rig.rest_pose(), rig), wrinkle_weight(w, {("AU1", 0): rig.zipmax(("AU1", 0))}, rig)
    (0.0, 1.0)
    """
    best = 0.0
    keys = _sides(rig)
    for au in wrinkle.aus:
        sides = keys.get(au)
        if not sides:
            continue
        key = (au, wrinkle.side if wrinkle.side in sides else sides[0])
        zmax = rig.zipmax(key)
        f = float(pose.get(key, 0.0)) / zmax if zmax > 0 else 0.0
        best = max(best, float(_smooth(0.0, 1.0, f)))
    return best


#: Bumped when a height field above changes (the disk cache is keyed on it).
PAINT_VERSION = 1


def _paint(mask, wrinkles, size: int, flip_v: bool) -> dict:
    """Each wrinkle's height field and its gradient (mask units per mask unit along the
    tangent frame's s and t axes), cropped to the box where it is not zero."""
    grid = surface_grid(mask, size)
    lm = landmarks(mask, grid)
    tu, tv = grid.texel_size()
    out = {}
    for w in wrinkles:
        h = w.height(grid.points, lm)
        rows = np.flatnonzero(abs(h).max(axis=1) > _SUPPORT)
        cols = np.flatnonzero(abs(h).max(axis=0) > _SUPPORT)
        if not len(rows):
            continue
        r0, r1 = max(rows[0] - 1, 0), min(rows[-1] + 2, size)
        c0, c1 = max(cols[0] - 1, 0), min(cols[-1] + 2, size)
        r, c = slice(r0, r1), slice(c0, c1)
        out[f"box_{w.name}"] = np.array([r0, r1, c0, c1])
        out[f"gs_{w.name}"] = (np.gradient(h, axis=1)[r, c] / tu[r, c]).astype(np.float32)
        out[f"gt_{w.name}"] = (np.gradient(h, axis=0)[r, c] / tv[r, c] * (-1.0 if flip_v else 1.0)).astype(np.float32)
        out[f"h_{w.name}"] = h[r, c].astype(np.float32)
    return out


class WrinkleMaps:
    """The wrinkles of one mask and rig, ready to blend (built once, at load).

    Parameters
    ----------
    rig : facerender.muscles.Rig
        Its mask is painted; wrinkles whose AUs it lacks are left out.
    size : int
        Texels a side.
    flip_v : bool
        The renderer's tangent frame runs against +v (:mod:`.film`).
    """

    def __init__(self, rig, size: int = WRINKLE_MAP_SIZE, flip_v: bool = False):
        from .map_cache import cached_arrays

        self.rig = rig
        self.size = size
        names = set(_sides(rig))
        self.wrinkles = tuple(w for w in WRINKLES if any(a in names for a in w.aus))
        wanted = tuple(w.name for w in self.wrinkles)
        arrays = cached_arrays("wrinkles", (rig.mask, size, flip_v, wanted, PAINT_VERSION),
                               lambda: _paint(rig.mask, self.wrinkles, size, flip_v))
        self._boxes, self._heights = [], []  # per wrinkle: (rows, cols, ...) or None
        for w in self.wrinkles:
            if f"box_{w.name}" not in arrays:
                self._boxes.append(None)
                self._heights.append(None)
                continue
            r0, r1, c0, c1 = (int(i) for i in arrays[f"box_{w.name}"])
            r, c = slice(r0, r1), slice(c0, c1)
            self._boxes.append((r, c, arrays[f"gs_{w.name}"], arrays[f"gt_{w.name}"]))
            self._heights.append((r, c, arrays[f"h_{w.name}"]))
        self._last = None

    def weights(self, pose: dict) -> np.ndarray:
        """(n_wrinkles,) float64: every wrinkle's weight in ``pose``."""
        return np.array([wrinkle_weight(w, pose, self.rig) for w in self.wrinkles])

    def height(self, pose: dict) -> np.ndarray:
        """(size, size) float32 mask units: the blended height field of ``pose``."""
        out = np.zeros((self.size, self.size), np.float32)
        for wgt, hb in zip(self.weights(pose), self._heights):
            if wgt > 0 and hb is not None:
                r, c, h = hb
                out[r, c] += np.float32(wgt) * h
        return out

    def normal_map(self, pose: dict) -> tuple[np.ndarray, bool]:
        """(the (size, size, 3) float32 normal map of ``pose``, whether it changed since
        the last call). A pose with every wrinkle at 0 gives the flat map exactly."""
        w = self.weights(pose)
        if self._last is not None and np.array_equal(w, self._last[0]):
            return self._last[1], False
        gs = np.zeros((self.size, self.size), np.float32)
        gt = np.zeros_like(gs)
        for wgt, box in zip(w, self._boxes):
            if wgt > 0 and box is not None:
                r, c, bs, bt = box
                gs[r, c] += np.float32(wgt) * bs
                gt[r, c] += np.float32(wgt) * bt
        n = np.stack([-gs, -gt, np.ones_like(gs)], axis=-1)
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        img = np.ascontiguousarray(0.5 * n + 0.5, np.float32)
        self._last = (w, img)
        return img, True
