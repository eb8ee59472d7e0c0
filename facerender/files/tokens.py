"""A token reader shared by the thesis' ASCII files (.au, .mus, .file, .scr).

The thesis' files are whitespace-separated values; A.2.1 lays them out a few to a line,
but nothing depends on the line breaks, so a file written one token per line reads the
same as one written several to a line. ``#`` starts a comment that runs to the end of
the line (our own files may carry them; the thesis' files have none).

Every value is taken with a description of what it is, so that a bad one stops with one
:class:`~facerender.errors.InputError` naming the file, the line and the expectation:
``au1.au:4: expected a float for zipmax, got 'x'``.

Paths named inside a file resolve with one rule, :func:`resolve_reference`.
"""

from __future__ import annotations

import math
from pathlib import Path, PurePosixPath

from ..errors import InputError

__all__ = ["Tokens", "is_number", "resolve_reference", "format_float"]


class Tokens:
    """The tokens of one file, each with its 1-based line number.

    Parameters
    ----------
    path : Path
        The file; read whole on construction. A missing or unreadable file is an
        InputError (``"<what> not found: PATH"``).
    what : str
        What the file is, for the not-found message (``"muscle file"``).
    """

    def __init__(self, path: str | Path, what: str = "file"):
        self.path = Path(path)
        try:
            text = self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise InputError(f"{what} not found: {self.path}", self.path) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read {what}: {exc}", self.path) from None
        self.items: list[tuple[str, int]] = []
        for number, line in enumerate(text.splitlines(), start=1):
            for word in line.split("#", 1)[0].split():
                self.items.append((word, number))
        self.pos = 0
        self.last_line = len(text.splitlines()) or 1

    # -- looking -------------------------------------------------------------------
    def at_end(self) -> bool:
        return self.pos >= len(self.items)

    def peek(self, ahead: int = 0) -> tuple[str, int] | None:
        """The token ``ahead`` places on, and its line, or None past the end."""
        i = self.pos + ahead
        return self.items[i] if i < len(self.items) else None

    def line(self) -> int:
        """The line of the next token (or the last line at the end of the file)."""
        nxt = self.peek()
        return nxt[1] if nxt is not None else self.last_line

    def error(self, message: str, line: int | None = None) -> InputError:
        return InputError(message, self.path, self.line() if line is None else line)

    # -- taking --------------------------------------------------------------------
    def word(self, what: str) -> tuple[str, int]:
        """The next token as text, with its line; InputError at the end of the file."""
        if self.at_end():
            raise self.error(f"expected {what}, found the end of the file")
        item = self.items[self.pos]
        self.pos += 1
        return item

    def text(self, what: str) -> str:
        return self.word(what)[0]

    def float(self, what: str) -> float:
        """The next token as a finite float (``-.1045`` is fine)."""
        word, line = self.word(f"a float for {what}")
        try:
            value = float(word)
        except ValueError:
            raise self.error(f"expected a float for {what}, got {word!r}", line) from None
        if not math.isfinite(value):
            raise self.error(f"expected a finite float for {what}, got {word!r}", line)
        return value

    def int(self, what: str, low: int | None = None, high: int | None = None) -> int:
        """The next token as an integer in [low, high] (either bound optional)."""
        word, line = self.word(f"an integer for {what}")
        try:
            value = int(word)
        except ValueError:
            raise self.error(f"expected an integer for {what}, got {word!r}", line) from None
        if (low is not None and value < low) or (high is not None and value > high):
            span = f"in {low}..{high}" if low is not None and high is not None else (
                f">= {low}" if low is not None else f"<= {high}")
            raise self.error(f"expected {what} {span}, got {value}", line)
        return value

    def vector(self, what: str, n: int = 3) -> tuple[float, ...]:
        return tuple(self.float(f"{what} ({'xyz'[i] if n == 3 else i})") for i in range(n))

    def reference(self, folder: Path, kind: str, count: int, found: int, of: str = "") -> tuple[str, Path]:
        """The next token as the name of a ``kind`` file, resolved and checked to exist.

        It is the ``found``-th (0-based) of ``count`` such names, ``of`` saying of what
        (``" for the left affector 1 of 2"``): a number or the end of the file in its
        place means the list is short. Returns ``(name as written, resolved path)``.
        """
        expected = f"expected {count} {kind}s{of}, found {found}"
        if self.at_end():
            raise self.error(expected)
        ref, line = self.word(f"a {kind} name")
        if is_number(ref):
            raise self.error(f"{expected} (then {ref!r})", line)
        target = resolve_reference(folder, ref)
        if not target.is_file():
            raise InputError(f"{kind} not found: {target} (named {ref!r})", self.path, line)
        return ref, target

    def expect_end(self, what: str) -> None:
        """InputError if anything is left after the last value of ``what``."""
        if not self.at_end():
            word, line = self.items[self.pos]
            raise self.error(f"expected the end of the {what}, got {word!r}", line)


def is_number(word: str | None) -> bool:
    """True when ``word`` reads as a float (a name where a number stands, or the reverse)."""
    try:
        float(word)
        return True
    except (TypeError, ValueError):
        return False


def resolve_reference(folder: Path, reference: str) -> Path:
    """The file a path written inside a thesis file names.

    One rule for every path in every file (name file -> .spl and .au; .au -> .mus): the
    path is relative to the folder of the file that names it, and a leading ``data/``
    component (the thesis' working folder, as in ``data/AU1L_0.mus``) is dropped.
    Absolute paths are kept. Writers that need a path whose first folder really is
    called ``data`` write it as ``./data/...``.

    >>> resolve_reference(Path("/rig"), "data/AU1L_0.mus").as_posix()
    '/rig/AU1L_0.mus'
    >>> resolve_reference(Path("/rig"), "../masks/default.spl").as_posix()
    '/rig/../masks/default.spl'
    """
    text = reference.replace("\\", "/")
    if PurePosixPath(text).is_absolute():
        return Path(text)
    parts = text.split("/")  # not PurePosixPath.parts: that drops the "." of "./data/..."
    if len(parts) > 1 and parts[0] == "data":
        parts = parts[1:]
    return Path(folder, *parts)


def format_float(value: float) -> str:
    """Shortest text that reads back as the same float (``0.258``, not ``0.25800000000000001``)."""
    text = repr(float(value))
    return "0.0" if text == "-0.0" else text
