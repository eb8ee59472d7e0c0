import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import pytest


@pytest.fixture(scope="session")
def mitsuba_variant():
    """Mitsuba set up once for the session (libLLVM, the variant, the plugins): the
    entry point's call, as every facerender command makes it. Returns the variant."""
    from facerender.render import setup

    return setup(quiet=True)


@pytest.fixture(scope="session")
def dask_cluster(tmp_path_factory):
    """A real Dask cluster (``dask scheduler`` + two ``dask worker`` processes from the venv,
    on 127.0.0.1) shared by the tests that only use it; a test that kills a worker starts
    its own (tests/dask_harness.py)."""
    from dask_harness import LocalDaskCluster

    with LocalDaskCluster(tmp_path_factory.mktemp("dask-cluster"), workers=2) as cluster:
        yield cluster
