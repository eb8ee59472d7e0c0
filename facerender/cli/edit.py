"""``facerender edit``: the expression editor, timeline and spline-molder in the browser."""

from __future__ import annotations

import sys
import threading
import webbrowser
from pathlib import Path

from ..errors import InputError

HELP = "edit expressions with zippers, keyframe them on a timeline and mold the mask, in the browser"


def add_arguments(p):
    from ..skin.tessellate import DEFAULT_DENSITY

    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="name file (.file) of the mask and AUs; default the bundled rig")
    p.add_argument("--port", type=int, default=8080, help="port to serve on (default 8080; 0 picks a free one)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1: this machine only)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")
    p.add_argument("--workdir", type=Path, action="append", metavar="DIR",
                   help="a folder the editor may read and write (repeatable; default the current folder)")
    p.add_argument("--density", type=int, default=DEFAULT_DENSITY,
                   help=f"skin mesh vertices (default {DEFAULT_DENSITY}, the renderer's)")


def build(rig_path=None, workdirs=None, host="127.0.0.1", port=8080, density=None, serve=True):
    """Load the rig as a face and start the server; returns the EditorApp."""
    from ..editor.app import EditorApp
    from ..editor.state import EditorState
    from ..editor.workdirs import Workdirs
    from ..skin.tessellate import DEFAULT_DENSITY, check_density
    from .options import load_face

    dirs = Workdirs(workdirs or [Path.cwd()])
    state = EditorState(load_face(rig_path, check_density(DEFAULT_DENSITY if density is None else density, "--density")))
    try:
        return EditorApp(state, dirs, host=host, port=port, serve=serve)
    except OSError as exc:
        raise InputError(f"--port {port}: cannot serve on {host}:{port} ({exc.strerror or exc})") from None


def run(args) -> int:
    import logging
    import signal

    if not 0 <= args.port <= 65535:
        raise InputError(f"--port: expected 0-65535, got {args.port}")
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    app = build(args.rig, args.workdir, args.host, args.port, args.density)
    print(f"facerender edit: serving {app.url} (files in {app.workdirs}); Ctrl-C to stop", file=sys.stderr)
    if not args.no_browser:
        webbrowser.open(app.url)
    # Ctrl-C always stops it, also when started from a shell that ignores SIGINT for
    # background jobs (the child inherits the ignore).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Event().wait()  # Ctrl-C raises KeyboardInterrupt here, whatever the server does
    finally:
        app.stop()
