"""Rig parameter objects, the Rig aggregate and the thesis-lab preset."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.rig import (
    PRESETS,
    Cart,
    Command,
    Controller,
    Friction,
    Liquid,
    Motor,
    Rig,
    Tank,
    preset,
)


def test_thesis_lab_preset_has_appendix_a_values():
    r = preset("thesis-lab")
    # thesis appendix A, table A-1
    assert r.cart.mass_kg == 0.815
    assert (r.motor.rm_ohm, r.motor.km_v_s_per_rad, r.motor.kg, r.motor.pinion_radius_m) == (
        2.6, 0.00767, 3.7, 0.00635)
    assert (r.motor.t1, r.motor.t2) == (0.9, 1.1)  # volt / back-emf tuning factors
    assert r.friction.stick_velocity_m_per_s == 0.025
    assert r.friction.mu == 0.01 and r.friction.static_coefficient == 0.01
    assert r.controller.saturation_v == 5.0
    assert r.controller.kp_v_per_m == 25.0  # thesis §3.2.1
    assert r.controller.sample_period_s is None  # continuous, like the thesis's numerical model
    # thesis §3.1 (10 x 10 x 8 cm tank), §3.2.2 (4 cm of water, ζ_K = 0.0025)
    assert (r.tank.length_m, r.tank.width_m, r.tank.wall_height_m, r.tank.fill_m) == (0.1, 0.1, 0.08, 0.04)
    assert r.liquid.zeta_k_s == 0.0025 and r.liquid.mesh == (20, 20) and r.liquid.model == "fe"
    assert r.command.distance_m == 0.6 and r.command.time_resolution_s == 0.01  # §3.2.1, §4.3
    assert "thesis-lab" in PRESETS


def test_motor_constants_follow_eq_2_3_with_tuning():
    m = preset("thesis-lab").motor
    km, kg, rm, r = 0.00767, 3.7, 2.6, 0.00635  # thesis appendix A
    assert m.c1_n_per_v == pytest.approx(0.9 * km * kg / (rm * r), rel=1e-14)
    assert m.c2_n_s_per_m == pytest.approx(1.1 * km**2 * kg**2 / (rm * r**2), rel=1e-14)
    assert m.C1 == m.c1_n_per_v and m.C2 == m.c2_n_s_per_m


@given(
    rm=st.floats(0.1, 100), km=st.floats(1e-4, 1), kg=st.floats(0.1, 100), r=st.floats(1e-3, 0.1),
    t1=st.floats(0.1, 10), t2=st.floats(0.1, 10),
)
@settings(max_examples=50, deadline=None)
def test_motor_ratio_property(rm, km, kg, r, t1, t2):
    # C2 / C1 = (t2 / t1) · Km·Kg / r : the back-emf per volt of drive, independent of Rm
    m = Motor(rm, km, kg, r, t1, t2)
    assert m.c2_n_s_per_m / m.c1_n_per_v == pytest.approx(t2 / t1 * km * kg / r, rel=1e-12)


def test_normal_force_and_liquid_mass():
    r = preset("thesis-lab")
    assert r.liquid_mass_kg == pytest.approx(1000 * 0.1 * 0.1 * 0.04)
    assert r.normal_force_n == pytest.approx((0.815 + 0.4) * 9.81)
    assert r.coulomb_force_n == pytest.approx(0.01 * r.normal_force_n)
    r2 = r.with_fill(0.02)
    assert r2.normal_force_n == pytest.approx((0.815 + 0.2) * 9.81)


@pytest.mark.parametrize(
    ("build", "needle"),
    [
        (lambda: Cart(-1.0), "cart.mass_kg"),
        (lambda: Motor(0.0, 0.00767, 3.7, 0.00635), "motor.rm_ohm"),
        (lambda: Friction(mu=-0.1), "friction.mu"),
        (lambda: Friction(mu=0.02, mu_static=0.01), "friction.mu_static"),
        (lambda: Controller(kp_v_per_m=0.0), "controller.kp_v_per_m"),
        (lambda: Controller(25.0, saturation_v=-5.0), "controller.saturation_v"),
        (lambda: Controller(25.0, sample_period_s=0.0), "controller.sample_period_s"),
        (lambda: Tank(0.1, 0.1, 0.08, 0.08), "fill"),
        (lambda: Liquid(model="cfd"), "liquid.model"),
        (lambda: Liquid(mesh=(20,)), "liquid.mesh"),
        (lambda: Liquid(max_modes=0), "liquid.max_modes"),
        (lambda: Liquid(damping_ratio=1.0), "liquid.damping_ratio"),
        (lambda: Liquid(frequency_scale=0.0), "liquid.frequency_scale"),
        (lambda: Liquid(frequency_scale=-1.0), "liquid.frequency_scale"),
        (lambda: Liquid(frequency_scale=math.nan), "liquid.frequency_scale"),
        (lambda: Liquid(frequency_scale=math.inf), "liquid.frequency_scale"),
        (lambda: Liquid(frequency_scale="fast"), "liquid.frequency_scale"),
        (lambda: Liquid(frequency_scale=True), "liquid.frequency_scale"),
        (lambda: Command(distance_m=0.0), "command.distance_m"),
        (lambda: Command(time_resolution_s=-0.01), "command.time_resolution_s"),
    ],
)
def test_validation_names_the_field(build, needle):
    with pytest.raises(SloshshaperError, match=needle.replace(".", r"\.")):
        build()


def test_frozen_and_replace_friendly():
    r = preset("thesis-lab")
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.controller.kp_v_per_m = 30.0  # type: ignore[misc]
    r2 = dataclasses.replace(r, controller=dataclasses.replace(r.controller, kp_v_per_m=30.0))
    assert r2.controller.kp_v_per_m == 30.0 and r.controller.kp_v_per_m == 25.0
    assert r.with_controller(kp_v_per_m=30.0) == r2
    with pytest.raises(SloshshaperError, match=r"unknown controller field"):
        r.with_controller(kp=30.0)
    with pytest.raises(SloshshaperError, match=r"controller\.kp_v_per_m"):
        r.with_controller(kp_v_per_m=-1.0)
    lin = r.linear()
    assert not lin.friction.enabled and math.isinf(lin.controller.saturation_v)
    with pytest.raises(SloshshaperError, match=r"rig\.motor"):
        Rig(motor=None, cart=r.cart, friction=r.friction, controller=r.controller,  # type: ignore[arg-type]
            tank=r.tank, liquid=r.liquid, command=r.command)


def test_modes_retained_excited_and_cached():
    r = preset("thesis-lab")
    m = r.modes()
    assert m is r.modes()  # cached
    assert m.model == "fe" and m.count == 6  # DESIGN.md: 6 excited modes up to ~10 Hz
    assert m.excited.all() and m.frequencies_hz.max() <= 10.0
    assert m.frequencies_hz[0] == pytest.approx(2.5783, abs=5e-4)  # thesis table 2-1, "Present"
    a = r.with_liquid(model="analytic").modes()
    assert a.model == "analytic" and a.excited.all()
    assert a.frequencies_hz[0] == pytest.approx(2.5762, abs=5e-4)  # thesis table 2-1, "Analytical"
    assert r.with_liquid(max_modes=2).modes().count == 2
    m3 = r.with_fill(0.03).modes()
    assert m3.fill_m == 0.03 and m3.frequencies_hz[0] < m.frequencies_hz[0]
    assert m.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(r.liquid_mass_kg, rel=1e-9)


def test_unknown_preset():
    with pytest.raises(SloshshaperError, match="thesis-lab"):
        preset("nope")


@given(s=st.floats(0.5, 2.0), model=st.sampled_from(["fe", "analytic"]), ratio=st.booleans())
@settings(max_examples=25, deadline=None)
def test_frequency_scale_multiplies_the_retained_frequencies(s, model, ratio):
    """frequency_scale = s: the same retained modes, frequencies × s, masses kept (mass balance).

    Damping follows the scaled frequencies: ζ_n = ζ_K·(s·ω_n)/2 (thesis eq. 2-19 with the
    physical frequency); a modal damping_ratio stays as given.
    """
    r = preset("thesis-lab").with_liquid(model=model)
    if ratio:
        r = r.with_liquid(damping_ratio=0.02)
    one, scaled = r.modes(), r.with_liquid(frequency_scale=s).modes()
    assert scaled.count == one.count and scaled.model == one.model
    assert np.allclose(scaled.frequencies_hz, s * one.frequencies_hz, rtol=1e-13, atol=0.0)
    assert np.array_equal(scaled.sloshing_masses_kg, one.sloshing_masses_kg)
    assert np.array_equal(scaled.wall_participation, one.wall_participation)
    assert np.array_equal(scaled.shapes, one.shapes)
    assert scaled.impulsive_mass_kg == one.impulsive_mass_kg
    scaled_total = scaled.impulsive_mass_kg + scaled.sloshing_masses_kg.sum()
    assert scaled_total == pytest.approx(r.liquid_mass_kg, rel=1e-9)
    # the force coefficients m_n ω_n²/Γ_n follow ω_n²; with Γ_n kept the quasi-static wall rise
    # Σ Γ_n/ω_n² = L/(2g) becomes L/(2g·s²), as for a gravity s²·g (ω_n² ∝ g, Γ_n independent of g)
    assert np.allclose(scaled.force_coefficients, s**2 * one.force_coefficients, rtol=1e-12)
    rise = one.static_wall_rise_per_accel / s**2
    assert scaled.static_wall_rise_per_accel == pytest.approx(rise, rel=1e-12)
    # ... while a steady acceleration still pulls with the whole liquid mass: Σ c_n Γ_n/ω_n² = Σ m_n
    steady = scaled.force_coefficients @ (scaled.wall_participation / scaled.omegas**2)
    assert steady == pytest.approx(scaled.sloshing_masses_kg.sum(), rel=1e-12)
    if ratio:
        assert np.all(scaled.damping_ratios == 0.02)
    else:
        assert np.allclose(scaled.damping_ratios, 0.0025 * scaled.omegas / 2, rtol=1e-12)
        assert np.allclose(scaled.damping_ratios, s * one.damping_ratios, rtol=1e-12)


def test_frequency_scale_default_and_model_modes():
    r = preset("thesis-lab")
    assert r.liquid.frequency_scale == 1.0
    assert r.modes() is r.model_modes()  # s = 1 is the model as computed
    tuned = r.with_liquid(frequency_scale=0.985)
    assert tuned.modes() is tuned.modes()  # cached
    assert tuned.model_modes() is r.modes()  # the FE model is computed once for every s
    assert tuned.modes().frequencies_hz[0] == pytest.approx(0.985 * 2.5783, abs=5e-4)  # thesis table 2-1
    assert tuned != r and tuned.to_dict()["liquid"]["frequency_scale"] == 0.985
    # the selection by max_frequency_hz is made on the model: a mode scaled past it stays
    big = r.with_liquid(frequency_scale=1.3).modes()
    assert big.count == r.modes().count and big.frequencies_hz.max() > r.liquid.max_frequency_hz


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"kp_v_per_m": 1e308}, r"kp_v_per_m must be in \(0, 1e\+07\] V/m"),
        ({"kp_v_per_m": 0.0}, r"kp_v_per_m must be in \(0, 1e\+07\] V/m"),
        ({"sample_period_s": 1e308}, r"sample_period_s must be in \(0, 10\] s"),
    ],
)
def test_controller_refuses_gains_and_periods_the_engine_cannot_run(changes, match):
    """Issue 16 (reliability): Kp = 1e308 V/m never ended a move (a compiled loop no signal
    reaches); a controller period of 1e308 s overflowed the time grid (found by the fuzz suite)."""
    with pytest.raises(SloshshaperError, match=match):
        preset("thesis-lab").with_controller(**changes)
