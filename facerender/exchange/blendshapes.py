"""Blendshapes with in-betweens: one zipper's shapes at the FACS A-E levels, and their blend.

The rig is not linear in a zipper's length (an affector pulls only between its lmin and
lmax, SPEC.md section 4), so one target at full length, scaled, misses the face in
between. A blendshape here holds the exact shape at each intensity level
(:data:`LEVELS`, the A-E fractions of zipmax that :mod:`facerender.muscles.facs` uses);
at a weight between two levels the shape is the linear mix of those two (below A: of
the rest and A). That is UsdSkel's rule for in-betweens (UsdSkelBlendShape, "Inbetween
shapes"), and :func:`level_mix` gives the glTF morph weights that make a plain linear
blend of the level targets do the same.

>>> [round(float(w), 3) for w in level_mix(0.7, LEVELS)]
[0.0, 0.0, 0.5, 0.5, 0.0]
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..muscles.facs import INTENSITY
from .asset import Blendshape

__all__ = ["LEVEL_NAMES", "LEVELS", "MOVE_TOL", "NORMAL_TOL", "level_mix", "make_blendshape", "blend_points", "blend_normals"]

LEVEL_NAMES = ("A", "B", "C", "D", "E")
#: (0.15, 0.30, 0.55, 0.85, 1.0): a zipper's length / zipmax at each FACS intensity.
LEVELS = tuple(INTENSITY[c] for c in LEVEL_NAMES)

#: A vertex moves under a blendshape when some level moves it farther than this (mask
#: units; float32 positions near 1 resolve 6e-8) or turns its normal by more than
#: NORMAL_TOL (float32 evaluation leaves ~1e-6 of noise there): the others are left out.
MOVE_TOL = 1e-6
NORMAL_TOL = 1e-4


def level_mix(t: float, weights=LEVELS) -> np.ndarray:
    """(L,) float64: how much of each level's shape the weight ``t`` takes.

    Piecewise linear between neighbouring levels, the rest (weight 0) counting as a level
    with no shape; the values sum to ``t / weights[0]`` below the first level and to 1
    above it. ``t`` is clamped to [0, 1].

    >>> level_mix(0.15, LEVELS).tolist()
    [1.0, 0.0, 0.0, 0.0, 0.0]
    >>> level_mix(1.0, LEVELS).tolist()
    [0.0, 0.0, 0.0, 0.0, 1.0]
    """
    w = np.asarray(weights, dtype=np.float64)
    t = min(max(float(t), 0.0), 1.0)
    out = np.zeros(len(w))
    knots = np.concatenate([[0.0], w])
    i = int(np.clip(np.searchsorted(knots, t, side="left"), 1, len(w)))
    f = (t - knots[i - 1]) / (knots[i] - knots[i - 1])
    out[i - 1] = f
    if i >= 2:
        out[i - 2] = 1.0 - f
    return out


def make_blendshape(name: str, part: str, rest: tuple, levels: list, weights=LEVELS,
                    level_names=LEVEL_NAMES) -> Blendshape | None:
    """The blendshape of one part from its exact shapes at each level.

    Parameters
    ----------
    rest : (positions (N, 3), normals (N, 3))
        The part at rest.
    levels : list of (positions (N, 3), normals (N, 3))
        The part at each weight of ``weights``.

    Returns
    -------
    Blendshape or None
        None when no level moves a vertex more than :data:`MOVE_TOL` nor turns a normal
        more than :data:`NORMAL_TOL` (the zipper does not touch this part).
    """
    p0 = np.asarray(rest[0], dtype=np.float64)
    n0 = np.asarray(rest[1], dtype=np.float64)
    dp = np.stack([np.asarray(p, dtype=np.float64) - p0 for p, _ in levels])
    dn = np.stack([np.asarray(n, dtype=np.float64) - n0 for _, n in levels])
    moves = (np.linalg.norm(dp, axis=2) > MOVE_TOL) | (np.linalg.norm(dn, axis=2) > NORMAL_TOL)
    moved = np.flatnonzero(moves.any(axis=0))
    if not len(moved):
        return None
    return Blendshape(name, part, tuple(weights), tuple(level_names), moved.astype(np.int32),
                      dp[:, moved], dn[:, moved])


def _accumulate(base: np.ndarray, shapes, weights: Mapping, attr: str) -> np.ndarray:
    out = np.array(base, dtype=np.float64)
    for shape in shapes:
        t = float(weights.get(shape.name, 0.0))
        if t == 0.0:
            continue
        mix = level_mix(t, shape.weights)
        out[shape.indices] += np.tensordot(mix, getattr(shape, attr).astype(np.float64), axes=1)
    return out


def blend_points(rest_positions: np.ndarray, shapes, weights: Mapping) -> np.ndarray:
    """(N, 3) float64: a part's points under the linear blend of its ``shapes``.

    ``weights`` maps a blendshape name to its weight in [0, 1] (missing: 0). This is what
    UsdSkel computes from the exported in-betweens, and what a glTF viewer computes from
    the morph weights :func:`level_mix` gives.
    """
    return _accumulate(rest_positions, shapes, weights, "offsets")


def blend_normals(rest_normals: np.ndarray, shapes, weights: Mapping) -> np.ndarray:
    """(N, 3) float64: the blended normals, renormalised."""
    n = _accumulate(rest_normals, shapes, weights, "normal_offsets")
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)
