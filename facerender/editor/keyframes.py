"""The keyframed sequence on a timeline: keys at frames, the frames between in closed form.

Frame 0 is the rest face; every key holds a full pose at a frame >= 1 and keys lie at
increasing frames. The sequence is the script whose scene s runs from key s - 1 to key s
(``motion.script_from_keyframes``), so a frame's pose is ``motion.Timeline(script,
rig).pose(k)``: computed alone, in closed form, whatever the script's length. Nothing
is held per frame.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
frame                  integer, 0 .. MAX_FRAMES - 1 (0 is the rest face)
key count              at most MAX_KEYS
=====================  =======================================================
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

from ..errors import InputError
from ..muscles.model import Symmetry

__all__ = ["Key", "Keyframes", "MAX_FRAMES", "MAX_KEYS", "check_frame"]

#: The longest sequence the editor opens: about 48 days at 24 fps. A script past it is
#: refused with a message (its frames would still cost nothing: they are computed on
#: demand, but no timeline shows 10^15 frames usefully).
MAX_FRAMES = 10**8
#: Keys on one timeline (a script's scenes).
MAX_KEYS = 10_000


def check_frame(frame, what: str = "frame", lo: int = 0, hi: int = MAX_FRAMES - 1) -> int:
    """``frame`` as an int in [lo, hi], or InputError saying so.

    >>> check_frame(12.0)
    12
    >>> check_frame(1e15)
    Traceback (most recent call last):
    ...
    facerender.errors.InputError: frame: expected a whole number in [0, 99999999], got 1000000000000000.0
    """
    try:
        f = float(frame)
    except (TypeError, ValueError):
        f = float("nan")
    if isinstance(frame, bool) or not (f == f and f.is_integer() and lo <= f <= hi):
        raise InputError(f"{what}: expected a whole number in [{lo}, {hi}], got {frame!r}")
    return int(f)


@dataclass(frozen=True)
class Key:
    """A pose reached at ``frame`` (cosine motion from the key before)."""

    frame: int
    pose: dict


class Keyframes:
    """Keys on a timeline, and every frame's pose from them.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    """

    def __init__(self, rig):
        self.rig = rig
        self.keys: tuple[Key, ...] = ()
        self.key_selected: int | None = None
        self._timeline = None  # (keys, Timeline) of the keys it was made for

    # -- what there is ---------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        """Frames in the sequence, frame 0 included."""
        return 1 + (self.keys[-1].frame if self.keys else 0)

    def script(self, source=None):
        """The keys as a ``Script``: one scene a key, one move per zipper that changes."""
        from ..motion import script_from_keyframes

        if not self.keys:
            raise InputError("no keyframes yet; add one first")
        frames = [0, *(k.frame for k in self.keys)]
        return script_from_keyframes(((b - a, k.pose) for a, b, k in zip(frames, frames[1:], self.keys)), source)

    def timeline(self):
        """``motion.Timeline`` of the keys (made once per change of the keys)."""
        from ..motion import Timeline

        if self._timeline is None or self._timeline[0] is not self.keys:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # keys start where the last ended: no jumps
                self._timeline = (self.keys, Timeline(self.script(), self.rig))
        return self._timeline[1]

    def pose(self, frame) -> dict:
        """Frame ``frame``'s full pose (closed form; frame 0 and no keys: the rest face;
        after the last key, the last key's pose held)."""
        k = min(check_frame(frame, "frame"), self.n_frames - 1)
        if not self.keys or k == 0:
            return self.rig.rest_pose()
        return self.timeline().pose(k)

    def index_at(self, frame: int) -> int | None:
        for i, key in enumerate(self.keys):
            if key.frame == frame:
                return i
        return None

    # -- edits -----------------------------------------------------------------------
    def _check_pose(self, pose) -> dict:
        pose = self.rig.check_pose(pose)
        for au in self.rig.action_units:
            if au.symmetry == Symmetry.ON and pose[(au.name, 0)] != pose[(au.name, 1)]:
                raise InputError(
                    f"{au.name} has symmetry ON in its .au file, so a script moves both sides together; "
                    f"its sides differ ({pose[(au.name, 0)]:g}, {pose[(au.name, 1)]:g}): switch its symmetry on")
        return pose

    def _set(self, keys) -> None:
        keys = tuple(sorted(keys, key=lambda k: k.frame))
        if len(keys) > MAX_KEYS:
            raise InputError(f"at most {MAX_KEYS} keyframes")
        self.keys = keys

    def insert(self, frame, pose) -> int:
        """Put ``pose`` at ``frame`` (>= 1): a new key, or the key there replaced.
        Returns its index (also :attr:`key_selected`)."""
        f = check_frame(frame, "keyframe frame", 1)
        key = Key(f, self._check_pose(pose))
        self._set([k for k in self.keys if k.frame != f] + [key])
        self.key_selected = self.index_at(f)
        return self.key_selected

    def append(self, frames, pose) -> int:
        """A key ``frames`` (>= 1) frames after the last one."""
        n = check_frame(frames, "frames to the next keyframe", 1)
        return self.insert(self.n_frames - 1 + n, pose)

    def _index(self, index) -> int:
        i = check_frame(index, "keyframe", 0, max(len(self.keys) - 1, 0))
        if not self.keys:
            raise InputError("no keyframes yet")
        return i

    def move(self, index, frame) -> None:
        """Move key ``index`` to ``frame``, strictly between its neighbours."""
        i = self._index(index)
        lo = self.keys[i - 1].frame + 1 if i > 0 else 1
        hi = self.keys[i + 1].frame - 1 if i + 1 < len(self.keys) else MAX_FRAMES - 1
        f = check_frame(frame, f"keyframe {i + 1} (between its neighbours)", lo, hi)
        keys = list(self.keys)
        keys[i] = Key(f, keys[i].pose)
        self._set(keys)
        self.key_selected = i

    def delete(self, index) -> None:
        i = self._index(index)
        self._set(self.keys[:i] + self.keys[i + 1:])
        self.key_selected = None

    def set_keys(self, keys) -> None:
        """Replace every key (an undo step, a loaded script)."""
        self._set(tuple(keys))
        if self.key_selected is not None and self.key_selected >= len(self.keys):
            self.key_selected = None

    def load(self, script) -> list[str]:
        """Take a script's scene ends as the keys. Returns the jumps (moves that start
        away from the current length: the face jumps there, and the keys smooth it).

        Raises
        ------
        InputError
            More than :data:`MAX_KEYS` scenes or :data:`MAX_FRAMES` frames (nothing changes).
        """
        from ..motion import Timeline

        if len(script.scenes) > MAX_KEYS:
            raise InputError(f"the script has {len(script.scenes)} scenes; the editor opens at most {MAX_KEYS}",
                             script.source)
        if script.num_frames > MAX_FRAMES:
            raise InputError(f"the script has {script.num_frames} frames; the editor opens at most {MAX_FRAMES} "
                             "(split it)", script.source)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            timeline = Timeline(script, self.rig)
        keys, at = [], 0
        for s, scene in enumerate(script.scenes):
            at += scene.num_frames
            keys.append(Key(at, timeline.scene_end(s)))
        self.keys, self.key_selected = tuple(keys), None
        return list(timeline.jumps)
