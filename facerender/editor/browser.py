"""Drive the editor's page in a real browser: Debian's chromium under Playwright.

Used by the end-to-end test, the documentation's screenshots and the benchmark; the
editor itself never needs it. Playwright's own browser download does not work on our
machines, so it launches ``/usr/bin/chromium`` (``make browser`` installs it) with
software WebGL (SwiftShader).
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

import numpy as np

from .view import camera_forward, camera_up, project

__all__ = ["CHROMIUM", "CHROMIUM_ARGS", "open_page", "wait_for", "canvas_box", "screen_point", "mouse_drag",
           "close_notifications"]

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox", "--headless=new", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
]


def wait_for(cond, timeout: float = 20.0, what: str = "condition"):
    """Poll ``cond()`` until it is truthy; its value, or AssertionError after ``timeout`` s."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        value = cond()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@contextlib.contextmanager
def open_page(app, viewport=(800, 600)):
    """Open the editor in headless chromium; yields ``(page, client)`` once the page has
    connected and taken the editor's camera."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": viewport[0], "height": viewport[1]})
            page.goto(app.url)
            client = wait_for(lambda: next(iter(app.server.get_clients().values()), None), what="the page to connect")
            wait_for(lambda: np.allclose(client.camera.position, app.camera.position(), atol=1e-3), what="the camera")
            yield page, client
        finally:
            browser.close()


def canvas_box(page) -> dict:
    """The 3D canvas's box in page pixels (the largest canvas on the page)."""
    return page.evaluate(
        """() => { let best = null, area = 0;
                   for (const c of document.querySelectorAll('canvas')) {
                     const r = c.getBoundingClientRect();
                     if (r.width * r.height > area) { area = r.width * r.height; best = r; } }
                   return {x: best.x, y: best.y, width: best.width, height: best.height}; }"""
    )


def screen_point(client, box: dict, point) -> tuple[float, float]:
    """Page pixel where the page's camera shows the object-space ``point``."""
    cam = client.camera
    xy = project(np.asarray(point, dtype=np.float64), cam.position, camera_forward(cam.wxyz), camera_up(cam.wxyz),
                 np.degrees(cam.fov), cam.image_width, cam.image_height)
    return float(box["x"] + xy[0]), float(box["y"] + xy[1])


def mouse_drag(page, start, end, steps: int = 15, pause: float = 0.03) -> None:
    """Press at ``start``, move in ``steps`` to ``end``, release: a real mouse drag."""
    page.mouse.move(*start)
    page.mouse.down()
    for t in np.linspace(0.0, 1.0, steps + 1)[1:]:
        page.mouse.move(start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))
        time.sleep(pause)
    time.sleep(0.2)
    page.mouse.up()


def close_notifications(page) -> None:
    """Close the page's notifications (viser's "software WebGL" warning) for a clean shot."""
    for button in page.locator(".mantine-Notification-closeButton").all():
        with contextlib.suppress(Exception):
            button.click(timeout=2000)
