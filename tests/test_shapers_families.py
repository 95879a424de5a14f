"""Shaper families: published values pinned with their source, and every family's promise.

Residual vibration V is thesis eq. 1-5; f is the undamped natural frequency, T = 1/f,
T_d = 1/(f√(1−ζ²)), K = exp(−ζπ/√(1−ζ²)).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.shapers import (
    SHAPERS,
    Shaper,
    ei,
    ei2hump,
    ei3hump,
    ei_critical_frequencies,
    get_family,
    insensitivity,
    make_shaper,
    mzv,
    residual_vibration,
    um_zv,
    zv,
    zv_dn,
    zvd,
    zvdd,
)

freqs = st.floats(0.05, 200.0)
zetas = st.floats(0.0, 0.5)


def _K(zeta):
    return math.exp(-zeta * math.pi / math.sqrt(1 - zeta * zeta))


def _Td(f, zeta):
    return 1.0 / (f * math.sqrt(1 - zeta * zeta))


# ----------------------------------------------------------------- published closed forms
@pytest.mark.parametrize(("f", "zeta"), [(2.578, 0.0), (2.578, 0.02), (1.0, 0.3)])
def test_zv_is_thesis_eq_1_9_and_1_10(f, zeta):
    # Thesis eq. 1-9: t2 = π/ω_d; eq. 1-10: A1 = 1/(1 + exp(−ζπ/√(1−ζ²))), A2 = 1 − A1.
    s = zv(f, zeta)
    wd = 2 * math.pi * f * math.sqrt(1 - zeta**2)
    a1 = 1.0 / (1.0 + math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)))
    assert s.times_s.tolist() == pytest.approx([0.0, math.pi / wd], rel=1e-14)
    assert s.amplitudes.tolist() == pytest.approx([a1, 1 - a1], rel=1e-14)


@pytest.mark.parametrize(("f", "zeta"), [(2.578, 0.0), (2.578, 0.02), (1.0, 0.3)])
def test_zvd_and_zvdd_are_singer_seering_1990(f, zeta):
    # Singer & Seering 1990: ZVD A = [1, 2K, K²]/(1+K)², t = [0, T_d/2, T_d];
    # ZVDD A = [1, 3K, 3K², K³]/(1+K)³, t = [0, ½, 1, 3/2]·T_d.
    k, td = _K(zeta), _Td(f, zeta)
    s = zvd(f, zeta)
    assert s.amplitudes.tolist() == pytest.approx(np.array([1, 2 * k, k * k]) / (1 + k) ** 2)
    assert s.times_s.tolist() == pytest.approx([0, td / 2, td])
    s = zvdd(f, zeta)
    assert s.amplitudes.tolist() == pytest.approx(np.array([1, 3 * k, 3 * k * k, k**3]) / (1 + k) ** 3)
    assert s.times_s.tolist() == pytest.approx([0, td / 2, td, 1.5 * td])


def test_mzv_is_the_issue_and_klipper_form():
    # Issue 2 / Klipper shaper_defs.py get_mzv_shaper (n = 3, t = 0.75): undamped
    # A = [1 − 1/√2, √2 − 1, 1 − 1/√2], t = [0, 0.375, 0.75]·T.
    s = mzv(2.0, 0.0)
    assert s.amplitudes.round(6).tolist() == [0.292893, 0.414214, 0.292893]
    assert s.times_s.tolist() == pytest.approx([0.0, 0.1875, 0.375])
    z = 0.1
    kp = math.exp(-0.75 * z * math.pi / math.sqrt(1 - z * z))
    a = np.array([1 - 1 / math.sqrt(2), (math.sqrt(2) - 1) * kp, (1 - 1 / math.sqrt(2)) * kp**2])
    assert mzv(2.0, z).amplitudes == pytest.approx(a / a.sum())
    assert mzv(2.0, z).times_s == pytest.approx(np.array([0, 0.375, 0.75]) * _Td(2.0, z))


@pytest.mark.parametrize("v", [0.01, 0.05, 0.1, 0.2])
def test_ei_undamped_closed_form(v):
    # Singhose, Seering & Singer 1994: A = [(1+V)/4, (1−V)/2, (1+V)/4], t = [0, T/2, T].
    s = ei(4.0, 0.0, v)
    assert s.amplitudes.tolist() == pytest.approx([(1 + v) / 4, (1 - v) / 2, (1 + v) / 4], abs=1e-12)
    assert s.times_s.tolist() == pytest.approx([0.0, 0.125, 0.25], abs=1e-12)


@pytest.mark.parametrize("v", [0.01, 0.05, 0.1])
def test_two_hump_ei_undamped_closed_form(v):
    # Singhose, Porter, Tuttle & Singer 1997: X = (V²(√(1−V²)+1))^(1/3),
    # A1 = A4 = (3X² + 2X + 3V²)/(16X), A2 = A3 = 1/2 − A1, t = [0, ½, 1, 3/2]·T.
    x = (v * v * (math.sqrt(1 - v * v) + 1)) ** (1 / 3)
    a1 = (3 * x * x + 2 * x + 3 * v * v) / (16 * x)
    s = ei2hump(1.0, 0.0, v)
    assert s.amplitudes.tolist() == pytest.approx([a1, 0.5 - a1, 0.5 - a1, a1], abs=1e-12)
    assert s.times_s.tolist() == pytest.approx([0.0, 0.5, 1.0, 1.5], abs=1e-12)


@pytest.mark.parametrize("v", [0.01, 0.05, 0.1])
def test_three_hump_ei_undamped_closed_form(v):
    # Singhose, Porter, Tuttle & Singer 1997: A1 = A5 = (1 + 3V + 2√(2V(V+1)))/16,
    # A2 = A4 = (1−V)/4, A3 = 1 − 2(A1 + A2), t = [0, ½, 1, 3/2, 2]·T.
    a1 = (1 + 3 * v + 2 * math.sqrt(2 * v * (v + 1))) / 16
    a2 = (1 - v) / 4
    s = ei3hump(1.0, 0.0, v)
    assert s.amplitudes.tolist() == pytest.approx([a1, a2, 1 - 2 * (a1 + a2), a2, a1], abs=1e-12)
    assert s.times_s.tolist() == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0], abs=1e-12)


def test_um_zv_undamped_closed_form():
    # Singhose, Singer & Seering 1997 (time-optimal negative shapers): A = [1, −1, 1], t = [0, T/6, T/3].
    s = um_zv(3.0, 0.0)
    assert s.amplitudes.tolist() == [1.0, -1.0, 1.0]
    assert s.times_s.tolist() == pytest.approx([0.0, 1 / 18, 1 / 9], abs=1e-14)
    assert s.allow_negative and s.has_negative


def _fit(coeffs, zeta):
    return np.array([sum(c * zeta**j for j, c in enumerate(row)) for row in coeffs])


# Singhose's damped EI-family curve fits for V_tol = 5 %, as shipped in Klipper
# klippy/extras/shaper_defs.py (get_ei_shaper, get_2hump_ei_shaper, get_3hump_ei_shaper).
_EI2_T = [[0, 0, 0, 0], [0.49890, 0.16270, -0.54262, 6.16180],
          [0.99748, 0.18382, -1.58270, 8.17120], [1.49920, -0.09297, -0.28338, 1.85710]]
_EI2_A = [[0.16054, 0.76699, 2.26560, -1.22750], [0.33911, 0.45081, -2.58080, 1.73650],
          [0.34089, -0.61533, -0.68765, 0.42261], [0.15997, -0.60246, 1.00280, -0.93145]]
_EI3_A = [[0.11275, 0.76632, 3.29160, -1.44380], [0.23698, 0.61164, -2.57850, 4.85220],
          [0.30008, -0.19062, -2.14560, 0.13744], [0.23775, -0.73297, 0.46885, -2.08650],
          [0.11244, -0.45439, 0.96382, -1.46000]]


def _klipper_ei(zeta, v=0.05):
    a1 = (0.24968 + 0.24961 * v) + ((0.80008 + 1.23328 * v) + (0.49599 + 3.17316 * v) * zeta) * zeta
    a3 = (0.25149 + 0.21474 * v) + ((-0.83249 + 1.41498 * v) + (0.85181 - 4.90094 * v) * zeta) * zeta
    t2 = 0.4999 + (((0.46159 + 8.57843 * v) * v) + (((4.26169 - 108.644 * v) * v)
                                                   + ((1.75601 + 336.989 * v) * v) * zeta) * zeta) * zeta
    return np.array([a1, 1 - a1 - a3, a3]), np.array([0.0, t2, 1.0])  # times in T_d


@pytest.mark.parametrize("zeta", [0.02, 0.05, 0.1, 0.2])
def test_damped_ei_against_singhose_fits(zeta):
    a_fit, t_fit = _klipper_ei(zeta)
    td = _Td(1.0, zeta)
    fixed = ei(1.0, zeta, 0.05, fixed_duration=True)
    assert fixed.amplitudes == pytest.approx(a_fit, abs=1e-3)
    assert fixed.times_s / td == pytest.approx(t_fit, abs=5e-4)
    peak = ei(1.0, zeta, 0.05)
    assert peak.amplitudes == pytest.approx(a_fit, abs=1e-3)
    assert peak.times_s / td == pytest.approx(t_fit, abs=1.5e-2)


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.05, 0.1, 0.2])
def test_damped_two_hump_ei_against_singhose_fits(zeta):
    s = ei2hump(1.0, zeta, 0.05)
    assert s.amplitudes == pytest.approx(_fit(_EI2_A, zeta), abs=1.5e-3)
    assert s.times_s == pytest.approx(_fit(_EI2_T, zeta), abs=3e-3)  # fit times in units of T = 1/f


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.05, 0.1])
def test_damped_three_hump_ei_amplitudes_against_singhose_fits(zeta):
    s = ei3hump(1.0, zeta, 0.05)
    assert s.amplitudes == pytest.approx(_fit(_EI3_A, zeta), abs=1.5e-3)


# --------------------------------------------------------------- what each family promises
@settings(max_examples=60, deadline=None)
@given(freqs, zetas, st.integers(0, 6))
def test_zv_dn_family_zero_vibration_at_design(f, zeta, n):
    s = zv_dn(f, zeta, n)
    assert residual_vibration(s, f, zeta) < 1e-9
    assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert s.shape_step(s.duration) == pytest.approx(1.0, abs=1e-12)
    assert s.duration == pytest.approx((n + 1) * _Td(f, zeta) / 2)


@settings(max_examples=40, deadline=None)
@given(freqs, zetas)
def test_mzv_and_um_zv_zero_vibration_at_design(f, zeta):
    for s in (mzv(f, zeta), um_zv(f, zeta)):
        assert residual_vibration(s, f, zeta) < 1e-9
        assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(freqs, st.floats(0.0, 0.3))
def test_order_of_the_zero_at_design(f, zeta):
    """V(f(1+h)) ∝ h^(n+1) for ZV-Dⁿ: ZV a corner (order 1), ZVD zero slope (order 2), ZVDD 3."""
    h = np.array([1e-3, 2e-3, 4e-3])
    for n, order in ((0, 1), (1, 2), (2, 3)):
        s = zv_dn(f, zeta, n)
        for side in (1.0, -1.0):
            v = residual_vibration(s, f * (1 + side * h), zeta)
            slope = np.polyfit(np.log(h), np.log(v), 1)[0]
            assert slope == pytest.approx(order, abs=0.02)


@settings(max_examples=30, deadline=None)
@given(freqs, st.floats(0.0, 0.15), st.floats(0.01, 0.1))
def test_ei_family_meets_its_definition(f, zeta, vtol):
    for kind, builder in (("ei", ei), ("2hump_ei", ei2hump), ("3hump_ei", ei3hump)):
        s = builder(f, zeta, vtol)
        assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
        assert s.shape_step(s.duration) == pytest.approx(1.0, abs=1e-12)
        assert np.all(s.amplitudes > 0)
        crit = ei_critical_frequencies(kind, f, zeta, vtol)
        n_zeros = {"ei": 2, "2hump_ei": 2, "3hump_ei": 4}[kind]
        zeros, humps = crit[:n_zeros], crit[n_zeros:]
        assert np.all(residual_vibration(s, zeros, zeta) < 1e-9)
        assert np.all(np.abs(residual_vibration(s, humps, zeta) - vtol) < 1e-9)
        assert zeros.min() < f < zeros.max()  # zeros either side of the design point
        at_design = residual_vibration(s, f, zeta)
        if kind == "2hump_ei":
            assert at_design < 1e-9
        else:
            assert at_design == pytest.approx(vtol, abs=1e-9)
        # Between the outermost zeros V never exceeds V_tol (humps are the maxima).
        band = np.linspace(zeros.min(), zeros.max(), 4001)
        assert residual_vibration(s, band, zeta).max() <= vtol * (1 + 1e-6)


@settings(max_examples=30, deadline=None)
@given(freqs, st.floats(0.0, 0.2), freqs, st.floats(0.0, 0.2))
def test_convolution_suppresses_both_frequencies(f1, z1, f2, z2):
    a, b = zv(f1, z1), zvd(f2, z2)
    c = a.convolved(b)
    assert residual_vibration(c, f1, z1) < 1e-9
    assert residual_vibration(c, f2, z2) < 1e-9
    f = np.array([0.3, 1.1, 2.7]) * f1
    product = residual_vibration(a, f, z1) * residual_vibration(b, f, z1)
    assert residual_vibration(c, f, z1) == pytest.approx(product)


def test_insensitivity_textbook_values():
    # Undamped, 5 %: ZV 2(1 − (2/π)acos 0.05), ZVD 2(1 − (2/π)acos √0.05) (V = |cos(πr/2)|^(n+1));
    # EI: V = |(1−V)/2 + (1+V)/2 cos πr| gives 2(1 − acos(−0.425/0.525)/π) ≈ 0.40 (Singhose 1994).
    zv_i = 2 * (1 - 2 / math.pi * math.acos(0.05))
    zvd_i = 2 * (1 - 2 / math.pi * math.acos(math.sqrt(0.05)))
    ei_i = 2 * (1 - math.acos(-0.425 / 0.525) / math.pi)
    assert insensitivity(zv(1.0, 0.0), 1.0) == pytest.approx(zv_i, abs=1e-8)
    assert insensitivity(zvd(1.0, 0.0), 1.0) == pytest.approx(zvd_i, abs=1e-8)
    assert insensitivity(ei(1.0, 0.0), 1.0) == pytest.approx(ei_i, abs=1e-8)
    names = ("zv", "zvd", "ei", "2hump_ei", "3hump_ei")
    ins = [insensitivity(make_shaper(n, 1.0, 0.02), 1.0, 0.02) for n in names]
    assert ins == sorted(ins)  # each family is more insensitive than the previous


def test_fixed_duration_ei_hump_exceeds_vtol_slightly():
    s = ei(1.0, 0.1, 0.05, fixed_duration=True)
    assert s.duration == pytest.approx(_Td(1.0, 0.1), rel=1e-12)
    r = np.linspace(0.9, 1.1, 20001)
    assert 0.05 < residual_vibration(s, r, 0.1).max() < 0.052
    assert residual_vibration(ei(1.0, 0.1), r, 0.1).max() <= 0.05 + 1e-9


# ----------------------------------------------------------------------- registry / input
def test_registry_lists_every_family_and_builds_it():
    assert set(SHAPERS) == {"zv", "zvd", "zvdd", "zvddd", "mzv", "ei", "2hump_ei", "3hump_ei", "um_zv"}
    for name, fam in SHAPERS.items():
        s = fam(2.0, 0.05)
        assert isinstance(s, Shaper) and s.name == name
        assert fam.negative == s.has_negative
    assert get_family("ZV-D4")(1.0, 0.0).amplitudes.size == 6
    assert get_family("EI2").name == "2hump_ei"


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: zv(0.0, 0.1), "freq_hz must be > 0"),
        (lambda: zvd(-2.0, 0.1), "freq_hz must be > 0"),
        (lambda: zv(1.0, 1.0), r"zeta must be in \[0, 1\)"),
        (lambda: zv(1.0, -0.1), r"zeta must be in \[0, 1\)"),
        (lambda: ei(1.0, 0.0, 0.0), "vtol must be in"),
        (lambda: ei(1.0, 0.0, 0.7), "vtol must be in"),
        (lambda: ei3hump(1.0, 0.5, 0.05), "no solution beyond zeta"),
        (lambda: make_shaper("nope", 1.0, 0.0), "unknown shaper family 'nope'"),
        (lambda: make_shaper("zv", 1.0, 0.0, 0.05), "vtol applies only to the EI families"),
        (lambda: zv_dn(1.0, 0.0, -1), "integer in"),
    ],
)
def test_bad_input_names_the_value(call, fragment):
    with pytest.raises(SloshshaperError, match=fragment):
        call()


def test_from_dict_accepts_cli_json_of_a_negative_family():
    s = um_zv(2.0, 0.05)
    d = {"name": "um_zv", **s.to_dict(), "duration_s": s.duration}
    assert Shaper.from_dict(d) == s
    with pytest.raises(SloshshaperError, match="negative"):
        Shaper.from_dict({**d, "name": "custom"})
    assert Shaper.from_dict({**d, "name": "custom", "allow_negative": True}) == s
    assert Shaper.from_dict({**d, "name": "custom"}, allow_negative=True) == s
