"""TOML rig files: one table per parameter object, one key per field (stdlib ``tomllib``).

A rig file is complete: every field must be given except the optional ones (those
whose default is "not set": ``friction.mu_static``, ``controller.sample_period_s``,
``liquid.damping_ratio``, ``liquid.max_modes``), which are left out to mean "not set",
and ``liquid.frequency_scale`` (the multiplier on the model's slosh frequencies that
``sloshshaper fit`` identifies), which is always written and read as 1 when left out,
so files from before that key existed still load.
Unknown tables or keys, wrong types and missing values raise
:class:`~sloshshaper.SloshshaperError` naming the key, e.g.
``rig.toml: [controller] kp_v_per_m must be a number (V/m), got "25"``. Keys carry their
unit like the fields they set; a key from before a field was renamed to carry its unit is
refused with a message naming the new one, e.g.
``rig.toml: [tank] key 'fill' was renamed 'fill_m' (m)`` (:data:`~sloshshaper.rig.rig.FORMER_NAMES`).

The ``[axis]`` table says which plant moves the container (:mod:`sloshshaper.rig.axis`):
``model = "dc-motor"`` (the thesis motor, whose values are the ``[motor]``, ``[cart]``,
``[friction]`` and ``[controller]`` tables), ``"servo"`` (a drive's cascade: every key of
:data:`AXIS_KEYS`, e.g. ``kv_per_s = 30.0``) or ``"ideal"`` (the container follows the
command). A file without ``[axis]`` is moved by the DC motor, so files from before the
table existed still load. A servo or ideal rig has no motor tables: given, they are
refused (``[motor] is used only by model = "dc-motor"``), and the rig keeps the thesis-lab
values of those fields.

The ``[tank]`` table describes a rectangular tank (``length_m``, ``width_m``,
``wall_height_m``, ``fill_m``, ``density_kg_per_m3``) unless it has a ``shape`` key:
``"cylinder"``, ``"axisymmetric"`` (a profile or a named beaker, bottle, flask or cone) or
``"prismatic"`` (a trough's section), with lengths in ``_m`` or ``_mm``
(:mod:`sloshshaper.io.config_tank`). The liquid in a shaped tank is damped by the laminar
boundary-layer estimate for water unless ``[liquid]`` gives ``zeta_k_s``, ``damping_ratio``
or ``viscosity_m2_s`` (then ``zeta_k_s`` may be left out).

``sloshshaper rig show --preset thesis-lab`` (or ``belt-servo``, ``gantry-ideal``) prints a
working file to start from.

Examples
--------
>>> from sloshshaper.rig import preset
>>> text = rig_to_toml(preset("thesis-lab"))
>>> rig_from_toml(text) == preset("thesis-lab")
True
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from pathlib import Path
from typing import Any

from sloshshaper._errors import SloshshaperError
from sloshshaper._nesting import check_toml_nesting
from sloshshaper._text import read_text
from sloshshaper.io.config_axis import AXIS_KEYS, MOTOR_TABLES, axis_from_table, axis_notes
from sloshshaper.io.config_tank import SHAPE_KEY_COMMENTS, is_shaped, tank_from_table, tank_table
from sloshshaper.rig import Cart, Command, Controller, Friction, Liquid, Motor, Rig, Tank
from sloshshaper.rig.axis import DcMotorAxis
from sloshshaper.rig.rig import FORMER_NAMES

__all__ = [
    "AXIS_KEYS", "MOTOR_TABLES", "SECTIONS", "load_rig", "rig_from_dict", "rig_from_toml", "rig_to_dict",
    "rig_to_toml", "save_rig", "toml_comment",
]

#: table name → (class, {field: unit/comment})
SECTIONS: dict[str, tuple[type, dict[str, str]]] = {
    "motor": (Motor, {
        "rm_ohm": "armature resistance Rm, ohm",
        "km_v_s_per_rad": "back-emf constant Km, V·s/rad",
        "kg": "gearbox ratio Kg",
        "pinion_radius_m": "pinion radius r, m",
        "t1": "volt tuning factor (C1 = t1·Km·Kg/(Rm·r))",
        "t2": "back-emf tuning factor (C2 = t2·Km²·Kg²/(Rm·r²))",
    }),
    "cart": (Cart, {"mass_kg": "cart mass without liquid, kg"}),
    "friction": (Friction, {
        "mu": "Coulomb coefficient μ (0 = no friction)",
        "mu_static": "static limit coefficient μs (leave out: μs = μ)",
        "stick_velocity_m_per_s": "stick velocity threshold, m/s",
    }),
    "controller": (Controller, {
        "kp_v_per_m": "proportional gain Kp, V/m",
        "saturation_v": "saturation voltage, V (inf = none)",
        "sample_period_s": "discrete controller period, s (leave out: continuous)",
    }),
    "tank": (Tank, {
        "length_m": "inside length along the motion L, m",
        "width_m": "inside width B, m",
        "wall_height_m": "wall height, m",
        "fill_m": "liquid depth h, m (< wall_height_m)",
        "density_kg_per_m3": "liquid density ρ, kg/m³",
    }),
    "liquid": (Liquid, {
        "zeta_k_s": "stiffness-proportional damping ζK, s (ζn = ζK·ωn/2, ωn after frequency_scale)",
        "damping_ratio": "one modal damping ratio for all modes (leave out: use zeta_k_s)",
        "model": '"fe" (Q4 finite elements) or "analytic"',
        "mesh": "FE elements [along L, along depth]",
        "max_frequency_hz": "keep excited modes up to this frequency, Hz (leave out: the converged mode set)",
        "max_modes": "keep at most this many excited modes (leave out: no limit)",
        "frequency_scale": "multiplier on the model's slosh frequencies, from `sloshshaper fit` "
                           "(1 = the model as computed)",
        "damping_on_cart": "the modes' damping force acts on the cart too (true: momentum conserved; "
                           "false: thesis eq. 2-15)",
        "viscosity_m2_s": "kinematic viscosity ν for the laminar boundary-layer damping, m²/s "
                          "(leave out: zeta_k_s; water 1.0e-6)",
    }),
    "command": (Command, {
        "distance_m": "move distance, m",
        "time_resolution_s": "impulse times are rounded to multiples of this, s",
        "move": '"step" (thesis), "trapezoid" (velocity, acceleration) or "scurve" (and jerk)',
        "velocity_m_per_s": "profile velocity limit, m/s (trapezoid, scurve; leave out for a step)",
        "acceleration_m_per_s2": "profile acceleration limit, m/s² (trapezoid, scurve; leave out for a step)",
        "jerk_m_per_s3": "profile jerk limit, m/s³ (scurve only)",
        "settle_tolerance_m": "settled: the position stays within this of the target after the move "
                              "ends, m (give this or settle_fraction; both left out: 0.001)",
        "settle_fraction": "the thesis rule instead: within this fraction of the distance, in (0, 1) "
                           "(give this or settle_tolerance_m)",
        "duration_s": "simulated horizon, s (leave out: from the move, shaper, settling and lowest mode)",
    }),
}

_OPTIONAL = {
    ("friction", "mu_static"), ("controller", "sample_period_s"),
    ("liquid", "damping_ratio"), ("liquid", "max_modes"), ("liquid", "max_frequency_hz"),
    ("liquid", "viscosity_m2_s"),
    ("command", "velocity_m_per_s"), ("command", "acceleration_m_per_s2"), ("command", "jerk_m_per_s3"),
    ("command", "settle_fraction"), ("command", "duration_s"),
}
#: keys with a default value that a file may leave out (files written before the key
#: existed still load); the writer always writes them, like every key that is set
_DEFAULTS = {
    ("liquid", "frequency_scale"): 1.0, ("liquid", "damping_on_cart"): True,
    ("command", "move"): "step", ("command", "settle_tolerance_m"): 0.001,
}
_INTS = {("liquid", "max_modes")}
_STRS = {("liquid", "model"), ("command", "move")}
_BOOLS = {("liquid", "damping_on_cart")}


def _where(source: str) -> str:
    return f"{source}: " if source else ""


def _unit(comment: str) -> str:
    """The unit a key comment ends with: ``"liquid depth h, m (< wall_height_m)"`` → ``"m"``."""
    return comment.split(" (")[0].rsplit(", ", 1)[-1]


def _refuse_former_keys(source: str, section: str, table: dict[str, Any]) -> None:
    """Raise for a key that a field had before it was renamed to carry its unit."""
    renamed = {old: new for new, old in FORMER_NAMES.get(section, {}).items()}
    for key in table:
        if key in renamed:
            new = renamed[key]
            raise SloshshaperError(
                f"{_where(source)}[{section}] key {key!r} was renamed {new!r} "
                f"({_unit(SECTIONS[section][1][new])})"
            )


def _check_value(source: str, section: str, key: str, value: Any) -> Any:
    unit = SECTIONS[section][1][key]
    loc = f"{_where(source)}[{section}] {key}"
    if (section, key) in _BOOLS:
        if not isinstance(value, bool):
            raise SloshshaperError(f"{loc} must be true or false ({unit}), got {value!r}")
        return value
    if (section, key) in _STRS:
        if not isinstance(value, str):
            raise SloshshaperError(f"{loc} must be a string ({unit}), got {value!r}")
        return value
    if (section, key) == ("liquid", "mesh"):
        if not (isinstance(value, list) and len(value) == 2
                and all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
            raise SloshshaperError(f"{loc} must be two whole numbers like [20, 20] ({unit}), got {value!r}")
        return tuple(value)
    if (section, key) in _INTS:
        if not isinstance(value, int) or isinstance(value, bool):
            raise SloshshaperError(f"{loc} must be a whole number ({unit}), got {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SloshshaperError(f"{loc} must be a number ({unit}), got {value!r}")
    return float(value)


def _table_from_dict(data: dict[str, Any], source: str, section: str) -> Any:
    """One component from its table (the section's class, every key checked)."""
    cls, fields = SECTIONS[section]
    if section not in data:
        raise SloshshaperError(f"{_where(source)}missing table [{section}] (keys: {', '.join(fields)})")
    table = data[section]
    if not isinstance(table, dict):
        raise SloshshaperError(f"{_where(source)}[{section}] must be a table, got {table!r}")
    _refuse_former_keys(source, section, table)
    bad = sorted(set(table) - set(fields))
    if bad:
        raise SloshshaperError(
            f"{_where(source)}[{section}] unknown key(s) {bad}; accepted: {', '.join(fields)}"
        )
    kwargs = {}
    for key in fields:
        if key not in table:
            if (section, key) in _OPTIONAL:
                kwargs[key] = None
                continue
            if (section, key) == ("command", "settle_tolerance_m") and "settle_fraction" in table:
                kwargs[key] = None  # the thesis rule replaces the tolerance
                continue
            if (section, key) in _DEFAULTS:
                kwargs[key] = _DEFAULTS[section, key]
                continue
            raise SloshshaperError(f"{_where(source)}[{section}] missing key {key} ({fields[key]})")
        kwargs[key] = _check_value(source, section, key, table[key])
    try:
        return cls(**kwargs)
    except SloshshaperError as exc:
        raise SloshshaperError(f"{_where(source)}[{section}] {exc}") from None


def rig_from_dict(data: dict[str, Any], source: str = "") -> Rig:
    """Build a :class:`Rig` from the parsed TOML tables (see the module docstring).

    Parameters
    ----------
    data : dict
        ``{"name": str, "axis": {...}, "motor": {...}, "cart": {...}, ...}``: one table per
        entry of :data:`SECTIONS`, one key per field (SI units, the unit in the key); ``name``
        defaults to ``"custom"``. ``axis`` (keys :data:`AXIS_KEYS`) is optional: left out, the
        rig is moved by the thesis DC motor (``model = "dc-motor"``). With ``model = "servo"``
        or ``"ideal"`` the tables of :data:`MOTOR_TABLES` are refused (that axis does not use
        them) and the rig keeps the thesis-lab values of those fields.
    source : str
        Where the data came from (a file name), prefixed to every message; default none.

    Returns
    -------
    Rig
        The validated rig.

    Raises
    ------
    SloshshaperError
        If ``data`` is not a table of tables, a table or key is unknown or missing, a key
        has a former name (the message names the new one), a value has the wrong type, a
        table is given that the axis model does not use, or a component rejects its values;
        the message names the table and the key.
    """
    if not isinstance(data, dict):
        raise SloshshaperError(f"{_where(source)}a rig must be a table of tables, got {type(data).__name__}")
    unknown = sorted(set(data) - set(SECTIONS) - {"name", "axis"})
    if unknown:
        raise SloshshaperError(
            f"{_where(source)}unknown table(s) or key(s) {unknown}; accepted: name, [axis], "
            + ", ".join(f"[{s}]" for s in SECTIONS)
        )
    name = data.get("name", "custom")
    if not isinstance(name, str):
        raise SloshshaperError(f"{_where(source)}name must be a string, got {name!r}")
    axis = axis_from_table(data["axis"], source) if "axis" in data else DcMotorAxis()
    parts: dict[str, Any] = {}
    if axis.model != "dc-motor":
        from sloshshaper.rig import preset

        lab = preset("thesis-lab")
        for section in MOTOR_TABLES:
            if section in data:
                raise SloshshaperError(
                    f'{_where(source)}[{section}] is used only by model = "dc-motor" (this rig\'s '
                    f"[axis] model is {axis.model!r}); leave the table out"
                )
            parts[section] = getattr(lab, section)
    tank_table_ = data.get("tank")
    if is_shaped(tank_table_):
        parts["tank"] = tank_from_table(tank_table_, source)
        data = {**data, "liquid": _shaped_liquid_table(data.get("liquid"))}
    elif isinstance(tank_table_, dict) and "shape" in tank_table_:
        data = {**data, "tank": {k: v for k, v in tank_table_.items() if k != "shape"}}
    for section in SECTIONS:
        if section not in parts:
            parts[section] = _table_from_dict(data, source, section)
    return Rig(name=name, axis=axis, **parts)


def _shaped_liquid_table(table: Any) -> Any:
    """The [liquid] table of a shaped tank: water's boundary-layer damping unless the file says otherwise."""
    if not isinstance(table, dict):
        return table
    if not ({"zeta_k_s", "damping_ratio", "viscosity_m2_s"} & set(table)):
        from sloshshaper.liquid.viscous import WATER_KINEMATIC_VISCOSITY_M2_S

        table = {**table, "viscosity_m2_s": WATER_KINEMATIC_VISCOSITY_M2_S}
    if "zeta_k_s" not in table:
        table = {**table, "zeta_k_s": Liquid().zeta_k_s}  # not used: the damping is given otherwise
    return table


def rig_from_toml(text: str, source: str = "") -> Rig:
    """Parse TOML text into a :class:`Rig`.

    Parameters
    ----------
    text : str
        A rig file's content (see the module docstring).
    source : str
        Where the text came from (a file name), prefixed to every message; default none.

    Returns
    -------
    Rig
        The validated rig.

    Raises
    ------
    SloshshaperError
        If ``text`` is not valid TOML, or for any reason :func:`rig_from_dict` gives.
    """
    try:
        data = tomllib.loads(check_toml_nesting(text, f"{_where(source)}the TOML"))
    except tomllib.TOMLDecodeError as exc:
        raise SloshshaperError(f"{_where(source)}invalid TOML: {exc}") from None
    return rig_from_dict(data, source)


def load_rig(path: str | os.PathLike[str]) -> Rig:
    """Read a TOML rig file; errors name the file, the table and the key.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML rig file (UTF-8), in the layout :func:`rig_to_toml` writes.

    Returns
    -------
    Rig
        The validated rig the file describes.

    Raises
    ------
    SloshshaperError
        If the file does not exist or cannot be read, is not valid TOML, has an unknown or
        missing table or key, uses a former key name (the message names the new one), or
        holds a value of the wrong type or one the rig's components reject; the message
        names the file, the table and the key.
    """
    p = Path(path)
    return rig_from_toml(read_text(p, "rig file"), str(p))


def _used_sections(rig: Rig) -> tuple[str, ...]:
    """The tables a file of ``rig`` holds besides [axis]: the motor's only for the DC motor."""
    if rig.axis.model == "dc-motor":
        return tuple(SECTIONS)
    return tuple(s for s in SECTIONS if s not in MOTOR_TABLES)


def rig_to_dict(rig: Rig, *, json_safe: bool = False) -> dict[str, Any]:
    """Nested dict in the TOML layout (unset optional keys left out).

    ``json_safe`` gives what ``rig show --json`` prints: infinities as the string "inf",
    and the keys JSON outputs have always used, i.e. the former names of the fields that
    were renamed to carry their unit (:data:`~sloshshaper.rig.rig.FORMER_NAMES`).
    The ``axis`` table comes first; a rig not moved by the DC motor has no ``motor``,
    ``cart``, ``friction`` or ``controller`` table (:data:`MOTOR_TABLES`).

    Parameters
    ----------
    rig : Rig
        The rig to describe.
    json_safe : bool
        Give the JSON form described above (default False: the TOML form, which
        :func:`rig_from_dict` reads back to an equal rig).

    Returns
    -------
    dict
        ``{"name": ..., "axis": {"model": ..., ...}, "motor": {...}, ...}``, tuples as lists.
    """
    axis = rig.axis
    out: dict[str, Any] = {
        "name": rig.name,
        "axis": {"model": axis.model, **{f.name: getattr(axis, f.name) for f in dataclasses.fields(axis)}},
    }
    for section in _used_sections(rig):
        obj = getattr(rig, section)
        if section == "tank" and rig.tank.container is not None:
            out[section] = tank_table(rig.tank)
            continue
        former = FORMER_NAMES.get(section, {}) if json_safe else {}
        table = {}
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            if v is None:
                continue  # also a rectangular tank's container
            if isinstance(v, tuple):
                v = list(v)
            if json_safe and isinstance(v, float) and math.isinf(v):
                v = "inf" if v > 0 else "-inf"
            table[former.get(f.name, f.name)] = v
        out[section] = table
    return out


#: TOML basic-string escapes with a short form; other control characters get \uXXXX
_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}
#: ASCII spellings of the symbols in the comments, for an output that cannot carry them
_ASCII_SPELLINGS = {"μ": "mu", "ζ": "zeta", "ρ": "rho", "ω": "w", "·": "*", "²": "^2", "³": "^3"}


def _unicode_escape(ch: str) -> str:
    return f"\\u{ord(ch):04X}" if ord(ch) < 0x10000 else f"\\U{ord(ch):08X}"


def _toml_string(v: str, ascii_only: bool = False) -> str:
    """``v`` as a TOML basic string that ``tomllib`` reads back to ``v`` (control characters escaped)."""
    out = []
    for ch in v:
        code = ord(ch)
        if 0xD800 <= code <= 0xDFFF:
            raise SloshshaperError(f"cannot write {v!r} to TOML: it holds a lone surrogate U+{code:04X}")
        if ch in _TOML_ESCAPES:
            out.append(_TOML_ESCAPES[ch])
        elif code < 0x20 or 0x7F <= code <= 0x9F or (ascii_only and code > 0x7E):
            out.append(_unicode_escape(ch))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def toml_comment(text: str, ascii_only: bool = False) -> str:
    """``text`` as the body of one TOML comment line: control characters (TOML refuses them) escaped.

    Parameters
    ----------
    text : str
    ascii_only : bool
        Also spell μ, ζ, ρ, ·, ² in ASCII and escape any other non-ASCII character.

    Returns
    -------
    str
        To be written after ``"# "``; ``tomllib`` reads the file it ends up in.
    """
    if ascii_only:
        text = "".join(_ASCII_SPELLINGS.get(ch, ch) for ch in text)
    return "".join(
        _unicode_escape(ch) if (ord(ch) < 0x20 and ch != "\t") or 0x7F <= ord(ch) <= 0x9F
        or 0xD800 <= ord(ch) <= 0xDFFF or (ascii_only and ord(ch) > 0x7E) else ch
        for ch in text
    )


def _toml_value(v: Any, ascii_only: bool = False) -> str:
    if isinstance(v, str):
        return _toml_string(v, ascii_only)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x, ascii_only) for x in v) + "]"
    raise SloshshaperError(f"cannot write {v!r} to TOML")  # pragma: no cover


def _table_lines(table: dict[str, Any], fields: dict[str, str], ascii_only: bool) -> list[str]:
    """``key = value  # comment`` for every key; an unset optional key is a commented-out line."""
    width = max(len(k) for k in fields)
    lines = []
    for key, comment in fields.items():
        if key in table:
            value = _toml_value(table[key], ascii_only)
            lines.append(f"{key:<{width}} = {value:<10} # {toml_comment(comment, ascii_only)}")
        else:
            lines.append(f"{'# ' + key:<{width}} = {'...':<10} # {toml_comment(comment, ascii_only)}")
    return lines


def rig_to_toml(rig: Rig, *, ascii_only: bool = False) -> str:
    """The rig as a commented TOML file that :func:`load_rig` reads back to an equal rig.

    Parameters
    ----------
    rig : Rig
        The rig to write.
    ascii_only : bool
        Write only ASCII (for an output that cannot carry more): the comments spell
        μ, ζ, ρ, ·, ² as mu, zeta, rho, *, ^2, and strings use ``\\u`` escapes.

    Returns
    -------
    str
        The file: a header comment, the ``[axis]`` table, then one table per component the
        axis uses with every key and its unit as a comment; an unset optional key is a
        commented-out line.
    """
    head = f"sloshshaper rig file: {rig.name} (SI units; see DESIGN.md \"Rig\" and thesis appendix A)"
    lines = [
        "# " + toml_comment(head, ascii_only),
        f"name = {_toml_value(rig.name, ascii_only)}",
    ]
    d = rig_to_dict(rig)
    lines += ["", *("# " + toml_comment(n, ascii_only) for n in axis_notes(rig)), "[axis]"]
    keys = {k: AXIS_KEYS[k] for k in d["axis"]}
    lines += _table_lines(d["axis"], keys, ascii_only)
    for section in _used_sections(rig):
        lines.append("")
        lines.append(f"[{section}]")
        if section == "tank" and rig.tank.container is not None:
            keys = {k: SHAPE_KEY_COMMENTS.get(k, "") for k in d[section]}
            lines += _table_lines(d[section], keys, ascii_only)
            continue
        lines += _table_lines(d[section], SECTIONS[section][1], ascii_only)
    return "\n".join(lines) + "\n"


def save_rig(path: str | os.PathLike[str], rig: Rig) -> Path:
    """Write :func:`rig_to_toml` to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file to write (replaced if it exists; its directory must exist).
    rig : Rig
        The rig to save; :func:`load_rig` reads the file back to an equal rig.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    SloshshaperError
        If ``path`` is an existing directory, or its directory does not exist or cannot be
        written (nothing is left behind).
    """
    from sloshshaper._files import write_text

    return write_text(path, rig_to_toml(rig))



