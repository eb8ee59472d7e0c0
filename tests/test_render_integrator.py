"""``facepath``: the same expectation as Mitsuba's ``path``, less noise, emitters seen as they are.

Tiny renders (32x32) of the studio look on the stand-in rig's real mask (a 3,000-vertex
skin), compared with ``path`` on the same loaded objects.
"""

import numpy as np
import pytest

import facerender.render  # noqa: F401  (configure_llvm before mitsuba)
from render_standin import standin
from tolerances import INTEGRATOR_BLOCK_RTOL, INTEGRATOR_MEAN_RTOL, INTEGRATOR_NOISE_GAIN, INTEGRATOR_SAME_RTOL

pytestmark = pytest.mark.slow

RES = 32


@pytest.fixture(scope="module")
def studio(mitsuba_variant):
    """(mitsuba, a function kind, depth -> loaded studio scene with that integrator)."""
    if not mitsuba_variant.startswith("llvm_"):
        pytest.skip("facepath runs in JIT variants only (no libLLVM >= 16 here)")
    import mitsuba as mi

    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    face = standin()
    r = FaceRenderer(face, RenderSettings(width=RES, height=RES, spp=16))

    def scene(kind, depth=6):
        d, _ = r.scene_dict(face.shape(None))
        d["integrator"] = {"type": kind, "max_depth": depth}
        return mi.load_dict(d, parallel=False, optimize=False)

    return mi, scene


def _render(mi, scene, spp, seed):
    return np.array(mi.render(scene, spp=spp, seed=seed), np.float64)[..., :3]


def _blocks(img, n=8):
    h, w, _ = img.shape
    return img.reshape(h // n, n, w // n, n, 3).mean(axis=(1, 3))


class TestExpectation:
    @pytest.mark.parametrize("depth", [2, 6])  # direct light only (all lights); and the later bounces
    def test_same_image_as_path(self, studio, depth):
        mi, scene = studio
        a = _render(mi, scene("facepath", depth), 512, 1)
        b = _render(mi, scene("path", depth), 512, 2)
        assert abs(a.mean() / b.mean() - 1) < INTEGRATOR_MEAN_RTOL
        # 8x8-pixel blocks: a light missed or weighted twice (>= 5 % of a block's light
        # here) shows; the noise of a block mean at 512 spp is a few tenths of a percent.
        ba, bb = _blocks(a), _blocks(b)
        lit = bb.mean(-1) > 0.1 * bb.mean()
        rel = np.abs(ba - bb).mean(-1)[lit] / bb.mean(-1)[lit]
        assert rel.max() < INTEGRATOR_BLOCK_RTOL, rel.max()


    @pytest.mark.parametrize("depth", [2, 3])
    def test_one_light_is_path_sample_for_sample(self, studio, depth):
        """With one light, "every light" is path's one light: the same random numbers give
        the same pixels. A big light just above a diffuse floor, so the BSDF sample's MIS
        weight matters."""
        mi, _ = studio
        T = mi.ScalarTransform4f

        def scene(kind):
            return mi.load_dict({
                "type": "scene", "integrator": {"type": kind, "max_depth": depth},
                "sensor": {"type": "perspective", "fov": 50.0,
                           "to_world": T().look_at(origin=[0, -3, 0.25], target=[0, 0, 0], up=[0, 0, 1]),
                           "film": {"type": "hdrfilm", "width": RES, "height": RES, "rfilter": {"type": "box"}}},
                "floor": {"type": "rectangle", "to_world": T().scale(2.0),
                          "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.5}}},
                "light": {"type": "rectangle", "to_world": T().translate([0, 0, 0.4]) @ T().rotate([1, 0, 0], 180),
                          "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 1.0}}},
            }, parallel=False, optimize=False)

        a = _render(mi, scene("facepath"), 16, 3)
        b = _render(mi, scene("path"), 16, 3)
        assert a.mean() > 0.01
        np.testing.assert_allclose(a, b, rtol=INTEGRATOR_SAME_RTOL, atol=INTEGRATOR_SAME_RTOL * b.max())


    @pytest.mark.parametrize("env_weight", [0.0, 1.0])
    def test_an_environment_sampled_or_left_to_the_bsdf(self, studio, env_weight):
        """An environment with a sampling weight is sampled at the first hit (MIS with the
        BSDF sample), one of weight 0 only by the BSDF sample: either way path's image."""
        mi, _ = studio
        T = mi.ScalarTransform4f

        def scene(kind):
            return mi.load_dict({
                "type": "scene", "integrator": {"type": kind, "max_depth": 3},
                "sensor": {"type": "perspective", "fov": 50.0,
                           "to_world": T().look_at(origin=[0, -3, 1.5], target=[0, 0, 0], up=[0, 0, 1]),
                           "film": {"type": "hdrfilm", "width": RES, "height": RES, "rfilter": {"type": "box"}}},
                "floor": {"type": "rectangle", "to_world": T().scale(2.0),
                          "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.5}}},
                "sky": {"type": "constant", "radiance": {"type": "rgb", "value": 0.3}, "sampling_weight": env_weight},
                "light": {"type": "rectangle", "to_world": T().translate([0.5, 0, 1.0]) @ T().scale(0.3) @
                          T().rotate([1, 0, 0], 180),
                          "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 5.0}}},
            }, parallel=False, optimize=False)

        a = _render(mi, scene("facepath"), 512, 1)
        b = _render(mi, scene("path"), 512, 2)
        assert abs(a.mean() / b.mean() - 1) < INTEGRATOR_MEAN_RTOL
        ba, bb = _blocks(a), _blocks(b)
        assert (np.abs(ba - bb).mean(-1) / bb.mean(-1)).max() < INTEGRATOR_BLOCK_RTOL


class TestNoise:
    def test_less_noise_than_path_at_equal_spp(self, studio):
        mi, scene = studio

        def noise(kind):
            sc = scene(kind)
            imgs = np.stack([_render(mi, sc, 16, 10 + s) for s in range(4)])
            return float(np.sqrt(imgs.var(axis=0, ddof=1).mean()) / imgs.mean())

        assert noise("path") > INTEGRATOR_NOISE_GAIN * noise("facepath")


class TestEmitters:
    def test_an_area_light_seen_directly_is_its_radiance(self, studio):
        mi, _ = studio
        radiance = [2.0, 1.0, 0.5]
        sc = mi.load_dict({
            "type": "scene", "integrator": {"type": "facepath", "max_depth": 1},
            "sensor": {"type": "perspective", "fov": 20.0,
                       "to_world": mi.ScalarTransform4f().look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0]),
                       "film": {"type": "hdrfilm", "width": 8, "height": 8, "rfilter": {"type": "box"}}},
            "light": {"type": "rectangle", "emitter": {"type": "area", "radiance": {"type": "rgb", "value": radiance}}},
        })
        img = np.array(mi.render(sc, spp=4))
        np.testing.assert_allclose(img[..., :3], np.broadcast_to(radiance, (8, 8, 3)), rtol=1e-6)

    def test_bad_parameters(self, studio):
        mi, _ = studio
        with pytest.raises(Exception, match="max_depth"):
            mi.load_dict({"type": "facepath", "max_depth": 0})

    def test_scalar_variants_keep_path(self):
        from facerender.render.integrator import integrator_dict

        assert integrator_dict(6, variant="scalar_rgb")["type"] == "path"
        assert integrator_dict(6, variant="llvm_ad_rgb")["type"] == "facepath"
