"""End to end: the editor's page in a real browser (Debian's chromium, driven by Playwright).

A zipper marker is dragged with the mouse on the canvas, at its projected screen
position; the face mesh must change on the server and the page must show a picture.
Bad input typed into the page must come back as a message in the page.
"""

import shutil
import time
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="needs Debian's chromium at /usr/bin/chromium (make browser)"),
]
playwright = pytest.importorskip("playwright.sync_api", reason="needs the playwright package")

CHROMIUM_ARGS = [
    "--no-sandbox", "--headless=new", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
]
VIEWPORT = {"width": 800, "height": 600}
# The marker drag: AU12's right zipper (on the viewer's left, clear of the GUI panel).
KEY = ("AU12", 1)
TARGET_LENGTH = 0.12
# The ray arithmetic is exact; the mouse lands on whole pixels and viser throttles moves.
DRAG_LENGTH_TOL = 0.02
# A blank (single-colour) screenshot has zero variance; the face and GUI give thousands.
MIN_PIXEL_VARIANCE = 100.0


def wait_for(cond, timeout=20.0, what="condition"):
    t0 = time.time()
    while time.time() - t0 < timeout:
        value = cond()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@pytest.fixture(scope="module")
def editor(tmp_path_factory):
    from facerender.cli.edit import build

    work = tmp_path_factory.mktemp("work")
    app = build(workdirs=[work], port=0, density=3000)
    yield app
    app.stop()


@pytest.fixture(scope="module")
def page(editor):
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        pg = browser.new_page(viewport=VIEWPORT)
        pg.goto(editor.url)
        client = wait_for(lambda: next(iter(editor.server.get_clients().values()), None), what="the page to connect")
        # The page reports its camera once the editor has set it to the front view.
        wait_for(lambda: np.allclose(client.camera.position, editor.camera.position(), atol=1e-3), what="the camera")
        yield pg, client
        browser.close()


def _screen(client, canvas_box, point):
    from facerender.editor.app import camera_forward, camera_up
    from facerender.editor.view import project

    cam = client.camera
    xy = project(np.asarray(point), cam.position, camera_forward(cam.wxyz), camera_up(cam.wxyz),
                 np.degrees(cam.fov), cam.image_width, cam.image_height)
    return canvas_box["x"] + xy[0], canvas_box["y"] + xy[1]


def _canvas_box(pg):
    return pg.evaluate(
        """() => { let best = null, area = 0;
                   for (const c of document.querySelectorAll('canvas')) {
                     const r = c.getBoundingClientRect();
                     if (r.width * r.height > area) { area = r.width * r.height; best = r; } }
                   return {x: best.x, y: best.y, width: best.width, height: best.height}; }"""
    )


def test_drag_a_zipper_marker_changes_the_face(editor, page):
    pg, client = page
    st = editor.state
    hash0, version0 = st.mesh_hash(), editor.mesh_version
    box = _canvas_box(pg)
    start = _screen(client, box, editor.marker_in_view(KEY))
    end = _screen(client, box, editor.marker_in_view(KEY, TARGET_LENGTH))
    pg.mouse.move(*start)
    pg.mouse.down()
    for t in np.linspace(0.0, 1.0, 16)[1:]:
        pg.mouse.move(start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))
        time.sleep(0.03)
    time.sleep(0.2)
    pg.mouse.up()
    wait_for(lambda: st.zippers.lengths[KEY] > TARGET_LENGTH / 2, what="the zipper to follow the drag")
    time.sleep(0.3)  # the drag's last update
    assert st.zippers.lengths[KEY] == pytest.approx(TARGET_LENGTH, abs=DRAG_LENGTH_TOL)
    assert editor.mesh_version > version0  # the face was re-sent while dragging
    assert st.mesh_hash() != hash0
    # The marker stays on its strip and the slider mirrors it.
    np.testing.assert_allclose(editor.markers[KEY].position, st.rig.marker(KEY, st.zippers.lengths[KEY]), atol=1e-6)
    assert editor.sliders[KEY].value == pytest.approx(st.zippers.lengths[KEY])
    # The other side is untouched (AU12's symmetry is OFF).
    assert st.zippers.lengths[("AU12", 0)] == 0.0


def test_screenshot_is_not_blank(page, tmp_path):
    from PIL import Image

    pg, _ = page
    shot = tmp_path / "editor.png"
    pg.screenshot(path=str(shot), timeout=60000)
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=np.float64)
    assert pixels.var(axis=(0, 1)).mean() > MIN_PIXEL_VARIANCE


def test_bad_path_gives_a_message_in_the_page(editor, page):
    pg, _ = page
    pg.get_by_role("tab", name="Keys").click()
    # The input after the label (viser's text inputs do not carry the label's for= id).
    field = pg.get_by_text("script (.scr)").locator("xpath=following::input[1]")
    field.fill("../outside.scr")
    field.press("Enter")
    pg.get_by_role("button", name="Load script").click()
    pg.get_by_text("outside the editor's folders").first.wait_for(timeout=15000)
    assert "outside" in (editor.last_error or "")
    assert editor.server.get_clients()  # still serving
