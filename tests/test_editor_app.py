"""The editor's tabs and server, driven from Python: messages in, state and files out.

The page only forwards events; these tests send the same messages it sends (through
``EditorApp.handle``) and read what the editor answers. The server's checks (token,
Origin, Host) are tested with a real socket on loopback.
"""

import json

import numpy as np
import pytest

from facerender.cli.edit import build
from facerender.editor.protocol import unpack
from facerender.files.scr import read_script

EDIT_DENSITY = 800


@pytest.fixture
def app(tmp_path):
    (tmp_path / "work").mkdir()
    a = build(workdirs=[tmp_path / "work"], density=EDIT_DENSITY, serve=False)
    yield a
    a.stop()


def cam(app, w=800, h=600):
    c = app.view_tab.home
    return {"pos": c.position().tolist(), "target": list(c.target), "up": [0, 0, 1], "fov": c.fov, "w": w, "h": h}


def notes(app):
    return [json.loads(d) for s, d in app.sent if isinstance(d, str) and json.loads(d)["t"] == "note"]


def last_state(app):
    return [json.loads(d) for s, d in app.sent if s == "state"][-1]


class TestZippers:
    def test_typed_length_moves_the_face_and_undo_redo(self, app):
        st = app.state
        rest = st.mesh_hash()
        app.handle({"t": "set", "key": "AU2L", "value": "0.2", "field": "AU2L"})
        assert st.zippers.lengths[("AU2", 0)] == 0.2 and st.mesh_hash() != rest
        assert last_state(app)["lengths"]["AU2L"] == 0.2
        cp = [unpack(d) for s, d in app.sent if s == "cp"][-1][1]["cp"]
        np.testing.assert_allclose(cp, st.control_points().astype(np.float32))
        app.handle({"t": "undo"})
        assert st.zippers.lengths[("AU2", 0)] == 0.0 and st.mesh_hash() == rest
        app.handle({"t": "redo"})
        assert st.zippers.lengths[("AU2", 0)] == 0.2

    @pytest.mark.parametrize("value", ["0,05", "1e309", "", "nan", "-1"])
    def test_a_bad_number_is_refused_beside_its_box(self, app, value):
        app.handle({"t": "set", "key": "AU1L", "value": "0.1", "field": "AU1L"})
        app.handle({"t": "set", "key": "AU1L", "value": value, "field": "AU1L"})
        note = notes(app)[-1]
        assert note["level"] == "error" and note["field"] == "AU1L" and "AU1L" in note["text"]
        assert app.state.zippers.lengths[("AU1", 0)] == 0.1  # the pose as it was
        assert last_state(app)["lengths"]["AU1L"] == 0.1  # and the box shows it

    def test_mute_solo_mirror(self, app):
        st = app.state
        app.handle({"t": "set", "key": "AU12L", "value": 0.2})
        app.handle({"t": "mirror", "to": "R"})
        assert st.zippers.lengths[("AU12", 1)] == 0.2
        app.handle({"t": "mute", "au": "AU12", "on": True})
        assert st.shown_pose()[("AU12", 0)] == 0.0 and st.zippers.lengths[("AU12", 0)] == 0.2
        np.testing.assert_array_equal(st.control_points(), st.rig.control_points(st.rig.rest_pose()))

    def test_drag_picks_the_marker_under_the_press(self, app):
        from facerender.camera import Camera, project

        st = app.state
        c = cam(app)
        camera = Camera(tuple(c["pos"]), tuple(c["target"]), (0, 0, 1), c["fov"])
        key = ("AU12", 0)
        start = project(camera, app.drawing.marker_positions()[key], (800, 600))
        aim = project(camera, st.rig.marker(key, 0.15), (800, 600))
        app.handle({"t": "press", "cam": c, "px": start.tolist(), "move": (aim - start).tolist()})
        assert app.zippers_tab.grab.key == key
        app.handle({"t": "drag", "px": aim.tolist(), "seq": 1})
        app.handle({"t": "release"})
        assert st.zippers.lengths[key] == pytest.approx(0.15, abs=0.01)
        assert st.history.undo_stack[-1][0] == "AU12L"  # one undo step for the drag


class TestFiles:
    def test_keys_save_load_script(self, app, tmp_path):
        st = app.state
        app.handle({"t": "set", "key": "AU12L", "value": 0.1})
        app.handle({"t": "key_insert", "frame": 6})
        app.handle({"t": "set", "key": "AU12L", "value": 0.0})
        app.handle({"t": "set", "key": "AU1R", "value": 0.15})
        app.handle({"t": "key_append", "frames": 4})
        app.handle({"t": "key_move", "index": 0, "frame": 3})
        app.handle({"t": "script_save", "path": "take1.scr"})
        path = tmp_path / "work" / "take1.scr"
        assert [s.num_frames for s in read_script(path, rig=st.rig).scenes] == [3, 7]
        before = [st.keyframes.pose(k) for k in range(st.keyframes.n_frames)]
        app.handle({"t": "key_delete", "index": 1})
        app.handle({"t": "script_load", "path": "take1.scr"})
        assert [st.keyframes.pose(k) for k in range(st.keyframes.n_frames)] == before
        assert app.errors == []

    @pytest.mark.parametrize("text", ["../outside.scr", "/etc/x.scr", "", "take.txt", "missing.scr"])
    def test_bad_paths_become_messages(self, app, text):
        app.handle({"t": "script_load", "path": text, "field": "script_save-path"})
        assert notes(app)[-1]["level"] == "error" and notes(app)[-1]["field"] == "script_save-path"

    def test_a_huge_script_is_refused_and_changes_nothing(self, app, tmp_path):
        (tmp_path / "work" / "huge.scr").write_text("1\n1000000000000000\n1\n0 AU12 0 0.2\n")
        app.handle({"t": "key_insert", "frame": 5})
        app.handle({"t": "script_load", "path": "huge.scr"})
        assert notes(app)[-1]["level"] == "error" and "huge.scr" in notes(app)[-1]["text"]
        assert [k.frame for k in app.state.keyframes.keys] == [5]

    def test_malformed_script_names_file_and_line(self, app, tmp_path):
        (tmp_path / "work" / "bad.scr").write_text("1\n10\n1\n0 AU1 zero 0.1\n")
        app.handle({"t": "script_load", "path": "bad.scr"})
        assert "bad.scr:4" in notes(app)[-1]["text"]

    def test_save_and_load_mask(self, app, tmp_path):
        st = app.state
        c = cam(app)
        from facerender.camera import Camera, project

        camera = Camera(tuple(c["pos"]), tuple(c["target"]), (0, 0, 1), c["fov"])
        p = st.control_points()[3, 4]
        a, b = project(camera, [p, p + [0, 0, 0.05]], (800, 600))
        app.handle({"t": "mpress", "cam": c, "px": a.tolist()})
        app.handle({"t": "mdrag", "px": b.tolist(), "seq": 1})
        app.handle({"t": "mrelease"})
        molded = st.molder.rest.copy()
        assert not np.array_equal(molded, st.rig.mask.control_points)
        app.handle({"t": "mask_save", "path": "molded.spl"})
        app.handle({"t": "undo"})
        np.testing.assert_array_equal(st.molder.rest, st.rig.mask.control_points)
        app.handle({"t": "mask_load", "path": "molded.spl"})
        np.testing.assert_array_equal(st.molder.rest, molded)

    def test_pose_library_reapplies_exactly(self, app):
        st = app.state
        app.handle({"t": "set", "key": "AU12L", "value": 0.17})
        app.handle({"t": "set", "key": "AU4R", "value": 0.05})
        want = st.mesh_hash()
        app.handle({"t": "pose_save", "name": "wry"})
        app.handle({"t": "reset"})
        app.handle({"t": "pose_apply", "name": "wry"})
        assert st.mesh_hash() == want


class TestMessages:
    @pytest.mark.parametrize("msg", [
        {"t": "frame", "k": 10**15}, {"t": "key_insert", "frame": -1}, {"t": "play", "fps": 1e9, "loop": False},
        {"t": "render", "w": 10**6, "h": 10, "spp": 1, "path": "x.exr"}, {"t": "press", "cam": {"pos": [0, 0]}},
        {"t": "nosuch"}, {"t": "set", "key": "AU99L", "value": 0.1},
    ])
    def test_out_of_range_values_are_refused(self, app, msg):
        app.handle(msg)
        assert notes(app)[-1]["level"] == "error"
        assert app.errors == []  # refused as bad input, not a bug

    def test_a_bug_is_logged_and_reported(self, app, caplog):
        app.routes["boom"] = lambda m, c: 1 / 0
        app.handle({"t": "boom"})
        assert "ZeroDivisionError" in app.errors[0]
        assert "internal error" in notes(app)[-1]["text"]
        assert "editor bug" in caplog.text

    def test_render_estimate_and_limit(self, app):
        app.handle({"t": "estimate", "w": 320, "h": 240, "spp": 16})
        est = [json.loads(d) for s, d in app.sent if isinstance(d, str) and json.loads(d)["t"] == "estimate"][-1]
        assert 0 < est["seconds"] < 60
        app.handle({"t": "render", "w": 1280, "h": 960, "spp": 4096, "path": "big.exr"})
        assert "min" in notes(app)[-1]["text"] and "at most" in notes(app)[-1]["text"]


@pytest.mark.slow
def test_render_still_progress_cancel(app, tmp_path):
    app.handle({"t": "set", "key": "AU12L", "value": 0.2})
    app.handle({"t": "render", "w": 64, "h": 48, "spp": 4, "path": "smile.exr", "cam": cam(app, 64, 48)})
    app.render_tab.thread.join(timeout=180)
    assert app.errors == []
    assert (tmp_path / "work" / "smile.exr").stat().st_size > 0
    sent = [json.loads(d) for s, d in app.sent if isinstance(d, str)]
    assert [m["done"] for m in sent if m["t"] == "progress"] == [1, 2, 3, 4]
    assert any(m["t"] == "still" for m in sent)
    # Cancel: the render stops after the pass under way and writes nothing.
    app.handle({"t": "render", "w": 64, "h": 48, "spp": 64, "path": "cancelled.exr"})
    app.handle({"t": "cancel"})
    app.render_tab.thread.join(timeout=180)
    assert not (tmp_path / "work" / "cancelled.exr").exists()
    assert "cancelled" in notes(app)[-1]["text"]


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    work = tmp_path_factory.mktemp("work")
    a = build(workdirs=[work], port=0, density=EDIT_DENSITY)
    yield a, work
    a.stop()


class TestServer:
    def get(self, a, path, host=None):
        import http.client

        conn = http.client.HTTPConnection("127.0.0.1", a.port, timeout=10)
        conn.request("GET", path, headers={"Host": host or f"127.0.0.1:{a.port}"})
        r = conn.getresponse()
        return r.status, r.read()

    def test_the_page_needs_the_token_and_the_host(self, served):
        a, _ = served
        token = a.server.token
        assert self.get(a, f"/?token={token}")[0] == 200
        assert self.get(a, "/")[0] == 403
        assert self.get(a, "/?token=wrong")[0] == 403
        assert self.get(a, f"/?token={token}", host=f"evil.example:{a.port}")[0] == 403  # DNS rebinding
        assert self.get(a, "/etc/passwd")[0] == 404

    def connect(self, a, origin, token):
        from websockets.sync.client import connect

        return connect(f"ws://127.0.0.1:{a.port}/ws?token={token}", origin=origin, open_timeout=10)

    def test_socket_checks_origin_and_token(self, served):
        from websockets.exceptions import InvalidStatus

        a, work = served
        good = f"http://127.0.0.1:{a.port}"
        for origin, token in ((good, "wrong"), ("http://evil.example", a.server.token), (None, a.server.token)):
            with pytest.raises(InvalidStatus) as exc:
                self.connect(a, origin, token)
            assert exc.value.response.status_code == 403
        assert list(work.iterdir()) == []
        with self.connect(a, good, a.server.token) as ws:
            assert json.loads(ws.recv(timeout=10))["t"] == "hello"
            ws.send(json.dumps({"t": "set", "key": "AU1L", "value": 0.05}))
            ws.send(json.dumps({"t": "key_insert", "frame": 3}))
            ws.send(json.dumps({"t": "script_save", "path": "mine.scr"}))
            from facerender.editor.browser import wait_for

            wait_for(lambda: (work / "mine.scr").is_file(), 10, "the save")
            ws.send("x" * 70000)  # too long: the server closes this socket, and goes on
        assert self.get(a, f"/?token={a.server.token}")[0] == 200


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
            # a loaded two-core machine (the other test process, a cold kernel cache) once
            # took the command past a minute to start
            while "serving" not in line and time.time() - t0 < 180 and proc.poll() is None:
                line = proc.stderr.readline()
            assert "serving http://127.0.0.1:" in line and "?token=" in line, f"not serving after {time.time() - t0:.0f} s"
            url = line.split("serving ")[1].split()[0]
            with urllib.request.urlopen(url, timeout=10) as r:
                assert r.status == 200 and b"<html" in r.read().lower()
        finally:
            proc.send_signal(signal.SIGINT)
            rc = proc.wait(timeout=60)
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


class TestAuEditor:
    def project(self, app, points):
        from facerender.camera import Camera, project

        c = cam(app)
        return project(Camera(tuple(c["pos"]), tuple(c["target"]), (0, 0, 1), c["fov"]), points, (800, 600))

    def test_build_save_validate_pose(self, app, tmp_path):
        import subprocess
        import sys

        st = app.state
        app.handle({"t": "au_new", "number": 30, "symmetry": "OFF"})
        rest_cp = st.control_points().copy()
        for rc in ((9, 10), (9, 11)):  # the left lip corner region
            app.handle({"t": "au_pick", "cam": cam(app), "px": self.project(app, st.control_points()[rc]).tolist()})
        assert st.draft.muscles[0].points == ((9, 10), (9, 11))
        # Aim it: a drag from the point straight up the screen.
        p = st.control_points()[9, 10]
        a, b = self.project(app, [p, p + [0, 0, 0.1]])
        app.handle({"t": "au_dpress", "cam": cam(app), "px": a.tolist()})
        app.handle({"t": "au_ddrag", "px": b.tolist(), "seq": 1})
        app.handle({"t": "au_drelease"})
        np.testing.assert_allclose(st.draft.muscles[0].direction, [0, 0, 1], atol=0.05)
        app.handle({"t": "au_set", "name": "mobility", "value": "0.8"})
        app.handle({"t": "au_set", "name": "mobility", "value": "0,8", "field": "au-mobility"})  # refused
        assert notes(app)[-1]["field"] == "au-mobility" and st.draft.muscles[0].mobility == 0.8
        app.handle({"t": "au_set", "name": "test", "value": "0.1"})
        moved = st.control_points()
        assert moved[9, 10, 2] - rest_cp[9, 10, 2] == pytest.approx(0.8 * 0.1, abs=1e-9)  # up by mobility * z
        # The test zipper pulls both sides: the right mirrors the left (column 15 - c, x negated).
        np.testing.assert_allclose(moved[9, 5] - rest_cp[9, 5], (moved[9, 10] - rest_cp[9, 10]) * [-1, 1, 1], atol=1e-9)
        np.testing.assert_array_equal(moved[2, 3], rest_cp[2, 3])  # the brow does not move
        app.handle({"t": "undo"})
        assert st.draft.test == 0.0
        app.handle({"t": "au_save", "path": "face.file"})
        assert app.errors == [], app.errors
        work = tmp_path / "work"
        assert (work / "au30" / "au30.au").is_file() and (work / "au30" / "AU30L_0.mus").is_file()
        run = lambda *a: subprocess.run([sys.executable, "-m", "facerender", *a], capture_output=True, text=True,
                                        timeout=300)
        r = run("validate", str(work / "face.file"))
        assert r.returncode == 0, r.stdout + r.stderr
        r = run("pose", "--rig", str(work / "face.file"), "L30", "--out", str(work / "l30.obj"), "--density", "800")
        assert r.returncode == 0, r.stderr
        from facerender.files.rig import load_rig

        rig = load_rig(work / "face.file")
        au = rig.action_unit("AU30")
        assert au.zippers[0].affectors[0].muscles[0].points == ((9, 10), (9, 11))
        assert au.zippers[1].affectors[0].muscles[0].points == ((9, 5), (9, 4))  # mirrored
        assert [a.name for a in rig.action_units][:-1] == [a.name for a in st.rig.action_units]

    def test_nothing_is_lost_on_a_bad_value(self, app):
        app.handle({"t": "au_new", "number": 31, "symmetry": "MEDIAL"})
        app.handle({"t": "au_set", "name": "zipmax", "value": "0.2"})
        before = app.state.draft
        for name, bad in (("zipmax", "2"), ("lmax", "0.5"), ("lmin", "-1"), ("test", "nan"), ("mobility", "")):
            app.handle({"t": "au_set", "name": name, "value": bad})
            assert notes(app)[-1]["level"] == "error"
            assert app.state.draft == before
        app.handle({"t": "au_save"})
        assert "no control point" in notes(app)[-1]["text"]


def test_play_loops_and_stops(app):
    """Loop playback comes back to frame 0 after the last key; stop ends it."""
    from facerender.editor.browser import wait_for

    app.handle({"t": "set", "key": "AU4L", "value": 0.1})
    app.handle({"t": "key_insert", "frame": 3})
    shown = []
    show = app.keys_tab.show
    app.keys_tab.show = lambda k: (shown.append(k), show(k))
    app.handle({"t": "play", "fps": 120, "loop": True})
    wait_for(lambda: shown.count(0) >= 2, 10, "a second round")
    app.handle({"t": "stop"})
    assert not app.player.playing
    i = shown.index(3)
    assert shown[i:i + 2] == [3, 0]  # after the last frame, frame 0 again
    assert app.state.keyframes.pose(3)[("AU4", 0)] == 0.1
