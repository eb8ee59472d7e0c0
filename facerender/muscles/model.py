"""The muscle model: ActionUnit -> Zipper -> Affector -> Muscle, and the `Rig`.

Mirrors the thesis' structures (ch. 5.2, Appendix A.1) as frozen values, and fixes the
arithmetic the thesis leaves implicit (SPEC.md section 4; docs/muscles.md):

- a zipper length z lies in [0, zipmax]; its marker sits at
  ``zipper + z * unit(origin - zipper)``;
- an affector's contraction is ``c = clamp(z, lmin, lmax) - lmin``;
- a muscle moves each of its points by ``mobility * c * unit(dir)``;
- within one zipper the displacements of a point add up;
- across different zippers (different AUs, or the two sides of one AU) the displacements
  ``d`` of one point combine as ``sum(|d| d) / sum(|d|)`` (zero when all are zero);
- tied control points form groups: every contribution that reaches a point of a group
  takes part in that rule, and the result moves every point of the group, so tied
  points stay coincident;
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

import enum
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import InputError

__all__ = ["Symmetry", "Muscle", "Affector", "Zipper", "ActionUnit", "Rig", "ZipperKey", "side_name"]

ZipperKey = tuple  # (au_name: str, side: int); side 0 = left, 1 = right

MAX_MUSCLE_POINTS = 10  # Muscle.pts[10] in face.h


class Symmetry(enum.IntEnum):
    """The ``symmetry`` flag of an ActionUnit, with the file's integer codes."""

    OFF = 0  # the two zippers move independently
    ON = 1  # pulling one zipper pulls the other the same
    MEDIAL = 2  # a central AU with a single zipper (side 0)


def side_name(side: int) -> str:
    return ("left", "right")[side]


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise ValueError("a zero vector has no direction")
    return v / n


@dataclass(frozen=True)
class Muscle:
    """One muscle strand: a single direction pulling up to ten control points.

    Attributes
    ----------
    direction : (3,) tuple of float
        Direction of pull (insertion to origin) as the file gives it; not unit length
        in the thesis' files. :attr:`unit` is the normalised one the arithmetic uses.
    mobility : float
        Share of the zipper's contraction this strand passes on (thesis: 0-1).
    points : tuple of (row, col)
        The control points it moves, 1 to 10 of them.
    """

    direction: tuple
    mobility: float
    points: tuple

    def __post_init__(self):
        object.__setattr__(self, "direction", tuple(float(x) for x in self.direction))
        object.__setattr__(self, "mobility", float(self.mobility))
        object.__setattr__(self, "points", tuple((int(r), int(c)) for r, c in self.points))
        if len(self.direction) != 3 or not all(math.isfinite(x) for x in self.direction):
            raise ValueError(f"a muscle direction is 3 finite floats, got {self.direction}")
        if not any(self.direction):
            raise ValueError("a muscle direction must not be the zero vector")
        if not 1 <= len(self.points) <= MAX_MUSCLE_POINTS:
            raise ValueError(f"a muscle moves 1 to {MAX_MUSCLE_POINTS} points, got {len(self.points)}")

    @property
    def unit(self) -> np.ndarray:
        """(3,) float64: the normalised direction."""
        return _unit(self.direction)


@dataclass(frozen=True)
class Affector:
    """A bundle of muscles active while the zipper is between lmin and lmax.

    Attributes
    ----------
    lmin, lmax : float
        The active range of the zipper length, ``0 <= lmin <= lmax``.
    muscles : tuple of Muscle
    files : tuple of str
        The muscle files as the .au file names them (``"data/AU1L_0.mus"``), one per
        muscle; kept so a written .au names the same files.
    """

    lmin: float
    lmax: float
    muscles: tuple
    files: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "lmin", float(self.lmin))
        object.__setattr__(self, "lmax", float(self.lmax))
        object.__setattr__(self, "muscles", tuple(self.muscles))
        files = tuple(self.files) or tuple(f"muscle_{i}.mus" for i in range(len(self.muscles)))
        object.__setattr__(self, "files", files)
        if not 0.0 <= self.lmin <= self.lmax:
            raise ValueError(f"an affector needs 0 <= lmin <= lmax, got {self.lmin}, {self.lmax}")
        if len(self.files) != len(self.muscles):
            raise ValueError("an affector names one file per muscle")

    def contraction(self, z):
        """``clamp(z, lmin, lmax) - lmin``: how far this affector's muscles pull."""
        return np.clip(z, self.lmin, self.lmax) - self.lmin


@dataclass(frozen=True)
class Zipper:
    """The user's slider for one side of an AU.

    Attributes
    ----------
    origin : (3,) tuple of float
        The static end of the strip (the muscle's origin), mask units.
    point : (3,) tuple of float
        The thesis' ``zipper`` vector: the strip's moving end, where the marker sits at
        length 0 (the insertion).
    label : str
        Label text (``"AU2L"``).
    label_pos : (2,) tuple of float
        Label position in the thesis' screen (VDC) coordinates.
    affectors : tuple of Affector
    """

    origin: tuple
    point: tuple
    label: str
    label_pos: tuple
    affectors: tuple

    def __post_init__(self):
        object.__setattr__(self, "origin", tuple(float(x) for x in self.origin))
        object.__setattr__(self, "point", tuple(float(x) for x in self.point))
        object.__setattr__(self, "label_pos", tuple(float(x) for x in self.label_pos))
        object.__setattr__(self, "affectors", tuple(self.affectors))
        if len(self.origin) != 3 or len(self.point) != 3 or len(self.label_pos) != 2:
            raise ValueError("a zipper has a 3-vector origin and point and a 2-vector label position")
        if not self.label or any(ch.isspace() for ch in self.label):
            raise ValueError(f"a zipper label is one word, got {self.label!r}")

    def marker(self, z: float) -> np.ndarray:
        """(3,) float64: the marker at length z, ``point + z * unit(origin - point)``."""
        start = np.asarray(self.point, dtype=np.float64)
        return start + float(z) * _unit(np.subtract(self.origin, self.point))


@dataclass(frozen=True)
class ActionUnit:
    """One FACS Action Unit: a name, a colour, a range and one zipper per side.

    Attributes
    ----------
    name : str
        ``"AU<number>"`` as in FACS (``"AU12"``).
    color : (3,) tuple of float
        The zippers' colour, r g b in [0, 1].
    zipmax : float
        The longest either zipper may be pulled, mask units, > 0.
    symmetry : Symmetry
    zippers : tuple of Zipper
        Two (left, right) for ON and OFF, one for MEDIAL. Every zipper has the same
        number of affectors (the file's ``num_aff``).
    """

    name: str
    color: tuple
    zipmax: float
    symmetry: Symmetry
    zippers: tuple

    def __post_init__(self):
        object.__setattr__(self, "color", tuple(float(x) for x in self.color))
        object.__setattr__(self, "zipmax", float(self.zipmax))
        object.__setattr__(self, "symmetry", Symmetry(self.symmetry))
        object.__setattr__(self, "zippers", tuple(self.zippers))
        if not self.name or any(ch.isspace() for ch in self.name):
            raise ValueError(f"an AU name is one word, got {self.name!r}")
        if len(self.color) != 3:
            raise ValueError("an AU colour is r g b")
        if not (self.zipmax > 0 and math.isfinite(self.zipmax)):
            raise ValueError(f"zipmax must be positive, got {self.zipmax}")
        want = 1 if self.symmetry == Symmetry.MEDIAL else 2
        if len(self.zippers) != want:
            raise ValueError(f"{self.name}: symmetry {self.symmetry.name} has {want} zipper(s), got {len(self.zippers)}")
        if len({len(z.affectors) for z in self.zippers}) != 1:
            raise ValueError(f"{self.name}: every side has the same number of affectors")

    @property
    def sides(self) -> tuple[int, ...]:
        return tuple(range(len(self.zippers)))

    @property
    def number(self) -> int | None:
        """The FACS number (12 for ``"AU12"``), or None for a name without one."""
        digits = self.name[2:] if self.name.upper().startswith("AU") else self.name
        return int(digits) if digits.isdigit() else None

    def keys(self) -> list:
        return [(self.name, s) for s in self.sides]


def _tie_roots(ties, shape) -> np.ndarray:
    """(P,) int: for every flat point index, the point its tie group follows."""
    rows, cols = shape
    parent = np.arange(rows * cols)
    for (r, c), (r2, c2) in ties:
        a, b = r * cols + c, r2 * cols + c2
        if a != b:
            parent[a] = b
    roots = parent.copy()
    for p in range(rows * cols):
        path = [p]
        while parent[path[-1]] != path[-1]:
            nxt = int(parent[path[-1]])
            if nxt in path:  # a cycle of ties (a <-> b): the group follows its smallest member
                path.append(min(path[path.index(nxt):]))
                break
            path.append(nxt)
        roots[p] = path[-1]
    return roots


@dataclass(frozen=True, eq=False)
class Rig:
    """A mask and the Action Units that move it: the whole model of one face.

    Attributes
    ----------
    mask : facerender.skin.SplinePatch
    action_units : tuple of ActionUnit
    source : Path or None
        The name file it was loaded from.

    Notes
    -----
    A dense form is precomputed on construction: for each affector a the displacement
    per unit contraction of every control point a muscle pulls (with its tie group),
    ``V[a] (Pa, 3)``, so that a pose costs a few small matrix products
    (:meth:`control_points`). Rigs compare by identity (the
    mask holds arrays); ``dataclasses.replace(rig, action_units=...)`` makes a new one.
    """

    mask: object
    action_units: tuple
    source: Path | None = None
    _dense: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "action_units", tuple(self.action_units))
        names = [au.name for au in self.action_units]
        if len(set(names)) != len(names):
            raise ValueError(f"AU names repeat in the rig: {names}")
        rows, cols = self.mask.shape
        keys = [key for au in self.action_units for key in au.keys()]
        index = {key: j for j, key in enumerate(keys)}
        aff_zip, lmin, lmax, vec = [], [], [], []
        for au in self.action_units:
            for side, zipper in enumerate(au.zippers):
                for aff in zipper.affectors:
                    v = np.zeros((rows * cols, 3))
                    for mus in aff.muscles:
                        step = mus.mobility * mus.unit
                        for r, c in mus.points:
                            if not (0 <= r < rows and 0 <= c < cols):
                                raise ValueError(
                                    f"{au.name}: control point ({r}, {c}) outside the {rows} x {cols} grid"
                                )
                            v[r * cols + c] += step
                    aff_zip.append(index[(au.name, side)])
                    lmin.append(aff.lmin)
                    lmax.append(aff.lmax)
                    vec.append(v.reshape(-1))
        n_aff = len(aff_zip)
        select = np.zeros((len(keys), n_aff))
        select[aff_zip, np.arange(n_aff)] = 1.0
        roots = _tie_roots(self.mask.ties, (rows, cols))
        followers = np.flatnonzero(roots != np.arange(rows * cols))
        # Only the points some muscle pulls, and their tie groups, ever move: work on those.
        touched = {r * cols + c for au in self.action_units for z in au.zippers for a in z.affectors
                   for m in a.muscles for r, c in m.points}
        touched_roots = np.unique(roots[sorted(touched)]) if touched else np.zeros(0, dtype=np.int64)
        active = np.flatnonzero(np.isin(roots, touched_roots))
        vec = np.array(vec).reshape(n_aff, rows * cols, 3) if n_aff else np.zeros((0, rows * cols, 3))
        group = roots[active]
        dense = dict(
            keys=keys,
            index=index,
            zipmax=np.array([self.action_unit(k[0]).zipmax for k in keys]),
            aff_zip=np.array(aff_zip, dtype=np.int64),
            lmin=np.array(lmin),
            lmax=np.array(lmax),
            active=active,
            vec=np.ascontiguousarray(vec[:, active].reshape(n_aff, -1)),
            select=select,
            group=(group[:, None] == group[None, :]).astype(np.float64),  # (Pa, Pa)
            tied=bool(len(followers)),
            followers=followers,
            roots=roots[followers],
            rest=np.asarray(self.mask.control_points, dtype=np.float64).reshape(-1, 3),
        )
        object.__setattr__(self, "_dense", dense)

    # -- lookups -------------------------------------------------------------------
    def action_unit(self, name: str) -> ActionUnit:
        """The AU called ``name``; InputError listing the rig's AUs when there is none."""
        for au in self.action_units:
            if au.name == name:
                return au
        raise InputError(f"unknown AU {name!r}; this rig has {', '.join(self.au_names())}")

    def au_names(self) -> list[str]:
        return [au.name for au in self.action_units]

    def zipper_keys(self) -> list:
        """Every zipper key ``(au_name, side)``, in the rig's order (left before right)."""
        return list(self._dense["keys"])

    def zipper(self, key) -> Zipper:
        name, side = self._check_key(key)
        return self.action_unit(name).zippers[side]

    def zipmax(self, key) -> float:
        return self.action_unit(self._check_key(key)[0]).zipmax

    def marker(self, key, z: float) -> np.ndarray:
        """(3,) float64: where the marker of zipper ``key`` sits at length ``z``."""
        return self.zipper(key).marker(z)

    def _check_key(self, key):
        if key not in self._dense["index"]:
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
        return {key: 0.0 for key in self._dense["keys"]}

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
                raise InputError(f"zipper {_key_text(key)}: expected a length, got {z!r}") from None
            if not (0.0 <= z <= zmax):
                raise InputError(f"zipper {_key_text(key)}: length {z} outside [0, {zmax}]")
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
        d = self._dense
        z = np.zeros(len(d["keys"]))
        index = d["index"]
        for key, value in pose.items():
            j = index.get(key)
            if j is None:
                self._check_key(key)
            z[j] = value
        if not np.all(np.isfinite(z)):
            raise InputError(f"zipper lengths must be finite numbers, got {dict(pose)}")
        return np.clip(z, 0.0, d["zipmax"])

    def _active_displacements(self, pose: Mapping) -> np.ndarray:
        """(J, Pa, 3): each zipper's summed displacement of the points muscles pull."""
        d = self._dense
        z = self.lengths(pose)
        c = np.clip(z[d["aff_zip"]], d["lmin"], d["lmax"]) - d["lmin"]
        return ((d["select"] * c) @ d["vec"]).reshape(len(d["keys"]), -1, 3)

    def displacements(self, pose: Mapping) -> np.ndarray:
        """(J, R*C, 3) float64: each zipper's summed displacement of every point, before
        zippers combine."""
        d = self._dense
        out = np.zeros((len(d["keys"]), len(d["rest"]), 3))
        out[:, d["active"]] = self._active_displacements(pose)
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
        d = self._dense
        disp = self._active_displacements(pose)  # (J, Pa, 3)
        mag = np.sqrt((disp * disp).sum(axis=2))  # (J, Pa)
        num = (mag[:, :, None] * disp).sum(axis=0)  # sum_j |d_j| d_j
        den = mag.sum(axis=0)  # sum_j |d_j|
        if d["tied"]:
            num = d["group"] @ num
            den = d["group"] @ den
        out = np.zeros_like(num)
        np.divide(num, den[:, None], out=out, where=den[:, None] > 0)
        points = d["rest"].copy()
        points[d["active"]] += out
        if d["tied"]:
            points[d["followers"]] = points[d["roots"]]
        return points.reshape(self.mask.control_points.shape)


def _key_text(key) -> str:
    name, side = key
    return f"{name} {side_name(side) if side in (0, 1) else side}"
