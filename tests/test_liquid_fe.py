"""Q4 pressure finite element model of the liquid (issue 3, "What must be shown")."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal
from scipy.integrate import solve_ivp

from _dense import dense_blocks
from sloshshaper import SloshshaperError
from sloshshaper.liquid import (
    build_fe_model,
    fe_modes,
    rectangular_frequencies_hz,
    rectangular_modes,
    rectangular_sloshing_masses,
    rectangular_wall_participation,
    static_wall_rise,
)
from sloshshaper.liquid.fe import parse_mesh

L, B, H = 0.1, 0.1, 0.04  # thesis lab tank, table 2-1 (L = b = 0.1 m, H = 0.04 m)
G = 9.81


@pytest.fixture(scope="module")
def lab20():
    return build_fe_model(L, B, H, (20, 20))


def test_table_2_1_present_column(lab20):
    # Thesis table 2-1, "Present" column: 20 x 20 FE mesh of the lab tank, Hz.
    present = [2.5783, 3.9355, 4.8631, 5.6415, 6.3415]
    assert lab20.frequencies_hz[:5].round(4).tolist() == present
    # thesis §2.3.2: "a percentage error of about 1.5% up to the fifth mode" against eq. 2-7
    err5 = lab20.frequencies_hz[4] / rectangular_frequencies_hz(L, H, 5)[4] - 1
    assert err5 == pytest.approx(0.015, abs=5e-4)


def test_lumped_surface_matrix_gives_lower_frequencies_than_table(lab20):
    lumped = build_fe_model(L, B, H, (20, 20), lumped=True)
    assert np.all(lumped.frequencies_hz[:5] < lab20.frequencies_hz[:5])
    # the lumped model does NOT reproduce table 2-1: the thesis used the consistent matrix
    assert abs(lumped.frequencies_hz[0] - 2.5783) > 1e-3


def _rel_errors(nx: int, ny: int, lumped: bool, modes: int = 3) -> np.ndarray:
    fe = build_fe_model(L, B, H, (nx, ny), lumped=lumped).frequencies_hz[:modes]
    exact = rectangular_frequencies_hz(L, H, modes)
    return fe / exact - 1.0


@pytest.mark.parametrize("lumped", [False, True])
def test_second_order_convergence_to_analytic_law(lumped):
    # Q4 elements: eigenvalue error O(Δx²); fit the rate from a mesh sequence (same aspect).
    ns = np.array([10, 20, 40, 80])
    errs = np.array([_rel_errors(n, n, lumped) for n in ns])  # (meshes, modes)
    for k in range(errs.shape[1]):
        slope = np.polyfit(np.log(1.0 / ns), np.log(np.abs(errs[:, k])), 1)[0]
        assert 1.9 < slope < 2.1, (k, slope, errs[:, k])


@pytest.mark.parametrize("mesh", [(10, 10), (20, 20), (40, 16), (30, 60)])
def test_consistent_and_lumped_bracket_the_exact_frequencies(mesh):
    cons = _rel_errors(*mesh, lumped=False, modes=5)
    lump = _rel_errors(*mesh, lumped=True, modes=5)
    assert np.all(cons > 0) and np.all(lump < 0), (cons, lump)


@pytest.mark.parametrize("other", ["trailing", "separable"])
@pytest.mark.parametrize(("length", "fill", "mesh"), [(L, H, (20, 20)), (L, H, (60, 40)), (0.3, 0.5, (7, 3)),
                                                       (2.0, 0.05, (30, 16))])
def test_the_condensations_agree(length, fill, mesh, other):
    a = build_fe_model(length, B, fill, mesh, condensation="solve")  # block Cholesky, all m columns
    b = build_fe_model(length, B, fill, mesh, condensation=other)
    scale = np.abs(a.stiffness).max()
    np.testing.assert_allclose(b.stiffness, a.stiffness, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(b.load, a.load, rtol=0, atol=1e-11 * np.abs(a.load).max())
    assert b.impulsive_mass_kg == pytest.approx(a.impulsive_mass_kg, rel=1e-11)
    np.testing.assert_allclose(b.frequencies_hz, a.frequencies_hz, rtol=1e-11)


def test_auto_condensation_is_the_separable_one(lab20):
    sep = build_fe_model(L, B, H, (20, 20), condensation="separable")
    assert np.array_equal(sep.stiffness, lab20.stiffness) and np.array_equal(sep.load, lab20.load)


@settings(max_examples=30, deadline=None)
@given(length=st.floats(1e-3, 1e3), nx=st.integers(2, 60))
def test_closed_form_x_modes_solve_the_x_eigenproblem(length, nx):
    # oracle: scipy's dense generalized eigh of the 1-D linear-element matrices, free ends:
    # K = (1/dx) tridiag(-1, 2, -1), M = (dx/6) tridiag(1, 4, 1), their end diagonals halved
    import scipy.linalg as sla

    from sloshshaper.liquid.fe_separable import x_modes

    lam, v, w = x_modes(length, nx)
    dx = length / nx
    ends = np.r_[0.5, np.ones(nx - 1), 0.5]
    kx = (np.diag(2.0 * ends) - np.eye(nx + 1, k=1) - np.eye(nx + 1, k=-1)) / dx
    mx = (np.diag(4.0 * ends) + np.eye(nx + 1, k=1) + np.eye(nx + 1, k=-1)) * dx / 6.0
    ref = sla.eigh(kx, mx, eigvals_only=True)
    np.testing.assert_allclose(lam, ref, rtol=1e-9, atol=1e-12 * ref[-1])
    assert lam[0] == 0.0
    np.testing.assert_allclose(v.T @ mx @ v, np.eye(nx + 1), atol=1e-12)
    np.testing.assert_allclose(kx @ v, w * lam, atol=1e-11 * np.abs(kx).max() * np.abs(v).max())
    np.testing.assert_allclose(w, mx @ v, atol=1e-14 * np.abs(w).max())


@pytest.mark.parametrize(("length", "fill", "mesh"),
                         [(L, H, (20, 20)), (0.3, 0.5, (7, 3)), (5.0, 0.2, (12, 9))])
def test_nodal_pressure_solves_the_assembled_interior_system(length, fill, mesh):
    # oracle: the assembled K (fe._assemble) made dense, K_ii p_i = f_i a − K_is p_s by numpy's dense solve
    from sloshshaper.liquid.fe import _assemble, _wall_load

    nx, ny = mesh
    m = nx + 1
    K = dense_blocks(*_assemble(length, fill, nx, ny))
    ni = ny * m
    f = _wall_load(nx, ny, fill / ny, 1000.0)
    rng = np.random.default_rng(7)
    ps, accel = rng.normal(size=m) * 50.0, 0.8
    ref = np.linalg.solve(K[:ni, :ni], f[:ni] * accel - K[:ni, ni:] @ ps)
    got = build_fe_model(length, B, fill, mesh).nodal_pressure(ps, accel)
    np.testing.assert_allclose(got[:ni], ref, rtol=0, atol=1e-10 * np.abs(ref).max())
    np.testing.assert_array_equal(got[ni:], ps)


def test_the_separable_condensation_keeps_the_volume_mode_of_a_long_tank():
    # a uniform pressure is in K_c's null space (exactly, ∇p = 0); the block factorization keeps that
    # to 6e-8 of |K_c| here (1 km, 4 cm, 20x20: its rounding grows as eps·(L·ny/h)²), separation to rounding
    sep = build_fe_model(1000.0, B, 0.04, (20, 20))
    blk = build_fe_model(1000.0, B, 0.04, (20, 20), condensation="trailing")
    null = [np.abs(fe.stiffness.sum(axis=1)).max() / np.abs(fe.stiffness).max() for fe in (sep, blk)]
    assert null[0] < 1e-13 < 1e-9 < null[1]


def test_an_unknown_condensation_is_refused():
    with pytest.raises(SloshshaperError, match="condensation"):
        build_fe_model(L, B, H, (20, 20), condensation="dense")


def test_mass_balance_with_the_fe_impulsive_mass(lab20):
    m = lab20.modes()
    # the FE's own impulsive mass (B/ρ) f_iᵀK_ii⁻¹f_i, not a difference
    total = lab20.impulsive_mass_kg + m.sloshing_masses_kg.sum()
    assert total == pytest.approx(1000.0 * L * B * H, rel=1e-9)


def test_masses_and_participation_approach_analytic():
    m_an = rectangular_sloshing_masses(L, B, H, 5)[[0, 2, 4]]
    g_an = rectangular_wall_participation(L, H, 5)[[0, 2, 4]]
    errs = []
    for n in (10, 20, 40):
        m = build_fe_model(L, B, H, (n, n)).modes()
        ex = np.flatnonzero(m.excited)[:3]
        errs.append(
            np.concatenate([m.sloshing_masses_kg[ex] / m_an - 1.0, m.wall_participation[ex] / g_an - 1.0])
        )
    errs = np.abs(np.array(errs))
    assert np.all(errs[1:] < errs[:-1] / 3.0)  # converging (about 4x per halving)
    # first mode within 0.5 % on the modest 20 x 20 mesh (thesis eq. 2-8 and Γ_1 = 4/π tanh(πh/L))
    assert errs[1, 0] < 0.005 and errs[1, 3] < 0.005


def test_excited_modes_are_the_antisymmetric_ones(lab20):
    m = lab20.modes()
    assert m.excited.tolist() == [n % 2 == 1 for n in range(1, 21)]
    for n in range(m.count):
        sym = m.shapes[n, ::-1]  # shape mirrored about x = L/2
        expected = -m.shapes[n] if m.excited[n] else m.shapes[n]
        np.testing.assert_allclose(sym, expected, atol=1e-8)


def test_quasi_static_wall_rise_and_force(lab20):
    a = 0.7  # m/s², along +x
    ps = lab20.static_surface_pressure(a)  # direct bordered solve, no eigenvectors
    eta = lab20.surface_elevation(ps)
    assert eta[0] == pytest.approx(a * L / (2 * G), rel=1e-10)  # rear wall rises by a L/(2g)
    assert eta[0] == pytest.approx(static_wall_rise(L, a), rel=1e-10)
    np.testing.assert_allclose(eta, a * (L / 2 - lab20.surface_x_m) / G, atol=1e-14)
    assert lab20.force(ps, a) == pytest.approx(-1000.0 * L * B * H * a, rel=1e-10)
    # the same through the SloshModes convention: η_n = Γ_n a/ω_n²
    m = lab20.modes()
    assert m.static_wall_rise_per_accel == pytest.approx(L / (2 * G), rel=1e-10)
    eta_n = m.wall_participation * a / m.omegas**2
    assert m.liquid_force(a, eta_n) == pytest.approx(-m.liquid_mass_kg * a, rel=1e-10)


def test_force_and_elevation_match_the_modes_convention(lab20):
    rng = np.random.default_rng(3)
    m = lab20.modes(zeta_k_s=None)
    for _ in range(5):
        ps, a = rng.normal(size=21) * 50.0, float(rng.normal())
        q = lab20.vectors.T @ lab20.mass @ ps  # modal coordinates, zero mode first
        eta_n = lab20.vectors[0, 1:] * q[1:] / (1000.0 * G)
        assert m.liquid_force(a, eta_n) == pytest.approx(lab20.force(ps, a), rel=1e-9, abs=1e-12)
        volume_part = lab20.vectors[:, 0] * q[0] / (1000.0 * G)
        np.testing.assert_allclose(m.surface_elevation(eta_n) + volume_part, lab20.surface_elevation(ps),
                                   atol=1e-12)


def test_stiffness_proportional_damping_is_diagonal_in_modes(lab20):
    C = lab20.damping_matrix(0.0025)
    modal = lab20.vectors.T @ C @ lab20.vectors
    w = np.sqrt(lab20.omega2)
    np.testing.assert_allclose(modal, np.diag(0.0025 * w**2), atol=1e-8 * w.max() ** 2)
    np.testing.assert_allclose(lab20.modes().damping_ratios, 0.0025 * w[1:] / 2)  # ζ_n = ζ_K ω_n / 2
    assert np.all(lab20.modes(damping_ratio=0.02).damping_ratios == 0.02)


def _accel(t):
    """One unshaped move: accelerate then brake over 0.6 s (m/s²), then rest."""
    return np.where((t >= 0) & (t <= 0.6), 0.8 * np.sin(2 * np.pi * np.asarray(t) / 0.6), 0.0)


def _fe_direct_wall(fe, t):
    """Integrate M p̈ + ζ_K K_c ṗ + K_c p = b_c a(t) directly (no modes); wall elevation, m."""
    ns = fe.nx + 1
    Minv = np.linalg.inv(fe.mass)
    C = fe.damping_matrix(0.0025)
    A = np.block([[np.zeros((ns, ns)), np.eye(ns)], [-Minv @ fe.stiffness, -Minv @ C]])
    bb = np.concatenate([np.zeros(ns), Minv @ fe.load])

    def rhs(tt, y):
        return A @ y + bb * float(_accel(tt))

    y = np.zeros(2 * ns)
    out = []
    for span in ((0.0, 0.6), (0.6, t[-1])):  # split at the kink of a(t)
        sel = t[(t >= span[0]) & (t <= span[1]) & ~((t == span[0]) & (span[0] > 0))]
        sol = solve_ivp(rhs, span, y, method="DOP853", t_eval=sel, rtol=1e-10, atol=1e-12)
        out.append(sol.y[0])
        y = sol.y[:, -1]
    return np.concatenate(out) / (fe.density_kg_per_m3 * fe.gravity_m_per_s2)


def _analytic_superposition_wall(t):
    """Σ_n η_n with η_n'' + 2ζω η_n' + ω² η_n = Γ_n a, analytic modes (exact for piecewise-linear a)."""
    m = rectangular_modes(L, B, H, count=61, zeta_k_s=0.0025).truncated()
    a = _accel(t)
    total = np.zeros_like(t)
    for w, z, gam in zip(m.omegas, m.damping_ratios, m.wall_participation, strict=True):
        sys = signal.StateSpace([[0, 1], [-(w**2), -2 * z * w]], [[0], [gam]], [[1, 0]], [[0]])
        total += signal.lsim(sys, a, t)[1]
    # modes above the 61st respond quasi-statically: add their static share of a L/(2g) (static correction)
    return total + (L / (2 * G) - m.static_wall_rise_per_accel) * a


@pytest.mark.parametrize("mesh,tol", [((40, 20), 0.006), ((80, 40), 0.0015)])  # error falls ~4x per halving
def test_forced_wall_response_matches_analytic_superposition(mesh, tol):
    t = np.linspace(0.0, 2.5, 2501)
    ref = _analytic_superposition_wall(t)
    fe = build_fe_model(L, B, H, mesh)
    got = _fe_direct_wall(fe, t)
    err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
    assert err < tol, err


def _analytic_velocity(mode, x, z):
    """v = ∇p/(ρω) of p = ρg cos(kx) cosh(k(z+h))/cosh(kh) (Ibrahim 2005 §2.2), wall elevation 1 m."""
    k = mode * np.pi / L
    w = np.sqrt(G * k * np.tanh(k * H))
    c = G * k / (w * np.cosh(k * H))
    return -c * np.sin(k * x) * np.cosh(k * (z + H)), c * np.cos(k * x) * np.sinh(k * (z + H))


def test_velocity_field_converges_to_potential_flow():
    # the potential-flow field is tangent to walls and bottom, so convergence to it shows tangency too
    errs = []
    for mesh in ((20, 10), (40, 20), (80, 40)):
        fe = build_fe_model(L, B, H, mesh)
        e = []
        for mode in (1, 2, 3):
            v = fe.velocity_field(mode)
            u, w = _analytic_velocity(mode, v.x_m, v.z_m)
            e.append(max(np.abs(v.u - u).max(), np.abs(v.w - w).max()) / np.hypot(u, w).max())
        errs.append(e)
    errs = np.array(errs)
    assert np.all(errs[-1] < 0.01) and np.all(errs[1:] < errs[:-1] / 3), errs


def test_fe_modes_cache_and_damping_do_not_resolve():
    from sloshshaper.liquid.fe import _cached_modes

    before = _cached_modes.cache_info().hits
    a = fe_modes(L, B, H, (20, 20), zeta_k_s=0.0025)
    b = fe_modes(L, B, H, (20, 20), damping_ratio=0.03)
    assert _cached_modes.cache_info().hits >= before + 1
    np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    assert np.all(b.damping_ratios == 0.03)


@pytest.mark.parametrize("bad", ["20", "1x20", "20x1", "axb", "20x20x3", (0, 5), (2.5, 3)])
def test_bad_mesh_is_rejected(bad):
    with pytest.raises(SloshshaperError, match="mesh"):
        parse_mesh(bad)


@settings(max_examples=25, deadline=None)
@given(
    length=st.floats(0.02, 2.0),
    depth_ratio=st.floats(0.05, 2.0),
    width=st.floats(0.01, 1.0),
    nx=st.integers(2, 30),
    ny=st.integers(2, 16),
    lumped=st.booleans(),
)
def test_exact_invariants_on_any_mesh(length, depth_ratio, width, nx, ny, lumped):
    h = depth_ratio * length
    fe = build_fe_model(length, width, h, (nx, ny), lumped=lumped)
    m = fe.modes()
    m_liq = 1000.0 * length * width * h
    assert fe.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(m_liq, rel=1e-9)
    assert m.static_wall_rise_per_accel == pytest.approx(length / (2 * G), rel=1e-9)
    rise = fe.surface_elevation(fe.static_surface_pressure(1.0))[0]
    assert rise == pytest.approx(length / (2 * G), rel=1e-9)
    assert np.all(np.diff(m.frequencies_hz) > 0)
    assert m.excited.sum() == (nx + 1) // 2
