"""Thin command line over the library: parse, call, print or write.

Each command lives beside the library code it drives, in a module that defines
``add_parser(subparsers)``; the parser it adds sets ``func(args) -> int``. This
file only lists them, so adding a command never touches another's code.

Bad input never ends in a traceback: a :class:`~sloshshaper.SloshshaperError`
(or an unreadable/unwritable file) prints one line on stderr and exits with 2.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from collections.abc import Sequence
from typing import Any

from sloshshaper import __version__
from sloshshaper._errors import SloshshaperError

__all__ = ["main", "print_json"]

#: (command name, module that defines ``add_parser``), in the order ``--help`` lists them.
COMMANDS: tuple[tuple[str, str], ...] = (
    ("shaper", "sloshshaper.shapers._cli"),
    ("modes", "sloshshaper.liquid._cli"),
    ("rig", "sloshshaper.rig._cli"),
    ("simulate", "sloshshaper.simulate._cli"),
    ("design", "sloshshaper.design._cli"),
    ("export", "sloshshaper.io._export_cli"),
    ("report", "sloshshaper.report._cli"),
    ("compare", "sloshshaper.analysis._compare_cli"),
    ("fit", "sloshshaper.analysis._fit_cli"),
)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def print_json(obj: Any) -> None:
    """Print one JSON object on stdout (strict JSON: no NaN/Infinity)."""
    print(json.dumps(obj, indent=2, allow_nan=False))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="sloshshaper",
        description="Design input shapers that move open liquid containers without sloshing.",
    )
    parser.add_argument("--version", action="version", version=f"sloshshaper {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for _name, module in COMMANDS:
        importlib.import_module(module).add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the process exit code (0 ok, 2 bad input, 130/143 SIGINT/SIGTERM)."""
    from sloshshaper import _signals

    with _signals.handled():
        try:
            return _main(argv)
        except KeyboardInterrupt as exc:  # SIGINT or SIGTERM: temporaries are gone by now
            name = next((a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")), "")
            print(f"sloshshaper{' ' + name if name else ''}: interrupted", file=sys.stderr)
            return _signals.exit_code(exc)


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(list(argv) if argv is not None else None)
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(func(args))
    except SloshshaperError as exc:
        print(f"sloshshaper {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # stdout closed early (e.g. piped into `head`): not an error of the input
        sys.stderr.close()
        return 0
    except OSError as exc:
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"sloshshaper {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
