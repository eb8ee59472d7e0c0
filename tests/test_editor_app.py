"""The editor's page actions, driven in Python (no browser): files, messages, play, render."""

import numpy as np
import pytest

from facerender.cli.edit import build
from facerender.files.scr import read_script

EDIT_DENSITY = 800


@pytest.fixture
def app(tmp_path):
    (tmp_path / "work").mkdir()
    a = build(workdirs=[tmp_path / "work"], port=0, density=EDIT_DENSITY)
    yield a
    a.stop()


def press(app, label):
    app.actions[label](None)


class TestZippers:
    def test_set_length_redraws(self, app):
        key = ("AU2", 0)
        v0, verts0 = app.mesh_version, app.face.vertices.copy()
        app.set_length(key, 0.2)
        assert app.mesh_version == v0 + 1
        assert not np.array_equal(app.face.vertices, verts0)
        np.testing.assert_allclose(app.markers[key].position, app.state.rig.marker(key, 0.2), atol=1e-6)
        assert app.sliders[key].value == pytest.approx(0.2)
        assert "AU2L 0.200" in app.pose_text.content
        press(app, "Reset zippers")
        np.testing.assert_array_equal(app.face.vertices, verts0)


class TestFiles:
    def test_record_save_load_script(self, app, tmp_path):
        app.set_length(("AU12", 0), 0.1)
        app.frames_in.value = 6
        press(app, "Record keyframe")
        app.set_length(("AU12", 0), 0.0)
        app.set_length(("AU1", 1), 0.15)
        app.frames_in.value = 4
        press(app, "Record keyframe")
        app.script_path.value = "take1.scr"
        press(app, "Save script")
        assert app.last_error is None
        path = tmp_path / "work" / "take1.scr"
        assert [s.num_frames for s in read_script(path, rig=app.state.rig).scenes] == [6, 4]
        assert "+4 frames: AU1R 0.150" in app.keys_text.content
        frames = app.state.keyframes.frames()
        press(app, "Delete last keyframe")
        press(app, "Load script")
        assert app.state.keyframes.frames() == frames
        assert app.scrub.max == len(frames) - 1

    @pytest.mark.parametrize("text", ["../outside.scr", "/etc/x.scr", "", "take.txt", "missing.scr"])
    def test_bad_paths_become_messages(self, app, text):
        app.script_path.value = text
        press(app, "Load script")
        assert app.last_error and app.messages
        assert app.server.get_port() == app.port  # still serving

    def test_a_jumping_script_loads_with_a_note(self, app, tmp_path):
        (tmp_path / "work" / "jump.scr").write_text("1\n4\n1\n0 AU1 0.1 0.05\n")  # starts at 0.1, not 0
        app.script_path.value = "jump.scr"
        press(app, "Load script")
        assert app.last_error is None
        assert app.messages[-1].startswith("note:") and "jump" in app.messages[-1]
        assert app.state.keyframes.keys[0].pose[("AU1", 0)] == pytest.approx(0.15)

    def test_malformed_script_names_file_and_line(self, app, tmp_path):
        (tmp_path / "work" / "bad.scr").write_text("1\n10\n1\n0 AU1 zero 0.1\n")
        app.script_path.value = "bad.scr"
        press(app, "Load script")
        assert "bad.scr:4" in app.last_error
        assert "bad.scr:4" in app.status.content

    def test_malformed_mask(self, app, tmp_path):
        (tmp_path / "work" / "bad.spl").write_text("not a mask\n")
        app.mask_path.value = "bad.spl"
        press(app, "Load mask")
        assert "bad.spl" in app.last_error

    def test_save_and_load_mask(self, app, tmp_path):
        m = app.state.molder
        m.begin_drag((3, 4), app.camera.forward())
        o = app.camera.position()
        m.drag(o, m.rest[3, 4] + np.array([0.0, 0.0, 0.05]) - o)
        m.end_drag()
        molded = m.rest.copy()
        app.mask_path.value = "molded.spl"
        press(app, "Save mask")
        assert (tmp_path / "work" / "molded.spl").is_file()
        press(app, "Undo")
        assert np.array_equal(m.rest, app.state.rig.mask.control_points)
        press(app, "Load mask")
        np.testing.assert_array_equal(m.rest, molded)
        press(app, "Undo")  # loading is a step too
        assert np.array_equal(m.rest, app.state.rig.mask.control_points)

    def test_nothing_to_save(self, app):
        press(app, "Save script")
        assert "no keyframes" in app.last_error


class TestPlay:
    def test_play_ends_on_the_last_frame(self, app):
        app.set_length(("AU4", 0), 0.1)
        app.frames_in.value = 5
        press(app, "Record keyframe")
        app.reset_zippers()
        app.fps_in.value = 120
        press(app, "Play")
        app._player[1].join(timeout=10)
        assert app.state.zippers.lengths[("AU4", 0)] == pytest.approx(0.1)
        assert app.scrub.value == 5
        app.show_frame(0)
        assert app.state.zippers.lengths[("AU4", 0)] == 0.0


class TestMolderMode:
    def test_mode_shows_the_grid_and_hides_the_markers(self, app):
        app.set_molder_mode(True)
        assert app.grid.visible and app.points.visible
        assert not any(m.visible for m in app.markers.values())
        rc = app._pick(app.camera.position(), app.camera.forward())
        assert app.selected.visible and rc == app.state.molder.selected
        app.set_molder_mode(False)
        assert not app.grid.visible and all(m.visible for m in app.markers.values())

    def test_undo_with_nothing_says_so(self, app):
        press(app, "Undo")
        assert "nothing to undo" in app.messages[-1]


class TestCamera:
    def test_set_camera_moves_pages_and_sliders(self, app):
        cam = app.home.moved(theta=30.0, phi=-10.0, rho=3.5)
        app.set_camera(cam)
        assert (app.rho.value, app.theta.value, app.phi.value) == (3.5, 30.0, -10.0)
        np.testing.assert_allclose(app.server.initial_camera.position, cam.position())

    def test_orbit_in_the_page_shows_sphere_coordinates(self, app):
        from types import SimpleNamespace

        app._camera_set_at = 0.0  # no slider is driving
        target = np.array([0.0, 0.0, -0.2])
        moved = app.home.moved(theta=-45.0, phi=20.0, rho=4.0, target=tuple(target))
        app._camera_moved(SimpleNamespace(position=moved.position(), look_at=target))
        assert (app.rho.value, app.theta.value, app.phi.value) == pytest.approx((4.0, -45.0, 20.0))

    def test_front_view_sits_on_the_sphere(self, app):
        app.rho.value, app.theta.value = 2.0, 40.0
        press(app, "Front view")
        assert app.camera == app.home
        assert app.theta.value == 0.0


@pytest.mark.slow
def test_render_still_writes_exr_and_shows_it(app, tmp_path):
    app.set_length(("AU12", 0), 0.2)
    app.exr_path.value = "smile.exr"
    app.spp_in.value = 4
    press(app, "Render still")
    app._render_thread.join(timeout=120)
    assert app.last_error is None, app.last_error
    assert (tmp_path / "work" / "smile.exr").stat().st_size > 0
    assert app.still.visible and app.still.image.shape == (240, 320, 3)
    assert app.still.image.std() > 1.0  # a picture, not a flat grey


def test_no_public_share_tunnel(app):
    assert app.server.request_share_url() is None


class TestCommand:
    def test_serves_on_localhost_until_interrupted(self, tmp_path):
        import signal
        import subprocess
        import sys
        import time
        import urllib.request

        proc = subprocess.Popen(
            [sys.executable, "-m", "facerender", "edit", "--no-browser", "--port", "0", "--density", "500",
             "--workdir", str(tmp_path)],
            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
        )
        try:
            line = ""
            t0 = time.time()
            while "serving" not in line and time.time() - t0 < 60:
                line = proc.stderr.readline()
            assert "serving http://127.0.0.1:" in line
            url = line.split("serving ")[1].split()[0]
            with urllib.request.urlopen(url, timeout=10) as r:
                assert r.status == 200 and b"<html" in r.read().lower()
        finally:
            proc.send_signal(signal.SIGINT)
            rc = proc.wait(timeout=20)
        assert rc == 130

    @pytest.mark.parametrize("argv,message", [
        (["--workdir", "/no/such/folder"], "not an existing folder"),
        (["--port", "70000"], "--port"),
        (["--density", "10"], "--density"),
    ])
    def test_bad_options_exit_2(self, argv, message, capsys):
        from facerender.cli import main

        assert main(["edit", "--no-browser", *argv]) == 2
        assert message in capsys.readouterr().err
