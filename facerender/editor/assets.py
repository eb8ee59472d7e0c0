"""The page's files: ours (``static/``) and three.js from npm (``node_modules/three``).

three.js is installed by ``make node`` (``npm install``, the versions in package.json);
the editor finds it in the checkout's ``node_modules`` (or ``$FACERENDER_NODE_MODULES``).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import InputError
from .server import STATIC

__all__ = ["page_files", "three_dir"]


def three_dir() -> Path:
    """The folder holding ``three.module.min.js``; InputError saying how to install it."""
    roots = [Path(os.environ["FACERENDER_NODE_MODULES"])] if os.environ.get("FACERENDER_NODE_MODULES") else []
    roots.append(Path(__file__).resolve().parents[2] / "node_modules")
    for root in roots:
        build = root / "three" / "build"
        if (build / "three.module.min.js").is_file():
            return root / "three"
    raise InputError("the editor's page needs three.js: run `make node` (npm install) in the facerender "
                     "checkout, or point FACERENDER_NODE_MODULES at a node_modules with three")


def page_files() -> dict:
    """{url path: file} of everything the server may send."""
    three = three_dir()
    files = {"/": STATIC / "index.html"}
    for f in STATIC.iterdir():
        if f.suffix in (".js", ".css"):
            files[f"/static/{f.name}"] = f
    files["/three/three.module.min.js"] = three / "build" / "three.module.min.js"
    files["/three/three.core.min.js"] = three / "build" / "three.core.min.js"
    files["/three/OrbitControls.js"] = three / "examples" / "jsm" / "controls" / "OrbitControls.js"
    return files
