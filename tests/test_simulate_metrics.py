"""Metric definitions (DESIGN.md "Metrics") on signals with known answers."""

import numpy as np
import pytest

from sloshshaper.simulate.metrics import (
    freeboard_margin,
    peak_slosh,
    residual_slosh,
    sampled_max,
    settling_index,
    settling_time,
)


def test_settling_time_of_a_ramp_is_the_band_entry():
    t = np.linspace(0.0, 2.0, 201)
    x = 0.6 * np.minimum(t, 1.0)
    # enters the ±2 % band (0.012 m) of 0.6 m at t = 1 − 0.012/0.6 = 0.98 s (interpolated between samples)
    assert settling_time(t, x, 0.6) == pytest.approx(0.98, abs=1e-12)
    assert settling_index(np.full(5, 0.3), 0.6) == (-1, 0.0)


def test_residual_after_settling_only():
    t = np.linspace(0.0, 4.0, 4001)
    x = 0.6 * np.minimum(t, 1.0)
    wall = np.where(t < 0.98, 0.05, 0.01) * np.cos(2 * np.pi * 2.5 * t)
    assert residual_slosh(wall, x, 0.6) == pytest.approx(0.01, rel=1e-6)
    nodes = np.column_stack([wall, -wall * 0.5])
    assert peak_slosh(nodes) == pytest.approx(0.05, rel=1e-6)
    assert peak_slosh(nodes, wall, 0.2) == 0.2
    assert freeboard_margin(0.04, 0.05) == pytest.approx(-0.01)


def test_refined_maximum_converges_faster_than_the_sampled_one():
    f = 2.578  # Hz, the first lab-tank mode (thesis table 2-1)
    phases = np.random.default_rng(7).uniform(0, 2 * np.pi, 200)
    hs = np.array([0.02, 0.01, 0.005, 0.0025])
    raw, ref = [], []
    for h in hs:
        t = np.arange(0.0, 0.5, h)
        r0, r1 = [], []
        for ph in phases:
            w = np.cos(2 * np.pi * f * t + ph)
            r0.append(1.0 - np.max(np.abs(w)))
            r1.append(abs(1.0 - sampled_max(w)))
        raw.append(np.mean(r0))
        ref.append(np.mean(r1))
    p_raw = np.polyfit(np.log(hs), np.log(raw), 1)[0]
    p_ref = np.polyfit(np.log(hs), np.log(ref), 1)[0]
    assert 1.8 < p_raw < 2.2  # plain sampling: O(h²)
    assert p_ref > 3.5  # parabola through three samples: O(h⁴) for a smooth extremum
    assert ref[-1] < 1e-7


def test_a_cart_still_moving_at_the_end_is_not_settled():
    # DESIGN.md "Metrics": T_s is measured against the final *rest* position. A 1 km move on
    # the thesis rig is still at the voltage limit after 6 s; 2 % of the distance (20 m) exceeds
    # the way it travelled, so without the rest condition it looked "settled at 0 s".
    from sloshshaper.rig import preset
    from sloshshaper.simulate import simulate, simulate_batch, simulate_reference

    rig = preset("thesis-lab")
    long_move = rig.with_command(distance_m=1000.0)
    r = simulate(long_move, duration_s=6.0)
    assert abs(r.v_m_per_s[-1]) > 0.5 and not r.settled
    ref = simulate_reference(long_move, duration_s=6.0)
    assert not ref.settled
    b = simulate_batch(long_move, np.array([[1.0]]), np.array([[0.0]]), duration_s=6.0)
    assert not b.settled[0]
    # the ordinary move still settles on every path
    assert simulate(rig).settled and simulate_reference(rig).settled


def test_is_settled_rule():
    from sloshshaper.simulate.metrics import is_settled, rest_speed

    assert is_settled(1.3, 6.0, 0.0, rest_speed(0.025))
    assert not is_settled(1.3, 6.0, 0.03, rest_speed(0.025))  # still moving
    assert not is_settled(5.8, 6.0, 0.0, rest_speed(0.025))  # entered the band in the last 10 %
    assert is_settled(5.8, 6.0, 0.5, rest_speed(0.025), stuck=True)
    assert rest_speed(0.0) == 1e-6
