"""SloshModes invariants and the analytic rectangular theory."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.liquid import rectangular_frequencies_hz, rectangular_modes


def test_thesis_table_2_1_analytic_column():
    # Thesis table 2-1, "Analytical" column (L = 0.1 m, h = 0.04 m), eq. 2-7.
    expected = [2.5762, 3.9255, 4.8368, 5.5878, 6.2476]
    assert rectangular_frequencies_hz(0.1, 0.04, 5).round(4).tolist() == expected


@settings(max_examples=50, deadline=None)
@given(
    L=st.floats(0.02, 2.0),
    ratio=st.floats(0.05, 2.0),
    count=st.integers(1, 30),
)
def test_mass_balance_and_truncation(L, ratio, count):
    modes = rectangular_modes(L, 0.1, ratio * L, count=count)
    total = modes.impulsive_mass_kg + modes.sloshing_masses_kg.sum()
    assert total == pytest.approx(modes.liquid_mass_kg, rel=1e-12)
    cut = modes.truncated(max(1, count // 2))
    cut_total = cut.impulsive_mass_kg + cut.sloshing_masses_kg.sum()
    assert cut_total == pytest.approx(modes.liquid_mass_kg, rel=1e-12)
    assert np.all(cut.excited)


def test_static_wall_rise_tends_to_aL_over_2g():
    # Quasi-static free surface: slope a/g, wall rise a L / (2 g) (Ibrahim 2005, ch. 1).
    modes = rectangular_modes(0.1, 0.1, 0.04, count=2001)
    assert modes.static_wall_rise_per_accel == pytest.approx(0.1 / (2 * 9.81), rel=1e-3)


def test_force_coefficients_give_minus_m_liquid_a_quasi_statically():
    modes = rectangular_modes(0.1, 0.1, 0.04, count=201)
    a = 2.0
    eta = modes.wall_participation * a / modes.omegas**2
    force = -modes.impulsive_mass_kg * a - np.dot(modes.force_coefficients, eta)
    assert force == pytest.approx(-modes.liquid_mass_kg * a, rel=1e-12)


def test_bad_mass_balance_rejected():
    modes = rectangular_modes(0.1, 0.1, 0.04, count=3)
    import dataclasses

    with pytest.raises(SloshshaperError, match="must equal liquid_mass"):
        dataclasses.replace(modes, impulsive_mass_kg=modes.impulsive_mass_kg + 1e-3)
