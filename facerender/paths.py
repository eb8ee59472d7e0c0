"""Where the bundled data and scenes live, in a checkout or an installed package."""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["data_dir", "scenes_dir", "default_rig", "default_mask"]

_CHECKOUT = Path(__file__).resolve().parent.parent
_INSTALLED = Path(sys.prefix) / "share" / "facerender"


def _root() -> Path:
    # A checkout (editable install) has data/ beside the package; a wheel install puts it
    # under <prefix>/share/facerender (pyproject's data-files).
    if (_CHECKOUT / "data" / "rig").is_dir():
        return _CHECKOUT
    return _INSTALLED


def data_dir() -> Path:
    """The folder holding masks/, rig/ and scripts/."""
    return _root() / "data"


def scenes_dir() -> Path:
    """The folder holding the Mitsuba scene descriptions."""
    return _root() / "scenes"


def default_rig() -> Path:
    """The name file (.file) that lists the default mask and the four thesis AUs."""
    return data_dir() / "rig" / "face.file"


def default_mask() -> Path:
    """The default mask's .spl file."""
    return data_dir() / "masks" / "default.spl"
