"""The compiled engine's regime matrices and propagators against a plain numpy transcription.

``regime_matrices`` below is the oracle: the equations of :mod:`sloshshaper.simulate.system`
written out with numpy, independent of the numba code in :mod:`sloshshaper.simulate.engine`.
"""

import numpy as np
import pytest
from scipy.linalg import expm

from sloshshaper.rig import preset
from sloshshaper.simulate import engine
from sloshshaper.simulate.simulator import SUBSTEP_LEVELS
from sloshshaper.simulate.system import CONST, LIN, OPEN, STUCK, CoupledSystem

RIG = preset("thesis-lab")


def regime_matrices(
    regime: int, c1: float, c2: float, mass: float, kp: float,
    omega: np.ndarray, zeta: np.ndarray, gamma: np.ndarray, coef: np.ndarray, damp_cart: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) of ``ẏ = A y + b f`` in one regime; see :mod:`sloshshaper.simulate.system`."""
    n = omega.size
    d = 4 + 2 * n
    ie, id_, ic, icd = 2, 2 + n, 2 + 2 * n, 3 + 2 * n
    a = np.zeros((d, d))
    b = np.zeros(d)
    a[ic, icd] = 1.0
    for i in range(n):
        a[ie + i, id_ + i] = 1.0
        a[id_ + i, ie + i] = -omega[i] ** 2
        a[id_ + i, id_ + i] = -2.0 * zeta[i] * omega[i]
    if regime == STUCK:
        return a, b
    kc = {LIN: c1 * kp, CONST: 0.0, OPEN: c1}[regime]
    kx = c1 * kp if regime == LIN else 0.0
    # acceleration row: a_cart = (kc c - kx x - c2 v - sum (coef eta + d etadot) + f) / M, with the
    # modes' damping force d_n = 2 zeta_n c_n / omega_n (the liquid's momentum balance)
    acc = np.zeros(d)
    acc[0] = -kx / mass
    acc[1] = -c2 / mass
    acc[ie:ie + n] = -coef / mass
    acc[id_:id_ + n] = -damp_cart * coef * 2.0 * zeta / omega / mass
    acc[ic] = kc / mass
    a[0, 1] = 1.0
    a[1, :] += acc
    b[1] = 1.0 / mass
    for i in range(n):
        a[id_ + i, :] += gamma[i] * acc
        b[id_ + i] = gamma[i] / mass
    return a, b


def _oracle(sys_: CoupledSystem, regime: int, kp: float) -> tuple[np.ndarray, np.ndarray]:
    return regime_matrices(
        regime, sys_.c1, sys_.c2, sys_.mass_kg, kp, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef,
        1.0 if sys_.damping_on_cart else 0.0,
    )


@pytest.mark.parametrize("rig", [RIG, RIG.with_fill(0.03).with_controller(kp_v_per_m=40.0),
                                 RIG.with_liquid(damping_on_cart=True)])
@pytest.mark.parametrize("regime", [LIN, CONST, OPEN, STUCK])
def test_engine_regime_matrix_is_the_numpy_oracle(rig, regime):
    sys_ = CoupledSystem.from_rig(rig)
    a, b = _oracle(sys_, regime, sys_.kp)
    d = sys_.dim
    aug = np.zeros((d + 1, d + 1))
    engine._regime_matrix(regime, sys_.params(0.01), sys_.omega, sys_.zeta, sys_.gamma, sys_.coef,
                          sys_.kp, aug)
    np.testing.assert_allclose(aug[:d, :d], a, rtol=1e-14, atol=0.0)  # the same terms, reassociated
    np.testing.assert_allclose(aug[:d, d], b, rtol=1e-15, atol=0.0)  # γ·(1/M) against γ/M
    assert not aug[d].any()


@pytest.mark.parametrize("regime", [LIN, CONST, OPEN, STUCK])
def test_engine_propagators_are_the_exponential_of_the_oracle(regime):
    sys_ = CoupledSystem.from_rig(RIG)
    h = 0.01
    prm = sys_.params(h)
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    a, b = _oracle(sys_, regime, sys_.kp)
    d = sys_.dim
    aug = np.zeros((d + 1, d + 1))
    aug[:d, :d] = a
    aug[:d, d] = b
    for lev in (0, 3, SUBSTEP_LEVELS):
        e = expm(aug * h / 2**lev)
        np.testing.assert_allclose(phi[regime, lev], e[:d, :d], rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(g[regime, lev], e[:d, d], rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize("rig", [RIG, RIG.with_liquid(damping_on_cart=True)])
@pytest.mark.parametrize("regime", [LIN, CONST, OPEN, STUCK])
def test_engine_probe_rows_are_the_exponential_of_the_oracle(rig, regime):
    """The probe levels (engine._fill_probes): x, ẋ, the liquid's force Σ c_n η_n + d_n η̇_n and the
    channel at s_j = j·h/2**SUB_NEAR, from scipy's expm of the oracle's augmented matrix."""
    sys_ = CoupledSystem.from_rig(rig)
    h = 0.01
    phi, g = engine.build_tables(sys_.params(h), sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    assert phi.shape[1] == g.shape[1] == SUBSTEP_LEVELS + 1 + engine.N_PROBES
    a, b = _oracle(sys_, regime, sys_.kp)
    d, n = sys_.dim, sys_.omega.size
    aug = np.zeros((d + 1, d + 1))
    aug[:d, :d] = a
    aug[:d, d] = b
    damp = 2.0 * sys_.zeta / sys_.omega * sys_.coef * (1.0 if sys_.damping_on_cart else 0.0)
    for j in range(1, engine.N_PROBES + 1):
        e = expm(aug * h * j / 2**engine.SUB_NEAR)
        rows = e[:d + 1]
        want = {0: rows[0], 1: rows[1], 2: sys_.coef @ rows[2:2 + n] + damp @ rows[2 + n:2 + 2 * n],
                d - 2: rows[d - 2]}
        lev = SUBSTEP_LEVELS + j
        for row, w in want.items():
            scale = np.abs(w).max()
            np.testing.assert_allclose(phi[regime, lev, row], w[:d], rtol=0, atol=1e-11 * scale)
            np.testing.assert_allclose(g[regime, lev, row], w[d], rtol=0, atol=1e-11 * scale)


def test_engine_refuses_tables_of_other_levels():
    """The kernel does not check its indices: tables without the probe levels (or a g of other levels)
    are refused at the entry points, by run_batch/run_mixed and by run_single."""
    sys_ = CoupledSystem.from_rig(RIG)
    prm = sys_.params(0.01)
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    shapes = np.ones((sys_.omega.size, 1))
    modal = (sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, shapes)
    cut = SUBSTEP_LEVELS + 1
    for p, q in ((phi[:, :cut], g[:, :cut]), (phi, g[:, :cut])):
        with pytest.raises(ValueError, match="build_tables"):
            engine.run_batch(engine.KIND_CLOSED, prm, p, q, *modal, SUBSTEP_LEVELS, 10, 1,
                             np.zeros((1, 1), dtype=np.int64), np.ones((1, 1)), np.array([sys_.kp]), 0.1)
        with pytest.raises(ValueError, match="build_tables"):
            engine.run_single(engine.KIND_CLOSED, prm, p, q, *modal, SUBSTEP_LEVELS, 10, 1,
                              np.zeros(1, dtype=np.int64), np.ones(1), np.zeros(0), 0.1, False)
    with pytest.raises(ValueError, match="at least one mode"):
        engine.build_tables(prm, np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), SUBSTEP_LEVELS)
    with pytest.raises(ValueError, match="levels >= 2"):
        engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, 1)


def test_engine_gain_table_rebuilds_the_probe_levels():
    """_gain_table (a gain other than the rig's, in one mixed call) gives build_tables' tables at that gain,
    the probe levels included."""
    sys_ = CoupledSystem.from_rig(RIG)
    prm = sys_.params(0.01)
    args = (sys_.omega, sys_.zeta, sys_.gamma, sys_.coef)
    phi, g = engine.build_tables(prm, *args, SUBSTEP_LEVELS)
    other = prm.copy()
    other[engine.P_KP] = 2.0 * prm[engine.P_KP]
    phi_k, g_k = engine.build_tables(other, *args, SUBSTEP_LEVELS)
    out_phi, out_g = np.empty(phi.shape), np.empty(g.shape)
    engine._gain_table(prm, *args, float(other[engine.P_KP]), SUBSTEP_LEVELS, phi, g, out_phi, out_g)
    np.testing.assert_array_equal(out_phi, phi_k)
    np.testing.assert_array_equal(out_g, g_k)
    probes = slice(SUBSTEP_LEVELS + 1, None)
    assert np.abs(phi_k[LIN, probes] - phi[LIN, probes]).max() > 0  # the gain matters
