"""An AU track (OpenFace, py-feat) as a facerender script: one pose a frame.

Each AU the rig has drives all of its zippers (the tools give one intensity per AU, not
per side). An intensity i on the 0-5 scale is a length through the FACS levels: 0 is
rest, 1-5 are A-E, ``INTENSITY`` of zipmax (15, 30, 55, 85, 100 %), linear in between.
Rows the tool did not track, or tracked with a confidence below ``min_confidence``, are
dropped (and counted); the rest are resampled to ``fps`` by linear interpolation in time,
holding the first and last kept values beyond them. Frame k of the script is the track at
``t0 + k / fps`` (t0: the file's first time), so it stays in step with the video, except
frame 0, which a script always starts at rest (SPEC.md section 5).

>>> [round(float(intensity_fraction(i)), 3) for i in (0, 1, 2.5, 5)]
[0.0, 0.15, 0.425, 1.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..limits import MAX_FPS, MAX_TRACK_FRAMES
from ..files.aucsv import MAX_INTENSITY, AUTrack, read_au_csv
from ..motion import Script, script_from_keyframes
from ..muscles.facs import INTENSITY

__all__ = ["TrackReport", "intensity_fraction", "track_poses", "script_from_track", "script_from_csv",
           "DEFAULT_MIN_CONFIDENCE", "DEFAULT_FPS"]

#: OpenFace's own examples treat rows below this confidence as failed tracking.
DEFAULT_MIN_CONFIDENCE = 0.8
DEFAULT_FPS = 24.0

_KNOTS = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
_FRACTIONS = np.array([0.0] + [INTENSITY[c] for c in "ABCDE"])


def intensity_fraction(intensity):
    """Zipper length / zipmax for an intensity on the 0-5 scale (FACS A-E at 1-5)."""
    return np.interp(np.clip(intensity, 0.0, MAX_INTENSITY), _KNOTS, _FRACTIONS)


@dataclass(frozen=True)
class TrackReport:
    """What became of a track: frames made, rows dropped, AUs used and not."""

    tool: str
    frames: int
    rows: int
    dropped: int
    other_faces: int
    mapped: tuple
    unmapped: tuple
    presence_only: tuple
    min_confidence: float
    fps: float

    def lines(self) -> list:
        """The report as text lines, for the command line."""
        out = [f"{self.tool}: {self.rows} rows -> {self.frames} frames at {self.fps:g} fps; "
               f"AUs used: {', '.join(f'AU{n}' for n in self.mapped) or 'none'}"]
        if self.dropped:
            out.append(f"skipped {self.dropped} of {self.rows} rows: no face tracked or "
                       f"confidence below {self.min_confidence:g}")
        if self.other_faces:
            out.append(f"left out {self.other_faces} rows of a second face in the same frame")
        if self.unmapped:
            out.append(f"not in the rig, ignored: {', '.join(f'AU{n}' for n in self.unmapped)}")
        if self.presence_only:
            out.append(f"presence only (no intensity), ignored: {', '.join(f'AU{n}' for n in self.presence_only)}")
        return out


def track_poses(track: AUTrack, rig, fps: float = DEFAULT_FPS,
                min_confidence: float = DEFAULT_MIN_CONFIDENCE) -> tuple[list, TrackReport]:
    """The pose of every frame at ``fps``, and a report.

    Returns
    -------
    (list of dict {(au_name, side): length}, TrackReport)
        Frame 0 is the rest pose; frame k >= 1 the track at ``t0 + k / fps``.

    Raises
    ------
    InputError
        A bad ``fps`` or ``min_confidence``, or no row left to use.
    """
    if not (0 < fps <= MAX_FPS):
        raise InputError(f"--fps must be a number in (0, {MAX_FPS:g}], got {fps}")
    if not 0.0 <= min_confidence <= 1.0:
        raise InputError(f"--min-confidence must be in [0, 1], got {min_confidence}")
    keep = track.success & (track.confidence >= min_confidence)
    if not keep.any():
        raise InputError(f"no row with a tracked face and confidence >= {min_confidence:g}", track.source)
    by_number = {au.number: au for au in rig.action_units if au.number is not None}
    mapped = tuple(n for n in track.intensities if n in by_number)
    unmapped = tuple(n for n in track.intensities if n not in by_number)
    t0 = float(track.times[0])
    span = float(track.times[-1]) - t0
    if span * fps >= MAX_TRACK_FRAMES:
        raise InputError(f"the track spans {span:g} s: {span * fps:.3g} frames at {fps:g} fps; a track makes at most "
                         f"{MAX_TRACK_FRAMES} (facerender.limits.MAX_TRACK_FRAMES)", track.source,
                         int(track.lines[-1]))
    n_frames = int(math.floor(span * fps + 1e-9)) + 1
    t = t0 + np.arange(n_frames) / fps
    poses = [rig.rest_pose()]
    tracks = {}
    for n in mapped:
        au = by_number[n]
        values = np.interp(t, track.times[keep], track.intensities[n][keep])
        tracks[au.name] = (au.keys(), intensity_fraction(values) * au.zipmax)
    for k in range(1, n_frames):
        pose = rig.rest_pose()
        for keys, lengths in tracks.values():
            for key in keys:
                pose[key] = float(lengths[k])
        poses.append(pose)
    report = TrackReport(track.tool, n_frames, len(track.times), int((~keep).sum()), track.other_faces, mapped,
                         unmapped, track.presence_only, float(min_confidence), float(fps))
    return poses, report


def script_from_track(track: AUTrack, rig, fps: float = DEFAULT_FPS,
                      min_confidence: float = DEFAULT_MIN_CONFIDENCE) -> tuple[Script, TrackReport]:
    """A script whose frames are :func:`track_poses`: a scene of one frame a frame."""
    poses, report = track_poses(track, rig, fps, min_confidence)
    return script_from_keyframes([(1, p) for p in poses[1:]], track.source), report


def script_from_csv(path, rig, fps: float = DEFAULT_FPS, min_confidence: float = DEFAULT_MIN_CONFIDENCE,
                    source_fps: float | None = None) -> tuple[Script, TrackReport]:
    """:func:`script_from_track` of :func:`~facerender.files.aucsv.read_au_csv`."""
    return script_from_track(read_au_csv(path, source_fps), rig, fps, min_confidence)
