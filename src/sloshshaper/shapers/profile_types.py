"""Point-to-point motion profiles as value objects: trapezoid, S-curve, sampled table.

Parsing and shaping them is :mod:`.profiles`, which describes the profiles and gathers
the public names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite, check_positive

__all__ = [
    "MAX_PROFILE_SAMPLES",
    "Profile",
    "SCurveProfile",
    "SampledProfile",
    "TrapezoidProfile",
    "check_profile_samples",
]


#: Most samples of a sampled (and shaped) profile: a resource limit, checked before any
#: allocation (10 million samples: ~0.5 GB of float64 series in a ShapedProfile, a ~0.5 GB
#: CSV table); a 1.5 s move at --sample-rate 1e9 asked for 1.5e9 and hung.
MAX_PROFILE_SAMPLES = 10_000_000


def check_profile_samples(duration_s: float, fs: float, what: str = "profile") -> None:
    """Refuse a ``what`` of ``duration_s`` at ``fs`` with more than :data:`MAX_PROFILE_SAMPLES` samples.

    Parameters
    ----------
    duration_s : float
        Length of the sampled series, s.
    fs : float
        Sample rate, Hz.
    what : str
        What is sampled, for the message.

    Raises
    ------
    SloshshaperError
        Naming the sample count and the limit.
    """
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
    check_profile_samples(duration_s, fs)
    return max(0, math.ceil(duration_s * fs - 1e-9)) + 1


class Profile:
    """A setpoint x(t) (m) over 0 ≤ t ≤ :attr:`duration_s`, held at its end value afterwards.

    Subclasses provide :meth:`position`; :meth:`sample` is common to all.
    """

    #: Move duration, s.
    duration_s: float

    def position(self, t_s: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        """Setpoint at the times ``t_s``, m (held at the end value after :attr:`duration_s`).

        Parameters
        ----------
        t_s : array_like
            Times, s.

        Raises
        ------
        NotImplementedError
            Here; every subclass implements it and returns an array of the shape of ``t_s``.
        """
        raise NotImplementedError

    def sample(self, sample_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
        """The profile on a controller's grid: ``(t_s, x_m)`` with ``t_k = k / fs``.

        From t = 0 to the first sample at or after the end of the move, inclusive, so
        the last sample is the final position.

        Parameters
        ----------
        sample_rate_hz : float
            Controller sample rate fs, Hz (> 0).

        Returns
        -------
        t_s, x_m : (n,) ndarray
            Sample times, s, and setpoints, m.

        Raises
        ------
        SloshshaperError
            If ``sample_rate_hz`` is not finite and > 0, or the move has more than
            :data:`MAX_PROFILE_SAMPLES` samples.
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

    Raises
    ------
    SloshshaperError
        If ``distance_m`` is 0 or not finite, a limit is not finite and > 0, or ``start_m`` is
        not finite.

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

    Raises
    ------
    SloshshaperError
        If ``distance_m`` is 0 or not finite, a limit is not finite and > 0, or ``start_m`` is
        not finite.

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

    Raises
    ------
    SloshshaperError
        If ``t_s`` and ``x_m`` are not finite 1-D arrays of equal length >= 2, or the times do
        not increase strictly.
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
        """Setpoint at ``t_s`` (linear interpolation; held before 0 and after the end), m.

        Parameters
        ----------
        t_s : array_like
            Times, s.

        Returns
        -------
        ndarray
            Setpoints, m, shape of ``t_s``.
        """
        return np.interp(np.asarray(t_s, dtype=np.float64), self.t_s, self.x_m)
