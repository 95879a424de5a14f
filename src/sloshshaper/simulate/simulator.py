"""`simulate` (one move, time series) and `simulate_batch` (B candidates, metrics only).

Both drive the compiled engine (:mod:`sloshshaper.simulate.engine`): exact propagation of
the piecewise-linear coupled model on a fixed grid with located switching events.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.rig.rig import Rig
from sloshshaper.simulate import engine
from sloshshaper.simulate.engine import KIND_CLOSED, KIND_DISCRETE, KIND_OPEN
from sloshshaper.simulate.result import BatchMetrics, SimResult
from sloshshaper.simulate.system import CoupledSystem

if TYPE_CHECKING:
    from sloshshaper.shapers.profiles import Profile

__all__ = [
    "MAX_STEPS",
    "MIN_POINTS_PER_PERIOD",
    "POINTS_PER_PERIOD",
    "SUBSTEP_LEVELS",
    "choose_step",
    "simulate",
    "simulate_batch",
    "time_grid",
]

#: default grid: this many samples per period of the highest retained mode (or more)
POINTS_PER_PERIOD = 10
#: a user step coarser than this many samples per period of the highest mode is refused
MIN_POINTS_PER_PERIOD = 8
#: switching events are located to dt / 2**SUBSTEP_LEVELS
SUBSTEP_LEVELS = 8
#: largest number of steps duration_s / dt_s of one run (a resource limit, checked before any
#: allocation): `simulate` keeps ~6 float64 series of nsteps + 1 samples (2e6 steps ≈ 100 MB,
#: ~5 min of the thesis rig at its 0.1 ms finest useful step); `simulate_batch` keeps no
#: series but runs B × nsteps steps, so the same cap bounds its time per candidate
MAX_STEPS = 2_000_000
#: with keep_nodes, (nsteps + 1) × surface nodes float64 values at most (400 MB)
MAX_NODE_VALUES = 50_000_000

MODES = ("closed-loop", "open-loop", "prescribed")


def _divides(period: float, h: float) -> bool:
    q = period / h
    return abs(q - round(q)) < 1e-9 * max(1.0, q)


def choose_step(rig: Rig, modes: SloshModes | None = None, dt_s: float | None = None) -> float:
    """The fixed step, s: divides the command resolution (and the controller period).

    Default: the largest such step with at least :data:`POINTS_PER_PERIOD` samples per
    period of the highest retained mode (10 ms for the thesis rig). A given ``dt_s`` must
    give at least :data:`MIN_POINTS_PER_PERIOD` samples per period and divide the command
    resolution and the controller period; otherwise it is refused. The propagation itself
    is exact for any step (no stability limit); the step sets how finely the metrics are
    sampled and how finely the shaper's impulse times are resolved.
    """
    m = rig.modes() if modes is None else modes
    f_max = float(m.frequencies_hz.max())
    res = rig.command.time_resolution_s
    ts = rig.controller.sample_period_s
    if dt_s is not None:
        h = check_positive("dt_s", dt_s, "s")
        h_lim = 1.0 / (MIN_POINTS_PER_PERIOD * f_max)
        if h > h_lim * (1 + 1e-12):
            raise SloshshaperError(
                f"dt_s = {h:.6g} s is too coarse for the highest retained mode ({f_max:.4g} Hz): it must be "
                f"<= {h_lim:.4g} s ({MIN_POINTS_PER_PERIOD} samples per period)"
            )
        for name, period in (("command.time_resolution_s", res), ("controller.sample_period_s", ts)):
            if period is not None and not _divides(period, h):
                raise SloshshaperError(
                    f"dt_s = {h:.6g} s must divide {name} = {period:.6g} s exactly (a whole number of steps)"
                )
        return h
    h_lim = 1.0 / (POINTS_PER_PERIOD * f_max)
    for k in range(1, 100000):
        h = res / k
        if h <= h_lim and (ts is None or _divides(ts, h)):
            return h
    raise SloshshaperError(  # pragma: no cover - only for absurd resolutions
        f"no step divides command.time_resolution_s = {res:.6g} s and controller.sample_period_s = {ts!r}"
    )


def time_grid(rig: Rig, duration_s: float = 6.0, dt_s: float | None = None) -> np.ndarray:
    """The simulation grid t_k = k·dt, s (sample a command on it for ``simulate(command=...)``)."""
    h = choose_step(rig, dt_s=dt_s)
    n = _nsteps(duration_s, h)
    return np.arange(n + 1) * h


def _nsteps(duration_s: float, h: float) -> int:
    """Steps of a run, 2 ≤ duration_s / h ≤ :data:`MAX_STEPS` (refused before allocating)."""
    d = check_positive("duration_s", duration_s, "s")
    q = d / h
    if not math.isfinite(q) or q > MAX_STEPS + 1e-9 * MAX_STEPS:
        raise SloshshaperError(
            f"duration_s = {d:.6g} s with dt_s = {h:.6g} s is {q:.6g} steps; at most {MAX_STEPS} "
            f"(duration_s / dt_s in [2, {MAX_STEPS}]): shorten the run or use a larger dt_s"
        )
    n = math.ceil(q - 1e-9)
    if n < 2:
        raise SloshshaperError(f"duration_s = {d:.6g} s must span at least 2 steps of {h:.6g} s")
    return n


def _check_nodes(nsteps: int, n_nodes: int) -> None:
    if (nsteps + 1) * n_nodes > MAX_NODE_VALUES:
        raise SloshshaperError(
            f"keep_nodes: {nsteps + 1} samples x {n_nodes} surface nodes = {(nsteps + 1) * n_nodes} values; "
            f"at most {MAX_NODE_VALUES}: shorten the run, use a larger dt_s or keep_nodes=False"
        )


def _params(sys_: CoupledSystem, h: float) -> np.ndarray:
    prm = np.zeros(engine.N_PARAMS)
    prm[engine.P_C1] = sys_.c1
    prm[engine.P_C2] = sys_.c2
    prm[engine.P_MASS] = sys_.mass_kg
    prm[engine.P_KP] = sys_.kp
    prm[engine.P_VSAT] = sys_.v_sat
    prm[engine.P_FC] = sys_.f_coulomb
    prm[engine.P_FS] = sys_.f_static
    prm[engine.P_VSTICK] = sys_.v_stick
    prm[engine.P_H] = h
    return prm


def _impulses(
    amplitudes: np.ndarray, times: np.ndarray, res: float, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """Grid indices of impulse times rounded to the command resolution, and the amplitudes."""
    if np.any(times < 0):
        raise SloshshaperError(f"impulse times must be >= 0 s, got {times.tolist()}")
    per = round(res / h)
    idx = np.rint(times / res).astype(np.int64) * per
    return idx, amplitudes


def _check_fits(last_impulse_s: float, nsteps: int, h: float, duration_s: float) -> None:
    """Refuse a shaper whose last (executed) impulse is not inside the run.

    Its duration must be shorter than the run, as for a shaped profile (the metrics are
    taken at the end of the run: a move still to come is reported "not settled" with a
    meaningless final error).
    """
    if last_impulse_s >= nsteps * h - 1e-9 * h:
        raise SloshshaperError(
            f"duration_s = {duration_s:.6g} s is not longer than the shaper's duration, "
            f"{last_impulse_s:.6g} s "
            "(its last impulse, as executed); lengthen the run"
        )


def _shaper_arrays(shaper: object) -> tuple[np.ndarray, np.ndarray]:
    try:
        a = as_float_array("shaper.amplitudes", shaper.amplitudes)  # type: ignore[attr-defined]
        t = as_float_array("shaper.times_s", shaper.times_s)  # type: ignore[attr-defined]
    except AttributeError:
        raise SloshshaperError(
            f"shaper must have .amplitudes and .times_s (a sloshshaper.shapers.Shaper), got {shaper!r}"
        ) from None
    if a.size != t.size or a.size == 0:
        raise SloshshaperError(f"shaper has {a.size} amplitudes and {t.size} times; they must match, > 0")
    return a, t


def _sampled(name: str, command: Sequence[float] | np.ndarray, nsteps: int) -> np.ndarray:
    c = np.array(as_float_array(name, command), dtype=float)
    if c.size > nsteps + 1:
        raise SloshshaperError(
            f"{name} has {c.size} samples, more than the {nsteps + 1} grid points of the run; "
            "lengthen duration_s or pass dt_s matching the samples"
        )
    if c.size < nsteps + 1:  # hold the last value
        c = np.concatenate([c, np.full(nsteps + 1 - c.size, c[-1] if c.size else 0.0)])
    return c


def _is_profile(command: object) -> bool:
    from sloshshaper.shapers.profiles import Profile

    return isinstance(command, Profile)


def _profile_command(
    profile: object, shaper: object | None, res: float, h: float, nsteps: int, duration_s: float
) -> tuple[np.ndarray, float, object]:
    """Sample ``profile`` on the grid, shape it as the rig executes it; (samples, distance, shaped).

    The shaper's times are rounded to the command resolution ``res`` exactly as for a
    step (:func:`_impulses`: round half to even; impulses landing on one instant add up,
    :meth:`Shaper.digitized`), then the profile sampled at ``fs = 1/h`` is filtered by
    :func:`~sloshshaper.shapers.profiles.shape_profile` (whole-sample delays, the
    controller's arithmetic). The samples are relative to the profile's first setpoint:
    the cart starts at rest at 0, and the model is invariant under a shift of x.
    """
    from sloshshaper.shapers.profiles import shape_profile
    from sloshshaper.shapers.shaper import Shaper

    if shaper is None:
        executed = Shaper([1.0], [0.0], name="unshaped")
    else:
        a, t = _shaper_arrays(shaper)
        if np.any(t < 0):
            raise SloshshaperError(f"impulse times must be >= 0 s, got {t.tolist()}")
        order = np.argsort(t, kind="stable")
        base = shaper if isinstance(shaper, Shaper) else Shaper(
            a[order], t[order], allow_negative=bool(np.any(a < 0))
        )
        executed = base.digitized(res)
    sp = shape_profile(profile, executed, 1.0 / h)  # type: ignore[arg-type]
    need = sp.shaped_m.size - 1
    if need > nsteps:
        raise SloshshaperError(
            f"duration_s = {duration_s:.6g} s is shorter than the shaped move, {need * h:.6g} s "
            f"(profile {profile.duration_s:.6g} s + shaper {sp.rounding.delay_s:.6g} s); "  # type: ignore[attr-defined]
            "lengthen the run"
        )
    x0 = float(sp.unshaped_m[0])
    distance = float(sp.unshaped_m[-1]) - x0
    if distance == 0.0:
        raise SloshshaperError(
            "the profile ends where it starts (distance 0 m); the metrics need a move, give one that "
            "ends away from its first setpoint"
        )
    samples = sp.shaped_m - x0 if x0 != 0.0 else np.array(sp.shaped_m)
    return samples, distance, sp


def _check_status(out: np.ndarray, what: str) -> None:
    status = out[..., 6].astype(int)
    bad = np.flatnonzero(np.atleast_1d(status) != engine.STATUS_OK)
    if bad.size:
        b = int(bad[0])
        s = int(np.atleast_1d(status)[b])
        raise SloshshaperError(
            f"{what}: integration failed for candidate {b} ({engine.STATUS_NAMES[s]}) at "
            f"t = {np.atleast_2d(out)[b, 7]:.4g} s; try a smaller dt_s"
        )


def simulate(
    rig: Rig,
    shaper: object | None = None,
    *,
    command: Sequence[float] | np.ndarray | Profile | None = None,
    duration_s: float = 6.0,
    dt_s: float | None = None,
    keep_nodes: bool = False,
    mode: str = "closed-loop",
    modes: SloshModes | None = None,
) -> SimResult:
    """Simulate one move of ``rig`` and return its time series and metrics.

    The coupled model of thesis §2.2/§2.4 (DESIGN.md "Rig"): DC motor
    ``F = C1·V − C2·ẋ``, P control ``V = sat(Kp·(x_d − x))``, Coulomb and static
    (stick–slip) friction, impulsive liquid mass riding with the cart and the sloshing
    force ``−Σ c_n η_n`` acting on it; the modes obey
    ``η̈_n + 2ζ_nω_nη̇_n + ω_n²η_n = Γ_n ẍ`` (:mod:`sloshshaper.liquid.modes`).

    Parameters
    ----------
    rig : Rig
        The set-up (fill, distance, gains...).
    shaper : Shaper, optional
        Impulse train; the command is ``x_d = X·Σ A_i H(t − t_i)`` with X = ``rig.command.distance_m``
        and the times rounded to ``rig.command.time_resolution_s``. None with no ``command``:
        the unshaped step.
    command : array, optional
        Sampled signal on the grid ``time_grid(rig, duration_s, dt_s)`` (linear between
        samples, the last value held if shorter): the position command x_d in m
        (closed loop), the motor voltage in V (open loop, clipped at ±V_sat — the clipped
        time is reported) or the tank position x(t) in m (prescribed motion).

        Closed loop only: a motion profile (:class:`~sloshshaper.shapers.profiles.Profile`,
        e.g. ``TrapezoidProfile(0.6, 0.5, 2.0)`` or ``SampledProfile(t_s, x_m)``) is the
        unshaped setpoint x_d(t). It is sampled on the grid (t_k = k/f_s, f_s = 1/dt),
        held after its end and, with ``shaper``, filtered by it with the impulse times
        rounded to ``rig.command.time_resolution_s`` as for a step (reported in
        ``impulse_times_s``; :func:`~sloshshaper.shapers.profiles.shape_profile`). The move
        is the profile's (``rig.command.distance_m`` is not used) and is taken relative to
        its first setpoint (the cart starts at rest at 0). ``duration_s`` must cover the
        shaped move. ``extra["profile"]`` holds the
        :class:`~sloshshaper.shapers.profiles.ShapedProfile` (peak velocity and
        acceleration with and without the shaper, added move time).
    duration_s : float
        Length of the run T_f, s.
    dt_s : float, optional
        Fixed step, s (see :func:`choose_step`; default 10 ms for the thesis rig).
    keep_nodes : bool
        Keep the elevation of every surface node (``node_elevation``).
    mode : {"closed-loop", "open-loop", "prescribed"}
        Closed loop (thesis set-up; a discrete controller when
        ``rig.controller.sample_period_s`` is set), open-loop voltage, or prescribed
        tank motion (only the liquid is simulated, :mod:`sloshshaper.simulate.prescribed`).
    modes : SloshModes, optional
        Use these modes instead of ``rig.modes()``.

    Returns
    -------
    SimResult

    References
    ----------
    Thesis §2.2, §2.4 (eq. 2-12 to 2-19), appendix A; DESIGN.md "Rig" and "Metrics".

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> r = simulate(preset("thesis-lab"))
    >>> 1.0 < r.settling_time_s < 1.8
    True
    >>> from sloshshaper.shapers import TrapezoidProfile, make_shaper
    >>> zv, move = make_shaper("zv", 2.578, 0.02), TrapezoidProfile(0.6, 0.5, 2.0)
    >>> p = simulate(preset("thesis-lab"), zv, command=move)
    >>> float(p.x_cmd_m[-1]), round(p.extra["profile"].added_move_time_s, 2)
    (0.6, 0.19)
    """
    if mode not in MODES:
        raise SloshshaperError(f"mode must be one of {list(MODES)}, got {mode!r}")
    m = rig.modes() if modes is None else modes
    if mode == "prescribed":
        from sloshshaper.simulate.prescribed import simulate_prescribed

        if command is None:
            raise SloshshaperError("mode='prescribed' needs command = the tank position x(t) on the grid, m")
        if _is_profile(command):
            raise SloshshaperError(
                "a motion profile is a closed-loop command; pass its samples for mode='prescribed'"
            )
        if shaper is not None:
            raise SloshshaperError("mode='prescribed' takes command=x(t), not a shaper")
        return simulate_prescribed(
            rig, command, duration_s=duration_s, dt_s=dt_s, keep_nodes=keep_nodes, modes=m
        )
    h = choose_step(rig, m, dt_s)
    nsteps = _nsteps(duration_s, h)
    if keep_nodes:
        _check_nodes(nsteps, int(m.surface_x_m.size))
    sys_ = CoupledSystem.from_rig(rig, m)
    prm = _params(sys_, h)
    X = rig.command.distance_m
    idx = np.zeros(0, dtype=np.int64)
    val = np.zeros(0)
    samples = np.zeros(0)
    imp_t = imp_a = None
    extra: dict = {}
    if mode == "open-loop":
        if command is None or shaper is not None or _is_profile(command):
            raise SloshshaperError("mode='open-loop' needs command = motor voltage samples, V (no shaper)")
        samples = _sampled("command", command, nsteps)
        vs = rig.controller.saturation_v
        clipped = np.abs(samples) > vs
        samples = np.clip(samples, -vs, vs)
        kind = KIND_OPEN
    else:
        kind = KIND_DISCRETE if rig.controller.sample_period_s is not None else KIND_CLOSED
        if command is not None and _is_profile(command):
            samples, X, shaped = _profile_command(
                command, shaper, rig.command.time_resolution_s, h, nsteps, duration_s
            )
            samples = _sampled("command", samples, nsteps)
            extra["profile"] = shaped
            if shaper is not None:
                imp_t = np.array(shaped.rounding.rounded_times_s)  # type: ignore[attr-defined]
                imp_a = np.array(shaped.rounding.amplitudes)  # type: ignore[attr-defined]
        elif command is not None:
            if shaper is not None:
                raise SloshshaperError(
                    "give a shaper or a sampled command, not both (a shaper filters a motion Profile)"
                )
            samples = _sampled("command", command, nsteps)
        else:
            if shaper is None:
                a, t = np.array([1.0]), np.array([0.0])
            else:
                a, t = _shaper_arrays(shaper)
            idx, amp = _impulses(a, t, rig.command.time_resolution_s, h)
            _check_fits(float(idx.max()) * h, nsteps, h, duration_s)
            order = np.argsort(idx, kind="stable")
            idx, amp = idx[order], amp[order]
            val = amp * X
            imp_t, imp_a = idx * h, amp
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    ctrl_every = round(rig.controller.sample_period_s / h) if kind == KIND_DISCRETE else 1
    out, x, v, c, volt, wall, nodes = engine.run_single(
        kind, prm, phi, g, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, sys_.shapes, SUBSTEP_LEVELS,
        nsteps, ctrl_every, idx, val, samples, X, keep_nodes,
    )
    _check_status(out, "simulate")
    t_grid = np.arange(nsteps + 1) * h
    sat_time = float(out[5])
    if mode == "open-loop":
        sat_time = float(np.count_nonzero(clipped[:-1]) * h)
    peak = float(out[2])
    freeboard = rig.tank.freeboard_m
    x_cmd = None if mode == "open-loop" else c
    return SimResult(
        t_s=t_grid, x_m=x, v_m_per_s=v, x_cmd_m=x_cmd, voltage_v=volt, wall_elevation_m=wall,
        node_elevation_m=nodes if keep_nodes else None, surface_x_m=m.surface_x_m,
        settling_time_s=float(out[0]), residual_slosh_m=float(out[1]), peak_slosh_m=peak,
        final_position_m=float(out[3]), final_error_m=float(out[3] - X),
        freeboard_margin_m=float(freeboard - peak), spill=bool(peak >= freeboard),
        settled=bool(out[4] > 0.5), saturation_time_s=sat_time, mode=mode, dt_s=h, distance_m=X,
        impulse_times_s=imp_t, impulse_amplitudes=imp_a, switching_events=int(out[8]), extra=extra,
    )


def simulate_batch(
    rig: Rig,
    amplitudes: np.ndarray,
    times: np.ndarray,
    *,
    fills_m: np.ndarray | None = None,
    kp: np.ndarray | None = None,
    duration_s: float = 6.0,
    dt_s: float | None = None,
) -> BatchMetrics:
    """Metrics of B candidate shapers on ``rig`` (compiled, parallel over candidates).

    Parameters
    ----------
    rig : Rig
        The set-up; ``rig.command.distance_m`` is the move.
    amplitudes, times : (B, K) arrays
        Row b is candidate b's impulse train (pad unused impulses with amplitude 0).
        Times (s) are rounded to ``rig.command.time_resolution_s``, as the rig executes them.
        Each row's amplitudes should sum to 1 (not enforced: the final position then
        differs, which the metrics show).
    fills_m : (B,) array, optional
        Fill height per candidate, m; candidates are grouped by fill and the modes are
        computed once per distinct fill. Default: the rig's fill.
    kp : (B,) array, optional
        Controller gain per candidate, V/m. Default: the rig's.
    duration_s, dt_s :
        Run length and fixed step, s (:func:`choose_step`; with several fills the step is
        chosen from the highest retained mode over all of them).

    Returns
    -------
    BatchMetrics
        No time series are kept, so memory grows only with B (100 000 candidates fit easily).

    Examples
    --------
    >>> import numpy as np
    >>> from sloshshaper.rig import preset
    >>> m = simulate_batch(preset("thesis-lab"), np.array([[1.0, 0.0], [0.4, 0.6]]),
    ...                    np.array([[0.0, 0.0], [0.0, 0.52]]))
    >>> bool(m.residual_slosh_m[1] < m.residual_slosh_m[0])
    True
    """
    amp = as_float_array("amplitudes", amplitudes, ndim=2)
    tim = as_float_array("times", times, ndim=2)
    if amp.shape != tim.shape:
        raise SloshshaperError(f"amplitudes {amp.shape} and times {tim.shape} must have one (B, K) shape")
    nb = amp.shape[0]
    if nb == 0:
        raise SloshshaperError("amplitudes must hold at least one candidate row")
    if fills_m is None:
        fills = np.full(nb, rig.tank.fill_m)
    else:
        fills = as_float_array("fills_m", fills_m)
        if fills.shape != (nb,):
            raise SloshshaperError(f"fills_m must have shape ({nb},), got {fills.shape}")
    if kp is None:
        kps = np.full(nb, rig.controller.kp_v_per_m)
    else:
        kps = as_float_array("kp", kp)
        if kps.shape != (nb,):
            raise SloshshaperError(f"kp must have shape ({nb},), got {kps.shape}")
        if np.any(kps <= 0):
            raise SloshshaperError(f"kp must be > 0 V/m, got min {kps.min():.6g}")
    distinct = np.unique(fills)
    rigs = {float(f): rig.with_fill(float(f)) for f in distinct}
    modes = {f: r.modes() for f, r in rigs.items()}
    # one step for the whole batch: from the highest retained mode over all fills
    top = max(modes.values(), key=lambda mm: float(mm.frequencies_hz.max()))
    h = choose_step(rig, top, dt_s)
    nsteps = _nsteps(duration_s, h)
    res = rig.command.time_resolution_s
    idx, _ = _impulses(amp.ravel(), tim.ravel(), res, h)
    idx = idx.reshape(amp.shape)
    X = rig.command.distance_m
    kind = KIND_DISCRETE if rig.controller.sample_period_s is not None else KIND_CLOSED
    ctrl_every = round(rig.controller.sample_period_s / h) if kind == KIND_DISCRETE else 1
    out = np.zeros((nb, engine.N_OUT))
    for f in distinct:
        sel = np.flatnonzero(fills == f)
        rf = rigs[float(f)]
        sys_ = CoupledSystem.from_rig(rf, modes[float(f)])
        prm = _params(sys_, h)
        phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
        out[sel] = engine.run_batch(
            kind, prm, phi, g, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, sys_.shapes, SUBSTEP_LEVELS,
            nsteps, ctrl_every, idx[sel], amp[sel] * X, kps[sel], X,
        )
    _check_status(out, "simulate_batch")
    freeboard = np.array([rig.tank.wall_height_m - f for f in fills])
    peak = out[:, 2]
    return BatchMetrics(
        settling_time_s=out[:, 0].copy(), residual_slosh_m=out[:, 1].copy(), peak_slosh_m=peak.copy(),
        final_position_m=out[:, 3].copy(), final_error_m=out[:, 3] - X,
        freeboard_margin_m=freeboard - peak, spill=peak >= freeboard, settled=out[:, 4] > 0.5,
        saturation_time_s=out[:, 5].copy(), exit_time_s=out[:, 7].copy(), fill_m=fills.copy(),
        kp_v_per_m=kps.copy(), dt_s=h, duration_s=nsteps * h,
    )
