"""``facepath``: a path tracer that samples every light at the first hit.

Where the noise of a studio frame comes from (measured, ``docs/rendering.md``): nearly all
of it is the direct light on the skin, and most of that is the *choice* of light. Mitsuba's
``path`` integrator picks one emitter per vertex from a global distribution (the scenes'
``sampling_weight``), the same for every point: a cheek that faces the key and turns away
from the fill spends a quarter of its shadow rays on a light it cannot see, and each ray
that picks the fill instead of the key returns a value far from the mean. The light's
contribution at that point divided by a probability that ignores the point is the
"light selection" variance.

``facepath`` removes it where it matters: at the first vertex (what the camera sees,
98.6 % of the image's light in the studio scene) it takes one sample of *every* emitter
with a sampling weight (the area lights, an environment map), each with its own shadow
ray, combined with the BSDF sample by multiple importance sampling (power heuristic, Veach
1997, section 9.2.4). An emitter of sampling weight 0 (the scenes' constant ambient, which
a cosine-weighted BSDF sample finds better than a uniform sphere sample) is left to the
BSDF sample, whose MIS weight for it is then 1. Later vertices, which carry
little light here, take one light from the scene's distribution as ``path`` does. Russian
roulette and the path length follow ``path``: ``max_depth`` (1 = only emitters seen
directly, 2 = direct light, ...) and ``rr_depth``.

The estimator is unbiased with the same expectation as ``path`` (tested against it). A
Python integrator is traced once per render into the same kernel as ``path``; it runs fast
only in the JIT variants, so scalar variants keep ``path`` (:func:`integrator_dict`).

Notes
-----
=============  =====================  =========================================
parameter      range                  meaning
=============  =====================  =========================================
max_depth      >= 1                   longest path, in vertices (6: scenes)
rr_depth       >= 1                   depth at which Russian roulette begins
=============  =====================  =========================================
"""

from __future__ import annotations

__all__ = ["PLUGIN", "integrator_dict", "register"]

PLUGIN = "facepath"
_registered: set[str] = set()
_classes: dict[str, type] = {}


def integrator_dict(max_depth: int, rr_depth: int = 5, variant: str | None = None) -> dict:
    """A ``mi.load_dict`` integrator dict: ``facepath`` in JIT variants, else ``path``.

    >>> integrator_dict(6, variant="scalar_rgb")["type"]
    'path'
    """
    if variant is None:
        import mitsuba as mi

        variant = mi.variant()
    kind = PLUGIN if variant.startswith(("llvm_", "cuda_")) else "path"
    return {"type": kind, "max_depth": int(max_depth), "rr_depth": int(rr_depth), "hide_emitters": False}


def register() -> None:
    """Register ``facepath`` for the current variant (idempotent; JIT variants only).

    Called by :func:`facerender.render.setup`, after libLLVM is configured.
    """
    import mitsuba as mi
    variant = mi.variant()
    if variant in _registered or not variant.startswith(("llvm_", "cuda_")):
        return
    cls = _make_class()
    mi.register_integrator(PLUGIN, lambda props: cls(props))
    _registered.add(variant)


def mis_weight(pdf_a, pdf_b):
    """Power heuristic ``a^2 / (a^2 + b^2)``; 0 where it is not finite (both pdfs 0)."""
    a2, b2 = dr.square(pdf_a), dr.square(pdf_b)
    w = a2 / (a2 + b2)
    return dr.select(dr.isfinite(w), w, 0.0)


def _make_class():
    # Module globals, not locals: @dr.syntax recompiles ``sample`` against this module's
    # globals. Imported here (after setup configured libLLVM), never on import.
    global dr, mi
    import drjit as dr
    import mitsuba as mi

    variant = mi.variant()
    if variant in _classes:
        return _classes[variant]

    class FacePath(mi.SamplingIntegrator):
        """See the module docstring."""

        def __init__(self, props):
            mi.SamplingIntegrator.__init__(self, props)
            self.max_depth = int(props["max_depth"]) if "max_depth" in props else 6
            self.rr_depth = int(props["rr_depth"]) if "rr_depth" in props else 5
            if self.max_depth < 1 or self.rr_depth < 1:
                raise ValueError(f"facepath: max_depth and rr_depth must be >= 1, got {self.max_depth}, "
                                 f"{self.rr_depth}")
            # hide_emitters is accepted for path's dict, and only False is meaningful here.
            if "hide_emitters" in props and bool(props["hide_emitters"]):
                raise ValueError("facepath renders emitters seen directly (hide_emitters = false)")

        def _every_light(self, scene, sampler, si, bsdf, ctx, active):
            """One sample of every emitter with a sampling weight, each MIS-weighted against
            the BSDF sample."""
            L = mi.Spectrum(0.0)
            for em in scene.emitters():
                if em.sampling_weight() == 0.0:
                    continue  # left to the BSDF sample (the scenes' constant ambient)
                ds, weight = em.sample_direction(si, sampler.next_2d(), active)
                ok = active & (ds.pdf != 0.0)
                ok &= ~scene.ray_test(si.spawn_ray_to(ds.p), ok)
                f, pdf_b = bsdf.eval_pdf(ctx, si, si.to_local(ds.d), ok)
                mis = dr.select(ds.delta, 1.0, mis_weight(ds.pdf, pdf_b))
                L += dr.select(ok, mis * f * weight, 0.0)
            return L

        @dr.syntax
        def sample(self, scene, sampler, ray, medium=None, active=True):
            ctx = mi.BSDFContext()
            active = mi.Bool(active)
            # -- the first vertex: emission seen directly, every light, the BSDF sample --
            si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=True, active=active)
            valid = active & si.is_valid()
            L = mi.Spectrum(si.emitter(scene).eval(si, active))
            bsdf = si.bsdf(ray)
            active = valid & (self.max_depth > 1)
            smooth = active & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth)
            L += self._every_light(scene, sampler, si, bsdf, ctx, smooth)
            bs, beta = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), active)
            beta = mi.Spectrum(dr.select(active, beta, 0.0))
            ray = si.spawn_ray(si.to_world(bs.wo))
            prev_si = dr.detach(si, True)
            prev_pdf = mi.Float(bs.pdf)
            prev_delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta)
            prev_all = mi.Bool(True)
            eta = mi.Float(bs.eta)
            depth = mi.UInt32(1)
            active &= dr.max(beta) != 0.0

            # -- later vertices: one light from the scene's distribution, as ``path`` --
            while dr.hint(active, max_iterations=self.max_depth, label="facepath"):
                si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=False, active=active)
                ds = mi.DirectionSample3f(scene, si=si, ref=prev_si)
                sampled = ds.emitter.sampling_weight() > 0.0  # those _every_light sampled
                pdf_all = ds.emitter.pdf_direction(prev_si, ds, active & prev_all & sampled & ~prev_delta)
                pdf_one = scene.pdf_emitter_direction(prev_si, ds, active & ~prev_all & ~prev_delta)
                em_pdf = dr.select(prev_all, dr.select(sampled, pdf_all, 0.0), pdf_one)
                em_pdf = dr.select(prev_delta, 0.0, em_pdf)
                L += dr.select(active, beta * mis_weight(prev_pdf, em_pdf) * ds.emitter.eval(si, active), 0.0)

                active_next = active & si.is_valid() & (depth + 1 < self.max_depth)
                bsdf = si.bsdf(ray)
                active_em = active_next & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth)
                dse, wem = scene.sample_emitter_direction(si, sampler.next_2d(), True, active_em)
                active_em &= dse.pdf != 0.0
                f, pdf_b = bsdf.eval_pdf(ctx, si, si.to_local(dse.d), active_em)
                mis_em = dr.select(dse.delta, 1.0, mis_weight(dse.pdf, pdf_b))
                L += dr.select(active_em, beta * mis_em * f * wem, 0.0)

                bs, bw = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), active_next)
                ray = si.spawn_ray(si.to_world(bs.wo))
                beta *= bw
                eta *= bs.eta
                prev_si = dr.detach(si, True)
                prev_pdf = bs.pdf
                prev_delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta)
                prev_all = mi.Bool(False)

                beta_max = dr.max(beta)
                active_next &= beta_max != 0.0
                rr_prob = dr.minimum(beta_max * dr.square(eta), 0.95)
                rr = depth >= self.rr_depth
                beta[rr] *= dr.rcp(rr_prob)
                active_next &= ~rr | (sampler.next_1d() < rr_prob)
                depth += 1
                active = active_next
            return L, valid, []

        def aov_names(self):
            return []

        def to_string(self):
            return f"FacePath[max_depth={self.max_depth}, rr_depth={self.rr_depth}]"

    _classes[variant] = FacePath
    return FacePath
