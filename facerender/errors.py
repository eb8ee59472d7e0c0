"""One exception type for bad input: it carries the file, the line and what was expected.

The CLI turns it into one line, ``FILE:LINE: message``, and exit code 2.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["InputError", "shorten", "SHOWN_CHARS"]

#: A value quoted in a message is cut to this many characters (a 20 MB token is one short line).
SHOWN_CHARS = 40


class InputError(Exception):
    """Bad input from a file, a command line option or the editor's page.

    Parameters
    ----------
    message : str
        What was wrong and what was expected, e.g. ``"expected an integer, got 'x'"``.
    path : str or Path, optional
        The file that holds the bad input; None for a command-line option.
    line : int, optional
        1-based line number in ``path``; None when the whole file is at fault
        (missing, truncated).
    """

    def __init__(self, message: str, path: str | Path | None = None, line: int | None = None):
        self.message = message
        self.path = None if path is None else Path(path)
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.path is None:
            return self.message
        where = f"{self.path}:{self.line}" if self.line is not None else f"{self.path}"
        return f"{where}: {self.message}"


def shorten(text, limit: int = SHOWN_CHARS) -> str:
    """``repr(text)``, cut to ``limit`` characters with the full length said.

    Every message that quotes what a file or an option gave goes through this, so a
    huge bad token still makes one short line.

    >>> shorten("x")
    "'x'"
    >>> shorten("9" * 1000, 8)
    "'99999999...' (1000 characters)"
    """
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    quoted = repr(text[:limit])
    return f"{quoted[:-1]}...{quoted[-1]} ({len(text)} characters)"
