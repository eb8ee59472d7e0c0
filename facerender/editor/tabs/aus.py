"""The AU editor tab: build or change an Action Unit on the face (thesis 7.5).

Pick the control points a muscle pulls (a click toggles the point nearest the cursor
ray), drag from a point to set the muscle's direction (the drag's end at the point's
depth, in the view plane), type its mobility and the affector's range, and pull the
test zipper: the face moves as the AU will move it. *save* writes ``auN/auN.au`` and its
``.mus`` files into the first ``--workdir`` folder, with a name file ``face.file`` that
lists the rig's other AUs and this one, so ``facerender validate`` and ``facerender pose
--rig`` take it. Every change is one undo step; a bad value is refused and nothing is lost.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ...camera import basis, ray
from ...errors import InputError
from ...muscles.model import Symmetry
from ..audraft import AuDraft
from ..view import constant_depth_point

__all__ = ["AuTab", "MAX_AU_NUMBER"]

MAX_AU_NUMBER = 99


class AuTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``workdirs``, ``page``."""

    def __init__(self, state, drawing, workdirs, page):
        self.state, self.drawing, self.workdirs, self.page = state, drawing, workdirs, page
        self.on = False
        self._direction = None  # (point index, its shown position, forward, camera, size, state before)

    def routes(self) -> dict:
        return {"au_mode": self.mode, "au_new": self.new, "au_open": self.open, "au_muscle": self.muscle,
                "au_set": self.set, "au_pick": self.pick, "au_dpress": self.dpress, "au_ddrag": self.ddrag,
                "au_drelease": self.drelease, "au_save": self.save}

    @property
    def draft(self) -> AuDraft:
        if self.state.draft is None:
            raise InputError("start an AU first: give its number and press new")
        return self.state.draft

    def _change(self, what: str, draft: AuDraft) -> None:
        with self.state.edit(what):
            self.state.draft = draft
        self.drawing.pose_changed()

    def mode(self, msg, client) -> None:
        self.on = msg.bool("on")
        self.drawing.pose_changed()

    def new(self, msg, client) -> None:
        number = msg.int("number", 1, MAX_AU_NUMBER)
        symmetry = Symmetry[msg.choice("symmetry", ("ON", "OFF", "MEDIAL"))]
        self._change(f"new AU{number}", AuDraft(number, symmetry).with_muscle())
        self.on = True

    def open(self, msg, client) -> None:
        au = self.state.rig.action_unit(msg.text("au", 40))
        self._change(f"open {au.name}", AuDraft.from_action_unit(au))
        self.on = True

    def muscle(self, msg, client) -> None:
        what = msg.choice("do", ("add", "select", "delete"))
        d = self.draft
        if what == "add":
            self._change("add muscle", d.with_muscle())
            return
        i = msg.int("index", 0, max(len(d.muscles) - 1, 0))
        if not d.muscles:
            raise InputError("no muscle yet")
        if what == "select":
            from dataclasses import replace

            self.state.draft = replace(d, current=i)  # a selection is no edit
        else:
            self._change(f"delete muscle {i + 1}", d.without_muscle(i))

    def set(self, msg, client) -> None:
        field = msg.choice("name", ("zipmax", "lmin", "lmax", "mobility", "test"))
        self._change(f"{self.draft.name} {field}", self.draft.with_(field, msg.raw("value")))

    def _nearest(self, msg):
        camera, size = msg.camera()
        o, d = ray(camera, msg.pixel("px", size), size)
        shown = self.state.control_points()
        dist = np.linalg.norm(np.cross(shown - o, d), axis=-1)
        r, c = np.unravel_index(int(np.argmin(dist)), dist.shape)
        return (int(r), int(c)), shown, camera, size

    def pick(self, msg, client) -> None:
        """Toggle the control point nearest the cursor ray in the current muscle."""
        rc, _, _, _ = self._nearest(msg)
        self._change(f"point {rc}", self.draft.toggled(rc))

    def dpress(self, msg, client) -> None:
        """Start a direction drag at the control point nearest the press."""
        rc, shown, camera, size = self._nearest(msg)
        self.draft  # InputError without a draft
        self._direction = (shown[rc].copy(), basis(camera)[0], camera, size, self.state.begin())

    def ddrag(self, msg, client) -> None:
        seq = msg.int("seq", 0, 2**53) if msg.has("seq") else None
        if self._direction is None:
            self.drawing.pose_changed(seq, client)
            return
        point, forward, camera, size, _ = self._direction
        o, d = ray(camera, msg.pixel("px", size), size)
        target = constant_depth_point(point, forward, o, d)
        if np.linalg.norm(target - point) > 1e-6:
            self.state.draft = self.draft.with_direction(target - point)
        self.drawing.pose_changed(seq)

    def drelease(self, msg, client) -> None:
        if self._direction is not None:
            before = self._direction[-1]
            self._direction = None
            self.state.commit(f"{self.draft.name} direction", before)

    def save(self, msg, client):
        """Write the AU into a rig in the first work folder
        (:func:`facerender.files.rig.save_au`): ``auN/auN.au`` and its muscle files, listed
        in a name file there (a copy of the rig's, made on the first save)."""
        from ...files.names import NameFile, read_names, write_names
        from ...files.rig import save_au
        from ...muscles.authoring import check_action_unit
        from ...paths import default_rig

        d = self.draft
        rig = self.state.rig
        au = d.action_unit(rig.mask.shape, rig.mask.control_points)
        name_file = self.workdirs.resolve(msg.text("path", 200) if msg.has("path") else "face.file", suffix=".file")
        if not name_file.exists():
            names = read_names(Path(rig.source) if rig.source else default_rig())
            here = name_file.parent
            write_names(name_file, NameFile(os.path.relpath(names.patch_path(), here),
                                            tuple(os.path.relpath(p, here) for p in names.au_paths())))
        au_path = save_au(au, name_file)
        for problem in check_action_unit(au, rig):
            self.page.notify(problem, "warn")
        self.page.notify(f"saved {au_path} in {name_file}: `facerender pose --rig {name_file} {d.number}`", "ok")
        return au_path, name_file

    def view(self) -> dict:
        d = self.state.draft
        if d is None:
            return {"au_mode": self.on, "draft": None}
        return {"au_mode": self.on, "draft": {
            "name": d.name, "symmetry": d.symmetry.name, "zipmax": d.zipmax, "lmin": d.lmin, "lmax": d.lmax,
            "test": d.test, "current": d.current, "missing": d.ready(),
            "muscles": [{"points": [list(p) for p in m.points], "direction": list(m.direction), "mobility": m.mobility}
                        for m in d.muscles]}}
