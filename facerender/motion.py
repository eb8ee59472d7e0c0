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

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from .errors import InputError
from .muscles.model import Symmetry

__all__ = ["Move", "Scene", "Script", "cosine_length", "frame_lengths", "script_from_keyframes", "check_script",
           "LENGTH_ATOL"]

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


def _scene_moves(scene: Scene, rig) -> dict:
    """{key: Move} for one scene, with ON partners added; InputError on a conflict."""
    out: dict = {}
    for move in scene.moves:
        au = rig.action_unit(move.au)
        if move.side not in au.sides:
            raise InputError(f"{au.name} has no side {move.side}; its sides are {list(au.sides)}")
        if move.key in out:
            raise InputError(f"{au.name} side {move.side} moves twice in one scene")
        out[move.key] = move
    for move in list(out.values()):
        au = rig.action_unit(move.au)
        if au.symmetry == Symmetry.ON:
            twin = (au.name, 1 - move.side)
            mirrored = Move(1 - move.side, au.name, move.xstart, move.displacement)
            if twin in out and out[twin] != mirrored:
                raise InputError(f"{au.name} has symmetry ON but its two sides move differently in one scene")
            out[twin] = mirrored
    return out


def check_script(script: Script, rig) -> None:
    """InputError if a move names an AU or side the rig lacks, or leaves [0, zipmax]."""
    for scene in script.scenes:
        for move in _scene_moves(scene, rig).values():
            zmax = rig.action_unit(move.au).zipmax
            for what, z in (("xstart", move.xstart), ("xstart + displacement", move.target)):
                if not -LENGTH_ATOL <= z <= zmax + LENGTH_ATOL:
                    raise InputError(f"{move.au} side {move.side}: {what} = {z} outside [0, {zmax}]")


def frame_lengths(script: Script, rig) -> list[dict]:
    """The pose of every frame of ``script``.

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
    check_script(script, rig)
    current = rig.rest_pose()
    zmax = {key: rig.zipmax(key) for key in current}
    frames = [dict(current)]
    jumps = []
    for number, scene in enumerate(script.scenes, start=1):
        moves = _scene_moves(scene, rig)
        for key, move in moves.items():
            if abs(move.xstart - current[key]) > LENGTH_ATOL:
                jumps.append(f"scene {number}: {key[0]} side {key[1]} at {current[key]:g} starts from {move.xstart:g}")
        n = scene.num_frames
        for k in range(1, n + 1):
            for key, move in moves.items():
                z = move.target if k == n else cosine_length(move.xstart, move.displacement, k, n)
                current[key] = min(max(z, 0.0), zmax[key])
            frames.append(dict(current))
    if jumps:
        where = f"{script.source}: " if script.source else ""
        more = f" (and {len(jumps) - 3} more)" if len(jumps) > 3 else ""
        warnings.warn(f"{where}moves start away from the current length, so the face jumps: "
                      f"{'; '.join(jumps[:3])}{more}", stacklevel=2)
    return frames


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
