"""Shaper families defined by equations solved numerically: EI, two- and three-hump EI, UM-ZV.

The defining equations (see :mod:`.families` for the table and references) are solved with
:func:`scipy.optimize.root` (MINPACK hybrd) by continuation in ζ from the undamped closed
form, in units where ω = 1 (one solve serves every frequency and is cached); every residual
is checked to 1e-10 before a shaper is returned. :mod:`.families` registers them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite
from sloshshaper.shapers.design_mode import check_design_mode
from sloshshaper.shapers.shaper import Shaper

__all__ = ["DEFAULT_VTOL", "VTOL_RANGE", "ei", "ei2hump", "ei3hump", "ei_critical_frequencies", "um_zv"]

#: Accepted vibration tolerances of the EI families, [lo, hi). Below 1e-5 the humps
#: (V = vtol) close onto the zeros and the defining equations lose their solution (ei and
#: 3hump_ei at 1e-6, zeta 0.02), and the 2-hump closed form underflows to 0 / 0 near 1e-160;
#: ZVD / ZVDD are the vtol -> 0 limits of these shapes.
VTOL_RANGE = (1e-5, 0.5)
#: Vibration tolerance of the EI families when none is given.
DEFAULT_VTOL = 0.05


# ------------------------------------------------------- constraint-defined families
# Unknowns in units with ω = 1 rad/s: amplitudes A (n), times t_2..t_n, and the ratios
# r = ω/ω_design of the zeros and the humps that are not at the design point.


@dataclass(frozen=True)
class _Layout:
    n: int  # impulses
    centre: str  # at r = 1: "hump" (V = V_tol, slope 0), "value" (V = V_tol) or "zero" (V = 0)
    zeros: int  # free zeros (unknown r)
    humps: int  # free humps (unknown r), each V = V_tol with zero slope
    fixed_last: bool = False  # t_n = T_d (Singhose's damped EI), not an unknown


_LAYOUTS = {
    # EI: the hump's maximum V_tol sits at ω_m (∂V/∂ω = 0 there), zeros either side.
    "ei": _Layout(3, "hump", 2, 0),
    # Variant behind Singhose's published damped curve fits (Klipper shaper_defs.py match this
    # system to ~1e-3): t_3 = T_d, V(ω_m) = V_tol, zeros either side, no slope condition.
    "ei_fixed": _Layout(3, "value", 2, 0, fixed_last=True),
    "2hump_ei": _Layout(4, "zero", 2, 2),
    "3hump_ei": _Layout(5, "hump", 4, 2),
}


def _free_times(layout: _Layout) -> int:
    return layout.n - 1 - int(layout.fixed_last)


def _unpack(x: np.ndarray, layout: _Layout, zeta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(amplitudes, times with t_1 = 0, critical ratios) from the unknown vector (ω = 1 units)."""
    n, nt = layout.n, _free_times(layout)
    parts = [[0.0], x[n : n + nt]]
    if layout.fixed_last:
        parts.append([2.0 * math.pi / math.sqrt(1.0 - zeta * zeta)])
    return x[:n], np.concatenate(parts), x[n + nt :]


def _w(a: np.ndarray, t: np.ndarray, r: float, zeta: float) -> tuple[complex, complex]:
    """W(r) = Σ A_i exp(r (t_i − t_n) s) and dW/dr, s = ζ + j√(1 − ζ²): V = |W|."""
    s = complex(zeta, math.sqrt(1.0 - zeta * zeta))
    tau = t - t[-1]
    with np.errstate(over="ignore", invalid="ignore"):
        e = a * np.exp(r * tau * s)
    return complex(e.sum()), complex((e * tau * s).sum())


def _equations(x: np.ndarray, layout: _Layout, zeta: float, vtol: float) -> np.ndarray:
    a, t, r_all = _unpack(x, layout, zeta)
    rz = r_all[: layout.zeros]
    rh = r_all[layout.zeros :]
    out = [a.sum() - 1.0]
    w, dw = _w(a, t, 1.0, zeta)
    if layout.centre == "hump":
        out += [abs(w) - vtol, (np.conj(w) * dw).real]
    elif layout.centre == "value":
        out += [abs(w) - vtol]
    else:
        out += [w.real, w.imag]
    for r in rz:
        w, _ = _w(a, t, float(r), zeta)
        out += [w.real, w.imag]
    for r in rh:
        w, dw = _w(a, t, float(r), zeta)
        out += [abs(w) - vtol, (np.conj(w) * dw).real]
    return np.array(out)


def _undamped_ei(kind: str, vtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Published undamped closed forms, period T = 2π (ω = 1)."""
    v = vtol
    if kind.startswith("ei"):  # Singhose, Seering & Singer 1994
        a = [(1 + v) / 4, (1 - v) / 2, (1 + v) / 4]
    elif kind == "2hump_ei":  # Singhose, Porter, Tuttle & Singer 1997
        x = (v * v * (math.sqrt(1 - v * v) + 1)) ** (1.0 / 3.0)
        a1 = (3 * x * x + 2 * x + 3 * v * v) / (16 * x)
        a = [a1, 0.5 - a1, 0.5 - a1, a1]
    else:  # 3hump_ei, same source
        a1 = (1 + 3 * v + 2 * math.sqrt(2 * v * (v + 1))) / 16
        a2 = (1 - v) / 4
        a = [a1, a2, 1 - 2 * (a1 + a2), a2, a1]
    n = len(a)
    return np.array(a), np.arange(n) * math.pi  # t_i = i·T/2, T = 2π


def _critical_ratios(a: np.ndarray, t: np.ndarray, layout: _Layout) -> tuple[np.ndarray, np.ndarray]:
    """Zeros and humps of the undamped V(r) (local minima / maxima near r = 1), as guesses."""
    r = np.linspace(0.2, 1.8, 32001)
    v = np.abs(np.exp(1j * np.multiply.outer(r, t)) @ a)
    inner = np.arange(1, r.size - 1)
    mins = inner[(v[inner] <= v[inner - 1]) & (v[inner] < v[inner + 1]) & (v[inner] < 1e-3)]
    maxs = inner[(v[inner] >= v[inner - 1]) & (v[inner] > v[inner + 1])]
    zeros = r[mins][np.abs(r[mins] - 1.0) > 1e-3]
    humps = r[maxs][np.abs(r[maxs] - 1.0) > 1e-3]
    zeros = zeros[np.argsort(np.abs(zeros - 1.0))][: layout.zeros]
    humps = humps[np.argsort(np.abs(humps - 1.0))][: layout.humps]
    return np.sort(zeros), np.sort(humps)


def _solve(kind: str, x0: np.ndarray, zeta: float, vtol: float) -> np.ndarray | None:
    from scipy.optimize import root  # heavy: imported where the EI families are solved

    layout = _LAYOUTS[kind]
    with np.errstate(over="ignore", invalid="ignore"):
        sol = root(_equations, x0, args=(layout, zeta, vtol), method="hybr", options={"xtol": 1e-13})
        x = sol.x
        if not np.all(np.isfinite(x)) or not np.all(np.isfinite(_equations(x, layout, zeta, vtol))):
            return None
        if np.max(np.abs(_equations(x, layout, zeta, vtol))) > 1e-10:
            return None
    a, t, r = _unpack(x, layout, zeta)
    if np.any(a <= 0.0) or np.any(np.diff(t) <= 0.0):
        return None
    if np.any(r <= 0.05) or np.any(r >= 5.0) or np.unique(np.round(r, 6)).size != r.size:
        return None
    return x


@functools.lru_cache(maxsize=512)
def _ei_unit(kind: str, zeta: float, vtol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Amplitudes, times (ω = 1 units) and critical ratios of an EI-family shaper."""
    layout = _LAYOUTS[kind]
    a, t = _undamped_ei(kind, vtol)
    zeros, humps = _critical_ratios(a, t, layout)
    if zeros.size != layout.zeros or humps.size != layout.humps:
        raise SloshshaperError(
            f"{kind}: vtol = {vtol:.6g} gives no extra-insensitive shape; use a smaller vtol"
        )
    x = _solve(kind, np.concatenate([a, t[1 : 1 + _free_times(layout)], zeros, humps]), 0.0, vtol)
    if x is None:  # pragma: no cover - the undamped closed form solves its equations
        raise SloshshaperError(f"{kind}: undamped equations not solved for vtol = {vtol:.6g}")
    # Continuation in ζ from the undamped closed form, adaptive steps of ≤ 0.02.
    z_now, step = 0.0, 0.02
    while z_now < zeta:
        z_next = min(zeta, z_now + step)
        nxt = _solve(kind, x, z_next, vtol)
        if nxt is None:
            step /= 2.0
            if step < 1e-4:
                raise SloshshaperError(
                    f"{kind}: the defining equations have no solution beyond zeta = {z_now:.3g} "
                    f"for vtol = {vtol:.6g} (a zero leaves the band or an amplitude turns negative); "
                    f"zeta must be below that, got {zeta:.6g}; a smaller vtol reaches higher zeta"
                )
            continue
        x, z_now, step = nxt, z_next, min(0.02, 1.5 * step)
    a, t, r = _unpack(x, layout, zeta)
    return a.copy(), t, r.copy()


def _check_vtol(vtol: float) -> float:
    """``vtol`` as float if it lies in :data:`VTOL_RANGE`, else raise in the user's terms."""
    v = check_finite("vtol", vtol)
    if not VTOL_RANGE[0] <= v < VTOL_RANGE[1]:
        hint = "; for less vibration use zvd or zvdd (their vtol -> 0 limits)" if v < VTOL_RANGE[0] else ""
        raise SloshshaperError(
            f"vtol must be in [{VTOL_RANGE[0]:g}, {VTOL_RANGE[1]:g}) for the EI families, got {v:.6g}{hint}"
        )
    return v


def _ei_family(kind: str, freq_hz: float, zeta: float, vtol: float) -> Shaper:
    f, z = check_design_mode(freq_hz, zeta)
    v = _check_vtol(vtol)
    a, t, _ = _ei_unit(kind, z, v)
    return Shaper(a / a.sum(), t / (2.0 * math.pi * f), name=kind)


def ei(freq_hz: float, zeta: float, vtol: float = DEFAULT_VTOL, *, fixed_duration: bool = False) -> Shaper:
    """Extra-insensitive shaper (Singhose, Seering & Singer 1994), three impulses, any V_tol, damped.

    Defining equations (ω_m = 2πf, V of thesis eq. 1-5 at the mode's ζ): Σ A = 1;
    V(ω_m) = V_tol with ∂V/∂ω(ω_m) = 0 (the hump between the zeros peaks at the design
    point, so V ≤ V_tol on the whole band between them); V = 0 at one frequency below
    and one above ω_m. Undamped this is the published closed form
    ``A = [(1+V)/4, (1−V)/2, (1+V)/4]``, ``t = [0, T/2, T]``; damped it is solved
    numerically (module docstring).

    ``fixed_duration=True`` gives the variant behind Singhose's published damped curve
    fits (those in Klipper's ``shaper_defs.py``): ``t_3 = T_d`` instead of the zero-slope
    condition; it matches the fits to ~1e-3 (times ~2e-4). Its hump peaks slightly below ω_m and
    slightly above V_tol (5.07 % for V_tol = 5 %, ζ = 0.1), which splits the V ≤ V_tol
    band in two, so its :func:`~sloshshaper.shapers.insensitivity` at V_tol collapses.
    The two agree for ζ = 0 and differ by < 0.5 % of T_d in the times for ζ ≤ 0.1.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    vtol : float
        Tolerated residual vibration V_tol at the design point, fraction of unshaped, in (0, 0.5).
    fixed_duration : bool
        Fix the last impulse at T_d (Singhose's curve-fit variant) instead of the zero-slope condition.

    Returns
    -------
    Shaper
        Three impulses, named ``"ei"``.

    Raises
    ------
    SloshshaperError
        If the design mode or ``vtol`` is out of range, or the damped equations have no solution.

    Examples
    --------
    >>> ei(1.0, 0.0, 0.05).amplitudes.round(4).tolist()
    [0.2625, 0.475, 0.2625]
    """
    kind = "ei_fixed" if fixed_duration else "ei"
    return _ei_family(kind, freq_hz, zeta, vtol).named("ei")


def ei2hump(freq_hz: float, zeta: float, vtol: float = DEFAULT_VTOL) -> Shaper:
    """Two-hump EI shaper (Singhose, Porter, Tuttle & Singer 1997), four impulses, damped.

    Defining equations: Σ A = 1; V = 0 at ω_m and at one frequency on each side; V = V_tol
    with ∂V/∂ω = 0 at the two humps in between. Undamped closed form:
    ``X = (V²(√(1−V²) + 1))^{1/3}``, ``A_1 = A_4 = (3X² + 2X + 3V²)/(16X)``,
    ``A_2 = A_3 = ½ − A_1``, ``t = [0, ½, 1, 3/2]·T``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    vtol : float
        Tolerated residual vibration V_tol at the design point, fraction of unshaped, in (0, 0.5).

    Returns
    -------
    Shaper
        Four impulses, named ``"2hump_ei"``.

    Raises
    ------
    SloshshaperError
        If the design mode or ``vtol`` is out of range, or the damped equations have no solution.

    Examples
    --------
    >>> ei2hump(1.0, 0.0, 0.05).amplitudes.round(4).tolist()
    [0.1598, 0.3402, 0.3402, 0.1598]
    >>> round(float(ei2hump(1.0, 0.02).duration), 4)  # damped: solved numerically
    1.4972
    """
    return _ei_family("2hump_ei", freq_hz, zeta, vtol)


def ei3hump(freq_hz: float, zeta: float, vtol: float = DEFAULT_VTOL) -> Shaper:
    """Three-hump EI shaper (Singhose, Porter, Tuttle & Singer 1997), five impulses, damped.

    Defining equations: Σ A = 1; V = V_tol with ∂V/∂ω = 0 at ω_m and at two more humps;
    V = 0 at the four frequencies between/around them. Undamped closed form:
    ``A_1 = A_5 = (1 + 3V + 2√(2V(V+1)))/16``, ``A_2 = A_4 = (1−V)/4``,
    ``A_3 = 1 − 2(A_1 + A_2)``, ``t = [0, ½, 1, 3/2, 2]·T``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    vtol : float
        Tolerated residual vibration V_tol at the design point, fraction of unshaped, in (0, 0.5).

    Returns
    -------
    Shaper
        Five impulses, named ``"3hump_ei"``.

    Raises
    ------
    SloshshaperError
        If the design mode or ``vtol`` is out of range, or the damped equations have no solution.

    Examples
    --------
    >>> ei3hump(1.0, 0.0, 0.05).amplitudes.round(4).tolist()
    [0.1124, 0.2375, 0.3002, 0.2375, 0.1124]
    """
    return _ei_family("3hump_ei", freq_hz, zeta, vtol)


def ei_critical_frequencies(kind: str, freq_hz: float, zeta: float, vtol: float = DEFAULT_VTOL) -> np.ndarray:
    """The solved zero and hump frequencies (Hz) of an EI-family shaper, zeros first (for tests/plots).

    Parameters
    ----------
    kind : str
        ``"ei"``, ``"ei_fixed"``, ``"2hump_ei"`` or ``"3hump_ei"``.
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    vtol : float
        Tolerated residual vibration V_tol at the design point, fraction of unshaped, in (0, 0.5).

    Returns
    -------
    ndarray
        Frequencies, Hz: the zeros of V, then the humps.

    Raises
    ------
    SloshshaperError
        If ``kind`` is unknown, or the design mode or ``vtol`` is out of range.
    """
    f, z = check_design_mode(freq_hz, zeta)
    if kind not in _LAYOUTS:
        raise SloshshaperError(f"kind must be one of {sorted(_LAYOUTS)}, got {kind!r}")
    _, _, r = _ei_unit(kind, z, _check_vtol(vtol))
    return r * f


@functools.lru_cache(maxsize=512)
def _um_zv_unit(zeta: float) -> np.ndarray:
    from scipy.optimize import root

    s = complex(zeta, math.sqrt(1.0 - zeta * zeta))

    def eqs(x: np.ndarray) -> list[float]:
        w = 1.0 - np.exp(x[0] * s) + np.exp(x[1] * s)
        return [w.real, w.imag]

    x = np.array([math.pi / 3, 2 * math.pi / 3])  # undamped: t = [0, T/6, T/3], T = 2π
    for zk in np.linspace(0.0, zeta, max(1, math.ceil(zeta / 0.02)) + 1):
        s = complex(zk, math.sqrt(1.0 - zk * zk))
        sol = root(eqs, x, method="hybr", options={"xtol": 1e-14})
        if max(abs(v) for v in eqs(sol.x)) > 1e-11 or not 0.0 < sol.x[0] < sol.x[1]:
            raise SloshshaperError(f"um_zv: no solution at zeta = {zk:.4g}; try a smaller zeta")
        x = sol.x
    return x


def um_zv(freq_hz: float, zeta: float) -> Shaper:
    """Unity-magnitude negative ZV shaper (Singhose, Singer & Seering 1997): ``A = [1, −1, 1]``.

    Times from V(ω_m, ζ) = 0 with the amplitudes fixed (two equations, two unknowns);
    undamped ``t = [0, T/6, T/3]`` (T = 1/f), i.e. one third of a period: the fastest
    shaper here, at the price of a command that overshoots (needs the actuator headroom)
    and of high sensitivity. Built with ``allow_negative=True``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        ``A = [1, −1, 1]``, named ``"um_zv"``, ``allow_negative=True``.

    Raises
    ------
    SloshshaperError
        If ``freq_hz`` or ``zeta`` is outside its range, or the times cannot be solved at this ζ.

    Examples
    --------
    >>> um_zv(1.0, 0.0).times_s.round(6).tolist()
    [0.0, 0.166667, 0.333333]
    """
    f, z = check_design_mode(freq_hz, zeta)
    x = _um_zv_unit(z)
    times = np.concatenate([[0.0], x]) / (2.0 * math.pi * f)
    return Shaper([1.0, -1.0, 1.0], times, allow_negative=True, name="um_zv")
