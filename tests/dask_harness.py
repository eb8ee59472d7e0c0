"""A real Dask cluster on 127.0.0.1 for the tests: ``dask scheduler`` and ``dask worker``
processes started from the project's venv, as a user would start them.

Each worker is its own ``dask worker --no-nanny`` process (a fresh interpreter: nothing
forked from a process that loaded Dr.Jit), one thread, so that a test can kill exactly
one of them with SIGKILL while it renders.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

DASK = Path(sys.executable).parent / "dask"
# How long a scheduler or a worker may take to come up on a busy 2-core machine (s).
START_TIMEOUT = 60.0


class LocalDaskCluster:
    """``with LocalDaskCluster(tmp_path, workers=2) as c: ... c.address ... c.kill_worker(0)``."""

    def __init__(self, folder: Path, workers: int = 2):
        self.folder = Path(folder)  # also the workers' working folder (not the client's)
        self.n = workers
        self.scheduler = None
        self.workers: list[subprocess.Popen] = []
        self.address = None

    def _spawn(self, args, log):
        env = dict(os.environ, PYTHONUNBUFFERED="1", OMP_NUM_THREADS="1")
        return subprocess.Popen([str(DASK), *args], stdout=open(self.folder / log, "wb"), stderr=subprocess.STDOUT,
                                env=env, cwd=self.folder, start_new_session=True)

    def __enter__(self):
        self.folder.mkdir(parents=True, exist_ok=True)
        info = self.folder / "scheduler.json"
        self.scheduler = self._spawn(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                      "--scheduler-file", str(info)], "scheduler.log")
        deadline = time.monotonic() + START_TIMEOUT
        while not info.exists():
            if self.scheduler.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"dask scheduler did not start: {(self.folder / 'scheduler.log').read_text()}")
            time.sleep(0.1)
        time.sleep(0.1)  # the file is written whole, but give the writer its close
        self.address = json.loads(info.read_text())["address"]
        for i in range(self.n):
            self.workers.append(self._spawn(
                ["worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                 "--name", f"w{i}", "--memory-limit", "0", "--death-timeout", "60"], f"worker{i}.log"))
        self.wait_for_workers(self.n)
        return self

    def wait_for_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout=START_TIMEOUT) as client:
            client.wait_for_workers(n, timeout=START_TIMEOUT)

    def kill_worker(self, i: int) -> None:
        """SIGKILL worker ``i``: no goodbye to the scheduler, its tasks in flight are lost."""
        self.workers[i].send_signal(signal.SIGKILL)
        self.workers[i].wait()

    def log(self, name: str) -> str:
        return (self.folder / name).read_text(errors="replace")

    def __exit__(self, *exc):
        for p in self.workers:  # test processes: no graceful goodbye needed
            if p.poll() is None:
                p.kill()
        if self.scheduler is not None and self.scheduler.poll() is None:
            self.scheduler.terminate()
        for p in self.workers + [self.scheduler]:
            if p is not None:
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        return False
