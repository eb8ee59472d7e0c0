"""An Action Unit being built in the editor (thesis 7.5: "an ActionUnit editor").

An :class:`AuDraft` is the few things a user sets: the AU's number, symmetry, zipmax, the
active range of its one affector, and its muscles (the control points each pulls, its
direction, its mobility), for the left side (or the one MEDIAL side). :meth:`AuDraft.action_unit`
makes the thesis' structure from it (chapter 5: ActionUnit -> Zipper -> Affector ->
Muscle): the right side mirrors the left (column ``c`` -> ``C - 1 - c``, x negated), each
zipper sits in front of its muscles' points and its strip runs the way they pull. Every
value is checked where it is set (:meth:`AuDraft.with_`), so a bad one changes nothing.

Notes
-----
==============  ===============================================================
quantity        unit / range
==============  ===============================================================
zipmax          mask units, (0, 1]
lmin, lmax      mask units, 0 <= lmin <= lmax <= zipmax
mobility        (0, MAX_MOBILITY]
direction       any non-zero 3-vector (normalised by the arithmetic)
points          (row, col) of the mask's grid, 1 to 10 a muscle
==============  ===============================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from ..limits import MAX_MOBILITY
from ..muscles.model import MAX_MUSCLE_POINTS, ActionUnit, Muscle, Symmetry

__all__ = ["MuscleDraft", "AuDraft", "MAX_DRAFT_MUSCLES", "ZIPPER_OFFSET"]

MAX_DRAFT_MUSCLES = 10
#: A zipper sits this far in front of (toward -y) the mean of its muscles' points.
ZIPPER_OFFSET = 0.03
#: Draft colour (r, g, b in [0, 1]).
DRAFT_COLOR = (1.0, 0.55, 0.1)


@dataclass(frozen=True)
class MuscleDraft:
    """One muscle: the control points it pulls, its direction, its mobility."""

    points: tuple = ()
    direction: tuple = (0.0, 0.0, 1.0)
    mobility: float = 0.5


@dataclass(frozen=True)
class AuDraft:
    """The AU being built.

    Examples
    --------
    >>> d = AuDraft(30).with_muscle(MuscleDraft(((9, 10), (9, 11)), (0.0, 0.0, 1.0), 0.5))
    >>> au = d.action_unit((12, 16), np.zeros((12, 16, 3)))
    >>> au.name, [z.label for z in au.zippers], au.zippers[1].affectors[0].muscles[0].points
    ('AU30', ['AU30L', 'AU30R'], ((9, 5), (9, 4)))
    """

    number: int
    symmetry: Symmetry = Symmetry.OFF
    zipmax: float = 0.15
    lmin: float = 0.0
    lmax: float = 0.15
    muscles: tuple = ()
    current: int | None = None
    test: float = 0.0

    @property
    def name(self) -> str:
        return f"AU{self.number}"

    # -- checked changes -------------------------------------------------------------
    def with_(self, field: str, value) -> "AuDraft":
        """This draft with ``field`` (``zipmax``, ``lmin``, ``lmax``, ``mobility`` of the
        current muscle, ``test``) set to ``value``; InputError, naming the field and its
        range, for a value that is not a number in range."""
        try:
            v = float(str(value).strip()) if not isinstance(value, (int, float)) or isinstance(value, bool) else float(value)
        except ValueError:
            v = math.nan
        if isinstance(value, bool) or not math.isfinite(v):
            raise InputError(f"{field}: expected a number, got {value!r}")
        if field == "zipmax":
            if not 0.0 < v <= 1.0:
                raise InputError(f"zipmax: expected a length in (0, 1] mask units, got {v:g}")
            return replace(self, zipmax=v, lmin=min(self.lmin, v), lmax=min(self.lmax, v), test=min(self.test, v))
        if field in ("lmin", "lmax", "test"):
            lo = self.lmin if field == "lmax" else 0.0
            hi = self.lmax if field == "lmin" else self.zipmax
            if not lo <= v <= hi:
                raise InputError(f"{field}: expected a length in [{lo:g}, {hi:g}], got {v:g}")
            return replace(self, **{field: v})
        if field == "mobility":
            if not 0.0 < v <= MAX_MOBILITY:
                raise InputError(f"mobility: expected a number in (0, {MAX_MOBILITY:g}], got {v:g}")
            return self._with_current(mobility=v)
        raise InputError(f"no AU setting {field!r}")

    def _with_current(self, **changes) -> "AuDraft":
        if self.current is None:
            raise InputError("add a muscle first")
        muscles = list(self.muscles)
        muscles[self.current] = replace(muscles[self.current], **changes)
        return replace(self, muscles=tuple(muscles))

    def with_muscle(self, muscle: MuscleDraft | None = None) -> "AuDraft":
        if len(self.muscles) >= MAX_DRAFT_MUSCLES:
            raise InputError(f"an AU side has at most {MAX_DRAFT_MUSCLES} muscles here")
        return replace(self, muscles=self.muscles + (muscle or MuscleDraft(),), current=len(self.muscles))

    def without_muscle(self, index: int) -> "AuDraft":
        muscles = self.muscles[:index] + self.muscles[index + 1:]
        return replace(self, muscles=muscles, current=(len(muscles) - 1) if muscles else None)

    def toggled(self, point) -> "AuDraft":
        """The current muscle with ``point`` (row, col) added, or removed if it had it."""
        if self.current is None:
            raise InputError("add a muscle first")
        pts = self.muscles[self.current].points
        p = (int(point[0]), int(point[1]))
        if p in pts:
            return self._with_current(points=tuple(q for q in pts if q != p))
        if len(pts) >= MAX_MUSCLE_POINTS:
            raise InputError(f"a muscle pulls at most {MAX_MUSCLE_POINTS} control points")
        return self._with_current(points=pts + (p,))

    def with_direction(self, direction) -> "AuDraft":
        d = np.asarray(direction, dtype=np.float64)
        n = float(np.linalg.norm(d))
        if not (np.all(np.isfinite(d)) and n > 1e-6):
            raise InputError("drag farther: the direction must not be zero")
        return self._with_current(direction=tuple(float(x) for x in d / n))

    # -- the thesis' structure ---------------------------------------------------------
    def ready(self) -> list[str]:
        """What is missing before the AU can be made (empty when it can)."""
        missing = []
        if not self.muscles:
            missing.append("no muscle yet: add one and pick the control points it pulls")
        missing += [f"muscle {i + 1} pulls no control point" for i, m in enumerate(self.muscles) if not m.points]
        return missing

    def action_unit(self, grid, rest) -> ActionUnit:
        """The ActionUnit (InputError if :meth:`ready` says something is missing), made by
        :func:`facerender.muscles.authoring.draft_au` (the right side mirrored).

        Parameters
        ----------
        grid : (R, C)
        rest : (R, C, 3) float
            The rest control points (where the zipper goes).
        """
        from ..muscles.authoring import draft_au

        missing = self.ready()
        if missing:
            raise InputError(f"{self.name}: " + "; ".join(missing))
        rest = np.asarray(rest, dtype=np.float64)
        pts = np.array([rest[r, c] for m in self.muscles for r, c in m.points])
        pull = sum(m.mobility * np.asarray(m.direction) for m in self.muscles)
        pull = pull / (np.linalg.norm(pull) or 1.0)
        point = pts.mean(axis=0) + np.array([0.0, -ZIPPER_OFFSET, 0.0])
        origin = point + max(self.zipmax, 0.05) * pull
        muscles = [Muscle(m.direction, m.mobility, m.points) for m in self.muscles]
        try:
            return draft_au(self.name, [(self.lmin, self.lmax, muscles)], zipmax=self.zipmax, origin=tuple(origin),
                            point=tuple(point), color=DRAFT_COLOR, symmetry=self.symmetry, cols=int(grid[1]))
        except ValueError as exc:
            raise InputError(str(exc)) from None

    @classmethod
    def from_action_unit(cls, au: ActionUnit) -> "AuDraft":
        """A draft of an existing AU: its first side's affectors' muscles, the widest range."""
        z = au.zippers[0]
        if any(not isinstance(m, Muscle) for a in z.affectors for m in a.muscles):
            raise InputError(f"{au.name} turns on a hinge: the AU editor builds muscle AUs (edit its .hinge file)")
        muscles = tuple(MuscleDraft(m.points, m.direction, m.mobility) for a in z.affectors for m in a.muscles)
        lmin = min(a.lmin for a in z.affectors)
        lmax = max(a.lmax for a in z.affectors)
        return cls(au.number or 0, au.symmetry, au.zipmax, lmin, lmax, muscles[:MAX_DRAFT_MUSCLES],
                   0 if muscles else None)
