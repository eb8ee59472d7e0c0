"""The "Phong-like" skin BSDF: a normalised modified Phong, as a Python Mitsuba plugin.

Mitsuba 3 has no phong plugin (SPEC.md section 7). This one is the energy-conserving
modified Phong of Lafortune & Willems (1994, "Using the modified Phong reflectance model
for physically based rendering")::

    f(wi, wo) = kd / pi + ks (n + 2) / (2 pi) cos^n(alpha)

with alpha the angle between ``wo`` and the mirror direction of ``wi``. With
``kd + ks <= 1`` (enforced per channel) its albedo is <= 1 for every ``wi``. Sampling
mixes a cosine-weighted hemisphere (probability ``mean(kd) / (mean(kd) + mean(ks))``)
with the lobe ``(n + 1) / (2 pi) cos^n(alpha)`` around the mirror direction; the pdf is
the mixture's, so ``eval / pdf`` is the exact sample weight.

A Python BSDF is fast only in the JIT variants (the whole wavefront goes through Python
once); in scalar variants Python would be called per ray (~90x slower), so
:func:`bsdf_dict` returns a ``roughplastic`` stand-in there with Beckmann roughness
``alpha = sqrt(2 / (n + 2))`` (Walter et al. 2007, eq. 33: the Phong exponent whose lobe
matches a Beckmann distribution of width alpha) and says so once.

Notes
-----
==========  =====================  ===========================================
parameter   range                  meaning
==========  =====================  ===========================================
kd          [0, 1] RGB             diffuse albedo
ks          [0, 1] RGB             specular albedo at normal incidence
exponent    n >= 0                 Phong exponent (higher: tighter highlight)
==========  =====================  ===========================================
"""

from __future__ import annotations

import math

from ..errors import InputError

__all__ = ["PLUGIN", "phong_to_beckmann", "check_albedo", "bsdf_dict", "register", "PhongBSDF"]

PLUGIN = "facephong"


def phong_to_beckmann(exponent: float) -> float:
    """Beckmann roughness alpha matching Phong exponent n: ``sqrt(2 / (n + 2))``.

    >>> round(phong_to_beckmann(18.0), 4)
    0.3162
    """
    return math.sqrt(2.0 / (float(exponent) + 2.0))


def check_albedo(kd, ks, exponent) -> None:
    """Raise InputError unless 0 <= kd, ks and kd + ks <= 1 per channel, exponent >= 0."""
    kd3, ks3 = _rgb(kd, "kd"), _rgb(ks, "ks")
    if min(kd3 + ks3) < 0:
        raise InputError(f"Phong kd {kd3} and ks {ks3} must be >= 0")
    if max(a + b for a, b in zip(kd3, ks3)) > 1.0 + 1e-6:
        raise InputError(f"Phong kd + ks must be <= 1 in every channel (energy conservation), got kd {kd3} ks {ks3}")
    if not exponent >= 0:
        raise InputError(f"Phong exponent must be >= 0, got {exponent}")


def _rgb(value, name) -> list[float]:
    if isinstance(value, (int, float)):
        return [float(value)] * 3
    vals = [float(v) for v in value]
    if len(vals) != 3:
        raise InputError(f"Phong {name} must be a number or 3 numbers, got {value!r}")
    return vals


def bsdf_dict(kd, ks, exponent, variant: str | None = None) -> dict:
    """A ``mi.load_dict`` BSDF dict: the Phong plugin in JIT variants, else roughplastic.

    Parameters
    ----------
    kd, ks : float or 3 floats
    exponent : float
    variant : str, optional
        Defaults to the current Mitsuba variant.
    """
    import mitsuba as mi

    check_albedo(kd, ks, exponent)
    variant = variant or mi.variant()
    if variant.startswith(("llvm_", "cuda_")):
        return {"type": PLUGIN, "kd": _rgb(kd, "kd"), "ks": _rgb(ks, "ks"), "exponent": float(exponent)}
    alpha = phong_to_beckmann(exponent)
    kd3 = _rgb(kd, "kd")
    return {"type": "roughplastic", "distribution": "beckmann", "alpha": alpha,
            "diffuse_reflectance": {"type": "rgb", "value": kd3},
            "specular_reflectance": {"type": "rgb", "value": [min(1.0, 25.0 * max(_rgb(ks, 'ks')))] * 3}}


def register() -> None:
    """Register ``facephong`` for the current variant (JIT variants only); called by
    :func:`facerender.render.setup`. Registering again replaces the same plugin."""
    import mitsuba as mi

    if not mi.variant().startswith(("llvm_", "cuda_")):
        return
    cls = _make_class()
    mi.register_bsdf(PLUGIN, lambda props: cls(props))


def __getattr__(name):
    if name == "PhongBSDF":
        return _make_class()
    raise AttributeError(name)


_classes: dict[str, type] = {}


def _make_class():
    """The BSDF class for the current variant (mi.BSDF differs per variant)."""
    import drjit as dr
    import mitsuba as mi

    variant = mi.variant()
    if variant in _classes:
        return _classes[variant]

    def _get(props, name, default):
        return props[name] if name in props else default

    class PhongBSDF(mi.BSDF):
        """Normalised modified Phong; see the module docstring."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            kd = _rgb(_get(props, "kd", [0.5, 0.5, 0.5]), "kd")
            ks = _rgb(_get(props, "ks", [0.04, 0.04, 0.04]), "ks")
            n = float(_get(props, "exponent", 20.0))
            check_albedo(kd, ks, n)
            self.kd, self.ks, self.n = mi.Color3f(kd), mi.Color3f(ks), mi.Float(n)
            md, ms = sum(kd) / 3.0, sum(ks) / 3.0
            self.p_diffuse = md / (md + ms) if md + ms > 0 else 1.0
            diffuse = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
            glossy = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide
            self.m_components = [diffuse, glossy]
            self.m_flags = diffuse | glossy

        # -- the lobes --------------------------------------------------------------
        def _probs(self, ctx):
            has_d = ctx.is_enabled(mi.BSDFFlags.DiffuseReflection, 0)
            has_g = ctx.is_enabled(mi.BSDFFlags.GlossyReflection, 1)
            pd = self.p_diffuse if (has_d and has_g) else (1.0 if has_d else 0.0)
            return has_d, has_g, pd

        def _value(self, ctx, wi, wo):
            has_d, has_g, _ = self._probs(ctx)
            cos_o = mi.Frame3f.cos_theta(wo)
            cos_a = dr.maximum(dr.dot(mi.reflect(wi), wo), 0.0)
            value = mi.Color3f(0.0)
            if has_d:
                value += self.kd * dr.inv_pi
            if has_g:
                value += self.ks * ((self.n + 2.0) * dr.inv_two_pi) * dr.power(cos_a, self.n)
            return value * dr.maximum(cos_o, 0.0)

        def _pdf(self, ctx, wi, wo):
            _, has_g, pd = self._probs(ctx)
            cos_o = dr.maximum(mi.Frame3f.cos_theta(wo), 0.0)
            cos_a = dr.maximum(dr.dot(mi.reflect(wi), wo), 0.0)
            pdf = pd * cos_o * dr.inv_pi
            if has_g:
                pdf += (1.0 - pd) * (self.n + 1.0) * dr.inv_two_pi * dr.power(cos_a, self.n)
            return dr.select(cos_o > 0.0, pdf, 0.0)

        def eval(self, ctx, si, wo, active=True):
            ok = active & (mi.Frame3f.cos_theta(si.wi) > 0.0) & (mi.Frame3f.cos_theta(wo) > 0.0)
            return dr.select(ok, self._value(ctx, si.wi, wo), mi.Color3f(0.0))

        def pdf(self, ctx, si, wo, active=True):
            ok = active & (mi.Frame3f.cos_theta(si.wi) > 0.0) & (mi.Frame3f.cos_theta(wo) > 0.0)
            return dr.select(ok, self._pdf(ctx, si.wi, wo), 0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def sample(self, ctx, si, sample1, sample2, active=True):
            has_d, has_g, pd = self._probs(ctx)
            wi = si.wi
            active = active & (mi.Frame3f.cos_theta(wi) > 0.0)
            pick_d = sample1 < pd
            wo_d = mi.warp.square_to_cosine_hemisphere(sample2)
            # Lobe around the mirror direction: cos(alpha) = u^(1/(n+1)).
            cos_a = dr.power(sample2.x, 1.0 / (self.n + 1.0))
            sin_a = dr.safe_sqrt(1.0 - cos_a * cos_a)
            s, c = dr.sincos(dr.two_pi * sample2.y)
            lobe = mi.Frame3f(mi.reflect(wi))
            wo_g = lobe.to_world(mi.Vector3f(sin_a * c, sin_a * s, cos_a))
            wo = dr.select(pick_d, wo_d, wo_g)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = wo
            bs.eta = 1.0
            bs.sampled_component = dr.select(pick_d, mi.UInt32(0), mi.UInt32(1))
            bs.sampled_type = dr.select(pick_d, mi.UInt32(+mi.BSDFFlags.DiffuseReflection),
                                        mi.UInt32(+mi.BSDFFlags.GlossyReflection))
            bs.pdf = self._pdf(ctx, wi, wo)
            ok = active & (mi.Frame3f.cos_theta(wo) > 0.0) & (bs.pdf > 0.0) & (has_d or has_g)
            value = self._value(ctx, wi, wo) / dr.select(ok, bs.pdf, 1.0)
            bs.pdf = dr.select(ok, bs.pdf, 0.0)
            return bs, dr.select(ok, value, mi.Color3f(0.0))

        def eval_diffuse_reflectance(self, si, active=True):
            return mi.Color3f(self.kd)

        def traverse(self, callback):
            callback.put("kd", self.kd, mi.ParamFlags.NonDifferentiable)
            callback.put("ks", self.ks, mi.ParamFlags.NonDifferentiable)
            callback.put("exponent", self.n, mi.ParamFlags.NonDifferentiable)

        def parameters_changed(self, keys):
            pass

        def to_string(self):
            return f"PhongBSDF[kd={self.kd}, ks={self.ks}, exponent={self.n}]"

    _classes[variant] = PhongBSDF
    return PhongBSDF
