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
