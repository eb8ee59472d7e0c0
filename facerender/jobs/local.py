"""Running jobs in this process: the worker renders, a writer thread writes.

Writing (EXR, PNG) overlaps the next frame's render; at most one result waits for the
writer, so memory stays bounded and a write error surfaces promptly. An interruption
(Ctrl-C, an error) lets the frames already handed over finish writing (whole files
only), then stops.
"""

from __future__ import annotations

import contextlib
import sys
import time
from concurrent.futures import ThreadPoolExecutor

__all__ = ["run_local"]


def run_local(jobs, worker, sink, *, progress: bool = True, desc: str = "render", on_frame=None,
              skipped: int = 0) -> dict:
    """Run ``jobs`` through ``worker`` and hand each result to ``sink.write``.

    Parameters
    ----------
    jobs : list of FrameJob
    worker : callable(job) -> result
    sink : FrameSink or MeshSink
    progress : bool
        A tqdm bar (frames/s) on stderr.
    on_frame : callable(k), optional
        Called after frame k is handed to the sink (tests use it to interrupt).
    skipped : int
        Frames already done (the bar starts there).

    Returns
    -------
    dict
        ``files`` (paths in job order) and ``timings``: the worker's stages per frame
        (lists), the sink's (``write``, ``cpu_write``, ``previews``) and ``wait`` (this
        thread blocked on the writer).
    """
    from tqdm import tqdm

    timings: dict = {"wait": []}
    files = []
    pending = []
    bar = tqdm(total=len(jobs) + skipped, initial=skipped, unit="frame", disable=not progress, desc=desc,
               file=sys.stderr)
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="frame-writer") as pool:
        try:
            for job in jobs:
                result = worker(job)
                for k, v in result.timings.items():
                    timings.setdefault(k, []).append(v)
                t = time.perf_counter()
                while len(pending) > 1:
                    files.append(pending.pop(0).result())
                pending.append(pool.submit(sink.write, result))
                timings["wait"].append(time.perf_counter() - t)
                bar.update(1)
                if on_frame is not None:
                    on_frame(job.index)
            t = time.perf_counter()
            while pending:
                files.append(pending.pop(0).result())
            timings["wait"].append(time.perf_counter() - t)
        except BaseException:
            try:  # frames handed over are finished (whole files), then stop
                for f in pending:
                    with contextlib.suppress(Exception):
                        f.result()
            finally:
                sink.abort()
                bar.close()
            raise
    bar.close()
    sink.finish()
    for k, v in sink.timings.items():
        timings[k] = v
    return {"files": files, "timings": timings}
