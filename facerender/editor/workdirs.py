"""The folders the editor may read and write: the ``--workdir`` folders, nothing else.

A path typed into the page is resolved (``..`` and symbolic links followed) and must land
inside one of them; anything else is an :class:`~facerender.errors.InputError` whose
message goes back to the page.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError

__all__ = ["Workdirs"]


class Workdirs:
    """The allowed folders; relative paths from the page are taken from the first one.

    Parameters
    ----------
    folders : sequence of str or Path
        Existing folders (the command line's ``--workdir``; default the current folder).

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> w = Workdirs([root])
    >>> w.resolve("a.scr", suffix=".scr") == (root / "a.scr").resolve()
    True
    >>> w.resolve("../x.scr", suffix=".scr")
    Traceback (most recent call last):
    ...
    facerender.errors.InputError: ../x.scr: is outside the editor's folders ...
    """

    def __init__(self, folders):
        folders = [Path(f).expanduser() for f in folders] or [Path.cwd()]
        for f in folders:
            if not f.is_dir():
                raise InputError("--workdir: not an existing folder", f)
        self.folders = tuple(f.resolve() for f in folders)

    def __str__(self) -> str:
        return ", ".join(str(f) for f in self.folders)

    def resolve(self, text: str, *, suffix: str | None = None, must_exist: bool = False) -> Path:
        """The real path that ``text`` names, checked to lie inside the folders.

        Parameters
        ----------
        text : str
            A path typed into the page; relative paths start in the first folder.
        suffix : str, optional
            Required file suffix, e.g. ``".scr"``.
        must_exist : bool
            Require an existing regular file (for reading).

        Raises
        ------
        InputError
            Empty, outside the folders, wrong suffix, missing file, or a folder.
        """
        text = (text or "").strip()
        if not text or "\x00" in text:
            raise InputError("expected a file name")
        raw = Path(text).expanduser()
        full = (raw if raw.is_absolute() else self.folders[0] / raw).resolve()
        if not any(full == f or f in full.parents for f in self.folders):
            raise InputError(f"is outside the editor's folders ({self}); give a path inside one", text)
        if suffix is not None and full.suffix.lower() != suffix:
            raise InputError(f"expected a {suffix} file", text)
        if full.is_dir():
            raise InputError("is a folder; expected a file", text)
        if must_exist and not full.is_file():
            raise InputError("no such file", text)
        if not must_exist and not full.parent.is_dir():
            raise InputError("its folder does not exist", text)
        return full
