"""Editor latency in the real browser: pointermove -> the updated mesh drawn in the page.

``facerender edit`` runs as its own process at the default density (44k vertices), as a
user runs it; headless chromium opens it at 1280x800 (software WebGL and compositing).
A zipper marker is dragged with the mouse along its strip; for every move the page
records the time from its ``pointermove`` handler to the end of drawing the mesh the
server sent for it (``renderer.render`` then ``gl.finish``, the page's ``?bench`` mode).
A move that waits behind the one in flight is coalesced, and counts from the first move
not yet served. The browser's own delay before the handler (it dispatches input aligned
to its frames: the event's ``timeStamp`` to the handler) is reported beside it.

Three runs: *moves*, one move every 40 ms (each move alone); *60 Hz*, a drag reported at
a mouse's 60 Hz; *flood*, moves as fast as Playwright can push them (each waits for the
browser to take the one before). Target: p95 <= 16 ms at the default density.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

MOVES = 80
LABEL = "AU12R"


def serve(density=None):
    args = [sys.executable, "-m", "facerender", "edit", "--no-browser", "--port", "0", "--workdir", tempfile.mkdtemp()]
    if density is not None:
        args += ["--density", str(density)]
    proc = subprocess.Popen(args, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    line, t0 = "", time.time()
    while "serving" not in line and time.time() - t0 < 120:
        line = proc.stderr.readline()
    return proc, line.split("serving ")[1].split()[0]


def measure(density=None) -> dict:
    from facerender.editor.browser import open_page

    proc, url = serve(density)
    out = {}
    try:
        with open_page(url, (1280, 800), query="&bench=1") as page:
            out["vertices"] = page.evaluate("window.__editor.view.skin.geometry.attributes.position.count")

            def on_screen(which):  # the marker, or its strip's far end, on screen (page pixels)
                return np.array(page.evaluate(
                    """([lb, which]) => { const v = window.__editor.view, r = v.canvas.getBoundingClientRect();
                       const m = v.markers.get(lb).position, e = v.stripPos[lb][v.stripPos[lb].length - 1];
                       const p = which === 'marker' ? m : m.clone().set(e[0], e[1], e[2]);
                       const s = v.toScreen(p); return [s[0] + r.x, s[1] + r.y]; }""", [LABEL, which]))

            rest = on_screen("marker")
            far = rest + 0.85 * (on_screen("end") - rest)
            for name, pause, end in (("moves", 0.04, far), ("60 Hz", 1 / 60, rest), ("flood", 0.0, far)):
                start = on_screen("marker")
                page.evaluate("() => { const e = window.__editor; e.latencyFirst.length = 0; e.dispatch.length = 0;"
                              " e.latency.length = 0; e.trace.length = 0; }")
                page.mouse.move(*start)
                page.mouse.down()
                for t in np.linspace(0, 1, MOVES + 1)[1:]:
                    page.mouse.move(*(start + t * (end - start)))
                    if pause:
                        time.sleep(pause)
                time.sleep(0.5)
                page.mouse.up()
                time.sleep(0.3)
                lat = np.array(page.evaluate("window.__editor.latencyFirst"))
                if not len(lat):
                    raise RuntimeError(f"{name}: no move was answered (the marker was not taken)")
                dispatch = np.array(page.evaluate("window.__editor.dispatch"))
                latest = np.array(page.evaluate("window.__editor.latency"))
                trace = np.array(page.evaluate("window.__editor.trace"))
                out[name] = dict(n=len(lat), median=float(np.median(lat)), p95=float(np.percentile(lat, 95)),
                                 max=float(lat.max()), dispatch=float(np.median(dispatch)),
                                 latest_median=float(np.median(latest)), latest_p95=float(np.percentile(latest, 95)),
                                 rtt=float(np.median(trace[:, 0])), draw=float(np.median(trace[:, 1])),
                                 moves=int(len(dispatch)))
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=20)
    return out


def main() -> None:
    print("pointermove -> updated mesh drawn, real browser (headless chromium, SwiftShader), 1280x800")
    r = measure()
    print(f"vertices {r['vertices']}")
    print("latency: from the first move not yet drawn (the latest move's in brackets); "
          "round trip and draw: medians of the moves answered")
    print(f"{'run':>6} {'moves':>6} {'drawn':>6} {'median ms':>16} {'p95 ms':>16} {'max ms':>8} "
          f"{'round trip':>10} {'draw':>6} {'browser input delay':>20}")
    for name in ("moves", "60 Hz", "flood"):
        m = r[name]
        print(f"{name:>6} {m['moves']:>6} {m['n']:>6} {m['median']:>7.2f} ({m['latest_median']:>6.2f}) "
              f"{m['p95']:>7.2f} ({m['latest_p95']:>6.2f}) {m['max']:>8.2f} {m['rtt']:>10.2f} {m['draw']:>6.2f} "
              f"{m['dispatch']:>20.1f}")
    print("target: p95 <= 16 ms at the default density")


if __name__ == "__main__":
    main()
