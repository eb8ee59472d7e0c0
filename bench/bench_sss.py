"""The sss skin against the film skin: what a frame costs, and its noise at equal spp.

Both looks render the studio scene (the sss one with ``--sss``: the skin a 2 mm shell
around Jensen et al.'s skin1 medium, ``volpath`` at max depth 64; the film one with
``facepath`` at the scene's depth 6), the same face (``BENCH_SSS_EXPR``, default 12),
``BENCH_SSS_RES`` pixels a side (512) at ``BENCH_SSS_SPP`` (64), box filter, llvm_ad_rgb:

- **per frame**: wall and CPU seconds of ``render_frame`` (shape, upload, the beauty),
  the least of ``BENCH_SSS_REPEAT`` (2) frames (the first compiles the kernels);
- **noise**: the relative RMSE between two seeds (``sqrt(mean((a - b)^2) / 2) / mean(a)``,
  over the image), and the spp at which the sss skin would reach the film skin's noise
  (Monte Carlo: noise ~ spp^-1/2), with what that frame would cost.

Results go to ``bench/results/bench_sss.json``; docs/rendering.md quotes them.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def _renderer(face, sss: bool, res: int, spp: int, seed: int):
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    return FaceRenderer(face, RenderSettings(width=res, height=res, spp=spp, seed=seed, scene="studio",
                                             rfilter="box", sss=sss))


def look(face, sss: bool, res: int, spp: int, expr: str, repeat: int) -> dict:
    """One look's frame time and two seeds' noise."""
    from facerender.render.frame import render_frame

    pose = face.pose(expr)
    images, walls, cpus = [], [], []
    for seed in (1, 2):
        r = _renderer(face, sss, res, spp, seed)
        for _ in range(repeat if seed == 1 else 1):
            c0, w0 = time.process_time(), time.perf_counter()
            f = render_frame(r, [pose])
            if seed == 1:
                walls.append(time.perf_counter() - w0)
                cpus.append(time.process_time() - c0)
        images.append(f.rgba[..., :3].astype(np.float64))
    a, b = images
    noise = float(np.sqrt(np.mean((a - b) ** 2) / 2) / np.mean(a))
    name = "sss" if sss else "film"
    out = {"wall_s": min(walls), "cpu_s": min(cpus), "rel_rmse": noise, "mean": a.mean(axis=(0, 1)).tolist()}
    print(f"  {name:4s}: {out['wall_s']:.2f} s wall, {out['cpu_s']:.2f} s CPU a frame; rel. RMSE {noise:.4f}; "
          f"mean RGB {np.round(out['mean'], 4).tolist()}", flush=True)
    return out


def main():
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.render import setup

    variant = setup(quiet=True)
    res = int(os.environ.get("BENCH_SSS_RES", "512"))
    spp = int(os.environ.get("BENCH_SSS_SPP", "64"))
    expr = os.environ.get("BENCH_SSS_EXPR", "12")
    repeat = int(os.environ.get("BENCH_SSS_REPEAT", "2"))
    load0 = os.getloadavg()[0]
    print(f"sss skin against film skin, studio, {expr}, {res}x{res}, {spp} spp, {variant}, "
          f"{os.cpu_count()} CPUs, load average {load0:.1f}", flush=True)
    face = Face(load_rig())
    results = {"res": res, "spp": spp, "expr": expr, "film": look(face, False, res, spp, expr, repeat),
               "sss": look(face, True, res, spp, expr, repeat)}
    film, sss = results["film"], results["sss"]
    equal = spp * (sss["rel_rmse"] / film["rel_rmse"]) ** 2
    results.update(cost_ratio_wall=sss["wall_s"] / film["wall_s"], cost_ratio_cpu=sss["cpu_s"] / film["cpu_s"],
                   noise_ratio=sss["rel_rmse"] / film["rel_rmse"], equal_noise_spp=equal,
                   equal_noise_cpu_s=sss["cpu_s"] * equal / spp)
    print(f"  sss / film at {spp} spp: x{results['cost_ratio_wall']:.2f} wall, x{results['cost_ratio_cpu']:.2f} CPU, "
          f"x{results['noise_ratio']:.2f} the noise; the film skin's noise at ~{equal:.0f} spp, "
          f"~{results['equal_noise_cpu_s']:.0f} s CPU a frame (film: {film['cpu_s']:.1f} s)")
    print(f"  load average at start {load0:.1f}, at end {os.getloadavg()[0]:.1f}")
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "bench_sss.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
