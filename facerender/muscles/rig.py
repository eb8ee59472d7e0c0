"""The Rig: a mask and the Action Units that move it; pose -> control points.

The arithmetic SPEC.md section 4 fixes (the thesis leaves it implicit; docs/muscles.md):

- a zipper length z lies in [0, zipmax]; an affector's contraction is
  ``c = clamp(z, lmin, lmax) - lmin``;
- a muscle moves each of its points by ``mobility * c * unit(dir)``; a sphincter draws its
  closed curve toward its centre, similar to itself (its directions are the rest mask's);
- within one zipper the displacements of a point add up;
- across different zippers (different AUs, or the two sides of one AU) the displacements
  of one point combine by the rig's rule (:mod:`facerender.muscles.combine`: ``dominant``
  by default, ``thesis`` the magnitude-weighted average);
- a hinge (the jaw) is bone, not a pull: after the muscles, each point it holds turns
  about its axis by ``radians(rate) * c * weight``, the zippers' turns of a point combined
  by the same rule (so 17 raises the chin *on* the opened jaw, and 26 + 27 turn it as far
  as the larger does);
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
from .combine import DEFAULT_RULE, check_rule, combine
from .model import ActionUnit, ActionUnits, Hinge, Symmetry, Zipper, key_text, rotate

__all__ = ["Rig", "DenseRig", "JointPose"]


@dataclass(frozen=True)
class JointPose:
    """Where a joint stands in one pose: a rigid part (the lower teeth) turns with it.

    Attributes
    ----------
    name : str
        The hinges' joint name (``"jaw"``).
    pivot, axis : (3,) float64
        A point on the axis and its unit direction.
    angle : float
        Radians, by the right-hand rule about ``axis``: the zippers' hinge turns
        (``radians(rate) * c``) combined by the rig's rule, as the skin's are.
    """

    name: str
    pivot: np.ndarray
    axis: np.ndarray
    angle: float

    def apply(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) float64: ``points`` (N, 3) carried by the joint."""
        return rotate(points, self.pivot, self.axis, self.angle)


@dataclass(frozen=True, eq=False)
class DenseRig:
    """The rig precomputed for speed: a pose costs a few small matrix products.

    Only the control points some muscle or hinge moves ("active", with their tie groups)
    are carried; J zippers, A affectors, Pa active points, E hinge entries (one per point
    a hinge turns).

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
        Each affector's vector-muscle displacement of the active points per unit
        contraction.
    select : (J, A) float64
        1 where affector a belongs to zipper j.
    members : (Pa, G) int64 or None
        Each active point's tie group (indices into the active points, padded with Pa);
        None when no active point is tied.
    tied : bool
        Whether any point follows another.
    followers, roots : (F,) int64
        Flat indices of the points that follow another, and the point each follows.
    rest : (R * C, 3) float64
        The mask's rest control points.
    hinge_aff, hinge_slot : (E,) int64
        The affector of each hinge entry, and its slot ``j * Pa + p`` in the (J, Pa)
        turns.
    hinge_rate : (E,) float64
        Radians per unit contraction, the weight included.
    turned : (T,) int64
        The active points some hinge turns (indices into the active points).
    turn_pivot, turn_axis : (T, 3) float64
        The axis each of them turns about (its joint's; one joint a point).
    joints : dict {name: (pivot (3,), axis (3,), [(affector, radians per unit), ...])}
        Each joint's axis and the affectors that turn it (for :meth:`Rig.joints`).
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
    members: np.ndarray | None
    tied: bool
    followers: np.ndarray
    roots: np.ndarray
    rest: np.ndarray
    hinge_aff: np.ndarray
    hinge_slot: np.ndarray
    hinge_rate: np.ndarray
    turned: np.ndarray
    turn_pivot: np.ndarray
    turn_axis: np.ndarray
    joints: dict

    @classmethod
    def build(cls, mask, action_units) -> "DenseRig":
        rows, cols = mask.shape
        keys = [key for au in action_units for key in au.keys()]
        index = {key: j for j, key in enumerate(keys)}
        rest = np.asarray(mask.control_points, dtype=np.float64).reshape(-1, 3)
        aff_zip, lmin, lmax, vec, hinges = [], [], [], [], []
        joints: dict = {}
        first: dict = {}  # joint -> the AU that gave its axis
        for au in action_units:
            for side, zipper in enumerate(au.zippers):
                for aff in zipper.affectors:
                    a = len(aff_zip)
                    v = np.zeros((rows * cols, 3))
                    for r, c in aff.points:
                        if not (0 <= r < rows and 0 <= c < cols):
                            raise InputError(f"{au.name}: control point ({r}, {c}) outside the {rows} x {cols} grid")
                    for mus in aff.muscles:
                        if isinstance(mus, Hinge):  # bone: turned after the pulls
                            hinges.append((a, index[(au.name, side)], mus))
                            _add_joint(joints, au.name, mus, a, first)
                    try:
                        steps = aff.unit_displacements(mask.control_points)  # muscles, sphincters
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
        slot = {int(p): i for i, p in enumerate(active)}
        h_aff, h_slot, h_rate, joint_of = [], [], [], {}
        for a, j, hinge in hinges:
            for (r, c), w in zip(hinge.points, hinge.weights):
                p = slot[r * cols + c]
                if joint_of.setdefault(p, hinge.joint) != hinge.joint:
                    raise InputError(f"control point ({r}, {c}) is turned by two joints, {joint_of[p]!r} and "
                                     f"{hinge.joint!r}; a point rides one joint")
                h_aff.append(a)
                h_slot.append(j * len(active) + p)
                sign = 1.0 if joints[hinge.joint][1] @ hinge.axis > 0 else -1.0
                h_rate.append(sign * np.radians(hinge.rate) * w)
        # a tie group rides its joint whole: every point of it turns (by the group's angle)
        group_of = roots[active]
        for p, name in list(joint_of.items()):
            for q in np.flatnonzero(group_of == group_of[p]):
                if joint_of.setdefault(int(q), name) != name:
                    raise InputError(f"a tie group is turned by two joints, {joint_of[int(q)]!r} and {name!r}")
        turned = np.array(sorted(joint_of), dtype=np.int64)
        return cls(
            keys=keys,
            index=index,
            zipmax=np.array([au.zipmax for au in action_units for _ in au.keys()]),
            aff_zip=np.array(aff_zip, dtype=np.int64),
            lmin=np.array(lmin),
            lmax=np.array(lmax),
            active=active,
            vec=np.ascontiguousarray(vec[:, active].reshape(n_aff, len(active) * 3)),
            select=select,
            members=_members(roots[active]),
            tied=bool(len(followers)),
            followers=followers,
            roots=roots[followers],
            rest=rest,
            hinge_aff=np.array(h_aff, dtype=np.int64),
            hinge_slot=np.array(h_slot, dtype=np.int64),
            hinge_rate=np.array(h_rate),
            turned=turned,
            turn_pivot=np.array([joints[joint_of[int(p)]][0] for p in turned]).reshape(-1, 3),
            turn_axis=np.array([joints[joint_of[int(p)]][1] for p in turned]).reshape(-1, 3),
            joints=joints,
        )


def _add_joint(joints: dict, au_name: str, hinge: Hinge, affector: int, first: dict | None = None) -> None:
    """Add ``hinge`` (of AU ``au_name``) to its joint; ``first`` records which AU gave
    each joint its axis (for the message when another's differs)."""
    pivot, axis = np.asarray(hinge.a), hinge.axis
    if hinge.joint in joints:
        p0, k0, _ = joints[hinge.joint]
        # one axis: parallel, and the pivot on it
        off = pivot - p0
        if abs(abs(k0 @ axis) - 1.0) > 1e-9 or np.linalg.norm(off - k0 * (k0 @ off)) > 1e-9:
            given = f" (as {first[hinge.joint]}'s, through {np.round(p0, 6).tolist()} along " \
                    f"{np.round(k0, 6).tolist()})" if first and hinge.joint in first else ""
            raise InputError(f"{au_name}: hinges of joint {hinge.joint!r} must share one axis{given}; its hinge's "
                             f"runs from {list(hinge.a)} to {list(hinge.b)}")
    else:
        joints[hinge.joint] = (pivot, axis, [])
        if first is not None:
            first[hinge.joint] = au_name
    sign = 1.0 if joints[hinge.joint][1] @ axis > 0 else -1.0
    joints[hinge.joint][2].append((affector, sign * np.radians(hinge.rate)))


def _members(group_of: np.ndarray) -> np.ndarray | None:
    """(Pa, G) int64: for each point the points of its tie group (padded with Pa), or
    None when every group is a single point."""
    n = len(group_of)
    groups: dict = {}
    for i, g in enumerate(group_of):
        groups.setdefault(int(g), []).append(i)
    size = max((len(m) for m in groups.values()), default=1)
    if size == 1:
        return None
    out = np.full((n, size), n, dtype=np.int64)
    for i, g in enumerate(group_of):
        m = groups[int(g)]
        out[i, :len(m)] = m
    return out


@dataclass(frozen=True, eq=False)
class Rig:
    """A mask and the Action Units that move it: the whole model of one face's motion.

    Attributes
    ----------
    mask : facerender.skin.SplinePatch
    action_units : tuple of ActionUnit
    source : Path or None
        The name file it was loaded from.
    rule : str
        How different zippers' pulls on one point combine: ``"dominant"`` (default) or
        ``"thesis"`` (:mod:`facerender.muscles.combine`).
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
    rule: str = DEFAULT_RULE
    units: ActionUnits = field(init=False, repr=False, compare=False)
    dense: DenseRig = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "action_units", tuple(self.action_units))
        check_rule(self.rule)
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

    def _contractions(self, pose: Mapping) -> np.ndarray:
        """(A,) float64: each affector's contraction ``clamp(z, lmin, lmax) - lmin``."""
        d = self.dense
        z = self.lengths(pose)
        return np.clip(z[d.aff_zip], d.lmin, d.lmax) - d.lmin

    def _active_displacements(self, pose: Mapping, c: np.ndarray | None = None, pulled: bool = False) -> np.ndarray:
        """(J, Pa, 3): each zipper's summed muscle displacement of the points that can move;
        with ``pulled``, only the rows of the zippers some affector of which contracts (the
        rules ignore zero rows, and a pose pulls a few of the rig's zippers)."""
        d = self.dense
        c = self._contractions(pose) if c is None else c
        select = d.select
        if pulled:
            select = select[np.flatnonzero(select @ (c > 0))]
        return ((select * c) @ d.vec).reshape(len(select), len(d.active), 3)

    def _turns(self, c: np.ndarray) -> np.ndarray:
        """(T,) float64: the combined hinge turn (radians) of each point a joint holds."""
        d = self.dense
        per_zipper = np.bincount(d.hinge_slot, d.hinge_rate * c[d.hinge_aff], minlength=len(d.keys) * len(d.active))
        angle = combine(self.rule, per_zipper.reshape(len(d.keys), -1, 1), d.members)[:, 0]
        return angle[d.turned]

    def displacements(self, pose: Mapping) -> np.ndarray:
        """(J, R*C, 3) float64: each zipper's summed muscle displacement of every point,
        before zippers combine (the hinges' turns come after the combination)."""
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
            Rest positions plus the combined muscle displacements, turned by the joints
            where a hinge holds them, ties enforced.
        """
        d = self.dense
        c = self._contractions(pose)
        moved = d.rest[d.active] + combine(self.rule, self._active_displacements(pose, c, pulled=True), d.members)
        if len(d.turned) and c[d.hinge_aff].any():
            turns = self._turns(c)
            on = turns != 0.0  # only what turns: the rest face stays exact, bit for bit
            if on.any():
                idx = d.turned[on]
                moved[idx] = rotate(moved[idx], d.turn_pivot[on], d.turn_axis[on], turns[on])
        points = d.rest.copy()
        points[d.active] = moved
        if d.tied:
            points[d.followers] = points[d.roots]
        return points.reshape(self.mask.control_points.shape)

    def joints(self, pose: Mapping) -> dict:
        """{joint name: JointPose}: how each joint (the jaw) stands in ``pose``.

        A zipper turns a joint by the sum of ``radians(rate) * c`` over its hinge
        affectors; different zippers combine by the rig's rule, as the turns of the skin's
        points do, so a part that rides the joint (the lower teeth) follows the chin (the
        points of weight 1). Joints no zipper turns stand at angle 0.
        """
        d = self.dense
        if not d.joints:
            return {}
        c = self._contractions(pose)
        out = {}
        for name, (pivot, axis, turns) in d.joints.items():
            per_zipper = np.zeros((len(d.keys), 1, 1))
            for a, rate in turns:
                per_zipper[d.aff_zip[a], 0, 0] += rate * c[a]
            angle = float(combine(self.rule, per_zipper)[0, 0])
            out[name] = JointPose(name, pivot.copy(), axis.copy(), angle)
        return out
