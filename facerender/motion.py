"""Motion: scripts of scenes of moves, and the thesis' cosine contraction curve (ch. 6).

A :class:`Script` is a list of :class:`Scene` s; a scene lasts ``num_frames`` frames and
holds simultaneous :class:`Move` s, each taking one zipper from ``xstart`` by
``displacement`` (Appendix A.1 ``Script``/``Scene``/``Move``; file format in
:mod:`facerender.files.scr`).

Frame k of a scene of n frames (k = 1..n) puts a moving zipper at ::

    z_k = xstart + displacement * (1 - cos(pi k / n)) / 2

the closed form of thesis eqs. 6.13-6.19 (their sum of per-frame steps
``pi d / 2n sin(pi t / n)`` drifts; this does not): zero velocity at both ends and
exactly ``xstart + displacement`` at k = n.

Frame 0 of the sequence is the initial state (every zipper at 0); scene s owns the next
n_s frames; zippers a scene does not move hold their lengths. A move whose xstart
differs from the zipper's current length starts from xstart (a jump), with one warning
for the whole script. A move on one side of an AU whose symmetry is ON moves the other
side the same way (unless the scene moves that side too, identically).

Notes
-----
==================  ============================================
quantity            unit / range
==================  ============================================
xstart, z_k         mask units, in [0, zipmax]
displacement        mask units, xstart + displacement in [0, zipmax]
num_frames          frames, >= 1
==================  ============================================
"""

from __future__ import annotations

import bisect
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from .errors import InputError
from .muscles.model import Symmetry

__all__ = ["Move", "Scene", "Script", "Timeline", "cosine_length", "frame_lengths", "script_from_keyframes",
           "check_script", "check_move", "scene_moves", "LENGTH_ATOL"]

# Two zipper lengths closer than this (mask units) are the same: an xstart that matches
# the current length within it starts smoothly, and a target may overshoot [0, zipmax]
# by this much (text rounding) before it is an error.
LENGTH_ATOL = 1e-9


@dataclass(frozen=True)
class Move:
    """One zipper's move within a scene.

    Attributes
    ----------
    side : int
        0 = left, 1 = right (MEDIAL AUs: 0).
    au : str
        The AU's name (``"AU2"``).
    xstart : float
        The zipper length when the move starts.
    displacement : float
        The change of length over the scene (negative to relax).
    """

    side: int
    au: str
    xstart: float
    displacement: float

    def __post_init__(self):
        object.__setattr__(self, "side", int(self.side))
        object.__setattr__(self, "xstart", float(self.xstart))
        object.__setattr__(self, "displacement", float(self.displacement))

    @property
    def key(self) -> tuple:
        return (self.au, self.side)

    @property
    def target(self) -> float:
        return self.xstart + self.displacement


@dataclass(frozen=True)
class Scene:
    """Simultaneous moves over ``num_frames`` frames."""

    num_frames: int
    moves: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "num_frames", int(self.num_frames))
        object.__setattr__(self, "moves", tuple(self.moves))
        if self.num_frames < 1:
            raise ValueError(f"a scene lasts at least one frame, got {self.num_frames}")


@dataclass(frozen=True)
class Script:
    """A sequence of scenes; ``source`` (not compared) is the file it came from."""

    scenes: tuple
    source: Path | None = field(default=None, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "scenes", tuple(self.scenes))

    @property
    def num_frames(self) -> int:
        """Frames in the whole sequence: frame 0 plus every scene's."""
        return 1 + sum(s.num_frames for s in self.scenes)


def cosine_length(xstart: float, displacement: float, k, n: int):
    """Zipper length at frame k of n (thesis eqs. 6.13-6.19, closed form).

    >>> cosine_length(0.0, 0.2, 4, 4)
    0.2
    >>> round(cosine_length(0.0, 0.2, 2, 4), 12)
    0.1
    """
    if np.isscalar(k):
        return xstart + displacement * (1.0 - math.cos(math.pi * k / n)) / 2.0
    return xstart + displacement * (1.0 - np.cos(np.pi * np.asarray(k, dtype=np.float64) / n)) / 2.0


def scene_moves(scene: Scene, units) -> dict:
    """{key: Move} for one scene, with ON partners added; InputError on a conflict.

    ``units`` is anything that looks AUs up by name (a Rig, or
    :class:`facerender.muscles.model.ActionUnits`).
    """
    out: dict = {}
    for move in scene.moves:
        au = units.action_unit(move.au)
        if move.side not in au.sides:
            raise InputError(f"{au.name} has no side {move.side}; its sides are {list(au.sides)}")
        if move.key in out:
            raise InputError(f"{au.name} side {move.side} moves twice in one scene")
        out[move.key] = move
    for move in list(out.values()):
        au = units.action_unit(move.au)
        if au.symmetry == Symmetry.ON:
            twin = (au.name, 1 - move.side)
            mirrored = Move(1 - move.side, au.name, move.xstart, move.displacement)
            if twin in out and out[twin] != mirrored:
                raise InputError(f"{au.name} has symmetry ON but its two sides move differently in one scene")
            out[twin] = mirrored
    return out


def check_move(move: Move, units, what: str | None = None) -> None:
    """InputError if ``move`` leaves its AU's [0, zipmax] (text rounding of LENGTH_ATOL
    allowed): the one range check of a script's lengths. ``what`` names the move in the
    message (default ``"AU1 side 0"``)."""
    au = units.action_unit(move.au)
    what = what or f"{au.name} side {move.side}"
    from .files.tokens import number_text as f  # numbers as given: 0.2000001, never 0.2

    span = f"{au.name}'s [0, {f(au.zipmax)}]"
    if not -LENGTH_ATOL <= move.xstart <= au.zipmax + LENGTH_ATOL:
        raise InputError(f"{what}: xstart = {f(move.xstart)} outside {span}")
    if not -LENGTH_ATOL <= move.target <= au.zipmax + LENGTH_ATOL:
        raise InputError(f"{what}: xstart + displacement = {f(move.xstart)} + {f(move.displacement)} = "
                         f"{f(move.target)} outside {span}")


def check_script(script: Script, units) -> None:
    """InputError if a move names an AU or side the rig lacks, or leaves [0, zipmax]."""
    for scene in script.scenes:
        for move in scene_moves(scene, units).values():
            check_move(move, units)


class Timeline:
    """The pose of every frame of a script, each computed alone in closed form.

    Construction walks the scenes once (O(scenes), not O(frames)) to learn each
    scene's first frame and the lengths it starts from; :meth:`pose` then finds frame k's
    scene by bisection and evaluates the cosine curve there. A script of 10^12 frames
    costs what its scenes cost; only the frames asked for are ever computed.

    Parameters
    ----------
    script : Script
    rig : facerender.muscles.Rig
        Checked against (:func:`check_script`).

    Warns
    -----
    UserWarning
        Once, when moves start away from the current length (the face jumps).
    """

    def __init__(self, script: Script, rig):
        check_script(script, rig)
        self.script = script
        self.rig = rig
        rest = rig.rest_pose()
        self._zmax = {key: rig.zipmax(key) for key in rest}
        self._rest = rest
        self._first: list[int] = []  # first frame of each scene
        self._scenes: list[tuple] = []  # (start lengths, moves, num_frames)
        current, frame = dict(rest), 1
        jumps = []
        for number, scene in enumerate(script.scenes, start=1):
            moves = scene_moves(scene, rig)
            for key, move in moves.items():
                if abs(move.xstart - current[key]) > LENGTH_ATOL:
                    jumps.append(f"scene {number}: {key[0]} side {key[1]} at {current[key]:g} "
                                 f"starts from {move.xstart:g}")
            self._first.append(frame)
            self._scenes.append((dict(current), moves, scene.num_frames))
            for key, move in moves.items():
                current[key] = min(max(move.target, 0.0), self._zmax[key])
            frame += scene.num_frames
        self.num_frames = frame
        #: One line a jump (a move starting away from the current length).
        self.jumps = jumps
        if jumps:
            where = f"{script.source}: " if script.source else ""
            more = f" (and {len(jumps) - 3} more)" if len(jumps) > 3 else ""
            warnings.warn(f"{where}moves start away from the current length, so the face jumps: "
                          f"{'; '.join(jumps[:3])}{more}", stacklevel=2)

    def __len__(self) -> int:
        return self.num_frames

    def pose(self, k: int) -> dict:
        """The full pose {(au_name, side): length} of frame ``k`` (0 is the rest pose).

        Raises
        ------
        IndexError
            ``k`` outside 0..num_frames - 1.
        """
        k = int(k)
        if not 0 <= k < self.num_frames:
            raise IndexError(f"frame {k} outside 0..{self.num_frames - 1}")
        if k == 0:
            return dict(self._rest)
        s = bisect.bisect_right(self._first, k) - 1
        start, moves, n = self._scenes[s]
        j = k - self._first[s] + 1  # 1..n within the scene
        pose = dict(start)
        for key, move in moves.items():
            z = move.target if j == n else cosine_length(move.xstart, move.displacement, j, n)
            pose[key] = min(max(z, 0.0), self._zmax[key])
        return pose

    def pose_at(self, t: float) -> dict:
        """The pose at a fractional frame ``t`` in [0, num_frames - 1]: the cosine curve
        evaluated between frames, in closed form (motion blur's sub-frames).

        Frame k's scene s (k = first_s .. first_s + n_s - 1) owns the times
        ``(first_s - 1, first_s + n_s - 1]``; there ``j = t - first_s + 1`` runs over
        ``(0, n_s]`` and each moving zipper is at ``xstart + d (1 - cos(pi j / n_s)) / 2``.
        At an integer ``t`` this is :meth:`pose` exactly.

        Raises
        ------
        IndexError
            ``t`` outside [0, num_frames - 1].
        """
        t = float(t)
        if not 0.0 <= t <= self.num_frames - 1:
            raise IndexError(f"time {t} outside 0..{self.num_frames - 1}")
        if t == int(t):
            return self.pose(int(t))
        s = bisect.bisect_right(self._first, math.ceil(t)) - 1
        start, moves, n = self._scenes[s]
        j = t - self._first[s] + 1.0  # in (0, n)
        pose = dict(start)
        for key, move in moves.items():
            pose[key] = min(max(cosine_length(move.xstart, move.displacement, j, n), 0.0), self._zmax[key])
        return pose

    def scene_end(self, s: int) -> dict:
        """The pose at the last frame of scene ``s`` (0-based): the keyframe it reaches."""
        return self.pose(self._first[s] + self._scenes[s][2] - 1)


def frame_lengths(script: Script, rig) -> list[dict]:
    """The pose of every frame of ``script`` (:class:`Timeline`, all frames).

    Parameters
    ----------
    script : Script
    rig : facerender.muscles.Rig

    Returns
    -------
    list of dict {(au_name, side): length}
        ``script.num_frames`` full poses (every zipper key); frame 0 is the rest pose.

    Raises
    ------
    InputError
        For moves the rig cannot make (:func:`check_script`).
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        timeline = Timeline(script, rig)
    for w in caught:
        warnings.warn(w.message, stacklevel=2)
    return [timeline.pose(k) for k in range(len(timeline))]


def _exact_displacement(xstart: float, target: float) -> float:
    """A displacement d with ``xstart + d == target`` exactly in floating point."""
    d = target - xstart
    for _ in range(8):
        got = xstart + d
        if got == target:
            return d
        d = float(np.nextafter(d, math.inf if got < target else -math.inf))
    return target - xstart


def script_from_keyframes(keyframes: Iterable[tuple[int, Mapping]], source: Path | None = None) -> Script:
    """The script whose frames pass exactly through the given keyframes.

    Parameters
    ----------
    keyframes : iterable of (n_frames, pose)
        Scene by scene: reach ``pose`` (keys not given: 0) over ``n_frames`` frames,
        starting from the previous keyframe (the first from rest). For an AU with
        symmetry ON, give both sides the same length (:meth:`Rig.symmetric`).

    Returns
    -------
    Script
        ``frame_lengths(script, rig)[sum of the first s n_frames]`` equals keyframe s
        exactly, for every zipper.
    """
    keyframes = [(int(n), dict(pose)) for n, pose in keyframes]
    keys: list = []
    for _, pose in keyframes:
        keys += [k for k in pose if k not in keys]
    current = {key: 0.0 for key in keys}
    scenes = []
    for n, pose in keyframes:
        moves = []
        for key in keys:
            target = float(pose.get(key, 0.0))
            if target != current[key]:
                name, side = key
                moves.append(Move(side, name, current[key], _exact_displacement(current[key], target)))
                current[key] = target
        scenes.append(Scene(n, tuple(moves)))
    return Script(tuple(scenes), source)
