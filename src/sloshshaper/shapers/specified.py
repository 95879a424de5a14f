"""Specified-insensitivity (SI) shapers: the shortest shaper with V ≤ V_tol over a band.

A fill level that varies between two limits moves the first sloshing frequency over a
band [f_lo, f_hi] (thesis §4.4-4.5); the damping is known only roughly. The SI shaper
(Singhose, Seering & Singer 1996) is the shortest positive impulse train whose residual
vibration (thesis eq. 1-5) stays at or below V_tol for every frequency of the band and
every damping ratio of a range.

Method
------
Impulses are placed on a uniform time grid ``t_k = k·dt``, k = 0 … N (``dt`` defaults
to 1/(40 f_hi), or the controller period, so the result needs no rounding). For fixed
N the amplitudes come from one linear programme (scipy ``linprog``, HiGHS)::

    minimise  s   over  a_0 … a_N ≥ 0,  Σ a_k = 1,
    subject to  Re(e^{−jθ_m} W(f_i, ζ_l)) ≤ s   for sampled f_i, ζ_l and θ_m = 2πm/M,

``W(f, ζ) = Σ_k a_k exp(2πf (t_k − t_N)(ζ + j√(1 − ζ²)))``, so ``|W| = V``. The M = 24
half-planes bound a polygon inside which ``|W| ≤ s / cos(π/M)``; the grid N is feasible
when ``s ≤ 0.999 · V_tol · cos(π/M)``. Feasibility is monotone in N (a longer grid
contains every shorter shaper), so bisection on N gives the shortest duration on the
grid. The band is then checked on a dense grid (≥ 2001 frequencies × 7 damping samples)
and any frequency where V exceeds 0.999 · V_tol is added to the programme (cutting
planes) until the dense check passes; the 1e-3 cushion covers the O(1e-6) rise of V
between check points. The result is optimal to within one grid step ``dt``.

Impulses often come in pairs on neighbouring grid points: the best impulse time falls
between two grid points and the LP splits the impulse over both (merging them breaks
the tolerance at the minimal duration). On a controller grid (``dt`` = controller
period) that is exactly what the controller can execute.

References
----------
.. [1] W. Singhose, W. Seering and N. Singer, "Input shaping for vibration reduction with
   specified insensitivity to modeling errors", Japan-USA Symp. on Flexible Automation, 1996.
.. [2] W. Singhose, "Command shaping for flexible systems: a review of the first 50 years",
   Int. J. Precision Eng. Manuf. 10(4), 153-168, 2009 (§3.2, SI shapers).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sloshshaper._errors import SloshshaperError, check_in_range, check_positive
from sloshshaper.shapers.design_mode import DESIGN_FREQ_RANGE_HZ
from sloshshaper.shapers.residual import residual_vibration
from sloshshaper.shapers.shaper import Shaper

__all__ = ["SIDesign", "si", "si_design"]

_ANGLES = 24
#: Largest LP time grid (impulse slots, duration / dt): the LP matrix is dense,
#: (24 angles x constraint points) x grid, and HiGHS time grows fast with it (band 1:2 Hz
#: at dt = 1 ms, ~1000 slots, took ~12 s; dt = 1e-9 s was killed for memory). A resource limit.
MAX_SI_GRID_POINTS = 5000
#: Widest band f_hi / f_lo: the LP samples the band at <= 200 frequencies and its default
#: grid holds 320 f_hi / f_lo slots, so wider bands are undersampled and slow
#: (1:1e9 Hz ran > 100 s, then "HiGHS Status 0: Not Set"). Slosh bands span a few tens of %.
MAX_SI_BAND_RATIO = 10.0
_COS = math.cos(math.pi / _ANGLES)
#: The dense check demands V <= V_tol·(1 − 1e-3), a cushion far above the O(1e-6) rise
#: that V can make between neighbouring check frequencies.
_CHECK_MARGIN = 1.0 - 1e-3
#: Smallest vtol: the LP solver (HiGHS) meets constraints to ~1e-7, so below 1e-5 the design
#: either fails inside the solver (vtol 1e-9, zeta 0:0.1) or cannot pass the dense check.
MIN_SI_VTOL = 1e-5


@dataclass(frozen=True)
class SIDesign:
    """Result of :func:`si_design`: the shaper and how it was found.

    Parameters
    ----------
    shaper : Shaper
        The SI shaper (name ``"si"``).
    band_hz : (float, float)
        The band [f_lo, f_hi] it was designed for, Hz.
    zeta_range : (float, float)
        The damping range.
    vtol : float
        The tolerance V_tol.
    dt_s : float
        Time-grid step, s; ``shaper.duration`` is a whole number of steps and at most one
        step longer than the shortest feasible shaper.
    max_vibration : float
        Largest V on the dense verification grid (≤ vtol).
    lp_solves : int
        Linear programmes solved.
    """

    shaper: Shaper
    band_hz: tuple[float, float]
    zeta_range: tuple[float, float]
    vtol: float
    dt_s: float
    max_vibration: float
    lp_solves: int = field(default=0)


def _zeta_range(zeta: float | tuple[float, float]) -> tuple[float, float]:
    if isinstance(zeta, tuple | list):
        if len(zeta) != 2:
            raise SloshshaperError(f"zeta range must be (zeta_lo, zeta_hi), got {zeta!r}")
        lo = check_in_range("zeta_lo", zeta[0], 0.0, 1.0, hi_open=True)
        hi = check_in_range("zeta_hi", zeta[1], lo, 1.0, hi_open=True)
        return lo, hi
    z = check_in_range("zeta", zeta, 0.0, 1.0, hi_open=True)
    return z, z


def _zeta_samples(zr: tuple[float, float], n: int) -> np.ndarray:
    return np.array([zr[0]]) if zr[1] == zr[0] else np.linspace(zr[0], zr[1], n)


class _Programme:
    """The LP for a grid of N + 1 impulses; constraint points can be added."""

    def __init__(self, dt: float, freqs: np.ndarray, zetas: np.ndarray) -> None:
        self.dt = dt
        self.points = [(float(f), float(z)) for f in freqs for z in zetas]
        self.solves = 0
        # the solutions since the last add(), by n: the search solves the grid it ends on twice
        # (as the bisection's last feasible probe and as the result), ~0.05 s an LP of 60 slots
        self._solved: dict[int, tuple[float, np.ndarray]] = {}

    def add(self, points: list[tuple[float, float]]) -> None:
        self.points.extend(points)
        self._solved.clear()

    def solve(self, n: int) -> tuple[float, np.ndarray]:
        """Min over amplitudes of the max projected |W|; returns (s, amplitudes)."""
        if n not in self._solved:
            self._solved[n] = self._solve(n)
        s, amps = self._solved[n]
        return s, amps.copy()

    def _solve(self, n: int) -> tuple[float, np.ndarray]:
        self.solves += 1
        tau = (np.arange(n + 1) - n) * self.dt
        f = np.array([p[0] for p in self.points])
        z = np.array([p[1] for p in self.points])
        s = z[:, None] + 1j * np.sqrt(1.0 - z[:, None] ** 2)
        phase = np.exp(2.0 * np.pi * f[:, None] * tau[None, :] * s)  # (P, N+1)
        theta = 2.0 * np.pi * np.arange(_ANGLES) / _ANGLES
        rows = np.real(np.exp(-1j * theta)[None, :, None] * phase[:, None, :]).reshape(-1, n + 1)
        a_ub = np.hstack([rows, -np.ones((rows.shape[0], 1))])
        b_ub = np.zeros(rows.shape[0])
        a_eq = np.hstack([np.ones((1, n + 1)), np.zeros((1, 1))])
        c = np.zeros(n + 2)
        c[-1] = 1.0
        # a_N >= 1e-9 keeps an impulse at t_N, so |W| here is exactly the V (eq. 1-5, measured
        # at the last impulse) of the shaper returned, whatever the LP does with the others.
        bounds = [(0.0, None)] * n + [(1e-9, None), (None, None)]
        from scipy.optimize import linprog  # heavy: imported where the LP is solved

        res = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=[1.0], bounds=bounds, method="highs")
        if res.status != 0:  # feasible and bounded in exact arithmetic; HiGHS fails on absurd scales
            f_all = [p[0] for p in self.points]
            raise SloshshaperError(  # the solver's status text is not the user's business
                f"the specified-insensitivity design could not be solved for the band "
                f"{min(f_all):.6g}:{max(f_all):.6g} Hz on {n + 1} impulse slots of dt = {self.dt:.6g} s; "
                "use a larger vtol, a narrower band or a larger dt"
            )
        return float(res.x[-1]), np.clip(res.x[:-1], 0.0, None)


def _to_shaper(amps: np.ndarray, dt: float) -> Shaper:
    keep = amps > 1e-10
    k = np.nonzero(keep)[0]
    a = amps[keep]
    return Shaper(a / a.sum(), (k - k[0]) * dt, name="si")


def _check_band(f_lo: float, f_hi: float) -> tuple[float, float]:
    """(f_lo, f_hi) in Hz of an SI band, or raise naming the accepted ratio."""
    lo = check_positive("f_lo", f_lo, "Hz")
    hi = check_positive("f_hi", f_hi, "Hz")
    if not hi > lo:
        raise SloshshaperError(f"band must have f_lo < f_hi, got {lo:.6g}:{hi:.6g} Hz (swapped?)")
    if hi > MAX_SI_BAND_RATIO * lo:
        raise SloshshaperError(
            f"band {lo:.6g}:{hi:.6g} Hz is too wide for one LP: f_hi / f_lo = {hi / lo:.6g} must be in "
            f"(1, {MAX_SI_BAND_RATIO:g}]; design for a narrower band"
        )
    f_min, f_max = DESIGN_FREQ_RANGE_HZ
    return (check_in_range("f_lo", lo, f_min, f_max, unit="Hz"),
            check_in_range("f_hi", hi, f_min, f_max, unit="Hz"))


def _cutting_planes(
    v: np.ndarray, check_f: np.ndarray, check_z: np.ndarray, limit: float
) -> list[tuple[float, float]]:
    """(f, ζ) of the worst frequency of each stretch where V > limit, per damping sample."""
    over = v > limit
    new: list[tuple[float, float]] = []
    for j in range(check_z.size):
        idx = np.nonzero(over[:, j])[0]
        if idx.size:
            runs = np.split(idx, np.nonzero(np.diff(idx) > 1)[0] + 1)
            new += [(float(check_f[r[np.argmax(v[r, j])]]), float(check_z[j])) for r in runs]
    return new


def _no_shaper_message(
    t_max: float, vt: float, lo: float, hi: float, step: float, max_duration: float | None, dt: float | None
) -> str:
    """Why the bracket gave up, naming only the inputs the caller gave."""
    limit = "max_duration" if max_duration is not None else f"8 periods of the lowest frequency {lo:.6g} Hz"
    msg = f"no shaper up to {t_max:.4g} s ({limit}) keeps V <= {vt:.6g} over {lo:.6g}:{hi:.6g} Hz"
    steps = math.floor(t_max / step + 1e-9)
    if dt is not None and steps < 16:
        return msg + f": dt = {step:.6g} s leaves only {steps} step(s); use a smaller dt"
    more = " or raise max_duration" if max_duration is not None else ""
    return msg + "; widen vtol or narrow the band" + more


def _first_possible(f: float, zeta_lo: float, vt: float, dt: float, n_top: int) -> int:
    """The first grid N ≤ n_top whose LP the V bound at (f, ζ_lo) does not prove infeasible.

    Positive impulses within D = N·dt (times τ_k ∈ [−D, 0] from the last) have phases ω_d τ_k
    within ω_d D of each other, so while ω_d D < π, projecting W on the middle phase gives
    ``|W| ≥ e^{−ζωD} cos(ω_d D / 2)`` (each weight is ≥ A_k e^{−ζωD}, Σ A_k = 1). Where that
    exceeds V_tol at f and ζ_lo, both among the programme's points, no amplitudes pass the
    feasibility test (it needs |W| ≤ 0.999 V_tol there); the first N where it does not is returned
    (n_top if none up to it). The bound falls with f, so the band's f_lo rules out the most.
    """
    w = 2.0 * math.pi * f
    wd = w * math.sqrt(1.0 - zeta_lo * zeta_lo)
    d = np.minimum(np.arange(1, n_top + 1) * dt, math.pi / wd)  # from ω_d D = π on the bound is 0
    bound = np.exp(-zeta_lo * w * d) * np.cos(0.5 * wd * d)
    ok = np.nonzero(bound <= vt)[0]
    return int(ok[0]) + 1 if ok.size else n_top


def si_design(
    f_lo: float,
    f_hi: float,
    zeta: float | tuple[float, float] = 0.0,
    vtol: float = 0.05,
    *,
    dt: float | None = None,
    max_duration: float | None = None,
    check_points: int = 2001,
) -> SIDesign:
    """Design the shortest shaper with V(f, ζ) ≤ vtol for all f in [f_lo, f_hi] and ζ in ``zeta``.

    Parameters
    ----------
    f_lo, f_hi : float
        Band of undamped mode frequencies, Hz, 0 < f_lo < f_hi.
    zeta : float or (float, float)
        Damping ratio, or a range (zeta_lo, zeta_hi), in [0, 1).
    vtol : float
        Tolerated residual vibration, fraction of unshaped, in [1e-5, 1) (:data:`MIN_SI_VTOL`).
    dt : float, optional
        Impulse time grid, s (default 1/(40 f_hi)); pass the controller period to get a
        shaper that is already on the controller's grid.
    max_duration : float, optional
        Give up beyond this duration, s (default 8 / f_lo, eight periods of the lowest mode).
    check_points : int
        Frequencies of the dense verification grid over the band.

    Returns
    -------
    SIDesign

    Raises
    ------
    SloshshaperError
        Bad band/tolerance, or no shaper up to ``max_duration`` meets the tolerance.

    Examples
    --------
    >>> d = si_design(2.0, 3.0, 0.02, 0.05)
    >>> bool(d.max_vibration <= 0.05), round(d.shaper.duration, 3)
    (True, 0.4)
    """
    lo, hi = _check_band(f_lo, f_hi)
    zr = _zeta_range(zeta)
    vt = check_in_range("vtol", vtol, MIN_SI_VTOL, 1.0, hi_open=True)
    step = check_positive("dt", dt, "s") if dt is not None else 1.0 / (40.0 * hi)
    t_max = check_positive("max_duration", max_duration, "s") if max_duration is not None else 8.0 / lo
    n_max = max(1, math.floor(t_max / step + 1e-9))
    n_check = int(check_in_range("check_points", check_points, 11, 10**6))
    # Lower bound on the grid: positive impulses within a duration D keep |W| >= cos(π f D)
    # at f while π f D < π/2, so V <= vtol at f_hi needs D >= acos(vtol) / (π f_hi).
    n_need = math.ceil(math.acos(vt) / (math.pi * hi * step) - 1e-9)
    cap = MAX_SI_GRID_POINTS
    if n_need > cap:
        raise SloshshaperError(
            f"dt = {step:.6g} s needs at least {n_need} LP grid points for V <= {vt:.6g} at {hi:.6g} Hz; "
            f"at most {cap}: use a larger dt (>= {math.acos(vt) / (math.pi * hi * cap):.3g} s)"
        )

    n_f = min(200, 24 + math.ceil(16.0 * (hi - lo) / lo))
    prog = _Programme(step, np.linspace(lo, hi, n_f), _zeta_samples(zr, 3))

    def feasible(n: int) -> bool:
        return prog.solve(n)[0] <= vt * _CHECK_MARGIN * _COS

    # Bracket: grow the grid geometrically until feasible, then bisect; from the first grid the
    # bound of _first_possible does not rule out (no LP is solved for those: the report's SI takes 7
    # LPs, not 13).
    start = good = _first_possible(lo, zr[0], vt, step, min(n_max, cap))
    while not feasible(good):
        if good >= cap and n_max > cap:
            raise SloshshaperError(
                f"no shaper on {cap} LP grid points (the limit) of dt = {step:.6g} s ({cap * step:.4g} s) "
                f"keeps V <= {vt:.6g} over {lo:.6g}:{hi:.6g} Hz; use a larger dt or narrow the band"
            )
        if good >= n_max:
            raise SloshshaperError(_no_shaper_message(t_max, vt, lo, hi, step, max_duration, dt))
        good = min(n_max, cap, 2 * good)
    bad = max(good // 2, start - 1)  # the last grid found infeasible, or below `start` (the bound)
    while good - bad > 1:
        mid = (good + bad) // 2
        if feasible(mid):
            good = mid
        else:
            bad = mid

    check_f = np.linspace(lo, hi, n_check)
    check_z = _zeta_samples(zr, 7)
    n = good
    for _ in range(60):
        s_val, amps = prog.solve(n)
        if s_val > vt * _CHECK_MARGIN * _COS:
            n += 1
            if n > min(n_max, cap):
                break
            continue
        shaper = _to_shaper(amps, step)
        v = np.asarray(residual_vibration(shaper, check_f[:, None], check_z[None, :]))
        worst = float(v.max())
        if worst <= vt * _CHECK_MARGIN:
            return SIDesign(shaper, (lo, hi), zr, vt, step, worst, prog.solves)
        prog.add(_cutting_planes(v, check_f, check_z, vt * _CHECK_MARGIN))
    raise SloshshaperError(
        f"no shaper up to {t_max:.4g} s keeps V <= {vt:.6g} over {lo:.6g}:{hi:.6g} Hz on the dense check; "
        "widen vtol or narrow the band"
    )


def si(
    f_lo: float,
    f_hi: float,
    zeta: float | tuple[float, float] = 0.0,
    vtol: float = 0.05,
    *,
    dt: float | None = None,
) -> Shaper:
    """The specified-insensitivity shaper for [f_lo, f_hi] Hz (see :func:`si_design`).

    Parameters
    ----------
    f_lo, f_hi : float
        Band of undamped mode frequencies, Hz, 0 < f_lo < f_hi.
    zeta : float or (float, float)
        Damping ratio, or a range (zeta_lo, zeta_hi), in [0, 1).
    vtol : float
        Tolerated residual vibration over the band, fraction of unshaped, in (0, 1).
    dt : float, optional
        Impulse time grid, s (default 1/(40 f_hi)).

    Returns
    -------
    Shaper
        ``si_design(...).shaper``, named ``"si"``.

    Raises
    ------
    SloshshaperError
        As :func:`si_design`.
    """
    return si_design(f_lo, f_hi, zeta, vtol, dt=dt).shaper
