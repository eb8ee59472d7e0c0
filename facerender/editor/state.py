"""The editor's state, without the browser: the face and every part of what the user edits.

The page (``facerender.editor.server``) only forwards events to the tabs
(``facerender.editor.tabs``), which change this state; everything the editor decides
is plain Python, tested without a browser.

- :class:`~.zippers.ZipperBoard` the zipper lengths (the pose) and symmetry per AU
- :class:`~.molder.Molder` the spline-molder's rest points (thesis 4.3)
- :class:`~.keyframes.Keyframes` keys on a timeline; frames in closed form
- :class:`~.poses.PoseLibrary`, :class:`~.poses.Mix` named poses; mute and solo
- :class:`~.history.History` undo and redo for every edit
- :class:`~.audraft.AuDraft` an Action Unit being built (the AU editor tab)

:class:`EditorState` holds them with the face: the molded face (:meth:`face_now`) and the
pose shown (:meth:`shown_pose`) give every part's shape (:meth:`shape`).
"""

from __future__ import annotations

import contextlib
import hashlib

import numpy as np

from .history import History, Snapshot
from .keyframes import Keyframes
from .molder import Molder
from .poses import Mix, PoseLibrary
from .zippers import ZipperBoard

__all__ = ["EditorState"]


class EditorState:
    """Everything the editor holds.

    Parameters
    ----------
    face : facerender.face.Face
        The face as loaded (its skin's tessellation is the page's mesh). The molded face
        (:meth:`face_now`) is this face on the molder's rest points.

    Examples
    --------
    >>> from facerender.face import Face
    >>> from facerender.files.rig import load_rig
    >>> st = EditorState(Face(load_rig(), density=500))
    >>> with st.edit("smile"):
    ...     _ = st.zippers.set_length(("AU12", 0), 0.1)
    >>> st.undo(), st.zippers.lengths[("AU12", 0)]
    ('smile', 0.0)
    >>> st.redo(), st.zippers.lengths[("AU12", 0)]
    ('smile', 0.1)
    """

    def __init__(self, face):
        self.face = face
        self.rig = face.rig
        self.zippers = ZipperBoard(self.rig)
        self.molder = Molder(self.rig.mask)
        self.keyframes = Keyframes(self.rig)
        self.library = PoseLibrary(self.rig)
        self.mix = Mix()
        self.history = History()
        #: The AU being built in the AU editor (None: none); its test zipper moves the face.
        self.draft = None
        self._molded = (None, face)
        self._molded_rig = (None, face.rig)
        self._drafted = (None, None, None)  # (draft, molded face, rig with the draft)

    # -- the face --------------------------------------------------------------------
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

    def rig_now(self):
        """The rig on the molder's current mask, without the face's parts: what a drag
        of the molder needs per move (the parts, re-made on the new mask, follow at its
        release; making them takes ~1 s with the mouth's teeth and lips)."""
        rest = self.molder.rest
        if np.array_equal(rest, self.rig.mask.control_points):
            return self.face.rig
        key = rest.tobytes()
        if self._molded_rig[0] != key:
            from dataclasses import replace

            self._molded_rig = (key, replace(self.face.rig, mask=self.molder.molded_patch()))
        return self._molded_rig[1]

    def shown_pose(self) -> dict:
        """The pose the face shows: the zippers' lengths with muted (or not soloed) AUs at 0."""
        return self.mix.apply(self.zippers.lengths)

    def draft_rig(self):
        """The molded face's rig with the draft AU in it (replacing an AU of its name), or
        None without a draft (or one not ready)."""
        d = self.draft
        if d is None or d.ready():
            return None
        from ..muscles.authoring import with_action_unit

        face = self.face_now()
        if self._drafted[0] is not d or self._drafted[1] is not face:
            rig = face.rig
            self._drafted = (d, face, with_action_unit(rig, d.action_unit(rig.mask.shape, rig.mask.control_points)))
        return self._drafted[2]

    def control_points(self, pose=None) -> np.ndarray:
        """(R, C, 3) float64: the molded mask moved by ``pose`` (default the one shown,
        with the draft AU's test zipper pulled)."""
        rig = self.draft_rig()
        if pose is None and rig is not None and self.draft.test > 0:
            shown = {k: z for k, z in self.shown_pose().items() if k[0] != self.draft.name}
            shown.update({k: self.draft.test for k in rig.action_unit(self.draft.name).keys()})
            return rig.control_points(shown)
        return self.rig_now().control_points(self.shown_pose() if pose is None else pose)

    def shape(self, pose=None):
        """Every part's shape (:class:`facerender.face.FaceShape`) of the molded face for
        ``pose`` (default the one shown)."""
        return self.face_now().shape(self.shown_pose() if pose is None else pose)

    def positions(self, pose=None) -> np.ndarray:
        """(N, 3): the skin mesh's vertices for ``pose``."""
        return self.shape(pose)["skin"].positions

    def mesh_hash(self, pose=None) -> str:
        """A short digest of the skin's vertices (float32)."""
        return hashlib.sha1(np.ascontiguousarray(self.positions(pose), dtype=np.float32).tobytes()).hexdigest()[:16]

    # -- undo ------------------------------------------------------------------------
    def snapshot(self) -> Snapshot:
        return Snapshot(dict(self.zippers.lengths), dict(self.zippers.symmetry_on), self.molder.rest.copy(),
                        self.keyframes.keys, frozenset(self.mix.muted), frozenset(self.mix.solo), self.draft)

    def restore(self, snap: Snapshot) -> None:
        self.zippers.lengths = dict(snap.lengths)
        self.zippers.symmetry_on = dict(snap.symmetry)
        self.molder.set_rest(snap.rest)
        self.molder.end_drag()
        self.keyframes.set_keys(snap.keys)
        self.mix.muted, self.mix.solo = set(snap.muted), set(snap.solo)
        self.draft = snap.draft

    @contextlib.contextmanager
    def edit(self, what: str):
        """An edit called ``what``: one undo step if it changed anything. If it raises,
        everything is put back as it was (nothing is lost on a bad value)."""
        before = self.snapshot()
        try:
            yield
        except BaseException:
            self.restore(before)
            raise
        if not before.same(self.snapshot()):
            self.history.record(what, before)

    def begin(self) -> Snapshot:
        """The state before a drag (which ends with :meth:`commit`)."""
        return self.snapshot()

    def commit(self, what: str, before: Snapshot) -> None:
        if not before.same(self.snapshot()):
            self.history.record(what, before)

    def undo(self) -> str | None:
        """Undo the last edit; its name, or None if there was none."""
        step = self.history.undo(self.snapshot())
        if step is None:
            return None
        self.restore(step[1])
        return step[0]

    def redo(self) -> str | None:
        step = self.history.redo(self.snapshot())
        if step is None:
            return None
        self.restore(step[1])
        return step[0]
