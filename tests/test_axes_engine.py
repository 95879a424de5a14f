"""The servo and ideal axes in the compiled engine (issue 13 "What must be shown").

Oracles written here, independent of the numba code:

* the servo cascade of :mod:`sloshshaper.rig.axis` (module docstring) transcribed with numpy and
  propagated by ``scipy.linalg.expm`` step by step for the same piecewise-linear command, the
  velocity feed-forward w a ramp (ẇ = a_k, the held second difference) continuous at the samples;
* the ideal axis against :func:`sloshshaper.simulate.prescribed.simulate_prescribed` (first-order hold,
  scipy's expm per mode) and, for a step command, against the closed-form response of a damped
  oscillator to a doublet (Γ_nΔ·ḣ_n(t), h_n the impulse response);
* momentum: with the drive force clamped the only external force on axis + liquid is the known
  M_load·a_max, so Q = M_tot·x − Σ a_n η_n must follow Q(t) = M_load·a_max·t²/2 from rest;
* the scipy ``solve_ivp`` reference path with located events (:mod:`sloshshaper.simulate.reference`)
  with the velocity limit, the force limit and Coulomb friction active, to the tolerances the dc-motor
  reference test uses (tests/test_simulate.py).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from sloshshaper.rig import preset
from sloshshaper.rig.axis import ServoAxis
from sloshshaper.shapers import Shaper, TrapezoidProfile, make_shaper
from sloshshaper.simulate import engine, simulate, simulate_prescribed, simulate_reference
from sloshshaper.simulate.simulator import SUBSTEP_LEVELS
from sloshshaper.simulate.system import (
    KIND_CLOSED,
    KIND_IDEAL,
    KIND_SERVO,
    SERVO_FLIM,
    SERVO_LIN,
    SERVO_STUCK_LIN,
    SERVO_STUCK_VLIM,
    SERVO_VLIM,
    STUCK,
    CoupledSystem,
)

BELT = preset("belt-servo")
GANTRY = preset("gantry-ideal")


def _step(rig, **changes):
    """``rig`` commanded by a (shaped) step instead of its profile move."""
    return rig.with_command(move="step", velocity_m_per_s=None, acceleration_m_per_s2=None,
                            jerk_m_per_s3=None, **changes)


#: limits far beyond anything these moves ask: the cascade is linear
LINEAR = dict(max_acceleration_m_per_s2=1e5, max_velocity_m_per_s=1e3, coulomb_n=0.0)


def _servo_rows(rig, ff_v=None, ff_a=None):
    """(ẍ row, ż row) of the unclamped cascade over [x, ẋ, η, η̇, z, w | c, ċ, a_k] (rig/axis.py).

    w is the velocity feed-forward (ẇ = a_k), a_k the second difference, the acceleration feed-forward.
    """
    ax, m = rig.axis, rig.modes()
    n = m.count
    w = 2.0 * np.pi * ax.velocity_bandwidth_hz
    kp, ki = 2.0 * ax.velocity_damping * w, w * w
    kfv = float(ax.velocity_feedforward if ff_v is None else ff_v)
    kfa = float(ax.acceleration_feedforward if ff_a is None else ff_a)
    mass = ax.moving_mass_kg + m.impulsive_mass_kg
    m_load = ax.moving_mass_kg + rig.liquid_mass_kg
    c = m.force_coefficients
    dn = 2.0 * m.damping_ratios * c / m.omegas
    nq = 4 + 2 * n
    # v_ref = Kv (c − x) + kfv w ; a_cmd = KP (v_ref − ẋ) + KI z + kfa a_k
    vref = np.zeros(nq + 3)
    vref[0], vref[nq], vref[nq - 1] = -ax.kv_per_s, ax.kv_per_s, kfv
    acmd = kp * vref
    acmd[1] -= kp
    acmd[nq - 2] += ki
    acmd[nq + 2] += kfa
    # (M_mov + m_imp) ẍ = M_load a_cmd − b ẋ − Σ (c_n η_n + d_n η̇_n)
    acc = m_load * acmd
    acc[1] -= ax.viscous_n_s_per_m
    acc[2:2 + n] -= c
    acc[2 + n:2 + 2 * n] -= dn
    acc /= mass
    zrow = vref.copy()
    zrow[1] -= 1.0
    return acc, zrow


def _closed_loop(rig):
    """Continuous A over [x, ẋ, η, η̇, z, w, c, ċ, a_k] (c a ramp, ċ and a_k held inputs, ẇ = a_k)."""
    m = rig.modes()
    n = m.count
    nq = 4 + 2 * n
    acc, zrow = _servo_rows(rig)
    a = np.zeros((nq + 3, nq + 3))
    a[0, 1] = 1.0
    a[1] = acc
    for i in range(n):
        a[2 + i, 2 + n + i] = 1.0
        a[2 + n + i] = m.wall_participation[i] * acc
        a[2 + n + i, 2 + i] -= m.omegas[i] ** 2
        a[2 + n + i, 2 + n + i] -= 2.0 * m.damping_ratios[i] * m.omegas[i]
    a[nq - 2] = zrow
    a[nq - 1, nq + 2] = 1.0  # ẇ = a_k
    a[nq, nq + 1] = 1.0  # c' = ċ
    return a


def _exact_run(rig, samples, h, held=False):
    """x and wall of the linear cascade for the command ``samples``, step by step.

    Piecewise linear between samples (acceleration feed-forward the drive's held second difference
    a_k, velocity feed-forward its integral w, ċ_{k−1} at t_k), or ``held``: a step command, each
    value held over its step.
    """
    n = rig.modes().count
    nq = 4 + 2 * n
    e = expm(_closed_loop(rig) * h)[:nq]
    slope = np.zeros(samples.size) if held else np.append(np.diff(samples) / h, 0.0)
    ramp = np.diff(np.concatenate([[0.0], slope])) / h
    q = np.zeros(nq)
    x, wall = [q[0]], [q[2:2 + n].sum()]
    for k in range(samples.size - 1):
        q = e @ np.concatenate([q, [samples[k], slope[k], ramp[k]]])
        x.append(q[0])
        wall.append(q[2:2 + n].sum())
    return np.array(x), np.array(wall)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ------------------------------------------------------------------ system numbers
def test_servo_and_ideal_systems_take_the_axis_masses_and_kinds():
    sys_ = CoupledSystem.from_rig(BELT)
    m = BELT.modes()
    assert sys_.kind == KIND_SERVO and sys_.dim == 6 + 2 * m.count
    assert sys_.mass_kg == pytest.approx(BELT.axis.moving_mass_kg + m.impulsive_mass_kg, rel=1e-15)
    assert sys_.m_load == pytest.approx(BELT.axis.moving_mass_kg + BELT.liquid_mass_kg, rel=1e-15)
    assert CoupledSystem.from_rig(GANTRY).kind == KIND_IDEAL
    assert CoupledSystem.from_rig(preset("thesis-lab")).kind == KIND_CLOSED


@pytest.mark.parametrize("regime", [SERVO_LIN, SERVO_VLIM, SERVO_FLIM, STUCK, SERVO_STUCK_LIN,
                                    SERVO_STUCK_VLIM])
def test_servo_propagators_are_the_exponential_of_the_numpy_cascade(regime):
    rig = BELT.with_axis(ServoAxis(viscous_n_s_per_m=3.0, velocity_feedforward=True))
    sys_ = CoupledSystem.from_rig(rig)
    n, h = sys_.n, 0.01
    d = sys_.dim
    acc, zrow = _servo_rows(rig, ff_a=0.0)  # the engine feeds k_fa·M_load·a_k in through the force f
    iz, iw, ic = 2 + 2 * n, 3 + 2 * n, 4 + 2 * n
    # the regime's rows over [x, ẋ, η, η̇, z, w, c, ċ | f, u, a_k] from the unclamped cascade
    a = np.zeros((d + 3, d + 3))
    a[d - 2, d - 1] = 1.0  # c' = ċ
    a[iw, d + 2] = 1.0  # ẇ = a_k in every regime
    row = np.zeros(d + 3)
    m = rig.modes()
    ax = rig.axis
    kp = 2.0 * ax.velocity_damping * 2.0 * np.pi * ax.velocity_bandwidth_hz
    m_load, mass = sys_.m_load, sys_.mass_kg
    if regime in (SERVO_LIN, SERVO_VLIM, SERVO_FLIM):
        row[:d] = acc[:d]
        row[d] = 1.0 / mass  # the constant force column
        if regime != SERVO_LIN:  # the position loop (and, clamped, the velocity loop) is open
            row[[0, iw, ic]] = 0.0
            row[1] = -ax.viscous_n_s_per_m / mass - (m_load * kp / mass if regime == SERVO_VLIM else 0.0)
            row[d + 1] = m_load * kp / mass if regime == SERVO_VLIM else 0.0
            if regime == SERVO_FLIM:
                row[iz] = 0.0
        a[0, 1] = 1.0
        a[1] = row
    for i in range(n):
        a[2 + i, 2 + n + i] = 1.0
        a[2 + n + i] = m.wall_participation[i] * a[1]
        a[2 + n + i, 2 + i] -= m.omegas[i] ** 2
        a[2 + n + i, 2 + n + i] -= 2.0 * m.damping_ratios[i] * m.omegas[i]
    if regime in (SERVO_LIN, SERVO_STUCK_LIN):
        a[iz, :d] = zrow[:d]
        if regime == SERVO_STUCK_LIN:
            a[iz, 1] = 0.0
    elif regime in (SERVO_VLIM, SERVO_STUCK_VLIM):
        a[iz, 1] = -1.0 if regime == SERVO_VLIM else 0.0
        a[iz, d + 1] = 1.0
    prm = sys_.params(h)
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    for lev in (0, SUBSTEP_LEVELS):
        e = expm(a * h / 2**lev)
        np.testing.assert_allclose(phi[regime, lev], e[:d, :d], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(g[regime, lev, :d], e[:d, d], rtol=1e-9, atol=1e-14)
        np.testing.assert_allclose(g[regime, lev, d:2 * d], e[:d, d + 1], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(g[regime, lev, 2 * d:], e[:d, d + 2], rtol=1e-9, atol=1e-14)


# ------------------------------------------------------------------ exactness
@pytest.mark.parametrize("ff_v, ff_a", [(True, True), (True, False), (False, False)])
def test_servo_with_inactive_limits_is_the_exact_linear_solution(ff_v, ff_a):
    rig = BELT.with_axis(ServoAxis(viscous_n_s_per_m=3.0, velocity_feedforward=ff_v,
                                   acceleration_feedforward=ff_a, **LINEAR))
    r = simulate(rig, make_shaper("zv", 1.49, 0.01), command=BELT.command.profile(), duration_s=3.0)
    assert r.saturation_time_s == 0.0 and r.switching_events == 0  # the limits never act
    x, wall = _exact_run(rig, r.x_cmd_m, r.dt_s)
    assert _rel(r.x_m, x) <= 1e-6
    assert _rel(r.wall_elevation_m, wall) <= 1e-6


def test_servo_step_command_gets_no_feed_forward_and_is_exact():
    # a step has no velocity to feed forward: the channel holds each value, ċ = 0, a_ff = 0
    rig = _step(BELT.with_axis(ServoAxis(**LINEAR)), distance_m=0.01)
    r = simulate(rig, Shaper([0.5, 0.5], [0.0, 0.33]), duration_s=2.0)
    assert r.saturation_time_s == 0.0
    x, wall = _exact_run(rig, r.x_cmd_m, r.dt_s, held=True)
    assert _rel(r.x_m, x) <= 1e-6
    assert _rel(r.wall_elevation_m, wall) <= 1e-6


def _on_grid(rig, resolution_s):
    return rig.with_command(time_resolution_s=resolution_s)


def test_velocity_feed_forward_is_continuous_at_the_samples():
    # over the trapezoid's acceleration and cruise (to 1 s; the deceleration ends at 1.45 s) the
    # velocity reference has no jumps at the samples, so the velocity loop never kicks a_cmd into the
    # clamp; a feed-forward of the step's slope would jump by Δċ = a·h each sample and kick it by
    # K_P·a·h = 352 1/s · 4 m/s² · 10 ms = 14 m/s², beyond a_max = 5 m/s²
    assert BELT.axis.velocity_kp_per_s * 4.0 * 0.01 > BELT.axis.max_acceleration_m_per_s2
    r = simulate(BELT)
    ax = BELT.axis
    before = r.t_s < 1.0
    f_max = ax.max_acceleration_m_per_s2 * (ax.moving_mass_kg + BELT.liquid_mass_kg)  # the clamp, N
    assert np.max(np.abs(r.voltage_v[before])) < f_max  # voltage_v carries the drive force, N
    assert np.max(np.abs(np.diff(r.v_m_per_s[before]) / r.dt_s)) < ax.max_acceleration_m_per_s2
    # the slosh force of the unshaped move clamps the force in the deceleration only: 4 events
    assert r.switching_events <= 4


def _grid_residuals(axis, resolutions):
    """Residual slosh, m, and saturation time, s, of belt-servo's ZVD-shaped move on each command grid."""
    m = BELT.modes()
    zvd = make_shaper("zvd", float(m.omegas[0] / (2.0 * np.pi)), float(m.damping_ratios[0]))
    # the impulse times on the 10 ms grid, so every grid below carries the same shaped command
    shaper = Shaper(zvd.amplitudes, np.round(zvd.times_s, 2))
    assert np.allclose(shaper.times_s, [0.0, 0.34, 0.67])
    rig = BELT.with_axis(axis)
    runs = [simulate(rig.with_command(time_resolution_s=res), shaper) for res in resolutions]
    return np.array([r.residual_slosh_m for r in runs]), np.array([r.saturation_time_s for r in runs])


def test_shaped_belt_servo_move_converges_in_the_command_grid():
    # measured: 11.85, 11.69, 11.59 mm on 10, 5, 2 ms (11.55 on 1 ms): first order in h. The ramp
    # w reaches each step's slope one step late, so the velocity feed-forward lags the position
    # reference by h/2 (v_ff(t) ≈ ẋ_d(t − h/2)) and the position loop corrects the O(h) mismatch
    resid, sat = _grid_residuals(BELT.axis, (0.01, 0.005, 0.002))
    assert np.all(sat == 0.0)  # the force no longer clamps after every sample (0.48 s on 10 ms before)
    assert np.all(np.abs(resid / resid[-1] - 1.0) < 0.025)
    assert abs(resid[1] - resid[2]) < abs(resid[0] - resid[2])  # converging
    # without the velocity feed-forward the lag is gone and the grids agree within 1 %
    resid, sat = _grid_residuals(ServoAxis(velocity_feedforward=False), (0.01, 0.005, 0.002))
    assert np.all(sat == 0.0)
    assert np.all(np.abs(resid / resid[-1] - 1.0) < 0.01)


@pytest.mark.parametrize("shaper", [None, make_shaper("zv", 1.82, 0.01), make_shaper("zvd", 1.82, 0.01)])
def test_ideal_axis_equals_simulate_prescribed(shaper):
    r = simulate(GANTRY, shaper, command=GANTRY.command.profile(), duration_s=3.0)
    assert np.array_equal(r.x_m, r.x_cmd_m)  # the container follows the command exactly
    p = simulate_prescribed(GANTRY, r.x_cmd_m, dt_s=r.dt_s)
    assert _rel(r.wall_elevation_m, p.wall_elevation_m) <= 1e-9


@pytest.mark.parametrize("shaper", [None, Shaper([0.4, 0.6], [0.0, 0.27])])
def test_ideal_step_is_the_exact_doublet_response(shaper):
    # x = Δ·H(t): η̈ + 2ζωη̇ + ω²η = ΓΔ·δ'(t), so η = ΓΔ·ḣ(t) with h(t) = e^{−σt} sin(ω_d t)/ω_d:
    # η(0+) = ΓΔ and η̇(0+) = −2ζωΓΔ (the jump the engine applies)
    rig = _step(GANTRY)
    r = simulate(rig, shaper, duration_s=3.0)
    m = rig.modes()
    if shaper is None:
        amps, times = np.array([1.0]), np.array([0.0])
    else:
        amps, times = shaper.amplitudes, shaper.times_s
    t = r.t_s
    wall = np.zeros_like(t)
    for a_i, t_i in zip(amps, times, strict=True):
        tau = t - t_i
        on = tau >= -1e-12
        for w, z, gam in zip(m.omegas, m.damping_ratios, m.wall_participation, strict=True):
            sig, wd = z * w, w * np.sqrt(1.0 - z * z)
            hd = np.exp(-sig * tau) * (np.cos(wd * tau) - sig / wd * np.sin(wd * tau))
            wall += np.where(on, gam * a_i * rig.command.distance_m * hd, 0.0)
    assert _rel(r.wall_elevation_m, wall) <= 1e-9


# ------------------------------------------------------------------ momentum
def _servo_momentum_gap(rig, t_end=0.5):
    modes = rig.modes()
    r = simulate(rig, duration_s=t_end, keep_nodes=True)  # a 1.2 m step: the force clamps from t = 0
    f = rig.axis.max_acceleration_m_per_s2 * (rig.axis.moving_mass_kg + rig.liquid_mass_kg)
    assert np.allclose(r.voltage_v, f, rtol=1e-15, atol=0.0)  # the drive force, clamped throughout
    eta = np.linalg.lstsq(modes.shapes.T, r.node_elevation_m.T, rcond=None)[0]
    a = modes.sloshing_masses_kg / modes.wall_participation
    q = (rig.axis.moving_mass_kg + rig.liquid_mass_kg) * r.x_m - a @ eta
    expected = 0.5 * f * r.t_s**2
    return float(np.max(np.abs(q - expected)) / np.max(expected))


def test_momentum_is_conserved_on_a_servo_run_with_damping_on_and_friction_off():
    rig = _step(BELT.with_axis(ServoAxis(max_velocity_m_per_s=1e3)).with_liquid(zeta_k_s=0.02))
    assert rig.liquid.damping_on_cart and rig.axis.coulomb_n == 0.0 and rig.axis.viscous_n_s_per_m == 0.0
    assert _servo_momentum_gap(rig) <= 1e-9


def test_servo_momentum_check_sees_the_damping_force_missing():
    rig = _step(BELT.with_axis(ServoAxis(max_velocity_m_per_s=1e3)))
    rig = rig.with_liquid(zeta_k_s=0.02, damping_on_cart=False)
    assert _servo_momentum_gap(rig) > 1e-6


# ------------------------------------------------------------------ reference path
SHORT = _step(BELT, distance_m=0.3)
LIMITED = {
    "velocity limit": SHORT.with_axis(ServoAxis(max_velocity_m_per_s=0.3, max_acceleration_m_per_s2=1e4)),
    "force limit": SHORT.with_axis(ServoAxis(max_velocity_m_per_s=1e3, max_acceleration_m_per_s2=2.0)),
    "both limits": SHORT.with_axis(ServoAxis(max_velocity_m_per_s=0.5, max_acceleration_m_per_s2=2.0)),
    "coulomb": SHORT.with_axis(ServoAxis(max_velocity_m_per_s=0.5, max_acceleration_m_per_s2=3.0,
                                         coulomb_n=3.0, viscous_n_s_per_m=2.0)),
}


def _agree(r, ref):
    assert r.switching_events > 0 and r.saturation_time_s > 0.0
    assert np.max(np.abs(r.x_m - ref.x_m)) < 1e-5
    assert np.max(np.abs(r.wall_elevation_m - ref.wall_elevation_m)) < 1e-5
    assert r.peak_slosh_m == pytest.approx(ref.peak_slosh_m, rel=1e-3)
    if np.isfinite(ref.residual_slosh_m) and np.isfinite(r.residual_slosh_m):
        assert r.residual_slosh_m == pytest.approx(ref.residual_slosh_m, rel=1e-3)
        assert r.settling_time_s == pytest.approx(ref.settling_time_s, rel=1e-3)


@pytest.mark.parametrize("case", list(LIMITED))
def test_servo_engine_agrees_with_solve_ivp_reference_with_limits_active(case):
    rig = LIMITED[case]
    r = simulate(rig, duration_s=3.0)
    ref = simulate_reference(rig, duration_s=3.0)
    _agree(r, ref)


def test_servo_profile_with_friction_agrees_with_the_reference():
    # a_max 2.5 m/s² for a 2 m/s² move: friction and slosh force push the force into the clamp
    rig = BELT.with_axis(ServoAxis(coulomb_n=3.0, viscous_n_s_per_m=2.0, max_acceleration_m_per_s2=2.5))
    r = simulate(rig, command=TrapezoidProfile(0.3, 0.5, 2.0), duration_s=2.5)
    ref = simulate_reference(rig, command=r.x_cmd_m, duration_s=2.5)
    assert np.any(r.v_m_per_s[r.t_s > 0.1] == 0.0)  # it sticks
    _agree(r, ref)


def test_servo_held_on_a_clamp_past_its_limit_at_a_piece_start_is_not_an_event_loop():
    # bench/simulate.py's belt-servo ZV grid: with this shaper a piece starts held on a clamp with
    # a_cmd clearly past the limit (held by the sliding rule's tolerance); taking that value on the
    # clamp's side made an event at the piece start, again and again (100 000 events, an error)
    from sloshshaper.simulate.modeset import with_mode_set

    rig = with_mode_set(preset("belt-servo"))
    sh = Shaper([0.25, 0.75], [0.0, 0.7])
    r = simulate(rig, sh, duration_s=5.14)
    ref = simulate_reference(rig, command=r.x_cmd_m, duration_s=5.14)  # the point: it finishes
    # held by the sliding rule's 1e-6 tolerance, the reference's clamp decisions move it by ~1e-5 m
    # between modes equal to rounding (4.6e-6 and 1.1e-5 m measured with two factorizations of K_ii):
    # agreement to 1e-3 of the peak, not to the 1e-5 m of the clean cases above
    assert np.max(np.abs(r.x_m - ref.x_m)) < 1e-3 * np.max(np.abs(ref.x_m))
    wall = np.max(np.abs(ref.wall_elevation_m))
    assert np.max(np.abs(r.wall_elevation_m - ref.wall_elevation_m)) < 1e-3 * wall


# ------------------------------------------------------------------ sliding on the force clamp
def _engine_step_run(rig, levels, duration_s, shaper=None):
    """x and wall of a (shaped) step on ``rig`` by the engine with ``levels`` dyadic sub-step levels."""
    from sloshshaper.simulate.grid import choose_step, n_steps, shaper_arrays

    m = rig.modes()
    h = choose_step(rig, m)
    nsteps = n_steps(duration_s, h)
    sys_ = CoupledSystem.from_rig(rig, m)
    prm = sys_.params(h)
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, levels)
    amp, tim = (np.array([1.0]), np.array([0.0])) if shaper is None else shaper_arrays(shaper)
    idx = np.rint(tim / h).astype(np.int64)
    out, x, _, _, _, wall, _ = engine.run_single(
        sys_.kind, prm, phi, g, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, sys_.shapes, levels, nsteps, 1,
        idx, amp * rig.command.distance_m, np.zeros(0), rig.command.distance_m, False)
    assert out[6] == engine.STATUS_OK
    return x, wall


@pytest.mark.parametrize("shaper", [None, make_shaper("zvd", 1.49, 0.01)])
def test_soft_velocity_loop_slides_on_the_force_clamp_like_the_reference(shaper):
    # ζ_v = 0.3 < 0.5: leaving the force clamp, the integrator (K_I > K_P²) would drive a_cmd straight
    # back out, so conditional integration slides on the clamp; chattering would end the run with
    # "more than 64 switching events in one step"
    rig = SHORT.with_axis(ServoAxis(velocity_damping=0.3))
    r = simulate(rig, shaper, duration_s=3.0)
    ref = simulate_reference(rig, shaper, duration_s=3.0)
    assert r.residual_slosh_m == pytest.approx(ref.residual_slosh_m, rel=1e-3)
    assert r.peak_slosh_m == pytest.approx(ref.peak_slosh_m, rel=1e-3)
    # the switching instants are located to h/2**levels: finer levels converge on the reference
    # (h/256 leaves about 4e-5 m here, h/4096 below the dc-motor test's 1e-5)
    assert np.max(np.abs(r.x_m - ref.x_m)) < 1e-4
    x, wall = _engine_step_run(rig, 12, 3.0, shaper)
    assert np.max(np.abs(x - ref.x_m)) < 1e-5
    assert np.max(np.abs(wall - ref.wall_elevation_m)) < 1e-5
