"""The ``facerender`` command: one subcommand a module in this package.

Each module ``facerender.cli.<name>`` defines ``HELP`` (one line), ``add_arguments(parser)``
and ``run(args) -> int``. Exit codes: 0 success, 2 bad usage or bad input (an
:class:`~facerender.errors.InputError`, printed as one ``FILE:LINE: message`` line),
1 any other failure.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import InputError

__all__ = ["main", "COMMANDS"]

# Order is the order of `facerender --help`.
COMMANDS = ("render", "pose", "export", "import-au", "timeline", "stimuli", "edit", "compare", "regress", "validate",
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


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except InputError as exc:
        print(f"facerender {args.command}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"facerender {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
