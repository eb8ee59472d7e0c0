"""The documentation's editor screenshots, taken in a real browser.

``python -m facerender.editor.screenshots [OUTDIR]`` writes ``editor-zippers.png`` and
``editor-molder.png`` (default into ``docs/``). Needs ``/usr/bin/chromium``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from .browser import canvas_box, close_notifications, mouse_drag, open_page, screen_point, wait_for

VIEWPORT = (1400, 900)


def take(outdir: Path) -> list[Path]:
    from ..cli.edit import build

    outdir.mkdir(parents=True, exist_ok=True)
    app = build(workdirs=[tempfile.mkdtemp()], port=0)
    written = []
    try:
        with open_page(app, VIEWPORT) as (page, client):
            close_notifications(page)
            # Zippers: a smile pulled with the mouse on the left marker, brows by slider.
            for key, z in ((("AU12", 1), 0.16), (("AU1", 0), 0.12), (("AU1", 1), 0.12), (("AU2", 0), 0.2)):
                app.set_length(key, z)
            box = canvas_box(page)
            key = ("AU12", 0)
            mouse_drag(page, screen_point(client, box, app.marker_in_view(key)),
                       screen_point(client, box, app.marker_in_view(key, 0.16)))
            wait_for(lambda: app.state.zippers.lengths[key] > 0.1, what="the smile drag")
            time.sleep(1.0)
            written.append(outdir / "editor-zippers.png")
            page.screenshot(path=str(written[-1]), timeout=120000)

            # spline-molder: the grid, a point dragged, from a three-quarter view.
            app.reset_zippers()
            page.get_by_role("tab", name="Molder").click()
            app.molder_mode.value = True
            app.set_molder_mode(True)
            app.set_camera(app.home.moved(theta=-28.0, phi=12.0))
            time.sleep(1.5)
            box = canvas_box(page)
            p0 = app.state.control_points()[6, 4]
            goal = p0 + 0.1 * app.camera.up()
            mouse_drag(page, screen_point(client, box, p0), screen_point(client, box, goal))
            wait_for(lambda: app.state.molder.can_undo and not app.state.molder.dragging, what="the molder drag")
            time.sleep(1.0)
            written.append(outdir / "editor-molder.png")
            page.screenshot(path=str(written[-1]), timeout=120000)
    finally:
        app.stop()
    return written


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    for path in take(Path(argv[0] if argv else "docs")):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
