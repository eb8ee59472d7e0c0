"""The ``sss`` skin (facerender.render.sss): the skin as a closed shell around Jensen et
al.'s skin1 medium, rendered with volpath; finite; light crosses its thin rims (the
border, the openings) where the opaque film skin lets none through."""

import numpy as np
import pytest

from facerender.errors import InputError
from tolerances import SSS_BACKLIT_GAIN

BACKLIT = "tests/data/scenes/backlit.toml"


@pytest.fixture(scope="module")
def face(mitsuba_variant):
    from facerender.face import Face
    from facerender.files.rig import load_rig

    return Face(load_rig(), density=3000)


def renderer(face, **kw):
    from facerender.render.renderer import FaceRenderer
    from facerender.render.settings import RenderSettings

    base = dict(width=48, height=48, spp=16, seed=5, rfilter="box")
    return FaceRenderer(face, RenderSettings(**{**base, **kw}))


def test_coefficients_are_jensens_in_mask_units():
    from facerender.render.sss import MEDIA, medium_coefficients, medium_dict

    sigma_t, albedo = medium_coefficients("skin1", 94.0)
    s, a = (np.array(v) for v in MEDIA["skin1"])
    np.testing.assert_allclose(sigma_t / 94.0, s + a)  # 1/mm -> 1/mask unit
    np.testing.assert_allclose(albedo * (s + a), s)
    d = medium_dict("skin2", 94.0)
    np.testing.assert_allclose(np.array(d["sigma_t"]["value"]) * d["scale"], medium_coefficients("skin2", 94.0)[0])


@pytest.mark.slow
class TestSSSRender:
    def test_backlit_rims_glow(self, face):
        """Lit only from behind, the film skin's front is dark; the sss skin's rims (the
        border and the openings, where the shell is one wall thick) let the light through."""
        from faces import mask_alone
        from facerender.render.frame import render_frame

        # the mask alone: with the head its border is no rim (the head's shell continues it)
        face = mask_alone(face)
        images = {}
        for sss in (False, True):
            r = renderer(face, scene=BACKLIT, sss=sss)
            images[sss] = render_frame(r, [face.pose(None)]).rgba
            assert np.isfinite(images[sss]).all() and images[sss].min() >= 0
        film, sss = (images[k][..., :3].mean(-1) for k in (False, True))
        print(f"backlit: sss {sss.sum():.4f}, film {film.sum():.4f}")
        assert sss.sum() > SSS_BACKLIT_GAIN * film.sum()

    def test_volpath_mattes_and_denoise(self, face):
        """The sss look swaps the integrator for volpath; the aov pass, Cryptomatte and
        OIDN run on it as on the film look."""
        from facerender.render.frame import render_frame
        from facerender.render.sss import SSS_MAX_DEPTH

        r = renderer(face, scene="studio", sss=True, spp=4, aov_spp=4, denoise=True,
                     aovs=("depth", "normal", "albedo", "cryptomatte"))
        integrator = r.scene.integrator()
        assert str(integrator).startswith("Volumetric") and f"max_depth = {SSS_MAX_DEPTH}" in str(integrator)
        assert r.look.skin == "sss" and "skin" in r.look.shells
        f = render_frame(r, [face.pose("12")])
        assert np.isfinite(f.rgba).all() and f.attrs["denoised"] == "oidn"
        assert {"raw", "depth", "normal", "albedo", "CryptoObject00"} <= set(f.layers)
        # the shell's mesh is the skin's shell: twice the vertices plus the walls'
        skin = r.face.shape(None)["skin"]
        top = r.look.shells.topology["skin"]
        assert r.meshes.meshes[0].vertex_count == 2 * len(skin.positions) + 2 * len(top.rim)

    def test_pose_with_sss(self, tmp_path, mitsuba_variant):
        from facerender.cli import main
        from facerender.render.exr import read_exr

        out = tmp_path / "s.exr"
        assert main(["pose", "12", "--scene", "facs", "--res", "16x16", "--spp", "1", "--density", "3000", "--sss",
                     "--out", str(out)]) == 0
        rgba, attrs, _ = read_exr(out)
        assert attrs["skin"] == "sss" and attrs["shellThickness"] == pytest.approx(2.0 / 94.0, rel=1e-6)
        assert np.isfinite(rgba).all()

    def test_the_scene_may_pick_it(self, face, tmp_path):
        from facerender.render.scene import load_scene

        text = open(BACKLIT).read().replace('material = "film"', 'material = "sss"\nthickness_mm = 1.5')
        (tmp_path / "s.toml").write_text(text)
        r = renderer(face, scene=str(tmp_path / "s.toml"), width=16, height=16, spp=1)
        assert r.look.skin == "sss" and r.look.shells.thickness == pytest.approx(1.5 / 94.0)
        bad = tmp_path / "bad.toml"
        bad.write_text(text.replace("thickness_mm = 1.5", "thickness_mm = 0"))
        with pytest.raises(InputError, match="thickness_mm"):
            load_scene(str(bad))
        bad.write_text(text.replace("thickness_mm = 1.5", 'medium = "skin9"'))
        with pytest.raises(InputError, match="medium"):
            load_scene(str(bad))
