"""A clean frame sooner than Blender Cycles? Time to a relative RMSE of 0.02, each engine
against its own high-spp reference, on one scene description.

The scene is ours: the neutral face of the default rig in ``scenes/thesis.toml`` (round one's studio, the Phong skin) at 256x256
(``BENCH_CYCLES_RES``), max depth 6, box filter. :func:`describe` turns the very dict that
Mitsuba loads (``build_scene_dict``) into a description that ``bench/cycles_scene.py``
builds in Blender (``bpy`` 4.5, run in its own interpreter, ``.venv-cycles``: it pins
numpy < 2, which our colour-science does not take), so camera, lights, backdrop, backings,
eyes and the face mesh are the same objects; the materials are matched as far as the two
renderers allow (see that module).

For each engine and spp: the relative RMSE against the engine's own reference,

    rel = sqrt(max(0, mean((x - ref)^2) - var_ref)) / mean(ref),

where the reference is the mean of two independent halves A and B (other seeds) and
``var_ref = mean((A - B)^2) / 4`` is its own remaining noise, taken off so a modest
reference spp gives a stable answer. The time of a frame is ours: mesh update (with
Mitsuba's BVH rebuild) + render (+ the albedo/normal pass and OIDN when denoised); Cycles':
its ``render()`` call (its sync and BVH build included). The spp at rel = 0.02 is
interpolated log-log between the measured counts, its time from a straight-line fit of
time against spp. References are cached in ``bench/results/`` (keyed by the scene and
the settings): delete them to remake them.

Environment: ``BENCH_CYCLES_RES`` (256), ``BENCH_CYCLES_REF`` (ours' reference spp per
half, 576), ``BENCH_CYCLES_CREF`` (Cycles', 256), ``BENCH_CYCLES_DENOISE=0`` skips the
denoised rows, ``BENCH_CYCLES_PYTHON`` (``.venv-cycles/bin/python``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
TARGET = 0.02
OURS_SPP = (4, 9, 16, 36, 64, 144, 256)
CYCLES_SPP = (4, 8, 16, 32, 64, 128)
DENOISED_SPP = (4, 16, 64)


# -- the shared description -------------------------------------------------------------
def describe(d: dict, face_arrays: dict, skin: dict, folder: Path, iris=None) -> Path:
    """Write ``scene.json`` + ``face.npz`` for Blender from a ``build_scene_dict`` dict.

    Parameters
    ----------
    d : dict
        The Mitsuba scene dict (sensor, ``light_*``/``backdrop``/``backing_*``
        rectangles, ``eye_*`` spheres, ``ambient``).
    face_arrays : dict
        ``positions (N, 3)``, ``normals (N, 3)`` float32, ``faces (F, 3)`` int32.
    skin : dict
        ``kd``, ``ks``, ``exponent`` of the face's Phong.
    iris : 3 floats, optional
        The scene's iris colour (default the materials' ``IRIS``).
    """
    from facerender.render.materials import IRIS, eye_texture, iris_degrees
    from facerender.render.phong import phong_to_beckmann

    folder.mkdir(parents=True, exist_ok=True)
    sensor = d["sensor"]
    to_world = np.array(sensor["to_world"].matrix)
    origin = to_world[:3, 3]
    fwd = to_world[:3, 2]
    desc = {
        "width": sensor["film"]["width"], "height": sensor["film"]["height"],
        "max_depth": d["integrator"]["max_depth"], "threads": os.cpu_count() or 2,
        "camera": {"origin": origin.tolist(), "target": (origin + fwd).tolist(), "up": to_world[:3, 1].tolist(),
                   "fov": float(sensor["fov"])},
        "quads": [], "spheres": [],
    }
    if "ambient" in d:
        desc["ambient"] = list(d["ambient"]["radiance"]["value"])
    corners = np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [1, 1, 0, 1], [-1, 1, 0, 1]], float)
    for name, obj in d.items():
        if not isinstance(obj, dict):
            continue
        if obj.get("type") == "rectangle":
            m = np.array(obj["to_world"].matrix)
            q = {"name": name, "corners": (corners @ m.T)[:, :3].tolist()}
            if "emitter" in obj:
                q["emission"] = list(obj["emitter"]["radiance"]["value"])
            else:
                bsdf = obj["bsdf"].get("bsdf", obj["bsdf"])  # twosided or not
                q["albedo"] = list(bsdf["reflectance"]["value"])
            desc["quads"].append(q)
        elif obj.get("type") == "sphere":
            m = np.array(obj["to_world"].matrix)
            radius = float(np.linalg.norm(m[:3, 0]))
            desc["spheres"].append({"name": name, "matrix": m.tolist(), "ior": float(obj["bsdf"].get("int_ior", 1.5)),
                                    "texture": eye_texture(iris or IRIS, iris_deg=iris_degrees(radius))[:, 0].tolist()})
    np.savez(folder / "face.npz", **{k: np.asarray(v) for k, v in face_arrays.items()})
    alpha = phong_to_beckmann(skin["exponent"])
    rgb = lambda v: [float(v)] * 3 if np.isscalar(v) else [float(x) for x in v]  # noqa: E731
    desc["face"] = {"npz": "face.npz", "kd": rgb(skin["kd"]), "ks": rgb(skin["ks"]), "roughness": alpha ** 0.5}
    path = folder / "scene.json"
    path.write_text(json.dumps(desc))
    return path


def _key(*parts) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else json.dumps(p, sort_keys=True, default=str).encode())
    return h.hexdigest()[:12]


# -- error and the time to a target -----------------------------------------------------
def rel_rmse(img: np.ndarray, ref_a: np.ndarray, ref_b: np.ndarray) -> float:
    """RMSE / mean against the mean of two reference halves, less the reference's noise."""
    ref = 0.5 * (ref_a + ref_b)
    mse = float(np.mean((img - ref) ** 2))
    var_ref = float(np.mean((ref_a - ref_b) ** 2)) / 4.0
    return float(np.sqrt(max(0.0, mse - var_ref)) / ref.mean())


def spp_at(spps, errs, target=TARGET):
    """The spp at which ``errs`` crosses ``target``, log-log between neighbours (or past the ends)."""
    s, e = np.log(np.asarray(spps, float)), np.log(np.asarray(errs, float))
    i = next((k for k in range(len(e) - 1) if e[k] >= np.log(target) >= e[k + 1]), None)
    extrapolated = i is None
    if i is None:
        i = 0 if e[0] < np.log(target) else len(e) - 2
    slope = (e[i + 1] - e[i]) / (s[i + 1] - s[i])
    return float(np.exp(s[i] + (np.log(target) - e[i]) / slope)), extrapolated


def time_at(spps, times, spp):
    """Seconds at ``spp`` from a least-squares line through (spp, time): (t, per sample, fixed)."""
    b, a = np.polyfit(np.asarray(spps, float), np.asarray(times, float), 1)
    return float(a + b * spp), float(b), float(a)


# -- ours -------------------------------------------------------------------------------
class Ours:
    """Our renderer at ``res``: the default rig's neutral face, as ``facerender`` renders it."""

    def __init__(self, res):
        from facerender.face import Face
        from facerender.files.rig import load_rig
        from facerender.render import setup

        self.variant = setup(quiet=True)
        self.face = Face(load_rig())
        self.res = res
        self._cache = {}

    def renderer(self, spp, aovs=()):
        from facerender.render.renderer import FaceRenderer
        from facerender.render.settings import RenderSettings

        key = (spp, aovs)
        if key not in self._cache:
            self._cache.clear()
            s = RenderSettings(width=self.res, height=self.res, spp=spp, scene="thesis", rfilter="box", max_depth=6,
                               aovs=aovs, aov_spp=min(spp, 16))
            self._cache[key] = FaceRenderer(self.face, s)
        return self._cache[key]

    def frame(self, spp, seed, denoise=False):
        """(rgb (H, W, 3), wall s, cpu s) of one frame: shape, update, render (+ AOVs + OIDN)."""
        r = self.renderer(spp, ("albedo", "normal") if denoise else ())
        r.settings = dataclasses.replace(r.settings, seed=seed)
        w, c = time.perf_counter(), time.process_time()
        r.update(r.face.shape(None))
        rgb = r.render_beauty()[..., :3]
        if denoise:
            import pyoidn

            aov = r.render_aovs()
            rgb = pyoidn.denoise(np.ascontiguousarray(rgb), np.ascontiguousarray(aov["albedo"]),
                                 np.ascontiguousarray(aov["normal"]), hdr=True)
        return rgb.astype(np.float64), time.perf_counter() - w, time.process_time() - c

    def description(self, folder):
        """The Blender description of the very dict this renderer loads."""
        from facerender.render.materials import SKIN

        r = self.renderer(4)
        shape = r.face.shape(None)
        d, _ = r.scene_dict(shape)
        skin = {**SKIN, **{k: v for k, v in r.spec.data.get("skin", {}).items() if k in SKIN}}
        iris = r.spec.data.get("eyes", {}).get("iris")
        s = shape["skin"]
        return describe(d, {"positions": s.positions, "normals": s.normals, "faces": s.faces}, skin, folder, iris)


def _ours_reference(ours, key, spp):
    path = RESULTS / f"ours_ref_{key}_{spp}.npz"
    if not path.is_file():
        print(f"  ours: reference, 2 x {spp} spp (cached in {path.relative_to(ROOT)})", flush=True)
        a, b = ours.frame(spp, 1_000_001)[0], ours.frame(spp, 1_000_002)[0]
        RESULTS.mkdir(parents=True, exist_ok=True)
        np.savez(path, a=a, b=b)
    z = np.load(path)
    return z["a"], z["b"]


# -- Cycles -----------------------------------------------------------------------------
def _cycles_python() -> Path:
    return Path(os.environ.get("BENCH_CYCLES_PYTHON", ROOT / ".venv-cycles" / "bin" / "python"))


def _read_rgb(path) -> np.ndarray:
    import OpenEXR  # Blender writes RGB, no alpha: not a frame of ours (read_exr)

    with OpenEXR.File(str(path), separate_channels=True) as f:
        ch = f.channels()
        return np.stack([np.asarray(ch[c].pixels, np.float64) for c in "RGB"], axis=-1)


def _cycles(scene_json: Path, jobs: list) -> list:
    jobs_json = scene_json.parent / "jobs.json"
    timings = scene_json.parent / "timings.json"
    jobs_json.write_text(json.dumps(jobs))
    cmd = [str(_cycles_python()), str(ROOT / "bench" / "cycles_scene.py"), str(scene_json), str(jobs_json),
           str(timings)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"Cycles failed ({proc.returncode}):\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return json.loads(timings.read_text())


def _cycles_reference(scene_json, key, spp):
    path = RESULTS / f"cycles_ref_{key}_{spp}.npz"
    if not path.is_file():
        print(f"  cycles: reference, 2 x {spp} spp (cached in {path.relative_to(ROOT)})", flush=True)
        outs = [scene_json.parent / f"ref_{i}.exr" for i in (0, 1)]
        _cycles(scene_json, [{"spp": spp, "seed": 1_000_001 + i, "out": str(o)} for i, o in enumerate(outs)])
        RESULTS.mkdir(parents=True, exist_ok=True)
        np.savez(path, a=_read_rgb(outs[0]), b=_read_rgb(outs[1]))
    z = np.load(path)
    return z["a"], z["b"]


# -- the table --------------------------------------------------------------------------
def _summary(name, rows):
    spps = [r["spp"] for r in rows]
    spp, extra = spp_at(spps, [r["rel"] for r in rows])
    t, per, fixed = time_at(spps, [r["wall"] for r in rows], spp)
    tc = time_at(spps, [r["cpu"] for r in rows], spp)[0]
    return {"engine": name, "spp_at_target": spp, "extrapolated": extra, "wall_at_target": t, "cpu_at_target": tc,
            "wall_per_sample": per, "wall_fixed": fixed}


def _print_rows(name, rows):
    for r in rows:
        print(f"  {name:18s} {r['spp']:4d} spp: rel RMSE {r['rel']:.4f}, {r['wall']:.3f} s wall, {r['cpu']:.3f} s CPU",
              flush=True)


def main():
    res = int(os.environ.get("BENCH_CYCLES_RES", "256"))
    ref_spp = int(os.environ.get("BENCH_CYCLES_REF", "576"))
    cref_spp = int(os.environ.get("BENCH_CYCLES_CREF", "256"))
    denoise = os.environ.get("BENCH_CYCLES_DENOISE", "1") != "0"
    if denoise and importlib.util.find_spec("pyoidn") is None:
        print("  no pyoidn (pip install -e '.[bench]'): the denoised rows are left out")
        denoise = False
    if not _cycles_python().exists():
        print(f"  skipped: no Blender Python at {_cycles_python()} (make bench installs bpy 4.5 there)")
        return
    load0 = os.getloadavg()[0]
    ours = Ours(res)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        scene_json = ours.description(tmp)
        key = _key(scene_json.read_bytes(), (tmp / "face.npz").read_bytes(), res)
        skin = ours.renderer(4).face.skin
        print(f"cycles vs ours: thesis (round one's studio), neutral face, {res}x{res}, {skin.n_vertices} vertices, "
              f"{len(skin.faces)} triangles (both engines), max depth 6, box filter, {os.cpu_count()} CPUs; "
              f"target rel RMSE {TARGET}", flush=True)
        results = {}
        ref = _ours_reference(ours, _key(key, ours.variant, "ours"), ref_spp)
        rows = []
        for spp in OURS_SPP:
            ours.frame(spp, 7)  # load + compile for this count, not timed
            img, w, c = ours.frame(spp, 11)
            rows.append({"spp": spp, "rel": rel_rmse(img, *ref), "wall": w, "cpu": c})
        _print_rows("ours", rows)
        results["ours"] = rows
        if denoise:
            rows = []
            for spp in DENOISED_SPP:
                ours.frame(spp, 7, denoise=True)
                img, w, c = ours.frame(spp, 11, denoise=True)
                rows.append({"spp": spp, "rel": rel_rmse(img, *ref), "wall": w, "cpu": c})
            _print_rows("ours + OIDN", rows)
            results["ours_denoised"] = rows

        cref = _cycles_reference(scene_json, _key(key, "cycles"), cref_spp)
        jobs = [{"spp": s, "seed": 11, "out": str(tmp / f"c{s}.exr")} for s in CYCLES_SPP]
        if denoise:
            jobs += [{"spp": s, "seed": 11, "denoise": True, "out": str(tmp / f"d{s}.exr")} for s in DENOISED_SPP]
        timed = _cycles(scene_json, jobs)
        for name, sel in (("cycles", False), ("cycles_denoised", True)):
            rows = [{"spp": j["spp"], "rel": rel_rmse(_read_rgb(j["out"]), *cref), "wall": j["wall"], "cpu": j["cpu"]}
                    for j in timed if bool(j.get("denoise")) == sel]
            if rows:
                _print_rows(name.replace("_denoised", " + OIDN"), rows)
                results[name] = rows
        means = {"ours": float((0.5 * (ref[0] + ref[1])).mean()), "cycles": float((0.5 * (cref[0] + cref[1])).mean())}

    print(f"  mean of the references: ours {means['ours']:.4f}, Cycles {means['cycles']:.4f} "
          f"(ratio {means['cycles'] / means['ours']:.3f}: the same scene, two renderers' materials)")
    summary = {}
    for name in results:
        s = summary[name] = _summary(name, results[name])
        print(f"  {name:18s} rel RMSE {TARGET} at {s['spp_at_target']:.0f} spp{' (extrapolated)' * s['extrapolated']}: "
              f"{s['wall_at_target']:.2f} s wall, {s['cpu_at_target']:.2f} s CPU "
              f"({1e3 * s['wall_per_sample']:.1f} ms a sample + {1e3 * s['wall_fixed']:.0f} ms a frame)")
    for a, b in (("ours", "cycles"), ("ours_denoised", "cycles_denoised")):
        if a in summary and b in summary:
            print(f"  {b} / {a} time to rel RMSE {TARGET}: x{summary[b]['wall_at_target'] / summary[a]['wall_at_target']:.2f}"
                  f" wall, x{summary[b]['cpu_at_target'] / summary[a]['cpu_at_target']:.2f} CPU (> 1: ours sooner)")
    print(f"  load average at start {load0:.1f}, at end {os.getloadavg()[0]:.1f}")
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "bench_cycles.json").write_text(json.dumps({"res": res, "rows": results, "summary": summary,
                                                           "means": means}, indent=1))


if __name__ == "__main__":
    sys.exit(main())
