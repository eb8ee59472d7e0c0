"""The Poses tab: a library of named expressions, a blend of two, emotion presets."""

from __future__ import annotations

from ...errors import InputError
from ..poses import blend, presets

__all__ = ["PosesTab"]


class PosesTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``workdirs``, ``page``."""

    def __init__(self, state, drawing, workdirs, page):
        self.state, self.drawing, self.workdirs, self.page = state, drawing, workdirs, page
        self.presets = presets(state.rig)

    def routes(self) -> dict:
        return {"pose_save": self.save, "pose_apply": self.apply, "pose_delete": self.delete,
                "pose_blend": self.blend, "preset": self.preset, "library_save": self.library_save,
                "library_load": self.library_load}

    def _show(self, what: str, pose: dict) -> None:
        with self.state.edit(what):
            self.state.zippers.set_pose(pose)
        self.drawing.pose_changed()

    def save(self, msg, client) -> None:
        name = self.state.library.save(msg.text("name", 60), self.state.zippers.pose())
        self.page.notify(f"pose {name!r} saved", "ok")

    def apply(self, msg, client) -> None:
        name = msg.text("name", 60)
        self._show(f"pose {name}", self.state.library.get(name))

    def delete(self, msg, client) -> None:
        self.state.library.delete(msg.text("name", 60))

    def blend(self, msg, client) -> None:
        lib = self.state.library
        a, b = msg.text("a", 60), msg.text("b", 60)
        self._show(f"blend {a}/{b}", blend(self.state.rig, lib.get(a), lib.get(b), msg.raw("w")))

    def preset(self, msg, client) -> None:
        name = msg.text("name", 40)
        if name not in self.presets:
            raise InputError(f"no preset {name!r}; this rig makes {', '.join(self.presets) or 'none yet'}")
        self._show(name, self.state.face.pose(name))

    def library_save(self, msg, client):
        from ...atomic import write_text

        path = self.workdirs.resolve(msg.text("path"), suffix=".json")
        write_text(path, self.state.library.to_json())
        self.page.notify(f"saved {path}", "ok")
        return path

    def library_load(self, msg, client) -> None:
        path = self.workdirs.resolve(msg.text("path"), suffix=".json", must_exist=True)
        if path.stat().st_size > 1024 * 1024:
            raise InputError("a pose library is at most 1 MB", path)
        self.state.library.read_json(path.read_text(encoding="utf-8"), path)
        self.page.notify(f"loaded {path}", "ok")

    def view(self) -> dict:
        return {"poses": sorted(self.state.library.poses), "presets": sorted(self.presets)}
