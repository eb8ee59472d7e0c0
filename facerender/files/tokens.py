"""A token reader shared by the thesis' ASCII files (.au, .mus, .file, .scr), and the one
way every input file is opened (:func:`read_input`).

The thesis' files are whitespace-separated values; A.2.1 lays them out a few to a line,
but nothing depends on the line breaks, so a file written one token per line reads the
same as one written several to a line. ``#`` starts a comment that runs to the end of
the line (our own files may carry them; the thesis' files have none).

Every value is taken with a description of what it is and the range it must lie in
(:mod:`facerender.limits`), so that a bad one stops with one
:class:`~facerender.errors.InputError` naming the file, the line and the expectation,
quoting the value as the file gives it (shortened when it is long):
``au1.au:4: expected zipmax in (0, 100], got '1e308'``.

Paths named inside a file resolve with one rule, :func:`resolve_reference`.
"""

from __future__ import annotations

import math
import os
import re
import stat
from array import array
from pathlib import Path, PurePosixPath

from ..errors import SHOWN_CHARS, InputError, shorten
from ..limits import MAX_COORDINATE, MAX_COUNT, MAX_INPUT_BYTES, MIN_DIRECTION

__all__ = ["Tokens", "is_number", "is_integer", "resolve_reference", "format_float", "read_input", "regular_file", "existing_file", "split_lines", "check_reference", "MAX_NAME_CHARS", "given", "number_text",
           "span_text"]

# What a number looks like in our files: ASCII digits only (Python's float() and int()
# also take "1_000", "١٢" and "²"-free Unicode digits; str.isdigit() even takes "²").
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INT = re.compile(r"[+-]?[0-9]+")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
#: The longest name a file may give (a label, a hole, a patch).
MAX_NAME_CHARS = 64
# int() refuses longer digit strings (Python's 4300-digit limit); no count needs them.
_INT_DIGITS = 30


def read_input(path: str | Path, what: str = "file", limit: int = MAX_INPUT_BYTES,
               encoding: str = "utf-8") -> str:
    """The text of an input file: a regular file of at most ``limit`` bytes, decoded.

    Every reader opens its file through this. A FIFO, a device (``/dev/zero``) or a
    folder is refused before it is opened (reading one would never end, or fail
    obscurely); a file larger than ``limit`` is refused by its size; text that is not
    ``encoding`` is an error at the line of the first bad byte.

    Raises
    ------
    InputError
        ``"<what> not found"``, ``"... is a FIFO, not a regular file"``, ``"... is N
        bytes; the limit is M"``, ``"not UTF-8 text: byte 0xff at column 3"`` (at its line).
    """
    path = regular_file(path, what, limit)
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror or exc}", path) from None
    if len(data) > limit:  # it grew while we looked
        raise InputError(f"the {what} is more than {limit} bytes (the limit)", path)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        line_start = data.rfind(b"\n", 0, exc.start) + 1
        line = data.count(b"\n", 0, exc.start) + 1
        bad = data[exc.start:exc.start + 1].hex()
        raise InputError(f"not {exc.encoding.upper().replace('-SIG', '')} text: byte 0x{bad} at column "
                         f"{exc.start - line_start + 1}", path, line) from None


def regular_file(path: str | Path, what: str = "file", limit: int = MAX_INPUT_BYTES) -> Path:
    """``path``, checked to be a regular file of at most ``limit`` bytes (see
    :func:`read_input`, which reads it); for readers that open files themselves (images)."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{what} not found: {shorten(str(path), 200)}", path) from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror or exc}", path) from None
    if not stat.S_ISREG(st.st_mode):
        kind = ("a folder" if stat.S_ISDIR(st.st_mode) else "a FIFO" if stat.S_ISFIFO(st.st_mode)
                else "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
                else "a socket" if stat.S_ISSOCK(st.st_mode) else "not a file")
        raise InputError(f"expected the {what} to be a regular file; this is {kind}", path)
    if st.st_size > limit:
        raise InputError(f"the {what} is {st.st_size} bytes; the limit is {limit} bytes", path)
    return path


def existing_file(path: str | Path, what: str, limit: int = MAX_INPUT_BYTES) -> Path:
    """A file named on the command line: ``"<what> not found"`` when there is none, else
    :func:`regular_file`'s checks (a FIFO or a device in its place is refused)."""
    path = Path(path)
    if not os.path.lexists(path):
        raise InputError(f"{what} not found", path)
    return regular_file(path, what, limit)


def split_lines(text: str) -> list[str]:
    """The lines of ``text`` as an editor numbers them: split at ``\\n`` only (``\\r\\n``
    too), not at the form feeds and Unicode separators ``str.splitlines`` also splits at."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [line[:-1] if line.endswith("\r") else line for line in lines]


def given(word: str) -> str:
    """A number as the file gives it (``1e308``, ``0.2000001``), quoted and shortened when
    it is long (:func:`~facerender.errors.shorten`)."""
    return word if len(word) <= SHOWN_CHARS else shorten(word)


def number_text(value: float) -> str:
    """A number for a message: exact (``0.2000001``, never rounded to ``0.2``), and whole
    numbers without ``.0`` (``100``, ``1e+308``).

    >>> number_text(0.2000001), number_text(100.0), number_text(1e308)
    ('0.2000001', '100', '1e+308')
    """
    text = format_float(value)
    return text[:-2] if text.endswith(".0") else text


def span_text(lo, hi, open_lo: bool = False, open_hi: bool = False) -> str:
    """``"in [0, 100]"``, ``"in (0, 100]"``, ``">= 0"``, ``"<= 1"``: a range as messages say it."""
    f = number_text
    if lo is not None and hi is not None:
        return f"in {'(' if open_lo else '['}{f(lo)}, {f(hi)}{')' if open_hi else ']'}"
    if lo is not None:
        return f"{'>' if open_lo else '>='} {f(lo)}"
    return f"{'<' if open_hi else '<='} {f(hi)}"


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
        lines = split_lines(read_input(self.path, what))
        # Two flat lists, not a list of (word, line) pairs: a 64 MiB file of one-character
        # tokens stays under a gigabyte.
        self.words: list[str] = []
        self.word_lines = array("I")
        for number, line in enumerate(lines, start=1):
            words = line.split("#", 1)[0].split()
            self.words += words
            self.word_lines.extend([number] * len(words))
        self.pos = 0
        self.last_line = len(lines) or 1

    # -- looking -------------------------------------------------------------------
    def at_end(self) -> bool:
        return self.pos >= len(self.words)

    def remaining(self) -> int:
        """Tokens not taken yet."""
        return len(self.words) - self.pos

    def peek(self, ahead: int = 0) -> tuple[str, int] | None:
        """The token ``ahead`` places on, and its line, or None past the end."""
        i = self.pos + ahead
        return (self.words[i], self.word_lines[i]) if i < len(self.words) else None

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
        item = (self.words[self.pos], self.word_lines[self.pos])
        self.pos += 1
        return item

    def text(self, what: str) -> str:
        return self.word(what)[0]

    def name(self, what: str) -> str:
        """The next token as a name: printable, at most :data:`MAX_NAME_CHARS` characters."""
        word, line = self.word(what)
        if len(word) > MAX_NAME_CHARS or not word.isprintable():
            raise self.error(f"expected {what} (a printable word of at most {MAX_NAME_CHARS} characters), "
                             f"got {shorten(word)}", line)
        return word

    def float(self, what: str, lo: float | None = -MAX_COORDINATE, hi: float | None = MAX_COORDINATE, *,
              open_lo: bool = False, open_hi: bool = False) -> float:
        """The next token as a finite float in [lo, hi] (``-.1045`` is fine).

        By default a coordinate's range, +-:data:`~facerender.limits.MAX_COORDINATE`;
        ``open_lo`` / ``open_hi`` exclude a bound (``zipmax`` in (0, 100]). A value out of
        range is reported as the file gives it.
        """
        word, line = self.word(f"a float for {what}")
        if not _FLOAT.fullmatch(word):
            finite = "a finite float" if _NONFINITE.fullmatch(word) else "a float"
            raise self.error(f"expected {finite} for {what}, got {shorten(word)}", line)
        value = float(word)
        if not math.isfinite(value) or (lo is not None and (value < lo or (open_lo and value == lo))) \
                or (hi is not None and (value > hi or (open_hi and value == hi))):
            raise self.error(f"expected {what} {span_text(lo, hi, open_lo, open_hi)}, got {given(word)}", line)
        return value

    def int(self, what: str, low: int | None = None, high: int | None = MAX_COUNT) -> int:
        """The next token as an integer in [low, high] (ASCII digits; ``high`` defaults to
        :data:`~facerender.limits.MAX_COUNT`, None for no bound)."""
        word, line = self.word(f"an integer for {what}")
        if not _INT.fullmatch(word):
            raise self.error(f"expected an integer for {what}, got {shorten(word)}", line)
        value = int(word) if len(word) <= _INT_DIGITS else (-1 if word.startswith("-") else 1) * 10**_INT_DIGITS
        if (low is not None and value < low) or (high is not None and value > high):
            span = f"in {low}..{high}" if low is not None and high is not None else (
                f">= {low}" if low is not None else f"<= {high}")
            raise self.error(f"expected {what} {span}, got {given(word)}", line)
        return value

    def vector(self, what: str, n: int = 3, bound: float = MAX_COORDINATE) -> tuple[float, ...]:
        """``n`` floats, each in [-bound, bound] (a position: mask units)."""
        return tuple(self.float(f"{what} ({'xyz'[i] if n == 3 else i})", -bound, bound) for i in range(n))

    def direction(self, what: str, n: int = 3) -> tuple[float, ...]:
        """``n`` floats that give a direction: bounded as a vector and at least
        :data:`~facerender.limits.MIN_DIRECTION` long (``1e-200 0 0`` has none)."""
        line = self.line()
        v = self.vector(what, n)
        length = math.hypot(*v)
        if length < MIN_DIRECTION:
            raise self.error(f"expected a non-zero {what.removeprefix('the ')} (at least {MIN_DIRECTION:g} long), got "
                             f"{' '.join(number_text(x) for x in v)} (length {length:.3g})", line)
        return v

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
            raise self.error(f"{expected} (then {shorten(ref)})", line)
        target = resolve_reference(folder, ref)
        check_reference(target, kind, ref, self.path, line)
        return ref, target

    def expect_end(self, what: str) -> None:
        """InputError if anything is left after the last value of ``what``."""
        if not self.at_end():
            word, line = self.peek()
            raise self.error(f"expected the end of the {what}, got {shorten(word)}", line)


def check_reference(target: Path, kind: str, ref: str, path, line) -> None:
    """InputError at ``path:line`` unless ``target`` (named ``ref`` there) is a regular file."""
    try:
        st = os.stat(target)
        regular = stat.S_ISREG(st.st_mode)
    except OSError as exc:  # not found, a name too long, a loop of links
        reason = "not found" if isinstance(exc, FileNotFoundError) else f"cannot be read ({exc.strerror or exc})"
        raise InputError(f"{kind} {reason}: {shorten(str(target), 200)} (named {shorten(ref)})", path, line) from None
    if not regular:
        raise InputError(f"{kind} {shorten(ref)} is not a regular file: {shorten(str(target), 200)}", path, line)


def is_number(word: str | None) -> bool:
    """True when ``word`` is written as a number (a name where a number stands, or the
    reverse): ASCII digits, ``nan`` and ``inf`` included (they are numbers, just not
    finite ones).

    >>> is_number("-.1045"), is_number("1e39"), is_number("AU2"), is_number("²")
    (True, True, False, False)
    """
    return isinstance(word, str) and bool(_FLOAT.fullmatch(word) or _NONFINITE.fullmatch(word))


def is_integer(word: str | None) -> bool:
    """True when ``word`` is an integer written in ASCII digits (``"12"``; not ``"²"``)."""
    return isinstance(word, str) and bool(_INT.fullmatch(word))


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
