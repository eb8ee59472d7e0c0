"""The editor's state, without the browser: zippers, keyframes, the spline-molder, undo.

The page (``facerender.editor.app``) only forwards rays, drags and button presses here and
draws what these classes answer, so everything the editor decides is testable in Python.

- :class:`ZipperBoard` — the zipper lengths (the pose), symmetry per AU, markers on strips,
  and a drag that slides a marker along its strip only (SPEC.md section 4).
- :class:`Molder` — the spline-molder (thesis 4.3): pick the control point nearest the
  cursor ray ignoring depth, drag it at constant view depth, tied points together, undo.
- :class:`Keyframes` — record poses as keyframes; the sequence is a ``Script`` whose
  frames are exactly what ``facerender render`` plays (``frame_lengths``).
- :class:`EditorState` — the three together with the face: pose + molded mask -> shape.

Notes
-----
=====================  =======================================================
quantity               unit / range
=====================  =======================================================
positions, rays        mask units, object space
zipper length z        mask units, in [0, zipmax]
frames                 frames (integers >= 1 a keyframe)
=====================  =======================================================
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..muscles.model import Symmetry
from ..skin.patch import enforce_ties, tie_groups
from .view import constant_depth_point, ray_distances, ray_line_parameter

__all__ = ["ZipperBoard", "Molder", "Keyframe", "Keyframes", "EditorState", "key_label"]

UNDO_DEPTH = 200


def key_label(rig, key) -> str:
    """The zipper's label as its .au file gives it (``"AU1L"``)."""
    return rig.zipper(key).label


class ZipperBoard:
    """The zipper lengths of one rig, with symmetry switchable per AU.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    """

    def __init__(self, rig):
        self.rig = rig
        self.lengths = rig.rest_pose()
        self.symmetry_on = {au.name: au.symmetry == Symmetry.ON for au in rig.action_units}

    # -- geometry of the strips ------------------------------------------------------
    def keys(self) -> list:
        return self.rig.zipper_keys()

    def zipmax(self, key) -> float:
        return self.rig.zipmax(key)

    def direction(self, key) -> np.ndarray:
        """(3,) float64: unit(origin - zipper point), the way the marker slides."""
        z = self.rig.zipper(key)
        d = np.subtract(z.origin, z.point)
        return d / np.linalg.norm(d)

    def strip(self, key) -> tuple[np.ndarray, np.ndarray]:
        """The strip's two ends: the zipper point and the marker's end of travel.

        The strip runs toward the origin for ``max(|origin - zipper|, zipmax)`` so the
        marker never leaves it (AU2's zipmax passes its origin).
        """
        z = self.rig.zipper(key)
        start = np.asarray(z.point, dtype=np.float64)
        reach = max(float(np.linalg.norm(np.subtract(z.origin, z.point))), self.zipmax(key))
        return start, start + reach * self.direction(key)

    def marker(self, key) -> np.ndarray:
        """(3,) float64: ``zipper + z * unit(origin - zipper)`` at the current length."""
        return self.rig.marker(key, self.lengths[key])

    # -- changing lengths ------------------------------------------------------------
    def partner(self, key):
        """The other side's key when the AU's symmetry is on, else None."""
        name, side = key
        if self.symmetry_on.get(name) and len(self.rig.action_unit(name).zippers) == 2:
            return (name, 1 - side)
        return None

    def set_length(self, key, z: float) -> dict:
        """Set zipper ``key`` to ``z`` clamped to [0, zipmax] (and its partner when the
        symmetry is on). Returns ``{key: length}`` of the zippers that changed.

        Raises
        ------
        InputError
            An unknown key or a length that is not a finite number.
        """
        self.rig.zipper(key)  # InputError for an unknown key
        try:
            z = float(z)
        except (TypeError, ValueError):
            raise InputError(f"{key_label(self.rig, key)}: expected a length, got {z!r}") from None
        if not np.isfinite(z):
            raise InputError(f"{key_label(self.rig, key)}: expected a finite length, got {z}")
        z = float(np.clip(z, 0.0, self.zipmax(key)))
        changed = {}
        for k in (key, self.partner(key)):
            if k is not None and self.lengths[k] != z:
                self.lengths[k] = z
                changed[k] = z
        return changed

    def drag(self, key, ray_origin, ray_direction) -> dict:
        """Slide ``key``'s marker to where its strip passes nearest the cursor ray.

        The marker stays on the strip: the length is the ray's closest point projected
        onto the strip's line, clamped to [0, zipmax].
        """
        s = ray_line_parameter(self.rig.zipper(key).point, self.direction(key), ray_origin, ray_direction)
        return self.set_length(key, s)

    def set_symmetry(self, au_name: str, on: bool) -> dict:
        """Switch an AU's symmetry; switching it on brings the right side to the left's
        length. Returns the zippers that changed. A MEDIAL AU has no symmetry to switch."""
        au = self.rig.action_unit(au_name)
        if au.symmetry == Symmetry.MEDIAL:
            raise InputError(f"{au_name} is MEDIAL: it has one zipper and no symmetry to switch")
        self.symmetry_on[au_name] = bool(on)
        if on:
            return self.set_length((au_name, 0), self.lengths[(au_name, 0)])  # partner follows
        return {}

    def set_pose(self, pose) -> dict:
        """Set every zipper from ``pose`` (keys not given go to 0), ignoring symmetry."""
        full = self.rig.check_pose(pose)
        changed = {k: v for k, v in full.items() if self.lengths[k] != v}
        self.lengths.update(full)
        return changed

    def reset(self) -> dict:
        """Every zipper back to 0: the rest face."""
        return self.set_pose({})

    def pose(self) -> dict:
        """A copy of the current pose ``{(au_name, side): length}``."""
        return dict(self.lengths)


class Molder:
    """The spline-molder: reshape the mask's rest control points with the 3D cursor.

    Parameters
    ----------
    patch : facerender.skin.SplinePatch
        The mask to mold; its control points are copied.

    Notes
    -----
    Positions on screen are the *posed* points (rest + muscle displacement). A drag moves
    the shown point to where the cursor ray meets the plane parallel to the view plane
    through it (constant depth) and moves the rest point by the same amount; muscle
    displacements do not depend on rest positions, so the two stay consistent.
    """

    def __init__(self, patch):
        self.patch = patch
        self.rest = np.array(patch.control_points, dtype=np.float64, copy=True)
        self._groups = tie_groups(patch.ties, self.rest.shape[:2])
        self._undo: list[np.ndarray] = []
        self._drag = None
        self.selected = None

    def group(self, index) -> tuple:
        """Every control point tied to ``index`` (it included): they move together."""
        return self._groups[tuple(index)]

    def pick(self, ray_origin, ray_direction, shown=None) -> tuple:
        """The control point nearest the cursor ray, ignoring depth (thesis 4.3).

        Parameters
        ----------
        ray_origin, ray_direction : (3,) float64
        shown : (R, C, 3) float64, optional
            The points as drawn (posed); default the rest points.

        Returns
        -------
        (row, col)
            Also kept as :attr:`selected`. Among equally near points (tied, coincident)
            the first in row-major order.
        """
        pts = self.rest if shown is None else np.asarray(shown, dtype=np.float64)
        dist = ray_distances(ray_origin, ray_direction, pts)
        if not np.isfinite(dist).any():
            raise InputError("no control point in front of the camera")
        r, c = np.unravel_index(int(np.argmin(dist)), dist.shape)
        self.selected = (int(r), int(c))
        return self.selected

    def begin_drag(self, index, view_forward, shown=None) -> None:
        """Grab ``index``; its depth along ``view_forward`` is held while dragging."""
        index = tuple(int(i) for i in index)
        pts = self.rest if shown is None else np.asarray(shown, dtype=np.float64)
        self._undo.append(self.rest.copy())
        del self._undo[:-UNDO_DEPTH]
        self._drag = (index, pts[index].copy(), self.rest.copy(), np.asarray(view_forward, dtype=np.float64))
        self.selected = index

    def drag(self, ray_origin, ray_direction) -> np.ndarray:
        """Move the grabbed point (and its tied points) to the cursor ray at constant
        depth. Returns the new rest points (R, C, 3)."""
        if self._drag is None:
            raise InputError("no control point is grabbed")
        index, shown_start, rest_start, forward = self._drag
        target = constant_depth_point(shown_start, forward, ray_origin, ray_direction)
        delta = target - shown_start
        rest = rest_start.copy()
        for r, c in self.group(index):
            rest[r, c] = rest_start[r, c] + delta
        self.rest = enforce_ties(rest, self.patch.ties)
        return self.rest

    def end_drag(self) -> None:
        """Let go; a drag that moved nothing leaves no undo step."""
        if self._drag is not None and self._undo and np.array_equal(self._undo[-1], self.rest):
            self._undo.pop()
        self._drag = None

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    def undo(self) -> bool:
        """Put back the points as they were before the last drag; False if none."""
        self._drag = None
        if not self._undo:
            return False
        self.rest = self._undo.pop()
        return True

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    def push_undo(self) -> None:
        """Keep the current points as an undo step (before a change made elsewhere)."""
        self._undo.append(self.rest.copy())
        del self._undo[:-UNDO_DEPTH]

    def molded_patch(self):
        """The mask with the molded points (ties enforced), ready for ``write_spl``."""
        return self.patch.with_points(self.rest)


@dataclass(frozen=True)
class Keyframe:
    """A pose reached after ``frames`` frames of cosine motion from the previous one."""

    frames: int
    pose: dict


class Keyframes:
    """The keyframed sequence: frame 0 is the rest face, then one keyframe a scene.

    Parameters
    ----------
    rig : facerender.muscles.Rig
    """

    def __init__(self, rig):
        self.rig = rig
        self.keys: list[Keyframe] = []

    def last_pose(self) -> dict:
        return dict(self.keys[-1].pose) if self.keys else self.rig.rest_pose()

    def record(self, pose, frames: int) -> Keyframe:
        """Append ``pose`` as the next keyframe, ``frames`` frames after the last one.

        Raises
        ------
        InputError
            Frames not a whole number >= 1, or a pose the script could not play (an AU
            whose .au symmetry is ON with its two sides apart: a script moves them
            together).
        """
        try:
            f = float(frames)
        except (TypeError, ValueError):
            raise InputError(f"frames to the next keyframe: expected a whole number, got {frames!r}") from None
        if not f.is_integer() or f < 1:
            raise InputError(f"frames to the next keyframe: expected a whole number >= 1, got {frames!r}")
        n = int(f)
        pose = self.rig.check_pose(pose)
        for au in self.rig.action_units:
            if au.symmetry == Symmetry.ON and pose[(au.name, 0)] != pose[(au.name, 1)]:
                raise InputError(
                    f"{au.name} has symmetry ON in its .au file, so a script moves both sides together; "
                    f"its sides differ ({pose[(au.name, 0)]:g}, {pose[(au.name, 1)]:g}): switch its symmetry on"
                )
        key = Keyframe(n, pose)
        self.keys.append(key)
        return key

    def delete_last(self) -> bool:
        if not self.keys:
            return False
        self.keys.pop()
        return True

    def clear(self) -> None:
        self.keys.clear()

    def script(self):
        """The sequence as a ``Script`` (``motion.script_from_keyframes``): one scene a
        keyframe, one move for every zipper whose length changes."""
        from ..motion import script_from_keyframes

        return script_from_keyframes((k.frames, k.pose) for k in self.keys)

    def frames(self) -> list[dict]:
        """Every frame's pose, exactly as ``facerender render`` plays the script."""
        from ..motion import frame_lengths

        if not self.keys:
            return [self.rig.rest_pose()]
        return frame_lengths(self.script(), self.rig)

    def load(self, script) -> None:
        """Take a script's scene ends as the keyframes."""
        from ..motion import frame_lengths

        poses = frame_lengths(script, self.rig)
        keys, at = [], 0
        for scene in script.scenes:
            at += scene.num_frames
            keys.append(Keyframe(scene.num_frames, dict(poses[at])))
        self.keys = keys

    @property
    def n_frames(self) -> int:
        """Frames in the sequence, frame 0 included."""
        return 1 + sum(k.frames for k in self.keys)


class EditorState:
    """Everything the editor holds: the face, the zippers, the molder and the keyframes.

    Parameters
    ----------
    face : facerender.face.Face
        The face as loaded (its skin's tessellation is the page's mesh). The molded face
        (:meth:`face_now`) is this face on the molder's rest points.
    """

    def __init__(self, face):
        self.face = face
        self.rig = face.rig
        self.zippers = ZipperBoard(self.rig)
        self.molder = Molder(self.rig.mask)
        self.keyframes = Keyframes(self.rig)
        self._molded = (None, face)

    @property
    def mesh(self):
        """The skin's tessellation (fixed topology: ``faces``, ``uv``)."""
        return self.face.skin

    def face_now(self):
        """The face on the molder's current mask (eyes re-seated): the one every view,
        still and save of the editor shows. The same object while the mask is unchanged."""
        rest = self.molder.rest
        if np.array_equal(rest, self.rig.mask.control_points):
            return self.face
        key = rest.tobytes()
        if self._molded[0] != key:
            self._molded = (key, self.face.with_mask(self.molder.molded_patch()))
        return self._molded[1]

    def shape(self, pose=None):
        """Every part's shape (:class:`facerender.face.FaceShape`) of the molded face for
        ``pose`` (default the current one)."""
        return self.face_now().shape(self.zippers.lengths if pose is None else pose)

    def control_points(self, pose=None) -> np.ndarray:
        """(R, C, 3) float64: the molded mask moved by ``pose`` (default the current one)."""
        return self.shape(pose).control_points

    def positions(self, pose=None) -> np.ndarray:
        """(N, 3): the skin mesh's vertices for ``pose``."""
        return self.shape(pose)["skin"].positions

    def mesh_hash(self, pose=None) -> str:
        """A short digest of the mesh vertices (float32, as sent to the page)."""
        return hashlib.sha1(np.ascontiguousarray(self.positions(pose), dtype=np.float32).tobytes()).hexdigest()[:16]

    def load_mask(self, patch) -> None:
        """Mold a mask read from a .spl file (same grid and ties as the rig's)."""
        if patch.shape != self.rig.mask.shape:
            raise InputError(f"the mask's grid is {patch.shape}, the rig's is {self.rig.mask.shape}")
        self.molder.push_undo()
        self.molder.rest = enforce_ties(np.asarray(patch.control_points, dtype=np.float64), self.rig.mask.ties)
