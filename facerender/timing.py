"""FACS timing: Action Unit events with onset, apex and offset, compiled to a thesis script.

An :class:`AUEvent` is FACSHuman's envelope (Gilbert, Demarchi & Urdapilleta 2021): a
start, an apex start, an apex end and an end, in seconds, with an intensity. The zipper
rises from rest to ``intensity * zipmax`` over the onset, holds through the apex and
returns to rest over the offset; onset and offset follow the thesis' cosine contraction
curve (eqs. 6.13-6.19, :func:`facerender.motion.cosine_length`). An
:class:`EventTimeline` is a frame rate and events; :func:`compile_timeline` turns it
into a :class:`~facerender.motion.Script`, so everything downstream (``.scr`` files,
``facerender render``, the editor) stays one format.

Times become frames by rounding: frame ``k`` shows time ``k / fps``, and a boundary at
``t`` seconds falls on frame ``round(t * fps)``. An onset or offset shorter than one frame
still takes one frame (a 100 ms blink at 24 fps is 2.4 frames). Frame 0 is the rest face.

Defaults (``docs/timing.md`` gives the sources): a posed expression rises over
:data:`POSED` onset 0.5 s, holds 1.0 s, relaxes over 0.7 s; a blink (AU45) closes over
0.1 s, holds 0.05 s and reopens over 0.15 s (300 ms in all); a blink lasts
:data:`BLINK_SECONDS` 100-400 ms, and a longer closure is FACS' AU43, not a blink.

A :class:`LookEvent` turns the eyes to a point and back over the same envelope; it
compiles to the gaze AUs 61-64, each eye on its own (:func:`expand_looks`), so a near
point makes the eyes converge.

Notes
-----
==================  ============================================
quantity            unit / range
==================  ============================================
start ... end       seconds, 0 <= start < apex_start <= apex_end < end
intensity           fraction of the AU's zipmax, (0, 1]
fps                 frames per second, (0, 1000]
frame               integer, 0 .. round(duration * fps)
==================  ============================================

>>> e = AUEvent("AU12", "both", 1.0, 0.0, 0.5, 1.0, 1.5)
>>> event_frames(e, 24)
(0, 12, 24, 36)
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .errors import InputError
from .motion import Script, cosine_length, script_from_keyframes

__all__ = ["AUEvent", "LookEvent", "EventTimeline", "Phases", "POSED", "BLINK", "BLINK_AU", "BLINK_SECONDS", "LOOK",
           "event_frames", "timeline_frames", "event_keys", "zipper_tracks", "compile_timeline", "expand_looks",
           "pose_events"]


@dataclass(frozen=True)
class Phases:
    """Default durations (seconds) of an event's onset, apex and offset."""

    onset: float
    apex: float
    offset: float


#: A posed (deliberate) expression. Ekman & Friesen (1982) put felt smiles at 2/3 s to 4 s;
#: deliberate smiles rise faster than spontaneous ones and relax over a longer offset
#: (Schmidt, Ambadar, Cohn & Reed 2006). 2.2 s in all.
POSED = Phases(onset=0.5, apex=1.0, offset=0.7)
#: A blink: closing about 100 ms, reopening slower than closing (Stern, Walrath &
#: Goldstein 1984; Caffier, Erdmann & Ullsperger 2003). 300 ms in all.
BLINK = Phases(onset=0.1, apex=0.05, offset=0.15)
BLINK_AU = "AU45"
#: A blink lasts 100-400 ms (Schiffman 2001); FACS codes a longer closure as AU43.
BLINK_SECONDS = (0.1, 0.4)
#: A look: the eyes jump to the point in a saccade (a 20-degree saccade takes about 65 ms:
#: duration ~ 2.2 ms a degree + 21 ms, Bahill, Clark & Stark 1975), hold it a second and
#: jump back.
LOOK = Phases(onset=0.07, apex=1.0, offset=0.07)
# Times closer than this (seconds) are the same time (text rounding of durations).
TIME_ATOL = 1e-9


@dataclass(frozen=True)
class AUEvent:
    """One Action Unit's rise, hold and fall.

    Attributes
    ----------
    au : str
        The AU's name, ``"AU12"``.
    side : {"both", "L", "R"}
        Every zipper of the AU, or the left (side 0) / right (side 1) one alone.
    intensity : float
        The apex length as a fraction of zipmax, in (0, 1] (FACS letters A-E are
        :data:`facerender.muscles.facs.INTENSITY`).
    start, apex_start, apex_end, end : float
        Seconds; ``start < apex_start <= apex_end < end``.
    line : int or None
        The line of the file that gave it (error messages), not compared.
    """

    au: str
    side: str
    intensity: float
    start: float
    apex_start: float
    apex_end: float
    end: float
    line: int | None = field(default=None, compare=False)

    def __post_init__(self):
        if self.side not in ("both", "L", "R"):
            raise InputError(f"{self.au}: side must be L, R or both, got {self.side!r}", None, self.line)
        times = (self.start, self.apex_start, self.apex_end, self.end)
        if not all(np.isfinite(times)) or not np.isfinite(self.intensity):
            raise InputError(f"{self.au}: times and intensity must be finite numbers", None, self.line)
        if not 0.0 < self.intensity <= 1.0:
            raise InputError(f"{self.au}: intensity must be in (0, 1] of zipmax (or a letter A-E), "
                             f"got {self.intensity:g}", None, self.line)
        if self.start < 0:
            raise InputError(f"{self.au}: start must be >= 0 s, got {self.start:g}", None, self.line)
        if not (self.start < self.apex_start <= self.apex_end < self.end):
            raise InputError(f"{self.au}: expected start < apex_start <= apex_end < end (an onset and an offset "
                             f"longer than 0), got {self.start:g}, {self.apex_start:g}, {self.apex_end:g}, "
                             f"{self.end:g} s", None, self.line)

    @property
    def seconds(self) -> float:
        return self.end - self.start


@dataclass(frozen=True)
class LookEvent:
    """The eyes turn to look at a point, hold it, and turn back (to straight ahead).

    Attributes
    ----------
    at : (3,) tuple of float
        The point, mask units, in front of the face.
    start, apex_start, apex_end, end : float
        Seconds, as :class:`AUEvent`'s: turning over the onset, looking through the apex.
    line : int or None
        The line of the file that gave it (error messages), not compared.
    """

    at: tuple
    start: float
    apex_start: float
    apex_end: float
    end: float
    line: int | None = field(default=None, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "at", tuple(float(x) for x in self.at))
        if len(self.at) != 3 or not all(np.isfinite(self.at)):
            raise InputError(f"look: at must be 3 finite numbers (x y z, mask units), got {self.at!r}", None, self.line)
        AUEvent("look", "both", 1.0, self.start, self.apex_start, self.apex_end, self.end, self.line)  # the times' checks

    @property
    def seconds(self) -> float:
        return self.end - self.start


@dataclass(frozen=True)
class EventTimeline:
    """A frame rate, events, looks and (optionally) a duration in seconds (default: the
    last end)."""

    fps: float
    events: tuple
    duration: float | None = None
    source: Path | None = field(default=None, compare=False)
    looks: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "events", tuple(self.events))
        object.__setattr__(self, "looks", tuple(self.looks))
        if not (np.isfinite(self.fps) and 0 < self.fps <= 1000):
            raise InputError(f"fps must be in (0, 1000], got {self.fps!r}", self.source)
        last = max((e.end for e in (*self.events, *self.looks)), default=0.0)
        if self.duration is not None:
            if not (np.isfinite(self.duration) and self.duration > 0):
                raise InputError(f"duration must be a positive number of seconds, got {self.duration!r}", self.source)
            for e in (*self.events, *self.looks):
                if e.end > self.duration + TIME_ATOL:
                    what = e.au if isinstance(e, AUEvent) else "a look"
                    raise InputError(f"{what} ends at {e.end:g} s, after the timeline's duration {self.duration:g} s",
                                     self.source, e.line)
        elif last <= 0:
            raise InputError("a timeline needs events or a duration", self.source)

    @property
    def seconds(self) -> float:
        return self.duration if self.duration is not None else max(e.end for e in (*self.events, *self.looks))


def _frame(t: float, fps: float) -> int:
    return int(np.floor(t * fps + 0.5))


def event_frames(event: AUEvent, fps: float) -> tuple[int, int, int, int]:
    """(start, apex start, apex end, end) frames; onset and offset last at least one frame."""
    f0 = _frame(event.start, fps)
    f1 = max(_frame(event.apex_start, fps), f0 + 1)
    f2 = max(_frame(event.apex_end, fps), f1)
    f3 = max(_frame(event.end, fps), f2 + 1)
    return f0, f1, f2, f3


def timeline_frames(timeline: EventTimeline) -> int:
    """Frames of the sequence, frame 0 included: ``round(seconds * fps) + 1`` (or more, for
    a last offset that rounding stretched)."""
    last = max((event_frames(e, timeline.fps)[3] for e in (*timeline.events, *timeline.looks)), default=0)
    return max(_frame(timeline.seconds, timeline.fps), last) + 1


def event_keys(event: AUEvent, rig) -> list:
    """The zipper keys an event moves; InputError for an AU the rig lacks or a side it
    cannot move alone (the FACS notation's rules, :func:`facerender.muscles.facs.parse_facs`)."""
    from .muscles.facs import parse_facs

    number = event.au[2:] if event.au.upper().startswith("AU") else event.au
    prefix = {"both": "", "L": "L", "R": "R"}[event.side]
    where = event.line
    if event.au not in rig.au_names():
        raise InputError(f"{event.au} is not in this rig (it has {', '.join(rig.au_names())}); "
                         f"{'blinks need the eyelid AUs; ' if event.au == BLINK_AU else ''}"
                         "load a rig that has it with --rig", None, where)
    try:
        pose = parse_facs(f"{prefix}{number}", rig)
    except InputError as exc:
        raise InputError(exc.message, None, where) from None
    return [k for k, z in pose.items() if z > 0]


def zipper_tracks(timeline: EventTimeline, rig) -> dict:
    """Each moved zipper's length at every frame: ``{key: (frames,) float64}``.

    The closed form the compiled script reproduces: rest before the start, the cosine
    ``zmax i (1 - cos(pi k / n)) / 2`` over the onset's n frames, the apex held, the
    mirrored cosine over the offset, rest after. InputError where two events of one
    zipper overlap.
    """
    timeline = expand_looks(timeline, rig)
    n = timeline_frames(timeline)
    tracks: dict = {}
    taken: dict = {}
    for e in sorted(timeline.events, key=lambda e: e.start):
        f0, f1, f2, f3 = event_frames(e, timeline.fps)
        for key in event_keys(e, rig):
            prev = taken.get(key)
            if prev is not None and f0 < prev[1]:
                raise InputError(f"{e.au} side {key[1]} starts at frame {f0} before its previous event "
                                 f"(line {prev[0].line}) ends at frame {prev[1]}; one zipper has one envelope "
                                 "at a time", None, e.line)
            taken[key] = (e, f3)
            z = tracks.setdefault(key, np.zeros(n))
            peak = e.intensity * rig.zipmax(key)
            k = np.arange(f0, f1 + 1)
            z[f0:f1 + 1] = cosine_length(0.0, peak, k - f0, f1 - f0)
            z[f1:f2 + 1] = peak
            k = np.arange(f2, f3 + 1)
            z[f2:f3 + 1] = cosine_length(peak, -peak, k - f2, f3 - f2)
            z[f3] = 0.0
    return tracks


def expand_looks(timeline: EventTimeline, rig) -> EventTimeline:
    """The timeline with every look as gaze AU events: for each eye the AU61 or AU62 (and
    AU63 or AU64) event that turns it to the point (:func:`facerender.face.parts.eyerig.gaze_terms`),
    at the look's envelope. A timeline without looks comes back as it is.

    Raises
    ------
    InputError
        At the look's line: a point not in front of the eyes, further aside than the gaze
        AUs reach, or a rig without them.
    """
    if not timeline.looks:
        return timeline
    from .face.parts.eyerig import gaze_terms

    events = list(timeline.events)
    for look in timeline.looks:
        try:
            terms = gaze_terms(rig, look.at)
        except ValueError as exc:
            raise InputError(str(exc), timeline.source, look.line) from None
        for name, side, fraction, _ in terms:
            if fraction > 0:
                events.append(AUEvent(name, "LR"[side], fraction, look.start, look.apex_start, look.apex_end, look.end,
                                      line=look.line))
    return replace(timeline, events=tuple(events), looks=())


def compile_timeline(timeline: EventTimeline, rig) -> Script:
    """The thesis script whose frames are :func:`zipper_tracks`' (to 1e-12 mask units).

    The sequence is cut at every event boundary. A stretch in which every moving zipper
    runs one whole onset or offset becomes one scene of cosine moves; a stretch that
    cuts through another event's onset or offset (events overlapping out of step) becomes
    one-frame scenes that set each frame's lengths exactly.

    Raises
    ------
    InputError
        An AU the rig lacks (naming the rig's AUs), a side it cannot move alone, two
        events of one zipper overlapping, a blink (AU45) outside 100-400 ms, a look the
        eyes cannot make (:func:`expand_looks`).
    """
    timeline = expand_looks(timeline, rig)
    for e in timeline.events:
        if e.au == BLINK_AU and not (BLINK_SECONDS[0] - TIME_ATOL <= e.seconds <= BLINK_SECONDS[1] + TIME_ATOL):
            raise InputError(f"AU45 (blink) lasts {e.seconds * 1000:.0f} ms; a blink lasts "
                             f"{BLINK_SECONDS[0] * 1000:.0f}-{BLINK_SECONDS[1] * 1000:.0f} ms (use AU43, eyes "
                             "closed, for a longer closure)", timeline.source, e.line)
    try:
        tracks = zipper_tracks(timeline, rig)
    except InputError as exc:
        raise InputError(exc.message, timeline.source, exc.line) from None
    n = timeline_frames(timeline)
    if n < 2:
        raise InputError(f"the timeline lasts {timeline.seconds:g} s, less than one frame at {timeline.fps:g} fps",
                         timeline.source)
    phases = []  # (first frame, last frame) of every onset and offset
    for e in timeline.events:
        f0, f1, f2, f3 = event_frames(e, timeline.fps)
        phases += [(f0, f1), (f2, f3)]
    cuts = sorted({0, n - 1, *(f for p in phases for f in p)})

    def pose(k):
        return {key: float(z[k]) for key, z in tracks.items()}

    keyframes = []
    for a, b in zip(cuts, cuts[1:]):
        inside = [p for p in phases if p[0] < b and p[1] > a]
        if all(p == (a, b) for p in inside):
            keyframes.append((b - a, pose(b)))
        else:
            keyframes += [(1, pose(k)) for k in range(a + 1, b + 1)]
    return script_from_keyframes(keyframes, timeline.source)


def pose_events(pose, rig, start: float, phases: Phases = POSED) -> tuple:
    """Events that take the face from rest to ``pose`` and back: every moved AU with the
    same envelope (onset from ``start``), one event per AU (``both``) when its sides agree,
    else one per side (``L``, ``R``).

    Examples
    --------
    >>> from facerender.files.rig import load_rig
    >>> from facerender.muscles import parse_facs
    >>> rig = load_rig()
    >>> [(e.au, e.side) for e in pose_events(parse_facs("1+L12C", rig), rig, 0.25)]
    [('AU1', 'both'), ('AU12', 'L')]
    """
    full = rig.check_pose(pose)
    t1 = start + phases.onset
    t2 = t1 + phases.apex
    t3 = t2 + phases.offset
    events = []
    for au in rig.action_units:
        z = [full[(au.name, s)] for s in au.sides]
        if not any(v > 0 for v in z):
            continue
        if len(set(z)) == 1:
            events.append(AUEvent(au.name, "both", z[0] / au.zipmax, start, t1, t2, t3))
        else:
            events += [AUEvent(au.name, "LR"[s], v / au.zipmax, start, t1, t2, t3) for s, v in enumerate(z) if v > 0]
    return tuple(events)
