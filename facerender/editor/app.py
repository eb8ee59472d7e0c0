"""The editor in the browser: a viser page drawn from :class:`~.state.EditorState`.

This module holds the server, the 3D scene and the drags on it; the side panel and
the actions behind its buttons are :mod:`.panels` (mixed in).

The page holds no state of its own. A marker drag, a slider, a button arrive here as
events; they are passed to the state classes, and what changed is drawn back (the face
mesh, markers, sliders). Bad input from the page (a path outside the ``--workdir``
folders, a malformed file) becomes a notification in the page and the server goes on.

Scene tree::

    /face                    the skin mesh (draggable in spline-molder mode)
    /eyes/<name>             eye globes
    /zippers                 a frame ZIPPER_LIFT in front of the mask
    /zippers/<label>/strip   a strip from the zipper point toward the origin
    /zippers/<label>/marker  the draggable marker (slides along the strip only)
    /zippers/<label>/origin  the strip's static end
    /zippers/<label>/label   the .au label (AU1L, AU1R, ...)
    /molder/grid             the control polygon (rows and columns)
    /molder/points           the control points (draggable)
    /molder/selected         the picked point
"""

from __future__ import annotations

import contextlib
import io
import threading
import time
import traceback

import numpy as np
import viser

from ..errors import InputError
from .panels import MOLDER_HINT, ZIPPER_HINT, Panels
from .state import EditorState
from .view import SphereCamera, camera_forward
from .workdirs import Workdirs

__all__ = ["EditorApp", "SKIN_RGB", "ZIPPER_LIFT"]

SKIN_RGB = (226, 184, 160)
EYE_RGB = (235, 235, 228)
MARKER_RADIUS = 0.025
POINT_RADIUS = 0.018
#: The zippers are drawn this far in front of the mask (toward -y, the viewer): their
#: vectors lie up to 0.05 inside the skin, which would hide them. Only the drawing moves;
#: drags are taken back into the zippers' own coordinates.
ZIPPER_LIFT = np.array([0.0, -0.08, 0.0])
BAD_INPUT = (InputError, ValueError, OSError, UnicodeDecodeError)


def _rgb(color) -> tuple:
    return tuple(int(round(255 * float(np.clip(c, 0, 1)))) for c in color)


def _sphere(radius: float, n: int = 8):
    """A small UV sphere mesh (vertices, faces) for the control-point instances."""
    th = np.linspace(0, np.pi, n + 1)
    ph = np.linspace(0, 2 * np.pi, 2 * n, endpoint=False)
    t, p = np.meshgrid(th, ph, indexing="ij")
    v = radius * np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    m = 2 * n
    faces = []
    for i in range(n):
        for j in range(m):
            a, b = i * m + j, i * m + (j + 1) % m
            c, d = a + m, b + m
            faces += [(a, c, b), (b, c, d)]
    return v.astype(np.float32), np.array(faces, dtype=np.uint32)


class EditorApp(Panels):
    """The editor's viser server.

    Parameters
    ----------
    state : EditorState
    workdirs : Workdirs
        The only folders files are read from and written to.
    host, port : str, int
        Where to serve; ``port=0`` picks a free port (see :attr:`port`).
    """

    def __init__(self, state: EditorState, workdirs: Workdirs, host: str = "127.0.0.1", port: int = 8080, verbose: bool = False):
        self.state = state
        self.workdirs = workdirs
        self.lock = threading.RLock()
        self.mesh_version = 0
        self.mesh_sent_at = 0.0
        self.last_error = None
        self.messages: list[str] = []
        self.actions: dict = {}
        self._player = None
        self._render_thread = None
        self._camera_set_at = 0.0
        self._quiet = (lambda: contextlib.nullcontext()) if verbose else (lambda: contextlib.redirect_stdout(io.StringIO()))
        with self._quiet():  # viser prints a banner of its own; the command prints one line
            self.server = viser.ViserServer(host=host, port=port, label="facerender edit", verbose=verbose)
        # Never open viser's public share tunnel (a page could ask for one by message).
        self.server.request_share_url = lambda verbose=True: None
        self.port = self.server.get_port()
        self.host = host
        positions = state.positions()
        lo, hi = positions.min(0), positions.max(0)
        center = (lo + hi) / 2
        fov = 35.0
        rho = 1.35 * float(max(hi[2] - lo[2], hi[0] - lo[0])) / 2 / np.tan(np.radians(fov) / 2)
        self.home = SphereCamera(rho=rho, theta=0.0, phi=0.0, target=tuple(center), fov=fov)
        self.camera = self.home
        self._build_scene(positions)
        self._build_gui()
        self._apply_camera(self.camera, initial=True)

    # -- helpers --------------------------------------------------------------------
    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}"

    def stop(self) -> None:
        self.stop_playing()
        with self._quiet():
            self.server.stop()

    def notify(self, client, title: str, body: str, color: str = "red") -> None:
        """A message in the page: a notification to ``client`` (or everyone) + status line."""
        self.messages.append(f"{title}: {body}")
        self.status.content = f"**{title}:** {body}"
        targets = [client] if client is not None else list(self.server.get_clients().values())
        for c in targets:
            try:
                c.add_notification(title, body, auto_close_seconds=8.0, color=color)
            except Exception:  # a client gone away is no reason to fail
                pass

    def _guard(self, what: str, fn):
        """Run a page action; bad input becomes a message in the page, never a crash."""

        def run(event=None):
            client = getattr(event, "client", None)
            try:
                return fn(event)
            except BAD_INPUT as exc:
                self.last_error = str(exc)
                self.notify(client, f"{what} failed", str(exc))
            except Exception as exc:  # keep serving; say what happened
                traceback.print_exc()
                self.last_error = f"{type(exc).__name__}: {exc}"
                self.notify(client, f"{what}: internal error", self.last_error)

        return run

    def _button(self, label: str, what: str, fn):
        """A button whose guarded action is also :attr:`actions` ``[label]`` (tests press
        it without a browser)."""
        action = self._guard(what, fn)
        self.actions[label] = action
        button = self.server.gui.add_button(label)
        button.on_click(action)
        return button

    # -- scene ----------------------------------------------------------------------
    def _build_scene(self, positions) -> None:
        sc = self.server.scene
        sc.set_up_direction("+z")
        sc.world_axes.visible = False
        # No HDRI environment and no soft shadows: in software GL (a browser without a GPU)
        # each costs seconds a frame. A key, a fill and an ambient light instead (a
        # directional light shines from its position toward the origin).
        sc.configure_environment_map(None)
        sc.configure_default_lights(enabled=False, cast_shadow=False)
        sc.add_light_ambient("/lights/ambient", intensity=0.55)
        sc.add_light_directional("/lights/key", intensity=2.2, position=(-1.2, -2.0, 1.6), cast_shadow=False)
        sc.add_light_directional("/lights/fill", intensity=0.9, position=(1.6, -1.2, -0.4), cast_shadow=False)
        st = self.state
        self.face = sc.add_mesh_simple(
            "/face", positions.astype(np.float32), st.mesh.faces.astype(np.uint32), color=SKIN_RGB, side="double",
            cast_shadow=False, receive_shadow=False,
        )
        for eye in getattr(st.rig.mask, "eyes", ()):
            sc.add_icosphere(f"/eyes/{eye.name}", radius=float(eye.radius), color=EYE_RGB, position=tuple(eye.center))
        self.markers, self.sliders = {}, {}
        sc.add_frame("/zippers", show_axes=False, position=tuple(ZIPPER_LIFT))
        for key in st.zippers.keys():
            label = st.rig.zipper(key).label
            color = _rgb(st.rig.action_unit(key[0]).color)
            a, b = st.zippers.strip(key)
            zp = st.rig.zipper(key)
            sc.add_line_segments(f"/zippers/{label}/strip", np.array([[a, b]], dtype=np.float32), color, thickness=0.012)
            sc.add_icosphere(f"/zippers/{label}/origin", radius=0.012, color=color, position=tuple(zp.origin))
            # At the strip's far end: AU1's and AU4's zipper points nearly coincide.
            sc.add_label(f"/zippers/{label}/label", label, position=tuple(b + np.array([0.0, -0.03, 0.0])),
                         font_screen_scale=0.8, anchor="bottom-center")
            m = sc.add_icosphere(
                f"/zippers/{label}/marker", radius=MARKER_RADIUS, color=color, position=tuple(st.zippers.marker(key))
            )
            self.markers[key] = m
        self._marker_drags = {key: self._marker_drag(key) for key in self.markers}
        self._bind_drags(molder=False)
        cp = st.control_points()
        self.grid = sc.add_line_segments("/molder/grid", self._grid_segments(cp), (40, 90, 200), thickness=0.004, visible=False)
        sv, sf = _sphere(POINT_RADIUS)
        n = cp.shape[0] * cp.shape[1]
        self.points = sc.add_batched_meshes_simple(
            "/molder/points", sv, sf,
            batched_wxyzs=np.tile([1.0, 0, 0, 0], (n, 1)), batched_positions=cp.reshape(-1, 3).astype(np.float32),
            batched_colors=(30, 60, 220), visible=False, lod="off", cast_shadow=False, receive_shadow=False,
        )
        self.selected = sc.add_icosphere("/molder/selected", radius=POINT_RADIUS * 1.8, color=(230, 40, 40), visible=False)

        @sc.on_click()
        def _(event):  # molder: a click picks the nearest control point to the ray
            if self.molder_mode.value:
                self._guard("pick", lambda e: self._pick(np.asarray(e.ray_origin), np.asarray(e.ray_direction)))(event)

    def _bind_drags(self, molder: bool) -> None:
        """Only the nodes of the current mode take drags: a node with a drag binding
        catches the pointer (the skin would hide the markers, hidden markers the grid)."""
        for key, m in self.markers.items():
            m.remove_drag_callback()
            if not molder:
                m.on_drag(self._marker_drags[key])
        if hasattr(self, "points"):
            for node in (self.points, self.face):
                node.remove_drag_callback()
                if molder:
                    node.on_drag(self._molder_drag)

    @staticmethod
    def _grid_segments(cp) -> np.ndarray:
        rows = np.stack([cp[:, :-1], cp[:, 1:]], axis=2).reshape(-1, 2, 3)
        cols = np.stack([cp[:-1, :], cp[1:, :]], axis=2).reshape(-1, 2, 3)
        return np.concatenate([rows, cols]).astype(np.float32)

    def push_mesh(self) -> None:
        """Send the face (and, in molder mode, the control grid) for the current state."""
        with self.lock:
            shape = self.state.shape()
            cp = shape.control_points
            self.face.vertices = np.asarray(shape["skin"].positions, np.float32)
            if self.molder_mode.value:
                self.grid.points = self._grid_segments(cp)
                self.points.batched_positions = cp.reshape(-1, 3).astype(np.float32)
                if self.state.molder.selected is not None:
                    self.selected.position = tuple(cp[self.state.molder.selected])
            self.server.flush()
            self.mesh_version += 1
            self.mesh_sent_at = time.perf_counter()

    def _show_lengths(self, changed) -> None:
        """Move markers and sliders of the zippers that changed."""
        for key, z in changed.items():
            self.markers[key].position = tuple(self.state.zippers.marker(key))
            s = self.sliders.get(key)
            if s is not None and abs(s.value - z) > 1e-9:
                s.value = z  # programmatic: the slider's callback sees client None
        self.pose_text.content = self._pose_text()

    def marker_in_view(self, key, z=None) -> np.ndarray:
        """(3,) where the marker of ``key`` is drawn (at length ``z``, default the current)."""
        z = self.state.zippers.lengths[key] if z is None else z
        return self.state.rig.marker(key, z) + ZIPPER_LIFT

    def set_length(self, key, z) -> dict:
        """Set one zipper (and its symmetric partner) and redraw; the page's entry point."""
        with self.lock:
            changed = self.state.zippers.set_length(key, z)
            if changed:
                self._show_lengths(changed)
                self.push_mesh()
            return changed

    def drag_zipper(self, key, ray_origin, ray_direction) -> dict:
        """A marker drag: the cursor ray (in the page's world) slides ``key``'s marker
        along its strip; the face is redrawn. Returns the zippers that changed."""
        with self.lock:
            # The zippers are drawn ZIPPER_LIFT in front of the mask: undo that shift.
            changed = self.state.zippers.drag(key, np.asarray(ray_origin) - ZIPPER_LIFT, ray_direction)
            if changed:
                self._show_lengths(changed)
                self.push_mesh()
            return changed

    def _marker_drag(self, key):
        async def on_drag(event):
            if self.molder_mode.value:
                return

            def act(e):
                cam = np.asarray(e.client.camera.position, dtype=np.float64)
                self.drag_zipper(key, cam, np.asarray(e.end_position, dtype=np.float64) - cam)

            self._guard("zipper drag", act)(event)

        return on_drag

    # -- molder ---------------------------------------------------------------------
    def _pick(self, ray_origin, ray_dir):
        with self.lock:
            cp = self.state.control_points()
            rc = self.state.molder.pick(ray_origin, ray_dir, shown=cp)
            self.selected.position = tuple(cp[rc])
            self.selected.visible = True
            self.molder_text.content = self._molder_text()
            return rc

    async def _molder_drag(self, event):
        if not self.molder_mode.value:
            return

        def act(e):
            cam = np.asarray(e.client.camera.position, dtype=np.float64)
            with self.lock:
                m = self.state.molder
                if e.phase == "start":
                    start = np.asarray(e.start_position, dtype=np.float64)
                    rc = self._pick(cam, start - cam)
                    m.begin_drag(rc, camera_forward(e.client.camera.wxyz), shown=self.state.control_points())
                elif m.dragging:
                    m.drag(cam, np.asarray(e.end_position, dtype=np.float64) - cam)
                    self.push_mesh()
                    if e.phase == "end":
                        m.end_drag()
                        self.molder_text.content = self._molder_text()

        self._guard("spline-molder drag", act)(event)

    def set_molder_mode(self, on: bool) -> None:
        with self.lock:
            for node in (self.grid, self.points):
                node.visible = on
            self.selected.visible = on and self.state.molder.selected is not None
            for key, m in self.markers.items():
                m.visible = not on
            self._bind_drags(molder=on)
            self.push_mesh()
            self.status.content = (MOLDER_HINT if on else ZIPPER_HINT)

    # -- camera ---------------------------------------------------------------------
    def _apply_camera(self, cam: SphereCamera, initial: bool = False) -> None:
        self.camera = cam
        self._camera_set_at = time.time()
        ic = self.server.initial_camera
        ic.position, ic.look_at, ic.up, ic.fov = cam.position(), np.asarray(cam.target), (0.0, 0.0, 1.0), np.radians(cam.fov)
        for client in self.server.get_clients().values():
            self.camera_to_client(client, cam)

    @staticmethod
    def camera_to_client(client, cam: SphereCamera) -> None:
        with client.atomic():
            client.camera.fov = float(np.radians(cam.fov))
            client.camera.up_direction = (0.0, 0.0, 1.0)  # the orbit axis: z up, as the face
            client.camera.position = tuple(cam.position())
            client.camera.look_at = tuple(cam.target)

    def _camera_from_sliders(self, event) -> None:
        if event.client is None:
            return
        self._apply_camera(self.camera.moved(rho=self.rho.value, theta=self.theta.value, phi=self.phi.value))

    def _camera_moved(self, camera) -> None:
        """The user orbited: show the new sphere coordinates (not while a slider drives)."""
        if time.time() - self._camera_set_at < 0.5:
            return
        try:
            cam = SphereCamera.looking(camera.position, camera.look_at, fov=self.camera.fov)
        except ValueError:
            return
        self.camera = cam
        self.rho.value, self.theta.value, self.phi.value = (
            round(float(np.clip(cam.rho, self.rho.min, self.rho.max)), 3),
            round(cam.theta, 1),
            round(cam.phi, 1),
        )
