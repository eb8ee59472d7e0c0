"""Frames on a Dask cluster against one process, and what the scheduling costs per frame.

The preview preset (320x320, 16 spp, box filter, 16,000 vertices, studio look) on frames of
data/scripts/demo.scr, on this machine:

- frames/s in one process (``run_local``) and on a local cluster of 1 and 2 worker
  processes (``--workers 1|2``): end to end (what a user waits for: cluster start, each
  worker's renderer build and kernel compile, the frames, the previews) and steady
  (frames/s once every worker has delivered its first frame);
- the scheduling overhead per frame: jobs whose worker returns a preview frame's arrays
  (320x320 RGBA float32, 1.6 MB) without rendering, through a one-worker cluster, per
  frame, against a preview frame's render time in one process. Target: under 5 %.

The machine is shared: each configuration runs ``BENCH_CLUSTER_ROUNDS`` times, the three
alternating, and the best round of each is reported (a neighbour's load hits all alike).

Environment: ``BENCH_CLUSTER_FRAMES`` (default 16), ``BENCH_CLUSTER_ROUNDS`` (default 2),
``BENCH_CLUSTER_NOOP`` (default 200).
"""

import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

RES = 320


@dataclass(frozen=True)
class NoRender:
    """A recipe for a worker that returns a preview-sized result without rendering."""

    width: int
    height: int

    def __call__(self):
        return _Instant(self.width, self.height)


class _Instant:
    def __init__(self, w, h):
        self.rgba = np.zeros((h, w, 4), np.float32)

    def __call__(self, job):
        from facerender.jobs.workers import FrameResult

        return FrameResult(job.index, job.name, self.rgba.copy(), {}, {"frame": job.index})


class _Discard:
    timings: dict = {}

    def write(self, result):
        return result.name

    def finish(self):
        pass

    def abort(self):
        pass


def _render(face, poses, n, workers=None):
    from facerender.jobs.render import render_frames
    from facerender.render.settings import PRESETS, RenderSettings

    settings = RenderSettings(scene="studio", **PRESETS["preview"])
    arrivals = []
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        render_frames(face, poses[:n], Path(d), settings=settings, progress=False, workers=workers,
                      on_frame=lambda k: arrivals.append(time.perf_counter()), script="demo.scr")
        wall = time.perf_counter() - t0
    warm = max(1, workers or 1)  # every worker's first frame carries its setup
    steady = (len(arrivals) - warm) / (arrivals[-1] - arrivals[warm - 1])
    return n / wall, steady, wall


def _noop_overhead(n):
    import cloudpickle

    import bench.bench_cluster as me
    from facerender.jobs.cluster import connect, run_dask
    from facerender.jobs.plan import FrameJob

    cloudpickle.register_pickle_by_value(me)  # the workers need not import the bench
    jobs = [FrameJob(k, {}, f"frame_{k:04d}.exr") for k in range(n)]
    with connect(workers=1) as client:
        run_dask(jobs[:4], NoRender(RES, RES), _Discard(), client=client, progress=False)  # warm: build, connect
        t = time.perf_counter()
        run_dask(jobs, NoRender(RES, RES), _Discard(), client=client, progress=False)
        return (time.perf_counter() - t) / n


def main():
    from facerender.face import Face
    from facerender.files.rig import load_rig
    from facerender.files.scr import read_script
    from facerender.motion import frame_lengths
    from facerender.paths import data_dir
    from facerender.render import setup
    from facerender.render.settings import PRESETS

    n = int(os.environ.get("BENCH_CLUSTER_FRAMES", "16"))
    rounds = int(os.environ.get("BENCH_CLUSTER_ROUNDS", "2"))
    n_noop = int(os.environ.get("BENCH_CLUSTER_NOOP", "200"))
    variant = setup(quiet=True)
    face = Face(load_rig(), PRESETS["preview"]["density"])
    poses = frame_lengths(read_script(data_dir() / "scripts" / "demo.scr", face.rig), face.rig)
    poses = poses[10:] + poses[:10]  # start where the face moves
    load = os.getloadavg()[0]
    print(f"cluster: preview preset ({RES}x{RES}, {PRESETS['preview']['spp']} spp, box, "
          f"{PRESETS['preview']['density']} vertices, studio), {variant}, {os.cpu_count()} CPUs, {n} frames, "
          f"best of {rounds} rounds")
    configs = (("one process", None), ("--workers 1", 1), ("--workers 2", 2))
    runs = {label: [] for label, _ in configs}
    for r in range(rounds):
        for label, workers in configs if r % 2 == 0 else configs[::-1]:
            runs[label].append(_render(face, poses, n, workers))
    rows = {label: (max(x[0] for x in v), max(x[1] for x in v), min(x[2] for x in v)) for label, v in runs.items()}
    for label, (e2e, steady, wall) in rows.items():
        print(f"  {label:12s} {e2e:5.2f} frames/s end to end ({wall:5.1f} s), {steady:5.2f} frames/s steady")
    base = rows["one process"][1]
    for label in ("--workers 1", "--workers 2"):
        print(f"  {label}: x{rows[label][0] / rows['one process'][0]:.2f} end to end, "
              f"x{rows[label][1] / base:.2f} steady against one process")
    frame = 1.0 / base
    per = min(_noop_overhead(n_noop) for _ in range(rounds))
    print(f"  scheduling overhead per frame (no-render jobs returning a {RES}x{RES} RGBA, one worker, {n_noop} "
          f"jobs): {1e3 * per:.1f} ms = {100 * per / frame:.1f} % of a preview frame ({frame:.3f} s; target < 5 %)")
    print(f"  load average at start {load:.1f}, at end {os.getloadavg()[0]:.1f} (a shared machine inflates wall times)")


if __name__ == "__main__":
    main()
