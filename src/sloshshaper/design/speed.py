"""How fast may the rig move: the largest acceleration that keeps the peak slosh under a limit.

Klipper's ``calibrate_shaper`` prints, beside each shaper, the largest acceleration for a
given smoothing; the question here is the liquid's: the largest profile acceleration at
which the peak slosh stays under ``peak_limit_m`` at *every* fill of the band.

Rule (:data:`SCALING_RULE`): the move is **time-scaled** by a factor k, the same path
played faster or slower, ``x_k(t) = x(k t)``: a trapezoid's acceleration limit becomes
k²·a₀ and its velocity limit k·v₀, an S-curve's jerk k³·j₀ too, a setpoint table's times
t/k. So one number, k, is bisected (in log k, to 1 % in acceleration,
:data:`ACCELERATION_TOLERANCE`); every step simulates the move at every fill of the band in
one batched call (:func:`~sloshshaper.simulate.simulate_batch`). The bracket starts from
the rig's own move (k = 1) and the linear estimate k ≈ √(limit / peak) (the peak of a slow
move grows with its acceleration). The search is bounded by the axis (a servo's
acceleration and velocity limits) or, on an axis without limits, by
:data:`MAX_SCALE` (9 × the rig's acceleration) and :data:`MIN_SCALE`.

A step (thesis-lab) has no acceleration of its own; its guidance is for an
acceleration-limited profile over the same distance with no velocity limit (a triangle,
v_peak = √(|D| a)), so ``max_velocity_m_per_s`` is None.

The search assumes that the peak grows with the acceleration near the answer; the tests
check that the move at the reported acceleration meets the limit and the move 5 % above it
does not.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.shapers.profile_types import SampledProfile, SCurveProfile, TrapezoidProfile
from sloshshaper.shapers.profiles import peak_acceleration
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.simulate.batch import simulate_batch

if TYPE_CHECKING:
    from sloshshaper.rig import Rig
    from sloshshaper.shapers.profiles import Profile

__all__ = [
    "ACCELERATION_TOLERANCE",
    "MAX_SCALE",
    "MIN_SCALE",
    "SCALING_RULE",
    "STEP_BASE_ACCELERATION",
    "SpeedGuidance",
    "base_profile",
    "search_scale",
    "speed_guidance",
    "time_scaled",
]

#: Relative width of the final bracket in acceleration (1 %).
ACCELERATION_TOLERANCE = 0.01
#: Time-scale bounds on an axis without limits: acceleration from 1/400 to 9 × the move's.
MIN_SCALE, MAX_SCALE = 0.05, 3.0
#: A step's guidance searches a triangle profile around this acceleration, m/s² (k up to 10: 100 m/s²).
STEP_BASE_ACCELERATION = 1.0
_STEP_MAX_SCALE = 10.0
#: The rule, in words, for the outputs.
SCALING_RULE = (
    "the move time-scaled (a = k²·a₀, v = k·v₀, jerk k³·j₀: the same path played faster or slower), "
    "k bisected to 1 % in acceleration until the worst peak slosh over the fill band meets the limit "
    "(every fill in one batched simulation per step); a step is searched as a triangle profile "
    "(acceleration limit only) over the same distance"
)


@dataclass(frozen=True)
class SpeedGuidance:
    """The largest acceleration (and velocity) of a move that keeps the peak slosh under the limit.

    Parameters
    ----------
    name : str
        The shaper (``"unshaped"`` for the bare move).
    max_acceleration_m_per_s2 : float or None
        Largest profile acceleration limit found, m/s²; None when even the slowest move
        searched exceeds the limit.
    max_velocity_m_per_s : float or None
        The velocity limit that goes with it (time-scaled), m/s; None for a step (a triangle
        profile: no velocity limit) or when nothing was found.
    move_time_s : float or None
        End of the (shaped) command at that speed, s.
    peak_m : float or None
        Worst peak slosh over the band at that speed, m.
    limited_by : str
        ``"peak limit"``, ``"axis limit"`` (a servo's a_max or v_max), ``"search range"``
        (no limit met within :data:`MAX_SCALE`) or ``"unreachable"``.
    scale : float or None
        The time-scale factor k of the answer (1 = the rig's own move).
    settling_time_s : float or None
        Worst settling time over the band at that speed, s (a lagging axis settles after the
        command ends).
    simulations : int
        Batched calls made.
    rule : str
        :data:`SCALING_RULE`.

    Raises
    ------
    SloshshaperError
        If ``limited_by`` is not one of the four words.
    """

    name: str
    max_acceleration_m_per_s2: float | None
    max_velocity_m_per_s: float | None
    move_time_s: float | None
    peak_m: float | None
    limited_by: str = "peak limit"
    scale: float | None = None
    settling_time_s: float | None = None
    simulations: int = 0
    rule: str = SCALING_RULE

    def __post_init__(self) -> None:
        if self.limited_by not in ("peak limit", "axis limit", "search range", "unreachable"):
            raise SloshshaperError(f"limited_by must be 'peak limit', 'axis limit', 'search range' or "
                                   f"'unreachable', got {self.limited_by!r}")

    def line(self) -> str:
        """One line: ``"ZVD @ 1.41 Hz: up to 3.4 m/s² (1.2 m/s), move 1.62 s"``.

        Returns
        -------
        str
        """
        if self.max_acceleration_m_per_s2 is None:
            return f"{self.name}: no acceleration searched keeps the peak under the limit"
        v = "" if self.max_velocity_m_per_s is None else f" at {self.max_velocity_m_per_s:.3g} m/s"
        why = {"peak limit": "", "axis limit": " (the axis's limit)",
               "search range": " (the top of the search; the peak limit is not reached: the axis, "
                               "not the commanded acceleration, sets the move)"}[self.limited_by]
        return (f"{self.name}: up to {self.max_acceleration_m_per_s2:.3g} m/s²{v}{why}, "
                f"move {self.move_time_s:.3g} s (settled {self.settling_time_s:.3g} s), "
                f"peak {self.peak_m * 1e3:.3g} mm")

    def to_dict(self) -> dict[str, object]:
        """JSON-ready, SI with unit suffixes.

        Returns
        -------
        dict
        """
        return {"name": self.name, "max_acceleration_m_per_s2": self.max_acceleration_m_per_s2,
                "max_velocity_m_per_s": self.max_velocity_m_per_s, "move_time_s": self.move_time_s,
                "peak_m": self.peak_m, "limited_by": self.limited_by, "scale": self.scale,
                "settling_time_s": self.settling_time_s,
                "simulations": self.simulations, "rule": self.rule}


def base_profile(rig: Rig, profile: Profile | None = None) -> tuple[Profile, float, float | None]:
    """The move the guidance scales, its acceleration a₀ (m/s²) and velocity v₀ (m/s, None for a step).

    Parameters
    ----------
    rig : Rig
        The set-up (its move and command grid).
    profile : Profile, optional
        The move (default the rig's own; a step becomes a triangle at
        :data:`STEP_BASE_ACCELERATION`).

    Returns
    -------
    profile : Profile
    acceleration_m_per_s2 : float
    velocity_m_per_s : float or None
    """
    prof = rig.command.profile() if profile is None else profile
    if prof is None:
        d, a = float(rig.command.distance_m), STEP_BASE_ACCELERATION
        return TrapezoidProfile(d, math.sqrt(abs(d) * a), a), a, None
    if isinstance(prof, TrapezoidProfile | SCurveProfile):
        return prof, float(prof.a_max_m_s2), float(prof.v_max_m_s)
    fs = 1.0 / rig.command.time_resolution_s  # a table: its peaks on the command grid
    _, x = prof.sample(fs)
    x = np.r_[x[0], x]
    return prof, peak_acceleration(x, fs), float(np.max(np.abs(np.diff(x)))) * fs


def time_scaled(profile: Profile, k: float) -> Profile:
    """``profile`` played k times faster: x_k(t) = x(k t) (acceleration × k², velocity × k).

    Parameters
    ----------
    profile : Profile
        A trapezoid, S-curve or setpoint table.
    k : float
        Time-scale factor (> 0).

    Returns
    -------
    Profile
        Of the same class.

    Raises
    ------
    SloshshaperError
        If ``k`` is not > 0 or the profile is of another class.
    """
    k = check_positive("k", k)
    if isinstance(profile, SCurveProfile):
        return SCurveProfile(profile.distance_m, k * profile.v_max_m_s, k * k * profile.a_max_m_s2,
                             k**3 * profile.j_max_m_s3, profile.start_m)
    if isinstance(profile, TrapezoidProfile):
        return TrapezoidProfile(profile.distance_m, k * profile.v_max_m_s, k * k * profile.a_max_m_s2,
                                profile.start_m)
    if isinstance(profile, SampledProfile):
        return SampledProfile(profile.t_s / k, profile.x_m, source=profile.source)
    raise SloshshaperError(f"cannot time-scale a {type(profile).__name__}")


def _scale_limits(rig: Rig, a0: float, v0: float | None, step: bool) -> tuple[float, float, bool]:
    """(k_min, k_max, k_max set by the axis)."""
    hi = _STEP_MAX_SCALE if step else MAX_SCALE
    axis_hi = math.inf
    a_max = getattr(rig.axis, "max_acceleration_m_per_s2", None)
    v_max = getattr(rig.axis, "max_velocity_m_per_s", None)
    if a_max is not None:
        axis_hi = math.sqrt(a_max / a0)
    if v_max is not None and v0 is not None:
        axis_hi = min(axis_hi, v_max / v0)
    axis_hi *= 1.0 - 1e-9
    return MIN_SCALE, min(hi, axis_hi), axis_hi <= hi


class _Probe:
    """Worst peak over the band of one shaper at time-scale k: one batched call per k (memoized)."""

    def __init__(self, rig: Rig, shaper: Shaper, fills: np.ndarray, base: Profile) -> None:
        self.rig = rig.with_command(duration_s=None)  # the horizon follows the scaled move
        amp = np.tile(shaper.amplitudes, (fills.size, 1))
        tim = np.tile(shaper.times_s, (fills.size, 1))
        self.amp, self.tim, self.fills, self.base = amp, tim, fills, base
        self.seen: dict[float, tuple[float, float, float]] = {}

    def __call__(self, k: float) -> tuple[float, float, float]:
        """(worst peak, m; shaped move end, s; worst settling time, s) at k."""
        if k not in self.seen:
            m = simulate_batch(self.rig, self.amp, self.tim, command=time_scaled(self.base, k),
                               fills_m=self.fills)
            self.seen[k] = (float(m.peak_slosh_m.max()), float(m.move_end_s.max()),
                            float(m.settling_time_s.max()))
        return self.seen[k]


def _bracket(probe: Callable[[float], float], limit: float, k_lo: float,
             k_hi: float) -> tuple[float | None, float | None]:
    """(k that meets the limit, k that does not); None where the search range ends first.

    From k = 1 each next k aims just past the linear estimate k·√(limit / peak), at least
    2 % further, until one k meets the limit and another does not.
    """
    good: float | None = None
    bad: float | None = None
    k = min(max(1.0, k_lo), k_hi)
    while True:
        peak = probe(k)
        ok = peak <= limit
        if ok:
            good = k if good is None else max(good, k)
        else:
            bad = k if bad is None else min(bad, k)
        if good is not None and bad is not None:
            return good, bad
        if (ok and k >= k_hi) or (not ok and k <= k_lo):
            return good, bad
        est = k * math.sqrt(limit / max(peak, 1e-300))
        k = max(est * 1.01, k * 1.02) if ok else min(est * 0.99, k / 1.02)
        k = min(max(k, k_lo), k_hi)


def search_scale(peak: Callable[[float], float], limit: float, k_lo: float,
                 k_hi: float) -> tuple[float | None, float | None]:
    """The largest time-scale k in [k_lo, k_hi] with ``peak(k) <= limit``: bracket, then bisect in log k.

    Parameters
    ----------
    peak : callable
        ``peak(k)``, the worst peak slosh at time-scale k, m (assumed to grow with k near the answer).
    limit : float
        The peak limit, m.
    k_lo, k_hi : float
        The search range.

    Returns
    -------
    good : float or None
        A k that meets the limit (the largest found), None when ``k_lo`` does not.
    bad : float or None
        A k above ``good`` that does not, at most a factor √1.01 above it (1 % in acceleration);
        None when ``k_hi`` meets the limit.
    """
    good, bad = _bracket(peak, limit, k_lo, k_hi)
    if good is None or bad is None:
        return good, bad
    tol = math.sqrt(1.0 + ACCELERATION_TOLERANCE)  # in k: (hi/lo)² ≤ 1.01
    while bad / good > tol:
        mid = math.sqrt(good * bad)
        if peak(mid) <= limit:
            good = mid
        else:
            bad = mid
    return good, bad


def speed_guidance(
    rig: Rig,
    shaper: Shaper | None,
    fills_m: np.ndarray,
    peak_limit_m: float,
    *,
    profile: Profile | None = None,
    name: str | None = None,
) -> SpeedGuidance:
    """The largest acceleration of the move (shaped by ``shaper``) keeping the peak under the limit.

    Parameters
    ----------
    rig : Rig
        The set-up (axis, liquid, command grid).
    shaper : Shaper or None
        The shaper (None: the unshaped move).
    fills_m : (F,) array_like
        The fills the limit must hold at, m.
    peak_limit_m : float
        Peak slosh limit, m (> 0).
    profile : Profile, optional
        The move (default the rig's own; module docstring for a step).
    name : str, optional
        Label (default the shaper's name, or ``"unshaped"``).

    Returns
    -------
    SpeedGuidance

    Raises
    ------
    SloshshaperError
        If the limit is not > 0, or a simulation fails.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> g = speed_guidance(preset("gantry-ideal"), None, [0.08], 0.01)
    >>> g.limited_by, g.max_acceleration_m_per_s2 < 3.0
    ('peak limit', True)
    """
    limit = check_positive("peak_limit_m", peak_limit_m, "m")
    fills = np.atleast_1d(np.asarray(fills_m, dtype=float))
    sh = Shaper([1.0], [0.0], name="unshaped") if shaper is None else shaper
    label = name if name is not None else (sh.name or "shaper")
    step = (rig.command.profile() if profile is None else profile) is None
    base, a0, v0 = base_profile(rig, profile)
    k_lo, k_hi, by_axis = _scale_limits(rig, a0, v0, step)
    probe = _Probe(rig, sh, fills, base)
    good, bad = search_scale(lambda k: probe(k)[0], limit, k_lo, k_hi)
    if good is None:
        return SpeedGuidance(label, None, None, None, None, "unreachable", None, None, len(probe.seen))
    if bad is None:
        by = "axis limit" if by_axis else "search range"
        return _answer(label, good, a0, v0, probe, by)
    return _answer(label, good, a0, v0, probe, "peak limit")


def _answer(label: str, k: float, a0: float, v0: float | None, probe: _Probe, by: str) -> SpeedGuidance:
    peak, end, settle = probe(k)
    return SpeedGuidance(label, k * k * a0, None if v0 is None else k * v0, end, peak, by, k, settle,
                         len(probe.seen))
