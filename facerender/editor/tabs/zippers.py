"""The Zippers tab and the markers on the face: drag, type, symmetry, mute/solo, mirror.

A press on the canvas picks a marker (:func:`facerender.editor.picking.pick`: nearest on
screen among the spread markers, ties toward the drag's direction); the drag then slides
it along its strip (:meth:`ZipperBoard.drag`, the cursor ray through the pointer, less the
marker's spread offset). A drag is one undo step. A typed length is read strictly
(:func:`~facerender.editor.zippers.parse_length`): a bad one is refused beside its box,
and the box shows the length the zipper really has.
"""

from __future__ import annotations

import numpy as np

from ...camera import project, ray
from ...errors import InputError
from ..picking import pick, spread
from ..poses import mirror
from ..zippers import parse_length

__all__ = ["ZippersTab", "Grab"]


class Grab:
    """A marker held by a drag: its key, the page's camera and size, its spread offset,
    and the state before the drag (for the undo step)."""

    def __init__(self, key, camera, size, offset, before):
        self.key, self.camera, self.size, self.offset, self.before = key, camera, size, offset, before


class ZippersTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``view`` (ViewTab:
    the page's last camera), ``page`` (Page)."""

    def __init__(self, state, drawing, view, page):
        self.state, self.drawing, self.view_tab, self.page = state, drawing, view, page
        self.grab: Grab | None = None
        self.labels = {state.rig.zipper(k).label: k for k in state.rig.zipper_keys()}

    def routes(self) -> dict:
        return {"press": self.press, "drag": self.drag, "release": self.release, "set": self.set,
                "symmetry": self.symmetry, "mute": self.mute, "solo": self.mute, "mirror": self.mirror,
                "reset": self.reset}

    def key(self, msg, name="key"):
        label = msg.text(name, 40)
        if label not in self.labels:
            raise InputError(f"{name}: no zipper {label!r}")
        return self.labels[label]

    # -- the markers on screen -------------------------------------------------------
    def screen(self, camera, size):
        """Markers' screen points, strip directions, spread offsets (each (M, 2)), keys."""
        keys = self.state.rig.zipper_keys()
        strips = self.drawing.strip_positions()
        markers = self.drawing.marker_positions()
        pts = project(camera, np.array([markers[k] for k in keys]), size)
        dirs = []
        zs = self.state.zippers
        for k in keys:
            s = strips[k]
            reach = float(np.linalg.norm(np.subtract(*zs.strip(k)[::-1])))
            i = min(int(np.clip(zs.lengths[k] / reach, 0, 1) * (len(s) - 1)), len(s) - 2)
            a, b = project(camera, s[i:i + 2], size)
            dirs.append(b - a)
        dirs = np.array(dirs)
        return pts, dirs, spread(pts, dirs), keys

    def press(self, msg, client) -> None:
        """``{"t": "press", "cam", "px", "move"}``: take the marker there, if any."""
        camera, size = msg.camera()
        px = msg.pixel("px", size)
        move = msg.vector("move", 2, 1e5) if msg.has("move") else None
        pts, dirs, off, keys = self.screen(camera, size)
        zs = self.state.zippers
        i = pick(pts + off, dirs, [zs.lengths[k] for k in keys], [zs.zipmax(k) for k in keys], px, move)
        if i is None:
            self.grab = None
            self.page.json({"t": "grabbed", "key": None}, client=client)
            return
        self.grab = Grab(keys[i], camera, size, off[i], self.state.begin())
        self.page.json({"t": "grabbed", "key": self.state.rig.zipper(keys[i]).label}, client=client)

    def drag(self, msg, client) -> None:
        """``{"t": "drag", "px", "seq"}``: the held marker to the pointer."""
        seq = msg.int("seq", 0, 2**53) if msg.has("seq") else None
        g = self.grab
        if g is None:
            self.drawing.pose_changed(seq, client)  # answer, so the page sends the next
            return
        o, d = ray(g.camera, msg.pixel("px", g.size) - g.offset, g.size)
        self.state.zippers.drag(g.key, o, d)
        self.drawing.pose_changed(seq)

    def release(self, msg, client) -> None:
        g, self.grab = self.grab, None
        if g is not None:
            self.state.commit(self.state.rig.zipper(g.key).label, g.before)

    # -- the panel -------------------------------------------------------------------
    def set(self, msg, client) -> None:
        """``{"t": "set", "key": "AU1L", "value": "0.05"}``: a typed length."""
        key = self.key(msg)
        label = self.state.rig.zipper(key).label
        z = parse_length(msg.raw("value"), label, self.state.zippers.zipmax(key))
        with self.state.edit(label):
            self.state.zippers.set_length(key, z)
        self.drawing.pose_changed()

    def symmetry(self, msg, client) -> None:
        au = self.state.rig.action_unit(msg.text("au", 40)).name
        with self.state.edit(f"{au} symmetry"):
            self.state.zippers.set_symmetry(au, msg.bool("on"))
        self.drawing.pose_changed()

    def mute(self, msg, client) -> None:
        au = self.state.rig.action_unit(msg.text("au", 40)).name
        with self.state.edit(f"{msg.type} {au}"):
            self.state.mix.set(self.state.rig, au, msg.type, msg.bool("on"))
        self.drawing.pose_changed()

    def mirror(self, msg, client) -> None:
        to = msg.choice("to", ("L", "R"))
        with self.state.edit(f"mirror to {to}"):
            self.state.zippers.set_pose(mirror(self.state.rig, self.state.zippers.lengths, to))
        self.drawing.pose_changed()

    def reset(self, msg, client) -> None:
        with self.state.edit("reset zippers"):
            self.state.zippers.reset()
        self.drawing.pose_changed()

    def view(self) -> dict:
        st = self.state
        zs = st.zippers
        cam, size = self.view_tab.camera, self.view_tab.size
        from ...camera import Camera

        c = Camera(tuple(cam.position()), tuple(cam.target), tuple(cam.up()), cam.fov)
        _, _, off, keys = self.screen(c, size)
        return {"lengths": {st.rig.zipper(k).label: zs.lengths[k] for k in keys},
                "symmetry": dict(zs.symmetry_on), "muted": sorted(st.mix.muted), "solo": sorted(st.mix.solo),
                "spread": {st.rig.zipper(k).label: [round(float(x), 2) for x in off[i]] for i, k in enumerate(keys)},
                "grabbed": None if self.grab is None else st.rig.zipper(self.grab.key).label}
