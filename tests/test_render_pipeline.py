"""The render pipeline: a face in frame, EXR metadata, bit-identical reruns, resume.

Renders are tiny (32-48 pixels, 2-4 spp) on the stand-in rig (tests/render_standin.py:
the real default mask, one fake AU), so the file stays well under a minute.
"""

import os
import time

import numpy as np
import pytest

from facerender.atomic import temp_name
from facerender.cli.options import parse_frames, parse_res
from facerender.errors import InputError
from facerender.jobs import render_frames
from facerender.render import cache
from facerender.render.exr import read_exr, read_header, REC709_CHROMATICITIES
from facerender.render.renderer import FaceRenderer
from facerender.render.settings import RenderSettings
from facerender.render.still import render_still
from render_standin import MIN_FACE_RADIANCE, ZIPMAX, poses, standin

pytestmark = pytest.mark.slow

TINY = dict(width=40, height=40, spp=4, seed=7, rfilter="box")

OPEN_SCENE = """
name = "open"
[camera]
framing = "fit"
direction = [0.0, 1.0, 0.0]
fov = 30.0
margin = 1.1
[[light]]
name = "key"
position = [1.5, -2.5, 2.5]
size = [3.0, 3.0]
radiance = [3.0, 3.0, 3.0]
"""


@pytest.fixture(scope="module")
def face(mitsuba_variant):
    return standin()


@pytest.fixture()
def open_scene(tmp_path):
    p = tmp_path / "open.toml"
    p.write_text(OPEN_SCENE)
    return str(p)


class TestFraming:
    def test_face_in_frame_and_lit(self, face, open_scene):
        # the mask alone: the head's neck runs out of every frame, by design
        from faces import mask_alone

        face = mask_alone(face)
        r = FaceRenderer(face, RenderSettings(scene=open_scene, **TINY))
        rgba, _, _ = r.render_pose(poses()[2])
        alpha = rgba[..., 3]
        assert np.isfinite(rgba).all()
        assert (alpha > 0.5).mean() > 0.25, "the face should fill a good part of the frame"
        border = np.concatenate([alpha[0], alpha[-1], alpha[:, 0], alpha[:, -1]])
        assert border.max() < 0.5, "the face is cut off by the frame"
        face = rgba[alpha > 0.99][:, :3]
        assert face.mean() > MIN_FACE_RADIANCE

    @pytest.mark.parametrize("scene", ["studio", "facs", "thesis", "three_quarter", "profile"])
    def test_bundled_looks_render(self, face, scene):
        r = FaceRenderer(face, RenderSettings(scene=scene, **TINY))
        rgba, _, _ = r.render_pose(poses()[1])
        h, w = rgba.shape[:2]
        centre = rgba[h // 3: 2 * h // 3, w // 3: 2 * w // 3, :3]
        assert np.isfinite(rgba).all() and centre.mean() > MIN_FACE_RADIANCE

    def test_pose_moves_the_mesh_in_place(self, face, open_scene):
        r = FaceRenderer(face, RenderSettings(scene=open_scene, **TINY))
        a, _, _ = r.render_pose(poses()[0])
        b, _, _ = r.render_pose(poses()[-1])
        c, _, _ = r.render_pose(poses()[0])
        assert not np.array_equal(a, b)
        assert np.array_equal(a, c), "same pose, same scene, same seed: same pixels"


class TestStill:
    def test_bit_identical_across_renderers(self, face, tmp_path):
        pose = {("AU99", 0): 0.1}
        s = RenderSettings(width=32, height=32, spp=4, seed=3)
        a = render_still(face, pose, tmp_path / "a.exr", s)
        cache.clear()
        b = render_still(face, pose, tmp_path / "b.png", s)
        assert np.array_equal(a, b)
        assert (tmp_path / "b.png").stat().st_size > 0
        rgba, header, _ = read_exr(tmp_path / "a.exr")
        assert np.array_equal(rgba, a)
        assert header["zipper.AU99.0"] == pytest.approx(0.1)

    def test_camera_override(self, face):
        pose = {}
        s = RenderSettings(width=32, height=32, spp=2)
        a = render_still(face, pose, settings=s)
        b = render_still(face, pose, settings=s, camera=((2.0, -5.0, 0.0), (0, 0, -0.2), (0, 0, 1), 25.0))
        c = render_still(face, pose, settings=s)
        assert not np.array_equal(a, b)
        assert np.array_equal(a, c), "dropping the override goes back to the scene's framing"

    def test_bad_pose_and_path(self, face, tmp_path):
        s = RenderSettings(width=16, height=16, spp=1)
        with pytest.raises(InputError):
            render_still(face, {("AU99", 0): 5.0}, settings=s)
        with pytest.raises(InputError, match=".exr or .png"):
            render_still(face, {}, tmp_path / "x.jpg", s)


class TestSequence:
    def test_exr_headers_layers_previews(self, face, tmp_path):
        s = RenderSettings(scene="facs", aovs=("depth", "normal", "albedo"), aov_spp=1, **TINY)
        res = render_frames(face, poses(3), tmp_path, settings=s, script="t.scr", progress=False)
        assert res.rendered == [0, 1, 2]
        rgba, h, layers = read_exr(tmp_path / "frame_0002.exr")
        assert rgba.shape == (40, 40, 4) and rgba.dtype == np.float32
        assert h["frame"] == 2 and h["script"] == "t.scr"
        assert h["zipper.AU99.0"] == pytest.approx(ZIPMAX) and h["zipper.AU99.1"] == 0.0
        assert h["variant"] == res.variant and h["spp"] == 4 and h["seed"] == 7
        assert np.allclose(h["chromaticities"], REC709_CHROMATICITIES)
        assert len(h["settingsHash"]) == 16
        assert layers["depth"].shape == (40, 40, 1) and layers["normal"].shape == (40, 40, 3)
        assert layers["albedo"].shape == (40, 40, 3) and layers["depth"].max() > 0
        for name in ("preview/frame_0000.png", "preview/frame_0002.png", "contact_sheet.png", "preview.mp4"):
            assert (tmp_path / name).stat().st_size > 0, name
        import imageio_ffmpeg

        reader = imageio_ffmpeg.read_frames(str(tmp_path / "preview.mp4"))
        assert next(reader)["size"] == (40, 40)
        assert sum(1 for _ in reader) == 3  # streamed while rendering: every frame, in order

    def test_rerun_is_bit_identical(self, face, tmp_path):
        s = RenderSettings(scene="studio", **TINY)
        for d in ("a", "b"):
            render_frames(face, poses(2), tmp_path / d, settings=s, previews=False, progress=False)
        for k in (0, 1):
            a, _, _ = read_exr(tmp_path / "a" / f"frame_{k:04d}.exr")
            b, _, _ = read_exr(tmp_path / "b" / f"frame_{k:04d}.exr")
            assert np.array_equal(a, b)

    def test_interrupted_then_resumed(self, face, tmp_path):
        s = RenderSettings(scene="facs", **TINY)
        seq = poses(5)

        def crash_after_1(k):
            if k == 1:
                raise KeyboardInterrupt

        with pytest.raises(KeyboardInterrupt):
            render_frames(face, seq, tmp_path, settings=s, previews=False, progress=False,
                          on_frame=crash_after_1)
        done = sorted(p.name for p in tmp_path.iterdir())
        assert done == ["frame_0000.exr", "frame_0001.exr"], done  # whole frames only, no temp files
        for name in done:
            read_exr(tmp_path / name)
        # What a kill mid-write leaves: a temp file, and (say, a foreign tool) a truncated frame.
        temp_name(tmp_path / "frame_0002.exr").write_bytes(b"\x76\x2f\x31\x01half")
        (tmp_path / "frame_0003.exr").write_bytes(b"\x76\x2f\x31\x01")
        before = {n: os.stat(tmp_path / n).st_mtime_ns for n in done}
        time.sleep(0.01)
        res = render_frames(face, seq, tmp_path, settings=s, previews=False, progress=False, resume=True)
        assert res.skipped == [0, 1] and res.rendered == [2, 3, 4]
        assert {n: os.stat(tmp_path / n).st_mtime_ns for n in done} == before
        assert sorted(p.name for p in tmp_path.iterdir()) == [f"frame_{k:04d}.exr" for k in range(5)]
        # Other settings: nothing is complete "for the same settings", all frames again.
        res = render_frames(face, seq, tmp_path, settings=RenderSettings(scene="facs", **{**TINY, "spp": 2}),
                            previews=False, progress=False, resume=True, frames=range(3, 5))
        assert res.skipped == [] and res.rendered == [3, 4]

    def test_meshes(self, face, tmp_path):
        res = render_frames(face, poses(2), tmp_path, fmt="obj", progress=False)
        assert res.rendered == [0, 1]
        text = (tmp_path / "frame_0001.obj").read_text()
        assert [line[2:] for line in text.splitlines() if line.startswith("o ")] == [p.name for p in face.parts]
        rest = face.shape(None)
        strands = [p.name for p in face.parts if hasattr(rest[p.name], "polylines")]  # brows, lashes: lines
        assert text.count("\nf ") == sum(len(rest[p.name].to_mesh().faces) for p in face.parts if p.name not in strands)
        assert text.count("\nl ") == sum(len(rest[n].polylines()) for n in strands) > 0


class TestOptions:
    def test_res(self):
        assert parse_res("640x480") == (640, 480)
        for bad in ("0x10", "10x", "axb", "-5x5"):
            with pytest.raises(InputError):
                parse_res(bad)

    def test_frames(self):
        assert parse_frames("2:4", 10) == range(2, 5)
        assert parse_frames("7:", 10) == range(7, 10)
        assert parse_frames(":1", 10) == range(0, 2)
        assert parse_frames("3", 10) == range(3, 4)
        for bad in ("9:3", "0:10", "x", "-1:2"):
            with pytest.raises(InputError):
                parse_frames(bad, 10)

    def test_settings(self):
        for bad in (dict(width=0), dict(spp=0), dict(seed=-1), dict(aovs=("beauty",)), dict(rfilter="tent")):
            with pytest.raises(InputError):
                RenderSettings(**bad)


class TestScalar:
    def test_scalar_variant_renders_with_the_stand_in(self, face, capsys):
        import mitsuba as mi

        from facerender.render import setup

        before = mi.variant()
        try:
            setup("scalar_rgb")
            r = FaceRenderer(face, RenderSettings(variant="scalar_rgb", **{**TINY, "width": 24, "height": 24}))
            rgba, _, _ = r.render_pose(poses()[1])
        finally:
            setup(before, quiet=True)
        assert np.isfinite(rgba).all() and rgba[..., :3].mean() > MIN_FACE_RADIANCE
        assert "roughplastic" in capsys.readouterr().err or r.variant == "scalar_rgb"


class TestPreview:
    def test_srgb_table_matches_colour(self):
        import warnings

        from facerender.color import to_srgb8

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import colour
        x = np.random.default_rng(1).random((64, 64, 4)).astype(np.float32) ** 3
        ref = np.round(colour.cctf_encoding(x[..., :3].astype(np.float64), function="sRGB") * 255)
        assert np.abs(to_srgb8(x).astype(int) - ref).max() <= 1
        assert to_srgb8(np.array([[[np.nan, np.inf, -1.0, 1.0]]], np.float32)).tolist() == [[[0, 255, 0]]]


class TestSampler:
    @pytest.mark.parametrize("spp", [1, 2, 12, 16, 32, 35, 128, 256])
    def test_sample_count_is_kept(self, face, spp):
        import mitsuba as mi

        from facerender.render.scene import sampler_dict

        assert mi.load_dict(sampler_dict(spp)).sample_count() == spp
