"""glTF export of a toy asset: the Khronos glTF-Validator, targetNames, morph targets
that blend like UsdSkel's in-betweens, one animation sample per frame."""

import numpy as np
import pytest

from exchange_readers import Gltf
from exchange_toy import ZIPPERS, toy_asset, toy_shape
from facerender.errors import InputError
from facerender.exchange.blendshapes import LEVELS, blend_points, level_mix
from facerender.exchange.gltf import morph_weights, target_names, vertex_tangents, write_gltf
from facerender.exchange.validate import GltfValidatorMissing, check_gltf
from tolerances import BLEND_READBACK_ATOL, EXPORT_ROUNDTRIP_ATOL, LEVEL_MIX_ATOL

FRAMES = 7


def validate(path) -> dict:
    try:
        return check_gltf(path)
    except GltfValidatorMissing as exc:  # make test installs it; a bare pytest run may not have
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def animated(tmp_path_factory):
    asset = toy_asset(frames=FRAMES, textured=True)
    return asset, write_gltf(tmp_path_factory.mktemp("gltf") / "toy.glb", asset)


class TestLevelMix:
    def test_exact_at_levels_and_linear_between(self):
        for i, level in enumerate(LEVELS):
            assert np.allclose(level_mix(level), np.eye(len(LEVELS))[i], atol=LEVEL_MIX_ATOL)
        mid = (LEVELS[1] + LEVELS[2]) / 2
        assert np.allclose(level_mix(mid), [0, 0.5, 0.5, 0, 0], atol=LEVEL_MIX_ATOL)
        assert np.allclose(level_mix(LEVELS[0] / 4), [0.25, 0, 0, 0, 0], atol=LEVEL_MIX_ATOL)

    def test_sums_to_one_above_the_first_level(self):
        for t in np.linspace(LEVELS[0], 1.0, 37):
            assert abs(level_mix(t).sum() - 1.0) < LEVEL_MIX_ATOL

    def test_clamped(self):
        assert np.array_equal(level_mix(-1.0), np.zeros(5)) and np.array_equal(level_mix(2.0), level_mix(1.0))


class TestWriteGltf:
    @pytest.mark.parametrize("suffix", [".gltf", ".glb"])
    def test_passes_the_khronos_validator(self, tmp_path, suffix):
        path = write_gltf(tmp_path / f"toy{suffix}", toy_asset(frames=3, textured=True))
        report = validate(path)
        assert report["issues"]["numErrors"] == 0, report["issues"]["messages"]
        assert report["issues"]["numWarnings"] == 0, report["issues"]["messages"]
        assert report["info"]["animationCount"] == 1 and report["info"]["materialCount"] == 2

    def test_validator_finds_a_broken_file(self, tmp_path):
        bad = tmp_path / "bad.gltf"
        bad.write_text('{"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {"POSITION": 7}}]}]}')
        assert validate(bad)["issues"]["numErrors"] > 0

    def test_target_names_kept(self, animated):
        asset, path = animated
        names = Gltf(path).mesh("grid").extras["targetNames"]
        assert names == target_names(asset, "grid")
        assert names[:5] == ["ZA", "ZA_A", "ZA_B", "ZA_C", "ZA_D"] and names[5] == "ZB"
        assert Gltf(path).mesh("card").primitives[0].targets in (None, [])

    def test_rest_mesh_and_levels_read_back(self, animated):
        asset, path = animated
        g = Gltf(path)
        names = g.mesh("grid").extras["targetNames"]
        assert np.abs(g.morphed("grid", []) - toy_shape({})[0]).max() < EXPORT_ROUNDTRIP_ATOL
        for level, letter in zip(LEVELS, "ABCDE"):
            w = [1.0 if n == ("ZB" if letter == "E" else f"ZB_{letter}") else 0.0 for n in names]
            assert np.abs(g.morphed("grid", w) - toy_shape({"ZB": level})[0]).max() < EXPORT_ROUNDTRIP_ATOL

    def test_animation_one_sample_per_frame_blends_like_usdskel(self, animated):
        asset, path = animated
        g = Gltf(path)
        times, weights = g.sampler("grid")
        assert len(times) == FRAMES and np.allclose(np.diff(times), 1 / asset.animation.fps)
        shapes = asset.shapes_of("grid")
        for k in range(FRAMES):
            w = {z: float(asset.animation.weights[z][k]) for z in ZIPPERS}
            assert np.allclose(weights[k], morph_weights(asset, "grid", w))
            ours = blend_points(asset.part("grid").positions, shapes, w)
            assert np.abs(g.morphed("grid", weights[k]) - ours).max() < BLEND_READBACK_ATOL

    def test_materials_and_textures(self, animated):
        _, path = animated
        doc = Gltf(path).doc
        skin = next(m for m in doc.materials if m.name == "skin")
        assert skin.pbrMetallicRoughness.baseColorFactor[:3] == pytest.approx([0.6, 0.4, 0.3])
        assert skin.pbrMetallicRoughness.roughnessFactor == pytest.approx(0.5)
        assert skin.pbrMetallicRoughness.baseColorTexture is not None and skin.normalTexture is not None
        assert {i.mimeType for i in doc.images} == {"image/png"}

    def test_y_up_root(self, animated):
        _, path = animated
        root = Gltf(path).doc.nodes[0]
        # -90 degrees about x: the mask's z (up) becomes glTF's y (up)
        x, y, z, w = root.rotation
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        assert np.allclose(R @ [0, 0, 1], [0, 1, 0]) and np.allclose(R @ [0, -1, 0], [0, 0, 1])

    def test_tangents_follow_u_and_the_image_up(self):
        from exchange_toy import FACES, NORMALS, POSITIONS, UV

        t = vertex_tangents(POSITIONS, NORMALS, UV, FACES)
        # u runs along +x; v runs down the image, which is -z: the bitangent is +z
        assert np.allclose(t[:, :3], [1, 0, 0]) and np.all(t[:, 3] == 1.0)
        assert np.allclose(np.cross(NORMALS, t[:, :3]) * t[:, 3:], [0, 0, 1])

    def test_bad_suffix(self, tmp_path):
        with pytest.raises(InputError, match="gltf"):
            write_gltf(tmp_path / "toy.obj", toy_asset())
