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

from sloshshaper._errors import SloshshaperError, check_finite, check_positive

if TYPE_CHECKING:
    from sloshshaper.io.runs import Run
    from sloshshaper.rig import Rig
    from sloshshaper.shapers.profiles import Profile

__all__ = [
    "AXIS_KEYS",
    "CONTAINER_HELP",
    "FIT_RIG_HELP",
    "FORCE_WORDS",
    "MOVE_FLAG_WORDS",
    "RIG_HELP",
    "RUN_FLAG_WORDS",
    "add_axis_argument",
    "add_move_arguments",
    "add_rig_arguments",
    "add_run_arguments",
    "apply_axis_and_move",
    "axis_help",
    "flag_words",
    "in_flags",
    "load_runs",
    "parse_axis",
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


#: help of ``--container`` (read by :func:`rig_from_args`, :mod:`sloshshaper.cli._container`)
CONTAINER_HELP = (
    "move another container: SHAPE:key=value,... with lengths in _mm or _m, e.g. "
    "cylinder:radius_mm=49,height_mm=150,fill_mm=80; bottle:body_radius_mm=..,body_height_mm=..,"
    "shoulder_height_mm=..,neck_radius_mm=..,neck_height_mm=..; beaker:radius_mm=..,height_mm=..; "
    "flask:base_radius_mm=..,cone_height_mm=..,neck_radius_mm=..,neck_height_mm=..; "
    "cone:top_radius_mm=..,height_mm=..; 'axisymmetric:profile_mm=0 0;40 0;40 100' (r z points); "
    "'prismatic:section_mm=0 0;200 0;200 100;0 100,length_mm=500' (y z corners, moved along y); "
    "rectangular:length_mm=..,width_mm=..,height_mm=.. (fill_mm: default the rig's fill)"
)


def add_rig_arguments(
    p: argparse.ArgumentParser,
    *,
    preset_metavar: str | None = "NAME",
    preset_help: str = "built-in rig (default thesis-lab)",
    config_metavar: str = "RIG.TOML",
    config_help: str = "rig file (see `sloshshaper rig show`)",
    fill_help: str | None = None,
) -> None:
    """Add ``--preset NAME | --config FILE``, ``--container`` and, with ``fill_help``, ``--fill H``.

    The help texts are parameters only so that each command keeps the wording it had;
    :func:`rig_from_args` reads what these options set.
    """
    g = p.add_mutually_exclusive_group()
    g.add_argument("--preset", metavar=preset_metavar, help=preset_help)
    g.add_argument("--config", metavar=config_metavar, help=config_help)
    p.add_argument("--container", metavar="SHAPE:KEY=VALUE,...", help=CONTAINER_HELP)
    if fill_help is not None:
        p.add_argument("--fill", metavar="H", help=fill_help)


def rig_from_args(args: argparse.Namespace, *, apply_fill: bool = False) -> Any:
    """The Rig of ``--config`` or ``--preset`` (default preset thesis-lab), with ``--container`` applied.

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
    if getattr(args, "container", None) is not None:
        from sloshshaper.cli._container import apply_container

        rig = apply_container(rig, args.container)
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


# ------------------------------------------------------------------ --axis, --profile, --settle-tolerance

#: short key of ``--axis servo:...`` → the ServoAxis field it sets (the full field names are accepted too)
AXIS_KEYS: Mapping[str, str] = {
    "kv": "kv_per_s",
    "bw": "velocity_bandwidth_hz",
    "zeta": "velocity_damping",
    "vff": "velocity_feedforward",
    "aff": "acceleration_feedforward",
    "a_max": "max_acceleration_m_per_s2",
    "v_max": "max_velocity_m_per_s",
    "mass": "moving_mass_kg",
    "b": "viscous_n_s_per_m",
    "fc": "coulomb_n",
    "v_stick": "stick_velocity_m_per_s",
}
_AXIS_UNITS = {
    "kv_per_s": "position loop gain, 1/s", "velocity_bandwidth_hz": "velocity loop bandwidth, Hz",
    "velocity_damping": "velocity loop damping", "velocity_feedforward": "velocity feed-forward, on/off",
    "acceleration_feedforward": "acceleration feed-forward, on/off",
    "max_acceleration_m_per_s2": "acceleration limit, m/s^2", "max_velocity_m_per_s": "velocity limit, m/s",
    "moving_mass_kg": "moving mass without the liquid, kg", "viscous_n_s_per_m": "viscous friction, N*s/m",
    "coulomb_n": "Coulomb friction, N", "stick_velocity_m_per_s": "stick velocity, m/s",
}
_BOOL_WORDS = {"on": True, "true": True, "yes": True, "1": True, "off": False, "false": False, "no": False,
               "0": False}

def axis_help() -> str:
    """The help text of ``--axis`` (every command that takes it), with the ServoAxis defaults.

    Returns
    -------
    str
    """
    from sloshshaper.rig.axis import ServoAxis

    d = ServoAxis()
    def on(flag: bool) -> str:
        return "on" if flag else "off"

    return (
        "the axis that moves the tank: dc-motor (the thesis motor of the rig's [motor]... tables), "
        "ideal (follows the command exactly) or servo[:key=value,...], e.g. "
        "'servo:kv=30,bw=40,a_max=5,v_max=1.5,mass=4'; servo keys: "
        + ", ".join(f"{k} ({_AXIS_UNITS[f]})" for k, f in AXIS_KEYS.items())
        + "; the full field names (kv_per_s, ...) are accepted too. Keys not given keep the rig's servo "
        f"values, or the defaults when the rig has another axis (Kv {d.kv_per_s:g} 1/s, "
        f"{d.velocity_bandwidth_hz:g} Hz, damping {d.velocity_damping:g}, vff {on(d.velocity_feedforward)}, "
        f"aff {on(d.acceleration_feedforward)}, "
        f"{d.max_acceleration_m_per_s2:g} m/s^2, {d.max_velocity_m_per_s:g} m/s, {d.moving_mass_kg:g} kg, "
        f"viscous {d.viscous_n_s_per_m:g} N*s/m, Coulomb {d.coulomb_n:g} N)"
    )


def add_axis_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--axis MODEL[:key=value,...]`` (read by :func:`apply_axis_and_move`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument("--axis", metavar="MODEL[:KEY=VALUE,...]", help=_HelpWhenShown(axis_help))


class _HelpWhenShown(str):
    """A help text built when argparse shows it, not when the parser is built.

    argparse expands a help string as ``help % params`` when it formats the help; this ``%``
    builds the text then. :func:`axis_help` imports the rig package (and numpy) for the ServoAxis
    defaults: ~0.1 s that every command taking ``--axis`` paid while parsing, before its own work
    could start (``report`` starts its render worker only after parsing).
    """

    def __new__(cls, build: Any) -> _HelpWhenShown:
        text = super().__new__(cls, "(shown with --help)")
        text._build = build
        return text

    def __mod__(self, params: Any) -> str:
        return str(self._build()) % params


def add_move_arguments(parser: argparse.ArgumentParser, *, duration: bool = True) -> None:
    """Add ``--profile SPEC``, ``--settle-tolerance M`` and (with ``duration``) ``--duration S``.

    Read by :func:`apply_axis_and_move`. Without ``--profile`` the rig's own move is run
    (``rig.command.profile()``: the step of thesis-lab, the trapezoid of belt-servo...);
    without ``--duration`` the rig's horizon (``command.duration_s``, automatic when the
    rig leaves it out).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    duration : bool
        Also add ``--duration S`` (default True).
    """
    parser.add_argument(
        "--profile", metavar="SPEC",
        help="motion profile instead of the rig's move: 'trapezoid:distance=0.6,v=0.5,a=2', "
        "'scurve:distance=0.6,v=0.5,a=2,j=20' or 'csv:FILE' (columns time_s, setpoint_m); "
        "the shaper, if any, filters it (default: the rig's [command] move)",
    )
    parser.add_argument(
        "--settle-tolerance", metavar="M",
        help="settled when the position stays within M metres of the target after the move ends "
        "(default: the rig's rule, e.g. 1 mm, or thesis-lab's 2 %% of the distance)",
    )
    if duration:
        parser.add_argument(
            "--duration", metavar="S",
            help="simulated horizon, s (default: the rig's command.duration_s, else automatic from the "
            "move, the shaper, the settling and the lowest slosh mode)",
        )


def _axis_value(model: str, key: str, field: str, text: str) -> float | bool:
    where = f"--axis {model}: {key}"
    if field.endswith("_feedforward"):
        word = text.strip().lower()
        if word not in _BOOL_WORDS:
            raise SloshshaperError(f"{where} must be on or off, got {text!r}")
        return _BOOL_WORDS[word]
    return parse_float(where, text)


def parse_axis(text: str, current: Any = None) -> Any:
    """``MODEL[:key=value,...]`` as an axis model (:mod:`sloshshaper.rig.axis`).

    Parameters
    ----------
    text : str
        ``dc-motor``, ``ideal`` or ``servo[:key=value,...]`` (keys :data:`AXIS_KEYS` or the
        ServoAxis field names).
    current : axis, optional
        The rig's axis: a servo's keys not given keep its values (else the ServoAxis defaults).

    Returns
    -------
    DcMotorAxis, ServoAxis or IdealAxis

    Raises
    ------
    SloshshaperError
        For an unknown model or key, a key given twice or to a model that takes none, a
        value that is not a number (or on/off), or one the axis refuses (non-positive gain,
        bandwidth, limit or mass); one line naming the key.

    Examples
    --------
    >>> parse_axis("servo:kv=50,a_max=8").max_acceleration_m_per_s2
    8.0
    >>> parse_axis("ideal").model
    'ideal'
    """
    import dataclasses

    from sloshshaper.rig.axis import AXIS_MODELS

    model, _, rest = str(text).partition(":")
    model = model.strip().lower()
    if model not in AXIS_MODELS:
        raise SloshshaperError(f"--axis: unknown axis model {model!r}; accepted: {', '.join(AXIS_MODELS)}")
    items = [s.strip() for s in rest.split(",") if s.strip()]
    if model != "servo":
        if items:
            why = ("takes its values from the rig's [motor], [cart], [friction] and [controller]"
                   if model == "dc-motor" else "follows the command exactly")
            raise SloshshaperError(f"--axis {model} takes no keys (it {why}), got {rest.strip()!r}")
        return AXIS_MODELS[model]()
    fields = set(AXIS_KEYS.values())
    changes: dict[str, Any] = {}
    for item in items:
        key, eq, val = item.partition("=")
        key = key.strip().lower()
        field = AXIS_KEYS.get(key, key if key in fields else None)
        if not eq or field is None:
            what = f"expected key=value, got {item!r}" if not eq else f"unknown key {key!r}"
            raise SloshshaperError(
                f"--axis servo: {what}; keys: {', '.join(AXIS_KEYS)} "
                f"(or the full names: {', '.join(AXIS_KEYS.values())})"
            )
        if field in changes:
            raise SloshshaperError(f"--axis servo: {field} given twice")
        changes[field] = _axis_value(model, key, field, val)
    from sloshshaper.rig.axis import ServoAxis

    base = current if isinstance(current, ServoAxis) else ServoAxis()
    try:
        return dataclasses.replace(base, **changes)
    except SloshshaperError as exc:
        raise SloshshaperError(f"--axis {text.strip()}: {exc}") from None


def _profile_from_args(args: argparse.Namespace) -> Any:
    """The --profile move; --distance may repeat its distance but not contradict it."""
    from sloshshaper.shapers.profiles import parse_profile_spec

    profile = parse_profile_spec(args.profile)
    d = float(profile.distance_m)
    if d == 0.0:
        raise SloshshaperError(
            f"--profile {args.profile!r} ends where it starts (distance 0 m); "
            "a simulated move needs a distance"
        )
    given = getattr(args, "distance", None)
    if given is not None:
        x = parse_float("--distance", given)
        if abs(x - d) > 1e-9 * max(1.0, abs(d)):
            raise SloshshaperError(
                f"--distance {x:g} m contradicts the profile's distance {d:g} m; "
                "give the distance once, inside --profile"
            )
    return profile


def _command_of_profile(profile: Any) -> dict[str, Any]:
    """The rig ``[command]`` fields that describe ``profile`` (a CSV table: only its distance)."""
    from sloshshaper.shapers.profile_types import SCurveProfile, TrapezoidProfile

    if isinstance(profile, TrapezoidProfile):
        return dict(move="trapezoid", distance_m=profile.distance_m, velocity_m_per_s=profile.v_max_m_s,
                    acceleration_m_per_s2=profile.a_max_m_s2, jerk_m_per_s3=None)
    if isinstance(profile, SCurveProfile):
        return dict(move="scurve", distance_m=profile.distance_m, velocity_m_per_s=profile.v_max_m_s,
                    acceleration_m_per_s2=profile.a_max_m_s2, jerk_m_per_s3=profile.j_max_m_s3)
    return dict(move="step", distance_m=profile.distance_m, velocity_m_per_s=None,
                acceleration_m_per_s2=None, jerk_m_per_s3=None)


#: how the rig's command and axis fields read when a flag set them
MOVE_FLAG_WORDS: Mapping[str, str] = {
    "command.distance_m": "--distance",
    "command.settle_tolerance_m": "--settle-tolerance",
    "command.duration_s": "--duration",
}


def apply_axis_and_move(rig: Rig, args: argparse.Namespace) -> tuple[Rig, Profile | None]:
    """The rig with ``--axis``, ``--profile``, ``--distance``, ``--settle-tolerance``, ``--duration`` applied.

    Options a command does not define are skipped. A trapezoid or S-curve ``--profile``
    becomes the rig's ``[command]`` move (so a report or a design sees it too); a CSV one
    sets only the distance. ``--distance`` without ``--profile`` scales the rig's own move.
    The move is checked against the axis before any work
    (:func:`sloshshaper.rig.check_move`: a servo's acceleration and velocity limits).

    Parameters
    ----------
    rig : Rig
        The rig of ``--preset`` / ``--config`` (:func:`rig_from_args`).
    args : argparse.Namespace
        The parsed options (:func:`add_axis_argument`, :func:`add_move_arguments`).

    Returns
    -------
    rig : Rig
        The rig to run.
    profile : Profile or None
        The unshaped move to run: the ``--profile`` one, else ``rig.command.profile()``
        (None for a step).

    Raises
    ------
    SloshshaperError
        One line naming the flag: a bad axis or profile, a contradicting ``--distance``, a
        ``--settle-tolerance`` or ``--duration`` not > 0, or a move the axis cannot make.
    """
    from sloshshaper.rig import check_move

    if getattr(args, "axis", None) is not None:
        rig = rig.with_axis(parse_axis(args.axis, rig.axis))
    with flag_words(MOVE_FLAG_WORDS):
        if getattr(args, "profile", None) is not None:
            profile = _profile_from_args(args)
            rig = rig.with_command(**_command_of_profile(profile))
        else:
            if getattr(args, "distance", None) is not None:
                rig = rig.with_command(distance_m=parse_float("--distance", args.distance))
            profile = rig.command.profile()
        if getattr(args, "settle_tolerance", None) is not None:
            tol = parse_float("--settle-tolerance", args.settle_tolerance)
            tol = check_positive("--settle-tolerance", tol, "m")
            rig = rig.with_command(settle_tolerance_m=tol, settle_fraction=None)
        if getattr(args, "duration", None) is not None:
            duration = check_positive("--duration", parse_float("--duration", args.duration), "s")
            rig = rig.with_command(duration_s=duration)
    where = f"--profile {args.profile}" if getattr(args, "profile", None) is not None else "the rig's move"
    try:
        check_move(rig, profile)
    except SloshshaperError as exc:
        raise SloshshaperError(f"{where}: {exc}") from None
    return rig, profile
