"""The editor's side panel: one tab a task, and the actions behind its buttons.

:class:`Panels` is mixed into :class:`~facerender.editor.app.EditorApp`; it builds the
GUI (viser panels: sliders, buttons, text fields, the still) and runs what the buttons
ask: keyframes and playing, script and mask files, the camera sphere, the render.

Tabs: *Zippers* (a slider a zipper, symmetry per AU, reset), *Keys* (frames to the next
keyframe, record, scrub, play, .scr files), *Molder* (spline-molder mode, undo, .spl
files), *Camera* (rho, theta, phi), *Render* (a Mitsuba still, shown and saved as EXR).
"""

from __future__ import annotations

import threading
import time
import warnings
from pathlib import Path

import numpy as np

from ..errors import InputError
from .view import SphereCamera, camera_up

__all__ = ["Panels", "ZIPPER_HINT", "MOLDER_HINT"]

ZIPPER_HINT = "Drag a zipper marker along its strip; orbit by dragging elsewhere."
MOLDER_HINT = "spline-molder: drag near a control point to move it in the view plane."


class Panels:
    """The GUI half of the editor (mixed into EditorApp, which provides the server,
    the state, the lock, ``_button``, ``_guard``, ``notify`` and the drawing)."""

    def _pose_text(self) -> str:
        active = [f"{self.state.rig.zipper(k).label} {z:.3f}" for k, z in self.state.zippers.lengths.items() if z > 0]
        return "**pose:** " + (", ".join(active) if active else "neutral")

    def _molder_text(self) -> str:
        m = self.state.molder
        sel = "none" if m.selected is None else f"({m.selected[0]}, {m.selected[1]})"
        ties = "" if m.selected is None or len(m.group(m.selected)) < 2 else f", tied with {len(m.group(m.selected)) - 1}"
        return f"**control point:** {sel}{ties}; undo steps: {len(m._undo)}"

    def _keys_text(self) -> str:
        k = self.state.keyframes
        rig = self.state.rig

        def moved(pose):
            text = ", ".join(f"{rig.zipper(key).label} {z:.3f}" for key, z in pose.items() if z > 0)
            return text or "neutral"

        lines = [f"{i + 1}. +{key.frames} frames: {moved(key.pose)}" for i, key in enumerate(k.keys)]
        return f"**keyframes:** {len(k.keys)}, {k.n_frames} frames in all  \n" + "  \n".join(lines)

    def _build_gui(self) -> None:
        gui = self.server.gui
        # No share button: it would open a public tunnel to an editor meant for this machine.
        gui.configure_theme(control_width="large", dark_mode=False, show_logo=False, show_share_button=False)
        self.status = gui.add_markdown(ZIPPER_HINT, order=1000)
        tabs = gui.add_tab_group()
        self._zipper_tab(tabs.add_tab("Zippers"))
        self._keyframe_tab(tabs.add_tab("Keys"))
        self._molder_tab(tabs.add_tab("Molder"))
        self._camera_tab(tabs.add_tab("Camera"))
        self._render_tab(tabs.add_tab("Render"))

    def _zipper_tab(self, tab) -> None:
        gui, st = self.server.gui, self.state
        with tab:
            self.pose_text = gui.add_markdown(self._pose_text())
            self.symmetry_boxes = {}
            for au in st.rig.action_units:
                with gui.add_folder(f"{au.name} ({au.symmetry.name})"):
                    for key in au.keys():
                        s = gui.add_slider(
                            st.rig.zipper(key).label, min=0.0, max=float(au.zipmax), step=0.001,
                            initial_value=float(st.zippers.lengths[key]),
                        )
                        s.on_update(self._slider(key))
                        self.sliders[key] = s
                    box = gui.add_checkbox(
                        "symmetry", initial_value=st.zippers.symmetry_on[au.name], disabled=len(au.zippers) < 2,
                        hint="ON: both sides move together; MEDIAL AUs have one zipper",
                    )
                    box.on_update(self._guard("symmetry", self._symmetry(au.name)))
                    self.symmetry_boxes[au.name] = box
            self._button("Reset zippers", "reset", lambda e: self.reset_zippers())

    def _slider(self, key):
        def cb(event):
            if event.client is None:  # we moved it ourselves
                return
            self.set_length(key, event.target.value)

        return self._guard("zipper", cb)

    def _symmetry(self, name):
        def cb(event):
            if event.client is None:
                return
            with self.lock:
                changed = self.state.zippers.set_symmetry(name, event.target.value)
                self._show_lengths(changed)
                if changed:
                    self.push_mesh()

        return cb

    def reset_zippers(self) -> None:
        with self.lock:
            changed = self.state.zippers.reset()
            self._show_lengths(changed)
            self.push_mesh()

    def set_pose(self, pose) -> None:
        with self.lock:
            changed = self.state.zippers.set_pose(pose)
            self._show_lengths(changed)
            self.push_mesh()

    def _keyframe_tab(self, tab) -> None:
        gui = self.server.gui
        with tab:
            self.frames_in = gui.add_number("frames to next keyframe", initial_value=24, min=1, max=10000, step=1)
            self._button("Record keyframe", "record keyframe", lambda e: self.record_keyframe())
            self._button("Delete last keyframe", "delete keyframe", lambda e: self._delete_key())
            self.keys_text = gui.add_markdown(self._keys_text())
            self.scrub = gui.add_slider("frame", min=0, max=1, step=1, initial_value=0)
            self.scrub.on_update(self._guard("scrub", self._scrubbed))
            self.fps_in = gui.add_number("fps", initial_value=24, min=1, max=120, step=1)
            self._button("Play", "play", lambda e: self.play())
            self._button("Stop", "stop", lambda e: self.stop_playing())
            self.script_path = gui.add_text("script (.scr)", initial_value="edit.scr")
            self._button("Save script", "save script", lambda e: self.save_script(self.script_path.value))
            self._button("Load script", "load script", lambda e: self.load_script(self.script_path.value))

    def _refresh_keys(self) -> None:
        n = self.state.keyframes.n_frames
        self.scrub.max = max(1, n - 1)
        self.keys_text.content = self._keys_text()

    def record_keyframe(self):
        with self.lock:
            key = self.state.keyframes.record(self.state.zippers.pose(), int(self.frames_in.value))
            self._refresh_keys()
            self.scrub.value = self.state.keyframes.n_frames - 1
            return key

    def _delete_key(self) -> None:
        with self.lock:
            self.state.keyframes.delete_last()
            self._refresh_keys()

    def _scrubbed(self, event) -> None:
        if event.client is None:
            return
        self.show_frame(int(event.target.value))

    def show_frame(self, k: int, frames=None) -> None:
        frames = self.state.keyframes.frames() if frames is None else frames
        k = int(np.clip(k, 0, len(frames) - 1))
        self.set_pose(frames[k])

    def play(self) -> None:
        """Play the sequence in a background thread, with the cosine motion."""
        self.stop_playing()
        frames = self.state.keyframes.frames()
        fps = float(self.fps_in.value)
        stop = threading.Event()

        def loop():
            t0 = time.perf_counter()
            for k in range(len(frames)):
                if stop.is_set():
                    return
                self.show_frame(k, frames)
                self.scrub.value = k
                wait = t0 + (k + 1) / fps - time.perf_counter()
                if wait > 0:
                    stop.wait(wait)

        self._player = (stop, threading.Thread(target=self._guard("play", lambda e: loop()), daemon=True))
        self._player[1].start()

    def stop_playing(self) -> None:
        if self._player is not None:
            self._player[0].set()
            self._player[1].join(timeout=2.0)
            self._player = None

    def save_script(self, text: str) -> Path:
        from ..files.scr import write_script

        path = self.workdirs.resolve(text, suffix=".scr")
        with self.lock:
            if not self.state.keyframes.keys:
                raise InputError("no keyframes recorded yet; record one first")
            script = self.state.keyframes.script()
        write_script(path, script)
        self.notify(None, "saved", str(path), color="green")
        return path

    def load_script(self, text: str) -> None:
        from ..files.scr import read_script

        path = self.workdirs.resolve(text, suffix=".scr", must_exist=True)
        script = read_script(path, rig=self.state.rig)
        with self.lock, warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            self.state.keyframes.load(script)
            self._refresh_keys()
            self.scrub.value = 0
            self.show_frame(0)
        self.notify(None, "loaded", f"{path}: {len(script.scenes)} scenes", color="green")
        for w in caught:  # e.g. moves that start away from the current length
            self.notify(None, "note", str(w.message), color="yellow")

    def _molder_tab(self, tab) -> None:
        gui = self.server.gui
        with tab:
            self.molder_mode = gui.add_checkbox("spline-molder mode", initial_value=False,
                                                hint="show the control grid; drag a point in the view plane")
            self.molder_mode.on_update(self._guard("molder mode", lambda e: self.set_molder_mode(e.target.value)))
            gui.add_markdown("Drag on the face or the grid: the point nearest the cursor ray moves "
                             "at constant depth. Orbit on empty space or with the Camera tab.")
            self.molder_text = gui.add_markdown(self._molder_text())
            self._button("Undo", "undo", lambda e: self.undo())
            self.mask_path = gui.add_text("mask (.spl)", initial_value="molded.spl")
            self._button("Save mask", "save mask", lambda e: self.save_mask(self.mask_path.value))
            self._button("Load mask", "load mask", lambda e: self.load_mask(self.mask_path.value))

    def undo(self) -> bool:
        with self.lock:
            done = self.state.molder.undo()
            self.molder_text.content = self._molder_text()
            self.push_mesh()
        if not done:
            self.notify(None, "undo", "nothing to undo", color="yellow")
        return done

    def save_mask(self, text: str) -> Path:
        from ..files.spl import write_spl

        path = self.workdirs.resolve(text, suffix=".spl")
        with self.lock:
            patch = self.state.molder.molded_patch()
        write_spl(patch, path)
        self.notify(None, "saved", str(path), color="green")
        return path

    def load_mask(self, text: str) -> None:
        from ..files.spl import read_spl

        path = self.workdirs.resolve(text, suffix=".spl", must_exist=True)
        patch = read_spl(path)
        with self.lock:
            self.state.load_mask(patch)
            self.molder_text.content = self._molder_text()
            self.push_mesh()
        self.notify(None, "loaded", str(path), color="green")

    def _camera_tab(self, tab) -> None:
        gui, c = self.server.gui, self.camera
        with tab:
            self.rho = gui.add_slider("rho", min=0.5, max=float(max(12.0, 3 * c.rho)), step=0.01, initial_value=round(c.rho, 2))
            self.theta = gui.add_slider("theta (deg)", min=-180.0, max=180.0, step=0.5, initial_value=0.0)
            self.phi = gui.add_slider("phi (deg)", min=-89.0, max=89.0, step=0.5, initial_value=0.0)
            for s in (self.rho, self.theta, self.phi):
                s.on_update(self._guard("camera", self._camera_from_sliders))
            self._button("Front view", "camera", lambda e: self.front_view())

        @self.server.on_client_connect
        def _(client):
            self.camera_to_client(client, self.camera)
            client.camera.on_update(self._camera_moved)

    def set_camera(self, cam: SphereCamera) -> None:
        """Put every page's camera at ``cam`` and show its sphere coordinates."""
        self._apply_camera(cam)
        self.rho.value = round(float(np.clip(cam.rho, self.rho.min, self.rho.max)), 3)
        self.theta.value, self.phi.value = round(cam.theta, 1), round(cam.phi, 1)

    def front_view(self) -> None:
        self.set_camera(self.home)

    def _render_tab(self, tab) -> None:
        gui = self.server.gui
        with tab:
            self.res_in = gui.add_dropdown("resolution", ("320x240", "640x480", "1280x960"), initial_value="320x240")
            self.spp_in = gui.add_number("samples per pixel", initial_value=16, min=1, max=4096, step=1)
            self.exr_path = gui.add_text("still (.exr)", initial_value="still.exr")
            self._button("Render still", "render", lambda e: self.render_still_async(getattr(e, "client", None)))
            self.still = gui.add_image(np.full((8, 8, 3), 200, np.uint8), label="still", visible=False)

    def render_still_async(self, client) -> None:
        """Render the current pose from the page's current view in a background thread."""
        if self._render_thread is not None and self._render_thread.is_alive():
            raise InputError("a still is already rendering; wait for it")
        path = self.workdirs.resolve(self.exr_path.value, suffix=".exr")
        w, h = (int(x) for x in self.res_in.value.split("x"))
        spp = int(self.spp_in.value)
        with self.lock:
            pose = self.state.zippers.pose()
        cam = client.camera if client is not None else None
        camera = self.camera.render_camera() if cam is None else (
            tuple(cam.position), tuple(cam.look_at), tuple(camera_up(cam.wxyz)), float(np.degrees(cam.fov)))
        note = client.add_notification("rendering", f"{w}x{h}, {spp} spp -> {path.name}", loading=True,
                                       with_close_button=False) if client is not None else None

        def work(_):
            try:
                image = self.render_still(pose, path, camera, (w, h), spp)
                self.still.image = image
                self.still.visible = True
                self.notify(client, "rendered", str(path), color="green")
            finally:
                if note is not None:
                    note.remove()

        self._render_thread = threading.Thread(target=self._guard("render", work), args=(None,), daemon=True)
        self._render_thread.start()

    def render_still(self, pose, path, camera, res, spp) -> np.ndarray:
        """Render the molded face with Mitsuba (``facerender.render.still``) and write
        ``path``; returns the sRGB 8-bit preview shown in the page."""
        from ..color import to_srgb8
        from ..render import setup
        from ..render.settings import RenderSettings
        from ..render.still import render_still

        setup(quiet=True)  # the page's first still sets Mitsuba up (the editor starts without it)
        settings = RenderSettings(width=int(res[0]), height=int(res[1]), spp=int(spp))
        rgba = render_still(self.state.face_now(), pose, path, settings, camera=camera)
        return to_srgb8(rgba)[..., :3]
