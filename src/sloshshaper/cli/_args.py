"""Parsing of command-line values and the rig-selection options, shared by the command modules.

Every command module used to carry its own copy of these; they live here once so that
``--fill abc`` says the same thing in every command. Each parser takes the flag name
(for the message) and the text argparse handed over, and raises
:class:`~sloshshaper._errors.SloshshaperError` (one line, exit code 2 in the CLI) on bad
input. This module imports only :mod:`sloshshaper._errors` at load time; the rig and its
TOML reader are imported when a rig is actually loaded.

Example
-------
>>> parse_range("--fill-range", "0.03:0.05")
(0.03, 0.05)
>>> parse_int("--seed", "7", lo=0)
7
"""

from __future__ import annotations

import argparse
from typing import Any

from sloshshaper._errors import SloshshaperError, check_finite

__all__ = [
    "add_rig_arguments",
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
