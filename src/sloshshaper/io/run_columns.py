"""Columns and units of a recorded-run CSV: header names, unit suffixes, ``# units:`` lines.

Tables are data: :data:`UNITS` (quantity -> unit -> factor to SI), :data:`COLUMN_ALIASES`
(column base name -> quantity); used by :mod:`.run_reader`.
"""

from __future__ import annotations

import re

from sloshshaper._errors import SloshshaperError
from sloshshaper.shapers.shaper import Shaper

__all__ = [
    "COLUMN_ALIASES",
    "FIELD_OF",
    "META_KEYS",
    "REQUIRED_COLUMNS",
    "UNITS",
    "accepted_units",
    "parse_column",
    "parse_impulses",
    "parse_units",
]

#: quantity -> accepted unit -> factor to SI (None: needs a calibration constant).
UNITS: dict[str, dict[str, float | None]] = {
    "t": {"s": 1.0, "ms": 1e-3},
    "x": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "level": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "x_cmd": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "v": {"m_per_s": 1.0, "m/s": 1.0, "cm_per_s": 1e-2, "cm/s": 1e-2, "mm_per_s": 1e-3, "mm/s": 1e-3},
    "voltage": {"v": 1.0},
}
_UNIT_ALIASES = {"count": "counts", "cnt": "counts", "cts": "counts", "sec": "s", "mps": "m/s"}

#: column base name (lower case) -> quantity.
COLUMN_ALIASES: dict[str, str] = {
    "t": "t", "time": "t",
    "x": "x", "cart": "x", "position": "x", "cart_position": "x", "x_cart": "x", "pos": "x",
    "level": "level", "water_level": "level", "wall_elevation": "level", "eta": "level",
    "elevation": "level", "slosh": "level",
    "x_cmd": "x_cmd", "cmd": "x_cmd", "command": "x_cmd", "x_d": "x_cmd", "x_ref": "x_cmd",
    "v": "v", "velocity": "v", "cart_velocity": "v",
    "voltage": "voltage", "u": "voltage",
}
#: Quantities every run must have.
REQUIRED_COLUMNS = ("t", "x", "level")
#: quantity -> :class:`~sloshshaper.io.run_types.Run` field.
FIELD_OF = {"x": "x_m", "level": "level_m", "x_cmd": "x_cmd_m", "v": "v_m_per_s", "voltage": "voltage_v"}
#: Keys of the ``# key: value`` metadata lines above the header.
META_KEYS = ("units", "distance_m", "fill_m", "shaper", "cart_cm_per_count", "level_cm_per_count")


def _norm_unit(u: str) -> str:
    u = u.strip().lower()
    return _UNIT_ALIASES.get(u, u)


def accepted_units(quantity: str) -> str:
    """The accepted units of ``quantity``, comma-separated, for messages.

    Parameters
    ----------
    quantity : str
        A key of :data:`UNITS`.

    Returns
    -------
    str
    """
    return ", ".join(UNITS[quantity])


def parse_units(text: str, *, where: str = "units") -> dict[str, str]:
    """Parse ``"t=s, x=counts, level=cm"`` into ``{"t": "s", "x": "counts", "level": "cm"}``.

    Quantity names may be any column alias (``time``, ``water_level``...); units are checked.

    Parameters
    ----------
    text : str
        ``quantity=unit`` pairs separated by ``,`` or ``;``.
    where : str
        What the text is, for messages (default ``"units"``).

    Returns
    -------
    dict of str to str
        Canonical quantity (``t``, ``x``, ``level``, ``x_cmd``, ``v``, ``voltage``) to
        normalized unit.

    Raises
    ------
    SloshshaperError
        If a pair has no ``=``, or names an unknown quantity or a unit not accepted for it.

    Examples
    --------
    >>> parse_units("t=ms, x=counts")
    {'t': 'ms', 'x': 'counts'}
    """
    out: dict[str, str] = {}
    for part in (p.strip() for p in re.split(r"[,;]", text)):
        if not part:
            continue
        if "=" not in part:
            raise SloshshaperError(f"{where}: expected quantity=unit, got {part!r} (e.g. 'x=counts')")
        name, unit = (s.strip() for s in part.split("=", 1))
        q = COLUMN_ALIASES.get(name.lower())
        if q is None:
            raise SloshshaperError(
                f"{where}: unknown quantity {name!r}; accepted t, x, level, x_cmd, v, voltage"
            )
        u = _norm_unit(unit)
        if u not in UNITS[q]:
            raise SloshshaperError(f"{where}: unknown unit {unit!r} for {q}; accepted {accepted_units(q)}")
        out[q] = u
    return out


def parse_impulses(text: str) -> Shaper:
    """Parse ``"0.4@0, 0.6@0.52"`` (amplitude@time_s pairs) into a :class:`Shaper`.

    Parameters
    ----------
    text : str
        Comma-separated ``amplitude@time`` pairs, times in s.

    Returns
    -------
    Shaper
        The impulses (negative amplitudes allowed when one is given).

    Raises
    ------
    SloshshaperError
        If a part is not ``amplitude@time`` with numbers, there is no pair, or the
        impulses are not a valid shaper.

    Examples
    --------
    >>> parse_impulses("0.4@0, 0.6@0.52").times_s.tolist()
    [0.0, 0.52]
    """
    amps, times = [], []
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        m = re.fullmatch(r"([-+0-9.eE]+)\s*@\s*([-+0-9.eE]+)", part)
        if m is None:
            raise SloshshaperError(
                f"impulses must be amplitude@time pairs like '0.4@0,0.6@0.52', got {part!r}"
            )
        try:
            amps.append(float(m.group(1)))
            times.append(float(m.group(2)))
        except ValueError:
            raise SloshshaperError(f"impulse {part!r} is not amplitude@time with numbers") from None
    if not amps:
        raise SloshshaperError(f"impulses must be amplitude@time pairs like '0.4@0,0.6@0.52', got {text!r}")
    return Shaper(amps, times, allow_negative=any(a < 0 for a in amps))


def parse_column(name: str, col: int) -> tuple[str, str | None]:
    """Column header -> (quantity, unit or None).

    Parameters
    ----------
    name : str
        The header field (``"x_counts"``, ``"level [cm]"``, ``"time"``...).
    col : int
        Its 1-based column, for messages.

    Returns
    -------
    (str, str or None)
        The quantity and the unit the name carries (None when it carries none).

    Raises
    ------
    SloshshaperError
        For an unknown column or unit.

    Examples
    --------
    >>> parse_column("level [cm]", 3)
    ('level', 'cm')
    """
    raw = name.strip().strip('"').strip("'")
    low = raw.lower()
    m = re.fullmatch(r"(.+?)\s*[\[(]\s*([^\])]+?)\s*[\])]", low)
    if m:
        base, unit = m.group(1).strip().replace(" ", "_"), m.group(2)
        q = COLUMN_ALIASES.get(base)
        if q is None:
            raise _unknown_column(raw, col)
        return q, _check_unit(q, unit, raw, col)
    low = low.replace(" ", "_")
    if low in COLUMN_ALIASES:
        return COLUMN_ALIASES[low], None
    # longest alias that is a prefix followed by "_unit"
    for base in sorted(COLUMN_ALIASES, key=len, reverse=True):
        if low.startswith(base + "_"):
            q = COLUMN_ALIASES[base]
            return q, _check_unit(q, low[len(base) + 1:], raw, col)
    raise _unknown_column(raw, col)


def _check_unit(q: str, unit: str, raw: str, col: int) -> str:
    u = _norm_unit(unit)
    if u not in UNITS[q]:
        raise SloshshaperError(
            f"header, column {col} {raw!r}: unknown unit {unit!r} for {q}; accepted {accepted_units(q)}"
        )
    return u


def _unknown_column(raw: str, col: int) -> SloshshaperError:
    return SloshshaperError(
        f"header, column {col} {raw!r}: unknown column; accepted t/time, x/cart/position, "
        "level/water_level/wall_elevation, x_cmd/command, v/velocity, voltage "
        "(optionally with a unit suffix such as _s, _m, _cm, _counts)"
    )
