"""Frames on a real Dask cluster: a worker killed mid-run, --workers, --resume, errors, Ctrl-C.

Every cluster here is real: ``dask scheduler`` and ``dask worker`` processes from the
venv on 127.0.0.1 (tests/dask_harness.py), or the local cluster ``--workers 2`` starts.
The frames are compared byte for byte with a render in one process (box filter, fixed
seed: SPEC.md section 7), so "complete and bit-identical" is checked, not assumed.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest

from dask_harness import LocalDaskCluster
from facerender.cli import main
from facerender.paths import data_dir
from facerender.render.exr import read_exr

pytestmark = pytest.mark.slow

SCRIPT = data_dir() / "scripts" / "demo.scr"
FRAMES = 12
# Tiny frames: the point is the scheduling, not the pixels (2 cores, two workers).
OPTIONS = ["--frames", f"0:{FRAMES - 1}", "--res", "40x40", "--spp", "4", "--filter", "box", "--density", "3000",
           "--scene", "facs", "--quiet"]
FACERENDER = [sys.executable, "-m", "facerender"]
# Seconds a cluster run of these frames may take on a busy 2-core machine before the test
# calls it hung.
RUN_TIMEOUT = 240


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """The frames rendered in this process, the local path."""
    out = tmp_path_factory.mktemp("local")
    assert main(["render", str(SCRIPT), "--out", str(out), "--no-preview", *OPTIONS]) == 0
    return out


def frames_in(out: Path) -> list[Path]:
    return sorted(out.glob("frame_*.exr"))


def assert_same_frames(out: Path, reference: Path) -> None:
    got = frames_in(out)
    assert [p.name for p in got] == [p.name for p in frames_in(reference)] and len(got) == FRAMES
    assert not list(out.glob(".*partial*")), "a temporary file was left behind"
    for p in got:
        mine, ref = p.read_bytes(), (reference / p.name).read_bytes()
        if mine != ref:  # say how: pixels or header
            a, ha, _ = read_exr(p)
            b, hb, _ = read_exr(reference / p.name)
            diff = {k for k in set(ha) | set(hb) if str(ha.get(k)) != str(hb.get(k))}
            pytest.fail(f"{p.name} differs from the local render: {int((a != b).sum())} pixels, header keys {diff}")


def wait_for_frames(out: Path, proc, n: int = 1, timeout: float = RUN_TIMEOUT) -> int:
    deadline = time.monotonic() + timeout
    while len(frames_in(out)) < n:
        assert proc.poll() is None, f"the render ended early: {proc.communicate()}"
        assert time.monotonic() < deadline, "no frame arrived"
        time.sleep(0.05)
    return len(frames_in(out))


def error_lines(stderr: str) -> list[str]:
    """stderr without the variant notice every render prints first."""
    return [s for s in stderr.strip().splitlines() if not s.startswith("facerender: variant")]


def spawned_workers(pid: int) -> list[psutil.Process]:
    """The worker processes a --workers cluster spawned under the command ``pid``."""
    out = []
    for p in psutil.Process(pid).children(recursive=True):
        try:
            if any("spawn_main" in part for part in p.cmdline()):
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def test_scheduler_survives_a_killed_worker_and_resumes(tmp_path, reference):
    out = tmp_path / "out"
    with LocalDaskCluster(tmp_path / "cluster", workers=2) as cluster:
        proc = subprocess.Popen([*FACERENDER, "render", str(SCRIPT), "--out", str(out), *OPTIONS,
                                 "--scheduler", cluster.address], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        done_at_kill = wait_for_frames(out, proc)
        cluster.kill_worker(0)  # SIGKILL: its frame in flight is lost with it
        _, err = proc.communicate(timeout=RUN_TIMEOUT)
        assert proc.returncode == 0, err
        assert done_at_kill < FRAMES  # the kill came while frames were still to come
        assert f"{FRAMES} frames written" in err
        assert_same_frames(out, reference)

        # --resume: delete three frames and truncate one; exactly those four render again
        for k in (3, 6, 8):
            (out / f"frame_{k:04d}.exr").unlink()
        (out / "frame_0010.exr").write_bytes(b"not an EXR")
        loud = [o for o in OPTIONS if o != "--quiet"]  # with the progress bar this time
        run = subprocess.run([*FACERENDER, "render", str(SCRIPT), "--out", str(out), *loud, "--resume",
                              "--scheduler", cluster.address], capture_output=True, text=True, timeout=RUN_TIMEOUT)
        assert run.returncode == 0, run.stderr
        assert f"4 frames written to {out}, {FRAMES - 4} already complete" in run.stderr
        assert f"{FRAMES}/{FRAMES}" in run.stderr and "workers=1" in run.stderr  # frames done, workers alive
        assert_same_frames(out, reference)


def test_local_workers_survive_a_killed_worker(tmp_path, reference):
    out = tmp_path / "out"
    proc = subprocess.Popen([*FACERENDER, "render", str(SCRIPT), "--out", str(out), *OPTIONS, "--workers", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    done_at_kill = wait_for_frames(out, proc)
    victims = spawned_workers(proc.pid)
    assert len(victims) == 2, "two spawned worker processes"
    victims[0].kill()
    _, err = proc.communicate(timeout=RUN_TIMEOUT)
    assert proc.returncode == 0, err
    assert done_at_kill < FRAMES
    assert_same_frames(out, reference)
    assert (out / "preview.mp4").stat().st_size > 0 and (out / "contact_sheet.png").is_file()
    assert not [p for p in spawned_workers(os.getpid())], "the local cluster is gone"


def test_a_worker_that_cannot_render_says_so_once(tmp_path, dask_cluster):
    # The client reads ./look.toml; the workers run elsewhere and lack it (a scene file
    # missing on their machine): one line naming the worker and the reason, exit 1.
    client_dir = tmp_path / "client"
    client_dir.mkdir()
    (client_dir / "look.toml").write_text((data_dir().parent / "scenes" / "facs.toml").read_text())
    options = [o if o != "facs" else "look.toml" for o in OPTIONS]
    run = subprocess.run([*FACERENDER, "render", str(SCRIPT), "--out", "out", *options, "--scheduler",
                          dask_cluster.address], capture_output=True, text=True, cwd=client_dir, timeout=RUN_TIMEOUT)
    assert run.returncode == 1, run.stderr
    lines = error_lines(run.stderr)
    assert len(lines) == 1, run.stderr
    assert "cannot build its renderer" in lines[0] and "look.toml" in lines[0] and "tcp://127.0.0.1:" in lines[0]
    assert not frames_in(client_dir / "out")


def test_no_scheduler_is_one_line(tmp_path):
    run = subprocess.run([*FACERENDER, "render", str(SCRIPT), "--out", str(tmp_path), *OPTIONS, "--scheduler",
                          "tcp://127.0.0.1:9"], capture_output=True, text=True, timeout=RUN_TIMEOUT,
                         env=dict(os.environ, DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT="2s"))
    assert run.returncode == 1 and len(error_lines(run.stderr)) == 1, run.stderr
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in run.stderr


#: The demo script's frames: the Ctrl-C test renders all of them, so the signal always lands
#: while frames remain (at 12 tiny frames a quick machine could finish before it arrived).
DEMO_FRAMES = 97
#: Its samples a pixel: with one render kernel a 4-spp 40x40 frame takes ~0.1 s, and on a
#: loaded machine all 97 frames once reached the client in one burst, before the signal.
#: At 256 spp a frame is ~0.5 s of the worker's; the test still stops after the first.
CTRL_C_SPP = "256"


def test_ctrl_c_cancels_cleanly(tmp_path):
    options = [*OPTIONS]
    options[options.index("--frames") + 1] = f"0:{DEMO_FRAMES - 1}"
    options[options.index("--spp") + 1] = CTRL_C_SPP
    for attempt in range(3):
        out = tmp_path / f"out{attempt}"
        proc = subprocess.Popen([*FACERENDER, "render", str(SCRIPT), "--out", str(out), *options, "--workers", "1"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_for_frames(out, proc)
        workers = spawned_workers(proc.pid)
        assert workers
        sent = time.time()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        if proc.returncode == 130:
            break
        # On a loaded machine the frames can reach the client in one burst, all before the
        # signal: then try again. A frame written after the signal means it was ignored.
        late = [p.name for p in frames_in(out) if p.stat().st_mtime > sent + 0.5]
        assert proc.returncode == 0 and len(frames_in(out)) == DEMO_FRAMES and not late, (proc.returncode, late, err)
    assert proc.returncode == 130 and "interrupted" in err, err
    assert len(frames_in(out)) < DEMO_FRAMES
    assert not list(out.glob(".*partial*"))
    for p in frames_in(out):  # every file there is whole
        rgba, header, _ = read_exr(p)
        assert rgba.shape == (40, 40, 4) and np.isfinite(rgba).all() and "settingsHash" in header
    gone, alive = psutil.wait_procs(workers, timeout=30)
    assert not alive, "worker processes outlived the command"


def test_regress_on_a_cluster_matches_the_goldens(tmp_path, dask_cluster):
    run = subprocess.run([*FACERENDER, "regress", "--case", "au1", "--case", "demo-f35", "--out", str(tmp_path),
                          "--scheduler", dask_cluster.address], capture_output=True, text=True, timeout=RUN_TIMEOUT,
                         cwd=data_dir().parent)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "all 2 case(s) match their goldens" in run.stdout
    assert run.stdout.count("FLIP 0.00000") == 2  # as close to the goldens as a local run


class _Crasher:
    """A worker whose process dies on frame 2 (a crash in native code, as it were)."""

    def __call__(self, job):
        from facerender.jobs.workers import FrameResult

        if job.index == 2:
            os._exit(3)
        return FrameResult(job.index, job.name, np.zeros((2, 2, 4), np.float32), {}, {})


def _crasher():
    return _Crasher()


class _Keep:
    timings: dict = {}

    def __init__(self):
        self.got, self.aborted = [], False

    def write(self, result):
        self.got.append(result.index)
        return result.name

    def finish(self):
        pass

    def abort(self):
        self.aborted = True


def test_a_frame_that_kills_every_worker_stops_with_one_line():
    import cloudpickle
    import dask

    from facerender.jobs.cluster import ClusterError, connect, run_dask
    from facerender.jobs.plan import FrameJob

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import the tests
    jobs = [FrameJob(k, {}, f"frame_{k:04d}.exr") for k in range(4)]
    sink = _Keep()
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        with connect(workers=1) as client:
            # Dask cannot tell which of a dead worker's frames killed it: a frame it held names it
            with pytest.raises(ClusterError, match=r"worker processes keep dying: frame_000[0-3]\.exr was on"):
                run_dask(jobs, _crasher, sink, client=client, progress=False)
    assert sink.aborted and 2 not in sink.got


class _Who:
    """A worker that says which process and which build made each frame."""

    def __init__(self):
        self.build = (os.getpid(), id(self))

    def __call__(self, job):
        from facerender.jobs.workers import FrameResult

        time.sleep(0.02)
        return FrameResult(job.index, job.name, np.zeros((2, 2, 4), np.float32), {}, {}, {"who": self.build})


def _who():
    return _Who()


def test_each_worker_process_builds_its_worker_once():
    import cloudpickle

    from facerender.jobs.cluster import connect, run_dask
    from facerender.jobs.plan import FrameJob

    # A recipe from this module, sent by value (the workers cannot import the tests; a
    # scheduler process of its own could not unpickle it either: hence connect(workers=)).
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    jobs = [FrameJob(k, {}, f"frame_{k:04d}.exr") for k in range(40)]
    sink = _Keep()
    with connect(workers=2) as client:
        run = run_dask(jobs, _who, sink, client=client, progress=False)
    builds = run["timings"]["who"]
    assert sorted(sink.got) == list(range(40)) and len(builds) == 40
    pids = {pid for pid, _ in builds}
    assert len(set(builds)) == len(pids) <= 2  # one build per process, reused for every frame it got
