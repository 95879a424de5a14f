"""The coupled simulator: thesis findings, exactness, step independence, engine vs reference."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from sloshshaper import SloshshaperError
from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper
from sloshshaper.simulate import (
    choose_step,
    simulate,
    simulate_batch,
    simulate_prescribed,
    simulate_reference,
    simulate_voltage,
    time_grid,
)

RIG = preset("thesis-lab")
LINEAR_ZV = Shaper([0.5, 0.5], [0.0, 0.19])  # thesis appendix C, "Linear ZV" (h = 4 cm)
THESIS_ZV = Shaper([0.4, 0.6], [0.0, 0.52])  # thesis appendix C, "ZV" (enumeration optimum, h = 4 cm)


@pytest.fixture(scope="module")
def unshaped():
    return simulate(RIG)


# ------------------------------------------------------------------ thesis findings (§3.2, §4.1, §4.3)
def test_unshaped_move_settles_in_thesis_range(unshaped):
    # thesis §3.2.2 / §4.3: the unshaped 0.6 m move settles in about 1.0–1.5 s
    assert 1.0 <= unshaped.settling_time_s <= 1.8
    assert unshaped.settled
    assert abs(unshaped.final_error_m) < 0.02 * 0.6  # P control + static friction: stops short of or past
    assert unshaped.saturation_time_s > 0.3  # the 5 V limit is hit: the motor cannot follow a step


def test_linear_zv_is_no_better_than_unshaped(unshaped):
    # thesis §4.1: the linear ZV response is "perfectly identical" to the unshaped one
    r = simulate(RIG, LINEAR_ZV)
    assert r.residual_slosh_m == pytest.approx(unshaped.residual_slosh_m, rel=0.05)


def test_thesis_zv_lowers_the_residual(unshaped):
    # thesis §4.3 / appendix C: ZV 0.4 @ 0, 0.6 @ 0.52 s cuts the residual (82 % in the experiment)
    r = simulate(RIG, THESIS_ZV)
    assert r.residual_slosh_m < 0.8 * unshaped.residual_slosh_m
    assert r.settling_time_s > unshaped.settling_time_s  # at the cost of settling time (1.01 -> 1.34 s)


# thesis table 4-1, "Residual Amplitude (Numerical)", cm, at operating heights 3, 4, 5 cm
TABLE_4_1_UNSHAPED_CM = (0.79, 0.47, 0.34)
THESIS_ZVD = Shaper([0.2, 0.19, 0.61], [0.0, 1.02, 1.22])  # thesis appendix C, "ZVD" (h = 5 cm)


def test_thesis_table_4_1_in_kind():
    # Table 4-1 (numerical column) on this simulator. Its experimental column differs from its
    # numerical one by up to 2x (1.0 vs 0.47 cm unshaped at 4 cm), so the absolute check is 25 %.
    fills = np.array([0.03, 0.04, 0.05])

    def residuals(shaper):
        a = np.tile(shaper.amplitudes, (3, 1))
        t = np.tile(shaper.times_s, (3, 1))
        return np.asarray(simulate_batch(RIG, a, t, fills_m=fills).residual_slosh_m)

    unshaped = residuals(Shaper([1.0], [0.0]))
    zv, zvd = residuals(THESIS_ZV), residuals(THESIS_ZVD)
    assert unshaped * 100 == pytest.approx(TABLE_4_1_UNSHAPED_CM, rel=0.25)
    assert unshaped[0] == max(unshaped)  # the shallowest fill sloshes most (0.79 cm at 3 cm)
    assert np.all(zv < unshaped) and np.all(zvd < unshaped)  # both shapers help at every height
    assert zvd[0] < zv[0]  # the ZVD's robustness at 60 % of its design height (0.21 vs 0.6 cm)


# ------------------------------------------------------------------ exactness against the matrix exponential
def _linear_closed_loop(rig):
    """A of the linear closed loop built here from the equations, states [x, v, η, η̇, X]."""
    m = rig.modes()
    n = m.count
    c1, c2, kp = rig.motor.c1_n_per_v, rig.motor.c2_n_s_per_m, rig.controller.kp_v_per_m
    M = rig.cart.mass_kg + m.impulsive_mass_kg
    d = 3 + 2 * n
    a = np.zeros((d, d))
    acc = np.zeros(d)  # M ẍ = c1 kp (X − x) − c2 ẋ − Σ c_n η_n
    acc[0] = -c1 * kp / M
    acc[1] = -c2 / M
    acc[2:2 + n] = -m.force_coefficients / M
    acc[d - 1] = c1 * kp / M
    a[0, 1] = 1.0
    a[1] = acc
    w, z, g = m.omegas, m.damping_ratios, m.wall_participation
    for i in range(n):
        a[2 + i, 2 + n + i] = 1.0
        a[2 + n + i] = g[i] * acc
        a[2 + n + i, 2 + i] -= w[i] ** 2
        a[2 + n + i, 2 + n + i] -= 2 * z[i] * w[i]
    return a, n


@pytest.mark.parametrize("shaper", [None, THESIS_ZV])
def test_linear_case_matches_matrix_exponential(shaper):
    lin = RIG.linear()
    r = simulate(lin, shaper, duration_s=4.0)
    a, n = _linear_closed_loop(lin)
    amps, times = ([1.0], [0.0]) if shaper is None else (shaper.amplitudes, shaper.times_s)
    x_ref = np.zeros(r.t_s.size)
    wall_ref = np.zeros(r.t_s.size)
    for k, tk in enumerate(r.t_s):
        y = np.zeros(a.shape[0])
        t_prev = 0.0
        for ai, ti in zip(amps, times, strict=True):
            if ti > tk + 1e-12:
                break
            y = expm(a * (ti - t_prev)) @ y
            y[-1] += ai * lin.command.distance_m
            t_prev = ti
        y = expm(a * (tk - t_prev)) @ y
        x_ref[k] = y[0]
        wall_ref[k] = y[2:2 + n].sum()
    assert np.max(np.abs(r.x_m - x_ref)) <= 1e-6 * np.max(np.abs(x_ref))
    assert np.max(np.abs(r.wall_elevation_m - wall_ref)) <= 1e-6 * np.max(np.abs(wall_ref))


def test_sampled_ramp_command_exact_in_linear_case():
    lin = RIG.linear()
    t = time_grid(lin, 2.0)
    cmd = np.clip(t / 1.5, 0, 1) * 0.5
    r = simulate(lin, command=cmd, duration_s=2.0)
    a, _n = _linear_closed_loop(lin)
    d = a.shape[0]
    # augment with the command slope: X' = s
    aug = np.zeros((d + 1, d + 1))
    aug[:d, :d] = a
    aug[d - 1, d] = 1.0
    h = r.dt_s
    y = np.zeros(d + 1)
    xs = [0.0]
    for k in range(t.size - 1):
        y[d - 1] = cmd[k]
        y[d] = (cmd[k + 1] - cmd[k]) / h
        y = expm(aug * h) @ y
        xs.append(y[0])
    assert np.max(np.abs(r.x_m - np.array(xs))) <= 1e-6 * 0.5


def test_open_loop_voltage_linear_exact():
    lin = RIG.linear()
    t = time_grid(lin, 1.5)
    volt = np.where(t < 0.5, 2.0, 0.0)
    volt[t.size // 3:] = 0.0
    r = simulate_voltage(lin, volt, duration_s=1.5)
    assert r.x_cmd_m is None and r.mode == "open-loop"
    a, n = _linear_closed_loop(lin)
    m = lin.modes()
    M = lin.cart.mass_kg + m.impulsive_mass_kg
    c1 = lin.motor.c1_n_per_v
    # open loop: remove the position feedback, the channel is the voltage with gain c1
    d = a.shape[0]
    a_ol = a.copy()
    for row in [1, *range(2 + n, 2 + 2 * n)]:
        scale = 1.0 if row == 1 else m.wall_participation[row - 2 - n]
        a_ol[row, 0] -= scale * (-lin.motor.c1_n_per_v * lin.controller.kp_v_per_m / M)
        a_ol[row, d - 1] = scale * c1 / M
    aug = np.zeros((d + 1, d + 1))
    aug[:d, :d] = a_ol
    aug[d - 1, d] = 1.0
    y = np.zeros(d + 1)
    xs = [0.0]
    h = r.dt_s
    for k in range(t.size - 1):
        y[d - 1] = volt[k]
        y[d] = (volt[k + 1] - volt[k]) / h
        y = expm(aug * h) @ y
        xs.append(y[0])
    assert np.max(np.abs(r.x_m - np.array(xs))) <= 1e-6 * np.max(np.abs(xs))


# ------------------------------------------------------------------ step independence, reference
@pytest.mark.parametrize("shaper", [None, THESIS_ZV])
def test_halving_the_step_changes_metrics_by_less_than_half_a_percent(shaper):
    h = choose_step(RIG)
    a = simulate(RIG, shaper, dt_s=h)
    b = simulate(RIG, shaper, dt_s=h / 2)
    assert b.residual_slosh_m == pytest.approx(a.residual_slosh_m, rel=5e-3)
    assert b.settling_time_s == pytest.approx(a.settling_time_s, rel=5e-3)
    assert b.peak_slosh_m == pytest.approx(a.peak_slosh_m, rel=5e-3)


@pytest.mark.parametrize("shaper", [None, THESIS_ZV, Shaper([0.6, 0.4], [0.0, 0.83])])
def test_engine_agrees_with_solve_ivp_reference(shaper):
    r = simulate(RIG, shaper)
    ref = simulate_reference(RIG, shaper)
    assert r.settling_time_s == pytest.approx(ref.settling_time_s, rel=1e-3)
    assert r.residual_slosh_m == pytest.approx(ref.residual_slosh_m, rel=1e-3)
    assert r.peak_slosh_m == pytest.approx(ref.peak_slosh_m, rel=1e-3)
    assert r.final_position_m == pytest.approx(ref.final_position_m, abs=1e-5)
    assert np.max(np.abs(r.x_m - ref.x_m)) < 1e-5
    assert np.max(np.abs(r.wall_elevation_m - ref.wall_elevation_m)) < 1e-5


def test_stick_slip_is_exercised_without_chattering(unshaped):
    # the slosh force (c_1 η_1 ≈ 53 N/m · cm) exceeds μN ≈ 0.12 N: the cart sticks and slips again
    assert unshaped.switching_events >= 4
    stuck = unshaped.v_m_per_s == 0.0
    assert stuck[-10:].all()  # at rest at the end
    assert np.isfinite(unshaped.x_m).all() and np.isfinite(unshaped.wall_elevation_m).all()


# ------------------------------------------------------------------ batch engine
def _grid(n_a=5, n_t=6):
    a1 = np.linspace(0.25, 0.75, n_a)
    t2 = np.linspace(0.2, 1.3, n_t)
    a, t = np.meshgrid(a1, t2, indexing="ij")
    amps = np.stack([a.ravel(), 1 - a.ravel()], 1)
    times = np.stack([np.zeros(a.size), t.ravel()], 1)
    return amps, times


def test_batch_matches_single_runs():
    amps, times = _grid()
    m = simulate_batch(RIG, amps, times)
    assert len(m) == amps.shape[0]
    for b in [0, 7, 13, 29]:
        r = simulate(RIG, Shaper(amps[b], times[b]))
        assert m.settling_time_s[b] == pytest.approx(r.settling_time_s, rel=1e-12)
        assert m.residual_slosh_m[b] == pytest.approx(r.residual_slosh_m, rel=1e-12)
        assert m.peak_slosh_m[b] == pytest.approx(r.peak_slosh_m, rel=1e-12)
        assert m.final_position_m[b] == pytest.approx(r.final_position_m, rel=1e-12)
        assert m.spill[b] == r.spill and m.settled[b] == r.settled
    assert m.settled.all() and (m.exit_time_s < m.duration_s).all()


@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0.05, 1.0), st.integers(0, 90)), min_size=2, max_size=5),
    st.randoms(use_true_random=False),
)
def test_a_batch_row_is_the_same_impulse_train_in_any_order(impulses, rnd):
    """Σ A_j δ(t − t_j) does not depend on the order its impulses are listed in (they were once
    applied in the listed order, an earlier impulse listed later too late)."""
    amps = np.array([a for a, _ in impulses])
    amps /= amps.sum()
    times = np.array([0.0] + [0.01 * k for _, k in impulses[1:]])
    perm = list(range(len(impulses)))
    rnd.shuffle(perm)
    m = simulate_batch(RIG, np.stack([amps, amps[perm]]), np.stack([times, times[perm]]))
    for name in ("residual_slosh_m", "peak_slosh_m", "settling_time_s", "final_position_m"):
        got = getattr(m, name)
        assert got[0] == got[1] or (np.isnan(got[0]) and np.isnan(got[1])), name


def test_batch_padding_fills_and_gains():
    amps = np.array([[1.0, 0.0, 0.0], [0.4, 0.6, 0.0], [0.4, 0.6, 0.0], [0.5, 0.25, 0.25]])
    times = np.array([[0.0, 0.0, 0.0], [0.0, 0.52, 0.0], [0.0, 0.52, 0.0], [0.0, 0.3, 0.6]])
    fills = np.array([0.04, 0.03, 0.04, 0.05])
    kp = np.array([25.0, 25.0, 30.0, 20.0])
    m = simulate_batch(RIG, amps, times, fills_m=fills, kp=kp)
    assert m.residual_slosh_m[0] == pytest.approx(simulate(RIG).residual_slosh_m, rel=1e-12)
    r1 = simulate(RIG.with_fill(0.03), THESIS_ZV, dt_s=m.dt_s)
    assert m.residual_slosh_m[1] == pytest.approx(r1.residual_slosh_m, rel=1e-12)
    r2 = simulate(RIG.with_controller(kp_v_per_m=30.0), THESIS_ZV, dt_s=m.dt_s)
    assert m.residual_slosh_m[2] == pytest.approx(r2.residual_slosh_m, rel=1e-12)
    assert m.settling_time_s[2] == pytest.approx(r2.settling_time_s, rel=1e-12)
    rig3 = RIG.with_fill(0.05).with_controller(kp_v_per_m=20.0)
    r3 = simulate(rig3, Shaper([0.5, 0.25, 0.25], [0, 0.3, 0.6]), dt_s=m.dt_s)
    assert m.peak_slosh_m[3] == pytest.approx(r3.peak_slosh_m, rel=1e-12)
    assert np.array_equal(m.fill_m, fills) and np.array_equal(m.kp_v_per_m, kp)
    assert m.freeboard_margin_m[3] == pytest.approx(0.08 - 0.05 - m.peak_slosh_m[3])


def test_unsettled_candidates_are_flagged_not_nan():
    amps = np.array([[1.0, 0.0], [0.5, 0.5]])
    times = np.array([[0.0, 0.0], [0.0, 0.9]])
    # a horizon shorter than the longest shaper is refused before any work (issue 13), so the
    # run is long enough for every command but too short for the cart to settle (T_s ≈ 1.34 s)
    with pytest.raises(ValueError, match=r"0\.8 s is shorter than the shaped move, 0\.9 s"):
        simulate_batch(RIG, amps, times, duration_s=0.8)
    m = simulate_batch(RIG, amps, times, duration_s=1.0)
    assert not m.settled.any() and m.did_not_settle.all()
    for arr in (m.settling_time_s, m.residual_slosh_m, m.peak_slosh_m, m.final_position_m):
        assert np.isfinite(arr).all()


@given(
    a=st.lists(st.floats(0.05, 1.0), min_size=1, max_size=4),
    t=st.lists(st.integers(1, 150), min_size=3, max_size=3, unique=True),
    kp=st.floats(5.0, 80.0),
    fill=st.floats(0.01, 0.07),
)
@settings(max_examples=25, deadline=None)
def test_any_shaper_gives_finite_metrics(a, t, kp, fill):
    amps = np.array(a) / np.sum(a)
    times = np.concatenate([[0.0], np.sort(np.array(t[: len(a) - 1]) * 0.01)])
    m = simulate_batch(RIG, amps[None, :], times[None, :], kp=np.array([kp]), fills_m=np.array([fill]))
    for arr in (m.settling_time_s, m.residual_slosh_m, m.peak_slosh_m, m.final_position_m):
        assert np.isfinite(arr).all()
    assert m.peak_slosh_m[0] >= m.residual_slosh_m[0] - 1e-12
    assert 0.0 <= m.settling_time_s[0] <= m.duration_s


# ------------------------------------------------------------------ other modes and input checks
def test_discrete_controller_converges_to_continuous():
    cont = simulate(RIG, THESIS_ZV)
    fine = simulate(RIG.with_controller(sample_period_s=0.001), THESIS_ZV)
    coarse = simulate(RIG.with_controller(sample_period_s=0.01), THESIS_ZV)
    e_fine = abs(fine.residual_slosh_m - cont.residual_slosh_m)
    e_coarse = abs(coarse.residual_slosh_m - cont.residual_slosh_m)
    assert e_fine < 0.05 * cont.residual_slosh_m
    assert e_fine < e_coarse
    assert fine.dt_s <= 0.001


def test_impulse_times_follow_the_command_resolution():
    r = simulate(RIG, Shaper([0.5, 0.5], [0.0, 0.1939]))
    assert r.impulse_times_s.tolist() == pytest.approx([0.0, 0.19])
    assert r.x_cmd_m[r.t_s < 0.185].max() == pytest.approx(0.3)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        (dict(dt_s=0.02), "too coarse"),
        (dict(dt_s=0.003), "must divide"),
        (dict(command=np.zeros(5000)), "more than"),
        (dict(duration_s=-1.0), "duration_s"),
    ],
)
def test_bad_arguments(kwargs, needle):
    with pytest.raises(SloshshaperError, match=needle):
        simulate(RIG, **kwargs)


@pytest.mark.parametrize("mode", ["sideways", "open-loop", "prescribed"])
def test_input_kind_is_the_entry_point_not_a_mode(mode):
    # one entry point per input kind: simulate (closed loop), simulate_voltage, simulate_prescribed
    with pytest.raises(TypeError, match="mode"):
        simulate(RIG, mode=mode)


def test_voltage_and_prescribed_entry_points_check_their_input():
    with pytest.raises(SloshshaperError, match="volts has 5000 samples, more than"):
        simulate_voltage(RIG, np.zeros(5000))
    with pytest.raises(SloshshaperError, match="x needs at least 2 samples"):
        simulate_prescribed(RIG, [0.0])
    with pytest.raises(TypeError):
        simulate_voltage(RIG, np.zeros(10), Shaper([1.0], [0.0]))  # no shaper: keyword-only after the input
    assert simulate_voltage(RIG, np.zeros(10)).mode == "open-loop"
    assert simulate_prescribed(RIG, np.zeros(10)).mode == "prescribed"


def test_result_object(unshaped, tmp_path):
    d = unshaped.to_dict()
    assert {"settling_time_s", "residual_slosh_m", "peak_slosh_m", "final_position_m", "spill"} <= set(d)
    assert d["spill"] is False and math.isfinite(d["residual_slosh_m"])
    with pytest.raises(ValueError):
        unshaped.x_m[0] = 1.0
    assert unshaped.csv_text().splitlines()[0] == "t_s,x_m,v_m_per_s,x_cmd_m,voltage_V,wall_elevation_m"
    back = np.loadtxt(unshaped.to_csv(tmp_path / "run.csv"), delimiter=",", skiprows=1)
    assert back.shape == (unshaped.t_s.size, 6)
    assert np.allclose(back[:, 5], unshaped.wall_elevation_m, rtol=1e-8, atol=1e-12)
    r = simulate(RIG, keep_nodes=True, duration_s=2.0)
    assert r.node_elevation_m.shape == (r.t_s.size, r.surface_x_m.size)
    assert np.allclose(r.node_elevation_m[:, 0], r.wall_elevation_m)
    raw = np.abs(r.node_elevation_m).max()
    assert raw <= r.peak_slosh_m <= raw * 1.003  # sampled maximum, refined between samples
    out = tmp_path / "sim.png"
    r.plot(out)
    assert out.stat().st_size > 10_000


# ------------------------------------------------------------------ both liquid models, mode truncation
@pytest.mark.parametrize("model", ["fe", "analytic"])
def test_thesis_findings_hold_for_both_liquid_models(model):
    rig = RIG.with_liquid(model=model)
    base = simulate(rig)
    assert 1.0 <= base.settling_time_s <= 1.8  # thesis §3.2.2
    assert simulate(rig, LINEAR_ZV).residual_slosh_m == pytest.approx(base.residual_slosh_m, rel=0.05)  # §4.1
    assert simulate(rig, THESIS_ZV).residual_slosh_m < base.residual_slosh_m  # §4.3
    ref = simulate_reference(rig, THESIS_ZV)
    assert simulate(rig, THESIS_ZV).residual_slosh_m == pytest.approx(ref.residual_slosh_m, rel=1e-3)


def test_more_modes_change_the_residual_by_less_than_one_percent():
    # DESIGN.md "Liquid": the default (excited modes up to 10 Hz) is converged in the residual to < 1 %
    base = simulate(RIG, THESIS_ZV)
    more = simulate(RIG.with_liquid(max_frequency_hz=20.0), THESIS_ZV)
    assert more.residual_slosh_m == pytest.approx(base.residual_slosh_m, rel=0.01)
    assert RIG.with_liquid(max_frequency_hz=20.0).modes().count > RIG.modes().count
