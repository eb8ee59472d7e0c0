"""Value ranges: the bounds every reader checks, and the checks every writer makes.

Geometry leaves the program as float32 (OBJ/PLY meshes, Mitsuba's shapes, glTF, USD), and
float32 holds about seven significant digits: a face of unit size resolves to 1e-5 mask
units out to about 100 units from the origin, and to nothing useful at 1e4 or beyond
(float32 stops at 3.4e38; 1e39 is finite in float64 and infinite in float32). So every
position a file gives (control points, zipper ends, eye centres, scene positions) is
bounded by :data:`MAX_COORDINATE`, every muscle's mobility by :data:`MAX_MOBILITY`, and
what one zipper can move a point by :data:`MAX_REACH`; together they keep every vertex
inside :data:`MAX_GEOMETRY`, which the shape itself is checked against
(:func:`check_finite`), so a face that still leaves it is an error, never a file.

Counts are bounded too (:data:`MAX_FRAMES`, :data:`MAX_SPP`, :data:`MAX_INPUT_BYTES`):
work stays proportional to what is asked, and a bad count stops at once.

The readers take these through :class:`facerender.files.tokens.Tokens` (thesis files) and
:class:`facerender.files.tomlfile.TomlFile` (TOML); the writers (:mod:`facerender.meshio`,
:mod:`facerender.render.exr`, :mod:`facerender.color`) call :func:`check_finite` on what
they are given. ``docs/formats.md`` ("Value ranges") states them for users.

Notes
-----
=======================  ===========  ==================================================
name                     value        what it bounds
=======================  ===========  ==================================================
MAX_COORDINATE           100          any position or vector component read (mask units)
MAX_MOBILITY             100          a muscle's mobility (absolute value)
MIN_DIRECTION            1e-6         the length of a muscle direction (or any direction)
MAX_REACH                100          how far one zipper can move one control point
MAX_GEOMETRY             1000         any vertex, control point or sphere that is output
MAX_FRAMES               10^7         frames of one script or timeline (116 h at 24 fps)
MAX_TRACK_FRAMES         200000       frames an AU track is resampled to (2.3 h at 24 fps)
MAX_FPS                  1000         frames a second
MAX_SPP                  65536        samples per pixel
MAX_INPUT_BYTES          64 MiB       an input file (AU track CSVs: 1 GiB)
=======================  ===========  ==================================================

>>> check_finite(np.zeros((2, 3)), "positions")
>>> check_finite(np.array([0.0, np.nan]), "positions")
Traceback (most recent call last):
...
facerender.errors.InputError: positions: 1 of 2 values are NaN (the first at index 1)
"""

from __future__ import annotations

import numpy as np

from .errors import InputError

__all__ = ["MAX_COORDINATE", "MAX_MOBILITY", "MIN_DIRECTION", "MAX_REACH", "MAX_GEOMETRY", "MAX_FRAMES",
           "MAX_TRACK_FRAMES", "MAX_FPS", "MAX_SPP", "MAX_INPUT_BYTES", "MAX_CSV_BYTES", "MAX_COUNT", "check_finite", "bad_values"]

#: Any position or vector component a file gives, mask units (|x| <= this).
MAX_COORDINATE = 100.0
#: A muscle's mobility, |mobility| <= this (the thesis' are 0.4 .. 1).
MAX_MOBILITY = 100.0
#: A direction shorter than this has none (the thesis' muscle directions are about 1 long).
MIN_DIRECTION = 1e-6
#: How far one zipper, pulled to zipmax, may move one control point (mask units).
MAX_REACH = 100.0
#: Every coordinate that leaves the program (vertices, control points, globes), mask units.
MAX_GEOMETRY = 1000.0
#: Frames in one script or timeline (frame 0 included).
MAX_FRAMES = 10_000_000
#: Frames an AU track (CSV) is resampled to: each is a pose in memory, and a scene of the
#: script ``import-au`` writes, which must stay readable (MAX_INPUT_BYTES): 2.3 h at 24 fps.
MAX_TRACK_FRAMES = 200_000
#: Frames a second of a timeline, a track or a clip.
MAX_FPS = 1000.0
#: Samples per pixel of any render.
MAX_SPP = 65536
#: The largest input file read (thesis files, TOML, JSON).
MAX_INPUT_BYTES = 64 * 2**20
#: The largest AU track (an OpenFace CSV of an hour's video at 30 fps is about 0.5 GiB).
MAX_CSV_BYTES = 2**30
#: Any other count a file gives (AU files in a rig, muscles of an affector, ...).
MAX_COUNT = 10_000


def bad_values(values, bound: float | None = None) -> tuple[int, int, str]:
    """How many of ``values`` are not finite (or beyond ``bound`` in absolute value):
    ``(count, flat index of the first, "NaN" | "infinite" | "beyond +-bound")``."""
    a = np.asarray(values)
    if a.dtype.kind == "f" and a.size:
        # the common case in one or two passes, no copy: min and max are NaN when any value
        # is, and infinite when any is
        lo, hi = a.min(), a.max()
        if np.isfinite(lo) and np.isfinite(hi) and (bound is None or (-bound <= lo and hi <= bound)):
            return 0, -1, ""
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    finite = np.isfinite(a)
    ok = finite if bound is None else finite & (np.abs(np.where(finite, a, 0.0)) <= bound)
    n = int(a.size - np.count_nonzero(ok))
    if not n:
        return 0, -1, ""
    first = int(np.flatnonzero(~ok)[0])
    v = a[first]
    kind = "NaN" if np.isnan(v) else "infinite" if np.isinf(v) else f"beyond +-{bound:g}"
    return n, first, kind


def check_finite(values, what: str, path=None, line: int | None = None, bound: float | None = None) -> None:
    """InputError unless every value is finite (and within ``bound`` in absolute value).

    The last check before output: meshes, images and shapes pass through it, so no NaN or
    infinite vertex, normal or pixel leaves the program.

    Parameters
    ----------
    values : array_like of float
    what : str
        What they are, and where they came from, for the message
        (``"frame 12's pixels (scene studio.toml)"``).
    path, line : optional
        The input to name (:class:`~facerender.errors.InputError`).
    bound : float, optional
        Largest absolute value allowed (:data:`MAX_GEOMETRY` for geometry).
    """
    n, first, kind = bad_values(values, bound)
    if n:
        total = int(np.asarray(values).size)
        raise InputError(f"{what}: {n} of {total} values are {kind} (the first at index {first})", path, line)
