"""The timeline: keys you select, move, insert and delete; scrub; play and loop; .scr files.

Every frame's pose is :meth:`Keyframes.pose` (closed form): scrubbing frame 10^7 costs
what frame 1 does, and playing shows frame after frame without a table. A script file
is read only up to :data:`MAX_SCRIPT_BYTES`, and one over the editor's limits
(:data:`~facerender.editor.keyframes.MAX_FRAMES`, :data:`~facerender.editor.keyframes.MAX_KEYS`)
is refused with a message; nothing changes then.
"""

from __future__ import annotations

import threading
import time

from ...errors import InputError
from ..keyframes import check_frame

__all__ = ["KeysTab", "Player", "MAX_SCRIPT_BYTES", "MAX_FPS"]

#: The largest .scr file the editor reads (a scene is a few lines: ~10^5 scenes).
MAX_SCRIPT_BYTES = 4 * 1024 * 1024
MAX_FPS = 120


class Player:
    """Plays frames ``0 .. n - 1`` at ``fps`` in a thread, calling ``show(k)``; loops if
    asked. ``show`` runs under ``lock``."""

    def __init__(self, lock):
        self.lock = lock
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @property
    def playing(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def start(self, n_frames: int, fps: float, loop: bool, show, first: int = 0, on_error=None) -> None:
        self.stop()
        self._stop = stop = threading.Event()

        def run():
            try:
                k, t0, shown = first, time.perf_counter(), 0
                while not stop.is_set():
                    with self.lock:
                        show(k)
                    shown += 1
                    k += 1
                    if k >= n_frames:
                        if not loop:
                            return
                        k = 0
                    wait = t0 + shown / fps - time.perf_counter()
                    if wait > 0:
                        stop.wait(wait)
            except Exception as exc:  # the player's thread reports, it does not die silently
                if on_error is not None:
                    on_error(exc)

        self._thread = threading.Thread(target=run, daemon=True, name="facerender-edit-player")
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        self._thread = None


class KeysTab:
    """Parameters: ``state`` (EditorState), ``drawing`` (Drawing), ``workdirs`` (Workdirs),
    ``player`` (Player), ``page`` (Page), ``on_error`` (callable(exc), the app's report)."""

    def __init__(self, state, drawing, workdirs, player, page, on_error=None, send_view=None):
        self.state, self.drawing, self.workdirs, self.player, self.page = state, drawing, workdirs, player, page
        self.on_error, self.send_view = on_error, send_view
        self._viewed = 0.0
        self.frame = 0
        self.loop = False

    def routes(self) -> dict:
        return {"key_insert": self.insert, "key_append": self.append, "key_move": self.move,
                "key_delete": self.delete, "key_select": self.select, "frame": self.scrub,
                "play": self.play, "stop": lambda m, c: self.stop(), "script_save": self.save,
                "script_load": self.load}

    @property
    def keyframes(self):
        """The state's :class:`~facerender.editor.keyframes.Keyframes` (its ``keys`` are the keys)."""
        return self.state.keyframes

    def show(self, k: int) -> None:
        """Put the face at frame ``k``'s pose (the zippers follow)."""
        self.frame = k
        self.state.zippers.set_pose(self.keyframes.pose(k))
        self.drawing.pose_changed()

    def insert(self, msg, client) -> None:
        """The current pose as a key at ``frame`` (the playhead; a key there is replaced)."""
        frame = check_frame(msg.raw("frame"), "keyframe frame", 1)
        with self.state.edit(f"key at {frame}"):
            self.keyframes.insert(frame, self.state.zippers.pose())
        self.frame = frame

    def append(self, msg, client) -> None:
        with self.state.edit("append key"):
            i = self.keyframes.append(msg.raw("frames"), self.state.zippers.pose())
        self.frame = self.keyframes.keys[i].frame

    def move(self, msg, client) -> None:
        i = msg.int("index", 0, max(len(self.keyframes.keys) - 1, 0))
        with self.state.edit(f"move key {i + 1}"):
            self.keyframes.move(i, msg.raw("frame"))
        self.show(self.keyframes.keys[i].frame)

    def delete(self, msg, client) -> None:
        i = msg.int("index", 0, max(len(self.keyframes.keys) - 1, 0))
        with self.state.edit(f"delete key {i + 1}"):
            self.keyframes.delete(i)

    def select(self, msg, client) -> None:
        """Select key ``index`` and show its pose."""
        if not self.keyframes.keys:
            raise InputError("no keyframes yet")
        i = msg.int("index", 0, len(self.keyframes.keys) - 1)
        self.keyframes.key_selected = i
        self.show(self.keyframes.keys[i].frame)

    def scrub(self, msg, client) -> None:
        self.show(check_frame(msg.raw("k"), "frame"))

    def play(self, msg, client) -> None:
        fps = msg.number("fps", 1, MAX_FPS)
        self.loop = msg.bool("loop")
        if not self.keyframes.keys:
            raise InputError("no keyframes to play; add one first")
        n = self.keyframes.n_frames
        first = self.frame if 0 <= self.frame < n - 1 else 0
        self.player.start(n, fps, self.loop, self.play_frame, first, self.on_error)

    def play_frame(self, k: int) -> None:
        """A frame while playing; the panel and the playhead are told 10 times a second."""
        self.show(k)
        now = time.perf_counter()
        if self.send_view is not None and (now - self._viewed > 0.1 or k == self.keyframes.n_frames - 1):
            self._viewed = now
            self.send_view()

    def stop(self) -> None:
        self.player.stop()

    def save(self, msg, client):
        from ...files.scr import write_script

        path = self.workdirs.resolve(msg.text("path"), suffix=".scr")
        write_script(path, self.keyframes.script(source=path))
        self.page.notify(f"saved {path}", "ok")
        return path

    def load(self, msg, client) -> None:
        from ...files.scr import read_script

        path = self.workdirs.resolve(msg.text("path"), suffix=".scr", must_exist=True)
        size = path.stat().st_size
        if size > MAX_SCRIPT_BYTES:
            raise InputError(f"is {size} bytes; the editor reads scripts of at most {MAX_SCRIPT_BYTES}", path)
        script = read_script(path, rig=self.state.rig)
        self.player.stop()
        with self.state.edit("load script"):
            jumps = self.keyframes.load(script)
        self.show(0)
        self.page.notify(f"loaded {path}: {len(script.scenes)} keys, {script.num_frames} frames", "ok")
        if jumps:
            self.page.notify(f"{len(jumps)} moves start away from the current length (the face jumps there; "
                             f"the keys play smoothly): {jumps[0]}", "warn")

    def view(self) -> dict:
        rig = self.state.rig

        def text(pose):
            return ", ".join(f"{rig.zipper(k).label} {z:.3f}" for k, z in pose.items() if z > 0) or "neutral"

        return {"keys": [{"frame": k.frame, "pose": text(k.pose)} for k in self.keyframes.keys],
                "key_selected": self.keyframes.key_selected, "n_frames": self.keyframes.n_frames, "frame": self.frame,
                "playing": self.player.playing, "loop": self.loop}
