"""End to end: the editor's page in a real browser (Debian's chromium, driven by Playwright).

A zipper marker is dragged with the mouse on the canvas, at its projected screen
position; the face mesh must change on the server and the page must show a picture.
In spline-molder mode a control point is dragged the same way. Bad input typed into
the page must come back as a message in the page.
"""

import time

import numpy as np
import pytest

from facerender.editor.browser import CHROMIUM, canvas_box, mouse_drag, open_page, screen_point, wait_for

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="needs Debian's chromium at /usr/bin/chromium (make browser)"),
]
pytest.importorskip("playwright.sync_api", reason="needs the playwright package")

VIEWPORT = (800, 600)
# The marker drag: AU12's right zipper (on the viewer's left, clear of the GUI panel).
KEY = ("AU12", 1)
TARGET_LENGTH = 0.12
# The ray arithmetic is exact; the mouse lands on whole pixels and viser throttles moves.
DRAG_LENGTH_TOL = 0.02
# A blank (single-colour) screenshot has zero variance; the face and GUI give thousands.
MIN_PIXEL_VARIANCE = 100.0
# The molder drag: a control point beside the right nose wing, moved up on screen.
MOLD_POINT = (7, 5)
CLICK_POINT = (4, 3)
MOLD_LIFT = 0.08  # mask units along the view's up
MOLD_TOL = 0.02  # the pointer's whole pixels and the last throttled update
DEPTH_ATOL = 1e-9  # constant depth is exact arithmetic


@pytest.fixture(scope="module")
def editor(tmp_path_factory):
    from facerender.cli.edit import build

    app = build(workdirs=[tmp_path_factory.mktemp("work")], port=0, density=3000)
    yield app
    app.stop()


@pytest.fixture(scope="module")
def page(editor):
    with open_page(editor, VIEWPORT) as (pg, client):
        yield pg, client


def test_drag_a_zipper_marker_changes_the_face(editor, page):
    pg, client = page
    st = editor.state
    hash0, version0 = st.mesh_hash(), editor.mesh_version
    box = canvas_box(pg)
    mouse_drag(pg, screen_point(client, box, editor.marker_in_view(KEY)),
               screen_point(client, box, editor.marker_in_view(KEY, TARGET_LENGTH)))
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


def test_molder_drag_moves_a_point_at_constant_depth(editor, page):
    pg, client = page
    st = editor.state
    editor.reset_zippers()
    editor.molder_mode.value = True
    editor.set_molder_mode(True)
    time.sleep(0.5)
    shown = st.control_points()
    # A click (no drag) picks the point nearest the cursor ray.
    box = canvas_box(pg)
    pg.mouse.click(*screen_point(client, box, shown[CLICK_POINT]))
    wait_for(lambda: st.molder.selected in st.molder.group(CLICK_POINT), what="the click to pick a point")
    p0 = shown[MOLD_POINT].copy()
    forward = editor.camera.forward()
    box = canvas_box(pg)
    goal = p0 + MOLD_LIFT * editor.camera.up()
    mouse_drag(pg, screen_point(client, box, p0), screen_point(client, box, goal))
    wait_for(lambda: not st.molder.dragging and st.molder.can_undo, what="the molder drag to end")
    assert st.molder.selected in st.molder.group(MOLD_POINT)
    p1 = st.control_points()[MOLD_POINT]
    assert (p1 - p0) @ forward == pytest.approx(0.0, abs=DEPTH_ATOL)
    np.testing.assert_allclose(p1, goal, atol=MOLD_TOL)
    editor.undo()
    np.testing.assert_array_equal(st.molder.rest, st.rig.mask.control_points)
    editor.molder_mode.value = False
    editor.set_molder_mode(False)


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
