"""Running jobs on a Dask cluster: the same jobs, worker and sink as :func:`~.local.run_local`.

The cluster is Dask's distributed scheduler (``dask scheduler``, ``dask worker`` on any
number of machines; ``--workers N`` starts one on this machine,
:class:`distributed.LocalCluster`, its worker processes spawned, never forked: Dr.Jit and
fork do not mix). The client sends each worker process a *recipe*, a small picklable
callable that builds the worker (sets up Mitsuba, tessellates the face, loads the scene);
the process builds it on its first job and reuses it for every job after. Results come
back to the client as data (arrays), and the client's sink writes them atomically: the
workers need no shared file system and write nothing.

Faults: a worker that dies mid-frame (killed, out of memory) loses nothing; the scheduler
gives its frames to another worker (Dask retries a task whose worker died up to
``distributed.scheduler.allowed-failures`` times). A worker that cannot build its
renderer or render a frame (no libLLVM, a bad scene) raises :class:`ClusterError` with
one line, naming the worker; so does a cluster without workers, instead of waiting for
ever. Ctrl-C cancels every frame still queued; the frames written are whole files.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import sys
import time
import uuid

__all__ = ["ClusterError", "connect", "run_dask", "CONNECT_TIMEOUT", "NO_WORKER_TIMEOUT"]

#: Seconds for the first worker to join the scheduler (reaching the scheduler itself takes
#: Dask's ``distributed.comm.timeouts.connect``).
CONNECT_TIMEOUT = 60.0
#: Seconds a run may go on with no worker alive before it stops with an error.
NO_WORKER_TIMEOUT = 120.0
# The progress bar's refresh while no frame arrives (s).
_POLL = 0.2

# The worker this process built, by recipe token (one at a time: a new run frees the old).
_BUILT: dict = {}


class ClusterError(RuntimeError):
    """A cluster run that cannot go on: one line saying what and where."""


def _where() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"{socket.gethostname()} pid {os.getpid()}"


def _run_job(recipe, token: str, job):
    """On a worker: build the worker once per process and recipe, then run ``job``."""
    worker = _BUILT.get(token)
    if worker is None:
        _BUILT.clear()
        try:
            worker = recipe()
        except Exception as exc:
            raise ClusterError(f"worker {_where()} cannot build its renderer: {type(exc).__name__}: {exc}") from None
        _BUILT[token] = worker
    try:
        return worker(job)
    except Exception as exc:
        raise ClusterError(f"worker {_where()} failed on {job.name}: {type(exc).__name__}: {exc}") from None


def _identity(x):
    return x


@contextlib.contextmanager
def connect(scheduler: str | None = None, workers: int | None = None, quiet: bool = True):
    """A :class:`distributed.Client` of a running scheduler, or of a local cluster.

    Parameters
    ----------
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running ``dask scheduler``.
    workers : int, optional
        Without ``scheduler``: start a cluster of this many worker processes here (one
        thread each), closed again on exit.

    Raises
    ------
    ClusterError
        The scheduler cannot be reached, or no worker joins it within CONNECT_TIMEOUT.
    """
    import dask
    from distributed import Client, LocalCluster

    if (scheduler is None) == (workers is None):
        raise ValueError("give a scheduler address or a number of workers")
    if quiet:
        for name in ("distributed", "distributed.client", "distributed.worker", "distributed.nanny",
                     "distributed.scheduler", "distributed.core", "distributed.comm"):
            logging.getLogger(name).setLevel(logging.ERROR)
    with dask.config.set({"distributed.worker.multiprocessing-method": "spawn"}):
        cluster = None
        try:
            if scheduler is not None:
                try:
                    # Dask's own connect timeout (30 s; DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT)
                    client = Client(scheduler, timeout=dask.config.get("distributed.comm.timeouts.connect"))
                except (OSError, TimeoutError) as exc:
                    raise ClusterError(f"cannot reach the Dask scheduler at {scheduler}: {exc}; start one with "
                                       "`dask scheduler` and give its tcp://HOST:PORT") from None
            else:
                cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=":0",  # any free port: never 8787
                                       memory_limit=0,
                                       silence_logs=logging.ERROR if quiet else logging.WARNING)
                client = Client(cluster)
            try:
                client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
            except TimeoutError:
                client.close()
                raise ClusterError(f"no Dask worker joined the scheduler at {client.scheduler.address} within "
                                   f"{CONNECT_TIMEOUT:g} s; start workers with `dask worker "
                                   f"{client.scheduler.address}`") from None
            try:
                yield client
            finally:
                client.close()
        finally:
            if cluster is not None:
                cluster.close()


def _alive(client) -> int:
    try:
        return len(client.scheduler_info(n_workers=-1)["workers"])
    except TypeError:  # older distributed: no n_workers argument
        return len(client.scheduler_info()["workers"])
    except Exception:
        return 0


def run_dask(jobs, recipe, sink, *, client, progress: bool = True, desc: str = "render", on_frame=None,
             skipped: int = 0, retries: int = 1) -> dict:
    """Run ``jobs`` on the cluster behind ``client``; hand each result to ``sink.write``.

    Parameters
    ----------
    jobs : list of FrameJob (or any picklable jobs with ``name``)
    recipe : picklable callable() -> worker
        Builds the worker in a worker process (once per process).
    sink : FrameSink or MeshSink
        Written in this process, in the order results arrive.
    client : distributed.Client
    progress : bool
        A tqdm bar on stderr: frames done, and the workers alive.
    on_frame : callable(k), optional
        Called after frame k is handed to the sink.
    skipped : int
        Frames already done (the bar starts there).
    retries : int
        Extra tries of a frame whose worker raised (a worker that died is retried by the
        scheduler regardless).

    Returns
    -------
    dict
        ``files`` (in arrival order) and ``timings`` (the workers' stages per frame, the
        sink's, and ``wait``: this process waiting for results).
    """
    from distributed import as_completed
    from distributed.scheduler import KilledWorker
    from tqdm import tqdm

    token = uuid.uuid4().hex
    timings: dict = {"wait": []}
    files = []
    bar = tqdm(total=len(jobs) + skipped, initial=skipped, unit="frame", disable=not progress, desc=desc,
               file=sys.stderr)
    alive = _alive(client)
    bar.set_postfix_str(f"workers={alive}")
    # The recipe as a task of its own: its result lives on a worker, every frame depends on
    # it (fetched once per worker), and if its holder dies the scheduler recomputes it.
    held = client.submit(_identity, recipe, key=f"recipe-{token}", pure=False)
    futures = [client.submit(_run_job, held, token, job, key=f"{desc}-{job.name}-{token}", retries=retries,
                             pure=False) for job in jobs]
    names = {f.key: job.name for f, job in zip(futures, jobs)}
    pending = as_completed(futures)
    last_worker_seen = time.monotonic()
    try:
        while not pending.is_empty():
            t = time.perf_counter()
            batch = pending.next_batch(block=False) if pending.has_ready() else []
            if not batch:
                time.sleep(_POLL)
                alive = _alive(client)
                bar.set_postfix_str(f"workers={alive}")
                now = time.monotonic()
                if alive:
                    last_worker_seen = now
                elif now - last_worker_seen > NO_WORKER_TIMEOUT:
                    raise ClusterError(f"no Dask worker alive for {NO_WORKER_TIMEOUT:g} s; "
                                       f"{len(jobs) - len(files)} frames not rendered")
                continue
            for fut in batch:
                try:
                    result = fut.result()
                except KilledWorker:
                    raise ClusterError(f"the worker processes keep dying: {names.get(fut.key, fut.key)} was on every "
                                       "one of them that died (distributed.scheduler.allowed-failures + 1); a "
                                       "frame crashes the worker, see the workers' logs") from None
                timings["wait"].append(time.perf_counter() - t)
                fut.release()
                for k, v in getattr(result, "timings", {}).items():
                    timings.setdefault(k, []).append(v)
                files.append(sink.write(result))
                bar.update(1)
                if on_frame is not None:
                    on_frame(result.index)
                t = time.perf_counter()
            alive = _alive(client)
            bar.set_postfix_str(f"workers={alive}")
    except BaseException:
        client.cancel(futures + [held], force=True)
        sink.abort()
        raise
    finally:
        bar.close()
    client.cancel([held])
    sink.finish()
    for k, v in sink.timings.items():
        timings[k] = v
    return {"files": files, "timings": timings}
