"""Issue 13, "metrics that mean what they say": move end, settle tolerance, residual after the move.

The move ends when the shaped command reaches its final value; with ``settle_tolerance_m``
the axis is settled when its position stays within the tolerance of the target after the
move ends; the residual slosh is the largest wall elevation after both, and never before
the move ends (also with the thesis's ±2 % rule). Batched profile moves equal single runs.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper.rig import preset
from sloshshaper.shapers import SCurveProfile, Shaper, TrapezoidProfile, make_shaper
from sloshshaper.simulate import simulate, simulate_batch, simulate_prescribed
from sloshshaper.simulate.metrics import (
    THESIS_RULE,
    SettleRule,
    move_end_index,
    move_metrics,
    residual_slosh,
    rest_speed,
    sampled_max,
    settling_index,
    settling_time,
)

LAB = preset("thesis-lab")
#: the thesis rig judged by a tolerance in metres, with the automatic horizon
TOL3 = LAB.with_command(settle_tolerance_m=0.003, settle_fraction=None, duration_s=None)


def _tol(rig, tol_m):
    return rig.with_command(settle_tolerance_m=tol_m, settle_fraction=None)


# ---------------------------------------------------------------------------- numpy definitions
def test_tolerance_rule_on_signals_with_known_answers():
    t = np.linspace(0.0, 2.0, 201)
    x = 0.6 * np.minimum(t, 1.0)
    rule = SettleRule(tolerance_m=0.003)
    # the ramp reaches 0.6 − 0.003 at t = 0.995 s, before the move end (index 100, 1 s): T_s = move end
    assert settling_time(t, x, 0.6, rule=rule, move_end_index=100) == pytest.approx(1.0)
    assert settling_index(x, 0.6, rule=rule, move_end_index=100) == (-1, 0.0)
    # without the move end the crossing is interpolated between samples
    assert settling_time(t, x, 0.6, rule=rule) == pytest.approx(0.995, abs=1e-12)
    # an overshoot after the move: the last exit from ±3 mm around the target
    x2 = x + np.where(t > 1.0, 0.01 * np.exp(-(t - 1.0) / 0.1), 0.0)
    ts = settling_time(t, x2, 0.6, rule=rule, move_end_index=100)
    assert ts == pytest.approx(1.0 + 0.1 * math.log(0.01 / 0.003), abs=2e-3)
    # the last sample outside: not settled, k = N − 1
    assert settling_index(x + 0.01, 0.6, rule=rule, move_end_index=100)[0] == t.size - 1
    assert move_end_index(x) == 100 and move_end_index(np.zeros(4)) == 0


def test_residual_is_taken_after_the_move_end_under_both_rules():
    t = np.linspace(0.0, 4.0, 4001)
    x = 0.6 * np.minimum(t, 1.0)
    # large slosh while moving, small after t = 1.5 s; the move ends at 1.5 s (index 1500)
    wall = np.where(t < 1.5, 0.05, 0.01) * np.cos(2 * np.pi * 2.5 * t)
    # thesis: T_s = 0.98 s (±2 % of 0.6 m around the rest position), before the move end
    assert settling_time(t, x, 0.6) == pytest.approx(0.98, abs=1e-12)
    assert residual_slosh(wall, x, 0.6) == pytest.approx(0.05, rel=1e-6)  # no move end given
    for rule in (THESIS_RULE, SettleRule(tolerance_m=0.001)):
        assert residual_slosh(wall, x, 0.6, rule=rule, move_end_index=1500) == pytest.approx(0.01, rel=1e-6)


def test_settle_rule_is_validated():
    for bad in ({}, {"tolerance_m": 0.001, "fraction": 0.02}, {"tolerance_m": -1.0}, {"fraction": 1.5}):
        with pytest.raises(ValueError):
            SettleRule(**bad)
    assert SettleRule.of(LAB.command) == THESIS_RULE
    assert SettleRule.of(preset("belt-servo").command).tolerance_m == 0.001


# ---------------------------------------------------------------------------- the engine
def test_settle_tolerance_in_metres_is_honoured():
    # Kp 20 V/m: static friction holds the cart 3.4 mm past the target (inside the dead band
    # μ_s·N / (C1·Kp) ≈ 3.9 mm). Judged with 1 mm it is not settled, with 5 mm it is.
    rig = TOL3.with_controller(kp_v_per_m=20.0)
    tight, loose = simulate(_tol(rig, 0.001)), simulate(_tol(rig, 0.005))
    err = tight.final_error_m
    assert 0.001 < abs(err) < 0.005 and loose.final_error_m == err
    assert not tight.settled and math.isnan(tight.residual_slosh_m)
    assert "±1 mm tolerance" in tight.not_settled_reason and "target" in tight.not_settled_reason
    d = tight.to_dict()
    assert d["residual_slosh_m"] is None and d["settling_time_s"] is None
    json.dumps(d, allow_nan=False)
    assert loose.settled and loose.not_settled_reason is None
    # the settling time is the last exit from ±5 mm around the target, after the move end
    k = int(np.flatnonzero(np.abs(loose.x_m - 0.6) > 0.005)[-1])
    assert loose.t_s[k] <= loose.settling_time_s <= loose.t_s[k + 1]
    b = simulate_batch(_tol(rig, 0.001), np.array([[1.0]]), np.array([[0.0]]))
    assert not b.settled[0] and "±1 mm tolerance" in b.not_settled_reason(0)
    b = simulate_batch(_tol(rig, 0.005), np.array([[1.0]]), np.array([[0.0]]))
    assert b.settled[0] and b.residual_slosh_m[0] == pytest.approx(loose.residual_slosh_m, rel=1e-12)


def test_issue_case_cart_settled_in_the_band_before_the_trapezoid_ends():
    # the thesis rule's ±2 % of 1.2 m (24 mm) holds the cart before a ZVD-shaped 1.2 m trapezoid
    # ends (issue 13): the residual must not include the braking slosh
    rig = LAB.with_command(distance_m=1.2, duration_s=None)
    move = TrapezoidProfile(1.2, 0.5, 1.0)
    m = LAB.modes()
    zvd = make_shaper("zvd", float(m.frequencies_hz[0]), float(m.damping_ratios[0]))
    r = simulate(rig, zvd, command=move)
    assert r.settled and r.settling_time_s < r.move_end_s
    k = round(r.move_end_s / r.dt_s)
    assert r.residual_slosh_m == pytest.approx(sampled_max(r.wall_elevation_m[k:]), rel=1e-12)
    ks = int(np.floor(r.settling_time_s / r.dt_s))
    assert sampled_max(r.wall_elevation_m[ks:]) > 1.2 * r.residual_slosh_m  # what it used to report


def test_engine_metrics_equal_the_numpy_definitions():
    f, z = (float(v[0]) for v in (LAB.modes().frequencies_hz, LAB.modes().damping_ratios))
    for rig in (TOL3, LAB):
        for sh, cmd in ((None, None), (make_shaper("zv", f, z), TrapezoidProfile(0.6, 0.5, 2.0))):
            r = simulate(rig, sh, command=cmd, keep_nodes=True)
            rule = SettleRule.of(rig.command)
            k_end = round(r.move_end_s / r.dt_s)
            mm = move_metrics(r.t_s, r.x_m, r.v_m_per_s, r.wall_elevation_m, r.node_elevation_m, r.distance_m,
                              rest_speed(rig.friction.stick_velocity_m_per_s), stuck=True, rule=rule,
                              move_end_index=k_end)
            assert r.settled and mm.settled
            assert mm.settling_time_s == pytest.approx(r.settling_time_s, abs=1e-12)
            assert mm.residual_slosh_m == pytest.approx(r.residual_slosh_m, rel=1e-12)


def test_outputs_name_the_definitions_used():
    for rig in (LAB, TOL3):
        r = simulate(rig)
        d = r.to_dict()
        assert set(d["definitions"]) == {"move_end", "settled", "residual"}
        assert rig.command.settle_rule in d["definitions"]["settled"]
        assert d["move_end_s"] == 0.0
        b = simulate_batch(rig, np.array([[0.5, 0.5]]), np.array([[0.0, 0.2]]))
        assert b.definitions == r.definitions and b.to_dict()["definitions"] == d["definitions"]
        assert b.move_end_s.tolist() == [0.2] and b.added_time_s.tolist() == [0.2]
        json.dumps(b.to_dict(), allow_nan=False)
    thesis = simulate(LAB).definitions["settled"]
    assert "2 %" in thesis and "1 mm" not in thesis


def test_default_move_is_the_rigs_profile():
    rig = TOL3.with_command(move="trapezoid", velocity_m_per_s=0.5, acceleration_m_per_s2=2.0)
    prof = rig.command.profile()
    r, p = simulate(rig), simulate(rig, command=prof)
    assert np.array_equal(r.x_cmd_m, p.x_cmd_m) and r.residual_slosh_m == p.residual_slosh_m
    assert r.move_end_s == pytest.approx(prof.duration_s, abs=r.dt_s)
    step = simulate(TOL3)  # a step rig: the shaped step
    assert step.x_cmd_m[0] == 0.6 and step.move_end_s == 0.0


# ---------------------------------------------------------------------------- property
_profiles = st.one_of(
    st.builds(TrapezoidProfile, st.floats(0.1, 0.8), st.floats(0.2, 1.0), st.floats(0.5, 4.0)),
    st.builds(SCurveProfile, st.floats(0.1, 0.8), st.floats(0.2, 1.0), st.floats(0.5, 4.0),
              st.floats(5.0, 50.0)),
)


@st.composite
def _shapers(draw):
    n = draw(st.integers(1, 3))
    a = np.array(draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n)))
    steps = sorted(draw(st.lists(st.integers(1, 80), min_size=n - 1, max_size=n - 1, unique=True)))
    return Shaper(a / a.sum(), np.array([0.0, *steps]) * 0.01)


@given(profile=st.one_of(st.none(), _profiles), shaper=st.one_of(st.none(), _shapers()),
       tolerance=st.booleans())
@settings(max_examples=30, deadline=None)
def test_residual_is_never_taken_before_the_move_ends(profile, shaper, tolerance):
    rig = TOL3 if tolerance else LAB.with_command(duration_s=None)
    r = simulate(rig, shaper, command=profile)
    # the move end is the command's last change (the shaped profile, or the last impulse)
    cmd = np.asarray(r.x_cmd_m)
    k_end = move_end_index(cmd)
    assert r.move_end_s == pytest.approx(k_end * r.dt_s, abs=1e-12)
    if not r.settled:
        return
    assert r.residual_slosh_m <= sampled_max(r.wall_elevation_m[k_end:]) * (1 + 1e-12) + 1e-15
    if tolerance:
        assert r.settling_time_s >= r.move_end_s - 1e-12
    # and the ideal axis (the tank follows the shaped command) by the numpy definitions
    p = simulate_prescribed(rig, cmd, duration_s=float(r.t_s[-1]), dt_s=r.dt_s)
    if p.settled:
        assert p.move_end_s == r.move_end_s
        assert p.residual_slosh_m <= sampled_max(p.wall_elevation_m[k_end:]) * (1 + 1e-12) + 1e-15


# ---------------------------------------------------------------------------- batched profiles
def test_batched_profile_moves_equal_single_runs():
    rig = TOL3
    move = TrapezoidProfile(0.6, 0.5, 2.0)
    rng = np.random.default_rng(13)
    amps, times = np.zeros((6, 3)), np.zeros((6, 3))
    for b in range(6):
        n = 1 + b % 3
        a = rng.uniform(0.1, 1.0, n)
        amps[b, :n] = a / a.sum()
        times[b, 1:n] = np.sort(rng.uniform(0.005, 0.9, n - 1))
    fills = np.array([0.04, 0.03, 0.04, 0.05, 0.04, 0.03])
    m = simulate_batch(rig, amps, times, command=move, fills_m=fills, duration_s=5.0)
    for b in range(6):
        keep = amps[b] != 0.0
        sh = Shaper(amps[b, keep], times[b, keep])
        r = simulate(rig.with_fill(float(fills[b])), sh, command=move, duration_s=5.0, dt_s=m.dt_s)
        assert bool(m.settled[b]) == r.settled
        for name in ("settling_time_s", "residual_slosh_m"):
            if r.settled:
                assert getattr(m, name)[b] == pytest.approx(getattr(r, name), rel=1e-9, abs=1e-12), name
        for name in ("peak_slosh_m", "final_position_m", "saturation_time_s"):
            assert getattr(m, name)[b] == pytest.approx(getattr(r, name), rel=1e-9, abs=1e-12), name
        assert m.move_end_s[b] == pytest.approx(r.move_end_s, abs=1e-12)
        assert m.added_time_s[b] == pytest.approx(r.extra["profile"].added_move_time_s, abs=1e-9)


def test_batch_uses_the_rigs_profile_by_default():
    rig = TOL3.with_command(move="trapezoid", velocity_m_per_s=0.5, acceleration_m_per_s2=2.0)
    a, t = np.array([[0.5, 0.5]]), np.array([[0.0, 0.2]])
    m, p = simulate_batch(rig, a, t), simulate_batch(rig, a, t, command=rig.command.profile())
    assert m.residual_slosh_m[0] == p.residual_slosh_m[0] and m.added_time_s[0] == pytest.approx(0.2)
    with pytest.raises(ValueError, match="must be a motion Profile"):
        simulate_batch(rig, a, t, command=np.zeros(10))


def test_the_scipy_reference_path_follows_the_same_rule():
    from sloshshaper.simulate import simulate_reference

    zv = Shaper([0.5, 0.5], [0.0, 0.19])
    for rig in (TOL3.with_command(duration_s=4.0), LAB):
        e, r = simulate(rig, zv), simulate_reference(rig, zv, duration_s=float(rig.command.duration_s))
        assert e.settled and r.settled and r.move_end_s == e.move_end_s == pytest.approx(0.19)
        assert r.definitions == e.definitions
        assert r.settling_time_s == pytest.approx(e.settling_time_s, abs=2e-3)
        assert r.residual_slosh_m == pytest.approx(e.residual_slosh_m, rel=2e-2)


def test_the_engine_records_the_kernel_metrics_it_embeds():
    # numba's cache of an engine kernel is keyed by engine.py's content only: a change of
    # kernel_metrics.py must change engine.py too, or cached kernels keep the old metrics
    import hashlib
    from pathlib import Path

    from sloshshaper.simulate import engine, kernel_metrics

    digest = hashlib.sha256(Path(kernel_metrics.__file__).read_bytes()).hexdigest()[:16]
    assert engine.KERNEL_METRICS_SHA256 == digest, (
        f"kernel_metrics.py changed: set engine.KERNEL_METRICS_SHA256 = {digest!r} (invalidates the "
        "numba cache of the engine's kernels)"
    )


def test_the_engine_records_the_system_constants_it_embeds():
    # the state layout, kinds and regimes imported from system.py are compiled into the kernels
    # as literals; numba's cache does not see system.py, so the engine records their values
    import ast
    import hashlib
    from pathlib import Path

    from sloshshaper.simulate import engine, system

    tree = ast.parse(Path(engine.__file__).read_text(encoding="utf-8"))
    names = sorted(a.name for node in tree.body if isinstance(node, ast.ImportFrom)
                   and node.module == "sloshshaper.simulate.system" for a in node.names)
    assert "P_KP" in names and "KIND_SERVO" in names  # the import the digest covers was found
    text = ";".join(f"{k}={getattr(system, k)!r}" for k in names)
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    assert engine.SYSTEM_CONSTANTS_SHA256 == digest, (
        f"constants the engine imports from system.py changed: set engine.SYSTEM_CONSTANTS_SHA256 = "
        f"{digest!r} (invalidates the numba cache of the engine's kernels)"
    )
