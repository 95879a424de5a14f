"""Thin command line over the library: parse, call, print or write.

One module per command in this package (``sloshshaper.cli.shaper``, ``.modes``, …), each
defining ``add_parser(subparsers)``; the parser it adds sets ``func(args) -> int``.
Argument parsing shared by several commands is in :mod:`sloshshaper.cli._args`.

Start-up is kept short: :data:`COMMANDS` names every command with its one-line help, so
``sloshshaper --help`` lists them without importing any command module, and
``sloshshaper CMD ...`` imports only CMD's module (which imports the library it drives).

Bad input never ends in a traceback: a :class:`~sloshshaper.SloshshaperError`
(or an unreadable/unwritable file) prints one line on stderr and exits with 2.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from collections.abc import Sequence
from typing import Any, NamedTuple, NoReturn

from sloshshaper import __version__, _collector
from sloshshaper._errors import SloshshaperError

__all__ = ["COMMANDS", "UNITS", "Command", "build_parser", "console_main", "main", "print_json"]


#: the one unit convention of every command's printed text and figures (``sloshshaper --help`` states it)
UNITS = (
    "Units: options take SI values (m, s, Hz, m/s, m/s^2); printed text and figures give slosh "
    "(surface elevations, peak and residual) and position errors in mm, positions, distances and fills "
    "in m, times in s, frequencies in Hz; JSON and CSV outputs stay SI, the unit in each name (x_m, t_s)."
)


class Command(NamedTuple):
    """A subcommand: its name, the module that defines ``add_parser``, its one-line help."""

    name: str
    module: str
    help: str


#: every command, in the order ``--help`` lists them; ``help`` is the module's own
#: ``add_parser(help=...)`` text (a test keeps the two equal)
COMMANDS: tuple[Command, ...] = (
    Command("shaper", "sloshshaper.cli.shaper",
            "list shaper families, build one, or design a specified-insensitivity shaper"),
    Command("modes", "sloshshaper.cli.modes",
            "sloshing modes of a tank or container (FE or analytic), or frequencies against fill"),
    Command("rig", "sloshshaper.cli.rig",
            "show a rig (motor, cart, friction, controller, tank, liquid, command) as TOML"),
    Command("simulate", "sloshshaper.cli.simulate",
            "simulate one move of the rig (coupled cart + liquid) and print its metrics"),
    Command("design", "sloshshaper.cli.design",
            "design a shaper by optimizing simulated moves (enumeration, GA, DE, NSGA-II)"),
    Command("recommend", "sloshshaper.cli.recommend",
            "recommend a shaper for the rig over a fill band, with the speed it allows"),
    Command("export", "sloshshaper.cli.export",
            "export a shaper as JSON, CSV, C99 or IEC 61131-3 Structured Text"),
    Command("report", "sloshshaper.cli.report",
            "run the whole pipeline and write a self-contained HTML report"),
    Command("compare", "sloshshaper.cli.compare",
            "model vs measurement for recorded runs (errors, metrics, spectra, overlay plot)"),
    Command("fit", "sloshshaper.cli.fit", "tune the rig model to recorded runs (nonlinear least squares)"),
    Command("sweep", "sloshshaper.cli.sweep",
            "run a product-family or tolerance sweep (many rigs and moves) on Dask, resumable"),
)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def print_json(obj: Any) -> None:
    """Print one JSON object on stdout (strict JSON: no NaN/Infinity)."""
    print(json.dumps(obj, indent=2, allow_nan=False))


def _command_of(argv: Sequence[str]) -> str | None:
    """The subcommand ``argv`` names, or None: the first word that is not an option.

    The top-level parser has no option that takes a value, so that word is where
    argparse will look for the command too.
    """
    for i, word in enumerate(argv):
        if word == "--":
            return argv[i + 1] if i + 1 < len(argv) else None
        if not word.startswith("-"):
            return word
    return None


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``sloshshaper`` parser with the full subparser of ``command`` only.

    The other commands are listed by name and help (for ``--help`` and for the
    "invalid choice" message) without importing their modules.
    """
    parser = _Parser(
        prog="sloshshaper",
        description="Design input shapers that move open liquid containers without sloshing. " + UNITS,
    )
    parser.add_argument("--version", action="version", version=f"sloshshaper {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for cmd in COMMANDS:
        if cmd.name == command:
            importlib.import_module(cmd.module).add_parser(sub)
        else:
            sub.add_parser(cmd.name, help=cmd.help)
    return parser


def _no_command(parser: argparse.ArgumentParser) -> int:
    """``sloshshaper`` alone: the usage line and the command names on stderr, exit 2."""
    names = ", ".join(cmd.name for cmd in COMMANDS)
    sys.stderr.write(
        parser.format_usage()
        + f"commands: {names}\n"
        + "`sloshshaper --help` says what each does, `sloshshaper COMMAND --help` lists its options\n"
    )
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the process exit code (0 ok, 2 bad input, 130/143 SIGINT/SIGTERM)."""
    from sloshshaper import _signals

    argv = list(argv) if argv is not None else sys.argv[1:]
    with _signals.handled():
        try:
            return _main(argv)
        except KeyboardInterrupt as exc:  # SIGINT or SIGTERM: temporaries are gone by now
            return _interrupted(argv, _signals.exit_code(exc))
        except Exception:
            # a signal can land inside an import of a C extension (matplotlib's _image), which
            # then fails with ImportError instead of raising Interrupted: still an interruption
            signum = _signals.received()
            if signum is None:
                raise
            return _interrupted(argv, 128 + signum)


def _interrupted(argv: list[str], code: int) -> int:
    name = _command_of(argv)
    print(f"sloshshaper{' ' + name if name else ''}: interrupted", file=sys.stderr)
    return code


def _main(argv: list[str]) -> int:
    parser = build_parser(_command_of(argv))
    args = parser.parse_args(argv)
    func = getattr(args, "func", None)
    if func is None:
        return _no_command(parser)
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


def _exit_code(exc: SystemExit) -> int:
    """The process status ``sys.exit(exc.code)`` would give (argparse exits this way)."""
    if exc.code is None:
        return 0
    if isinstance(exc.code, int):
        return exc.code
    print(exc.code, file=sys.stderr)
    return 1


#: the variables OpenBLAS (numpy's and scipy's BLAS) reads its thread count from, in its order
_BLAS_THREAD_ENV = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def _one_blas_thread() -> None:
    """Set ``OPENBLAS_NUM_THREADS=1`` unless one of :data:`_BLAS_THREAD_ENV` is set already.

    Takes effect for numpy imported after it, in this process and its children (the report's
    render worker, a sweep's local workers). Why: see :func:`console_main`.
    """
    if not any(os.environ.get(name, "").strip() for name in _BLAS_THREAD_ENV):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"


def _setup_process() -> None:
    """What :func:`console_main` sets before a command runs (why: see there): the garbage collector's
    thresholds (:mod:`sloshshaper._collector`) and, before numpy is imported, one BLAS thread
    (:func:`_one_blas_thread`)."""
    _collector.for_a_command()
    _one_blas_thread()


def console_main() -> NoReturn:
    """The ``sloshshaper`` console script and ``python -m sloshshaper``: :func:`main`, then exit.

    Ends with :func:`os._exit` after flushing stdout and stderr. That skips the
    interpreter's shutdown: the final garbage collection and the teardown of every
    imported module (numpy, scipy, numba/llvmlite, matplotlib hold many objects; this
    is 0.1-0.4 s on a loaded 2-core machine) and the atexit hooks, none of which
    sloshshaper needs (everything it writes is written and closed before ``main``
    returns; files are renamed into place, not cleaned up at exit). Tests call
    :func:`main`, which returns normally.

    Before :func:`main` it raises the garbage collector's thresholds (:mod:`sloshshaper._collector`:
    the imports' ~10^6 long-lived objects are otherwise rescanned ~280 times).

    And, before numpy is imported, one BLAS thread unless the user chose a count
    (:func:`_one_blas_thread`). sloshshaper's matrices are small (tables of 16 × 16, FE
    systems of a few hundred surface nodes), where OpenBLAS's pool brings nothing; but after
    each call its idle threads spin for ~2**28 cycles (~0.1 s) before they sleep, taking a CPU
    from the engine's threads and the report's render worker (``perf``: 3-4 % of a full
    report's samples in ``blas_thread_server``). Measured on this 2-core machine, 10
    alternating full reports: median 4.27 s wall and 7.69 s CPU with OpenBLAS's default, 4.03 s
    and 7.18 s with one thread; the container FE modes (bench/containers.py) the same or faster.
    """
    _setup_process()
    try:
        code = main()
    except SystemExit as exc:  # --help, --version, usage errors
        code = _exit_code(exc)
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None and not stream.closed:
                stream.flush()
        except BrokenPipeError:
            pass  # the reader went away (`| head`): what it read is all it wanted
        except OSError:
            code = code or 1  # e.g. disk full on a redirected stdout: do not report success
    os._exit(code)
