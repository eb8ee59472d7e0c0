"""Editor latency: from a zipper change to the new face mesh arriving at a page's socket.

A websocket client (the page's protocol, in a thread of this process, so one clock) is
connected to an in-process editor. Each sample is a marker drag as the page sends it
(a cursor ray) -> zipper length -> control points -> skin mesh -> viser message ->
received by the client. Target: median <= 30 ms at the editor's mesh density.
"""

from __future__ import annotations

import asyncio
import threading
import time

import numpy as np

SAMPLES = 60
KEY = ("AU12", 0)


class _Listener:
    """A raw viser websocket client that timestamps every message it receives."""

    def __init__(self, port: int):
        import viser

        self.url, self.protocol = f"ws://127.0.0.1:{port}", f"viser-v{viser.__version__}"
        self.arrivals: list[tuple[float, int]] = []
        self.lock = threading.Lock()
        self.ready = threading.Event()
        self.thread = threading.Thread(target=lambda: asyncio.run(self._run()), daemon=True)
        self.thread.start()
        self.ready.wait(10)

    async def _run(self):
        from websockets.asyncio.client import connect

        async with connect(self.url, subprotocols=[self.protocol], max_size=None, compression=None) as ws:
            self.ready.set()
            async for msg in ws:
                with self.lock:
                    self.arrivals.append((time.perf_counter(), len(msg)))

    def first_after(self, t0: float, min_bytes: int, timeout: float = 5.0) -> float:
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            with self.lock:
                for t, n in self.arrivals:
                    if t >= t0 and n >= min_bytes:
                        return t
            time.sleep(0.0002)
        raise TimeoutError("no mesh message arrived")

    def quiet(self, seconds: float = 0.5) -> None:
        """Wait until nothing has arrived for ``seconds`` (the initial scene is in)."""
        while True:
            with self.lock:
                last = self.arrivals[-1][0] if self.arrivals else 0.0
            if time.perf_counter() - last > seconds:
                return
            time.sleep(0.05)


def measure(density: int, samples: int = SAMPLES) -> dict:
    from facerender.cli.edit import build
    from facerender.editor.app import ZIPPER_LIFT

    app = build(workdirs=["."], port=0, density=density)
    try:
        listener = _Listener(app.port)
        listener.quiet()
        n_vertices = app.state.mesh.uv.shape[0]
        cam = app.camera.position() + ZIPPER_LIFT
        zmax = app.state.zippers.zipmax(KEY)
        total, compute = [], []
        for i in range(samples):
            z = zmax * (0.2 + 0.6 * ((i * 7) % samples) / samples)
            aim = app.marker_in_view(KEY, z)
            t0 = time.perf_counter()
            app.drag_zipper(KEY, cam, aim - cam)
            t1 = time.perf_counter()
            t2 = listener.first_after(t0, n_vertices * 12)
            compute.append(t1 - t0)
            total.append(t2 - t0)
            time.sleep(0.02)
        return dict(density=density, vertices=n_vertices, median_ms=1e3 * float(np.median(total)),
                    p90_ms=1e3 * float(np.percentile(total, 90)), compute_ms=1e3 * float(np.median(compute)))
    finally:
        app.stop()


def main() -> None:
    from facerender.cli.edit import EDIT_DENSITY

    print("zipper drag -> mesh received by a page's websocket (in-process client, one clock)")
    print(f"{'density':>8} {'vertices':>8} {'median ms':>10} {'p90 ms':>8} {'server ms':>10}")
    for density in sorted({6000, EDIT_DENSITY, 45_000}):
        r = measure(density)
        print(f"{r['density']:>8} {r['vertices']:>8} {r['median_ms']:>10.2f} {r['p90_ms']:>8.2f} {r['compute_ms']:>10.2f}")
    print(f"target: median <= 30 ms at the editor's density ({EDIT_DENSITY})")


if __name__ == "__main__":
    main()
