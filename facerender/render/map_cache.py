"""The procedural maps' cache: made once per mask, kept in this process and on disk.

The film look's maps (:mod:`.skin_maps`, :mod:`.wrinkles`) take seconds to paint at film
size and depend only on the rest mask and their parameters, so they are made once and
kept: in memory (the last set of each kind) and as an ``.npz`` under
``$XDG_CACHE_HOME/facerender/<kind>/`` (default ``~/.cache``), named for a hash of the
mask's knots, control points and trims, the parameters and facerender's version; written
atomically, so a render farm's workers may share the folder. A file that does not read
back is made again; a folder that cannot be written leaves the memory copy.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

__all__ = ["cached_arrays", "cache_dir", "mask_digest"]

_memory: dict = {}


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/facerender`` (default ``~/.cache/facerender``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "facerender"


def mask_digest(mask) -> bytes:
    """The bytes of everything a rest mask's maps depend on (knots, points, trims)."""
    parts = [mask.control_points, mask.u_knots, mask.v_knots, *[t.points for t in mask.holes]]
    return b"".join(np.ascontiguousarray(a, np.float64).tobytes() for a in parts)


def cached_arrays(kind: str, key: tuple, make) -> dict:
    """``make()`` (a dict of arrays) for ``key``, from memory or disk when made before.

    ``key``'s items are hashed: a mask (:func:`mask_digest`) or anything with a stable
    ``repr``.
    """
    from .. import __version__
    from ..atomic import atomic_path

    h = hashlib.sha256(f"{kind}/{__version__}".encode())
    for item in key:
        h.update(mask_digest(item) if hasattr(item, "control_points") else repr(item).encode())
    digest = h.hexdigest()[:24]
    hit = _memory.get(kind)
    if hit is not None and hit[0] == digest:
        return hit[1]
    path = cache_dir() / kind / f"{digest}.npz"
    arrays = None
    if path.is_file():
        try:
            with np.load(path) as z:
                arrays = {k: z[k] for k in z.files}
        except (OSError, ValueError, EOFError):
            arrays = None  # truncated or foreign: make it again
    if arrays is None:
        arrays = make()
        try:
            with atomic_path(path) as tmp, open(tmp, "wb") as f:
                np.savez(f, **arrays)
        except OSError:
            pass  # a read-only cache folder: keep the memory copy
    _memory[kind] = (digest, arrays)
    return arrays
