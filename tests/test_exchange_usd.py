"""USD export of a toy asset: usdchecker's validators, UsdSkel blendshapes with
in-betweens, per-frame time samples, textures in a .usdz."""

import numpy as np
import pytest

from exchange_readers import usd_points, usd_stage, usdskel_points
from exchange_toy import ZIPPERS, toy_asset, toy_shape
from facerender.errors import InputError
from facerender.exchange.blendshapes import LEVELS, blend_points
from facerender.exchange.usd import write_usd
from facerender.exchange.validate import check_usd
from tolerances import BLEND_READBACK_ATOL, EXPORT_ROUNDTRIP_ATOL

pytest.importorskip("pxr")

FRAMES = 7


@pytest.fixture(scope="module")
def animated(tmp_path_factory):
    asset = toy_asset(frames=FRAMES)
    return asset, write_usd(tmp_path_factory.mktemp("usd") / "toy.usda", asset)


class TestWriteUsd:
    @pytest.mark.parametrize("suffix", [".usda", ".usdc", ".usdz"])
    def test_passes_usdchecker(self, tmp_path, suffix):
        path = write_usd(tmp_path / f"toy{suffix}", toy_asset(frames=3, textured=True))
        errors = [f for f in check_usd(path) if f.severity == "error"]
        assert errors == []

    def test_checker_finds_a_broken_stage(self, tmp_path):
        # the checker is live: a stage without defaultPrim or upAxis fails it
        bad = tmp_path / "bad.usda"
        bad.write_text('#usda 1.0\ndef Mesh "m" {}\n')
        assert {f.code for f in check_usd(bad) if f.severity == "error"} >= {"MissingDefaultPrim"}

    def test_blendshapes_named_after_zippers_with_inbetweens(self, animated):
        from pxr import UsdSkel

        _, path = animated
        stage = usd_stage(path)
        mesh = stage.GetPrimAtPath("/Face/grid")
        assert list(UsdSkel.BindingAPI(mesh).GetBlendShapesAttr().Get()) == list(ZIPPERS)
        for name in ZIPPERS:
            shape = UsdSkel.BlendShape(stage.GetPrimAtPath(f"/Face/grid/{name}"))
            weights = sorted(i.GetWeight() for i in shape.GetInbetweens())
            assert np.allclose(weights, LEVELS[:-1])
        # the still card is moved by no zipper: no blendshapes on it
        assert not UsdSkel.BindingAPI(stage.GetPrimAtPath("/Face/card")).GetBlendShapesAttr().HasAuthoredValue()

    def test_one_time_sample_per_frame(self, animated):
        from pxr import UsdGeom, UsdSkel

        asset, path = animated
        stage = usd_stage(path)
        assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0, FRAMES - 1)
        assert stage.GetTimeCodesPerSecond() == asset.animation.fps
        points = UsdGeom.Mesh(stage.GetPrimAtPath("/Face/grid")).GetPointsAttr()
        assert points.GetTimeSamples() == list(range(FRAMES))
        weights = UsdSkel.Animation(stage.GetPrimAtPath("/Face/Anim")).GetBlendShapeWeightsAttr()
        assert weights.GetTimeSamples() == list(range(FRAMES))

    def test_exact_points_read_back(self, animated):
        asset, path = animated
        stage = usd_stage(path, "exact")
        for k in range(FRAMES):
            t = {z: float(asset.animation.weights[z][k]) for z in ZIPPERS}
            assert np.abs(usd_points(stage, "grid", k) - toy_shape(t)[0]).max() < EXPORT_ROUNDTRIP_ATOL

    def test_usdskel_blend_equals_ours_and_the_rig_at_levels(self, animated):
        asset, path = animated
        stage = usd_stage(path, "blendshapes")
        shapes = asset.shapes_of("grid")
        for k in range(FRAMES):
            w = {z: float(asset.animation.weights[z][k]) for z in ZIPPERS}
            ours = blend_points(asset.part("grid").positions, shapes, w)
            assert np.abs(usdskel_points(stage, "grid", k) - ours).max() < BLEND_READBACK_ATOL
        # at an A-E level a lone zipper's blend is the rig's shape itself
        for level in LEVELS:
            ours = blend_points(asset.part("grid").positions, shapes, {"ZA": level})
            assert np.abs(ours - toy_shape({"ZA": level})[0]).max() < BLEND_READBACK_ATOL

    def test_still_pose(self, tmp_path):
        still = {"ZA": 0.4}
        path = write_usd(tmp_path / "still.usdc", toy_asset(still=still))
        exact = usd_points(usd_stage(path, "exact"), "grid")
        assert np.abs(exact - toy_shape(still)[0]).max() < EXPORT_ROUNDTRIP_ATOL
        rest = usd_points(usd_stage(path, "blendshapes"), "grid")
        assert np.abs(rest - toy_shape({})[0]).max() < EXPORT_ROUNDTRIP_ATOL

    def test_usdz_carries_its_textures(self, tmp_path):
        import zipfile

        path = write_usd(tmp_path / "toy.usdz", toy_asset(textured=True))
        names = zipfile.ZipFile(path).namelist()
        assert names[0].endswith(".usdc") and {"toy_textures/skin_base.png", "toy_textures/skin_normal.png"} <= set(names)
        assert [p.name for p in tmp_path.iterdir()] == ["toy.usdz"]  # nothing else left behind

    def test_bad_suffix(self, tmp_path):
        with pytest.raises(InputError, match="usda"):
            write_usd(tmp_path / "toy.usd_", toy_asset())
