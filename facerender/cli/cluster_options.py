"""The cluster options every batch command shares: ``--scheduler`` and ``--workers``."""

from __future__ import annotations

from ..errors import InputError

__all__ = ["add_cluster_arguments", "cluster_from_args"]


def add_cluster_arguments(p) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="send the frames to a running Dask cluster (`dask scheduler` + `dask worker`s; docs/cluster.md)")
    g.add_argument("--workers", type=int, metavar="N", help="start a local Dask cluster of N worker processes")


def cluster_from_args(args) -> tuple[str | None, int | None]:
    """(scheduler address, worker count); InputError for a malformed one."""
    scheduler, workers = getattr(args, "scheduler", None), getattr(args, "workers", None)
    if scheduler is not None and not (scheduler.startswith(("tcp://", "tls://")) and ":" in scheduler[6:]):
        raise InputError(f"--scheduler expects tcp://HOST:PORT (what `dask scheduler` prints), got {scheduler!r}")
    if workers is not None and not 1 <= workers <= 256:
        raise InputError(f"--workers must be between 1 and 256, got {workers}")
    return scheduler, workers
