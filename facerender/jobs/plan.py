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

__all__ = ["FrameJob", "frame_name", "settings_hash", "plan_frames", "PoseList"]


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
    """

    index: int
    pose: dict
    name: str
    settings_hash: str | None = None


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


def plan_frames(poses, frames, ext: str, out: Path, *, resume: bool = False, hash_of=None, is_done=None):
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

    Returns
    -------
    jobs : list of FrameJob
    skipped : list of int
    """
    jobs, skipped = [], []
    done = is_done or (lambda path, h: path.is_file())
    for k in frames:
        pose = poses.pose(k)
        job = FrameJob(int(k), pose, frame_name(k, ext), hash_of(pose) if hash_of else None)
        if resume and done(Path(out) / job.name, job.settings_hash):
            skipped.append(job.index)
            continue
        jobs.append(job)
    return jobs, skipped
