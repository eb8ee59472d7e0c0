"""Reading our TOML inputs (timelines, stimulus designs) so every error names its line.

``tomllib`` gives values without their lines; :class:`TomlFile` keeps the text and finds
the line of a table header (``[[event]]`` number i) and of a key inside a table, and its
``error`` builds the one :class:`~facerender.errors.InputError` the CLI prints as
``FILE:LINE: what was expected``. Values are checked where they are read (:meth:`number`,
:meth:`integer`, :meth:`string`, :meth:`strings`).
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

from ..errors import InputError, shorten
from ..limits import MAX_COORDINATE, MIN_DIRECTION
from .tokens import number_text, read_input, split_lines

__all__ = ["TomlFile", "shown"]


def shown(value) -> str:
    """A TOML value for a message: its repr, shortened (a 20 kB string is one short line)."""
    text = repr(value)
    return text if len(text) <= 60 else shorten(text)


class TomlFile:
    """A parsed TOML file and its text.

    Parameters
    ----------
    path : str or Path
    what : str
        What the file is, for the not-found message (``"timeline"``).

    Raises
    ------
    InputError
        Missing, unreadable or not TOML (with the parser's line).
    """

    def __init__(self, path: str | Path, what: str):
        self.path = Path(path)
        self.text = read_input(self.path, what)
        try:
            self.data = tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as exc:
            m = re.search(r"line (\d+)", str(exc))
            raise InputError(f"not valid TOML: {shorten(str(exc), 200)}", self.path,
                             int(m.group(1)) if m else 1) from None
        except RecursionError:  # arrays nested thousands deep
            raise InputError("not valid TOML: nested too deeply", self.path, 1) from None
        except ValueError:  # an integer of more than 4300 digits (Python's int() limit)
            long = re.compile(r"\d{4300}")
            line = next((i + 1 for i, s in enumerate(split_lines(self.text)) if long.search(s)), 1)
            raise InputError("not valid TOML: a number too long to read (over 4300 digits)", self.path, line) from None
        self._lines = split_lines(self.text)

    def error(self, message: str, line: int | None = None) -> InputError:
        """The InputError at ``line``; a file-wide problem (a missing top-level key) is
        reported at line 1."""
        return InputError(message, self.path, line if line is not None else 1)

    def header_lines(self, name: str) -> list[int]:
        """1-based lines of each ``[[name]]`` (or ``[name]``) header, in order."""
        pat = re.compile(rf"^\s*\[\[?\s*{re.escape(name)}\s*\]\]?\s*(#.*)?$")
        return [i + 1 for i, line in enumerate(self._lines) if pat.match(line)]

    def table_line(self, name: str, index: int = 0) -> int | None:
        lines = self.header_lines(name)
        return lines[index] if index < len(lines) else None

    def key_line(self, key: str, after: int | None = None) -> int | None:
        """The line that sets ``key`` in the table whose header is on line ``after`` (None:
        the top level, before any header); ``after`` itself when not found."""
        pat = re.compile(rf"^\s*{re.escape(key)}\s*=")
        start = after or 0  # 0-based index of the first line after the header
        for i in range(start, len(self._lines)):
            if self._lines[i].lstrip().startswith("["):
                break
            if pat.match(self._lines[i]):
                return i + 1
        return after

    def check_keys(self, table: dict, allowed, where: str, line: int | None) -> None:
        bad = sorted(set(table) - set(allowed))
        if bad:
            shown = ", ".join(shorten(k) for k in bad[:5]) + (f" (and {len(bad) - 5} more)" if len(bad) > 5 else "")
            at = self.key_line(bad[0], line) if isinstance(bad[0], str) else line
            raise self.error(f"{where}: unknown key(s) [{shown}]; expected some of {sorted(allowed)}",
                             at if at is not None else 1)

    # -- values, checked where they are read ------------------------------------
    def number(self, table: dict, key: str, line: int | None, lo: float = -math.inf, hi: float = math.inf,
               default=None, open_lo: bool = False) -> float:
        if key not in table:
            if default is None:
                raise self.error(f"missing {key} (a number)", line)
            return default
        v = table[key]
        kline = self.key_line(key, line)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.error(f"{key}: expected a finite number, got {shown(v)}", kline)
        if v < lo or v > hi or (open_lo and v == lo):
            left = "(" if open_lo else "["
            raise self.error(f"{key}: expected a number in {left}{number_text(lo)}, {number_text(hi)}], "
                             f"got {self.given(key, kline, v)}", kline)
        return float(v)

    def vector(self, table: dict, key: str, line: int | None, n: int = 3, bound: float = MAX_COORDINATE,
               lo: float | None = None, direction: bool = False, default=None) -> tuple | None:
        """A list of ``n`` finite numbers, each in [-bound, bound] (or [lo, bound]); with
        ``direction``, at least :data:`~facerender.limits.MIN_DIRECTION` long.
        A missing key gives ``default`` (an error when that is None and ``n`` is required)."""
        if key not in table:
            if default is None:
                raise self.error(f"missing {key} (a list of {n} numbers)", line)
            return default
        v = table[key]
        kline = self.key_line(key, line)
        low = -bound if lo is None else lo
        if not (isinstance(v, list) and len(v) == n and all(
                not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x) for x in v)):
            raise self.error(f"{key}: expected a list of {n} finite numbers, got {shown(v)}", kline)
        if any(x < low or x > bound for x in v):
            raise self.error(f"{key}: expected {n} numbers in [{number_text(low)}, {number_text(bound)}], "
                             f"got {self.given(key, kline, v)}", kline)
        if direction and math.sqrt(sum(float(x) ** 2 for x in v)) < MIN_DIRECTION:
            raise self.error(f"{key}: expected a direction (at least {MIN_DIRECTION:g} long), got "
                             f"{self.given(key, kline, v)}", kline)
        return tuple(float(x) for x in v)

    def given(self, key: str, line: int | None, value) -> str:
        """The value of ``key`` as the file writes it on ``line`` (``1e39``, not ``1e+39``),
        else as Python prints it; shortened."""
        if line is not None and 0 < line <= len(self._lines):
            m = re.match(rf"^\s*{re.escape(key)}\s*=\s*(.*?)\s*(#.*)?$", self._lines[line - 1])
            if m and m.group(1):
                return m.group(1) if len(m.group(1)) <= 40 else shorten(m.group(1))
        return shown(value)

    def integer(self, table: dict, key: str, line: int | None, lo: int = 0, hi: int | None = None,
                default=None) -> int:
        if key not in table:
            if default is None:
                raise self.error(f"missing {key} (an integer)", line)
            return default
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < lo or (hi is not None and v > hi):
            span = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
            raise self.error(f"{key}: expected an integer {span}, got {shown(v)}", self.key_line(key, line))
        return v

    def string(self, table: dict, key: str, line: int | None, choices=None, default=None) -> str:
        if key not in table:
            if default is None:
                raise self.error(f"missing {key} (a string)", line)
            return default
        v = table[key]
        if not isinstance(v, str) or not v.strip() or (choices is not None and v not in choices):
            want = f"one of {', '.join(map(repr, choices))}" if choices is not None else "a non-empty string"
            raise self.error(f"{key}: expected {want}, got {shown(v)}", self.key_line(key, line))
        return v.strip()

    def items(self, table: dict, key: str, line: int | None, kinds=(str,)) -> list:
        """A list value (a lone value counts as a list of one) whose items are of ``kinds``."""
        v = table.get(key)
        v = v if isinstance(v, list) else [v]
        if not v or any(isinstance(x, bool) or not isinstance(x, kinds) for x in v):
            names = " or ".join(k.__name__ for k in kinds)
            raise self.error(f"{key}: expected a non-empty list of {names}, got {shown(table.get(key))}",
                             self.key_line(key, line))
        return v
