"""The Render tab: a Mitsuba still of the pose shown, from the page's view.

The still goes through :func:`facerender.render.still.shoot_in_passes` (the one renderer
cache), in passes so the page shows progress and a cancel takes effect after the pass
under way. Before it starts, :class:`Estimate` says how long the setting takes (samples
times the rate measured on this machine, refined by every still); a setting estimated
past :data:`MAX_SECONDS` is refused with the estimate and what would fit.
"""

from __future__ import annotations

import math
import threading
import time

from ...errors import InputError

__all__ = ["RenderTab", "Estimate", "MAX_SECONDS", "MAX_SIDE", "MAX_SPP"]

#: The longest still the editor starts (seconds, estimated).
MAX_SECONDS = 600.0
MAX_SIDE = 4096
MAX_SPP = 4096


class Estimate:
    """Seconds a still takes: ``setup`` once, then ``rate`` seconds a sample.

    The defaults are this project's 2-core development machine (a 1280 x 960, 4096 spp
    still took about 37 minutes there: 0.44 us a sample); each finished still refines the
    rate.
    """

    def __init__(self, rate: float = 0.45e-6, setup: float = 20.0):
        self.rate, self.setup, self.ready = rate, setup, False

    def seconds(self, width: int, height: int, spp: int) -> float:
        return (0.0 if self.ready else self.setup) + width * height * spp * self.rate

    def learn(self, samples: int, seconds: float) -> None:
        if samples > 0 and seconds > 0:
            self.rate = 0.5 * self.rate + 0.5 * seconds / samples
        self.ready = True


def say(seconds: float) -> str:
    """'8 s', '2 min 5 s', '1 h 2 min'."""
    s = int(math.ceil(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60} s"
    return f"{s // 3600} h {s % 3600 // 60} min"


class PassClock:
    """Times a render's passes: the time left after each, and the rate without the setup
    (the first pass carries the scene's loading and compilation)."""

    def __init__(self, t0: float):
        self.t0 = t0
        self.first = None  # (time, passes done) at the first report
        self.total = 1

    def passed(self, now: float, done: int, total: int) -> float:
        """Seconds left after ``done`` of ``total`` passes."""
        self.total = total
        if self.first is None:
            self.first = (now, done)
        t_first, d_first = self.first
        each = (now - self.t0) / done if done == d_first else (now - t_first) / (done - d_first)
        return each * (total - done)

    def samples_and_seconds(self, samples: int, now: float) -> tuple[int, float]:
        """The samples and seconds of the passes after the first ((0, 0) with one pass)."""
        if self.first is None or self.total <= 1:
            return 0, 0.0
        t_first, d_first = self.first
        return samples * (self.total - d_first) // self.total, now - t_first


def png_base64(rgba) -> str:
    """The sRGB 8-bit preview of a scene-linear image as base64 PNG (shown in the page)."""
    import base64
    import io

    from PIL import Image

    from ...color import to_srgb8

    buf = io.BytesIO()
    Image.fromarray(to_srgb8(rgba)[..., :3]).save(buf, format="PNG")
    return base64.b64encode(buf.getvalue()).decode()


class RenderTab:
    """Parameters: ``state`` (EditorState), ``view`` (ViewTab: the page's camera),
    ``workdirs``, ``page``, ``lock`` (the editor's), ``on_error`` (callable(exc))."""

    def __init__(self, state, view, workdirs, page, lock, on_error=None):
        self.state, self.view_tab, self.workdirs, self.page, self.lock = state, view, workdirs, page, lock
        self.on_error = on_error
        self.estimate = Estimate()
        self.thread: threading.Thread | None = None
        self.cancel_flag = threading.Event()
        self.progress = None  # (done, total, seconds left) while rendering
        self.last = None  # path of the last still

    def routes(self) -> dict:
        return {"estimate": self.say_estimate, "render": self.render, "cancel": self.cancel}

    def settings(self, msg):
        w = msg.int("w", 16, MAX_SIDE)
        h = msg.int("h", 16, MAX_SIDE)
        spp = msg.int("spp", 1, MAX_SPP)
        secs = self.estimate.seconds(w, h, spp)
        if secs > MAX_SECONDS:
            fit = max(1, int((MAX_SECONDS - (0 if self.estimate.ready else self.estimate.setup))
                             / (w * h * self.estimate.rate)))
            raise InputError(f"{w}x{h} at {spp} spp takes about {say(secs)} here; the editor renders stills of "
                             f"up to {say(MAX_SECONDS)}: at {w}x{h} use at most {fit} spp")
        return w, h, spp, secs

    def say_estimate(self, msg, client) -> None:
        w, h, spp, secs = self.settings(msg)
        self.page.json({"t": "estimate", "seconds": secs, "text": f"about {say(secs)}"}, client=client)

    @property
    def rendering(self) -> bool:
        return self.thread is not None and self.thread.is_alive()

    def render(self, msg, client) -> None:
        if self.rendering:
            raise InputError("a still is rendering; cancel it or wait")
        w, h, spp, secs = self.settings(msg)
        path = self.workdirs.resolve(msg.text("path"), suffix=".exr")
        camera = msg.camera()[0] if msg.has("cam") else None
        if camera is not None:
            camera = (camera.origin, camera.target, camera.up, camera.fov)
        with self.lock:
            face, pose = self.state.face_now(), self.state.shown_pose()
        self.cancel_flag = threading.Event()
        self.progress = (0, 1, secs)
        self.thread = threading.Thread(target=self._work, args=(face, pose, path, camera, (w, h, spp)),
                                       daemon=True, name="facerender-edit-render")
        self.thread.start()

    def cancel(self, msg=None, client=None) -> None:
        if not self.rendering:
            raise InputError("no still is rendering")
        self.cancel_flag.set()

    def _work(self, face, pose, path, camera, size) -> None:
        from ...render import setup
        from ...render.settings import RenderSettings
        from ...render.still import shoot_in_passes, write_still

        w, h, spp = size
        clock = PassClock(time.perf_counter())
        try:
            setup(quiet=True)  # the first still sets Mitsuba up (the editor starts without it)

            def progress(done, total):
                left = clock.passed(time.perf_counter(), done, total)
                self.progress = (done, total, left)
                self.page.json({"t": "progress", "done": done, "total": total, "left": say(left)})

            still = shoot_in_passes(face, pose, RenderSettings(width=w, height=h, spp=spp), camera, progress,
                                    self.cancel_flag.is_set)
            if still is None:
                self.page.notify("render cancelled", "warn")
                self.page.json({"t": "progress", "done": 0, "total": 0, "left": ""})
                return
            write_still(path, still)
            self.estimate.learn(*clock.samples_and_seconds(w * h * spp, time.perf_counter()))
            self.last = path
            self.page.json({"t": "still", "png": png_base64(still.rgba), "path": str(path)})
            self.page.notify(f"rendered {path} in {say(time.perf_counter() - clock.t0)}", "ok")
        except Exception as exc:
            if self.on_error is not None:
                self.on_error(exc)
        finally:
            self.progress = None

    def view(self) -> dict:
        p = self.progress
        return {"rendering": self.rendering, "progress": None if p is None else {"done": p[0], "total": p[1]}}
