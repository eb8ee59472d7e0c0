"""The Rig: a mask and the Action Units that move it; pose -> control points.

The arithmetic SPEC.md section 4 fixes (the thesis leaves it implicit; docs/muscles.md):

- a zipper length z lies in [0, zipmax]; an affector's contraction is
  ``c = clamp(z, lmin, lmax) - lmin``;
- a muscle moves each of its points by ``mobility * c * unit(dir)``; a sphincter draws its
  closed curve toward its centre, similar to itself (its directions are the rest mask's);
- within one zipper the displacements of a point add up;
- across different zippers (different AUs, or the two sides of one AU) the displacements
  ``d`` of one point combine as ``sum(|d| d) / sum(|d|)`` (zero when all are zero);
- tied control points form groups (:func:`facerender.skin.patch.tie_roots`): every
  contribution that reaches a point of a group takes part in that rule, and the result
  moves every point of the group, so tied points stay coincident;
- the shape is a pure function of the pose, never of its history.

Notes
-----
==================  ==============================================================
quantity            unit / range
==================  ==============================================================
positions           mask units (x = the face's left, y = depth into the head, z = up)
zipper length z     mask units, in [0, zipmax]
(row, col)          control-grid indices, row 0 at the hairline; columns C/2..C-1
                    are the face's left
==================  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..skin.patch import tie_roots
from .model import ActionUnit, ActionUnits, Symmetry, Zipper, key_text

__all__ = ["Rig", "DenseRig"]


@dataclass(frozen=True, eq=False)
class DenseRig:
    """The rig precomputed for speed: a pose costs a few small matrix products.

    Only the control points some muscle pulls ("active", with their tie groups) are
    carried; J zippers, A affectors, Pa active points.

    Attributes
    ----------
    keys : list of (au_name, side)
        The zippers, in the rig's order; ``index`` maps a key to its row.
    zipmax : (J,) float64
    aff_zip : (A,) int64
        The zipper each affector belongs to.
    lmin, lmax : (A,) float64
    active : (Pa,) int64
        Flat indices ``r * C + c`` of the points that can move.
    vec : (A, Pa * 3) float64
        Each affector's displacement of the active points per unit contraction.
    select : (J, A) float64
        1 where affector a belongs to zipper j.
    group : (Pa, Pa) float64
        1 where two active points are in one tie group.
    tied : bool
        Whether any point follows another.
    followers, roots : (F,) int64
        Flat indices of the points that follow another, and the point each follows.
    rest : (R * C, 3) float64
        The mask's rest control points.
    """

    keys: list
    index: dict
    zipmax: np.ndarray
    aff_zip: np.ndarray
    lmin: np.ndarray
    lmax: np.ndarray
    active: np.ndarray
    vec: np.ndarray
    select: np.ndarray
    group: np.ndarray
    tied: bool
    followers: np.ndarray
    roots: np.ndarray
    rest: np.ndarray

    @classmethod
    def build(cls, mask, action_units) -> "DenseRig":
        rows, cols = mask.shape
        keys = [key for au in action_units for key in au.keys()]
        index = {key: j for j, key in enumerate(keys)}
        aff_zip, lmin, lmax, vec = [], [], [], []
        for au in action_units:
            for side, zipper in enumerate(au.zippers):
                for aff in zipper.affectors:
                    v = np.zeros((rows * cols, 3))
                    for r, c in aff.points:
                        if not (0 <= r < rows and 0 <= c < cols):
                            raise InputError(f"{au.name}: control point ({r}, {c}) outside the {rows} x {cols} grid")
                    try:
                        steps = aff.unit_displacements(mask.control_points)
                    except ValueError as exc:
                        raise InputError(f"{au.name}: {exc}") from None
                    for (r, c), step in steps.items():
                        v[r * cols + c] += step
                    aff_zip.append(index[(au.name, side)])
                    lmin.append(aff.lmin)
                    lmax.append(aff.lmax)
                    vec.append(v.reshape(-1))
        n_aff = len(aff_zip)
        select = np.zeros((len(keys), n_aff))
        select[aff_zip, np.arange(n_aff)] = 1.0
        roots = tie_roots(mask.ties, (rows, cols))
        followers = np.flatnonzero(roots != np.arange(rows * cols))
        # Only the points some muscle pulls, and their tie groups, ever move: work on those.
        touched = {r * cols + c for au in action_units for z in au.zippers for a in z.affectors
                   for r, c in a.points}
        touched_roots = np.unique(roots[sorted(touched)]) if touched else np.zeros(0, dtype=np.int64)
        active = np.flatnonzero(np.isin(roots, touched_roots))
        vec = np.array(vec).reshape(n_aff, rows * cols, 3) if n_aff else np.zeros((0, rows * cols, 3))
        group = roots[active]
        return cls(
            keys=keys,
            index=index,
            zipmax=np.array([au.zipmax for au in action_units for _ in au.keys()]),
            aff_zip=np.array(aff_zip, dtype=np.int64),
            lmin=np.array(lmin),
            lmax=np.array(lmax),
            active=active,
            vec=np.ascontiguousarray(vec[:, active].reshape(n_aff, -1)),
            select=select,
            group=(group[:, None] == group[None, :]).astype(np.float64),
            tied=bool(len(followers)),
            followers=followers,
            roots=roots[followers],
            rest=np.asarray(mask.control_points, dtype=np.float64).reshape(-1, 3),
        )


@dataclass(frozen=True, eq=False)
class Rig:
    """A mask and the Action Units that move it: the whole model of one face's motion.

    Attributes
    ----------
    mask : facerender.skin.SplinePatch
    action_units : tuple of ActionUnit
    source : Path or None
        The name file it was loaded from.
    dense : DenseRig
        Precomputed on construction (:meth:`control_points`).

    Notes
    -----
    Rigs compare by identity (the mask holds arrays); ``dataclasses.replace(rig, mask=...)``
    makes a new one.
    """

    mask: object
    action_units: tuple
    source: Path | None = None
    units: ActionUnits = field(init=False, repr=False, compare=False)
    dense: DenseRig = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "action_units", tuple(self.action_units))
        object.__setattr__(self, "units", ActionUnits(self.action_units))
        object.__setattr__(self, "dense", DenseRig.build(self.mask, self.action_units))

    # -- lookups -------------------------------------------------------------------
    def action_unit(self, name: str) -> ActionUnit:
        """The AU called ``name``; InputError listing the rig's AUs when there is none."""
        return self.units.action_unit(name)

    def au_names(self) -> list[str]:
        return self.units.au_names()

    def zipper_keys(self) -> list:
        """Every zipper key ``(au_name, side)``, in the rig's order (left before right)."""
        return list(self.dense.keys)

    def zipper(self, key) -> Zipper:
        name, side = self._check_key(key)
        return self.action_unit(name).zippers[side]

    def zipmax(self, key) -> float:
        return self.action_unit(self._check_key(key)[0]).zipmax

    def marker(self, key, z: float) -> np.ndarray:
        """(3,) float64: where the marker of zipper ``key`` sits at length ``z``."""
        return self.zipper(key).marker(z)

    def _check_key(self, key):
        if key not in self.dense.index:
            try:
                name, side = key
            except (TypeError, ValueError):
                raise InputError(f"a zipper key is (AU name, side), got {key!r}") from None
            au = self.action_unit(name)
            raise InputError(f"{name} has no side {side!r}; its sides are {list(au.sides)}")
        return key

    # -- poses ---------------------------------------------------------------------
    def rest_pose(self) -> dict:
        """Every zipper at length 0."""
        return {key: 0.0 for key in self.dense.keys}

    def check_pose(self, pose: Mapping) -> dict:
        """A full pose (every key) from user input; InputError for an unknown key, a
        length that is not a number or one outside [0, zipmax]."""
        full = self.rest_pose()
        for key, z in pose.items():
            self._check_key(key)
            zmax = self.zipmax(key)
            try:
                z = float(z)
            except (TypeError, ValueError):
                raise InputError(f"zipper {key_text(key)}: expected a length, got {z!r}") from None
            if not (0.0 <= z <= zmax):
                raise InputError(f"zipper {key_text(key)}: length {z} outside [0, {zmax}]")
            full[key] = z
        return full

    def with_length(self, pose: Mapping, key, z: float) -> dict:
        """A copy of ``pose`` with zipper ``key`` at ``z``, and its partner too when the
        AU's symmetry is ON (the editor's one-sided drag)."""
        name, side = self._check_key(key)
        out = dict(pose)
        out[key] = float(z)
        if self.action_unit(name).symmetry == Symmetry.ON:
            out[(name, 1 - side)] = float(z)
        return out

    def symmetric(self, pose: Mapping) -> dict:
        """``pose`` with every ON AU's sides made equal: a side given alone sets both;
        both given and different is an InputError."""
        out = dict(pose)
        for au in self.action_units:
            if au.symmetry != Symmetry.ON:
                continue
            given = {s: pose[(au.name, s)] for s in au.sides if (au.name, s) in pose}
            values = set(float(v) for v in given.values())
            if len(values) > 1:
                raise InputError(f"{au.name} has symmetry ON but its sides differ: {given}")
            if values:
                (v,) = values
                out[(au.name, 0)] = out[(au.name, 1)] = v
        return out

    def lengths(self, pose: Mapping) -> np.ndarray:
        """(J,) float64: the pose as a vector in :meth:`zipper_keys` order, clamped to
        [0, zipmax]. Unknown keys and non-numbers are an InputError."""
        d = self.dense
        z = np.zeros(len(d.keys))
        for key, value in pose.items():
            j = d.index.get(key)
            if j is None:
                self._check_key(key)
            z[j] = value
        if not np.all(np.isfinite(z)):
            raise InputError(f"zipper lengths must be finite numbers, got {dict(pose)}")
        return np.clip(z, 0.0, d.zipmax)

    def _active_displacements(self, pose: Mapping) -> np.ndarray:
        """(J, Pa, 3): each zipper's summed displacement of the points muscles pull."""
        d = self.dense
        z = self.lengths(pose)
        c = np.clip(z[d.aff_zip], d.lmin, d.lmax) - d.lmin
        return ((d.select * c) @ d.vec).reshape(len(d.keys), -1, 3)

    def displacements(self, pose: Mapping) -> np.ndarray:
        """(J, R*C, 3) float64: each zipper's summed displacement of every point, before
        zippers combine."""
        d = self.dense
        out = np.zeros((len(d.keys), len(d.rest), 3))
        out[:, d.active] = self._active_displacements(pose)
        return out

    def control_points(self, pose: Mapping) -> np.ndarray:
        """The mask's control points moved by the muscles.

        Parameters
        ----------
        pose : mapping {(au_name, side): length}
            Keys not given are 0; lengths are clamped to [0, zipmax] (check user input
            with :meth:`check_pose` first).

        Returns
        -------
        (R, C, 3) float64
            Rest positions plus the combined displacements, ties enforced.
        """
        d = self.dense
        disp = self._active_displacements(pose)  # (J, Pa, 3)
        mag = np.sqrt((disp * disp).sum(axis=2))  # (J, Pa)
        num = (mag[:, :, None] * disp).sum(axis=0)  # sum_j |d_j| d_j
        den = mag.sum(axis=0)  # sum_j |d_j|
        if d.tied:
            num = d.group @ num
            den = d.group @ den
        out = np.zeros_like(num)
        np.divide(num, den[:, None], out=out, where=den[:, None] > 0)
        points = d.rest.copy()
        points[d.active] += out
        if d.tied:
            points[d.followers] = points[d.roots]
        return points.reshape(self.mask.control_points.shape)
