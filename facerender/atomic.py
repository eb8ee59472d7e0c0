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
import errno
import os
import secrets
import tempfile
from pathlib import Path

from .errors import InputError

__all__ = ["temp_name", "atomic_path", "write_text", "write_bytes", "clean_stale", "PARTIAL_SUFFIX",
           "output_folder", "output_file", "FolderLock", "LOCK_NAME", "as_write_error"]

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
    except OSError as exc:  # a full disk: say which file could not be written
        if exc.filename is None or str(exc.filename) == str(tmp):
            exc.filename = str(path)
        raise
    except Exception as exc:  # a library's own error for a full disk (OpenEXR, usd-core)
        err = as_write_error(exc, path)
        if err is None:
            raise
        raise err from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


#: What a library that reports a failed write as its own exception type (OpenEXR's and
#: usd-core's RuntimeError) says for each errno a full or read-only disk gives.
_WRITE_FAILURES = {e: os.strerror(e) for e in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS)}


def as_write_error(exc: BaseException, path: str | Path) -> OSError | None:
    """The OSError a library's write failure stands for (``No space left on device`` in
    its message), naming ``path``; None when ``exc`` is not one.

    >>> as_write_error(RuntimeError("Failed to write pixel data ... No space left on device."), "a.exr")
    OSError(28, 'No space left on device')
    >>> as_write_error(RuntimeError("bad channel"), "a.exr") is None
    True
    """
    if isinstance(exc, OSError):
        return exc
    text = str(exc)
    for code, reason in _WRITE_FAILURES.items():
        if reason in text:
            return OSError(code, reason, str(path))
    return None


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


def _os_reason(exc: OSError) -> str:
    if exc.errno == errno.EROFS:
        return "it is on a read-only file system"
    if exc.errno in (errno.EACCES, errno.EPERM):
        return "permission denied (a read-only folder?)"
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return "the disk is full"
    return exc.strerror or str(exc)


def output_folder(path: str | Path, what: str = "--out") -> Path:
    """Make ``path`` a folder that files can be written into, or say why not.

    Creates it (and its parents), then writes and removes a probe file in it, so a
    read-only folder, a read-only file system or a full disk is found before any work.

    Raises
    ------
    InputError
        One line: ``--out out/x: is a file, not a folder``, ``... cannot be written:
        permission denied``.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{what} {path}: is a file, not a folder; name a folder (it is created)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:  # a parent is a file
        raise InputError(f"{what} {path}: a part of the path is a file, not a folder") from None
    except NotADirectoryError:
        raise InputError(f"{what} {path}: a part of the path is a file, not a folder") from None
    except OSError as exc:
        raise InputError(f"{what} {path}: cannot be created: {_os_reason(exc)}") from None
    try:
        fd, probe = tempfile.mkstemp(dir=path, prefix=".probe.", suffix=PARTIAL_SUFFIX)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"{what} {path}: cannot be written: {_os_reason(exc)}") from None
    return path


def output_file(path: str | Path, what: str = "--out") -> Path:
    """Check that ``path`` can be written as a file (its folder made and writable, the
    path itself not a folder); see :func:`output_folder`."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{what} {path}: is a folder; name a file")
    output_folder(path.parent if str(path.parent) else Path("."), f"{what} {path}: the folder")
    return path


#: The lock file a writer holds in an output folder while it writes there.
LOCK_NAME = ".facerender.lock"


class FolderLock:
    """One writer per output folder: an exclusive ``flock`` on ``FOLDER/.facerender.lock``.

    The kernel drops the lock when its process dies (``kill -9`` included), so a lock
    is never stale; the file holds the holder's PID for the message a second writer
    gets. :meth:`release` removes the file. Use as a context manager, or call
    :meth:`acquire` / :meth:`release`.

    Raises
    ------
    InputError
        ``out/demo is in use by another facerender process (PID 1234)``.
    """

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.path = self.folder / LOCK_NAME
        self._fd: int | None = None

    def acquire(self) -> "FolderLock":
        import fcntl

        for _ in range(100):  # the holder may remove the file between our open and flock
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid = os.read(fd, 32).decode("ascii", "replace").strip() or "unknown"
                os.close(fd)
                raise InputError(f"{self.folder} is in use by another facerender process (PID {pid}); "
                                 "wait for it to finish, or write somewhere else") from None
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                self._fd = fd
                return self
            os.close(fd)
        raise InputError(f"{self.folder}: cannot take the lock {LOCK_NAME}")

    def release(self) -> None:
        if self._fd is None:
            return
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()
        os.close(self._fd)
        self._fd = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()
