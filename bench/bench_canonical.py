"""The neutral face against MediaPipe's canonical face (issue: the proportions).

Renders the neutral face from the front (the ``facs`` look, 512 x 512), runs MediaPipe
FaceMesh on it (``bench/facemesh.py`` in its own environment, ``.venv-mediapipe``, made
here on first use: ``mediapipe==0.10.14`` needs numpy < 2), and fits its 468 landmarks
to the canonical model's vertices (``bench/data/canonical_face_model.obj``; landmark i
is vertex i) with a similarity transform (Umeyama). Prints the RMS in inter-ocular
distances, over all landmarks and per region (``bench/data/facemesh_regions.json``).

Each face is rendered with :data:`SEEDS` sampler seeds and the mean and the spread are
printed: FaceMesh's landmarks move with the render's noise (at 16 spp the outline's RMS
ranged 0.068-0.074 over four seeds of one face), so one seed cannot tell a change of 0.002.

    python -m bench canonical          # or: make bench
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
ROOT = HERE.parent
VENV = ROOT / ".venv-mediapipe"
CANONICAL = ROOT / "data" / "reference" / "canonical_face_model.obj"
REGIONS = HERE / "data" / "facemesh_regions.json"
RES = 512
#: The sampler seeds each face is rendered with (the means and spreads printed).
SEEDS = (0, 1, 2, 3)


def ensure_venv() -> Path:
    """The side environment's python, created with MediaPipe on first use."""
    py = VENV / "bin" / "python"
    if not (VENV / ".installed").exists():
        print("creating .venv-mediapipe (mediapipe==0.10.14, numpy<2) ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "--quiet", "mediapipe==0.10.14", "numpy<2"], check=True)
        (VENV / ".installed").touch()
    return py


def run_facemesh(images) -> dict:
    """{image path: (468, 3) normalised landmarks or None} by FaceMesh."""
    py = ensure_venv()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "lm.json"
        subprocess.run([str(py), str(HERE / "facemesh.py"), str(out), *map(str, images)], check=True,
                       stderr=subprocess.DEVNULL)
        found = json.loads(out.read_text())
    return {k: (None if v is None else np.asarray(v)) for k, v in found.items()}


def render_front(face, path, res: int = RES, spp: int = 16, seed: int = 0):
    """Render ``face`` at rest from the front (facs look) to ``path``."""
    from facerender.render.settings import RenderSettings
    from facerender.render.still import shoot, write_still

    still = shoot(face, "neutral", RenderSettings(width=res, height=res, spp=spp, seed=seed, scene="facs"))
    write_still(path, still)


def measure(face=None, keep: Path | None = None, seed: int = 0):
    """The FaceMesh fit (:class:`~facerender.lookdev.canonical.CanonicalFit`) of ``face``'s
    frontal render with sampler ``seed`` (default: the bundled rig's face); the image is
    kept in ``keep``."""
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.lookdev.canonical import facemesh_to_model, fit_canonical, read_obj_vertices, read_regions
    from facerender.render import setup

    setup(quiet=True)
    face = face or Face(load_rig())
    canonical, regions = read_obj_vertices(CANONICAL), read_regions(REGIONS)
    with tempfile.TemporaryDirectory() as tmp:
        img = Path(keep or tmp) / "neutral_front.png"
        img.parent.mkdir(parents=True, exist_ok=True)
        render_front(face, img, seed=seed)
        lm = run_facemesh([img])[str(img)]
    if lm is None:
        raise SystemExit("FaceMesh found no face in the frontal render")
    return fit_canonical(facemesh_to_model(lm, RES, RES), canonical, regions)


def main():
    from facerender.face import Face, default_parts
    from facerender.files.rig import load_rig

    rig = load_rig()
    # the mask alone (as before the head was a default part) beside the default face
    alone = [p for p in default_parts(rig) if p.name not in ("head", "ear_l", "ear_r")]
    faces = {"mask alone": Face(rig, parts=alone), "default (head)": Face(rig)}
    print("neutral face vs MediaPipe's canonical face (FaceMesh, similarity fit), inter-ocular distances")
    print("target: all <= 0.05, every region <= 0.07")
    out = ROOT / "bench" / "results" / "canonical"
    table = {}  # {face: (len(SEEDS), 1 + regions) RMS}
    for name, face in faces.items():
        keep = out / name.split()[0]
        rows = []
        for seed in SEEDS:
            fit = measure(face, keep=keep, seed=seed)
            if seed == SEEDS[0]:
                np.save(keep / "residuals.npy", fit.residuals)  # (468, 3) fitted - canonical, IODs
            rows.append([fit.rms, *fit.regions.values()])
            regions = list(fit.regions)
        table[name] = np.array(rows)
    print(f"mean +- standard deviation over seeds {', '.join(map(str, SEEDS))} (16 spp); worst seed in brackets")
    print(f"{'region':10s} " + " ".join(f"{n:>24s}" for n in table))
    for i, region in enumerate(["all", *regions]):
        print(f"{region:10s} " + " ".join(f"{r[:, i].mean():10.4f} +- {r[:, i].std():.4f} [{r[:, i].max():.4f}]"
                                            for r in table.values()))

if __name__ == "__main__":
    main()
