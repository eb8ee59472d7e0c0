"""End to end: the editor's page in a real browser (Debian's chromium, driven by Playwright).

Each "Must show" of the editor issue, as a user does it: markers dragged with the mouse
at their drawn place, numbers typed into the boxes, keys dragged on the timeline, files
saved and loaded by name; and a page from another origin trying to use the socket.
"""

import http.server
import threading
import time

import numpy as np
import pytest

from facerender.editor.browser import CHROMIUM, mouse_drag, open_page, page_camera, screen_point, wait_for

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="needs Debian's chromium at /usr/bin/chromium (make browser)"),
]
pytest.importorskip("playwright.sync_api", reason="needs the playwright package")

VIEWPORT = (1280, 800)
DENSITY = 3000
# The mouse lands on whole pixels; a drag's last move may be coalesced into the one before.
DRAG_LENGTH_TOL = 0.02
# A blank (single-colour) screenshot has zero variance; the face and the panel give thousands.
MIN_PIXEL_VARIANCE = 100.0
DEPTH_ATOL = 1e-9  # constant depth is exact arithmetic
MOLD_TOL = 0.02


@pytest.fixture(scope="module")
def editor(tmp_path_factory):
    from facerender.cli.edit import build

    work = tmp_path_factory.mktemp("work")
    app = build(workdirs=[work], port=0, density=DENSITY)
    app.work = work
    yield app
    app.stop()


@pytest.fixture(scope="module")
def page(editor):
    with open_page(editor.url, VIEWPORT) as pg:
        yield pg


def settle(page, editor):
    """Wait until the page has drawn the server's latest control points and shown its
    latest state (the boxes, the mode): the page echoes the version of each it took."""

    def caught_up():
        cp, shown = page.evaluate("[window.__editor.cpVersion, window.__editor.stateVersion]")
        return (cp, shown) if (cp, shown) == (editor.drawing.version, editor.view_version) else None

    # twice, a moment apart, with nothing new between: the server has stopped sending too
    while True:
        first = wait_for(caught_up, what="the page to show the server's latest control points and state")
        time.sleep(0.2)
        if caught_up() == first:
            return


def marker(page, editor, label):
    """The marker's drawn place on screen (with its spread offset)."""
    key = editor.zippers_tab.labels[label]
    cam, size = page_camera(page)
    pts, _, off, keys = editor.zippers_tab.screen(cam, size)
    i = keys.index(key)
    box = page.evaluate("() => document.getElementById('canvas').getBoundingClientRect().toJSON()")
    return pts[i] + off[i] + [box["x"], box["y"]], pts[i] + [box["x"], box["y"]]


def field(page, name):
    return page.locator(f'[data-field="{name}"]')


def test_drag_a_marker_along_its_strip(editor, page, tmp_path):
    from PIL import Image

    st = editor.state
    rest = st.mesh_hash()
    key = ("AU12", 1)
    start, _ = marker(page, editor, "AU12R")
    end = screen_point(page, st.rig.marker(key, 0.12))
    mouse_drag(page, start, end)
    wait_for(lambda: st.zippers.lengths[key] > 0.06, what="the zipper to follow the drag")
    settle(page, editor)
    assert st.zippers.lengths[key] == pytest.approx(0.12, abs=DRAG_LENGTH_TOL)
    assert st.mesh_hash() != rest and st.zippers.lengths[("AU12", 0)] == 0.0
    assert float(field(page, "AU12R").input_value()) == pytest.approx(st.zippers.lengths[key], abs=1e-4)
    shot = tmp_path / "editor.png"
    page.screenshot(path=str(shot))
    assert np.asarray(Image.open(shot).convert("RGB"), float).var(axis=(0, 1)).mean() > MIN_PIXEL_VARIANCE
    # Undo and redo from the keyboard.
    page.keyboard.press("Control+z")
    wait_for(lambda: st.zippers.lengths[key] == 0.0, what="undo")
    assert st.mesh_hash() == rest
    page.keyboard.press("Control+Shift+z")
    wait_for(lambda: st.zippers.lengths[key] > 0.06, what="redo")
    page.keyboard.press("Control+z")
    wait_for(lambda: st.zippers.lengths[key] == 0.0, what="undo again")


def test_the_overlap_point_dragged_along_au4_moves_au4(editor, page):
    """AU1's and AU4's markers rest 3 px apart: spread apart on screen, a press between
    them and a drag along AU4's strip takes AU4."""
    st = editor.state
    a1, a1_rest = marker(page, editor, "AU1L")
    a4, a4_rest = marker(page, editor, "AU4L")
    assert np.hypot(*(a1_rest - a4_rest)) < 8  # they do overlap where they rest
    assert np.hypot(*(a1 - a4)) >= 15  # and are drawn apart
    overlap = (a1_rest + a4_rest) / 2
    aim = np.array(screen_point(page, st.rig.marker(("AU4", 0), 0.1)))
    mouse_drag(page, overlap, overlap + (aim - a4_rest))
    wait_for(lambda: st.zippers.lengths[("AU4", 0)] > 0.03, what="AU4 to move")
    settle(page, editor)  # the drag released and answered: the undo below takes all of it
    assert st.zippers.lengths[("AU1", 0)] == 0.0
    page.keyboard.press("Control+z")
    wait_for(lambda: st.zippers.lengths[("AU4", 0)] == 0.0, what="undo")


def test_typed_numbers(editor, page):
    st = editor.state
    box = field(page, "AU2L")
    box.fill("0.1")
    box.press("Enter")
    wait_for(lambda: st.zippers.lengths[("AU2", 0)] == 0.1, what="the typed length")
    pose, mesh = st.zippers.pose(), st.mesh_hash()
    for bad in ("0,05", "1e309", ""):
        box.fill(bad)
        box.press("Enter")
        err = page.locator('[data-err="AU2L"]')
        wait_for(lambda: "AU2L" in err.inner_text(), what=f"the error beside the box for {bad!r}")
        wait_for(lambda: box.input_value() == "0.1", what="the box to show the real length")
        assert st.zippers.pose() == pose and st.mesh_hash() == mesh
    box.fill("0")
    box.press("Enter")
    wait_for(lambda: st.zippers.lengths[("AU2", 0)] == 0.0, what="back to 0")
    assert page.locator('[data-err="AU2L"]').inner_text() == ""


def test_hover_names_the_au(editor, page):
    _, rest = marker(page, editor, "AU12L")
    page.mouse.move(*marker(page, editor, "AU12L")[0])
    tip = page.locator("#tip")
    wait_for(lambda: tip.is_visible(), what="the hover tip")
    assert "Lip Corner Puller" in tip.inner_text()
    assert "symmetry" in page.locator('[data-au="AU12"]').inner_text()


def test_a_key_moved_on_the_timeline_changes_the_saved_script(editor, page):
    from facerender.files.scr import read_script

    st = editor.state
    field(page, "AU12L").fill("0.15")
    field(page, "AU12L").press("Enter")
    wait_for(lambda: st.zippers.lengths[("AU12", 0)] == 0.15, what="the pose")
    page.locator("#tl-frame").fill("10")
    page.locator("#tl-frame").press("Enter")
    wait_for(lambda: editor.keys_tab.frame == 10, what="the playhead at 10")
    page.wait_for_function("window.__editor.state().frame === 10", timeout=15000)  # the page knows it too
    page.get_by_role("button", name="\u25c6 key").click()
    wait_for(lambda: [k.frame for k in st.keyframes.keys] == [10], what="the key at frame 10")
    # Drag the diamond from frame 10 to about frame 18.
    tl = page.evaluate("() => document.getElementById('tl-canvas').getBoundingClientRect().toJSON()")
    span = 24  # the timeline shows at least 24 frames
    x = lambda f: tl["x"] + 12 + f / span * (tl["width"] - 24)
    y = tl["y"] + 27
    page.wait_for_function("window.__editor.state().keys.length === 1", timeout=15000)
    mouse_drag(page, (x(10), y), (x(18), y), steps=8)
    wait_for(lambda: st.keyframes.keys[0].frame != 10, what="the key to move")
    settle(page, editor)  # the whole drag answered, not its first step
    moved = st.keyframes.keys[0].frame
    assert 16 <= moved <= 20
    page.get_by_role("tab", name="Keys").click()
    path_box = field(page, "script_save-path")
    path_box.fill("timeline.scr")
    page.locator('[data-tab="Keys"]').get_by_role("button", name="save").click()
    wait_for(lambda: (editor.work / "timeline.scr").is_file(), what="the saved script")
    assert [s.num_frames for s in read_script(editor.work / "timeline.scr", rig=st.rig).scenes] == [moved]
    page.get_by_role("tab", name="Zippers").click()


def test_a_saved_pose_reapplied_reproduces_the_mesh(editor, page):
    st = editor.state
    for lb, z in (("AU12L", "0.11"), ("AU1R", "0.07")):
        field(page, lb).fill(z)
        field(page, lb).press("Enter")
    wait_for(lambda: st.zippers.lengths[("AU1", 1)] == 0.07, what="the pose")
    want = st.mesh_hash()
    page.get_by_role("tab", name="Poses").click()
    field(page, "pose-name").fill("wry smile")
    page.get_by_role("button", name="save pose").click()
    wait_for(lambda: "wry smile" in st.library.poses, what="the pose saved")
    page.get_by_role("tab", name="Zippers").click()
    page.get_by_role("button", name="reset zippers").click()
    wait_for(lambda: st.mesh_hash() != want, what="the reset")
    page.get_by_role("tab", name="Poses").click()
    page.locator('[data-pose="wry smile"]').get_by_role("button", name="apply").click()
    wait_for(lambda: st.mesh_hash() == want, what="the pose re-applied")
    page.get_by_role("tab", name="Zippers").click()


def test_a_huge_script_is_refused_and_the_server_answers(editor, page):
    import psutil

    (editor.work / "huge.scr").write_text("1\n1000000000000000\n1\n0 AU12 0 0.2\n")
    rss = psutil.Process().memory_info().rss
    page.get_by_role("tab", name="Keys").click()
    field(page, "script_save-path").fill("huge.scr")
    page.locator('[data-tab="Keys"]').get_by_role("button", name="load").click()
    page.locator("#status .error", has_text="huge.scr").first.wait_for(timeout=15000)
    assert psutil.Process().memory_info().rss - rss < 50e6
    page.get_by_role("tab", name="Zippers").click()
    field(page, "AU2R").fill("0.05")
    field(page, "AU2R").press("Enter")  # the server still answers
    wait_for(lambda: editor.state.zippers.lengths[("AU2", 1)] == 0.05, what="an answer after the refusal")


def test_molder_drag_at_constant_depth_and_xray(editor, page):
    st = editor.state
    page.get_by_role("button", name="reset zippers").click()
    page.get_by_role("tab", name="Molder").click()
    settle(page, editor)  # the reset's answer drawn: it cannot untick the box ticked next
    field(page, "molder").check()
    field(page, "xray").check()
    wait_for(lambda: editor.molder_tab.on, what="molder mode")
    settle(page, editor)
    assert page.evaluate("() => !window.__editor.view.zipperGroup.visible && window.__editor.view.molderGroup.visible")
    p0 = st.control_points()[7, 5].copy()
    cam, _ = page_camera(page)
    from facerender.camera import basis

    forward, _, up = basis(cam)
    goal = p0 + 0.08 * up
    mouse_drag(page, screen_point(page, p0), screen_point(page, goal))
    wait_for(lambda: not st.molder.dragging and st.history.undo_stack and st.history.undo_stack[-1][0] == "mold",
             what="the molder drag")
    p1 = st.control_points()[7, 5]
    assert (p1 - p0) @ forward == pytest.approx(0.0, abs=DEPTH_ATOL)
    np.testing.assert_allclose(p1, goal, atol=MOLD_TOL)
    page.get_by_role("button", name="\u21b6 undo").click()
    wait_for(lambda: np.array_equal(st.molder.rest, st.rig.mask.control_points), what="undo of the mold")
    field(page, "xray").uncheck()
    field(page, "molder").uncheck()
    wait_for(lambda: not editor.molder_tab.on, what="zipper mode")
    page.get_by_role("tab", name="Zippers").click()


def test_another_origin_and_no_token_are_refused(editor, page):
    """A page from another origin (with the token even) cannot use the socket; the page
    without the token is not served. Nothing is written."""
    before = sorted(p.name for p in editor.work.iterdir())
    url = f"ws://127.0.0.1:{editor.port}/ws?token={editor.server.token}"
    evil = (f"<script>const ws = new WebSocket('{url}'); window.log = [];"
            "ws.onopen = () => { log.push('open'); ws.send(JSON.stringify({t: 'script_save', path: 'pwned.scr'})); };"
            "ws.onerror = () => log.push('error'); ws.onclose = () => log.push('closed');</script>").encode()

    class Evil(http.server.BaseHTTPRequestHandler):
        def do_GET(self):
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.end_headers()
            self.wfile.write(evil)

        def log_message(self, *a):
            pass

    srv = http.server.HTTPServer(("127.0.0.1", 0), Evil)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    other = page.context.new_page()
    try:
        other.goto(f"http://127.0.0.1:{srv.server_port}/")
        wait_for(lambda: "closed" in other.evaluate("window.log"), what="the refusal")
        assert "open" not in other.evaluate("window.log")
        r = other.goto(f"http://127.0.0.1:{editor.port}/")
        assert r.status == 403
    finally:
        other.close()
        srv.shutdown()
    assert any("Origin" in why for why in editor.server.refused)
    assert sorted(p.name for p in editor.work.iterdir()) == before


def test_au_editor_builds_an_au_that_validate_and_pose_take(editor, page):
    """An AU built with the mouse in the page (picks, a drag), saved, then checked and
    posed from the command line."""
    import subprocess
    import sys

    st = editor.state
    page.get_by_role("tab", name="AU editor").click()
    field(page, "au-number").fill("33")
    field(page, "au-symmetry").select_option("ON")
    page.locator('[data-tab="AU editor"]').get_by_role("button", name="new").click()
    wait_for(lambda: st.draft is not None and st.draft.number == 33 and editor.aus_tab.on, what="a new AU")
    settle(page, editor)
    for rc in ((9, 10), (10, 10)):
        page.mouse.click(*screen_point(page, st.control_points()[rc]))
        wait_for(lambda: rc in st.draft.muscles[0].points, what=f"point {rc} picked")
    cam, _ = page_camera(page)
    from facerender.camera import basis

    _, right, up = basis(cam)
    p = st.control_points()[9, 10]
    mouse_drag(page, screen_point(page, p), screen_point(page, p + 0.1 * (up + right)), steps=6)
    wait_for(lambda: st.history.undo_stack[-1][0] == "AU33 direction", what="the direction drag")
    d = np.asarray(st.draft.muscles[0].direction)
    assert d @ (up + right) / np.sqrt(2) > 0.95  # the way it was dragged
    for name, value in (("mobility", "0.6"), ("test", "0.1")):
        field(page, f"au-{name}").fill(value)
        field(page, f"au-{name}").press("Enter")
    wait_for(lambda: st.draft.test == 0.1 and st.draft.muscles[0].mobility == 0.6, what="mobility and test")
    field(page, "au-mobility").fill("lots")
    field(page, "au-mobility").press("Enter")
    wait_for(lambda: "mobility" in page.locator('[data-err="au-mobility"]').inner_text(), what="the refusal")
    assert st.draft.muscles[0].mobility == 0.6
    field(page, "au-save-path").fill("face.file")
    page.locator('[data-tab="AU editor"]').get_by_role("button", name="save .au").click()
    wait_for(lambda: (editor.work / "face.file").is_file(), what="the saved AU")
    run = lambda *a: subprocess.run([sys.executable, "-m", "facerender", *a], capture_output=True, text=True, timeout=300)
    r = run("validate", str(editor.work / "face.file"))
    assert r.returncode == 0, r.stdout + r.stderr
    out = editor.work / "au33.obj"
    r = run("pose", "--rig", str(editor.work / "face.file"), "33", "--out", str(out), "--density", "800")
    assert r.returncode == 0 and out.stat().st_size > 0, r.stderr
    page.locator('[data-field="au-mode"]').uncheck()
    wait_for(lambda: not editor.aus_tab.on, what="AU mode off")
    page.get_by_role("tab", name="Zippers").click()
