"""The ``facerender`` command: one subcommand a module in this package.

Each module ``facerender.cli.<name>`` defines ``HELP`` (one line), ``add_arguments(parser)``
and ``run(args) -> int``. Exit codes: 0 success, 2 bad usage or bad input (an
:class:`~facerender.errors.InputError`, printed as one ``FILE:LINE: message`` line),
1 any other failure (a full disk, an OSError, a bug), also as one line: no command ever
ends in a traceback (``FACERENDER_TRACEBACK=1`` shows a bug's).
"""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import sys

from ..errors import InputError
from ..jobs.cluster import ClusterError

__all__ = ["main", "COMMANDS"]

# Order is the order of `facerender --help`.
COMMANDS = ("render", "pose", "aus", "export", "import-au", "timeline", "stimuli", "edit", "compare", "regress", "validate",
            "mask", "info")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits 2 already; keep its one-line style
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _modules():
    for name in COMMANDS:
        module = f"{__name__}.{name.replace('-', '_')}"  # import-au lives in import_au.py
        try:
            yield name, importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="facerender", description="FACS-controlled B-spline faces, rendered with Mitsuba 3.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, module in _modules():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


#: The longest message printed (every quoted value is shortened already; this is the net).
MAX_MESSAGE_CHARS = 2000


def one_line(text: str) -> str:
    """``text`` on one line and at most :data:`MAX_MESSAGE_CHARS` long."""
    text = " ".join(str(text).split())
    return text if len(text) <= MAX_MESSAGE_CHARS else text[:MAX_MESSAGE_CHARS] + "..."


def os_error_text(exc: OSError) -> str:
    """``cannot write out/frame_0001.exr: No space left on device``: an OSError as one line."""
    reason = exc.strerror or str(exc)
    if exc.errno in _WRITE_ERRNOS:
        where = f" {exc.filename}" if exc.filename else ""
        return f"cannot write{where}: {reason} (the files written before are complete)"
    return f"{reason}: {exc.filename}" if exc.filename else reason


_WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS}


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    say = lambda message: print(one_line(f"facerender {args.command}: {message}"), file=sys.stderr)  # noqa: E731
    try:
        return int(args._run(args) or 0)
    except InputError as exc:
        say(exc)
        return 2
    except ClusterError as exc:  # a Dask cluster that cannot go on: one line, not a traceback
        print(f"facerender {args.command}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        say("interrupted")
        return 130
    except OSError as exc:  # disk full, a folder that went away: frames written so far are whole
        say(os_error_text(exc))
        return 1
    except MemoryError:
        say("out of memory; ask for fewer frames, a smaller --res or a lower --density")
        return 1
    except Exception as exc:  # a bug: one line, the traceback on request
        if os.environ.get("FACERENDER_TRACEBACK"):
            raise
        say(f"internal error (a bug; FACERENDER_TRACEBACK=1 shows where): {type(exc).__name__}: {exc}")
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
