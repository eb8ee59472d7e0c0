"""``facerender render`` and ``facerender info`` from the command line's side."""

import numpy as np
import pytest

from facerender.cli import main
from facerender.paths import data_dir
from facerender.render.exr import read_exr

pytestmark = pytest.mark.slow

DEMO = data_dir() / "scripts" / "demo.scr"


def _one_error_line(capsys):
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1, err
    return err[0]


class TestBadOptions:
    @pytest.mark.parametrize("extra,expect", [
        (["--scene", "nosuchlook"], "no scene 'nosuchlook'"),
        (["--res", "0x10"], "at least 1 pixel"),
        (["--res", "big"], "WIDTHxHEIGHT"),
        (["--frames", "9:3"], "0 <= A <= B"),
        (["--spp", "0"], "--spp"),
        (["--aov", "depth,beauty"], "unknown AOV 'beauty'"),
        (["--variant", "no_such_variant"], "unknown variant"),
    ])
    def test_exit_2_with_one_message(self, tmp_path, capsys, extra, expect):
        script = tmp_path / "s.scr"
        script.write_text("not read: the options fail first\n")
        assert main(["render", str(script), "--out", str(tmp_path / "o"), *extra]) == 2
        line = _one_error_line(capsys)
        assert line.startswith("facerender render: ") and expect in line

    def test_missing_script(self, tmp_path, capsys):
        assert main(["render", str(tmp_path / "none.scr"), "--out", str(tmp_path / "o")]) == 2
        assert "script not found" in _one_error_line(capsys)

    def test_frames_past_the_end(self, tmp_path, capsys):
        assert main(["render", str(DEMO), "--out", str(tmp_path), "--frames", "0:5000", "--res", "8x8",
                     "--quiet"]) == 2
        assert "the script has" in capsys.readouterr().err


class TestRender:
    def test_demo_frames_end_to_end(self, tmp_path, capsys):
        rc = main(["render", str(DEMO), "--out", str(tmp_path), "--frames", "40:41", "--res", "32x24",
                   "--spp", "2", "--seed", "5", "--aov", "depth", "--quiet"])
        assert rc == 0, capsys.readouterr().err
        rgba, h, layers = read_exr(tmp_path / "frame_0041.exr")
        assert rgba.shape == (24, 32, 4) and np.isfinite(rgba).all()
        assert h["frame"] == 41 and h["seed"] == 5 and h["spp"] == 2 and h["script"].endswith("demo.scr")
        assert {k for k in h if k.startswith("zipper.")} >= {"zipper.AU1.0", "zipper.AU12.1"}
        assert "depth" in layers
        assert (tmp_path / "preview.mp4").stat().st_size > 0
        assert not (tmp_path / "frame_0000.exr").exists()

    def test_meshes(self, tmp_path, capsys):
        assert main(["render", str(DEMO), "--out", str(tmp_path), "--format", "ply", "--frames", "3",
                     "--quiet"]) == 0
        assert (tmp_path / "frame_0003.ply").stat().st_size > 0


def test_info(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    for word in ("facerender", "mitsuba", "variants", "chosen", "libLLVM", "rig", "scenes"):
        assert word in out
