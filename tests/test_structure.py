"""The package's shape: the model never imports the renderer or the editor; every
docstring example runs."""

import doctest
import importlib
import json
import pkgutil
import subprocess
import sys

import pytest

import facerender

#: The model (files -> model -> shape per frame): SPEC.md's data flow, STYLE.md.
MODEL = ("facerender.files", "facerender.skin", "facerender.muscles", "facerender.motion", "facerender.face")
#: What the model must never import.
FORBIDDEN = ("mitsuba", "drjit", "viser", "websockets", "facerender.render", "facerender.editor", "facerender.jobs",
             "facerender.lookdev", "facerender.cli")


def _modules(prefix="facerender"):
    package = importlib.import_module(prefix)
    yield prefix
    for info in pkgutil.walk_packages(package.__path__, prefix + "."):
        if not info.name.endswith(".__main__"):  # importing it runs the command
            yield info.name


def test_the_model_imports_no_renderer_and_no_editor():
    """In a fresh interpreter: import every model module and shape a face; then look at
    what was imported."""
    code = f"""
import importlib, json, pkgutil, sys
for top in {MODEL!r}:
    m = importlib.import_module(top)
    for info in pkgutil.walk_packages(getattr(m, "__path__", []), top + "."):
        importlib.import_module(info.name)
from facerender.face import Face
from facerender.files.rig import load_rig
from facerender.files.scr import read_script
from facerender.motion import Timeline
from facerender.paths import data_dir
face = Face(load_rig(), density=500)
face.shape("1+2+4+12")
Timeline(read_script(data_dir() / "scripts" / "demo.scr", face.rig), face.rig).pose(40)
print(json.dumps(sorted(sys.modules)))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = json.loads(out.strip().splitlines()[-1])
    bad = [m for m in loaded if any(m == f or m.startswith(f + ".") for f in FORBIDDEN)]
    assert bad == [], f"the model imported {bad}"


def test_importing_changes_no_global_state():
    """Importing every module of the package sets no environment variable and no
    Mitsuba variant (setup is a call at the entry point)."""
    code = """
import importlib, json, os, pkgutil, sys
before = dict(os.environ)
import facerender
for info in pkgutil.walk_packages(facerender.__path__, "facerender."):
    if not info.name.endswith(".__main__"):
        importlib.import_module(info.name)
changed = sorted(k for k in set(before) | set(os.environ) if before.get(k) != os.environ.get(k))
variant = sys.modules["mitsuba"].variant() if "mitsuba" in sys.modules else None
print(json.dumps({"changed": changed, "mitsuba": "mitsuba" in sys.modules, "variant": variant}))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    state = json.loads(out.strip().splitlines()[-1])
    assert state["changed"] == [] and state["variant"] is None, state


@pytest.mark.parametrize("name", sorted(_modules()))
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name, globs=dict(vars(module))):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} docstring examples in {name} fail"


def test_a_frames_shape_does_not_depend_on_the_frames_before():
    """``Face.shape`` is a pure function of the pose: every part's geometry of a pose is
    bit-identical whether it is shaped first, last, or after other poses (a render farm
    shapes frames in any order; a resumed render only some of them)."""
    import numpy as np

    from facerender.face import Face
    from facerender.files.rig import load_rig

    poses = ["L12E", "L1C", "43E", "26E", "1+2+4", "anger", "neutral", "R12E", "63E"]

    def shapes(order):
        face = Face(load_rig(), density=3000)
        return {p: face.shape(p) for p in order}

    a, b = shapes(poses), shapes(poses[::-1])
    differ = [(p, name, attr) for p in poses for name in a[p].parts
              for attr in ("positions", "normals", "faces", "uv", "center", "forward", "points", "radii")
              if hasattr(a[p].parts[name], attr)
              and not np.array_equal(getattr(a[p].parts[name], attr), getattr(b[p].parts[name], attr))]
    assert differ == []
