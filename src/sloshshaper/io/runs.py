"""Recorded runs: read what the encoders of a real rig recorded into a validated `Run`.

A *run* is one move of the cart: the time, the cart position (cart encoder), the water
level at the wall sensor (float + arm + encoder, thesis §3.1.1) and, when recorded, the
commanded position. The reader accepts what a lab PC typically writes:

* comma-, semicolon- or tab-separated columns (auto-detected from the header line; with
  semicolons a decimal comma ``0,5`` is accepted and said so in :attr:`Run.notes`);
* ``#`` comment lines before the header carrying metadata as ``# key: value``:
  ``units`` (``t=s, x=counts, level=counts``), ``distance_m``, ``fill_m``, ``shaper``
  (``0.4@0, 0.6@0.52`` or the JSON of ``sloshshaper shaper --json``),
  ``cart_cm_per_count``, ``level_cm_per_count``; other comment lines are kept verbatim
  (:attr:`Run.comments`), but a key that is a near-miss of a known one is an error;
* units either as column-name suffixes (``t_s``, ``x_m``, ``x_counts``, ``level_cm``,
  ``x [mm]``, ``t (ms)``), in the ``# units:`` line, or passed by the caller
  (``units={"x": "counts"}``, the command line ``--units x=counts``). Two sources that
  disagree are an error; a column with no unit is an error — nothing is guessed;
* raw encoder counts, converted with calibration constants (defaults thesis appendix A:
  cart 0.00454 cm/count, water level 0.0087 cm/count);
* trailing blank lines;
* the CSV that ``sloshshaper simulate --csv`` writes (``t_s, x_m, v_m_per_s, x_cmd_m,
  voltage_V, wall_elevation_m``), so a simulated run can be fed straight back in.

Validation raises :class:`~sloshshaper.SloshshaperError` naming the line and column:
unknown columns, unknown units, missing or non-numeric or non-finite samples, a wrong
field count, a blank line inside the data, time not strictly increasing. A time grid
whose steps vary by more than 0.1 % of the median step is resampled (linear
interpolation) onto a uniform grid with the median step, and :attr:`Run.notes` says so.

Sign conventions: the level is the free-surface elevation at the sensor wall, positive
up, zero at rest; it corresponds to the simulator's ``wall_elevation`` (the wall node at
x = 0, the rear wall when the cart moves towards +x, see :mod:`sloshshaper.liquid.modes`).
A sensor mounted the other way round is handled with a negative calibration constant.

References
----------
.. [1] Thesis, §3.1 (experimental set-up, float sensor) and appendix A, table A-1
   (encoder calibration constants), ``reference/thesis-input-shapers-liquid-slosh.txt``.
"""

from __future__ import annotations

import difflib
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_nonnegative, check_positive
from sloshshaper._repr import short_repr
from sloshshaper.shapers.shaper import Shaper

__all__ = [
    "CART_CM_PER_COUNT",
    "LEVEL_CM_PER_COUNT",
    "Calibration",
    "Run",
    "format_run",
    "parse_impulses",
    "parse_units",
    "read_run",
    "write_run",
]

#: Cart encoder calibration constant, cm/count (thesis appendix A, table A-1).
CART_CM_PER_COUNT = 0.00454
#: Water-level encoder calibration constant, cm/count (thesis appendix A, table A-1).
LEVEL_CM_PER_COUNT = 0.0087

#: Relative spread of the time steps (vs the median step) above which a run is resampled.
UNIFORM_RTOL = 1e-3


@dataclass(frozen=True)
class Calibration:
    """Encoder calibration constants, cm per count (the unit thesis appendix A uses).

    Parameters
    ----------
    cart_cm_per_count : float
        Cart position encoder, default 0.00454 cm/count (thesis table A-1).
    level_cm_per_count : float
        Water-level encoder, default 0.0087 cm/count (thesis table A-1). Negative
        flips the sign (a sensor arm mounted the other way round).

    Examples
    --------
    >>> Calibration().cart_m_per_count
    4.54e-05
    """

    cart_cm_per_count: float = CART_CM_PER_COUNT
    level_cm_per_count: float = LEVEL_CM_PER_COUNT

    def __post_init__(self) -> None:
        for name in ("cart_cm_per_count", "level_cm_per_count"):
            v = check_finite(name, getattr(self, name))
            if v == 0.0:
                raise SloshshaperError(f"{name} must be non-zero cm/count, got 0")
            object.__setattr__(self, name, v)

    @property
    def cart_m_per_count(self) -> float:
        """Cart encoder constant in m/count."""
        return self.cart_cm_per_count * 1e-2

    @property
    def level_m_per_count(self) -> float:
        """Water-level encoder constant in m/count."""
        return self.level_cm_per_count * 1e-2


def _frozen(name: str, values: object, n: int | None = None) -> np.ndarray:
    arr = np.array(values, dtype=np.float64)
    if arr.ndim != 1:
        raise SloshshaperError(f"{name} must be 1-dimensional, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise SloshshaperError(f"{name} has {arr.size} samples, t_s has {n}")
    bad = ~np.isfinite(arr)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise SloshshaperError(f"{name}[{i}] must be finite, got {arr[i]}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False, repr=False)
class Run:
    """One recorded (or simulated) move, in SI units on a uniform time grid.

    Parameters
    ----------
    t_s : (n,) array
        Sample times, s, strictly increasing and uniformly spaced (``read_run`` resamples
        otherwise). The move command starts at t = 0; earlier samples are pre-trigger.
    x_m : (n,) array
        Cart position, m (zero where the encoder was zeroed, the start of the move).
    level_m : (n,) array
        Free-surface elevation at the wall sensor, m, positive up, zero at rest.
    x_cmd_m : (n,) array or None
        Commanded (shaped) cart position, m, when it was recorded.
    v_m_per_s, voltage_v : (n,) array or None
        Cart velocity (m/s) and motor voltage (V), when present (simulator CSVs).
    shaper : Shaper or None
        The shaper the run used, when declared (``# shaper: ...``).
    distance_m, fill_m : float or None
        Move distance and fill height, m, when declared. ``fill_m == 0`` marks a run
        without liquid (a motor-only run, thesis §3.2.1).
    source : str
        File the run came from ("" when built in memory).
    notes : tuple of str
        What the reader did beyond parsing (unit conversions, resampling, decimal comma).
    comments : tuple of str
        Free-text comment lines of the file, verbatim.

    Examples
    --------
    >>> import numpy as np
    >>> r = Run(t_s=np.arange(3) * 0.01, x_m=[0, 0.001, 0.002], level_m=[0, 0, 0.0001])
    >>> r.dt_s, r.duration_s
    (0.01, 0.02)
    """

    t_s: np.ndarray
    x_m: np.ndarray
    level_m: np.ndarray
    x_cmd_m: np.ndarray | None = None
    v_m_per_s: np.ndarray | None = None
    voltage_v: np.ndarray | None = None
    shaper: Shaper | None = None
    distance_m: float | None = None
    fill_m: float | None = None
    source: str = ""
    notes: tuple[str, ...] = field(default=())
    comments: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        t = _frozen("t_s", self.t_s)
        if t.size < 2:
            raise SloshshaperError(f"a run needs at least 2 samples, got {t.size}")
        steps = np.diff(t)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0))
            raise SloshshaperError(
                f"t_s must be strictly increasing, got t[{i}] = {t[i]:.6g} s >= t[{i + 1}] = {t[i + 1]:.6g} s"
            )
        med = float(np.median(steps))
        if np.max(np.abs(steps - med)) > UNIFORM_RTOL * med:
            raise SloshshaperError(
                "t_s must be uniformly spaced (steps within 0.1 % of the median); "
                "read_run resamples, or use Run.resampled()"
            )
        set_ = object.__setattr__
        set_(self, "t_s", t)
        n = t.size
        set_(self, "x_m", _frozen("x_m", self.x_m, n))
        set_(self, "level_m", _frozen("level_m", self.level_m, n))
        for name in ("x_cmd_m", "v_m_per_s", "voltage_v"):
            val = getattr(self, name)
            if val is not None:
                set_(self, name, _frozen(name, val, n))
        if self.shaper is not None and not isinstance(self.shaper, Shaper):
            raise SloshshaperError(f"shaper must be a Shaper or None, got {type(self.shaper).__name__}")
        if self.distance_m is not None:
            d = check_finite("distance_m", self.distance_m)
            if d == 0.0:
                raise SloshshaperError("distance_m must be non-zero m, got 0")
            set_(self, "distance_m", d)
        if self.fill_m is not None:
            set_(self, "fill_m", check_nonnegative("fill_m", self.fill_m, "m"))
        set_(self, "notes", tuple(str(s) for s in self.notes))
        set_(self, "comments", tuple(str(s) for s in self.comments))
        set_(self, "source", str(self.source))

    def __repr__(self) -> str:
        return short_repr(
            self,
            label=self.label,
            samples=self.t_s.size,
            dt_s=self.dt_s,
            distance_m=self.distance_m,
            fill_m=self.fill_m,
            shaper=None if self.shaper is None else self.shaper.name,
        )

    # ------------------------------------------------------------------ views
    @property
    def dt_s(self) -> float:
        """Sample period, s."""
        return float(np.median(np.diff(self.t_s)))

    @property
    def duration_s(self) -> float:
        """Last sample time minus the first, s."""
        return float(self.t_s[-1] - self.t_s[0])

    @property
    def has_liquid(self) -> bool:
        """False only for runs declared without liquid (``fill_m == 0``)."""
        return self.fill_m is None or self.fill_m > 0.0

    @property
    def label(self) -> str:
        """Short name for plots and reports (file stem, or "run")."""
        return Path(self.source).stem if self.source else "run"

    def metadata(self) -> dict:
        """Plain-JSON description of everything but the samples."""
        return {
            "source": self.source,
            "samples": int(self.t_s.size),
            "dt_s": self.dt_s,
            "duration_s": self.duration_s,
            "distance_m": self.distance_m,
            "fill_m": self.fill_m,
            "shaper": None if self.shaper is None else self.shaper.to_dict(),
            "has_command": self.x_cmd_m is not None,
            "notes": list(self.notes),
        }

    # ------------------------------------------------------------------ copies
    def resampled(self, dt_s: float) -> Run:
        """Return a copy linearly interpolated onto a uniform grid of step ``dt_s``."""
        return _resample(self.t_s, self._channels(), check_positive("dt_s", dt_s, "s"), self)

    def shifted(self, move_start_s: float) -> Run:
        """Return a copy whose time axis starts the move at t = 0 (``t − move_start_s``).

        For loggers that stamp absolute or free-running times: the simulator starts the
        command at t = 0, so give the time of the command step in the file's time base.
        """
        t0 = check_finite("move_start_s", move_start_s)
        return _copy(self, t_s=self.t_s - t0,
                     notes=(*self.notes, f"time shifted by −{t0:.6g} s (move start at t = 0)"))

    def zeroed(self) -> Run:
        """Return a copy with the cart position and water level taken relative to t = 0.

        Encoders count from where they were reset; the model starts at x = 0 with a
        level surface. The values at t = 0 (interpolated) are subtracted from the cart
        position, the command and the level, and the note says by how much.
        """
        if not self.t_s[0] <= 0.0 <= self.t_s[-1]:
            raise SloshshaperError(
                f"cannot zero at t = 0: the run spans {self.t_s[0]:.6g}..{self.t_s[-1]:.6g} s"
            )
        x0 = float(np.interp(0.0, self.t_s, self.x_m))
        l0 = float(np.interp(0.0, self.t_s, self.level_m))
        kw: dict[str, object] = {"x_m": self.x_m - x0, "level_m": self.level_m - l0}
        if self.x_cmd_m is not None:
            kw["x_cmd_m"] = self.x_cmd_m - x0
        note = f"zeroed at t = 0: cart −{x0:.6g} m, level −{l0:.6g} m"
        return _copy(self, notes=(*self.notes, note), **kw)

    def _channels(self) -> dict[str, np.ndarray]:
        out = {"x_m": self.x_m, "level_m": self.level_m}
        for name in ("x_cmd_m", "v_m_per_s", "voltage_v"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        return out


def _copy(run: Run, **changes: object) -> Run:
    import dataclasses

    return dataclasses.replace(run, **changes)  # type: ignore[arg-type]


def _resample(t: np.ndarray, channels: dict[str, np.ndarray], dt: float, base: Run | None,
              **kw: object) -> Run:
    n = math.floor((t[-1] - t[0]) / dt * (1 + 1e-12)) + 1
    grid = t[0] + dt * np.arange(n)
    data = {k: np.interp(grid, t, v) for k, v in channels.items()}
    note = (
        f"resampled from {t.size} non-uniform samples (steps {np.min(np.diff(t)):.6g} to "
        f"{np.max(np.diff(t)):.6g} s) onto a uniform {dt:.6g} s grid by linear interpolation"
    )
    if base is not None:
        kw = {
            "shaper": base.shaper, "distance_m": base.distance_m, "fill_m": base.fill_m,
            "source": base.source, "notes": base.notes, "comments": base.comments, **kw,
        }
    notes = (*tuple(kw.pop("notes", ())), note)  # type: ignore[arg-type]
    return Run(t_s=grid, notes=notes, **data, **kw)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------- columns and units

#: quantity -> accepted unit -> factor to SI (None: needs a calibration constant).
_UNITS: dict[str, dict[str, float | None]] = {
    "t": {"s": 1.0, "ms": 1e-3},
    "x": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "level": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "x_cmd": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "counts": None},
    "v": {"m_per_s": 1.0, "m/s": 1.0, "cm_per_s": 1e-2, "cm/s": 1e-2, "mm_per_s": 1e-3, "mm/s": 1e-3},
    "voltage": {"v": 1.0},
}
_UNIT_ALIASES = {"count": "counts", "cnt": "counts", "cts": "counts", "sec": "s", "mps": "m/s"}

#: column base name (lower case) -> quantity.
_ALIASES: dict[str, str] = {
    "t": "t", "time": "t",
    "x": "x", "cart": "x", "position": "x", "cart_position": "x", "x_cart": "x", "pos": "x",
    "level": "level", "water_level": "level", "wall_elevation": "level", "eta": "level",
    "elevation": "level", "slosh": "level",
    "x_cmd": "x_cmd", "cmd": "x_cmd", "command": "x_cmd", "x_d": "x_cmd", "x_ref": "x_cmd",
    "v": "v", "velocity": "v", "cart_velocity": "v",
    "voltage": "voltage", "u": "voltage",
}
_REQUIRED = ("t", "x", "level")
_FIELD_OF = {"x": "x_m", "level": "level_m", "x_cmd": "x_cmd_m", "v": "v_m_per_s", "voltage": "voltage_v"}
_META_KEYS = ("units", "distance_m", "fill_m", "shaper", "cart_cm_per_count", "level_cm_per_count")


def _norm_unit(u: str) -> str:
    u = u.strip().lower()
    return _UNIT_ALIASES.get(u, u)


def _accepted(quantity: str) -> str:
    return ", ".join(_UNITS[quantity])


def parse_units(text: str, *, where: str = "units") -> dict[str, str]:
    """Parse ``"t=s, x=counts, level=cm"`` into ``{"t": "s", "x": "counts", "level": "cm"}``.

    Quantity names may be any column alias (``time``, ``water_level``...); units are checked.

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
        q = _ALIASES.get(name.lower())
        if q is None:
            raise SloshshaperError(
                f"{where}: unknown quantity {name!r}; accepted t, x, level, x_cmd, v, voltage"
            )
        u = _norm_unit(unit)
        if u not in _UNITS[q]:
            raise SloshshaperError(f"{where}: unknown unit {unit!r} for {q}; accepted {_accepted(q)}")
        out[q] = u
    return out


def parse_impulses(text: str) -> Shaper:
    """Parse ``"0.4@0, 0.6@0.52"`` (amplitude@time_s pairs) into a :class:`Shaper`.

    Examples
    --------
    >>> parse_impulses("0.4@0, 0.6@0.52").times.tolist()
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


def _parse_column(name: str, col: int) -> tuple[str, str | None]:
    """Column header -> (quantity, unit or None)."""
    raw = name.strip().strip('"').strip("'")
    low = raw.lower()
    m = re.fullmatch(r"(.+?)\s*[\[(]\s*([^\])]+?)\s*[\])]", low)
    if m:
        base, unit = m.group(1).strip().replace(" ", "_"), m.group(2)
        q = _ALIASES.get(base)
        if q is None:
            raise _unknown_column(raw, col)
        return q, _check_unit(q, unit, raw, col)
    low = low.replace(" ", "_")
    if low in _ALIASES:
        return _ALIASES[low], None
    # longest alias that is a prefix followed by "_unit"
    for base in sorted(_ALIASES, key=len, reverse=True):
        if low.startswith(base + "_"):
            q = _ALIASES[base]
            return q, _check_unit(q, low[len(base) + 1:], raw, col)
    raise _unknown_column(raw, col)


def _check_unit(q: str, unit: str, raw: str, col: int) -> str:
    u = _norm_unit(unit)
    if u not in _UNITS[q]:
        raise SloshshaperError(
            f"header, column {col} {raw!r}: unknown unit {unit!r} for {q}; accepted {_accepted(q)}"
        )
    return u


def _unknown_column(raw: str, col: int) -> SloshshaperError:
    return SloshshaperError(
        f"header, column {col} {raw!r}: unknown column; accepted t/time, x/cart/position, "
        "level/water_level/wall_elevation, x_cmd/command, v/velocity, voltage "
        "(optionally with a unit suffix such as _s, _m, _cm, _counts)"
    )


# ---------------------------------------------------------------------------- reader

def _detect_separator(header: str, lineno: int) -> str:
    counts = {sep: header.count(sep) for sep in (",", ";", "\t")}
    best = max(counts, key=lambda s: counts[s])
    if counts[best] == 0:
        raise SloshshaperError(
            f"line {lineno}: cannot find a separator in the header {header.strip()!r}; "
            "columns must be separated by ',', ';' or tab"
        )
    others = [s for s in counts if s != best and counts[s]]
    if others and counts[best] == max(counts[s] for s in others):
        raise SloshshaperError(f"line {lineno}: ambiguous separator in the header {header.strip()!r}")
    return best


def _parse_float(text: str, decimal_comma: bool) -> float:
    s = text.strip().strip('"').strip()
    if decimal_comma:
        s = s.replace(",", ".")
    return float(s)


def read_run(
    path: str | os.PathLike[str],
    *,
    units: Mapping[str, str] | str | None = None,
    calibration: Calibration | None = None,
    distance_m: float | None = None,
    fill_m: float | None = None,
    shaper: Shaper | None = None,
) -> Run:
    """Read one recorded run from a CSV file (see the module docstring for the format).

    Parameters
    ----------
    path : path-like
        The CSV file.
    units : mapping or str, optional
        Units declared by the caller (``{"x": "counts"}`` or ``"x=counts, level=cm"``),
        for columns whose names carry none. Disagreeing with the file is an error.
    calibration : Calibration, optional
        Encoder constants for ``counts`` columns. Default: the file's
        ``# cart_cm_per_count`` / ``# level_cm_per_count`` lines, else thesis appendix A
        (0.00454 and 0.0087 cm/count). Passing one that disagrees with the file is an error.
    distance_m, fill_m, shaper : optional
        Run metadata overriding nothing: given here *and* in the file with different
        values is an error; given in either place it is stored in the :class:`Run`.

    Returns
    -------
    Run
        SI values on a uniform grid; :attr:`Run.notes` lists conversions and resampling.

    Raises
    ------
    SloshshaperError
        Naming the line and column of the first problem found.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "run.csv"
    >>> _ = p.write_text("# units: x=counts, level=counts\\nt_s;x;level\\n0;0;0\\n0.01;100;-3\\n\\n")
    >>> r = read_run(p)
    >>> round(float(r.x_m[1]), 6), round(float(r.level_m[1]), 7)
    (0.00454, -0.000261)
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise SloshshaperError(f"{p}: not a UTF-8 text file") from None
    try:
        return _parse(text, str(p), units, calibration, distance_m, fill_m, shaper)
    except SloshshaperError as exc:
        raise SloshshaperError(f"{p}: {exc}") from None


def _parse(
    text: str,
    source: str,
    units_arg: Mapping[str, str] | str | None,
    calibration: Calibration | None,
    distance_m: float | None,
    fill_m: float | None,
    shaper: Shaper | None,
) -> Run:
    lines = text.splitlines()
    meta: dict[str, str] = {}
    comments: list[str] = []
    i = 0
    while i < len(lines) and (not lines[i].strip() or lines[i].lstrip().startswith("#")):
        line = lines[i].strip()
        if line:
            body = line.lstrip("#").strip()
            m = re.fullmatch(r"([A-Za-z][A-Za-z0-9_ ]*?)\s*[:=]\s*(.*)", body)
            key = m.group(1).strip().lower().replace(" ", "_") if m else ""
            if m and key in _META_KEYS:
                if key in meta:
                    raise SloshshaperError(f"line {i + 1}: '{key}' declared twice")
                meta[key] = m.group(2).strip()
            else:
                close = difflib.get_close_matches(key, _META_KEYS, n=1, cutoff=0.8) if key else []
                if close:
                    raise SloshshaperError(
                        f"line {i + 1}: unknown metadata key {m.group(1)!r}; did you mean '{close[0]}'?"  # type: ignore[union-attr]
                    )
                comments.append(line)
        i += 1
    if i >= len(lines):
        raise SloshshaperError("no header line (expected e.g. 't_s,x_m,level_m')")
    header_no = i + 1
    header = lines[i]
    sep = _detect_separator(header, header_no)
    names = [s.strip() for s in header.split(sep)]
    cols: list[tuple[str, str | None]] = []
    seen: dict[str, int] = {}
    for c, name in enumerate(names, start=1):
        if not name:
            raise SloshshaperError(f"line {header_no}, column {c}: empty column name")
        q, u = _parse_column(name, c)
        if q in seen:
            raise SloshshaperError(
                f"line {header_no}: columns {seen[q]} and {c} both hold {q} "
                f"({names[seen[q] - 1]!r}, {name!r})"
            )
        seen[q] = c
        cols.append((q, u))
    missing = [q for q in _REQUIRED if q not in seen]
    if missing:
        raise SloshshaperError(
            f"line {header_no}: missing column(s) {', '.join(missing)} in header {header.strip()!r}; "
            "a run needs time, cart position and water level"
        )

    # ------------------------------------------------------------ units from all sources
    declared: dict[str, tuple[str, str]] = {}
    for q, u in cols:
        if u is not None:
            declared[q] = (u, f"column {names[seen[q] - 1]!r}")
    for src_name, src in (("'# units:' line", meta.get("units")), ("units argument", units_arg)):
        if src is None:
            continue
        parsed = parse_units(src, where=src_name) if isinstance(src, str) else {
            k: v for k, v in parse_units(",".join(f"{a}={b}" for a, b in src.items()), where=src_name).items()
        }
        for q, u in parsed.items():
            if q not in seen:
                raise SloshshaperError(f"{src_name} gives a unit for {q}, but the file has no {q} column")
            if q in declared and declared[q][0] != u:
                raise SloshshaperError(
                    f"units disagree for {q}: {declared[q][1]} says {declared[q][0]}, {src_name} says {u}"
                )
            declared.setdefault(q, (u, src_name))
    for q, _ in cols:
        if q not in declared:
            name = names[seen[q] - 1]
            raise SloshshaperError(
                f"line {header_no}, column {seen[q]} {name!r}: no unit given; name it e.g. "
                f"'{name}_{next(iter(_UNITS[q]))}', add '# units: {q}=...' or pass units "
                f"(accepted {_accepted(q)})"
            )

    # ------------------------------------------------------------ calibration
    cal_file: dict[str, float] = {}
    for key in ("cart_cm_per_count", "level_cm_per_count"):
        if key in meta:
            try:
                cal_file[key] = float(meta[key].split()[0])
            except (ValueError, IndexError):
                raise SloshshaperError(f"'# {key}:' must be a number (cm/count), got {meta[key]!r}") from None
    if calibration is None:
        calibration = Calibration(**cal_file)
    else:
        for key, v in cal_file.items():
            if not math.isclose(v, getattr(calibration, key), rel_tol=1e-12):
                raise SloshshaperError(
                    f"calibration disagrees with the file: '# {key}: {v:g}' vs {getattr(calibration, key):g}"
                )

    # ------------------------------------------------------------ data rows
    ncol = len(cols)
    decimal_comma = False
    rows: list[list[float]] = []
    blank_at: int | None = None
    for j in range(i + 1, len(lines)):
        line = lines[j]
        if not line.strip():
            blank_at = blank_at or j + 1
            continue
        if line.lstrip().startswith("#"):
            raise SloshshaperError(
                f"line {j + 1}: comment line inside the data; comments go above the header"
            )
        if blank_at is not None:
            raise SloshshaperError(
                f"line {blank_at}: blank line inside the data (more rows follow on line {j + 1})"
            )
        fields = line.split(sep)
        if len(fields) != ncol:
            raise SloshshaperError(f"line {j + 1}: {len(fields)} fields, the header has {ncol}")
        row = []
        for c, f in enumerate(fields):
            cname = names[c]
            if not f.strip():
                raise SloshshaperError(f"line {j + 1}, column {c + 1} {cname!r}: missing sample")
            if sep == ";" and "," in f and not decimal_comma:
                decimal_comma = True
            try:
                v = _parse_float(f, decimal_comma)
            except ValueError:
                raise SloshshaperError(
                    f"line {j + 1}, column {c + 1} {cname!r}: not a number: {f.strip()!r}"
                ) from None
            if not math.isfinite(v):
                raise SloshshaperError(
                    f"line {j + 1}, column {c + 1} {cname!r}: non-finite sample {f.strip()!r}"
                )
            row.append(v)
        rows.append(row)
    if len(rows) < 2:
        raise SloshshaperError(
            f"need at least 2 data rows below the header (line {header_no}), got {len(rows)}"
        )
    data = np.array(rows)
    lineno = np.arange(len(rows)) + header_no + 1  # blank lines only trail (checked above)

    notes: list[str] = []
    if decimal_comma:
        notes.append("semicolon-separated with decimal comma")
    chans: dict[str, np.ndarray] = {}
    t = None
    for c, (q, _) in enumerate(cols):
        u = declared[q][0]
        factor = _UNITS[q][u]
        col = data[:, c]
        if factor is None:  # counts
            k = calibration.cart_m_per_count if q in ("x", "x_cmd") else calibration.level_m_per_count
            cm = calibration.cart_cm_per_count if q in ("x", "x_cmd") else calibration.level_cm_per_count
            notes.append(f"{q}: encoder counts × {cm:g} cm/count")
            col = col * k
        elif factor != 1.0:
            notes.append(f"{q}: {u} → SI ×{factor:g}")
            col = col * factor
        if q == "t":
            t = col
        else:
            chans[_FIELD_OF[q]] = col
    assert t is not None
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise SloshshaperError(
            f"line {lineno[k + 1]}, column {seen['t']} {names[seen['t'] - 1]!r}: time must increase, "
            f"got {t[k + 1]:.9g} s after {t[k]:.9g} s"
        )

    # ------------------------------------------------------------ metadata
    def _meta_float(key: str, arg: float | None) -> float | None:
        v = None
        if key in meta:
            try:
                v = float(meta[key].split()[0])
            except (ValueError, IndexError):
                raise SloshshaperError(f"'# {key}:' must be a number, got {meta[key]!r}") from None
        if arg is not None:
            a = float(arg)
            if v is not None and not math.isclose(a, v, rel_tol=1e-9):
                raise SloshshaperError(f"{key} = {a:g} disagrees with the file's '# {key}: {v:g}'")
            v = a
        return v

    dist = _meta_float("distance_m", distance_m)
    fill = _meta_float("fill_m", fill_m)
    sh = None
    if "shaper" in meta:
        s = meta["shaper"]
        if s.startswith("{"):
            try:
                sh = Shaper.from_dict(json.loads(s))
            except json.JSONDecodeError as exc:
                raise SloshshaperError(f"'# shaper:' is not valid JSON: {exc.msg}") from None
        elif s.lower() in ("none", "unshaped", ""):
            sh = Shaper([1.0], [0.0], name="unshaped")
        else:
            sh = parse_impulses(s)
    if shaper is not None:
        if sh is not None and sh != shaper:
            raise SloshshaperError(f"shaper argument {shaper!r} disagrees with the file's '# shaper:'")
        sh = shaper
    kw = {"shaper": sh, "distance_m": dist, "fill_m": fill, "source": source, "comments": tuple(comments)}
    med = float(np.median(steps))
    if np.max(np.abs(steps - med)) > UNIFORM_RTOL * med:
        return _resample(t, chans, med, None, notes=tuple(notes), **kw)
    # jitter below 0.1 %: put the samples on the exact grid (float noise of printed times
    # needs no interpolation; real jitter is interpolated and said so)
    grid = t[0] + med * np.arange(t.size)
    err = float(np.max(np.abs(grid - t)))
    if err > 1e-9 * med:
        chans = {k: np.interp(grid, t, v) for k, v in chans.items()}
        notes.append(f"time jitter up to {err:.3g} s interpolated onto the uniform {med:.6g} s grid")
    t = grid
    return Run(t_s=t, notes=tuple(notes), **chans, **kw)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------- writer

def format_run(run: Run, *, counts: bool = False, separator: str = ",",
               calibration: Calibration | None = None) -> str:
    """The CSV text :func:`read_run` reads back into ``run``: metadata lines, header, rows.

    ``counts=True`` writes the cart, command and level channels as whole encoder counts
    (rounded) with the calibration lines, as a lab PC records them; otherwise SI values
    with unit suffixes (``t_s, x_m, level_m, x_cmd_m``).

    Examples
    --------
    >>> r = Run(t_s=[0.0, 0.01], x_m=[0.0, 4.54e-4], level_m=[0.0, 8.7e-5], distance_m=0.6)
    >>> print(format_run(r, counts=True, separator=";"))
    # distance_m: 0.6
    # cart_cm_per_count: 0.00454
    # level_cm_per_count: 0.0087
    t_s;x_counts;level_counts
    0;0;0
    0.01;10;1
    <BLANKLINE>
    """
    if separator not in (",", ";", "\t"):
        raise SloshshaperError(f"separator must be ',', ';' or a tab, got {separator!r}")
    cal = Calibration() if calibration is None else calibration
    lines = [f"# {c.lstrip('#').strip()}" for c in run.comments]
    if run.distance_m is not None:
        lines.append(f"# distance_m: {run.distance_m:.12g}")
    if run.fill_m is not None:
        lines.append(f"# fill_m: {run.fill_m:.12g}")
    if run.shaper is not None:
        lines.append("# shaper: " + ", ".join(
            f"{a:.12g}@{t:.12g}" for a, t in zip(run.shaper.amplitudes, run.shaper.times, strict=True)))
    cols: list[tuple[str, np.ndarray, str]] = [("t_s", run.t_s, "%.9g")]
    if counts:
        lines.append(f"# cart_cm_per_count: {cal.cart_cm_per_count:.12g}")
        lines.append(f"# level_cm_per_count: {cal.level_cm_per_count:.12g}")
        cols.append(("x_counts", np.rint(run.x_m / cal.cart_m_per_count), "%d"))
        cols.append(("level_counts", np.rint(run.level_m / cal.level_m_per_count), "%d"))
        if run.x_cmd_m is not None:
            cols.append(("x_cmd_counts", np.rint(run.x_cmd_m / cal.cart_m_per_count), "%d"))
    else:
        cols.append(("x_m", run.x_m, "%.12g"))
        cols.append(("level_m", run.level_m, "%.12g"))
        if run.x_cmd_m is not None:
            cols.append(("x_cmd_m", run.x_cmd_m, "%.12g"))
    if run.v_m_per_s is not None:
        cols.append(("v_m_per_s", run.v_m_per_s, "%.12g"))
    if run.voltage_v is not None:
        cols.append(("voltage_V", run.voltage_v, "%.12g"))
    lines.append(separator.join(c[0] for c in cols))
    for k in range(run.t_s.size):
        lines.append(separator.join(fmt % (int(v[k]) if fmt == "%d" else v[k]) for _, v, fmt in cols))
    return "\n".join(lines) + "\n"


def write_run(path: str | os.PathLike[str], run: Run, **kwargs: object) -> Path:
    """Write :func:`format_run` of ``run`` to ``path`` atomically."""
    from sloshshaper._files import write_text

    return write_text(path, format_run(run, **kwargs))  # type: ignore[arg-type]
