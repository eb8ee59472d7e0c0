"""What sits behind the orifices: eye globes, and dark backings for the mouth and nostrils.

The mask is a shell (thesis section 4.2), so through its mouth and nostrils one would see
whatever lies behind the head. The eyes get globes (a thesis shortcoming we fix); the other
openings get a dark card each, set just behind their rim, standing in for the cavity.
Both are separate objects computed from the rest mask and do not stretch with the skin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .patch import EyeGlobe, SplinePatch, TrimCurve
from .tessellate import surface_basis
from .trim import curve_points

__all__ = ["Backing", "rim_points", "seat_eyes", "orifice_backings"]


@dataclass(frozen=True)
class Backing:
    """A dark card behind an opening: centre (3,), half extents in x and z, mask units."""

    name: str
    center: np.ndarray
    half_size: tuple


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


def orifice_backings(patch: SplinePatch, depth: float = 0.03, grow: float = 1.3) -> tuple:
    """A :class:`Backing` behind every opening that is not an eye.

    The card stands ``depth`` behind the rim's deepest point, facing the camera (-y), and
    ``grow`` times the rim's extent, so it still covers the opening when the lips move.
    """
    out = []
    for hole in patch.holes:
        if hole.name.startswith("eye"):
            continue
        rim = rim_points(patch, hole)
        lo, hi = rim.min(axis=0), rim.max(axis=0)
        # behind the deepest rim point, and behind the skin the grown card spans
        d = depth if not hole.name.startswith("mouth") else depth + 0.10
        center = np.array([(lo[0] + hi[0]) / 2, hi[1] + d, (lo[2] + hi[2]) / 2])
        half = (grow * (hi[0] - lo[0]) / 2, grow * (hi[2] - lo[2]) / 2 + depth)
        out.append(Backing(hole.name, center, half))
    return tuple(out)
