"""The documentation's editor screenshots, taken in a real browser.

``python -m facerender.editor.screenshots [OUTDIR]`` writes ``editor-1280x800.png``,
``editor-1024x640.png`` (the panel collapsed, as a small window opens it) and
``editor-molder.png`` (x-ray) and ``editor-au.png`` (the AU editor) into ``docs/`` by default. Needs ``/usr/bin/chromium``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from .browser import open_page, wait_for


def _pose(app) -> None:
    for label, z in (("AU12L", 0.16), ("AU12R", 0.16), ("AU1L", 0.1), ("AU1R", 0.1), ("AU2L", 0.15), ("AU2R", 0.15)):
        app.handle({"t": "set", "key": label, "value": z})
    for frame in (12, 30):
        app.handle({"t": "key_insert", "frame": frame})
        app.handle({"t": "reset"})
    app.handle({"t": "key_select", "index": 0})


def _draft(app) -> None:
    """An AU being built: two muscles on the lip corners, pulling out and up, pulled halfway."""
    from .audraft import AuDraft, MuscleDraft

    app.handle({"t": "reset"})
    d = AuDraft(30, zipmax=0.12, lmax=0.12)
    d = d.with_muscle(MuscleDraft(((9, 10), (9, 11)), (0.6, -0.2, 0.75), 0.7))
    d = d.with_muscle(MuscleDraft(((10, 10), (10, 11)), (0.8, 0.0, 0.3), 0.5))
    with app.lock:
        app.state.draft = d.with_("test", 0.08)
        app.aus_tab.on = True
        app.drawing.pose_changed()
        app.send_view()


def take(outdir: Path) -> list[Path]:
    from ..cli.edit import build

    outdir.mkdir(parents=True, exist_ok=True)
    app = build(workdirs=[tempfile.mkdtemp()], port=0)
    written = []
    try:
        _pose(app)
        for size in ((1024, 640), (1280, 800)):
            with open_page(app.url, size) as page:
                time.sleep(1.0)
                written.append(outdir / f"editor-{size[0]}x{size[1]}.png")
                page.screenshot(path=str(written[-1]))
                if size == (1280, 800):
                    page.get_by_role("tab", name="Molder").click()
                    page.locator('[data-field="molder"]').check()
                    page.locator('[data-field="xray"]').check()
                    wait_for(lambda: app.molder_tab.on, what="molder mode")
                    time.sleep(1.0)
                    written.append(outdir / "editor-molder.png")
                    page.screenshot(path=str(written[-1]))
                    page.locator('[data-field="xray"]').uncheck()
                    page.locator('[data-field="molder"]').uncheck()
                    wait_for(lambda: not app.molder_tab.on, what="zipper mode")
                    _draft(app)
                    page.get_by_role("tab", name="AU editor").click()
                    time.sleep(1.5)
                    written.append(outdir / "editor-au.png")
                    page.screenshot(path=str(written[-1]))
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
