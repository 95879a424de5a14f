"""Point-to-point motion profiles, setpoint files, and what a shaper does to them.

A real move is rarely a step: a motion controller plans a trapezoidal (acceleration-
limited) or S-curve (jerk-limited) profile, and the shaper filters that profile, not
a step. This module builds those profiles, reads arbitrary setpoint tables, shapes
them at a controller's sample rate and reports the shaped move's peaks and its
added duration.

Profiles
--------
All profiles start at rest at ``start_m`` and end at rest at ``start_m + distance_m``
(a negative distance moves backwards); time starts at 0 s.

- :class:`TrapezoidProfile` — limits v_max (m/s), a_max (m/s²). Accelerate at a_max
  for ``T_a = v_p / a_max``, cruise at ``v_p = min(v_max, √(|D| a_max))`` (triangular
  when the distance is too short to reach v_max), decelerate.
- :class:`SCurveProfile` — additionally j_max (m/s³): the seven-segment jerk-limited
  profile (jerk +j, 0, −j, cruise, −j, 0, +j). With ``T_j = a_p/j_max`` the
  acceleration phase lasts ``T = 2T_j + T_a`` and covers ``v_p T / 2``; a_max is not
  reached when ``v_p < a_max²/j_max`` (then ``a_p = √(v_p j_max)``, ``T_a = 0``), and
  v_p is lowered in closed form until both phases fit in |D| (Biagiotti & Melchiorri
  2008, §3.4).
- :class:`SampledProfile` — any setpoint table, e.g. read by :func:`read_profile_csv`
  from a CSV with a header containing ``time_s`` and ``setpoint_m`` (other columns
  ignored, ``#`` comment lines skipped, comma or semicolon separated, time strictly
  increasing; it is linearly interpolated onto the sample grid and held after its last
  row). Its time axis is shifted so that the first row is t = 0.

Every profile has ``sample(sample_rate_hz) -> (t_s, x_m)``: samples ``t_k = k/fs``
from 0 to the first sample at or after the end of the move, inclusive.

Compact form for the command line
---------------------------------
:func:`parse_profile_spec` reads ``KIND:key=value,...``::

    trapezoid:distance=0.6,v=0.5,a=2
    scurve:distance=0.6,v=0.5,a=2,j=20
    csv:path/to/file.csv

Keys: ``distance`` (m), ``v`` (m/s), ``a`` (m/s²), ``j`` (m/s³, scurve only) and
optional ``start`` (m); the long names ``distance_m``, ``v_max``, ``a_max``, ``j_max``,
``start_m`` are accepted too.

Shaping
-------
:func:`shape_profile` shapes the sampled profile exactly as the controller will
(:class:`~sloshshaper.shapers.streaming.StreamingShaper`, impulse times on the grid)
and returns a :class:`ShapedProfile` with peak |velocity| and |acceleration| of both
moves from finite differences on the grid (``v[k] = (x[k]−x[k−1]) fs``,
``a[k] = (x[k+1]−2x[k]+x[k−1]) fs²``) and the added move time. For non-negative
amplitudes those differences of the shaped move are convex combinations of the
unshaped ones, ``Δy[k] = Σ A_i Δx[k−d_i]``, so the shaped peaks never exceed the
unshaped ones (times Σ A_i = 1) — the property test in ``tests/test_profiles.py``.
A negative-amplitude shaper (UM-ZV) can raise them.

References
----------
.. [1] L. Biagiotti and C. Melchiorri, *Trajectory Planning for Automatic Machines and
   Robots*, Springer 2008, §3.2 (trapezoidal) and §3.4 (double-S / seven-segment).
.. [2] W. Singhose, "Command shaping for flexible systems: a review of the first 50
   years", Int. J. Precision Eng. Manuf. 10(4), 153-168, 2009 (shaping of
   acceleration-limited moves).

Examples
--------
>>> p = parse_profile_spec("trapezoid:distance=0.6,v=0.5,a=2")
>>> round(p.duration_s, 6)
1.45
>>> t, x = p.sample(100.0)
>>> round(float(x[-1]), 12)
0.6
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite, check_positive
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import GridRounding, StreamingShaper

__all__ = [
    "MAX_PROFILE_SAMPLES",
    "Profile",
    "SCurveProfile",
    "SampledProfile",
    "ShapedProfile",
    "TrapezoidProfile",
    "parse_profile_spec",
    "peak_acceleration",
    "peak_velocity",
    "read_profile_csv",
    "shape_profile",
]


#: Most samples of a sampled (and shaped) profile: a resource limit, checked before any
#: allocation (10 million samples: ~0.5 GB of float64 series in a ShapedProfile, a ~0.5 GB
#: CSV table); a 1.5 s move at --sample-rate 1e9 asked for 1.5e9 and hung.
MAX_PROFILE_SAMPLES = 10_000_000


def _check_samples(duration_s: float, fs: float, what: str = "profile") -> None:
    n = duration_s * fs
    if not math.isfinite(n) or n + 1 > MAX_PROFILE_SAMPLES:
        raise SloshshaperError(
            f"{what} of {duration_s:.6g} s at {fs:.6g} Hz is {n:.4g} samples; at most {MAX_PROFILE_SAMPLES} "
            f"(use a sample rate <= {(MAX_PROFILE_SAMPLES - 1) / duration_s:.6g} Hz)"
        )


def _n_samples(duration_s: float, fs: float) -> int:
    """Samples k = 0..N−1 with (N−1)/fs the first grid time at or after ``duration_s``.

    At most :data:`MAX_PROFILE_SAMPLES`.
    """
    _check_samples(duration_s, fs)
    return max(0, math.ceil(duration_s * fs - 1e-9)) + 1


class Profile:
    """A setpoint x(t) (m) over 0 ≤ t ≤ :attr:`duration_s`, held at its end value afterwards.

    Subclasses provide :meth:`position`; :meth:`sample` is common to all.
    """

    #: Move duration, s.
    duration_s: float

    def position(self, t_s: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def sample(self, sample_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
        """The profile on a controller's grid: ``(t_s, x_m)`` with ``t_k = k / fs``.

        From t = 0 to the first sample at or after the end of the move, inclusive, so
        the last sample is the final position.
        """
        fs = check_positive("sample_rate_hz", sample_rate_hz, "Hz")
        t = np.arange(_n_samples(self.duration_s, fs), dtype=np.float64) / fs
        return t, self.position(t)


@dataclass(frozen=True, eq=False)
class _Piecewise(Profile):
    """Piecewise-cubic motion: on segment k (starting at ``t0_s[k]``), jerk ``jerk_m_per_s3[k]`` from
    the state ``x0_m[k]``, ``v0_m_per_s[k]``, ``a0_m_per_s2[k]``; held at ``end_x_m`` from ``end_t_s``."""

    t0_s: np.ndarray
    x0_m: np.ndarray
    v0_m_per_s: np.ndarray
    a0_m_per_s2: np.ndarray
    jerk_m_per_s3: np.ndarray
    end_t_s: float
    end_x_m: float

    def _eval(self, t_s: np.ndarray, order: int) -> np.ndarray:
        t = np.asarray(t_s, dtype=np.float64)
        k = np.clip(np.searchsorted(self.t0_s, t, side="right") - 1, 0, self.t0_s.size - 1)
        tau = np.clip(t, 0.0, self.end_t_s) - self.t0_s[k]
        x0, v0, a0, j = self.x0_m[k], self.v0_m_per_s[k], self.a0_m_per_s2[k], self.jerk_m_per_s3[k]
        if order == 0:
            out = x0 + tau * (v0 + tau * (a0 / 2.0 + tau * j / 6.0))
            return np.where(t >= self.end_t_s, self.end_x_m, out)
        if order == 1:
            out = v0 + tau * (a0 + tau * j / 2.0)
        else:
            out = a0 + tau * j
        return np.where((t >= self.end_t_s) | (t < 0.0), 0.0, out)

    def position(self, t_s: np.ndarray) -> np.ndarray:
        """Setpoint x(t), m."""
        return self._eval(t_s, 0)

    def velocity(self, t_s: np.ndarray) -> np.ndarray:
        """dx/dt, m/s."""
        return self._eval(t_s, 1)

    def acceleration(self, t_s: np.ndarray) -> np.ndarray:
        """d²x/dt², m/s²."""
        return self._eval(t_s, 2)


def _build(durations: list[float], jerks: list[float], accels: list[float | None], start: float):
    """Integrate constant-jerk segments exactly; ``accels[k]`` overrides a at segment start."""
    t0, x0, v0, a0 = [], [], [], []
    t = x = v = a = 0.0
    x = start
    for dur, j, a_set in zip(durations, jerks, accels, strict=True):
        if a_set is not None:
            a = a_set
        t0.append(t)
        x0.append(x)
        v0.append(v)
        a0.append(a)
        x = x + dur * (v + dur * (a / 2.0 + dur * j / 6.0))
        v = v + dur * (a + dur * j / 2.0)
        a = a + dur * j
        t += dur
    return (np.array(t0), np.array(x0), np.array(v0), np.array(a0), np.array(jerks, dtype=float), t)


def _check_distance(distance_m: float) -> float:
    d = check_finite("distance_m", distance_m)
    if d == 0.0:
        raise SloshshaperError("distance_m must be non-zero (a move of 0 m has no profile), got 0")
    return d


@dataclass(frozen=True, eq=False, init=False)
class TrapezoidProfile(_Piecewise):
    """Acceleration-limited point-to-point move (trapezoidal velocity).

    Parameters
    ----------
    distance_m : float
        Signed move distance D, m (≠ 0).
    v_max_m_s : float
        Velocity limit, m/s (> 0).
    a_max_m_s2 : float
        Acceleration limit, m/s² (> 0).
    start_m : float, default 0
        Start position, m.

    Notes
    -----
    ``v_p = min(v_max, √(|D| a_max))``, ``T_a = v_p/a_max``,
    ``T_c = |D|/v_p − T_a``, duration ``2T_a + T_c`` (Biagiotti & Melchiorri 2008, §3.2).

    Examples
    --------
    >>> p = TrapezoidProfile(0.6, 0.5, 2.0)
    >>> round(p.duration_s, 6), p.peak_velocity_m_s
    (1.45, 0.5)
    """

    distance_m: float = field(default=0.0)
    v_max_m_s: float = field(default=0.0)
    a_max_m_s2: float = field(default=0.0)
    start_m: float = field(default=0.0)
    peak_velocity_m_s: float = field(default=0.0)
    duration_s: float = field(default=0.0)

    def __init__(self, distance_m: float, v_max_m_s: float, a_max_m_s2: float, start_m: float = 0.0):
        d = _check_distance(distance_m)
        v = check_positive("v_max_m_s", v_max_m_s, "m/s")
        a = check_positive("a_max_m_s2", a_max_m_s2, "m/s²")
        s0 = check_finite("start_m", start_m)
        dist, sgn = abs(d), math.copysign(1.0, d)
        vp = min(v, math.sqrt(dist * a))
        ta = vp / a
        tc = max(0.0, dist / vp - ta)
        t0, x0, v0, a0, j, end = _build([ta, tc, ta], [0.0] * 3, [sgn * a, 0.0, -sgn * a], s0)
        for name, value in (
            ("distance_m", d), ("v_max_m_s", v), ("a_max_m_s2", a), ("start_m", s0),
            ("peak_velocity_m_s", vp), ("duration_s", end),
            ("t0_s", t0), ("x0_m", x0), ("v0_m_per_s", v0), ("a0_m_per_s2", a0), ("jerk_m_per_s3", j),
            ("end_t_s", end), ("end_x_m", s0 + d),
        ):
            object.__setattr__(self, name, value)

    @property
    def peak_acceleration_m_s2(self) -> float:
        """|a| during the ramps, m/s² (= a_max)."""
        return self.a_max_m_s2

    def __repr__(self) -> str:
        return (
            f"TrapezoidProfile(distance_m={self.distance_m:g}, v_max_m_s={self.v_max_m_s:g}, "
            f"a_max_m_s2={self.a_max_m_s2:g}, duration_s={self.duration_s:.6g})"
        )


@dataclass(frozen=True, eq=False, init=False)
class SCurveProfile(_Piecewise):
    """Jerk-limited (seven-segment, "double S") point-to-point move.

    Parameters
    ----------
    distance_m : float
        Signed move distance D, m (≠ 0).
    v_max_m_s, a_max_m_s2, j_max_m_s3 : float
        Velocity (m/s), acceleration (m/s²) and jerk (m/s³) limits, all > 0.
    start_m : float, default 0
        Start position, m.

    Notes
    -----
    With peak velocity v_p the acceleration phase covers ``v_p·T(v_p)/2``, where
    ``T = v_p/a_max + a_max/j_max`` if ``v_p ≥ a_max²/j_max`` and ``T = 2√(v_p/j_max)``
    otherwise. If both phases at v_p = v_max exceed |D|, v_p solves ``v_p T(v_p) = |D|``:
    ``v_p = (|D|√j_max / 2)^{2/3}`` without a constant-acceleration phase, else
    ``v_p = (a_max/2)(−a_max/j_max + √((a_max/j_max)² + 4|D|/a_max))``
    (Biagiotti & Melchiorri 2008, §3.4).

    Examples
    --------
    >>> p = SCurveProfile(0.6, 0.5, 2.0, 20.0)
    >>> round(p.duration_s, 6), p.peak_acceleration_m_s2
    (1.55, 2.0)
    """

    distance_m: float = field(default=0.0)
    v_max_m_s: float = field(default=0.0)
    a_max_m_s2: float = field(default=0.0)
    j_max_m_s3: float = field(default=0.0)
    start_m: float = field(default=0.0)
    peak_velocity_m_s: float = field(default=0.0)
    peak_acceleration_m_s2: float = field(default=0.0)
    duration_s: float = field(default=0.0)

    def __init__(
        self,
        distance_m: float,
        v_max_m_s: float,
        a_max_m_s2: float,
        j_max_m_s3: float,
        start_m: float = 0.0,
    ):
        d = _check_distance(distance_m)
        v = check_positive("v_max_m_s", v_max_m_s, "m/s")
        a = check_positive("a_max_m_s2", a_max_m_s2, "m/s²")
        j = check_positive("j_max_m_s3", j_max_m_s3, "m/s³")
        s0 = check_finite("start_m", start_m)
        dist, sgn = abs(d), math.copysign(1.0, d)

        def phase(vp: float) -> tuple[float, float, float]:
            """(a_peak, T_j, T_a) of the phase 0 → vp."""
            if vp * j >= a * a:
                return a, a / j, vp / a - a / j
            ap = math.sqrt(vp * j)
            return ap, ap / j, 0.0

        ap, tj, ta = phase(v)
        vp = v
        if v * (2.0 * tj + ta) > dist:  # no cruise at v_max: lower the peak velocity
            vp = (dist * math.sqrt(j) / 2.0) ** (2.0 / 3.0)
            if vp * j > a * a:
                r = a / j
                vp = 0.5 * a * (-r + math.sqrt(r * r + 4.0 * dist / a))
            ap, tj, ta = phase(vp)
        t_acc = 2.0 * tj + ta
        tc = max(0.0, dist / vp - t_acc)
        sj, sa = sgn * j, sgn * ap
        durs = [tj, ta, tj, tc, tj, ta, tj]
        jerks = [sj, 0.0, -sj, 0.0, -sj, 0.0, sj]
        accels: list[float | None] = [0.0, sa, None, 0.0, None, -sa, None]
        t0, x0, v0, a0, jk, end = _build(durs, jerks, accels, s0)
        for name, value in (
            ("distance_m", d), ("v_max_m_s", v), ("a_max_m_s2", a), ("j_max_m_s3", j),
            ("start_m", s0), ("peak_velocity_m_s", vp), ("peak_acceleration_m_s2", ap),
            ("duration_s", end), ("t0_s", t0), ("x0_m", x0), ("v0_m_per_s", v0), ("a0_m_per_s2", a0),
            ("jerk_m_per_s3", jk), ("end_t_s", end), ("end_x_m", s0 + d),
        ):
            object.__setattr__(self, name, value)

    def __repr__(self) -> str:
        return (
            f"SCurveProfile(distance_m={self.distance_m:g}, v_max_m_s={self.v_max_m_s:g}, "
            f"a_max_m_s2={self.a_max_m_s2:g}, j_max_m_s3={self.j_max_m_s3:g}, "
            f"duration_s={self.duration_s:.6g})"
        )


@dataclass(frozen=True, eq=False)
class SampledProfile(Profile):
    """A setpoint table ``(t_s, x_m)``, linearly interpolated, held after its last row.

    Parameters
    ----------
    t_s : (n,) array_like
        Times, s, strictly increasing, n ≥ 2; shifted so that ``t_s[0]`` becomes 0.
    x_m : (n,) array_like
        Setpoints, m.
    source : str, default ""
        Where the table came from (file name), for messages.
    """

    t_s: np.ndarray
    x_m: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        t = as_float_array("profile t_s", self.t_s)
        x = as_float_array("profile x_m", self.x_m)
        if t.size != x.size:
            raise SloshshaperError(f"profile t_s and x_m must have equal lengths, got {t.size} and {x.size}")
        if t.size < 2:
            raise SloshshaperError(f"a setpoint profile needs at least 2 rows, got {t.size}")
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0))
            raise SloshshaperError(
                f"profile times must be strictly increasing, got t[{i}] = {t[i]:.6g} s "
                f">= t[{i + 1}] = {t[i + 1]:.6g} s"
            )
        shifted = t - t[0]
        shifted.setflags(write=False)
        object.__setattr__(self, "t_s", shifted)
        object.__setattr__(self, "x_m", x)

    @property
    def duration_s(self) -> float:  # type: ignore[override]
        """Time of the last row after the shift, s."""
        return float(self.t_s[-1])

    @property
    def distance_m(self) -> float:
        """Last minus first setpoint, m."""
        return float(self.x_m[-1] - self.x_m[0])

    def position(self, t_s: np.ndarray) -> np.ndarray:
        """Setpoint at ``t_s`` (linear interpolation; held before 0 and after the end), m."""
        return np.interp(np.asarray(t_s, dtype=np.float64), self.t_s, self.x_m)


def read_profile_csv(path: str | os.PathLike[str]) -> SampledProfile:
    """Read a setpoint table: a header with ``time_s`` and ``setpoint_m``, one row per sample.

    Comma or semicolon separated; ``#`` lines and blank lines are skipped; other
    columns are ignored (so the table ``sloshshaper export --format csv --profile``
    writes reads back as the shaped move). Errors name the file, row and column.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise SloshshaperError(f"cannot read profile CSV {p}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SloshshaperError(f"cannot read profile CSV {p}: not UTF-8 text") from None
    lines = [
        (i + 1, ln)
        for i, ln in enumerate(text.splitlines())
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise SloshshaperError(f"profile CSV {p} is empty; expected a header 'time_s,setpoint_m' and rows")
    head_no, head = lines[0]
    delim = ";" if head.count(";") > head.count(",") else ","
    header = [h.strip() for h in next(csv.reader(io.StringIO(head), delimiter=delim))]
    missing = [c for c in ("time_s", "setpoint_m") if c not in header]
    if missing:
        raise SloshshaperError(
            f"profile CSV {p} line {head_no}: header must name columns time_s and setpoint_m, "
            f"missing {', '.join(missing)} (got {', '.join(header)})"
        )
    it, ix = header.index("time_s"), header.index("setpoint_m")
    ts, xs = [], []
    for line_no, ln in lines[1:]:
        row = next(csv.reader(io.StringIO(ln), delimiter=delim))
        vals = []
        for col, name in ((it, "time_s"), (ix, "setpoint_m")):
            if col >= len(row):
                raise SloshshaperError(f"profile CSV {p} line {line_no}: missing column {name}")
            try:
                v = float(row[col])
            except ValueError:
                raise SloshshaperError(
                    f"profile CSV {p} line {line_no} column {name}: not a number: {row[col].strip()!r}"
                ) from None
            if not math.isfinite(v):
                raise SloshshaperError(f"profile CSV {p} line {line_no} column {name}: not finite: {v}")
            vals.append(v)
        if ts and vals[0] <= ts[-1]:
            raise SloshshaperError(
                f"profile CSV {p} line {line_no}: time_s must increase, got {vals[0]:.6g} after {ts[-1]:.6g}"
            )
        ts.append(vals[0])
        xs.append(vals[1])
    if len(ts) < 2:
        raise SloshshaperError(f"profile CSV {p} needs at least 2 data rows, got {len(ts)}")
    return SampledProfile(np.array(ts), np.array(xs), source=str(p))


_ALIASES = {
    "distance": "distance", "distance_m": "distance", "d": "distance",
    "v": "v", "v_max": "v", "v_max_m_s": "v",
    "a": "a", "a_max": "a", "a_max_m_s2": "a",
    "j": "j", "j_max": "j", "j_max_m_s3": "j",
    "start": "start", "start_m": "start",
}


def parse_profile_spec(text: str) -> Profile:
    """Parse the compact command-line form of a profile.

    ``trapezoid:distance=0.6,v=0.5,a=2``, ``scurve:distance=0.6,v=0.5,a=2,j=20`` or
    ``csv:PATH`` (see the module docstring for the keys and units).

    Raises
    ------
    SloshshaperError
        Unknown kind or key, a missing or repeated key, a value that is not a number
        or out of range, an unreadable CSV — naming what was wrong.

    Examples
    --------
    >>> parse_profile_spec("scurve:distance=0.6,v=0.5,a=2,j=20").peak_velocity_m_s
    0.5
    """
    if not isinstance(text, str) or ":" not in text:
        raise SloshshaperError(
            f"profile must look like 'trapezoid:distance=0.6,v=0.5,a=2', "
            f"'scurve:distance=0.6,v=0.5,a=2,j=20' or 'csv:FILE', got {text!r}"
        )
    kind, _, rest = text.partition(":")
    kind = kind.strip().lower()
    if kind == "csv":
        if not rest.strip():
            raise SloshshaperError("profile 'csv:' needs a file path, e.g. csv:move.csv")
        return read_profile_csv(rest.strip())
    needed = {"trapezoid": ("distance", "v", "a"), "scurve": ("distance", "v", "a", "j")}
    if kind not in needed:
        raise SloshshaperError(f"unknown profile kind {kind!r}; expected trapezoid, scurve or csv")
    values: dict[str, float] = {}
    for item in filter(None, (s.strip() for s in rest.split(","))):
        key, eq, val = item.partition("=")
        key = key.strip().lower()
        if not eq:
            raise SloshshaperError(f"profile {kind}: expected key=value, got {item!r}")
        canon = _ALIASES.get(key)
        if canon is None or canon not in (*needed[kind], "start"):
            raise SloshshaperError(
                f"profile {kind}: unknown key {key!r}; accepted: {', '.join((*needed[kind], 'start'))}"
            )
        if canon in values:
            raise SloshshaperError(f"profile {kind}: key {key!r} given twice")
        try:
            values[canon] = float(val)
        except ValueError:
            raise SloshshaperError(f"profile {kind}: {key}={val.strip()!r} is not a number") from None
    missing = [k for k in needed[kind] if k not in values]
    if missing:
        raise SloshshaperError(
            f"profile {kind}: missing {', '.join(missing)} (needs {', '.join(needed[kind])})"
        )
    start = values.get("start", 0.0)
    if kind == "trapezoid":
        return TrapezoidProfile(values["distance"], values["v"], values["a"], start)
    return SCurveProfile(values["distance"], values["v"], values["a"], values["j"], start)


def peak_velocity(x_m: np.ndarray, sample_rate_hz: float) -> float:
    """max_k |x[k] − x[k−1]|·fs, m/s (0 for fewer than 2 samples)."""
    x = np.asarray(x_m, dtype=np.float64)
    return float(np.max(np.abs(np.diff(x)), initial=0.0) * sample_rate_hz)


def peak_acceleration(x_m: np.ndarray, sample_rate_hz: float) -> float:
    """max_k |x[k+1] − 2x[k] + x[k−1]|·fs², m/s² (0 for fewer than 3 samples).

    The second difference is the acceleration averaged over a triangular window of
    ±1 sample, so on a sampled trapezoid it never exceeds a_max.
    """
    x = np.asarray(x_m, dtype=np.float64)
    return float(np.max(np.abs(np.diff(x, 2)), initial=0.0) * sample_rate_hz**2)


@dataclass(frozen=True, eq=False)
class ShapedProfile:
    """A profile and its shaped version on one sample grid, with the numbers that matter.

    Peaks are finite differences over the samples with one sample of the resting
    history ``x[0]`` before t = 0, so the start of the move counts.

    Attributes
    ----------
    t_s : (N,) ndarray
        Sample times, s (``k/fs``); long enough for the shaped move to finish.
    unshaped_m, shaped_m : (N,) ndarray
        Setpoint before and after shaping, m (the unshaped one held at its end).
    sample_rate_hz : float
    rounding : GridRounding
        How the impulse times were put on the grid.
    peak_velocity_m_s, shaped_peak_velocity_m_s : float
        max |Δx|·fs of each, m/s.
    peak_acceleration_m_s2, shaped_peak_acceleration_m_s2 : float
        max |Δ²x|·fs² of each, m/s².
    move_time_s, shaped_move_time_s : float
        Time of the last sample at which each setpoint still changes, s.
    """

    t_s: np.ndarray
    unshaped_m: np.ndarray
    shaped_m: np.ndarray
    sample_rate_hz: float
    rounding: GridRounding
    peak_velocity_m_s: float
    shaped_peak_velocity_m_s: float
    peak_acceleration_m_s2: float
    shaped_peak_acceleration_m_s2: float
    move_time_s: float
    shaped_move_time_s: float

    @property
    def added_move_time_s(self) -> float:
        """How much later the shaped setpoint comes to rest, s (the rounded shaper duration)."""
        return self.shaped_move_time_s - self.move_time_s

    def to_dict(self) -> dict[str, float]:
        """The scalar results, JSON-ready, units in the keys."""
        return {
            "sample_rate_hz": self.sample_rate_hz,
            "peak_velocity_m_s": self.peak_velocity_m_s,
            "shaped_peak_velocity_m_s": self.shaped_peak_velocity_m_s,
            "peak_acceleration_m_s2": self.peak_acceleration_m_s2,
            "shaped_peak_acceleration_m_s2": self.shaped_peak_acceleration_m_s2,
            "move_time_s": self.move_time_s,
            "shaped_move_time_s": self.shaped_move_time_s,
            "added_move_time_s": self.added_move_time_s,
        }


def _last_change_s(x: np.ndarray, fs: float) -> float:
    """Time of the first sample from which x stays at its final value, s."""
    moving = np.flatnonzero(x != x[-1])
    return 0.0 if moving.size == 0 else float(moving[-1] + 1) / fs


def shape_profile(profile: Profile, shaper: Shaper, sample_rate_hz: float) -> ShapedProfile:
    """Shape a motion profile the way a controller at ``sample_rate_hz`` would.

    The profile is sampled (:meth:`Profile.sample`), held at its end for the shaper's
    rounded duration, and streamed through :class:`StreamingShaper` started at the
    profile's first setpoint.

    Raises
    ------
    SloshshaperError
        From :func:`round_to_grid` when the sample rate is too low for the shaper.

    Examples
    --------
    >>> sp = shape_profile(TrapezoidProfile(0.6, 0.5, 2.0), Shaper([0.5, 0.5], [0.0, 0.2]), 100.0)
    >>> round(sp.added_move_time_s, 6), round(sp.shaped_peak_acceleration_m_s2, 9)
    (0.2, 2.0)
    """
    if not isinstance(profile, Profile):
        raise SloshshaperError(f"profile must be a Profile, got {type(profile).__name__}")
    if isinstance(shaper, Shaper):  # before the stream allocates its delay line
        fs0 = check_positive("sample_rate_hz", sample_rate_hz, "Hz")
        _check_samples(float(profile.duration_s) + float(shaper.duration), fs0, "shaped profile")
    stream = StreamingShaper(shaper, sample_rate_hz)
    fs = stream.sample_rate_hz
    _, x = profile.sample(fs)
    x_full = np.concatenate([x, np.full(stream.delay_samples, x[-1])])
    y = stream.run(x)
    t = np.arange(x_full.size, dtype=np.float64) / fs
    for arr in (t, x_full, y):
        arr.setflags(write=False)
    # The axis rests at x[0] before t = 0: one sample of that history makes the start of
    # the move count in the differences of both signals alike.
    x_rest = np.r_[x[0], x_full]
    y_rest = np.r_[x[0], y]
    return ShapedProfile(
        t_s=t,
        unshaped_m=x_full,
        shaped_m=y,
        sample_rate_hz=fs,
        rounding=stream.rounding,
        peak_velocity_m_s=peak_velocity(x_rest, fs),
        shaped_peak_velocity_m_s=peak_velocity(y_rest, fs),
        peak_acceleration_m_s2=peak_acceleration(x_rest, fs),
        shaped_peak_acceleration_m_s2=peak_acceleration(y_rest, fs),
        move_time_s=_last_change_s(x_full, fs),
        shaped_move_time_s=_last_change_s(y, fs),
    )
