"""FACS timeline files (TOML): AU events in seconds, compiled to a script (``docs/timing.md``).

::

    fps = 24
    duration = 3.0            # seconds; optional (default: the last event's end)

    [defaults]                # optional: durations for events that give none
    onset = 0.5
    apex = 1.0
    offset = 0.7

    [[event]]
    au = 12                   # or "AU12"
    side = "both"             # "L", "R" or "both" (default)
    intensity = "D"           # A-E (facerender.muscles.facs.INTENSITY) or a fraction of zipmax
    start = 0.2               # seconds
    # FACSHuman's envelope, seconds from the timeline's start ...
    apex_start = 0.7
    apex_end = 1.7
    end = 2.4
    # ... or durations: onset, apex, offset (each missing one from [defaults], or the
    # literature's for a posed expression, facerender.timing.POSED, or a blink, BLINK)

    [[look]]                  # the eyes turn to a point, hold it and turn back
    at = [0.5, -3.0, 0.2]     # mask units (x the face's left, y toward the camera < 0, z up)
    start = 1.0
    # the envelope or the durations, as an event's (default facerender.timing.LOOK: a
    # saccade each way, a second's hold)

Every value is checked where it is read; a bad one stops with ``FILE:LINE: ...``. (A
look the eyes cannot make, aside further than the gaze AUs reach, is refused when the
timeline is compiled for a rig.)
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..limits import MAX_FPS, MAX_FRAMES
from ..timing import BLINK, BLINK_AU, LOOK, POSED, AUEvent, EventTimeline, LookEvent, Phases, timeline_frames
from .tokens import number_text
from .tomlfile import TomlFile, shown

__all__ = ["read_timeline", "parse_au_name", "parse_intensity"]

_TOP = {"fps", "duration", "defaults", "event", "look"}
_LOOK = {"at", "start", "apex_start", "apex_end", "end", "onset", "apex", "offset"}
_EVENT = {"au", "side", "intensity", "start", "apex_start", "apex_end", "end", "onset", "apex", "offset"}
_PHASES = ("onset", "apex", "offset")
_ENVELOPE = ("apex_start", "apex_end", "end")


def parse_au_name(value) -> str | None:
    """``12`` / ``"12"`` / ``"au12"`` -> ``"AU12"``; None for anything else.

    >>> parse_au_name(12), parse_au_name("au45"), parse_au_name("x")
    ('AU12', 'AU45', None)
    """
    if isinstance(value, int) and not isinstance(value, bool) and value > 0:
        return f"AU{value}"
    if isinstance(value, str):
        s = value.strip().upper()
        s = s[2:] if s.startswith("AU") else s
        if s.isdigit() and int(s) > 0:
            return f"AU{int(s)}"
    return None


def parse_intensity(value) -> float | None:
    """A FACS letter A-E, or a fraction of zipmax in (0, 1], as a fraction; None if neither.

    >>> parse_intensity("C"), parse_intensity(0.4), parse_intensity(2)
    (0.55, 0.4, None)
    """
    from ..muscles.facs import INTENSITY

    if isinstance(value, str) and value.strip().upper() in INTENSITY:
        return INTENSITY[value.strip().upper()]
    if isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value <= 1:
        return float(value)
    return None


def read_timeline(path: str | Path) -> EventTimeline:
    """Read a timeline file; see the module docstring for the format.

    Raises
    ------
    InputError
        ``FILE:LINE: ...`` for a missing key, a value out of range, both an envelope and
        durations in one event, phases out of order.
    """
    f = TomlFile(path, "timeline")
    data = f.data
    f.check_keys(data, _TOP, "timeline", None)
    fps = f.number(data, "fps", None, 0, MAX_FPS, open_lo=True)
    duration = f.number(data, "duration", None, 0, 1e6, open_lo=True) if "duration" in data else None
    dtable = data.get("defaults", {})
    dline = f.table_line("defaults")
    if not isinstance(dtable, dict):
        raise f.error("defaults: expected a table [defaults]", dline)
    f.check_keys(dtable, _PHASES, "[defaults]", dline)
    given = {k: f.number(dtable, k, dline, 0, 60, open_lo=(k != "apex")) for k in _PHASES if k in dtable}
    raw = data.get("event", [])
    if not isinstance(raw, list):
        raise f.error("event: expected [[event]] tables", f.table_line("event"))
    events = []
    for i, table in enumerate(raw):
        line = f.table_line("event", i)
        f.check_keys(table, _EVENT, "[[event]]", line)
        if "au" not in table:
            raise f.error("[[event]]: missing au (an AU number such as 12)", line)
        au = parse_au_name(table["au"])
        if au is None:
            raise f.error(f"au: expected an AU number such as 12 or \"AU12\", got {table['au']!r}",
                          f.key_line("au", line))
        side = f.string(table, "side", line, choices=("L", "R", "both"), default="both")
        intensity = parse_intensity(table.get("intensity", "E"))
        if intensity is None:
            raise f.error(f"intensity: expected a letter A-E or a fraction of zipmax in (0, 1], "
                          f"got {shown(table['intensity'])}", f.key_line("intensity", line))
        start = f.number(table, "start", line, 0, 1e6)
        t1, t2, t3 = _envelope(f, table, line, au, start, BLINK if au == BLINK_AU else POSED, given)
        try:
            events.append(AUEvent(au, side, intensity, start, t1, t2, t3, line=line))
        except InputError as exc:  # AUEvent's own checks: phases out of order
            raise f.error(exc.message, line) from None
    raw = data.get("look", [])
    if not isinstance(raw, list):
        raise f.error("look: expected [[look]] tables", f.table_line("look"))
    looks = []
    for i, table in enumerate(raw):
        line = f.table_line("look", i)
        f.check_keys(table, _LOOK, "[[look]]", line)
        at = f.vector(table, "at", line)
        start = f.number(table, "start", line, 0, 1e6)
        t1, t2, t3 = _envelope(f, table, line, "look", start, LOOK, {})
        try:
            looks.append(LookEvent(at, start, t1, t2, t3, line=line))
        except InputError as exc:
            raise f.error(exc.message, line) from None
    if not events and not looks and duration is None:
        raise f.error("no events; expected [[event]] tables (or a duration for a still sequence)")
    timeline = EventTimeline(fps, tuple(events), duration, f.path, tuple(looks))
    frames = timeline_frames(timeline)
    if frames > MAX_FRAMES:
        last = max((*events, *looks), key=lambda e: e.end, default=None)
        line = f.key_line("duration") if duration is not None and (last is None or duration >= last.end) else (
            last.line if last is not None else None)
        raise f.error(f"the timeline lasts {frames} frames at {number_text(fps)} fps; a script has at most "
                      f"{MAX_FRAMES} (facerender.limits.MAX_FRAMES)", line or f.key_line("fps"))
    return timeline


def _envelope(f: TomlFile, table: dict, line, what: str, start: float, base: Phases, given: dict) -> tuple:
    """(apex_start, apex_end, end) of an event or a look: its envelope, or its durations
    (a missing one from ``given``, the [defaults], else ``base``)."""
    has_env = [k for k in _ENVELOPE if k in table]
    has_dur = [k for k in _PHASES if k in table]
    if has_env and has_dur:
        raise f.error(f"{what}: give either the envelope (apex_start, apex_end, end) or the durations "
                      f"(onset, apex, offset), not both ({has_env[0]} and {has_dur[0]})", line)
    if has_env:
        if len(has_env) < 3:
            missing = [k for k in _ENVELOPE if k not in table]
            raise f.error(f"{what}: the envelope needs apex_start, apex_end and end; missing {', '.join(missing)}",
                          line)
        return tuple(f.number(table, k, line, 0, 1e6) for k in _ENVELOPE)
    d = Phases(*(f.number(table, k, line, 0, 60, open_lo=(k != "apex"), default=given.get(k, getattr(base, k)))
                 for k in _PHASES))
    return start + d.onset, start + d.onset + d.apex, start + d.onset + d.apex + d.offset

