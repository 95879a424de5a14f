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

from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.rig.rig import Rig
from sloshshaper.simulate import metrics
from sloshshaper.simulate.grid import check_fits, choose_step, hold_to_grid, n_steps, shaper_arrays
from sloshshaper.simulate.reference_events import sliding_events, sliding_switch, stuck_events
from sloshshaper.simulate.result import SimResult
from sloshshaper.simulate.system import CoupledSystem

if TYPE_CHECKING:
    from collections.abc import Callable

    from sloshshaper.shapers.shaper import Shaper

__all__ = ["simulate_reference"]


class _HybridModel:
    """The closed-loop equations of one move with its regime flags (stuck, friction sign, saturation).

    ``steps_t`` / ``steps_v``: the command x_d is ``steps_v[k]`` from ``steps_t[k]`` on.
    """

    def __init__(self, sys_: CoupledSystem, steps_t: np.ndarray, steps_v: np.ndarray) -> None:
        self.n = sys_.n
        self.c1, self.c2, self.mass, self.kp, self.vs = sys_.c1, sys_.c2, sys_.mass_kg, sys_.kp, sys_.v_sat
        self.fc, self.fs, self.vst = sys_.f_coulomb, sys_.f_static, sys_.v_stick
        self.om, self.ze, self.ga, self.co = sys_.omega, sys_.zeta, sys_.gamma, sys_.coef
        self.fric = sys_.friction_enabled
        self.damp_cart = sys_.damping_on_cart
        self.steps_t, self.steps_v = steps_t, steps_v
        self.stuck, self.sigma, self.sat = False, 0, 0
        self.broke = False  # the last switch was a breakaway

    @property
    def regime(self) -> tuple[bool, int, int]:
        """The regime flags (stuck, friction sign, saturation)."""
        return self.stuck, self.sigma, self.sat

    def xd(self, t: float) -> float:
        k = np.searchsorted(self.steps_t, t + 1e-12, side="right") - 1
        return float(self.steps_v[k]) if k >= 0 else 0.0

    def volt(self, t: float, y: np.ndarray) -> float:
        return float(np.clip(self.kp * (self.xd(t) - y[0]), -self.vs, self.vs))

    def hold(self, t: float, y: np.ndarray) -> float:
        """Force the static friction must hold at ẋ = 0: C1·V − Σ (c_n η_n + d_n η̇_n), N."""
        return self.c1 * self.volt(t, y) - self.slosh_force(y)

    def slosh_force(self, y: np.ndarray) -> float:
        """The sloshing liquid's force on the cart: Σ c_n η_n + d_n η̇_n with d_n = 2ζ_n c_n/ω_n, N."""
        n = self.n
        d = self.co * 2.0 * self.ze / self.om if self.damp_cart else np.zeros(n)
        return float(self.co @ y[2:2 + n] + d @ y[2 + n:2 + 2 * n])

    def sat_state(self, t: float, y: np.ndarray) -> int:
        e = self.kp * (self.xd(t) - y[0])
        return 1 if e > self.vs else (-1 if e < -self.vs else 0)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        n, om, ze = self.n, self.om, self.ze
        dy = np.empty_like(y)
        eta = y[2:2 + n]
        etad = y[2 + n:]
        if self.stuck:
            a = 0.0
            dy[0] = 0.0
        else:
            force = self.c1 * self.volt(t, y) - self.c2 * y[1] - self.sigma * self.fc - self.slosh_force(y)
            a = force / self.mass
            dy[0] = y[1]
        dy[1] = a
        dy[2:2 + n] = etad
        dy[2 + n:] = -om**2 * eta - 2.0 * ze * om * etad + self.ga * a
        return dy

    def events(self, t0: float) -> list[Callable[[float, np.ndarray], float]]:
        """The terminal events that end the current regime (solve_ivp's, named for :meth:`switch`) in the
        piece starting at ``t0``, s."""
        hold, fs, kp, vs, xd = self.hold, self.fs, self.kp, self.vs, self.xd
        if self.stuck:
            return stuck_events(t0, fs, hold)
        evs = sliding_events(t0, self.sigma, self.vst, fs, hold, self.broke) if self.fric else []
        if np.isfinite(vs):
            def sat_hi(t, y):
                return kp * (xd(t) - y[0]) - vs

            def sat_lo(t, y):
                return kp * (xd(t) - y[0]) + vs
            sat_hi.terminal = sat_lo.terminal = True
            if self.sat == 0:
                sat_hi.direction, sat_lo.direction = 1, -1
                evs += [sat_hi, sat_lo]
            elif self.sat == 1:
                sat_hi.direction = -1
                evs.append(sat_hi)
            else:
                sat_lo.direction = 1
                evs.append(sat_lo)
        return evs

    def switch(self, t: float, y: np.ndarray, hits: frozenset = frozenset()) -> np.ndarray:
        """Apply the regime transitions at (t, y) after the events ``hits``; the (reset) state."""
        n, fs = self.n, self.fs
        y = y.copy()
        if "vzero" in hits:
            y[1] = 0.0  # the located root of ẋ
        f = self.hold(t, y)
        self.broke = False
        if self.stuck:
            if abs(f) > fs or "brk" in hits:
                self.stuck, self.sigma, self.broke = False, (1 if f > 0 else -1), True
        elif self.fric:
            v = y[1]
            stick, self.sigma = sliding_switch(hits, f, v, self.sigma, self.vst, fs)
            if stick:
                y[2 + n:] -= self.ga * v
                y[1] = 0.0
                self.stuck = True
        if "sat_hi" in hits:
            self.sat = 1 if self.sat == 0 else 0
        elif "sat_lo" in hits:
            self.sat = -1 if self.sat == 0 else 0
        else:
            self.sat = self.sat_state(t, y)
        return y


#: |a − limit| ≤ this × limit is "at the limit" (as :meth:`_ServoModel._force_clamp`'s ``near``)
_AT_LIMIT = 1e-9


class _ServoModel:
    """The servo cascade of :mod:`sloshshaper.rig.axis` with its regime flags, for ``solve_ivp``.

    State ``[x, ẋ, η_1..η_n, η̇_1..η̇_n, z]``. The command is ``steps`` (x_d = ``steps_v[k]`` from
    ``steps_t[k]`` on; no feed-forward) or grid ``samples`` (linear between the points t_k = k·h; the
    acceleration feed-forward the held second difference a_k = (ċ_k − ċ_{k−1})/h, the velocity
    feed-forward its ramp ċ_{k−1} + a_k·(t − t_k), as the engine). Flags: stuck, friction sign σ,
    velocity clamp ``vsat``, force clamp ``fsat`` (integrator frozen); the transitions are the
    engine's (stick when |ẋ| < v_stick and |F − F_slosh| < F_c).
    """

    def __init__(self, sys_: CoupledSystem, steps_t: np.ndarray, steps_v: np.ndarray,
                 samples: np.ndarray | None, h: float) -> None:
        self.n = sys_.n
        self.dim = 3 + 2 * self.n
        self.s = sys_
        self.fc, self.fs, self.vst = sys_.f_coulomb, sys_.f_static, sys_.v_stick
        self.fric = sys_.friction_enabled
        self.dcoef = sys_.coef * 2.0 * sys_.zeta / sys_.omega if sys_.damping_on_cart else 0.0 * sys_.coef
        self.steps_t, self.steps_v, self.h = steps_t, steps_v, h
        self.samples = samples
        if samples is not None:
            slope = np.append(np.diff(samples) / h, 0.0)
            self.slope = slope
            self.ramp = np.diff(np.concatenate([[0.0], slope])) / h  # a_k, m/s²
            change = np.flatnonzero((np.diff(slope) != 0.0) | (np.diff(self.ramp) != 0.0)) + 1
            self.breaks = change * h
        else:
            self.breaks = steps_t
        self.stuck, self.sigma, self.vsat, self.fsat = False, 0, 0, 0
        self.broke = False  # the last switch was a breakaway
        self.piece = (0.0, 0.0, 0.0, 0.0, 0.0)  # t_k, c_k, slope ċ_k, ċ_{k−1}, a_k of the current piece
        self.begin_piece(0.0)

    @property
    def regime(self) -> tuple[bool, int, int, int]:
        """The regime flags (stuck, friction sign, velocity clamp, force clamp)."""
        return self.stuck, self.sigma, self.vsat, self.fsat

    def begin_piece(self, t: float) -> None:
        """Fix the command's piece that starts at t (one grid step of samples, or one step value)."""
        if self.samples is None:
            k = np.searchsorted(self.steps_t, t + 1e-12, side="right") - 1
            self.piece = (t, float(self.steps_v[k]) if k >= 0 else 0.0, 0.0, 0.0, 0.0)
        else:
            k = min(int(np.floor(t / self.h + 1e-9)), self.samples.size - 1)
            prev = float(self.slope[k - 1]) if k > 0 else 0.0
            self.piece = (k * self.h, float(self.samples[k]), float(self.slope[k]), prev, float(self.ramp[k]))

    def cmd(self, t: float) -> tuple[float, float, float, float]:
        """(c, ċ, a_k, v_ff) at t: the command, its slope, the ramp rate, the velocity feed-forward."""
        tk, ck, sk, prev, ak = self.piece
        return ck + sk * (t - tk), sk, ak, prev + ak * (t - tk)

    def dvref(self, t: float, y: np.ndarray) -> float:
        """dv_ref/dt with the velocity reference free: K_v(ċ − ẋ) + k_fv·a_k."""
        _, cd, ak, _ = self.cmd(t)
        return self.s.kv * (cd - y[1]) + self.s.kfv * ak

    def uref(self, t: float, y: np.ndarray) -> float:
        c, _, _, vff = self.cmd(t)
        return self.s.kv * (c - y[0]) + self.s.kfv * vff

    def vref(self, t: float, y: np.ndarray, vsat: int) -> float:
        return vsat * self.s.v_max if vsat else self.uref(t, y)

    def acmd(self, t: float, y: np.ndarray, vsat: int, v: float | None = None) -> float:
        s = self.s
        v = y[1] if v is None else v
        return s.kpv * (self.vref(t, y, vsat) - v) + s.kiv * y[-1] + s.kfa * self.cmd(t)[2]

    def states(self, t: float, y: np.ndarray, v: float | None = None) -> tuple[int, int]:
        u, vm, am = self.uref(t, y), self.s.v_max, self.s.a_max
        vs = 1 if u > vm else (-1 if u < -vm else 0)
        a = self.acmd(t, y, vs, v)
        return vs, (1 if a > am else (-1 if a < -am else 0))

    def slosh_force(self, y: np.ndarray) -> float:
        n = self.n
        return float(self.s.coef @ y[2:2 + n] + self.dcoef @ y[2 + n:2 + 2 * n])

    def hold(self, t: float, y: np.ndarray) -> float:
        """The force the static friction must hold once stuck, N: drive force minus slosh force at the
        state the stick leaves (ẋ = 0, η̇_n − Γ_n ẋ), as the engine's ``_servo_hold``."""
        vs, fl = self.states(t, y, 0.0)
        a = fl * self.s.a_max if fl else self.acmd(t, y, vs, 0.0)
        rest = y.copy()
        rest[2 + self.n:2 + 2 * self.n] -= self.s.gamma * y[1]
        return self.s.m_load * a - self.slosh_force(rest)

    def rates(self, t: float, y: np.ndarray, sgn: int) -> tuple[float, float]:
        """(da_cmd/dt, integrator frozen, force clamped at sgn·M_load·a_max; K_I·(v_ref − ẋ))."""
        s = self.s
        f = sgn * s.m_load * s.a_max - s.c2 * y[1] - self.sigma * self.fc - self.slosh_force(y)
        acc = f / s.mass_kg
        dvref = 0.0 if self.vsat else self.dvref(t, y)
        return s.kpv * (dvref - acc), s.kiv * (self.vref(t, y, self.vsat) - y[1])

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        s, n = self.s, self.n
        dy = np.zeros_like(y)
        eta, etad = y[2:2 + n], y[2 + n:2 + 2 * n]
        vref = self.vref(t, y, self.vsat)
        slide = abs(self.fsat) == 2
        clamp = self.fsat // 2 if slide else self.fsat
        dz = 0.0 if clamp else vref - (0.0 if self.stuck else y[1])
        if self.stuck:
            a = 0.0
        else:
            force = s.m_load * (clamp * s.a_max if clamp else self.acmd(t, y, self.vsat))
            a = (force - s.c2 * y[1] - self.sigma * self.fc - self.slosh_force(y)) / s.mass_kg
            dy[0] = y[1]
            if slide:  # on the clamp: ż keeps a_cmd constant (system.py, SERVO_SLIDE)
                dvref = 0.0 if self.vsat else self.dvref(t, y)
                dz = s.kpv / s.kiv * (a - dvref)
        dy[1] = a
        dy[2:2 + n] = etad
        dy[2 + n:2 + 2 * n] = -s.omega**2 * eta - 2.0 * s.zeta * s.omega * etad + s.gamma * a
        dy[-1] = dz
        return dy

    def _limit_events(self, t0: float) -> list[Callable[[float, np.ndarray], float]]:
        vm, am, evs = self.s.v_max, self.s.a_max, []
        if abs(self.fsat) == 2:
            sgn = self.fsat // 2

            def sl_hold(t, y):
                return sgn * self.rates(t, y, sgn)[0]

            def sl_rel(t, y):
                return sgn * sum(self.rates(t, y, sgn))
            sl_hold.terminal = sl_rel.terminal = True
            sl_hold.direction, sl_rel.direction = 1, -1
            evs += [sl_hold, sl_rel]
        for name, fn, lim, state in (("v", lambda t, y: self.uref(t, y), vm, self.vsat),
                                     ("f", lambda t, y: self.acmd(t, y, self.vsat), am, self.fsat)):
            if name == "f" and abs(state) == 2:
                continue
            # Held on a clamp, the release is a crossing back from the clamp's side. A piece that
            # starts at the clamp's own entry event starts at the limit, so rounding may put the
            # first value on the far side (-1e-17) and solve_ivp, which compares the signs at step
            # ends, would miss a release inside the first step (found: a 4.5 ms excursion above
            # a_max missed after a 1e-15 change of the modes). At the piece start a value within
            # rounding of the limit (_AT_LIMIT, the clamp rule's own tolerance) is taken on the
            # clamp's side, where the entry event left it; a value clearly past it is kept (the
            # clamp is then held by the sliding rule's wider tolerance, and its release is real).
            def hi(t, y, fn=fn, lim=lim, held=state == 1, t0=t0):
                g = fn(t, y) - lim
                return max(g, 0.0) if held and t == t0 and abs(g) <= _AT_LIMIT * lim else g

            def lo(t, y, fn=fn, lim=lim, held=state == -1, t0=t0):
                g = fn(t, y) + lim
                return min(g, 0.0) if held and t == t0 and abs(g) <= _AT_LIMIT * lim else g
            hi.__name__, lo.__name__ = f"{name}_hi", f"{name}_lo"
            hi.terminal = lo.terminal = True
            if state == 0:
                hi.direction, lo.direction = 1, -1
                evs += [hi, lo]
            elif state == 1:
                hi.direction = -1
                evs.append(hi)
            else:
                lo.direction = 1
                evs.append(lo)
        return evs

    def events(self, t0: float) -> list[Callable[[float, np.ndarray], float]]:
        """The terminal events that end the current regime (friction, then the two clamps) of the piece
        starting at ``t0``, s."""
        hold, fs = self.hold, self.fs
        evs = []
        if self.stuck:
            evs = stuck_events(t0, fs, hold)
        elif self.fric:
            evs = sliding_events(t0, self.sigma, self.vst, fs, hold, self.broke)
        return evs + self._limit_events(t0)

    def switch(self, t: float, y: np.ndarray, hits: frozenset = frozenset()) -> np.ndarray:
        """Apply the regime transitions at (t, y) after the events ``hits``; the (reset) state."""
        n, fs = self.n, self.fs
        y = y.copy()
        if "vzero" in hits:
            y[1] = 0.0
        f = self.hold(t, y)
        self.broke = False
        if self.stuck:
            if abs(f) > fs or "brk" in hits:
                self.stuck, self.sigma, self.broke = False, (1 if f > 0 else -1), True
        elif self.fric:
            v = y[1]
            stick, self.sigma = sliding_switch(hits, f, v, self.sigma, self.vst, fs)
            if stick:
                y[2 + n:2 + 2 * n] -= self.s.gamma * v
                y[1] = 0.0
                self.stuck = True
        vs, _ = self.states(t, y)
        self.vsat = (1 if self.vsat == 0 else 0) if "v_hi" in hits else (
            (-1 if self.vsat == 0 else 0) if "v_lo" in hits else vs)
        self.fsat = self._force_clamp(t, y, hits)
        return y

    def _force_clamp(self, t: float, y: np.ndarray, hits: frozenset) -> int:
        """The force clamp after the events ``hits``: ±1 held, ±2 sliding, 0 free (the engine's rule)."""
        a, am, prev = self.acmd(t, y, self.vsat), self.s.a_max, self.fsat
        if "sl_hold" in hits:
            return prev // 2
        if "sl_rel" in hits:
            return 0
        state = 1 if a > am else (-1 if a < -am else 0)
        if "f_hi" in hits or "f_lo" in hits:
            near, sgn = True, (1 if "f_hi" in hits else -1)
        else:
            sgn = prev // 2 if abs(prev) == 2 else (prev if prev else state)
            near = sgn != 0 and abs(a - sgn * am) <= 1e-9 * am
            if abs(prev) == 2 and not near:
                near = abs(a - sgn * am) <= 1e-6 * am  # sliding keeps a_cmd on the clamp up to the tolerances
        if self.stuck or sgn == 0 or not near:
            return state
        rf, ri = self.rates(t, y, sgn)
        if sgn * rf >= 0.0:
            return sgn
        if sgn * (rf + ri) <= 0.0:
            return 0
        return 2 * sgn


def _integrate(
    model: _HybridModel, t_f: float, h: float, rtol: float, atol: float, method: str
) -> tuple[list[tuple[float, float, object, bool]], int]:
    """Integrate from rest to ``t_f`` piece by piece; (pieces (t0, t1, dense, stuck), events)."""
    from scipy.integrate import solve_ivp  # here, not at import: scipy.integrate costs start-up time

    y = np.zeros(getattr(model, "dim", 2 + 2 * model.n))
    pieces: list[tuple[float, float, object, bool]] = []
    t = 0.0
    breaks = sorted({float(b) for b in getattr(model, "breaks", model.steps_t) if 0.0 < b < t_f} | {t_f})
    begin = getattr(model, "begin_piece", None)
    y = model.switch(0.0, y)
    if model.fric and not model.stuck and model.sigma == 0:
        f0 = model.hold(0.0, y)
        model.sigma = 1 if f0 > 0 else -1
    events_count = 0  # the events that changed the regime, as the engine counts them
    ended = 0  # the pieces an event ended (a stick test's event may leave the regime as it was)
    while t < t_f - 1e-12:
        t_end = next(b for b in breaks if b > t + 1e-12)
        if begin is not None:
            begin(t)
        evs = model.events(t)
        sol = solve_ivp(model.rhs, (t, t_end), y, method=method, rtol=rtol, atol=atol, events=evs,
                        dense_output=True, max_step=max(h, 0.05))
        if sol.status < 0:
            raise SloshshaperError(f"reference integration failed at t = {t:.6g} s: {sol.message}")
        t_stop = float(sol.t[-1])
        pieces.append((t, t_stop, sol.sol, model.stuck))
        y = sol.y[:, -1].copy()
        if model.stuck:
            y[1] = 0.0
        if sol.status == 1:
            ended += 1
            if ended > 100000:
                raise SloshshaperError("reference integration: too many switching events")
        if t_stop <= t + 1e-15 and sol.status == 1:
            # an event at the very start: advance a hair to leave it
            t_stop = t + 1e-12
        t = t_stop
        if begin is not None:
            begin(t)  # the command's next piece: the transitions at a break see the new command
        hits = frozenset(
            e.__name__ for e, te in zip(evs, sol.t_events or [], strict=True) if sol.status == 1 and len(te)
        )
        before = model.regime
        y = model.switch(t, y, hits)
        if sol.status == 1 and model.regime != before:
            events_count += 1
    return pieces, events_count


def _sample(pieces: list[tuple[float, float, object, bool]], t_grid: np.ndarray, dim: int) -> np.ndarray:
    """The dense output of the pieces on the grid, (N, dim); ẋ = 0 where the cart was stuck."""
    ys = np.zeros((t_grid.size, dim))
    j = 0
    for k, tk in enumerate(t_grid):
        while j + 1 < len(pieces) and tk >= pieces[j + 1][0]:
            j += 1
        a, b, fn, stuck = pieces[j]
        ys[k] = fn(min(max(tk, a), b))
        if stuck:
            ys[k, 1] = 0.0
    return ys


def simulate_reference(
    rig: Rig,
    shaper: Shaper | None = None,
    *,
    duration_s: float = 6.0,
    dt_s: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    method: str = "DOP853",
    modes: SloshModes | None = None,
    kp: float | None = None,
    command: np.ndarray | None = None,
) -> SimResult:
    """Closed-loop move of ``rig`` (continuous controller) by ``solve_ivp``; see the module docstring.

    For a servo axis (``rig.axis``) the cascade of :mod:`sloshshaper.rig.axis` with its velocity
    and force clamps is integrated (the state gains the integrator z); ``command`` may then be a
    position command sampled on the grid (linear between samples, with the engine's feed-forward).

    The shaper's impulse times are rounded to ``rig.command.time_resolution_s`` like the
    engine does; the results are sampled on the engine's grid (``dt_s``).

    Parameters
    ----------
    rig : Rig
        The set-up; its controller must be continuous (no ``sample_period_s``).
    shaper : Shaper, optional
        Impulse train of the shaped step; None: the unshaped step.
    duration_s : float
        Length of the run, s.
    dt_s : float, optional
        The grid the results are sampled on, s (:func:`~sloshshaper.simulate.grid.choose_step`).
    rtol, atol : float
        Tolerances of ``solve_ivp``.
    method : str
        The ``solve_ivp`` method.
    modes : SloshModes, optional
        Use these modes instead of ``rig.modes()``.
    kp : float, optional
        Controller gain, V/m, instead of the rig's.
    command : array, optional
        Servo axis only: the position command x_d, m, on the grid (the last value held if
        shorter), instead of the shaped step.

    Returns
    -------
    SimResult
        ``mode == "closed-loop"``; ``extra`` holds rtol, atol and method. For the servo,
        ``voltage_v`` is None and ``saturation_time_s`` 0 (not tracked here).

    Raises
    ------
    SloshshaperError
        For a discrete controller, an ideal axis (use ``simulate_prescribed``), a command on a
        dc-motor axis, a bad run length, a shaper that does not fit in the run, or a failed
        integration.
    """
    servo = rig.axis.model == "servo"
    if rig.axis.model == "ideal":
        raise SloshshaperError("simulate_reference covers the dc-motor and servo axes; an ideal axis is "
                               "simulate_prescribed")
    if command is not None and not servo:
        raise SloshshaperError("simulate_reference takes a sampled command on a servo axis only")
    if rig.controller.sample_period_s is not None and not servo:
        raise SloshshaperError("simulate_reference covers the continuous controller only")
    m = rig.modes() if modes is None else modes
    h = choose_step(rig, m, dt_s)
    nsteps = n_steps(duration_s, h)
    t_f = nsteps * h
    sys_ = CoupledSystem.from_rig(rig, m, kp=kp)
    X = rig.command.distance_m
    if shaper is None:
        amp, tim = np.array([1.0]), np.array([0.0])
    else:
        amp, tim = shaper_arrays(shaper)
    res = rig.command.time_resolution_s
    tim = np.rint(tim / res) * res
    check_fits(float(tim.max()), nsteps, h, duration_s)
    order = np.argsort(tim, kind="stable")
    amp, tim = amp[order], tim[order]
    samples = None if command is None else hold_to_grid("command", command, nsteps)
    if servo:
        model = _ServoModel(sys_, tim, np.cumsum(amp) * X, samples, h)
    else:
        model = _HybridModel(sys_, tim, np.cumsum(amp) * X)
    pieces, events_count = _integrate(model, t_f, h, rtol, atol, method)
    t_grid = np.arange(nsteps + 1) * h
    n = sys_.n
    ys = _sample(pieces, t_grid, model.dim if servo else 2 + 2 * n)
    x = ys[:, 0]
    v = ys[:, 1]
    eta = ys[:, 2:2 + n]
    wall = eta.sum(axis=1)
    nodes = eta @ sys_.shapes
    if servo:
        k = np.searchsorted(tim, t_grid + 1e-12, side="right") - 1
        levels = np.cumsum(amp) * X
        xcmd = samples if samples is not None else np.where(k >= 0, levels[np.maximum(k, 0)], 0.0)
        volt_s, sat_time = None, 0.0
    else:
        xcmd = np.array([model.xd(tk) for tk in t_grid])
        kp_, vs = sys_.kp, sys_.v_sat
        volt_s = np.clip(kp_ * (xcmd - x), -vs, vs)
        sat_time = float(np.count_nonzero(np.abs(kp_ * (xcmd - x))[:-1] > vs) * h)
    k_end = metrics.move_end_index(xcmd)  # the rig's settle rule from the move end, as the engine
    measured = metrics.move_metrics(
        t_grid, x, v, wall, nodes, X, metrics.rest_speed(sys_.v_stick),
        stuck=bool(model.stuck), rule=metrics.SettleRule.of(rig.command), move_end_index=k_end,
    )
    return SimResult.from_run(
        t_s=t_grid, x_m=x, v_m_per_s=v, x_cmd_m=xcmd, voltage_v=volt_s, wall_elevation_m=wall,
        node_elevation_m=nodes, surface_x_m=m.surface_x_m, metrics=measured, distance_m=X,
        freeboard_m=rig.tank.freeboard_m,
        saturation_time_s=sat_time, mode="closed-loop", dt_s=h, impulse_times_s=tim, impulse_amplitudes=amp,
        switching_events=events_count, extra={"rtol": rtol, "atol": atol, "method": method},
        move_end_s=k_end * h, definitions=metrics.metric_definitions(rig.command),
    )
