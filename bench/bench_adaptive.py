"""Adaptive tessellation against the uniform mesh: triangles, the image, the outline, the upload.

For the studio look at 512x512 and 2048x1080 (the neutral face, ``facepath``), the skin
tessellated for the camera (``RenderSettings.adaptive``, the default) against the face's
uniform tessellation:

- triangle counts;
- FLIP of the two renders with the same seed, beside FLIP of two seeds of the uniform
  mesh (the noise floor: a difference below it is not one a viewer can find);
- coverage: the skin alone, emitters seen directly (``path``, depth 1) at 64 spp, its
  alpha per pixel; the largest change and the pixels that change by more than a half
  (the silhouette and the trimmed holes moving by a pixel would show there);
- the mesh update with Mitsuba's BVH rebuild (``FaceRenderer.update``), median of 5.

Environment: ``BENCH_ADAPTIVE_SPP`` (32).
"""

import dataclasses
import os
import time

import numpy as np

SIZES = ((512, 512), (2048, 1080))


def main():
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.lookdev.metrics import flip_map
    from facerender.render import setup
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    spp = int(os.environ.get("BENCH_ADAPTIVE_SPP", "32"))
    variant = setup(quiet=True)  # before mitsuba is imported: it picks the libLLVM
    import mitsuba as mi

    face = Face(load_rig())
    print(f"adaptive: studio, neutral, {spp} spp, {variant}")
    for w, h in SIZES:
        out = {}
        for adaptive in (False, True):
            t = time.perf_counter()
            r = FaceRenderer(face, RenderSettings(width=w, height=h, spp=spp, seed=1, adaptive=adaptive))
            setup_s = time.perf_counter() - t
            shape = r.face.shape(None)
            beauty = {1: r.render_pose(None)[0]}
            if not adaptive:  # a second seed: the noise floor
                r.settings = dataclasses.replace(r.settings, seed=2)
                beauty[2] = r.render_beauty()
            ups = []
            for _ in range(5):
                t = time.perf_counter()
                r.update(shape)
                ups.append(time.perf_counter() - t)
            d, _ = r.scene_dict(shape)
            cover = {k: v for k, v in d.items() if k in ("type", "sensor", "skin")}
            cover["integrator"] = {"type": "path", "max_depth": 1}
            alpha = np.array(mi.render(mi.load_dict(cover), spp=64, seed=0))[..., 3]
            out[adaptive] = dict(tris=len(r.face.skin.faces), beauty=beauty, alpha=alpha,
                                 upload=float(np.median(ups)), setup=setup_s)
        u, a = out[False], out[True]
        floor = float(flip_map(u["beauty"][1], u["beauty"][2]).mean())
        flip = float(flip_map(u["beauty"][1], a["beauty"][1]).mean())
        dal = np.abs(a["alpha"] - u["alpha"])
        print(f"  {w}x{h}: uniform {u['tris']} triangles, adaptive {a['tris']} ({100 * a['tris'] / u['tris']:.0f} %); "
              f"FLIP adaptive vs uniform (same seed) {flip:.4f}, uniform seed 1 vs 2 {floor:.4f}; coverage: "
              f"largest change {dal.max():.3f}, pixels changing by > 0.5: {(dal > 0.5).sum()}, "
              f"area {dal.sum():.1f} px of {u['alpha'].sum():.0f}")
        print(f"    update + BVH rebuild {1e3 * u['upload']:.1f} -> {1e3 * a['upload']:.1f} ms; renderer setup "
              f"{u['setup']:.2f} -> {a['setup']:.2f} s (the adaptive tessellation, once)")


if __name__ == "__main__":
    main()
