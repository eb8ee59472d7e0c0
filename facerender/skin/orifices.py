"""What sits behind the orifices: the eye globes, and the rims the mouth and nostrils hang on.

The mask is a shell (thesis section 4.2), so through its mouth and nostrils one would see
whatever lies behind the head. The eyes get globes (a thesis shortcoming we fix), computed
from the rest mask; they do not stretch with the skin. The other openings get a dark cup
each, hung from the posed rim every frame (:mod:`facerender.face.parts.cavities`).
"""

from __future__ import annotations

import numpy as np

from .patch import EyeGlobe, SplinePatch, TrimCurve
from .tessellate import surface_basis
from .trim import curve_points

__all__ = ["rim_points", "seat_eyes"]


def rim_points(patch: SplinePatch, hole: TrimCurve, count: int = 64) -> np.ndarray:
    """(count, 3) float64: the rest surface along ``hole``'s trimming curve."""
    uv = curve_points(hole.points, np.linspace(0, 1, count, endpoint=False), hole.order)
    B, _, _ = surface_basis(patch, uv)
    return B @ patch.control_points.reshape(-1, 3)


def seat_eyes(patch: SplinePatch, depth_clearance: float = 0.006, margin: float = 1.3) -> tuple:
    """Eye globes seated behind the eye openings (holes named ``eye*``) of ``patch``.

    Each globe is centred (in x and z) on its opening's rim, sized to ``margin`` times the
    rim's radius, and set back so the rim lies ``depth_clearance`` in front of the sphere:
    the lids then cover the globe's edge and never cut through it.
    """
    eyes = []
    for hole in patch.holes:
        if not hole.name.startswith("eye"):
            continue
        rim = rim_points(patch, hole)
        cx, cz = rim[:, 0].mean(), rim[:, 2].mean()
        rho = np.hypot(rim[:, 0] - cx, rim[:, 2] - cz)
        radius = margin * rho.max()
        # a rim point rho from the axis must be radius + clearance from the centre
        cy = np.max(rim[:, 1] + np.sqrt(np.maximum((radius + depth_clearance) ** 2 - rho**2, 0.0)))
        eyes.append(EyeGlobe(hole.name, np.array([cx, cy, cz]), float(radius)))
    return tuple(eyes)

