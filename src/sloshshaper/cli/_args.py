"""Parsing of command-line values, the rig-selection and the run-file options, shared by the commands.

Every command module used to carry its own copy of these; they live here once so that
``--fill abc`` says the same thing in every command. Each parser takes the flag name
(for the message) and the text argparse handed over, and raises
:class:`~sloshshaper._errors.SloshshaperError` (one line, exit code 2 in the CLI) on bad
input. This module imports only :mod:`sloshshaper._errors` at load time; the rig, its
TOML reader and the run reader are imported when a rig or a run is actually loaded.

Example
-------
>>> parse_range("--fill-range", "0.03:0.05")
(0.03, 0.05)
>>> parse_int("--seed", "7", lo=0)
7
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from sloshshaper._errors import SloshshaperError, check_finite

if TYPE_CHECKING:
    from sloshshaper.io.runs import Run

__all__ = [
    "FIT_RIG_HELP",
    "FORCE_WORDS",
    "RIG_HELP",
    "RUN_FLAG_WORDS",
    "add_rig_arguments",
    "add_run_arguments",
    "flag_words",
    "in_flags",
    "load_runs",
    "parse_float",
    "parse_floats",
    "parse_int",
    "parse_range",
    "rig_from_args",
]


def parse_float(flag: str, text: str) -> float:
    """``text`` as a finite float.

    Raises ``"{flag} must be a number, got 'abc'"`` for text that is not a number and
    ``"{flag} must be finite, got nan"`` for nan / inf.
    """
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise SloshshaperError(f"{flag} must be a number, got {text!r}") from None
    return check_finite(flag, value)


def parse_int(flag: str, text: str, lo: int | None = None) -> int:
    """``text`` as a whole number, at least ``lo`` when given."""
    what = "a whole number" if lo is None else f"a whole number >= {lo}"
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise SloshshaperError(f"{flag} must be {what}, got {text!r}") from None
    if lo is not None and value < lo:
        raise SloshshaperError(f"{flag} must be {what}, got {value}")
    return value


def parse_floats(flag: str, text: str) -> tuple[float, ...]:
    """``"a,b,c"`` as a tuple of finite floats (no empty items)."""
    parts = [s.strip() for s in text.split(",")]
    if any(not s for s in parts):
        raise SloshshaperError(f"{flag} must be numbers separated by commas, got {text!r}")
    return tuple(parse_float(flag, s) for s in parts)


def parse_range(flag: str, text: str) -> tuple[float, float]:
    """``"LO:HI"`` as two finite floats with LO < HI."""
    parts = text.split(":")
    if len(parts) != 2 or not all(s.strip() for s in parts):
        raise SloshshaperError(f"{flag} must be LO:HI, two numbers separated by ':', got {text!r}")
    lo, hi = (parse_float(flag, s) for s in parts)
    if lo > hi:
        raise SloshshaperError(f"{flag} low {lo:g} is above high {hi:g}. Did you swap the bounds?")
    if lo == hi:
        raise SloshshaperError(f"{flag} is empty: low = high = {lo:g}; give LO < HI")
    return lo, hi


def add_rig_arguments(
    p: argparse.ArgumentParser,
    *,
    preset_metavar: str | None = "NAME",
    preset_help: str = "built-in rig (default thesis-lab)",
    config_metavar: str = "RIG.TOML",
    config_help: str = "rig file (see `sloshshaper rig show`)",
    fill_help: str | None = None,
) -> None:
    """Add ``--preset NAME | --config FILE`` (mutually exclusive) and, with ``fill_help``, ``--fill H``.

    The help texts are parameters only so that each command keeps the wording it had;
    :func:`rig_from_args` reads what these options set.
    """
    g = p.add_mutually_exclusive_group()
    g.add_argument("--preset", metavar=preset_metavar, help=preset_help)
    g.add_argument("--config", metavar=config_metavar, help=config_help)
    if fill_help is not None:
        p.add_argument("--fill", metavar="H", help=fill_help)


def rig_from_args(args: argparse.Namespace, *, apply_fill: bool = False) -> Any:
    """The Rig of ``--config`` or ``--preset`` (default preset thesis-lab).

    With ``apply_fill`` a given ``--fill H`` replaces the rig's liquid depth
    (``rig show``, ``simulate``); commands whose ``--fill`` means something else leave it.
    """
    config = getattr(args, "config", None)
    name = getattr(args, "preset", None)
    if config is not None:  # `is not None`: an empty --config "" is an error, not the default rig
        from sloshshaper.io.config import load_rig

        if not str(config).strip():
            raise SloshshaperError("--config needs a rig file name, got ''")
        rig = load_rig(config)
    else:
        from sloshshaper.rig import preset

        rig = preset("thesis-lab" if name is None else name)
    if apply_fill and getattr(args, "fill", None) is not None:
        rig = rig.with_fill(parse_float("--fill", args.fill))
    return rig


#: help texts of ``rig show`` / ``simulate`` (which share them)
RIG_HELP = dict(
    preset_help="built-in rig (default thesis-lab; see `rig list`)",
    config_metavar="FILE",
    config_help="TOML rig file (start from `rig show`)",
    fill_help="liquid depth, m (overrides the rig's)",
)

#: help texts of the ``--preset`` / ``--config`` options of ``fit`` and ``compare``
FIT_RIG_HELP = dict(
    preset_metavar=None,
    preset_help="built-in rig (default thesis-lab)",
    config_metavar="RIG.toml",
    config_help="rig TOML file (sloshshaper rig show prints one)",
)


def add_run_arguments(p: argparse.ArgumentParser) -> None:
    """Options that say how to read the run files."""
    p.add_argument("runs", nargs="+", metavar="RUN.csv", help="recorded runs (CSV)")
    p.add_argument("--units", metavar="SPEC",
                   help="units of columns that carry none, e.g. t=s,x=counts,level=counts")
    p.add_argument("--cart-cm-per-count", metavar="C",
                   help="cart encoder constant (default 0.00454, thesis app. A)")
    p.add_argument("--level-cm-per-count", metavar="C",
                   help="water-level encoder constant (default 0.0087, thesis app. A)")
    p.add_argument("--distance", metavar="X", help="move distance, m, for runs that do not declare it")
    p.add_argument("--fill", metavar="H",
                   help="fill height, m, for runs that do not declare it (0: no liquid)")
    p.add_argument("--impulses", metavar="A@T,...",
                   help="shaper of runs that do not declare one, e.g. 0.4@0,0.6@0.52")
    p.add_argument("--move-start", metavar="S",
                   help="time of the move command in the files' time base, s (subtracted)")
    p.add_argument("--zero-start", action="store_true",
                   help="take cart position and level relative to their values at the move start")


def _opt_float(name: str, text: str | None) -> float | None:
    return None if text is None else parse_float(name, text)


def load_runs(args: argparse.Namespace) -> list[Run]:
    """Read every run file of ``fit`` / ``compare`` with the command-line units, calibration and metadata.

    The command-line ``--distance/--fill/--impulses`` fill in only what a file leaves open;
    a value the file declares and the command line contradicts is an error (read_run says so).
    """
    from sloshshaper.io.runs import Calibration, parse_impulses, read_run

    cart = _opt_float("--cart-cm-per-count", args.cart_cm_per_count)
    level = _opt_float("--level-cm-per-count", args.level_cm_per_count)
    cal = None
    if cart is not None or level is not None:
        kw = {}
        if cart is not None:
            kw["cart_cm_per_count"] = cart
        if level is not None:
            kw["level_cm_per_count"] = level
        cal = Calibration(**kw)
    dist = _opt_float("--distance", args.distance)
    fill = _opt_float("--fill", args.fill)
    shaper = parse_impulses(args.impulses) if args.impulses else None
    t0 = _opt_float("--move-start", args.move_start)
    runs = []
    for path in args.runs:
        r = read_run(path, units=args.units, calibration=cal, distance_m=dist, fill_m=fill, shaper=shaper)
        if t0 is not None:
            r = r.shifted(t0)
        if args.zero_start:
            r = r.zeroed()
        runs.append(r)
    return runs


#: how the run-file errors of io.runs / analysis.compare (raised in ``fit`` and ``compare``) read
#: on the command line
RUN_FLAG_WORDS: Mapping[str, str] = {
    "Run.shifted(move_start_s)": "--move-start S",
    "Run.zeroed()": "--zero-start",
    "pass distance_m to read_run": "pass --distance",
}

#: how the directory writers' ``force=True`` advice (``sloshshaper._files``) reads for the
#: commands that write an ``--out`` directory (``design``, ``report``)
FORCE_WORDS: Mapping[str, str] = {"pass force=True": "give --force"}

_VALUE = re.compile(r"'([^']*)'|([^\s,;()']*)")


def in_flags(message: str, words: Mapping[str, str]) -> str:
    """A library message worded for the command line: each library term replaced by its flag.

    Library errors name the parameter a caller passes (``n_impulses=5``,
    ``allow_negative=True``, ``(heights)``); the user of a command gave a flag instead.
    ``words`` maps each term to its flag, applied in order: a key ``"name="`` turns
    ``name=value`` (value quoted or not) into ``flag value``; any other key is replaced
    as it stands.

    >>> in_flags("got n_impulses=3; use 'custom'", {"n_impulses=": "--impulses"})
    "got --impulses 3; use 'custom'"
    >>> in_flags("numeric='q15' is not available", {"numeric=": "--numeric"})
    '--numeric q15 is not available'
    """
    for term, flag in words.items():
        if term.endswith("=") and term[:-1].isidentifier():
            head = re.compile(rf"(?<![\w.-]){re.escape(term)}")
            out, pos = [], 0
            for m in head.finditer(message):
                v = _VALUE.match(message, m.end())
                value = v.group(1) if v.group(1) is not None else v.group(2)
                out += [message[pos : m.start()], f"{flag} {value}"]
                pos = v.end()
            message = "".join([*out, message[pos:]])
        else:
            message = message.replace(term, flag)
    return message


@contextmanager
def flag_words(words: Mapping[str, str]) -> Iterator[None]:
    """Re-raise a :class:`SloshshaperError` of the library calls inside with its terms as flags.

    See :func:`in_flags`; an error that names none of the terms passes unchanged.
    """
    try:
        yield
    except SloshshaperError as exc:
        worded = in_flags(str(exc), words)
        if worded == str(exc):
            raise
        raise SloshshaperError(worded) from None
