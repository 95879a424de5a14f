"""``simulate_batch``: the metrics of B candidate shapers on one rig, compiled and parallel.

Each candidate is an impulse train; with a step move its command is the shaped step, with
a motion profile it is the profile shaped by the impulses (whole-sample delays on the
command resolution, exactly as :func:`~sloshshaper.simulate.simulate` shapes one),
synthesized inside the compiled loop from one shared sample array of the unshaped profile
and the candidate's (delay, amplitude) pairs: one kernel call for the whole batch, whatever
its fills and gains (each candidate indexes its fill's propagator tables), no loop over
candidates in Python.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array
from sloshshaper.rig.rig import Rig
from sloshshaper.simulate import engine
from sloshshaper.simulate.engine import KIND_DISCRETE
from sloshshaper.simulate.grid import choose_step, hold_to_grid, impulse_indices, n_steps
from sloshshaper.simulate.horizon import check_horizon, horizon_after_s, last_impulse_s
from sloshshaper.simulate.metrics import SettleRule, metric_definitions, move_end_index
from sloshshaper.simulate.result import COMMAND_INCOMPLETE, NOT_AT_REST, OFF_TARGET, BatchMetrics
from sloshshaper.simulate.simulator import SUBSTEP_LEVELS, check_status, rule_args
from sloshshaper.simulate.system import CoupledSystem

if TYPE_CHECKING:
    from sloshshaper.rig.axis import Axis
    from sloshshaper.shapers.profiles import Profile

__all__ = ["simulate_batch"]


def _rows(amplitudes: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    amp = as_float_array("amplitudes", amplitudes, ndim=2)
    tim = as_float_array("times", times, ndim=2)
    if amp.shape != tim.shape:
        raise SloshshaperError(f"amplitudes {amp.shape} and times {tim.shape} must have one (B, K) shape")
    if amp.shape[0] == 0:
        raise SloshshaperError("amplitudes must hold at least one candidate row")
    if np.any(tim < 0):
        raise SloshshaperError(f"impulse times must be >= 0 s, got min {float(tim.min()):.6g} s")
    # an impulse train is the same in any listing order; the engine applies a row's command steps
    # in the order given (one that came after a later one was applied late), so each row is sorted
    order = np.argsort(tim, axis=1, kind="stable")
    return np.take_along_axis(amp, order, axis=1), np.take_along_axis(tim, order, axis=1)


def _per_candidate(name: str, value: np.ndarray | None, nb: int) -> np.ndarray | None:
    if value is None:
        return None
    a = as_float_array(name, value)
    if a.shape != (nb,):
        raise SloshshaperError(f"{name} must have shape ({nb},), got {a.shape}")
    return a


def _profile_of(rig: Rig, command: Profile | None) -> Profile | None:
    from sloshshaper.shapers.profiles import Profile

    prof = rig.command.profile() if command is None else command
    if prof is not None and not isinstance(prof, Profile):
        raise SloshshaperError(
            f"simulate_batch: command must be a motion Profile (or None for the rig's move), "
            f"got {type(prof).__name__}"
        )
    if prof is not None and float(prof.distance_m) == 0.0:
        raise SloshshaperError(
            "the profile ends where it starts (distance 0 m); the metrics need a move, give one that "
            "ends away from its first setpoint"
        )
    return prof


def _unit(profile: Profile, h: float, nsteps: int, longest_idx: int) -> tuple[np.ndarray, int]:
    """The unshaped profile on the grid relative to its start, held to the end; its move end index."""
    _, x = profile.sample(1.0 / h)
    u = x - x[0] if x[0] != 0.0 else np.array(x)
    end = move_end_index(u)
    if end + longest_idx > nsteps:
        raise SloshshaperError(
            f"duration_s = {nsteps * h:.6g} s is shorter than the shaped move, "
            f"{(end + longest_idx) * h:.6g} s "
            f"(profile {end * h:.6g} s + the longest shaper {longest_idx * h:.6g} s); lengthen the run"
        )
    return hold_to_grid("profile", u, nsteps), end


def simulate_batch(
    rig: Rig,
    amplitudes: np.ndarray,
    times: np.ndarray,
    *,
    command: Profile | None = None,
    fills_m: np.ndarray | None = None,
    kp: np.ndarray | None = None,
    duration_s: float | None = None,
    dt_s: float | None = None,
    axes: Sequence[Axis] | None = None,
) -> BatchMetrics:
    """Metrics of B candidate shapers on ``rig`` (compiled, parallel over candidates).

    Parameters
    ----------
    rig : Rig
        The set-up; ``rig.command`` is the move and its settle rule.
    amplitudes, times : (B, K) arrays
        Row b is candidate b's impulse train, its impulses in any order (pad unused impulses
        with amplitude 0).
        Times (s) are rounded to ``rig.command.time_resolution_s``, as the rig executes them.
        Each row's amplitudes should sum to 1 (not enforced: the final position then
        differs, which the metrics show).
    command : Profile, optional
        The unshaped motion profile each candidate shapes; default the rig's own move
        (``rig.command.profile()``; None for a step rig: the shaped step of
        ``rig.command.distance_m``). Each candidate's command equals what
        :func:`~sloshshaper.simulate.simulate` with ``command=profile`` executes.
    fills_m : (B,) array, optional
        Fill height per candidate, m; candidates are grouped by fill and the modes are
        computed once per distinct fill. Default: the rig's fill.
    kp : (B,) array, optional
        Controller gain per candidate, V/m. Default: the rig's.
    duration_s : float, optional
        Run length, s; None (default): ``rig.command.duration_s`` or the automatic horizon of
        the longest shaped move (:func:`~sloshshaper.simulate.horizon.horizon_after_s`, the
        lowest mode over all fills). A horizon not longer than the longest shaped move is
        refused before any work.
    dt_s : float, optional
        Fixed step, s (:func:`~sloshshaper.simulate.grid.choose_step`; with several fills the
        step is chosen from the highest retained mode over all of them).
    axes : sequence of B axes, optional
        The axis of each candidate (``rig.with_axis(axes[b])``), all of ``rig.axis``'s model: a
        sweep over axis parameters (a servo's gains, limits, masses) in the same single call.
        Default: the rig's axis for every candidate.

    Returns
    -------
    BatchMetrics
        No time series are kept, so memory grows only with B (100 000 candidates fit easily).
        ``move_end_s`` and ``added_time_s`` (shaped move end − unshaped move end) per
        candidate; ``definitions`` the rules the metrics follow.

    Raises
    ------
    SloshshaperError
        If ``amplitudes`` and ``times`` are not one (B, K) shape or B is 0, if ``fills_m`` or
        ``kp`` is not of shape (B,) or a gain is ≤ 0 V/m, if a fill is not valid for the tank,
        on a bad step or run length, a horizon shorter than the longest shaped move, a
        command that is not a Profile, ``axes`` that are not B axes of the rig's axis model, or
        when the integration of a candidate fails (non-finite state or too many events; a
        smaller ``dt_s`` may help).

    Examples
    --------
    >>> import numpy as np
    >>> from sloshshaper.rig import preset
    >>> m = simulate_batch(preset("thesis-lab"), np.array([[1.0, 0.0], [0.4, 0.6]]),
    ...                    np.array([[0.0, 0.0], [0.0, 0.52]]))
    >>> bool(m.residual_slosh_m[1] < m.residual_slosh_m[0]), m.added_time_s.tolist()
    (True, [0.0, 0.52])
    """
    amp, tim = _rows(amplitudes, times)
    nb = amp.shape[0]
    profile = _profile_of(rig, command)
    res = rig.command.time_resolution_s
    longest = float(last_impulse_s(amp, tim, res).max())
    p_end = 0.0 if profile is None else float(profile.duration_s)
    fixed = duration_s if duration_s is not None else rig.command.duration_s
    if fixed is not None:  # before any work
        what = (f"the longest shaper's last impulse {longest:.6g} s, as executed" if profile is None
                else f"profile {p_end:.6g} s + the longest shaper {longest:.6g} s")
        check_horizon(fixed, p_end + longest, what)
    fills = np.full(nb, rig.tank.fill_m) if fills_m is None else _per_candidate("fills_m", fills_m, nb)
    kps = _per_candidate("kp", kp, nb)
    if kps is not None and np.any(kps <= 0):
        raise SloshshaperError(f"kp must be > 0 V/m, got min {kps.min():.6g}")
    axis_of = _axes(rig, axes, nb)
    # one system per distinct (axis, fill): its modes, then its propagator tables (engine.build_tables)
    keys, sys_idx = _systems(axis_of, fills)
    rigs = {key: rig.with_axis(key[0]).with_fill(key[1]) for key in keys}
    modes = {key: r.modes() for key, r in rigs.items()}
    # one step for the whole batch: from the highest retained mode over all fills
    top = max(modes.values(), key=lambda mm: float(mm.frequencies_hz.max()))
    h = choose_step(rig, top, dt_s)
    X = rig.command.distance_m if profile is None else float(profile.distance_m)
    if fixed is None:  # the longest over the candidates' axes (an axis's allowance depends on its limits)
        all_modes = list(modes.values())
        fixed = max(horizon_after_s(rig.with_axis(a), p_end + longest, distance_m=X, modes=all_modes)
                    for a in dict.fromkeys(key[0] for key in keys))
    nsteps = n_steps(fixed, h)
    idx = impulse_indices(tim.ravel(), res, h).reshape(amp.shape)
    last_idx = np.where(amp != 0.0, idx, 0).max(axis=1)
    unit, u_end = (None, 0) if profile is None else _unit(profile, h, nsteps, int(last_idx.max()))
    out = _run_fills(rig, rigs, modes, keys, sys_idx, kps, idx, amp if unit is not None else amp * X,
                     unit, h, nsteps, X)
    return _metrics(rig, out, fills, X, last_idx <= nsteps, h, nsteps, u_end * h)


def _systems(axis_of: list[Axis], fills: np.ndarray) -> tuple[list[tuple[Axis, float]], np.ndarray]:
    """The distinct (axis, fill) pairs in the order they first appear, and each candidate's index
    into them. One pair for one axis and one fill (a grid on the rig's own fill) without a Python
    loop over the candidates (~1 ms per 4 000 candidates)."""
    first = axis_of[0]
    if fills.size and np.all(fills == fills[0]) and all(a is first for a in axis_of):
        return [(first, float(fills[0]))], np.zeros(fills.size, dtype=np.int64)
    pairs = list(zip(axis_of, fills.tolist(), strict=True))
    of_key = {key: j for j, key in enumerate(dict.fromkeys(pairs))}
    return list(of_key), np.array([of_key[key] for key in pairs], dtype=np.int64)


def _axes(rig: Rig, axes: Sequence[Axis] | None, nb: int) -> list[Axis]:
    """Each candidate's axis: ``axes`` checked (B of them, the rig's axis model), or the rig's."""
    if axes is None:
        return [rig.axis] * nb
    got = list(axes)
    if len(got) != nb:
        raise SloshshaperError(f"axes must give one axis per candidate ({nb}), got {len(got)}")
    for a in got:
        model = getattr(a, "model", None)
        if model != rig.axis.model:
            raise SloshshaperError(
                f"axes must all be of the rig's axis model {rig.axis.model!r} (one engine kind per "
                f"batch), got {model if model is not None else type(a).__name__!r}"
            )
    return got


def _run_fills(rig, rigs, modes, keys, sys_idx, kps, idx, val, unit, h, nsteps, X) -> np.ndarray:
    """One compiled call (in interruptible chunks) for every fill, axis and gain: the (B, N_OUT + 1)
    outputs, the gains last. Each candidate indexes its system's tables (``engine.run_mixed``), so a
    robustness sweep over 22 fills or a GA generation over 3 is one kernel launch, not one per fill."""
    nb = idx.shape[0]
    band, code = rule_args(rig, X)
    ts = rig.controller.sample_period_s
    ctrl_every = round(ts / h) if ts is not None else 1
    out = np.zeros((nb, engine.N_OUT + 1))
    systems = []
    k_all = np.zeros(nb) if kps is None else kps
    kind = None
    for j, key in enumerate(keys):
        sel = np.flatnonzero(sys_idx == j)
        sys_ = CoupledSystem.from_rig(rigs[key], modes[key])
        kind = sys_.kind  # one axis model (checked) and one controller: the same kind for every system
        prm = sys_.params(h)
        phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
        systems.append((prm, phi, g, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, sys_.shapes))
        if kps is None:
            k_all[sel] = sys_.kp
    out[:, :-1] = engine.run_mixed(
        kind, systems, SUBSTEP_LEVELS, nsteps, ctrl_every if kind == KIND_DISCRETE else 1, sys_idx, idx, val,
        k_all, X, band=band, rule=code, unit=unit,
    )
    out[:, -1] = k_all
    check_status(out, "simulate_batch")
    return out


def _metrics(rig: Rig, out: np.ndarray, fills: np.ndarray, X: float, done: np.ndarray, h: float,
             nsteps: int, unshaped_end_s: float) -> BatchMetrics:
    rule = SettleRule.of(rig.command)
    freeboard = rig.tank.wall_height_m - fills
    peak = out[:, 2]
    # the engine's rest rule, then the target (metrics.is_settled / not_settled_reason)
    off = np.abs(out[:, 3] - X) > rule.band_m(X)
    at_rest = out[:, 4] > 0.5
    code = np.where(~done, COMMAND_INCOMPLETE, np.where(off, OFF_TARGET, np.where(at_rest, 0, NOT_AT_REST)))
    move_end = out[:, 13].copy()
    return BatchMetrics(
        settling_time_s=out[:, 0].copy(), residual_slosh_m=out[:, 1].copy(), peak_slosh_m=peak.copy(),
        final_position_m=out[:, 3].copy(), final_error_m=out[:, 3] - X,
        freeboard_margin_m=freeboard - peak, spill=peak >= freeboard, settled=code == 0,
        saturation_time_s=out[:, 5].copy(), exit_time_s=out[:, 7].copy(), fill_m=fills.copy(),
        kp_v_per_m=out[:, -1].copy(), dt_s=h, duration_s=nsteps * h, not_settled_code=code.astype(np.int8),
        move_end_s=move_end, added_time_s=move_end - unshaped_end_s, settle_rule=rule,
        definitions=metric_definitions(rig.command),
    )
