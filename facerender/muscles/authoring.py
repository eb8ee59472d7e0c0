"""Building an Action Unit from picks: what an Action Unit editor needs on the model side.

The thesis asks for "an ActionUnit editor" to build the chapter-3 AUs (section 7.5). A
user picks the control points a muscle pulls, sets its direction, mobility and its
affector's range, tries it with a test zipper, and saves thesis-format files. The page
only forwards those events; the values and their rules are here, tested without a
browser (the files are written by :func:`facerender.files.rig.save_au`):

- :func:`draft_au` builds a whole :class:`ActionUnit` from the *left* side's affectors
  (``[(lmin, lmax, [Muscle or Hinge, ...]), ...]``): for symmetry OFF and ON the right
  side is the mirror image (:func:`mirror_strand`, columns ``c -> C - 1 - c``, x negated),
  a MEDIAL AU has the one side; the files are named as the thesis names them
  (``AU26L_0.mus``, section 5.3), hinges ``AU26_0.hinge``;
- :func:`with_action_unit` is a rig with that AU added (or put in place of the one of
  its name), for the test zipper;
- :func:`check_action_unit` says, in words, what is wrong with a draft on a mask: a point
  outside the grid, a muscle with more than ten points, a fold (a triangle turned over
  against the rest face) at intensity A, C or E.

>>> from facerender.muscles import Muscle, Symmetry
>>> up = Muscle((0.0, 0.0, 1.0), 1.0, ((3, 9), (3, 10)))
>>> au = draft_au("AU90", [(0.0, 0.05, [up])], zipmax=0.05, origin=(0.2, -0.1, 0.2), point=(0.2, -0.1, 0.15))
>>> [z.label for z in au.zippers], au.zippers[1].affectors[0].muscles[0].points
(['AU90L', 'AU90R'], ((3, 6), (3, 5)))
>>> au.zippers[1].affectors[0].files
('data/AU90R_0.mus',)
"""

from __future__ import annotations

import numpy as np

from .model import ActionUnit, Affector, Hinge, Muscle, Symmetry, Zipper

__all__ = ["mirror_strand", "mirror_zipper", "draft_au", "with_action_unit", "check_action_unit",
           "CHECK_LEVELS"]

#: The intensities a draft is checked at for folds (FACS letters; facerender.muscles.facs).
CHECK_LEVELS = ("A", "C", "E")


def _mirror_vec(v) -> tuple:
    return (-float(v[0]), *(float(x) for x in v[1:]))


def mirror_strand(strand, cols: int = 16):
    """The mirror image of a Muscle or Hinge across the midline (the right side's twin
    of a left-side strand): columns ``c -> cols - 1 - c``, x negated."""
    points = tuple((r, cols - 1 - c) for r, c in strand.points)
    if isinstance(strand, Hinge):
        # the mirrored axis runs the other way, so the turn keeps its sense: swap a and b
        return Hinge(strand.joint, _mirror_vec(strand.b), _mirror_vec(strand.a), strand.rate, points, strand.weights)
    return Muscle(_mirror_vec(strand.direction), strand.mobility, points)


def _label(name: str, side: str) -> str:
    return f"{name}{side}"


def _files(name: str, side: str, affectors) -> list:
    """The thesis' naming: ``AU4L_0.mus`` ... one file a strand, numbered through the side."""
    out, k = [], 0
    for _, _, strands in affectors:
        names = []
        for s in strands:
            names.append(f"data/{name}{side}_{k}.{'hinge' if isinstance(s, Hinge) else 'mus'}")
            k += 1
        out.append(tuple(names))
    return out


def mirror_zipper(zipper: Zipper, name: str, cols: int = 16) -> Zipper:
    """The right side's zipper for a left one: positions, strands and file names mirrored."""
    spec = [(a.lmin, a.lmax, [mirror_strand(m, cols) for m in a.muscles]) for a in zipper.affectors]
    files = _files(name, "R", spec)
    affectors = tuple(Affector(lo, hi, tuple(ms), fs) for (lo, hi, ms), fs in zip(spec, files))
    return Zipper(_mirror_vec(zipper.origin), _mirror_vec(zipper.point), _label(name, "R"),
                  _mirror_vec(zipper.label_pos), affectors)


def draft_au(name: str, affectors, *, zipmax: float, origin, point, color=(1.0, 0.6, 0.2),
             symmetry: Symmetry = Symmetry.OFF, label_pos=None, cols: int = 16) -> ActionUnit:
    """An ActionUnit from its left side (the only side of a MEDIAL AU).

    Parameters
    ----------
    name : str
        ``"AU26"``.
    affectors : sequence of (lmin, lmax, sequence of Muscle or Hinge)
        The left side's affectors, in order; ``0 <= lmin <= lmax <= zipmax``.
    zipmax : float
    origin, point : (3,) float
        The left zipper's static end and moving end (mask units).
    color : (3,) float
    symmetry : Symmetry
    label_pos : (2,) float, optional
        Default ``(point x, point z)``.
    cols : int
        The grid's columns (for the mirror).

    Raises
    ------
    ValueError
        What the structures reject (an affector range outside [0, zipmax], ...).
    """
    symmetry = Symmetry(symmetry)
    for lmin, lmax, strands in affectors:
        if not 0.0 <= lmin <= lmax <= zipmax:
            raise ValueError(f"{name}: an affector needs 0 <= lmin <= lmax <= zipmax ({zipmax}), got {lmin}, {lmax}")
        if not strands:
            raise ValueError(f"{name}: an affector needs at least one muscle")
    side = "" if symmetry == Symmetry.MEDIAL else "L"
    files = _files(name, side, affectors)
    left = Zipper(tuple(origin), tuple(point), _label(name, side or ""),
                  tuple(label_pos) if label_pos is not None else (float(point[0]), float(point[2])),
                  tuple(Affector(lo, hi, tuple(ms), fs) for (lo, hi, ms), fs in zip(affectors, files)))
    zippers = (left,) if symmetry == Symmetry.MEDIAL else (left, mirror_zipper(left, name, cols))
    return ActionUnit(name, tuple(color), zipmax, symmetry, zippers)


def with_action_unit(rig, au: ActionUnit):
    """``rig`` with ``au`` in place of the AU of its name, or added after the others."""
    from .rig import Rig

    names = [a.name for a in rig.action_units]
    aus = list(rig.action_units)
    if au.name in names:
        aus[names.index(au.name)] = au
    else:
        aus.append(au)
    return Rig(rig.mask, tuple(aus), rig.source, rig.rule)


def check_action_unit(au: ActionUnit, rig, mesh=None) -> list[str]:
    """What is wrong with ``au`` on ``rig``'s mask, in words; [] when nothing is.

    Checks the grid (every point inside it) and folds: at each of :data:`CHECK_LEVELS`
    (every zipper of the AU pulled together), no triangle of the skin may turn over
    against the rest face (:func:`facerender.skin.folds.flipped`).

    Parameters
    ----------
    au : ActionUnit
    rig : Rig
        Supplies the mask (and the rule, for AUs that share points with others).
    mesh : SkinMesh, optional
        A tessellation of the mask to check on (default a coarse one, 8000 vertices).
    """
    from ..errors import InputError
    from ..skin.folds import flipped
    from ..skin.tessellate import tessellate
    from .facs import INTENSITY

    rows, cols = rig.mask.shape
    problems = []
    for side, aff, strand in au.strands():
        for r, c in strand.points:
            if not (0 <= r < rows and 0 <= c < cols):
                problems.append(f"{au.name} {('left', 'right')[side] if len(au.zippers) == 2 else 'medial'}: "
                                f"control point ({r}, {c}) outside the {rows} x {cols} grid")
    if problems:
        return problems
    try:
        test = with_action_unit(rig, au)
    except (InputError, ValueError) as exc:
        return [str(exc)]
    mesh = mesh if mesh is not None else tessellate(rig.mask, 8000, dtype=np.float64)
    rest = rig.mask.control_points
    for level in CHECK_LEVELS:
        pose = {key: INTENSITY[level] * au.zipmax for key in au.keys()}
        n = int(flipped(mesh, rest, test.control_points(pose)).sum())
        if n:
            problems.append(f"{au.name}{level} folds the skin: {n} triangles turn over")
    return problems

