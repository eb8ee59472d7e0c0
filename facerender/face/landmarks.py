"""Landmarks on the skin: the FACS areas of thesis figure 3.1, where AU appearances are measured.

A landmark is named by its *role* on the control grid (table 4.15, SPEC.md section 2), not
by a position in space, so it keeps its meaning on every mask that keeps the roles (a
re-sculpted mask, a facial type): a fractional ``(row, col)`` of the face's left half,
mapped to the surface parameters by the Greville abscissae
(:func:`facerender.skin.sculpt.grid_to_uv`) and mirrored (``col -> C - 1 - col``) for the
right. The openings are measured on their rims (the trimming curves on the posed
surface): the eye's height, the mouth's corners and lip edges, the nostril's width.

>>> from facerender.files.rig import load_rig
>>> rig = load_rig()
>>> marks = Landmarks(rig.mask)
>>> rest = marks.measure(rig.mask.control_points)
>>> bool(rest.eye_height(0) > 0.05), bool(rest.mouth_corner(0)[0] > 0.15)
(True, True)

Notes
-----
==================  ==============================================================
quantity            unit / range
==================  ==============================================================
positions           mask units (x = the face's left, y = depth into the head, z = up)
side                0 the face's left (+x), 1 its right
==================  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..skin.sculpt import grid_to_uv
from ..skin.tessellate import surface_basis
from ..skin.trim import curve_points

__all__ = ["LANDMARKS", "Landmarks", "Measures", "RIM_SAMPLES"]

#: name -> (row, col) on the face's left half (columns C/2..C-1), fractional grid roles.
LANDMARKS = {
    "brow_inner": (3.4, 8.6),            # the head of the brow (AU1, AU4, AU9)
    "brow_outer": (3.4, 11.0),           # the tail of the brow (AU2)
    "eye_cover_fold": (4.0, 10.6),       # above the upper lid (AU2, AU4, AU6, AU7)
    "infraorbital_furrow": (5.0, 10.6),  # below the lower lid (AU6, AU7, AU44)
    "infraorbital_triangle": (6.0, 10.2),  # between the nose, the furrow and the cheek (AU6, AU10)
    "cheek": (6.6, 12.3),                # over the cheekbone (AU6, AU12, AU13, AU27)
    "nose_root": (5.0, 8.0),             # beside the bridge, between the eyes (AU9)
    "nostril_wing": (7.3, 9.0),          # the wing beside the nostril (AU9, AU38, AU39)
    "beside_nostril": (7.9, 9.2),        # skin below and beside the wing (AU9, AU10)
    "nasolabial": (8.1, 11.2),           # the nasolabial furrow beside the mouth (AU11, AU12)
    "upper_lip": (9.0, 9.5),             # the upper lip between philtrum and corner (AU11)
    "chin_boss": (10.7, 8.4),            # the chin below the lower lip (AU15, AU16, AU17)
    "jaw": (11.0, 11.0),                 # the lower jaw's edge (AU26, AU27)
}

#: Samples along each opening's rim.
RIM_SAMPLES = 256


@dataclass(frozen=True, eq=False)
class Measures:
    """The landmarks of one set of control points.

    Attributes
    ----------
    points : dict {(name, side): (3,) float64}
    rims : dict {hole name: (RIM_SAMPLES, 3) float64}
    """

    points: dict
    rims: dict

    def __getitem__(self, key) -> np.ndarray:
        return self.points[key]

    # -- the eyes ------------------------------------------------------------------
    def _eye(self, side: int) -> np.ndarray:
        return self.rims["eye_l" if side == 0 else "eye_r"]

    def eye_lids(self, side: int) -> tuple[np.ndarray, np.ndarray]:
        """(upper, lower) lid margin: the rim's highest and lowest points in the middle
        third of the opening's width, (3,) each."""
        rim = self._eye(side)
        lo, hi = rim[:, 0].min(), rim[:, 0].max()
        mid = np.abs(rim[:, 0] - (lo + hi) / 2) <= (hi - lo) / 6
        part = rim[mid]
        return part[np.argmax(part[:, 2])], part[np.argmin(part[:, 2])]

    def eye_height(self, side: int) -> float:
        """The eye opening's height (upper lid minus lower lid, z)."""
        upper, lower = self.eye_lids(side)
        return float(upper[2] - lower[2])

    # -- the mouth -----------------------------------------------------------------
    def mouth_corner(self, side: int) -> np.ndarray:
        """(3,): the mouth rim's outermost point on ``side``."""
        rim = self.rims["mouth"]
        return rim[np.argmax(rim[:, 0])] if side == 0 else rim[np.argmin(rim[:, 0])]

    def _lip(self, upper: bool, fraction: float, side: int) -> np.ndarray:
        """The lip edge at ``fraction`` of the way from the midline to the corner on
        ``side``: the rim runs round the mouth, and between its two corners (the points
        farthest left and right) one arc is the upper lip's edge, the other the lower's."""
        rim = self.rims["mouth"]
        i, j = sorted((int(np.argmax(rim[:, 0])), int(np.argmin(rim[:, 0]))))
        arcs = rim[i:j + 1], np.concatenate([rim[j:], rim[:i + 1]])
        top = int(arcs[1][:, 2].mean() > arcs[0][:, 2].mean())
        half = arcs[top] if upper else arcs[1 - top]
        corner = self.mouth_corner(side)
        mid = 0.5 * (self.mouth_corner(0)[0] + self.mouth_corner(1)[0])
        return half[np.argmin(np.abs(half[:, 0] - (mid + fraction * (corner[0] - mid))))]

    def upper_lip(self, fraction: float = 0.0, side: int = 0) -> np.ndarray:
        """(3,): the upper lip's edge; ``fraction`` 0 at the midline, 1 at the corner."""
        return self._lip(True, fraction, side)

    def lower_lip(self, fraction: float = 0.0, side: int = 0) -> np.ndarray:
        """(3,): the lower lip's edge; ``fraction`` 0 at the midline, 1 at the corner."""
        return self._lip(False, fraction, side)

    def mouth_height(self) -> float:
        """The mouth opening at the midline (upper lip minus lower lip, z)."""
        return float(self.upper_lip()[2] - self.lower_lip()[2])

    def mouth_width(self) -> float:
        return float(self.mouth_corner(0)[0] - self.mouth_corner(1)[0])

    # -- the nose ------------------------------------------------------------------
    def nostril_width(self, side: int) -> float:
        """The nostril opening's width across the face (x)."""
        rim = self.rims["nostril_l" if side == 0 else "nostril_r"]
        return float(np.ptp(rim[:, 0]))


class Landmarks:
    """The landmarks of one mask, precomputed: :meth:`measure` is two sparse products.

    Parameters
    ----------
    mask : facerender.skin.SplinePatch
        Any mask with the default's roles: the openings ``eye_l``, ``eye_r``,
        ``nostril_l``, ``nostril_r``, ``mouth``.
    """

    def __init__(self, mask):
        rows, cols = mask.shape
        self._cols = cols
        self.keys = [(name, side) for name in LANDMARKS for side in (0, 1)]
        rc = np.array([LANDMARKS[n] if s == 0 else (LANDMARKS[n][0], cols - 1 - LANDMARKS[n][1])
                       for n, s in self.keys])
        uv = grid_to_uv(rc[:, 0], rc[:, 1], mask.u_knots, mask.v_knots)
        self._points = surface_basis(mask, uv)[0].tocsr()
        self._rims = {}
        t = np.linspace(0.0, 1.0, RIM_SAMPLES, endpoint=False)
        for hole in mask.holes:
            self._rims[hole.name] = surface_basis(mask, curve_points(hole.points, t, hole.order))[0]

    def columns(self, key) -> set:
        """The control-grid columns whose points move landmark ``key`` ``(name, side)``
        (the B-spline support: a landmark no moved column reaches stays exactly still)."""
        row = self._points[self.keys.index(key)]
        return {int(i) % self._cols for i in row.indices[row.data != 0]}

    def measure(self, control_points: np.ndarray) -> Measures:
        """The landmarks for ``control_points`` (R, C, 3) (posed or at rest)."""
        flat = np.asarray(control_points, np.float64).reshape(-1, 3)
        pts = self._points @ flat
        return Measures({key: pts[i] for i, key in enumerate(self.keys)},
                        {name: B @ flat for name, B in self._rims.items()})
