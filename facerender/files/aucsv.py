"""Action Unit tracks from face-analysis tools: OpenFace 2.x and py-feat CSV files.

OpenFace 2.x (FeatureExtraction, FaceLandmarkVidMulti; its wiki "Output Format") writes
one row a frame: ``frame, [face_id,] timestamp, confidence, success, ...,
AU01_r .. AU45_r`` (intensity 0-5), ``AU01_c .. AU45_c`` (presence 0/1), with a space
after each comma of the header. py-feat (``Detector.detect_video(...).to_csv``) writes
``frame, FaceRectX, ..., FaceScore, ..., AU01 .. AU43, ...``: AU values in [0, 1] and no
usable time (its ``approx_time`` is whole seconds), so the video's frame rate is needed.

Both become an :class:`AUTrack`: times in seconds, each AU's intensity on OpenFace's 0-5
scale (py-feat's [0, 1] times 5: its AU values are detector outputs, not FACS-coded
intensities; we read them as intensity fractions), and per row whether the tool saw a
face and how sure it was. Rows for a second face in the same frame are left out (the one
with the highest confidence stays) and counted.

Notes
-----
===============  =========================================
quantity         unit / range
===============  =========================================
times            seconds, rising
intensities      0-5 (FACS A-E = 1-5)
confidence       [0, 1]
===============  =========================================
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, shorten
from ..limits import MAX_CSV_BYTES
from .tokens import read_input, split_lines

__all__ = ["AUTrack", "read_au_csv", "MAX_INTENSITY"]

MAX_INTENSITY = 5.0
# OpenFace clamps its regressors to [0, 5]; allow its text rounding.
_RANGE_ATOL = 1e-3

_OPENFACE_AU = re.compile(r"AU(\d+)_r")
_OPENFACE_PRESENCE = re.compile(r"AU(\d+)_c")
_PYFEAT_AU = re.compile(r"AU(\d+)")


@dataclass(frozen=True, eq=False)
class AUTrack:
    """Per-frame Action Unit intensities read from a CSV file.

    Attributes
    ----------
    source : Path
    tool : str
        ``"OpenFace"`` or ``"py-feat"``.
    times : (T,) float64
        Seconds, strictly rising.
    intensities : dict {AU number: (T,) float64}
        0-5; NaN where the tool saw no face.
    confidence : (T,) float64
        The tool's confidence in [0, 1] (py-feat: FaceScore); 0 where it saw no face.
    success : (T,) bool
        The tool tracked a face in that row.
    lines : (T,) int
        The file line of each row.
    presence_only : tuple of int
        AUs the file gives only as presence (``AU28_c``), with no intensity.
    other_faces : int
        Rows left out because another face in the same frame was more certain.
    """

    source: Path
    tool: str
    times: np.ndarray
    intensities: dict
    confidence: np.ndarray
    success: np.ndarray
    lines: np.ndarray
    presence_only: tuple = ()
    other_faces: int = 0


def _columns(header: list) -> dict:
    return {name.strip(): i for i, name in enumerate(header)}


def _float(row, col, name, path, line, allow_nan=False) -> float:
    text = row[col].strip() if col < len(row) else ""
    try:
        value = float(text) if text else math.nan
    except ValueError:
        raise InputError(f"expected a number for {name}, got {shorten(text)}", path, line) from None
    if math.isinf(value) or (math.isnan(value) and not allow_nan):
        raise InputError(f"expected a finite number for {name}, got {shorten(text)}", path, line)
    return value


def read_au_csv(path, source_fps: float | None = None) -> AUTrack:
    """Read an OpenFace 2.x or py-feat CSV file.

    Parameters
    ----------
    path : str or Path
    source_fps : float, optional
        The analysed video's frame rate; needed for py-feat (times = frame / fps), and
        for OpenFace overrides nothing (its timestamps are used).

    Returns
    -------
    AUTrack

    Raises
    ------
    InputError
        ``FILE:LINE: ...``: no header with AU columns, a value that is not a number, an
        intensity outside [0, 5], a confidence outside [0, 1], times that do not rise, a
        py-feat file without ``source_fps``, no rows.
    """
    path = Path(path)
    text = read_input(path, "AU track", limit=MAX_CSV_BYTES, encoding="utf-8-sig")
    lines = split_lines(text)
    reader = csv.reader(lines)
    try:
        rows = list(reader)
    except csv.Error as exc:  # a field over the csv module's limit, a NUL byte
        raise InputError(f"not a CSV file: {shorten(str(exc), 100)}", path, reader.line_num or 1) from None
    if not rows:
        raise InputError("empty file; expected an OpenFace or py-feat CSV header", path, 1)
    cols = _columns(rows[0])
    openface = {int(m[1]): i for name, i in cols.items() if (m := _OPENFACE_AU.fullmatch(name))}
    pyfeat = {int(m[1]): i for name, i in cols.items() if (m := _PYFEAT_AU.fullmatch(name))}
    if openface and "timestamp" in cols and "confidence" in cols:
        tool, au_cols = "OpenFace", openface
        presence = {int(m[1]) for name in cols if (m := _OPENFACE_PRESENCE.fullmatch(name))}
        presence_only = tuple(sorted(presence - set(openface)))
        scale = 1.0
    elif pyfeat and "frame" in cols and "FaceScore" in cols:
        tool, au_cols, presence_only, scale = "py-feat", pyfeat, (), MAX_INTENSITY
        if source_fps is None:
            raise InputError("a py-feat CSV has no time stamps (approx_time is whole seconds): "
                             "give the video's frame rate (--source-fps)", path, 1)
    else:
        raise InputError("expected an OpenFace 2.x header (timestamp, confidence, success, AU01_r, ...) "
                         "or a py-feat one (frame, FaceScore, AU01, ...)", path, 1)
    if source_fps is not None and not (source_fps > 0 and math.isfinite(source_fps)):
        raise InputError(f"--source-fps must be a positive number, got {source_fps}")

    best: dict = {}  # time key -> the most confident row at that time
    other, last = 0, -math.inf
    for line, row in enumerate(rows[1:], start=2):
        if not row or not "".join(row).strip():
            continue
        if tool == "OpenFace":
            t = _float(row, cols["timestamp"], "timestamp", path, line)
            conf = _float(row, cols["confidence"], "confidence", path, line)
            ok = _float(row, cols["success"], "success", path, line) > 0.5 if "success" in cols else True
        else:
            frame = _float(row, cols["frame"], "frame", path, line)
            t = frame / source_fps
            conf = _float(row, cols["FaceScore"], "FaceScore", path, line, allow_nan=True)
            ok = not math.isnan(conf)
            conf = 0.0 if math.isnan(conf) else conf
        if t < last:
            raise InputError(f"time {t:g} s comes before the previous row's {last:g} s; expected rising times",
                             path, line)
        last = t
        if not 0.0 <= conf <= 1.0 + _RANGE_ATOL:
            raise InputError(f"confidence must be in [0, 1], got {conf:g}", path, line)
        values = {}
        for number, col in au_cols.items():
            v = _float(row, col, f"AU{number:02d}", path, line, allow_nan=not ok or tool == "py-feat")
            v *= scale
            if not math.isnan(v) and not -_RANGE_ATOL <= v <= MAX_INTENSITY + _RANGE_ATOL:
                raise InputError(f"AU{number:02d} intensity must be in [0, {MAX_INTENSITY:g}], got {v:g}", path, line)
            values[number] = min(max(v, 0.0), MAX_INTENSITY) if not math.isnan(v) else v
        ok = ok and not any(math.isnan(v) for v in values.values())
        key = round(t, 9)
        record = (t, values, conf if ok else 0.0, ok, line)
        if key in best:
            other += 1
            if record[2] <= best[key][2]:
                continue
        best[key] = record
    if not best:
        raise InputError("no rows after the header", path, len(rows))
    records = sorted(best.values(), key=lambda r: r[0])
    times = np.array([r[0] for r in records])
    lines = np.array([r[4] for r in records])
    return AUTrack(path, tool, times,
                   {n: np.array([r[1][n] for r in records]) for n in sorted(au_cols)},
                   np.array([r[2] for r in records]), np.array([r[3] for r in records], bool), lines,
                   presence_only, other)
