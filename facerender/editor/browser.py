"""Drive the editor's page in a real browser: Debian's chromium under Playwright.

Used by the browser tests, the documentation's screenshots and the benchmark; the
editor itself never needs it. Playwright's own browser download does not work on our
machines, so it launches ``/usr/bin/chromium`` (``make browser`` installs it) with
software WebGL (SwiftShader) and software compositing (SwiftShader compositing a changing
page stalls frames for seconds on a loaded two-core machine; the CPU compositor does not). The page's content security policy forbids ``eval``;
Playwright's own evaluation is let through (``bypass_csp``), the page's scripts are not.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

import numpy as np

from ..camera import Camera, project

__all__ = ["CHROMIUM", "CHROMIUM_ARGS", "open_page", "wait_for", "page_camera", "screen_point", "mouse_drag",
           "canvas_box"]

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox", "--headless=new", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-gpu-compositing", "--disable-component-update", "--disable-sync", "--no-first-run",
]


def wait_for(cond, timeout: float = 20.0, what: str = "condition"):
    """Poll ``cond()`` until it is truthy; its value, or AssertionError after ``timeout`` s."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        value = cond()
        if value:
            return value
        time.sleep(0.03)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@contextlib.contextmanager
def open_page(url: str, viewport=(1280, 800), query: str = ""):
    """Open the editor at ``url`` in headless chromium; yields the Playwright page once
    the face is drawn."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            ctx = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]}, bypass_csp=True)
            page = ctx.new_page()
            page.goto(url + query)
            page.wait_for_function("window.__editor && window.__editor.drawn > 0 && window.__editor.state()",
                                   timeout=60000)
            time.sleep(0.3)
            yield page
        finally:
            browser.close()


def canvas_box(page) -> dict:
    """The 3D canvas' box in page pixels."""
    return page.evaluate("() => { const r = document.getElementById('canvas').getBoundingClientRect();"
                         " return {x: r.x, y: r.y, width: r.width, height: r.height}; }")


def page_camera(page) -> tuple[Camera, tuple[int, int]]:
    """The page's camera and canvas size, as the page sends them."""
    c = page.evaluate("() => { const v = window.__editor.view, c = v.camera, t = v.canvas;"
                      " return {pos: c.position.toArray(), fov: c.fov, w: t.clientWidth, h: t.clientHeight,"
                      " dir: c.getWorldDirection(c.position.clone()).toArray()}; }")
    pos = np.asarray(c["pos"])
    return Camera(tuple(pos), tuple(pos + np.asarray(c["dir"])), (0.0, 0.0, 1.0), c["fov"]), (c["w"], c["h"])


def screen_point(page, point) -> tuple[float, float]:
    """Page pixel where the page's camera shows the object-space ``point``."""
    cam, size = page_camera(page)
    box = canvas_box(page)
    xy = project(cam, np.asarray(point, dtype=np.float64), size)
    return float(box["x"] + xy[0]), float(box["y"] + xy[1])


def mouse_drag(page, start, end, steps: int = 15, pause: float = 0.02) -> None:
    """Press at ``start``, move in ``steps`` to ``end``, release: a real mouse drag."""
    page.mouse.move(*start)
    page.mouse.down()
    for t in np.linspace(0.0, 1.0, steps + 1)[1:]:
        page.mouse.move(start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))
        time.sleep(pause)
    time.sleep(0.2)
    page.mouse.up()
