"""The spline patch: a bicubic B-spline control grid with ties, trimming curves and eyes.

Mirrors the thesis' ``SplinePatch`` / ``ControlPt`` / ``Hole`` structures (Appendix A.1)
as frozen values; bulk geometry is numpy arrays.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
control_points         mask units; x = face's left (+x), y = depth (+y into the
                       head), z = up (SPEC.md section 2)
(row, col) indices     row 0 hairline .. R-1 chin; column c mirrors C-1-c;
                       the face's left (+x) is columns C/2 .. C-1
(u, v) parameters      u across the columns, v down the rows, both in [0, 1]
=====================  =======================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["TrimCurve", "EyeGlobe", "SplinePatch"]


@dataclass(frozen=True)
class TrimCurve:
    """A closed (periodic) B-spline curve in parameter space that cuts one orifice.

    Attributes
    ----------
    name : str
        ``eye_l``, ``eye_r``, ``nostril_l``, ``nostril_r`` or ``mouth`` for the default mask.
    points : (K, 2) float64
        Control polygon in (u, v); the curve is the uniform periodic B-spline of
        ``order`` over it (order 4 = cubic, 2 = linear).
    order : int
    """

    name: str
    points: np.ndarray
    order: int = 4


@dataclass(frozen=True)
class EyeGlobe:
    """A sphere seated behind an eye opening; a separate object that does not stretch."""

    name: str
    center: np.ndarray  # (3,) float64, mask units
    radius: float


@dataclass(frozen=True)
class SplinePatch:
    """A bicubic B-spline patch molded into a mask.

    Attributes
    ----------
    name : str
    control_points : (R, C, 3) float64
    u_knots : (C + 4,) float64
        Knot vector across the columns (cubic: order 4), non-decreasing, in [0, 1].
    v_knots : (R + 4,) float64
        Knot vector down the rows.
    ties : tuple of ((r, c), (r2, c2))
        Doubled control points: (r, c) is tied to (r2, c2) and stays coincident with it
        under every deformation (``ControlPt.shared`` / ``tie``).
    holes : tuple of TrimCurve
    eyes : tuple of EyeGlobe
    """

    name: str
    control_points: np.ndarray
    u_knots: np.ndarray
    v_knots: np.ndarray
    ties: tuple = ()
    holes: tuple = ()
    eyes: tuple = ()
    comments: tuple = field(default=(), compare=False)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) of the control grid."""
        return self.control_points.shape[:2]

    def with_points(self, control_points: np.ndarray) -> "SplinePatch":
        """The same patch with other control point positions (ties enforced)."""
        from dataclasses import replace

        return replace(self, control_points=enforce_ties(control_points, self.ties))


def enforce_ties(control_points: np.ndarray, ties) -> np.ndarray:
    """Copy each tied point's twin onto it, so doubled points stay coincident.

    Parameters
    ----------
    control_points : (R, C, 3) float64
    ties : iterable of ((r, c), (r2, c2))
        (r, c) follows (r2, c2).

    Returns
    -------
    (R, C, 3) float64
        A new array.
    """
    out = np.array(control_points, dtype=np.float64, copy=True)
    for (r, c), (r2, c2) in ties:
        out[r, c] = out[r2, c2]
    return out
