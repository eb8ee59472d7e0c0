"""The Molder tab: spline-molder mode (thesis 4.3), its picks and drags, .spl files.

A press picks the control point nearest the cursor ray ignoring depth and grabs it; the
drag moves it at constant depth (tied points together). A drag and a loaded mask are
each one undo step. The x-ray toggle is the page's own (it only changes the drawing).
"""

from __future__ import annotations

from ...camera import basis, ray

__all__ = ["MolderTab"]


class MolderTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``workdirs``, ``page``."""

    def __init__(self, state, drawing, workdirs, page):
        self.state, self.drawing, self.workdirs, self.page = state, drawing, workdirs, page
        self.on = False
        self._drag = None  # (camera, size, state before)

    def routes(self) -> dict:
        return {"molder": self.mode, "mpress": self.press, "mdrag": self.drag, "mrelease": self.release,
                "mask_save": self.save, "mask_load": self.load}

    def mode(self, msg, client) -> None:
        self.on = msg.bool("on")

    def press(self, msg, client) -> None:
        """Pick the point nearest the cursor ray and grab it (a click only picks)."""
        camera, size = msg.camera()
        o, d = ray(camera, msg.pixel("px", size), size)
        shown = self.state.control_points()
        m = self.state.molder
        rc = m.pick(o, d, shown=shown)
        m.begin_drag(rc, basis(camera)[0], shown=shown)
        self._drag = (camera, size, self.state.begin())

    def drag(self, msg, client) -> None:
        seq = msg.int("seq", 0, 2**53) if msg.has("seq") else None
        if self._drag is None or not self.state.molder.dragging:
            self.drawing.pose_changed(seq, client)
            return
        camera, size, _ = self._drag
        o, d = ray(camera, msg.pixel("px", size), size)
        self.state.molder.drag(o, d)
        self.drawing.pose_changed(seq, parts=False)  # the release re-makes the parts

    def release(self, msg, client) -> None:
        if self._drag is None:
            return
        before = self._drag[2]
        self._drag = None
        self.state.molder.end_drag()
        self.state.commit("mold", before)
        self.drawing.mask_changed()  # the eyes re-seat and the strips follow the new rest skin

    def save(self, msg, client):
        from ...files.spl import write_spl

        path = self.workdirs.resolve(msg.text("path"), suffix=".spl")
        write_spl(self.state.molder.molded_patch(), path)
        self.page.notify(f"saved {path}", "ok")
        return path

    def load(self, msg, client) -> None:
        from ...files.spl import read_spl

        path = self.workdirs.resolve(msg.text("path"), suffix=".spl", must_exist=True)
        patch = read_spl(path)
        if patch.shape != self.state.rig.mask.shape:
            from ...errors import InputError

            raise InputError(f"the mask's grid is {patch.shape}, the rig's is {self.state.rig.mask.shape}", path)
        with self.state.edit("load mask"):
            self.state.molder.set_rest(patch.control_points)
        self.drawing.mask_changed()
        self.page.notify(f"loaded {path}", "ok")

    def view(self) -> dict:
        m = self.state.molder
        sel = m.picked
        return {"molder": self.on, "point_selected": None if sel is None else list(sel),
                "tied": 0 if sel is None else len(m.group(sel)) - 1}
