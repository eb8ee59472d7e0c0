"""Facial types: re-proportion a mask while every control point keeps its role.

Thesis section 4.4, step III: the *conformation* parameters (eye separation, nose length,
forehead width ...) are chosen when modelling the face and define its neutral state; the
*expression* parameters (the AUs) then work on every such face. A conformation here is a
smooth, monotone re-mapping of the control points by the rows and columns they play
(table 4.15): the grid keeps its adjacencies, its left-right order and its top-down
order, its ties and its symmetry, so the same AU files move every facial type.

Notes
-----
Every parameter is a factor; 1.0 leaves the mask as it is.

=================  ==============================================  ===========
parameter          what it scales                                  sane range
=================  ==============================================  ===========
eye_separation     distance between the eye regions (columns       0.8 .. 1.25
                   9-12 and 3-6, rows 2-6)
nose_length        the span from the nose root (row 4) to the      0.8 .. 1.25
                   base of the nose (row 8); the mouth and chin
                   follow
forehead_height    rows 0-2 above the brow line (row 3)            0.7 .. 1.4
face_width         every x                                         0.85 .. 1.2
chin               row 11 below the lower lip (row 10), and its    0.7 .. 1.4
                   forward jut
cheekbones         prominence of the cheekbones (rows 5-7,         0.5 .. 2.0
                   columns 11-13 and 2-4)
jaw_width          x of the jaw (rows 9-11) outside the mouth      0.8 .. 1.2
=================  ==============================================  ===========
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from .patch import SplinePatch, enforce_ties

__all__ = ["Conformation", "conform", "RANGES"]

#: Allowed range of each factor; outside it the grid's order could fold.
RANGES = {
    "eye_separation": (0.8, 1.25),
    "nose_length": (0.8, 1.25),
    "forehead_height": (0.7, 1.4),
    "face_width": (0.85, 1.2),
    "chin": (0.7, 1.4),
    "cheekbones": (0.5, 2.0),
    "jaw_width": (0.8, 1.2),
}


@dataclass(frozen=True)
class Conformation:
    """Conformation factors of a facial type (1.0 = unchanged)."""

    eye_separation: float = 1.0
    nose_length: float = 1.0
    forehead_height: float = 1.0
    face_width: float = 1.0
    chin: float = 1.0
    cheekbones: float = 1.0
    jaw_width: float = 1.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            lo, hi = RANGES[f.name]
            if not (lo <= value <= hi):
                raise ValueError(f"{f.name} must be in [{lo}, {hi}], got {value}")


def _side_weight(cols: np.ndarray, per_left_col: dict, C: int) -> np.ndarray:
    """Weights per column from a table of the left columns, mirrored to the right."""
    w = np.zeros(C)
    for c in range(C):
        k = c if c >= C // 2 else C - 1 - c
        w[c] = per_left_col.get(k, 0.0)
    return w[cols]


def conform(patch: SplinePatch, conformation: Conformation) -> SplinePatch:
    """Re-proportion ``patch``; eye globes are re-seated behind the moved openings.

    Parameters
    ----------
    patch : SplinePatch
        A 12 x 16 mask laid out as table 4.15.
    conformation : Conformation

    Returns
    -------
    SplinePatch
        Same knots, trimming curves (parameter space) and ties; new control points and eyes.
    """
    from .orifices import seat_eyes

    R, C = patch.shape
    if (R, C) != (12, 16):
        raise ValueError(f"conformation needs the 12 x 16 face grid, got {R} x {C}")
    k = conformation
    P = patch.control_points.copy()
    rows = np.arange(R)[:, None] * np.ones((1, C), int)
    cols = np.ones((R, 1), int) * np.arange(C)[None, :]
    sign = np.where(cols >= C // 2, 1.0, -1.0)

    # Forehead: rows 0-2 stretch about the brow line (row 3, per column).
    z3 = P[3, :, 2][None, :]
    top = rows <= 2
    P[..., 2] = np.where(top, z3 + (P[..., 2] - z3) * k.forehead_height, P[..., 2])

    # Nose length: rows 5-8 stretch about the nose root (row 4); rows 9-11 move with row 8.
    z4 = P[4, :, 2][None, :]
    z8_old = P[8, :, 2][None, :].copy()
    mid = (rows >= 5) & (rows <= 8)
    P[..., 2] = np.where(mid, z4 + (P[..., 2] - z4) * k.nose_length, P[..., 2])
    shift = P[8, :, 2][None, :] - z8_old
    P[..., 2] = np.where(rows >= 9, P[..., 2] + shift, P[..., 2])

    # Chin: row 11 stretches below the lower lip (row 10) and juts forward with it.
    z10 = P[10, :, 2][None, :]
    P[11, :, 2] = (z10 + (P[11:12, :, 2] - z10) * k.chin)[0]
    P[11, :, 1] -= 0.08 * (k.chin - 1.0) * _side_weight(np.arange(C), {8: 1, 9: 1, 10: 0.7, 11: 0.4}, C)

    # Eye separation: the eye regions slide outward, fading toward the midline and sides.
    col_w = _side_weight(cols, {8: 0.25, 9: 0.8, 10: 1.0, 11: 1.0, 12: 0.9, 13: 0.6, 14: 0.3, 15: 0.1}, C)
    row_w = np.interp(rows, [0, 1, 2, 6, 7, 8, 11], [0.2, 0.5, 1.0, 1.0, 0.5, 0.2, 0.0])
    eye_x = 0.30  # the eye centre's x on the default mask
    P[..., 0] += sign * eye_x * (k.eye_separation - 1.0) * col_w * row_w

    # Cheekbones: forward and a little out.
    cheek = _side_weight(cols, {11: 0.8, 12: 1.0, 13: 0.7}, C) * np.isin(rows, (5, 6, 7)) * np.where(rows == 6, 1.0, 0.6)
    P[..., 1] -= 0.05 * (k.cheekbones - 1.0) * cheek
    P[..., 0] += sign * 0.02 * (k.cheekbones - 1.0) * cheek

    # Jaw width: rows 9-11 outside the lip corners (columns 12-15 and 0-3).
    jaw = _side_weight(cols, {12: 0.5, 13: 0.8, 14: 1.0, 15: 1.0}, C) * np.interp(rows, [8, 9, 11], [0, 0.6, 1.0])
    P[..., 0] *= 1.0 + (k.jaw_width - 1.0) * jaw

    # Face width last: everything.
    P[..., 0] *= k.face_width

    out = replace(patch, control_points=enforce_ties(P, patch.ties), name=f"{patch.name}-conformed")
    return replace(out, eyes=seat_eyes(out)) if patch.eyes else out
