"""Per-frame render cost at 512x512, 16 spp: our share against Mitsuba's.

Renders frames of data/scripts/demo.scr with the default rig and the studio look, and
reports per frame:

- how the wall time splits: shape (rig + skin evaluation), upload (mesh update in place),
  Mitsuba's render, waiting on the writer thread (EXR + PNG, overlapped with the next
  render), previews (contact sheet + MP4, amortised). Target: our share <= 5 %. Twice:
  the skin tessellated adaptively for the camera (what the renderer does) and the face's
  uniform tessellation (``RenderSettings(adaptive=False)``), with their triangle counts.
- the in-place update against reloading the scene every frame (``mi.load_dict`` again);
- llvm_ad_rgb against scalar_rgb (one frame each; scalar uses the roughplastic stand-in).

Environment: ``BENCH_RENDER_FRAMES`` (default 8), ``BENCH_RENDER_SCALAR=0`` skips scalar.
"""

import os
import tempfile
import time
from pathlib import Path

import numpy as np

RES = 512
SPP = 16


def _settings(**kw):
    from facerender.render.settings import RenderSettings

    return RenderSettings(**{**dict(width=RES, height=RES, spp=SPP, scene="studio", rfilter="box"), **kw})


def _rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _split(n_frames, face, poses, adaptive=True):
    from facerender.jobs import render_frames

    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        res = render_frames(face, poses[:n_frames], Path(d), settings=_settings(adaptive=adaptive), progress=False,
                            script="demo.scr")
        wall = time.perf_counter() - t
    tm = res.timings
    # Frame 0 compiles the kernels: leave it out of the per-frame numbers.
    per = {k: float(np.mean(tm[k][1:])) for k in tm if isinstance(tm[k], list) and len(tm[k]) > 1}
    loop = wall - tm["setup"] - tm.get("previews", 0.0)
    per["previews"] = tm.get("previews", 0.0) / n_frames
    per["frame"] = (loop - sum(tm[k][0] for k in ("shape", "upload", "render", "aov"))) / (n_frames - 1) \
        + per["previews"]
    per["setup"] = tm["setup"]
    return per


def _reload(n_frames, face, poses):
    """In-place update vs a new scene (load_dict) every frame, interleaved frame by frame
    (so a neighbour's load on a shared machine hits both alike); then memory per frame."""
    import mitsuba as mi

    from facerender.render.renderer import FaceRenderer

    r = FaceRenderer(face, _settings())
    r.render_pose(poses[0])  # compile

    def scene_for(mode, p):
        shape = r.face.shape(p)  # the renderer's face: its skin tessellated for this camera
        if mode == "inplace":
            r.update(shape)
            return r.scene
        return mi.load_dict(r.scene_dict(shape)[0], parallel=False, optimize=False)

    acc = {m: dict(wall=0.0, cpu=0.0, setup_wall=0.0, setup_cpu=0.0) for m in ("inplace", "reload")}
    for p in poses[1:n_frames]:
        for mode in ("inplace", "reload"):
            w0, c0 = time.perf_counter(), time.process_time()
            scene = scene_for(mode, p)
            w1, c1 = time.perf_counter(), time.process_time()
            np.array(mi.render(scene, spp=SPP, seed=0))
            a = acc[mode]
            a["setup_wall"] += w1 - w0
            a["setup_cpu"] += c1 - c0
            a["wall"] += time.perf_counter() - w0
            a["cpu"] += time.process_time() - c0
            del scene
    k = n_frames - 1
    out = {m: {q: v / k for q, v in a.items()} for m, a in acc.items()}
    for mode in ("inplace", "reload"):  # memory: 12 scene changes without rendering
        rss0 = _rss_mb()
        for p in (poses[1:n_frames] * 12)[:12]:
            scene = scene_for(mode, p)
            del scene
        out[mode]["rss"] = (_rss_mb() - rss0) / 12
    return out


def _one_frame(variant, face, pose):
    from facerender.render import setup
    from facerender.render.renderer import FaceRenderer

    setup(variant, quiet=True)
    r = FaceRenderer(face, _settings(variant=variant))
    r.render_pose(pose)  # compile / warm
    t = time.perf_counter()
    r.render_pose(pose)
    return time.perf_counter() - t


def main():
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.files.scr import read_script
    from facerender.motion import frame_lengths
    from facerender.paths import data_dir
    from facerender.render import setup

    n = int(os.environ.get("BENCH_RENDER_FRAMES", "8"))
    variant = setup()
    face = Face(load_rig())
    rig = face.rig
    poses = frame_lengths(read_script(data_dir() / "scripts" / "demo.scr", rig), rig)
    poses = poses[10::8] + poses  # frames that move
    skin = face.skin
    print(f"render: {RES}x{RES}, {SPP} spp, studio, {variant}, {skin.n_vertices} vertices, "
          f"{os.cpu_count()} CPUs, {n} frames")

    load = os.getloadavg()[0]
    from facerender.render.renderer import FaceRenderer

    for adaptive in (True, False):
        tris = len(FaceRenderer(face, _settings(adaptive=adaptive)).face.skin.faces)
        per = _split(n, face, poses, adaptive)
        ours = per["frame"] - per["render"] - per["aov"]
        print(f"  {'adaptive' if adaptive else 'uniform'} skin, {tris} triangles: wall per frame {per['frame']:.3f} s: "
              f"Mitsuba render {per['render']:.3f} s ({100 * per['render'] / per['frame']:.1f} %), "
              f"ours {ours:.3f} s ({100 * ours / per['frame']:.1f} %)")
        print(f"    shape {1e3 * per['shape']:.1f} ms, upload {1e3 * per['upload']:.1f} ms, "
              f"wait on writer {1e3 * per['wait']:.1f} ms (writer thread: {1e3 * per['write']:.1f} ms EXR + PNG, "
              f"overlapped), previews {1e3 * per['previews']:.1f} ms amortised; setup {per['setup']:.2f} s once")
        ours_cpu = per["cpu_shape"] + per["cpu_upload"] + per["cpu_write"] + per["previews"]
        mits_cpu = per["cpu_render"] - per["cpu_write"]  # the writer ran during the render
        print(f"    CPU per frame: Mitsuba {mits_cpu:.3f} s, ours {ours_cpu:.3f} s "
              f"({100 * ours_cpu / (ours_cpu + mits_cpu):.1f} %): shape {1e3 * per['cpu_shape']:.1f} ms, "
              f"upload {1e3 * per['cpu_upload']:.1f} ms, EXR + PNG {1e3 * per['cpu_write']:.1f} ms")

    rl = _reload(n, face, poses)
    i, r = rl["inplace"], rl["reload"]
    print(f"  in-place update vs reloading the scene every frame: {i['wall']:.3f} vs {r['wall']:.3f} s/frame wall "
          f"(x{r['wall'] / i['wall']:.2f}), {i['cpu']:.3f} vs {r['cpu']:.3f} s CPU (x{r['cpu'] / i['cpu']:.2f}); "
          f"scene part alone {1e3 * i['setup_cpu']:.0f} vs {1e3 * r['setup_cpu']:.0f} ms CPU "
          f"(x{r['setup_cpu'] / i['setup_cpu']:.1f}); memory {i['rss']:+.1f} vs {r['rss']:+.1f} MiB/frame")

    if os.environ.get("BENCH_RENDER_SCALAR", "1") != "0":
        t_llvm = _one_frame("llvm_ad_rgb", face, poses[0]) if variant.startswith("llvm") else float("nan")
        t_scalar = _one_frame("scalar_rgb", face, poses[0])
        setup(variant, quiet=True)
        print(f"  one frame: llvm_ad_rgb {t_llvm:.2f} s, scalar_rgb {t_scalar:.2f} s "
              f"(scalar / llvm x{t_scalar / t_llvm:.1f}; scalar uses the roughplastic stand-in)")
    print(f"  load average at start {load:.1f}, at end {os.getloadavg()[0]:.1f} (a shared machine inflates wall times)")


if __name__ == "__main__":
    main()
