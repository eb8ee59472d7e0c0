"""The spline-molder (thesis 4.3): reshape the mask's rest control points with the 3D cursor.

Pick the control point nearest the cursor ray ignoring depth; drag it in the plane
parallel to the view plane through it (its depth held); tied points move together.
Undo is the editor's (:mod:`.history`): a drag is one step.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
positions, rays        mask units, object space
=====================  =======================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..skin.patch import enforce_ties, tie_groups
from .view import constant_depth_point, ray_distances

__all__ = ["Molder", "Grab"]


@dataclass(frozen=True)
class Grab:
    """A control point held by a drag: where it was shown and what the rest points were."""

    index: tuple
    shown: np.ndarray
    rest: np.ndarray
    forward: np.ndarray


class Molder:
    """The mask's rest control points, molded.

    Parameters
    ----------
    patch : facerender.skin.SplinePatch
        The mask to mold; its control points are copied.

    Notes
    -----
    Positions on screen are the *posed* points (rest + muscle displacement). A drag moves
    the shown point to where the cursor ray meets the plane parallel to the view plane
    through it and moves the rest point by the same amount; muscle displacements do not
    depend on rest positions, so the two stay consistent.
    """

    def __init__(self, patch):
        self.patch = patch
        self.rest = np.array(patch.control_points, dtype=np.float64, copy=True)
        self.groups = tie_groups(patch.ties, self.rest.shape[:2])
        self.grab: Grab | None = None
        self.picked: tuple | None = None

    def group(self, index) -> tuple:
        """Every control point tied to ``index`` (it included): they move together."""
        return self.groups[tuple(index)]

    def pick(self, ray_origin, ray_direction, shown=None) -> tuple:
        """The control point nearest the cursor ray, ignoring depth (thesis 4.3).

        Parameters
        ----------
        ray_origin, ray_direction : (3,) float64
        shown : (R, C, 3) float64, optional
            The points as drawn (posed); default the rest points.

        Returns
        -------
        (row, col)
            Also kept as :attr:`picked`. Among equally near points (tied, coincident)
            the first in row-major order.
        """
        pts = self.rest if shown is None else np.asarray(shown, dtype=np.float64)
        dist = ray_distances(ray_origin, ray_direction, pts)
        if not np.isfinite(dist).any():
            raise InputError("no control point in front of the camera")
        r, c = np.unravel_index(int(np.argmin(dist)), dist.shape)
        self.picked = (int(r), int(c))
        return self.picked

    def begin_drag(self, index, view_forward, shown=None) -> None:
        """Grab ``index``; its depth along ``view_forward`` is held while dragging."""
        index = tuple(int(i) for i in index)
        pts = self.rest if shown is None else np.asarray(shown, dtype=np.float64)
        self.grab = Grab(index, pts[index].copy(), self.rest.copy(), np.asarray(view_forward, dtype=np.float64))
        self.picked = index

    def drag(self, ray_origin, ray_direction) -> np.ndarray:
        """Move the grabbed point (and its tied points) to the cursor ray at constant
        depth. Returns the new rest points (R, C, 3)."""
        g = self.grab
        if g is None:
            raise InputError("no control point is grabbed")
        target = constant_depth_point(g.shown, g.forward, ray_origin, ray_direction)
        rest = g.rest.copy()
        for r, c in self.group(g.index):
            rest[r, c] = g.rest[r, c] + (target - g.shown)
        self.rest = enforce_ties(rest, self.patch.ties)
        return self.rest

    def end_drag(self) -> None:
        self.grab = None

    @property
    def dragging(self) -> bool:
        return self.grab is not None

    def set_rest(self, points) -> None:
        """Mold to ``points`` (R, C, 3) of this grid (a loaded .spl, an undo step)."""
        points = np.asarray(points, dtype=np.float64)
        if points.shape != self.rest.shape:
            raise InputError(f"the mask's grid is {points.shape[:2]}, the rig's is {self.rest.shape[:2]}")
        if not np.all(np.isfinite(points)):
            raise InputError("control points must be finite numbers")
        self.rest = enforce_ties(points.copy(), self.patch.ties)

    def molded_patch(self):
        """The mask with the molded points (ties enforced), ready for ``write_spl``."""
        return self.patch.with_points(self.rest)
