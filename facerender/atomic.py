"""Atomic file writes: every file facerender writes appears complete or not at all.

One mechanism for every writer (thesis files, meshes, EXR frames, PNGs, sheets, goldens):
the bytes go to a hidden temporary file in the target's folder, named uniquely for this
process and call (``.NAME.PID.RANDOM.partial``), and are renamed over the target
(``os.replace``, atomic on POSIX within one file system). Two processes writing the same
target never share a temporary file; an interrupted write leaves at most a
``*.partial`` file, which :func:`clean_stale` removes.

>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> write_text(d / "a.txt", "hello\\n").read_text()
'hello\\n'
>>> sorted(p.name for p in d.iterdir())
['a.txt']
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

__all__ = ["temp_name", "atomic_path", "write_text", "write_bytes", "clean_stale", "PARTIAL_SUFFIX"]

#: Every temporary file ends so; :func:`clean_stale` matches ``.*<PARTIAL_SUFFIX>``.
PARTIAL_SUFFIX = ".partial"


def temp_name(path: str | Path) -> Path:
    """A fresh hidden temporary path beside ``path``, unique to this process and call.

    The target's suffix is kept last-but-one (``.frame_0001.exr.123.ab12cd.partial``) so a
    reader that sniffs the suffix is never confused, and a stale one is easy to spot.
    """
    path = Path(path)
    return path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(3)}{PARTIAL_SUFFIX}")


@contextlib.contextmanager
def atomic_path(path: str | Path, mkdir: bool = True):
    """Yield a temporary path to write; on success rename it over ``path``.

    The body writes the whole file to the yielded path (any library that takes a path:
    OpenEXR, PIL, numpy). On an exception the temporary file is removed and ``path`` is
    left as it was.

    Parameters
    ----------
    path : str or Path
        The target.
    mkdir : bool
        Create the target's folder first.
    """
    path = Path(path)
    if mkdir:
        path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_name(path)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically; returns ``path``."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding=encoding)
    return Path(path)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns ``path``."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def clean_stale(folder: str | Path, recursive: bool = True) -> list[Path]:
    """Remove temporary files left in ``folder`` by interrupted writes; returns them.

    Only call this where no other process writes (the caller holds the folder, e.g. a
    render's output lock).
    """
    folder = Path(folder)
    if not folder.is_dir():
        return []
    pattern = f"**/.*{PARTIAL_SUFFIX}" if recursive else f".*{PARTIAL_SUFFIX}"
    removed = []
    for p in folder.glob(pattern):
        if p.is_file():
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
                removed.append(p)
    return removed
