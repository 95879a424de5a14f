"""Analytic sloshing theory: rectangular tank, spring–mass model, damping estimate, cylinder."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, special

from sloshshaper import SloshshaperError
from sloshshaper.liquid import (
    CYLINDER_XI_11,
    cylinder_frequencies_hz,
    cylinder_modes,
    cylinder_sloshing_masses,
    cylinder_wall_participation,
    laminar_damping_ratios,
    rectangular_frequencies_hz,
    rectangular_mass_heights,
    rectangular_modes,
    rectangular_sloshing_masses,
    rectangular_spring_constants,
    rectangular_spring_mass,
    rectangular_velocity_field,
    rectangular_wall_participation,
    static_wall_rise,
)

L, B, H = 0.1, 0.1, 0.04  # thesis lab tank
G = 9.81


def test_table_2_1_analytical_column():
    # Thesis table 2-1, "Analytical" column (eq. 2-7), Hz.
    assert rectangular_frequencies_hz(L, H, 5).round(4).tolist() == [2.5762, 3.9255, 4.8368, 5.5878, 6.2476]


def test_thesis_quoted_first_two_frequencies():
    # Thesis §3.2: "The Theoretical (closed-form solution) values of the first and second mode ... 2.57 Hz
    # and 3.93 Hz". Table 2-1 and §3.2 count every mode n = 1, 2, ... although eq. 2-7 writes (2n − 1):
    # 3.93 Hz is the symmetric n = 2 mode, which lateral motion does not excite in linear theory.
    f = rectangular_frequencies_hz(L, H, 3)
    assert f[0] == pytest.approx(2.576, abs=5e-4) and f[1] == pytest.approx(3.93, abs=5e-3)


def test_participation_sum_is_the_static_wall_rise():
    n_modes = 20001
    gam = rectangular_wall_participation(L, H, n_modes)
    w2 = (2 * np.pi * rectangular_frequencies_hz(L, H, n_modes)) ** 2
    assert np.sum(gam / w2) == pytest.approx(L / (2 * G), rel=1e-4)  # 1/n² tail ~ 1/n_modes
    assert static_wall_rise(L, 1.0) == pytest.approx(L / (2 * G))


def test_masses_sum_below_liquid_mass_and_modes_balance():
    m = rectangular_sloshing_masses(L, B, H, 41)
    assert 0 < m.sum() < 1000 * L * B * H
    modes = rectangular_modes(L, B, H, count=12)
    total = modes.impulsive_mass_kg + modes.sloshing_masses_kg.sum()
    assert total == pytest.approx(modes.liquid_mass_kg, rel=1e-12)


def test_springs_are_mass_times_omega_squared():
    k = rectangular_spring_constants(L, B, H, 7)
    m = rectangular_sloshing_masses(L, B, H, 7)
    w2 = (2 * np.pi * rectangular_frequencies_hz(L, H, 7)) ** 2
    np.testing.assert_allclose(k, m * w2, rtol=1e-12)
    assert np.all(k[1::2] == 0)


def _wall_pressure_moments(n: int, h: float):
    """Force and moments of p = cos(kx) cosh(k(z+h)) on the walls (and the bottom), by quadrature."""
    k = n * np.pi / L
    prof = lambda s: np.cosh(k * s)  # noqa: E731 — s = height above the bottom
    force = 2 * integrate.quad(prof, 0, h)[0]  # |p(L) − p(0)| = 2 cosh for odd n
    moment_walls = 2 * integrate.quad(lambda s: s * prof(s), 0, h)[0]
    moment_bottom = -integrate.quad(lambda x: (x - L / 2) * np.cos(k * x), 0, L)[0]
    return force, moment_walls, moment_bottom


@pytest.mark.parametrize("h", [0.01, 0.04, 0.1])
def test_mass_heights_give_the_pressure_moment(h):
    H_wall = rectangular_mass_heights(L, h, 5)
    H_all = rectangular_mass_heights(L, h, 5, include_bottom=True)
    for n in (1, 3, 5):
        F, Mw, Mb = _wall_pressure_moments(n, h)
        assert H_wall[n - 1] == pytest.approx(Mw / F, rel=1e-9)
        assert H_all[n - 1] == pytest.approx((Mw + Mb) / F, rel=1e-9)


def test_spring_mass_model_keeps_centre_of_gravity_and_force():
    sm = rectangular_spring_mass(L, B, H, 3)
    assert sm.impulsive_mass_kg * sm.impulsive_height_m + np.dot(sm.masses_kg, sm.heights_m) == pytest.approx(
        sm.liquid_mass_kg * H / 2
    )
    # force equivalence with the SloshModes convention, η_n = −Γ_n u_n (modes module docstring)
    modes = rectangular_modes(L, B, H, count=6).truncated()
    rng = np.random.default_rng(0)
    u, a = rng.normal(size=3) * 1e-3, 0.4
    eta = -modes.wall_participation * u
    assert sm.force(a, u) == pytest.approx(modes.liquid_force(a, eta), rel=1e-12)


def test_force_coefficient_from_wall_pressure_integration():
    # c_n = m_n ω_n²/Γ_n must equal the wall force of the mode per unit wall elevation:
    # p = ρgη cos(kx) cosh(k(z+h))/cosh(kh)  ->  F = −2ρgBη tanh(kh)/k
    modes = rectangular_modes(L, B, H, count=9)
    for n in (1, 3, 5, 7, 9):
        k = n * np.pi / L
        expected = 2 * 1000 * G * B * np.tanh(k * H) / k
        assert modes.force_coefficients[n - 1] == pytest.approx(expected, rel=1e-12)


def test_analytic_velocity_field_satisfies_boundary_conditions():
    for mode in (1, 2, 3):
        v = rectangular_velocity_field(L, H, mode, grid=(11, 6))
        at_wall = (v.x_m == 0) | (v.x_m == L)
        at_bottom = v.z_m == -H
        assert np.max(np.abs(v.u[at_wall])) < 1e-12 * v.speed.max()
        assert np.max(np.abs(v.w[at_bottom])) < 1e-12 * v.speed.max()
        # surface: vertical velocity = ω·η, η = cos(kx) with wall value 1
        top = v.z_m == 0
        k = mode * np.pi / L
        np.testing.assert_allclose(v.w[top], 2 * np.pi * v.frequency_hz * np.cos(k * v.x_m[top]), atol=1e-12)


def test_laminar_damping_lower_bound_properties():
    z = laminar_damping_ratios(L, B, H, 5)
    assert np.all(z > 0)
    # ζ ∝ √ν exactly; wider tank -> less wall area per volume -> less damping
    z4 = laminar_damping_ratios(L, B, H, 5, kinematic_viscosity=4.0e-6)
    np.testing.assert_allclose(z4, 2 * z, rtol=1e-12)
    assert np.all(laminar_damping_ratios(L, 1.0, H, 5) < z)
    # it is a floor: below the thesis's fitted ζ_K ω/2 (ζ_K = 0.0025 s, thesis §3.2) for the first mode
    w1 = 2 * np.pi * rectangular_frequencies_hz(L, H, 1)[0]
    assert z[0] < 0.0025 * w1 / 2


def test_cylinder_first_root_and_frequency_law():
    assert CYLINDER_XI_11 == pytest.approx(1.8412, abs=5e-5)  # Abramson NASA SP-106, ξ_11 = 1.841
    assert special.jvp(1, CYLINDER_XI_11) == pytest.approx(0.0, abs=1e-12)
    R, h = 0.04, 0.05
    f = cylinder_frequencies_hz(R, h, 3)
    assert f[0] == pytest.approx(np.sqrt(G * 1.8412 / R * np.tanh(1.8412 * h / R)) / (2 * np.pi), rel=1e-4)


def test_cylinder_first_mode_mass_deep_limit():
    # Abramson SP-106 / Dodge 2000: m_1/m_liq = 2 tanh(ξ h/R)/(ξ(ξ²−1) h/R) -> 0.4547 R/h for deep liquid
    R, h = 0.05, 0.5
    m1 = cylinder_sloshing_masses(R, h, 1)[0]
    assert m1 / (1000 * np.pi * R**2 * h) == pytest.approx(0.4547 * R / h, rel=1e-3)


def test_cylinder_participation_sum_and_force_coefficient():
    R, h = 0.04, 0.05
    n = 4000
    gam = cylinder_wall_participation(R, h, n)
    w2 = (2 * np.pi * cylinder_frequencies_hz(R, h, n)) ** 2
    assert np.sum(gam / w2) == pytest.approx(R / G, rel=1e-3)  # static rise a·R/g
    modes = cylinder_modes(R, h, count=5)
    xi = special.jnp_zeros(1, 5)
    # wall force of the mode per unit wall elevation: ∮∫ ρgη cosθ cosh(ξ(z+h)/R)/cosh(ξh/R) R dθ dz
    np.testing.assert_allclose(modes.force_coefficients, 1000 * G * np.pi * R**2 * np.tanh(xi * h / R) / xi,
                               rtol=1e-12)
    assert modes.shapes[0, -1] == pytest.approx(-1.0)  # front wall moves opposite to the rear wall
    assert modes.length_m == pytest.approx(2 * R)


@settings(max_examples=40, deadline=None)
@given(length=st.floats(0.01, 5.0), ratio=st.floats(0.01, 3.0), width=st.floats(0.01, 2.0))
def test_rectangular_modes_invariants(length, ratio, width):
    h = ratio * length
    m = rectangular_modes(length, width, h, count=30)
    assert m.impulsive_mass_kg >= 0
    assert m.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(m.liquid_mass_kg, rel=1e-9)
    assert m.static_wall_rise_per_accel < length / (2 * G)
    assert m.static_wall_rise_per_accel > 0.98 * length / (2 * G)  # 30 modes: tail below 2 %
    assert np.all(np.diff(m.frequencies_hz) > 0)


@pytest.mark.parametrize("bad", [dict(length=0.0), dict(fill=-1.0), dict(width=float("nan"))])
def test_bad_sizes_are_rejected(bad):
    args = dict(length=L, width=B, fill=H) | bad
    with pytest.raises(SloshshaperError):
        rectangular_spring_constants(args["length"], args["width"], args["fill"])
