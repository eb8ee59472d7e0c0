"""One frame, as a film pipeline makes it: sub-frames, AOVs, mattes, denoising.

:func:`render_frame` is the one recipe, called by the frame worker
(:class:`facerender.jobs.workers.RenderWorker`) and by stills
(:func:`facerender.render.still.shoot`); its result is plain arrays (so frames travel
between processes and a sink writes them):

1. **Motion blur** (Mitsuba 3 has none for deforming meshes, mitsuba3 #1343): the poses
   of the sub-frames within the shutter (planned from the cosine curve in closed form,
   :meth:`facerender.motion.Timeline.pose_at`) are rendered one after the other, each with
   ``spp / n`` samples and its own seed, and averaged: a box shutter, the cost near one
   frame's (n mesh updates instead of one). A still face (every sub-frame's pose the same)
   renders once, with the frame's own spp and seed: bit-identical to a frame without blur.
2. The **aov pass** (depth, normal, albedo, position) and the **Cryptomatte** counts
   accumulate over the same sub-frames (a blurred edge is a partial matte, as in a
   compositor's reference renderers).
3. **Denoising** (:mod:`.denoise`) of the averaged beauty with the albedo and normal
   AOVs; the raw beauty is kept as the ``raw`` layer.

Depth of field needs nothing here: the thin lens is the scene's sensor (:mod:`.lens`),
and each render samples its aperture.
"""

from __future__ import annotations

import time

import numpy as np

from .scene import sampler_dict

__all__ = ["render_frame", "split_spp", "sub_seed", "FrameImages"]

_GOLDEN = 0x9E3779B9  # Knuth's multiplicative hash constant: distinct seeds per sub-frame


def sub_seed(seed: int, i: int) -> int:
    """Sub-frame ``i``'s sampler seed (``seed`` itself for the first).

    >>> sub_seed(7, 0), sub_seed(7, 1) != sub_seed(7, 2)
    (7, True)
    """
    return (int(seed) + int(i) * _GOLDEN) % 2**32


def split_spp(spp: int, n: int) -> int:
    """Samples per sub-frame: ``spp / n`` rounded down to a count the sampler keeps (at
    least 1), so n sub-frames cost about one frame.

    >>> split_spp(64, 8), split_spp(16, 8), split_spp(64, 1), split_spp(4, 8)
    (8, 2, 64, 1)
    """
    k = max(1, int(spp) // int(n))
    if sampler_dict(spp)["type"] == "multijitter":
        while k > 1 and sampler_dict(k)["type"] != "multijitter":
            k -= 1
    return k


class FrameImages(dict):
    """``rgba (H, W, 4) float32``, ``layers`` {name: (H, W, k)}, ``attrs`` (header
    additions), ``shape`` (the frame's own pose's shape) and ``timings`` (seconds)."""

    __getattr__ = dict.__getitem__


def render_frame(renderer, poses) -> FrameImages:
    """Render one frame of ``renderer`` (a :class:`.renderer.FaceRenderer`) from the poses
    of its sub-frames (one pose: no motion blur). See the module's notes.

    The frame's own pose is the middle sub-frame's (the shutter is centred on the frame).
    """
    r, st = renderer, renderer.settings
    poses = list(poses)
    moving = any(p != poses[0] for p in poses[1:])
    subs = poses if moving else poses[:1]
    n = len(subs)
    spp = split_spp(st.spp, n)
    aov_spp = max(1, r.aov_spp // n) if n > 1 else r.aov_spp
    t = {"shape": 0.0, "upload": 0.0, "render": 0.0, "aov": 0.0, "mattes": 0.0, "denoise": 0.0,
         "cpu_shape": 0.0, "cpu_upload": 0.0, "cpu_render": 0.0}
    beauty, aovs, shape = None, {}, None
    if r.crypto is not None:
        r.crypto.reset()
    for i, pose in enumerate(subs):
        seed = st.seed if n == 1 else sub_seed(st.seed, i)
        c0, t0 = time.process_time(), time.perf_counter()
        sh = r.face.shape(pose)
        c1, t1 = time.process_time(), time.perf_counter()
        r.update(sh)
        c2, t2 = time.process_time(), time.perf_counter()
        img = r.render_beauty(spp, seed)
        t3 = time.perf_counter()
        for name, a in r.render_aovs(aov_spp, seed).items():
            aovs[name] = a if name not in aovs else aovs[name] + a
        t4 = time.perf_counter()
        if r.crypto is not None:
            r.crypto.add(max(1, aov_spp), seed * 7919 + 1)
        c5, t5 = time.process_time(), time.perf_counter()
        beauty = img if beauty is None else beauty + img
        if i == n // 2:
            shape = sh
        t["shape"] += t1 - t0
        t["upload"] += t2 - t1
        t["render"] += t3 - t2
        t["aov"] += t4 - t3
        t["mattes"] += t5 - t4
        t["cpu_shape"] += c1 - c0
        t["cpu_upload"] += c2 - c1
        t["cpu_render"] += c5 - c2
    if n > 1:
        beauty = beauty / np.float32(n)
        aovs = {k: v / np.float32(n) for k, v in aovs.items()}
        if "normal" in aovs:  # an average of unit normals, made unit again where defined
            nrm = aovs["normal"]
            length = np.linalg.norm(nrm, axis=-1, keepdims=True)
            aovs["normal"] = np.where(length > 1e-6, nrm / np.maximum(length, 1e-6), 0.0).astype(np.float32)
    layers = dict(aovs)
    attrs = {"spp": int(spp * n)}
    if st.shutter > 0:
        attrs.update(shutter=float(st.shutter), motionSamples=int(n))
    if r.lens is not None:
        attrs.update(fstop=float(st.fstop if st.fstop is not None else r.spec.data["camera"]["fstop"]),
                     focusDistance=float(r.lens.focus_distance))
    if st.denoise:
        from .denoise import denoise

        c0, t0 = time.process_time(), time.perf_counter()
        layers["raw"] = beauty
        beauty = denoise(beauty, aovs["albedo"], aovs["normal"])
        t["denoise"] = time.perf_counter() - t0
        t["cpu_render"] += time.process_time() - c0
        attrs["denoised"] = "oidn"
    if r.crypto is not None:
        matte_layers, matte_attrs = r.crypto.layers()
        layers.update(matte_layers)
        attrs.update(matte_attrs)
        t["mattes_render"], t["mattes_count"] = r.crypto.timings["render"], r.crypto.timings["count"]
    return FrameImages(rgba=beauty, layers=layers, attrs=attrs, shape=shape, timings=t)
