"""The normalised modified Phong BSDF: sampling matches its pdf (chi2), albedo <= 1."""

import math

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.render.phong import bsdf_dict, check_albedo, phong_to_beckmann
from render_standin import ALBEDO_SLACK, CHI2_SIGNIFICANCE

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def mi():
    from facerender.render import setup
    from facerender.render.setup import libllvm

    if libllvm() is None:
        pytest.skip("no libLLVM >= 16: the Python BSDF runs in JIT variants only")
    import mitsuba

    setup("llvm_ad_rgb" if not (mitsuba.variant() or "").startswith("llvm_") else None, quiet=True)
    return mitsuba


def _unit(v):
    v = np.asarray(v, float)
    return (v / np.linalg.norm(v)).tolist()


class TestChi2:
    @pytest.mark.parametrize("kd,ks,n", [(0.5, 0.4, 1.0), (0.3, 0.6, 30.0), (0.05, 0.9, 120.0), (0.9, 0.0, 10.0)])
    @pytest.mark.parametrize("wi", [[0, 0, 1], [0.6, 0.0, 0.8], [0.899, 0.2, 0.39]])
    def test_sampling_matches_pdf(self, mi, kd, ks, n, wi):
        from mitsuba.chi2 import BSDFAdapter, ChiSquareTest, SphericalDomain

        d = {"type": "facephong", "kd": kd, "ks": ks, "exponent": n}
        sample, pdf = BSDFAdapter("facephong", d, wi=_unit(wi))
        # A sharp lobe needs a finer histogram and pdf quadrature, else the reference
        # integral itself is off (the trapezoid rule across the peak), not the sampler.
        res, ires = (101, 8) if n > 50 else (51, 4)
        test = ChiSquareTest(domain=SphericalDomain(), sample_func=sample, pdf_func=pdf, sample_dim=3,
                             sample_count=200_000, res=res, ires=ires)
        assert test.run(CHI2_SIGNIFICANCE), test.messages


class TestAlbedo:
    @pytest.mark.parametrize("n", [0.0, 5.0, 50.0, 500.0])
    @pytest.mark.parametrize("theta_deg", [0.0, 45.0, 80.0])
    def test_albedo_at_most_one(self, mi, n, theta_deg):
        import drjit as dr

        # kd + ks = 1, the most energy the BSDF may return: mean sample weight = albedo.
        bsdf = mi.load_dict({"type": "facephong", "kd": 0.3, "ks": 0.7, "exponent": n})
        count = 200_000
        t = math.radians(theta_deg)
        si = dr.zeros(mi.SurfaceInteraction3f, count)
        si.wi = mi.Vector3f(math.sin(t), 0.0, math.cos(t))
        rng = mi.PCG32(size=count)
        _, w = bsdf.sample(mi.BSDFContext(), si, rng.next_float32(), mi.Point2f(rng.next_float32(),
                                                                               rng.next_float32()))
        albedo = np.array(w).mean(axis=-1) if np.array(w).ndim > 1 else np.array(w).mean()
        assert np.all(np.asarray(albedo) <= 1.0 + ALBEDO_SLACK), albedo
        assert np.all(np.asarray(albedo) > 0.0)

    def test_kd_plus_ks_above_one_is_refused(self):
        with pytest.raises(InputError, match="kd \\+ ks"):
            check_albedo([0.6, 0.5, 0.5], 0.5, 10)

    def test_negative_is_refused(self):
        with pytest.raises(InputError):
            check_albedo(-0.1, 0.5, 10)

    def test_plugin_refuses_too_bright(self, mi):
        with pytest.raises(Exception, match="kd \\+ ks"):
            mi.load_dict({"type": "facephong", "kd": 0.8, "ks": 0.3, "exponent": 10.0})


class TestScalarFallback:
    def test_roughness_mapping(self):
        assert phong_to_beckmann(0.0) == pytest.approx(1.0)
        assert phong_to_beckmann(198.0) == pytest.approx(0.1)

    def test_scalar_variant_gets_roughplastic(self, capsys):
        d = bsdf_dict(0.5, 0.04, 18.0, variant="scalar_rgb")
        assert d["type"] == "roughplastic"
        assert d["alpha"] == pytest.approx(phong_to_beckmann(18.0))

    def test_jit_variant_gets_phong(self):
        assert bsdf_dict(0.5, 0.04, 18.0, variant="llvm_ad_rgb")["type"] == "facephong"
