"""The editor: the state, its tabs, the drawing and the server, composed.

:class:`EditorApp` owns nothing but the wiring. A message from the page is read
(:class:`~.protocol.Message`) and handed to the tab whose ``routes()`` name its type;
then every page is sent the state's view (each tab's ``view()``). Bad input (an
:class:`~facerender.errors.InputError`) becomes a message in the page, beside the field
it came from; any other exception is a bug: it is logged with its traceback and the
page says so, and the server goes on.
"""

from __future__ import annotations

import json
import logging
import threading

import numpy as np

from ..errors import InputError
from ..muscles.appearance import describe
from .assets import page_files
from .drawing import Drawing, Page
from .protocol import Message
from .server import PageServer
from .tabs.aus import AuTab
from .tabs.history import HistoryTab
from .tabs.keys import KeysTab, Player
from .tabs.molder import MolderTab
from .tabs.poses import PosesTab
from .tabs.render import RenderTab
from .tabs.view import ViewTab, home_camera
from .tabs.zippers import ZippersTab

__all__ = ["EditorApp"]

log = logging.getLogger("facerender.editor")


def _rgb(color) -> str:
    return "#" + "".join(f"{int(round(255 * min(max(c, 0.0), 1.0))):02x}" for c in color)


class EditorApp:
    """The editor on ``host:port``.

    Parameters
    ----------
    state : EditorState
    workdirs : Workdirs
        The only folders files are read from and written to.
    host, port : str, int
        ``port=0`` picks a free port.
    serve : bool
        False builds everything but the server (tests that drive :meth:`handle`).
    """

    def __init__(self, state, workdirs, host: str = "127.0.0.1", port: int = 8080, serve: bool = True):
        self.state, self.workdirs = state, workdirs
        self.lock = threading.RLock()
        self.sent: list = []  # what was sent, when there is no server (tests)
        self.errors: list[str] = []  # bugs reported (tests read them)
        self.server = None
        page = Page(self._send)
        self.page = page
        self.drawing = Drawing(state, page)
        self.view_version = 0  # counts the state views sent; the page echoes the last it showed
        self.view_tab = ViewTab(home_camera(state.face.rest_bounds()), page)
        self.player = Player(self.lock)
        self.zippers_tab = ZippersTab(state, self.drawing, self.view_tab, page)
        self.poses_tab = PosesTab(state, self.drawing, workdirs, page)
        self.keys_tab = KeysTab(state, self.drawing, workdirs, self.player, page, on_error=self.bug,
                            send_view=self.send_view)
        self.molder_tab = MolderTab(state, self.drawing, workdirs, page)
        self.render_tab = RenderTab(state, self.view_tab, workdirs, page, self.lock, on_error=self.bug)
        self.history_tab = HistoryTab(state, self.drawing, page)
        self.aus_tab = AuTab(state, self.drawing, workdirs, page)
        self.tabs = (self.zippers_tab, self.poses_tab, self.keys_tab, self.molder_tab, self.view_tab,
                     self.render_tab, self.history_tab, self.aus_tab)
        self.routes = {}
        for tab in self.tabs:
            for name, fn in tab.routes().items():
                if name in self.routes:
                    raise RuntimeError(f"two tabs answer {name!r}")
                self.routes[name] = fn
        #: Messages answered by the control points alone (a drag's moves): the rest of the
        #: state is sent when the drag ends, so a move costs the page one draw.
        self.quiet = {"drag", "mdrag", "au_ddrag"}
        if serve:
            self.server = PageServer(self.on_message, self.on_connect, self.on_disconnect, page_files(), host, port)

    # -- the address -----------------------------------------------------------------
    @property
    def url(self) -> str:
        return self.server.url

    @property
    def port(self) -> int:
        return self.server.port

    def stop(self) -> None:
        self.player.stop()
        if self.render_tab.rendering:
            self.render_tab.cancel_flag.set()
        if self.server is not None:
            self.server.stop()

    # -- messages ------------------------------------------------------------------------
    def _send(self, data, client=None, slot=None) -> None:
        if self.server is None:
            self.sent.append((slot, data))
        else:
            self.server.send(data, client=client, slot=slot)

    def on_message(self, client, text) -> None:
        try:
            msg = Message.parse(text)
        except InputError as exc:
            self.page.notify(str(exc), "error", client=client)
            return
        self.handle(msg, client)

    def handle(self, msg, client=None):
        """Answer one message (a :class:`Message` or a dict); returns the tab's result."""
        if isinstance(msg, dict):
            msg = Message(msg)
        field = msg.data.get("field")
        try:
            fn = self.routes.get(msg.type)
            if fn is None:
                raise InputError(f"unknown message {msg.type!r}")
            with self.lock:
                result = fn(msg, client)
                if msg.type not in self.quiet:
                    self.send_view()
            return result
        except InputError as exc:
            self.page.notify(str(exc), "error", field=field if isinstance(field, str) else None, client=client)
            with self.lock:
                self.send_view()  # the boxes show what the state really is
        except Exception as exc:
            self.bug(exc)
        return None

    def bug(self, exc: BaseException) -> None:
        """An exception that is not bad input: a bug. Logged with its traceback; the page
        says so; the editor goes on."""
        if isinstance(exc, InputError):
            self.page.notify(str(exc), "error")
            return
        log.error("editor bug: %s", exc, exc_info=exc)
        self.errors.append(f"{type(exc).__name__}: {exc}")
        self.page.notify(f"internal error ({type(exc).__name__}: {exc}); it is logged, please report it", "error")

    def view(self) -> dict:
        out = {"t": "state"}
        for tab in self.tabs:
            out.update(tab.view())
        return out

    def send_view(self, client=None) -> None:
        with self.lock:
            self.view_version += 1
            self.page.json({**self.view(), "version": self.view_version}, client=client, slot="state")

    # -- pages -----------------------------------------------------------------------
    def hello(self) -> dict:
        """What the page is built from: the AUs (names, labels, colours, descriptions) and
        the limits it shows."""
        from .keyframes import MAX_FRAMES
        from .tabs.render import MAX_SIDE, MAX_SPP

        rig = self.state.rig
        aus = []
        for au in rig.action_units:
            aus.append({"name": au.name, "color": _rgb(au.color), "zipmax": au.zipmax, "symmetry": au.symmetry.name,
                        "labels": [z.label for z in au.zippers], "about": describe(au.number)})
        reach = {rig.zipper(k).label: float(np.linalg.norm(np.subtract(*self.state.zippers.strip(k)[::-1])))
                 for k in rig.zipper_keys()}
        cam = self.view_tab.home
        return {"t": "hello", "aus": aus, "reach": reach, "home": {"pos": cam.position().tolist(), "target": list(cam.target),
                                                   "up": [0.0, 0.0, 1.0], "fov": cam.fov},
                "limits": {"frames": MAX_FRAMES, "side": MAX_SIDE, "spp": MAX_SPP}}

    def on_connect(self, client) -> None:
        with self.lock:
            self.page.json(self.hello(), client=client)
            self.drawing.hello(client)
            self.send_view(client)

    def on_disconnect(self, client) -> None:
        with self.lock:
            self.zippers_tab.grab = None

    def describe_json(self) -> str:
        return json.dumps(self.hello())
