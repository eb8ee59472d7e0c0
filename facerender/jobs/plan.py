"""Planning frames as jobs: which frames to make, their poses, names and resume hashes.

A job is everything one frame needs besides the worker's fixed state (the face, the
loaded scene): its number, its pose, its file name and the hash of the settings that
made it. Planning computes only the frames asked for (:class:`facerender.motion.Timeline`
evaluates each frame alone), so ``--frames 0:1`` of a script of 10^9 frames costs two.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .. import __version__

__all__ = ["FrameJob", "frame_name", "settings_hash", "plan_frames", "PoseList", "shutter_times"]


@dataclass(frozen=True)
class FrameJob:
    """One frame to make.

    Attributes
    ----------
    index : int
        The frame number (0 is the script's initial state).
    pose : dict {(au_name, side): length}
    name : str
        The output file's name (``frame_0007.exr``).
    settings_hash : str or None
        What the frame's header records for ``--resume`` (None for meshes).
    subposes : tuple of dict
        Motion blur: the poses at the sub-frame times within the shutter
        (:func:`shutter_times`); empty without blur.
    """

    index: int
    pose: dict
    name: str
    settings_hash: str | None = None
    subposes: tuple = ()


def frame_name(k: int, ext: str = "exr") -> str:
    """``frame_0007.exr``: the file name of frame ``k``."""
    return f"frame_{k:04d}.{ext}"


def settings_hash(settings, variant: str, script_text: str, scene_text: str, mask, pose) -> str:
    """A 16-hex-digit digest of everything that shapes a frame's pixels: the render
    settings, the variant, the script's and the scene file's text, the mask's control
    points, the pose and facerender's version."""
    h = hashlib.sha256()
    s = asdict(settings)
    s["variant"] = variant
    h.update(json.dumps(s, sort_keys=True, default=str).encode())
    h.update(script_text.encode())
    h.update(scene_text.encode())
    h.update(np.ascontiguousarray(mask.control_points, np.float64).tobytes())
    h.update(json.dumps(sorted((f"{k[0]}.{k[1]}", round(float(v), 12)) for k, v in pose.items())).encode())
    h.update(__version__.encode())
    return h.hexdigest()[:16]


class PoseList:
    """A list of poses as a pose source (what :class:`facerender.motion.Timeline` is for
    a script): ``len()`` and ``pose(k)``."""

    def __init__(self, poses):
        self.poses = list(poses)

    def __len__(self) -> int:
        return len(self.poses)

    def pose(self, k: int) -> dict:
        return self.poses[k]

    def pose_at(self, t: float) -> dict:
        """The pose at fractional frame ``t``: linear between the two frames around it
        (a list has no curve between its poses; a script's Timeline has the cosine one)."""
        k = min(int(np.floor(t)), len(self.poses) - 1)
        f = float(t) - k
        if f <= 0.0 or k + 1 >= len(self.poses):
            return dict(self.poses[k])
        a, b = self.poses[k], self.poses[k + 1]
        return {key: (1.0 - f) * float(a.get(key, 0.0)) + f * float(b.get(key, 0.0)) for key in set(a) | set(b)}


def shutter_times(k: int, shutter: float, samples: int, count: int) -> list[float]:
    """The sub-frame times of frame ``k``: ``samples`` stratified midpoints of the shutter
    interval ``[k - shutter / 2, k + shutter / 2]`` (centred on the frame), clamped to the
    sequence ``[0, count - 1]``.

    >>> shutter_times(4, 0.5, 4, 10)
    [3.8125, 3.9375, 4.0625, 4.1875]
    """
    return [min(max(k + shutter * ((i + 0.5) / samples - 0.5), 0.0), count - 1.0) for i in range(samples)]

def plan_frames(poses, frames, ext: str, out: Path, *, resume: bool = False, hash_of=None, is_done=None,
                shutter: float = 0.0, motion_samples: int = 1):
    """The jobs for ``frames`` of a pose source, and the frames ``--resume`` skips.

    Parameters
    ----------
    poses : Timeline or PoseList
        ``pose(k)`` for each frame asked for (only those are computed).
    frames : iterable of int
    ext : str
        The file type (``exr``, ``obj``, ``ply``).
    out : Path
        The output folder (for the resume check).
    resume : bool
        Skip frames whose file is done (``is_done(path, hash)``).
    hash_of : callable(pose) -> str, optional
        The settings hash of a frame (EXR frames); None: no hash.
    is_done : callable(path, hash) -> bool, optional
        Default: the file exists.
    shutter : float
        Motion blur's open fraction of a frame (0: none); then each job carries the poses
        ``poses.pose_at(t)`` at its :func:`shutter_times`.
    motion_samples : int

    Returns
    -------
    jobs : list of FrameJob
    skipped : list of int
    """
    jobs, skipped = [], []
    done = is_done or (lambda path, h: path.is_file())
    for k in frames:
        pose = poses.pose(k)
        subs = ()
        if shutter > 0 and motion_samples > 1:
            subs = tuple(poses.pose_at(t) for t in shutter_times(k, shutter, motion_samples, len(poses)))
        job = FrameJob(int(k), pose, frame_name(k, ext), hash_of(pose) if hash_of else None, subs)
        if resume and done(Path(out) / job.name, job.settings_hash):
            skipped.append(job.index)
            continue
        jobs.append(job)
    return jobs, skipped
