"""The film preset: what a 2K frame costs, ours against Mitsuba's share; Blender Cycles on the
same mesh and lights; what denoising buys against a 4096-spp reference.

1. **A film-preset frame** (``--preset film``: 2048x1080, 64 spp split over 8 sub-frames of a
   180-degree shutter, f/2.8, OIDN, every matte and AOV at 16 spp) of ``demo.scr`` frame 15
   (the brows rising: the face moves, so all 8 sub-frames render), in the studio look, the
   worker's stages and the sink's write, split into Mitsuba's share (the beauty, aov and
   Cryptomatte renders) and ours (shaping, the mesh and wrinkle upload with Mitsuba's BVH
   rebuild, the Cryptomatte counting, OIDN, the EXR with its 30 channels and the preview).
2. **Cycles at the same resolution, samples and bounces** on the same mesh and light rig:
   round one's look (``scenes/thesis.toml``: the Phong skin, which the Cycles description of
   ``bench/bench_cycles.py`` maps; the film skin's textures and the HDR studio it does not),
   one 2048x1080 frame at 64 spp, max depth 6, each engine's wall and CPU time.
   Time to equal quality: each engine's FLIP (``facerender.lookdev.metrics.flip_map``)
   against one shared reference (ours at ``BENCH_FILM_TREF`` spp, 320x168) at its spp
   ladder; the spp and seconds at which each reaches FLIP ``TARGET``. The engines' materials
   differ slightly (bench_cycles' means), so Cycles has a floor there; its FLIP against its
   own reference is printed too.
3. **Denoising**: FLIP against a 4096-spp reference (the studio look, 160x160; cached in
   ``bench/results/``) of 16 and 64 spp denoised against 128, 512 and 1024 spp raw, with each
   frame's time.

Environment: ``BENCH_FILM_PARTS`` (``frame,cycles,denoise``), ``BENCH_FILM_TREF`` (1024),
``BENCH_FILM_DREF`` (4096). The Cycles part needs ``.venv-cycles`` (``make bench``).
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
TARGET = 0.02
LADDER = (4, 16, 64, 256)


def _face():
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup

    variant = setup(quiet=True)
    return Face(load_rig()), variant


def film_frame(face, out: Path) -> dict:
    """Part 1: one film-preset frame through the worker and the sink."""
    from facerender.files.scr import read_script
    from facerender.jobs.plan import plan_frames
    from facerender.jobs.sink import FrameSink
    from facerender.jobs.workers import RenderWorker
    from facerender.motion import Timeline
    from facerender.render.settings import PRESETS, RenderSettings

    settings = RenderSettings(scene="studio", **PRESETS["film"])
    tl = Timeline(read_script(ROOT / "data" / "scripts" / "demo.scr", face.rig), face.rig)
    t0 = time.perf_counter()
    worker = RenderWorker(face, settings, "demo.scr")
    load = time.perf_counter() - t0
    jobs, _ = plan_frames(tl, [15], "exr", out, shutter=settings.shutter, motion_samples=settings.motion_samples)
    sink = FrameSink(out, True, [15], len(tl))
    # Compile every kernel (beauty, aov pass, Cryptomatte) at one sample, not timed.
    r = worker.renderer
    r.update(r.face.shape(jobs[0].pose))
    r.render_beauty(1, 5)
    r.render_aovs(1, 5)
    r.crypto.add(1, 5)
    c0, w0 = time.process_time(), time.perf_counter()
    res = worker(jobs[0])
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    tw = time.perf_counter()
    sink.write(res)
    write = time.perf_counter() - tw
    t = res.timings
    mitsuba = t["render"] + t["aov"] + t.get("mattes_render", 0.0)
    ours = {"shape": t["shape"], "upload (mesh, wrinkles, BVH)": t["upload"], "mattes counting": t.get("mattes_count", 0.0),
            "OIDN": t["denoise"], "EXR + preview (writer thread)": write}
    total = mitsuba + sum(ours.values())
    print(f"  film preset frame 15 of demo.scr, studio, {settings.width}x{settings.height}, {settings.spp} spp over "
          f"{res.attrs.get('motionSamples', 1)} sub-frames, f/{settings.fstop}, OIDN, "
          f"{len(res.layers)} layers; load {load:.1f} s (once)", flush=True)
    print(f"  Mitsuba: {mitsuba:.2f} s ({100 * mitsuba / total:.1f} %): beauty {t['render']:.2f} s, aov {t['aov']:.2f} s, "
          f"Cryptomatte renders {t.get('mattes_render', 0.0):.2f} s")
    print(f"  ours: {total - mitsuba:.2f} s ({100 * (total - mitsuba) / total:.1f} %): "
          + ", ".join(f"{k} {v:.3f} s" for k, v in ours.items()))
    print(f"  the worker's call {wall:.2f} s wall, {cpu:.2f} s CPU (all threads)", flush=True)
    return {"mitsuba": mitsuba, "ours": ours, "total": total, "wall": wall, "cpu": cpu, "load": load,
            "timings": {k: float(v) for k, v in t.items()}}


def _thesis_renderer(face, width, height, spp, seed=11):
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    s = RenderSettings(width=width, height=height, spp=spp, seed=seed, scene="thesis", rfilter="box", max_depth=6)
    return FaceRenderer(face, s)


def _ours_time(r, spp, seed):
    r.render_beauty(spp, seed + 1)  # compiled for this count
    w, c = time.perf_counter(), time.process_time()
    r.update(r.face.shape(None))
    img = r.render_beauty(spp, seed)[..., :3]
    return img.astype(np.float64), time.perf_counter() - w, time.process_time() - c


def _description(bc, r, folder):
    from facerender.render.materials import SKIN

    shape = r.face.shape(None)
    d, _ = r.scene_dict(shape)
    skin = {**SKIN, **{k: v for k, v in r.spec.data.get("skin", {}).items() if k in SKIN}}
    s = shape["skin"]
    return bc.describe(d, {"positions": s.positions, "normals": s.normals, "faces": s.faces}, skin, folder,
                       r.spec.data.get("eyes", {}).get("iris"))


def _at_target(spps, flips, times):
    """The spp where FLIP crosses TARGET (log-log between neighbours) and the seconds there
    (log-log between the same neighbours' times)."""
    spp, extra = bc_spp_at(spps, flips)
    t = float(np.exp(np.interp(np.log(spp), np.log(np.asarray(spps, float)), np.log(np.asarray(times, float)))))
    return spp, t, extra


def bc_spp_at(spps, errs):
    from bench.bench_cycles import spp_at

    return spp_at(spps, errs, TARGET)


def cycles(face) -> dict | None:
    """Part 2: Cycles against ours, 2K at 64 spp, and time to equal FLIP."""
    from bench import bench_cycles as bc
    from facerender.lookdev.metrics import flip_map

    if not bc._cycles_python().exists():
        print(f"  Cycles skipped: no Blender Python at {bc._cycles_python()} (make bench installs bpy 4.5)")
        return None
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        r = _thesis_renderer(face, 2048, 1080, 64)
        _, w, c = _ours_time(r, 64, 11)
        scene = _description(bc, r, tmp / "2k")
        del r
        timed = bc._cycles(scene, [{"spp": 64, "seed": 11, "out": str(tmp / "c2k.exr")}])[0]
        out["2k"] = {"ours": {"wall": w, "cpu": c}, "cycles": {"wall": timed["wall"], "cpu": timed["cpu"]}}
        print(f"  2048x1080, 64 spp, max depth 6, the thesis look: ours {w:.2f} s wall ({c:.2f} s CPU), Cycles "
              f"{timed['wall']:.2f} s wall ({timed['cpu']:.2f} s CPU): x{timed['wall'] / w:.2f} wall, "
              f"x{timed['cpu'] / c:.2f} CPU", flush=True)

        width, height = 320, 168
        tref = int(os.environ.get("BENCH_FILM_TREF", "1024"))
        r = _thesis_renderer(face, width, height, 4)
        path = RESULTS / f"film_shared_ref_{width}x{height}_{tref}_{r.variant}.npz"
        if not path.is_file():
            print(f"  shared reference: ours at {tref} spp (cached in {path.relative_to(ROOT)})", flush=True)
            RESULTS.mkdir(parents=True, exist_ok=True)
            np.savez(path, ref=r.render_beauty(tref, 1_000_001)[..., :3])
        ref = np.load(path)["ref"]
        rows = {"ours": [], "cycles": []}
        for spp in LADDER:
            img, w, c = _ours_time(r, spp, 11)
            rows["ours"].append({"spp": spp, "flip": float(flip_map(ref, img).mean()), "wall": w, "cpu": c})
        scene = _description(bc, r, tmp / "small")
        jobs = [{"spp": s, "seed": 11, "out": str(tmp / f"c{s}.exr")} for s in LADDER]
        jobs.append({"spp": tref, "seed": 1_000_001, "out": str(tmp / "cref.exr")})
        timed = bc._cycles(scene, jobs)
        cref = bc._read_rgb(tmp / "cref.exr")
        for j in timed[:-1]:
            img = bc._read_rgb(j["out"])
            rows["cycles"].append({"spp": j["spp"], "flip": float(flip_map(ref, img).mean()),
                                   "own": float(flip_map(cref, img).mean()), "wall": j["wall"], "cpu": j["cpu"]})
        for name, rr in rows.items():
            for x in rr:
                own = f", {x['own']:.4f} against its own {tref}-spp reference" if "own" in x else ""
                print(f"  {name:6s} {width}x{height} {x['spp']:4d} spp: FLIP {x['flip']:.4f}{own}, {x['wall']:.3f} s wall, "
                      f"{x['cpu']:.3f} s CPU")
        summary = {}
        for name, rr in rows.items():
            spp, t, extra = _at_target([x["spp"] for x in rr], [x["flip"] for x in rr], [x["wall"] for x in rr])
            summary[name] = {"spp": spp, "wall": t, "extrapolated": extra}
            print(f"  {name:6s} FLIP {TARGET} against the shared reference at {spp:.0f} spp"
                  f"{' (extrapolated)' * extra}: {t:.2f} s")
        if summary["ours"]["wall"] > 0:
            print(f"  time to FLIP {TARGET}: Cycles / ours x{summary['cycles']['wall'] / summary['ours']['wall']:.2f}")
        out["quality"] = {"rows": rows, "summary": summary, "reference_spp": tref}
    return out


def denoise(face) -> dict:
    """Part 3: FLIP of denoised and raw frames against a 4096-spp reference."""
    from facerender.lookdev.metrics import flip_map
    from facerender.render.frame import render_frame
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    res = 160
    dref = int(os.environ.get("BENCH_FILM_DREF", "4096"))
    base = dict(width=res, height=res, scene="studio", rfilter="box", aov_spp=16)
    pose = face.pose("1+2+12")

    def frame(spp, seed, **kw):
        r = FaceRenderer(face, RenderSettings(spp=spp, seed=seed + 1, **base, **kw))
        render_frame(r, [pose])  # compiled: not timed
        r.settings = RenderSettings(spp=spp, seed=seed, **base, **kw)
        w = time.perf_counter()
        f = render_frame(r, [pose])
        return f, time.perf_counter() - w

    from facerender.render.setup import current_variant

    path = RESULTS / f"film_denoise_ref_{res}_{dref}_{current_variant()}.npz"
    if not path.is_file():
        print(f"  reference: {dref} spp (cached in {path.relative_to(ROOT)})", flush=True)
        RESULTS.mkdir(parents=True, exist_ok=True)
        np.savez(path, ref=frame(dref, 1_000_001)[0].rgba)
    ref = np.load(path)["ref"]
    rows = []
    for spp, dn in ((16, True), (64, True), (128, False), (512, False), (1024, False)):
        f, w = frame(spp, 11, denoise=dn)
        rows.append({"spp": spp, "denoised": dn, "flip": float(flip_map(ref, f.rgba).mean()), "wall": w})
        print(f"  {res}x{res} studio, 1+2+12: {spp:5d} spp {'denoised' if dn else 'raw     '}: "
              f"FLIP {rows[-1]['flip']:.4f}, {w:.2f} s", flush=True)
    return {"res": res, "reference_spp": dref, "rows": rows}


def main():
    parts = os.environ.get("BENCH_FILM_PARTS", "frame,cycles,denoise").split(",")
    face, variant = _face()
    load0 = os.getloadavg()[0]
    print(f"film look, {variant}, {os.cpu_count()} CPUs, load average {load0:.1f}", flush=True)
    results = {}
    if "frame" in parts:
        with tempfile.TemporaryDirectory() as tmp:
            results["frame"] = film_frame(face, Path(tmp))
    if "cycles" in parts:
        results["cycles"] = cycles(face)
    if "denoise" in parts:
        results["denoise"] = denoise(face)
    print(f"  load average at start {load0:.1f}, at end {os.getloadavg()[0]:.1f}")
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "bench_film.json").write_text(json.dumps(results, indent=1, default=float))


if __name__ == "__main__":
    main()
