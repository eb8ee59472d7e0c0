"""``facerender edit``: the expression editor and spline-molder in the browser."""

from __future__ import annotations

import sys
import time
import webbrowser
from pathlib import Path

from ..errors import InputError

HELP = "edit expressions with zippers, keyframe scripts and mold the mask in the browser"

#: Vertices of the editor's skin mesh: coarser than a render's, so a drag redraws at once.
EDIT_DENSITY = 20_000


def add_arguments(p):
    p.add_argument("--rig", type=Path, metavar="NAMEFILE", help="name file (.file) of the mask and AUs; default the bundled rig")
    p.add_argument("--port", type=int, default=8080, help="port to serve on (default 8080; 0 picks a free one)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1: this machine only)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")
    p.add_argument("--workdir", type=Path, action="append", metavar="DIR",
                   help="a folder the editor may read and write (repeatable; default the current folder)")
    p.add_argument("--density", type=int, default=EDIT_DENSITY, help=f"skin mesh vertices (default {EDIT_DENSITY})")


def build(rig_path=None, workdirs=None, host="127.0.0.1", port=8080, density=EDIT_DENSITY, verbose=False):
    """Load the rig as a face and start the server; returns the EditorApp."""
    from ..editor.app import EditorApp
    from ..editor.state import EditorState
    from ..editor.workdirs import Workdirs
    from ..skin.tessellate import check_density
    from .options import load_face

    dirs = Workdirs(workdirs or [Path.cwd()])
    state = EditorState(load_face(rig_path, check_density(density, "--density")))
    try:
        return EditorApp(state, dirs, host=host, port=port, verbose=verbose)
    except OSError as exc:
        raise InputError(f"--port {port}: cannot serve on {host}:{port} ({exc.strerror or exc})") from None


def run(args) -> int:
    if not 0 <= args.port <= 65535:
        raise InputError(f"--port: expected 0-65535, got {args.port}")
    app = build(args.rig, args.workdir, args.host, args.port, args.density)
    print(f"facerender edit: serving {app.url} (files in {app.workdirs}); Ctrl-C to stop", file=sys.stderr)
    if not args.no_browser:
        webbrowser.open(app.url)
    try:
        while True:
            time.sleep(3600)
    finally:
        app.stop()
