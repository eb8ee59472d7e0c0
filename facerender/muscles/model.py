"""The muscle model's types: ActionUnit -> Zipper -> Affector -> Muscle.

Mirrors the thesis' structures (ch. 5.2, Appendix A.1) as frozen values, and fixes the
arithmetic the thesis leaves implicit (SPEC.md section 4; docs/muscles.md):

- a zipper length z lies in [0, zipmax]; its marker sits at
  ``zipper + z * unit(origin - zipper)``;
- an affector's contraction is ``c = clamp(z, lmin, lmax) - lmin``;
- a muscle moves each of its points by ``mobility * c * unit(dir)``; a sphincter draws its
  closed curve toward its centre, similar to itself (:class:`Sphincter`);
- within one zipper the displacements of a point add up;
- across different zippers (different AUs, or the two sides of one AU) the displacements
  ``d`` of one point combine as ``sum(|d| d) / sum(|d|)`` (zero when all are zero);
- tied control points form groups: every contribution that reaches a point of a group
  takes part in that rule, and the result moves every point of the group, so tied
  points stay coincident;
- the shape is a pure function of the pose, never of its history.

The arithmetic itself is :class:`facerender.muscles.rig.Rig`'s; this module holds the
values it works on, and :class:`ActionUnits`, the lookups every reader of AU names
(the rig, a script checked against it) shares.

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
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..limits import MIN_DIRECTION

__all__ = ["Symmetry", "Muscle", "Hinge", "Affector", "Sphincter", "Zipper", "ActionUnit", "ActionUnits",
           "ZipperKey", "side_name", "key_text", "MAX_SPHINCTER_POINTS"]

ZipperKey = tuple  # (au_name: str, side: int); side 0 = left, 1 = right

MAX_MUSCLE_POINTS = 10  # Muscle.pts[10] in face.h
MAX_HINGE_DEGREES = 90.0  # the most a hinge may turn a point (a jaw opens about 30 degrees)
#: A sphincter's closed curve: 3 to this many control points (the thesis, 7.6: sphincters
#: "require more control points than linear/parallel muscles").
MAX_SPHINCTER_POINTS = 64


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
        if math.hypot(*self.direction) < MIN_DIRECTION:
            raise ValueError(f"a muscle direction must not be (near) the zero vector, got {self.direction}")
        if not 1 <= len(self.points) <= MAX_MUSCLE_POINTS:
            raise ValueError(f"a muscle moves 1 to {MAX_MUSCLE_POINTS} points, got {len(self.points)}")

    @property
    def unit(self) -> np.ndarray:
        """(3,) float64: the normalised direction."""
        return _unit(self.direction)


@dataclass(frozen=True)
class Hinge:
    """A rotation about an axis: the jaw (our affector kind beside the thesis' Muscle).

    The thesis predicts that jaw rotation "will work correctly with this model" (section
    7.5, after Nahas et al.: "both kinds of actions could be reproduced by a movement of
    control points"). A hinge turns each of its control points about the axis through
    ``a`` and ``b`` by ``radians(rate) * c * weight`` for the affector's contraction ``c``:
    points of weight 1 ride the jaw rigidly (the chin), smaller weights fade the turn out
    up the cheeks. Positive angles turn by the right-hand rule about ``b - a``.

    Attributes
    ----------
    joint : str
        The joint's name (``"jaw"``); hinges of one name share one axis, and a rigid part
        (the lower teeth) turns with :meth:`facerender.muscles.Rig.joints`.
    a, b : (3,) tuple of float
        Two points on the axis (the right and left jaw joints), mask units, distinct.
    rate : float
        Degrees of turn per unit of contraction (per mask unit of zipper length).
    points : tuple of (row, col)
        The control points it turns, each once.
    weights : tuple of float
        One fall-off weight per point, in (0, 1].
    """

    joint: str
    a: tuple
    b: tuple
    rate: float
    points: tuple
    weights: tuple

    def __post_init__(self):
        object.__setattr__(self, "a", tuple(float(x) for x in self.a))
        object.__setattr__(self, "b", tuple(float(x) for x in self.b))
        object.__setattr__(self, "rate", float(self.rate))
        object.__setattr__(self, "points", tuple((int(r), int(c)) for r, c in self.points))
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))
        if not self.joint or any(ch.isspace() for ch in self.joint):
            raise ValueError(f"a hinge's joint name is one word, got {self.joint!r}")
        if len(self.a) != 3 or len(self.b) != 3 or not all(math.isfinite(x) for x in self.a + self.b):
            raise ValueError("a hinge's axis is two points of 3 finite floats")
        if self.a == self.b:
            raise ValueError("a hinge's axis needs two distinct points")
        if not math.isfinite(self.rate):
            raise ValueError(f"a hinge's rate must be finite, got {self.rate}")
        if not self.points or len(self.weights) != len(self.points):
            raise ValueError("a hinge turns at least one point, with one weight each")
        if len(set(self.points)) != len(self.points):
            raise ValueError("a hinge lists each point once")
        if not all(0.0 < w <= 1.0 for w in self.weights):
            raise ValueError(f"hinge weights lie in (0, 1], got {self.weights}")

    @property
    def axis(self) -> np.ndarray:
        """(3,) float64: the unit axis, ``unit(b - a)``."""
        return _unit(np.subtract(self.b, self.a))

    def turn(self, points: np.ndarray, angles) -> np.ndarray:
        """(N, 3) float64: ``points`` (N, 3) turned about the axis by ``angles`` (radians,
        scalar or (N,)): Rodrigues' rotation formula."""
        return rotate(points, self.a, self.axis, angles)


def rotate(points, pivot, axis, angles) -> np.ndarray:
    """(N, 3) float64: ``points`` turned about the line through ``pivot`` along the unit
    ``axis`` by ``angles`` (radians; scalar or (N,)), by Rodrigues' formula
    ``q cos t + (k x q) sin t + k (k . q)(1 - cos t)`` with ``q = p - pivot``. ``pivot``
    and ``axis`` are (3,), or (N, 3) for one line a point.

    >>> rotate([[0.0, 1.0, 0.0]], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], np.pi / 2).round(12).tolist()
    [[0.0, 0.0, 1.0]]
    """
    pivot = np.asarray(pivot, dtype=np.float64)
    q = np.atleast_2d(np.asarray(points, dtype=np.float64)) - pivot
    k = np.broadcast_to(np.asarray(axis, dtype=np.float64), q.shape)
    t = np.broadcast_to(np.asarray(angles, dtype=np.float64), q.shape[:1])[:, None]
    along = (q * k).sum(axis=1, keepdims=True) * k
    return pivot + along + (q - along) * np.cos(t) + np.cross(k, q) * np.sin(t)


@dataclass(frozen=True)
class Affector:
    """A bundle of muscles active while the zipper is between lmin and lmax.

    Attributes
    ----------
    lmin, lmax : float
        The active range of the zipper length, ``0 <= lmin <= lmax``.
    muscles : tuple of Muscle or Hinge
        The thesis' vector muscles, and our hinges (the jaw), acting in unison.
    files : tuple of str
        The muscle (and hinge) files as the .au file names them (``"data/AU1L_0.mus"``),
        one per muscle; kept so a written .au names the same files.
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

    @property
    def points(self) -> tuple:
        """Every control point the affector moves, once each, in order of first mention."""
        return tuple(dict.fromkeys(p for m in self.muscles for p in m.points))

    def unit_displacements(self, rest: np.ndarray) -> dict:
        """{(row, col): (3,) float64}: how far each point moves per unit contraction, the
        vector muscles' ``mobility * unit(dir)`` summed (``rest``, the mask's (R, C, 3)
        control points, is not needed by them). Hinges turn their points after the pulls
        (:class:`Hinge`, the rig's), so they add nothing here."""
        out: dict = {}
        for mus in self.muscles:
            if isinstance(mus, Hinge):
                continue
            step = mus.mobility * mus.unit
            for rc in mus.points:
                out[rc] = out.get(rc, 0.0) + step
        return out

    def reach(self) -> dict:
        """{(row, col): float}: the most this affector's vector muscles move each point,
        mask units (``(lmax - lmin) * |summed mobility * unit(dir)|``; the readers bound
        it; a hinge's turn is bounded where it is read)."""
        return {rc: (self.lmax - self.lmin) * float(np.linalg.norm(v))
                for rc, v in self.unit_displacements(None).items()}


@dataclass(frozen=True)
class Sphincter:
    """A sphincter: points on a closed curve drawn toward a centre, the "draw-string bag"
    (thesis fig. 5.4 and section 7.6; SPEC.md section 9: the orbicularis oris and oculi).

    Contracting by ``c``, the curve draws toward ``centre`` in the plane perpendicular to
    ``axis``, similar to itself: each point moves along its in-plane radius by
    ``mobility * c * rho / rho_max``, where ``rho`` is its in-plane distance from the
    centre at rest and ``rho_max`` the largest. The curve's length therefore shrinks by
    the fraction ``mobility * c / rho_max``, and the farthest point (a lip corner) moves by
    ``mobility * c``; a point on the axis does not move. Depth along the axis is
    untouched: a pucker's push forward is a plain muscle beside it.

    Attributes
    ----------
    lmin, lmax : float
        The active range of the zipper length, ``0 <= lmin <= lmax``.
    centre : (3,) tuple of float
        Mask units.
    axis : (3,) tuple of float
        Normal of the plane the curve contracts in (not unit length; normalised on use).
    mobility : float
        How far the farthest point moves per unit contraction (negative: the bag opens).
    points : tuple of (row, col)
        The curve's control points in order round it, 3 to :data:`MAX_SPHINCTER_POINTS`,
        none twice.
    """

    lmin: float
    lmax: float
    centre: tuple
    axis: tuple
    mobility: float
    points: tuple

    def __post_init__(self):
        object.__setattr__(self, "lmin", float(self.lmin))
        object.__setattr__(self, "lmax", float(self.lmax))
        object.__setattr__(self, "centre", tuple(float(x) for x in self.centre))
        object.__setattr__(self, "axis", tuple(float(x) for x in self.axis))
        object.__setattr__(self, "mobility", float(self.mobility))
        object.__setattr__(self, "points", tuple((int(r), int(c)) for r, c in self.points))
        if not 0.0 <= self.lmin <= self.lmax:
            raise ValueError(f"a sphincter needs 0 <= lmin <= lmax, got {self.lmin}, {self.lmax}")
        if len(self.centre) != 3 or len(self.axis) != 3 or not all(map(math.isfinite, self.centre + self.axis)):
            raise ValueError("a sphincter's centre and axis are 3 finite floats each")
        if math.hypot(*self.axis) < MIN_DIRECTION:
            raise ValueError(f"a sphincter's axis must not be (near) the zero vector, got {self.axis}")
        if not 3 <= len(self.points) <= MAX_SPHINCTER_POINTS or len(set(self.points)) != len(self.points):
            raise ValueError(f"a sphincter's curve has 3 to {MAX_SPHINCTER_POINTS} distinct points, "
                             f"got {len(self.points)}")

    @property
    def muscles(self) -> tuple:
        """No strands of its own (the curve is one; :meth:`unit_displacements`): what walks
        an affector's muscles (the catalog, the editor's authoring) passes it by."""
        return ()

    @property
    def files(self) -> tuple:
        return ()

    def contraction(self, z):
        """``clamp(z, lmin, lmax) - lmin``: how far the draw-string is pulled."""
        return np.clip(z, self.lmin, self.lmax) - self.lmin

    def radii(self, rest: np.ndarray) -> np.ndarray:
        """(K, 3) float64: each point's in-plane vector toward the centre at rest, from the
        mask's (R, C, 3) control points ``rest``."""
        a = _unit(self.axis)
        p = np.array([rest[r, c] for r, c in self.points], dtype=np.float64)
        v = np.asarray(self.centre) - p
        return v - (v @ a)[:, None] * a

    def unit_displacements(self, rest: np.ndarray) -> dict:
        """{(row, col): (3,) float64}: ``mobility * radius / rho_max`` per point.

        Raises
        ------
        ValueError
            Every point lies on the axis (the curve has no radius to draw in), or the
            contraction would draw the curve through its centre.
        """
        v = self.radii(rest)
        rho_max = float(np.linalg.norm(v, axis=1).max())
        if not rho_max > 0:
            raise ValueError("a sphincter's points all lie on its axis")
        if abs(self.mobility) * (self.lmax - self.lmin) >= rho_max and self.mobility > 0:
            raise ValueError(f"the sphincter would draw its curve through its centre: mobility x (lmax - lmin) = "
                             f"{self.mobility * (self.lmax - self.lmin):.4g}, the curve's largest radius "
                             f"{rho_max:.4g}")
        return {rc: self.mobility * vi / rho_max for rc, vi in zip(self.points, v)}

    def reach(self) -> dict:
        """{(row, col): float}: the most this sphincter moves each point, ``(lmax - lmin)
        * |mobility|`` (the farthest point's; the others move less)."""
        return {rc: (self.lmax - self.lmin) * abs(self.mobility) for rc in self.points}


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
    affectors : tuple of Affector or Sphincter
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
        return int(digits) if digits.isascii() and digits.isdigit() and len(digits) < 20 else None

    def keys(self) -> list:
        return [(self.name, s) for s in self.sides]

    def strands(self):
        """Every (side, affector, Muscle or Hinge) of the AU, in file order."""
        return [(s, aff, m) for s, z in enumerate(self.zippers) for aff in z.affectors for m in aff.muscles]

    def hinges(self) -> list:
        """The AU's hinges (each once, in file order)."""
        out = []
        for _, _, m in self.strands():
            if isinstance(m, Hinge) and m not in out:
                out.append(m)
        return out


class ActionUnits:
    """The Action Units of one rig, looked up by name (``"AU12"``).

    What a script or a FACS expression is checked against; a :class:`Rig` has one.

    Parameters
    ----------
    action_units : iterable of ActionUnit
        Names must not repeat.
    """

    def __init__(self, action_units):
        self.items = tuple(action_units)
        names = [au.name for au in self.items]
        if len(set(names)) != len(names):
            raise ValueError(f"AU names repeat in the rig: {names}")
        self._by_name = {au.name: au for au in self.items}

    def __iter__(self):
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def action_unit(self, name: str) -> ActionUnit:
        """The AU called ``name``; InputError listing the rig's AUs when there is none."""
        au = self._by_name.get(name)
        if au is None:
            raise InputError(f"unknown AU {name!r}; this rig has {', '.join(self.au_names())}")
        return au

    def au_names(self) -> list[str]:
        return [au.name for au in self.items]

    def zipper_keys(self) -> list:
        """Every zipper key ``(au_name, side)``, in order (left before right)."""
        return [key for au in self.items for key in au.keys()]


def key_text(key) -> str:
    """``("AU12", 0)`` -> ``"AU12 left"``: a zipper key as messages name it."""
    name, side = key
    return f"{name} {side_name(side) if side in (0, 1) else side}"
