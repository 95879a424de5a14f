"""Reference path: the same hybrid equations integrated by scipy's adaptive ``solve_ivp``.

Slow and independent of the compiled engine (no matrix exponentials, no fixed step):
the smooth pieces are integrated by an adaptive Runge–Kutta method, every switch
(friction sign, stick/breakaway, saturation boundary, command step) is a located
terminal event or a break point, and the same transition rules are applied there
(:mod:`sloshshaper.simulate.engine`: stick when |ẋ| < v_stick and |C1·V − Σc_nη_n| < μ_s·N,
with the velocity reset felt by the modes as η̇_n −= Γ_n ẋ). The dense output is sampled
on the engine's grid and the metrics are computed with :mod:`sloshshaper.simulate.metrics`.
Used to validate the engine and as the per-move baseline of ``bench/simulate.py``.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.rig.rig import Rig
from sloshshaper.simulate import metrics
from sloshshaper.simulate.result import SimResult
from sloshshaper.simulate.system import CoupledSystem

__all__ = ["simulate_reference"]


def simulate_reference(
    rig: Rig,
    shaper: object | None = None,
    *,
    duration_s: float = 6.0,
    dt_s: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    method: str = "DOP853",
    modes: SloshModes | None = None,
    kp: float | None = None,
) -> SimResult:
    """Closed-loop move of ``rig`` (continuous controller) by ``solve_ivp``; see the module docstring.

    The shaper's impulse times are rounded to ``rig.command.time_resolution_s`` like the
    engine does; the results are sampled on the engine's grid (``dt_s``).
    """
    from sloshshaper.simulate.simulator import _check_fits, _nsteps, _shaper_arrays, choose_step

    if rig.controller.sample_period_s is not None:
        raise SloshshaperError("simulate_reference covers the continuous controller only")
    m = rig.modes() if modes is None else modes
    h = choose_step(rig, m, dt_s)
    nsteps = _nsteps(duration_s, h)
    t_f = nsteps * h
    sys_ = CoupledSystem.from_rig(rig, m, kp=kp)
    X = rig.command.distance_m
    if shaper is None:
        amp, tim = np.array([1.0]), np.array([0.0])
    else:
        amp, tim = _shaper_arrays(shaper)
    res = rig.command.time_resolution_s
    tim = np.rint(tim / res) * res
    _check_fits(float(tim.max()), nsteps, h, duration_s)
    order = np.argsort(tim, kind="stable")
    amp, tim = amp[order], tim[order]
    steps_t = tim
    steps_v = np.cumsum(amp) * X

    n = sys_.n
    c1, c2, mass, kp_, vs = sys_.c1, sys_.c2, sys_.mass_kg, sys_.kp, sys_.v_sat
    fc, fs, vst = sys_.f_coulomb, sys_.f_static, sys_.v_stick
    om, ze, ga, co = sys_.omega, sys_.zeta, sys_.gamma, sys_.coef
    fric = sys_.friction_enabled

    def xd(t: float) -> float:
        k = np.searchsorted(steps_t, t + 1e-12, side="right") - 1
        return float(steps_v[k]) if k >= 0 else 0.0

    def volt(t: float, y: np.ndarray) -> float:
        return float(np.clip(kp_ * (xd(t) - y[0]), -vs, vs))

    def hold(t: float, y: np.ndarray) -> float:
        return c1 * volt(t, y) - float(co @ y[2:2 + n])

    def sat_state(t: float, y: np.ndarray) -> int:
        e = kp_ * (xd(t) - y[0])
        return 1 if e > vs else (-1 if e < -vs else 0)

    state = {"stuck": False, "sigma": 0, "sat": 0}

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        dy = np.empty_like(y)
        eta = y[2:2 + n]
        etad = y[2 + n:]
        if state["stuck"]:
            a = 0.0
            dy[0] = 0.0
        else:
            a = (c1 * volt(t, y) - c2 * y[1] - state["sigma"] * fc - float(co @ eta)) / mass
            dy[0] = y[1]
        dy[1] = a
        dy[2:2 + n] = etad
        dy[2 + n:] = -om**2 * eta - 2.0 * ze * om * etad + ga * a
        return dy

    def make_events() -> list:
        evs = []
        if state["stuck"]:
            def brk(t, y):
                return abs(hold(t, y)) - fs
            brk.terminal, brk.direction = True, 1
            evs.append(brk)
            return evs
        if fric:
            def vzero(t, y):
                return y[1]
            vzero.terminal, vzero.direction = True, -state["sigma"] if state["sigma"] else 0
            def stick(t, y):
                return max(abs(y[1]) - vst, (abs(hold(t, y)) - fs) * 1e-3)
            stick.terminal, stick.direction = True, -1
            evs += [vzero, stick]
        if np.isfinite(vs):
            def sat_hi(t, y):
                return kp_ * (xd(t) - y[0]) - vs
            def sat_lo(t, y):
                return kp_ * (xd(t) - y[0]) + vs
            s = state["sat"]
            sat_hi.terminal = sat_lo.terminal = True
            if s == 0:
                sat_hi.direction, sat_lo.direction = 1, -1
                evs += [sat_hi, sat_lo]
            elif s == 1:
                sat_hi.direction = -1
                evs.append(sat_hi)
            else:
                sat_lo.direction = 1
                evs.append(sat_lo)
        return evs

    def switch(t: float, y: np.ndarray, hits: frozenset = frozenset()) -> np.ndarray:
        vzero_hit, brk_hit, stick_hit = "vzero" in hits, "brk" in hits, "stick" in hits
        y = y.copy()
        if vzero_hit:
            y[1] = 0.0  # the located root of ẋ
        f = hold(t, y)
        if state["stuck"]:
            if abs(f) > fs or brk_hit:
                state["stuck"], state["sigma"] = False, (1 if f > 0 else -1)
        elif fric:
            v = y[1]
            crossed = state["sigma"] != 0 and (vzero_hit or v * state["sigma"] < 0.0)
            if stick_hit or (abs(f) <= fs and (abs(v) <= vst or crossed)):
                y[2 + n:] -= ga * v
                y[1] = 0.0
                state["stuck"] = True
            elif crossed:
                state["sigma"] = -state["sigma"]
            elif state["sigma"] == 0:
                state["sigma"] = 1 if f > 0 else -1
        if "sat_hi" in hits:
            state["sat"] = 1 if state["sat"] == 0 else 0
        elif "sat_lo" in hits:
            state["sat"] = -1 if state["sat"] == 0 else 0
        else:
            state["sat"] = sat_state(t, y)
        return y

    from scipy.integrate import solve_ivp  # here, not at import: scipy.integrate costs start-up time

    t_grid = np.arange(nsteps + 1) * h
    y = np.zeros(2 + 2 * n)
    pieces: list[tuple[float, float, object]] = []
    t = 0.0
    breaks = sorted({float(b) for b in steps_t if 0.0 < b < t_f} | {t_f})
    y = switch(0.0, y)
    if fric and not state["stuck"] and state["sigma"] == 0:
        f0 = hold(0.0, y)
        state["sigma"] = 1 if f0 > 0 else -1
    events_count = 0
    while t < t_f - 1e-12:
        t_end = next(b for b in breaks if b > t + 1e-12)
        evs = make_events()
        sol = solve_ivp(rhs, (t, t_end), y, method=method, rtol=rtol, atol=atol, events=evs,
                        dense_output=True, max_step=max(h, 0.05))
        if sol.status < 0:
            raise SloshshaperError(f"reference integration failed at t = {t:.6g} s: {sol.message}")
        t_stop = float(sol.t[-1])
        was_stuck = state["stuck"]
        pieces.append((t, t_stop, sol.sol, was_stuck))
        y = sol.y[:, -1].copy()
        if state["stuck"]:
            y[1] = 0.0
        if sol.status == 1:
            events_count += 1
            if events_count > 100000:
                raise SloshshaperError("reference integration: too many switching events")
        if t_stop <= t + 1e-15 and sol.status == 1:
            # an event at the very start: advance a hair to leave it
            t_stop = t + 1e-12
        t = t_stop
        hits = frozenset(
            e.__name__ for e, te in zip(evs, sol.t_events or [], strict=True) if sol.status == 1 and len(te)
        )
        y = switch(t, y, hits)

    ys = np.zeros((t_grid.size, 2 + 2 * n))
    j = 0
    for k, tk in enumerate(t_grid):
        while j + 1 < len(pieces) and tk >= pieces[j + 1][0]:
            j += 1
        a, b, fn, stuck = pieces[j]
        ys[k] = fn(min(max(tk, a), b))
        if stuck:
            ys[k, 1] = 0.0
    x = ys[:, 0]
    v = ys[:, 1]
    eta = ys[:, 2:2 + n]
    wall = eta.sum(axis=1)
    nodes = eta @ sys_.shapes
    xcmd = np.array([xd(tk) for tk in t_grid])
    volt_s = np.clip(kp_ * (xcmd - x), -vs, vs)
    ts = metrics.settling_time(t_grid, x, X)
    resid = metrics.residual_slosh(wall, x, X)
    peak = metrics.peak_slosh(nodes, wall, resid)
    fb = rig.tank.freeboard
    sat_time = float(np.count_nonzero(np.abs(kp_ * (xcmd - x))[:-1] > vs) * h)
    return SimResult(
        t=t_grid, x=x, v=v, x_cmd=xcmd, voltage=volt_s, wall_elevation=wall, node_elevation=nodes,
        surface_x=m.surface_x, settling_time_s=ts, residual_slosh_m=resid, peak_slosh_m=peak,
        final_position_m=float(x[-1]), final_error_m=float(x[-1] - X), freeboard_margin_m=fb - peak,
        spill=bool(peak >= fb), settled=metrics.is_settled(
            ts, t_f, float(v[-1]), metrics.rest_speed(rig.friction.stick_velocity_m_per_s),
            stuck=bool(state["stuck"]),
        ), saturation_time_s=sat_time,
        mode="closed-loop", dt_s=h, distance_m=X, impulse_times_s=tim, impulse_amplitudes=amp,
        switching_events=events_count, extra={"rtol": rtol, "atol": atol, "method": method},
    )
