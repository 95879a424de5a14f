"""Residual vibration (thesis eq. 1-5), insensitivity, sensitivity curves, step response, digitizing cost."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.shapers import (
    Shaper,
    ei,
    insensitive_band,
    residual_vibration,
    residual_vibration_slope,
    sensitivity_curve,
    step_response,
    zv,
    zvd,
    zvdd,
)

positive_shapers = st.integers(1, 5).flatmap(
    lambda n: st.tuples(
        st.lists(st.floats(0.01, 1.0), min_size=n, max_size=n),
        st.lists(st.floats(1e-3, 0.5), min_size=n - 1, max_size=n - 1),
    )
).map(lambda ab: Shaper(np.array(ab[0]) / sum(ab[0]), np.concatenate([[0.0], np.cumsum(ab[1])])))


def _thesis_eq_1_5(shaper, f, zeta):
    """Thesis eq. 1-5 written out literally: e^{−ζωt_n} √(C² + S²)."""
    w = 2 * math.pi * f
    wd = w * math.sqrt(1 - zeta * zeta)
    pairs = list(zip(shaper.amplitudes, shaper.times_s, strict=True))
    c = sum(a * math.exp(zeta * w * t) * math.cos(wd * t) for a, t in pairs)
    s = sum(a * math.exp(zeta * w * t) * math.sin(wd * t) for a, t in pairs)
    return math.exp(-zeta * w * shaper.times_s[-1]) * math.hypot(c, s)


@settings(max_examples=60, deadline=None)
@given(positive_shapers, st.floats(0.0, 20.0), st.floats(0.0, 0.6))
def test_matches_thesis_eq_1_5_literally(shaper, f, zeta):
    assert residual_vibration(shaper, f, zeta) == pytest.approx(_thesis_eq_1_5(shaper, f, zeta), abs=1e-12)


def test_vectorized_over_frequency_and_damping():
    s = zvd(2.0, 0.05)
    f = np.linspace(0.0, 6.0, 7)
    z = np.array([0.0, 0.05, 0.2])
    v = residual_vibration(s, f[:, None], z[None, :])
    assert v.shape == (7, 3)
    for i in range(7):
        for j in range(3):
            assert v[i, j] == pytest.approx(_thesis_eq_1_5(s, f[i], z[j]), abs=1e-13)
    assert isinstance(residual_vibration(s, 2.0, 0.05), float)


def test_unshaped_is_one_and_f_zero_is_one():
    assert np.allclose(residual_vibration(Shaper([1.0], [0.0]), np.linspace(0, 9, 10), 0.1), 1.0)
    assert residual_vibration(zvdd(3.0, 0.1), 0.0, 0.3) == pytest.approx(1.0)


@settings(max_examples=40, deadline=None)
@given(positive_shapers, st.floats(0.1, 20.0), st.floats(0.0, 0.5))
def test_slope_matches_finite_difference(shaper, f, zeta):
    h = 1e-6 * f
    v_plus, v_minus = residual_vibration(shaper, f + h, zeta), residual_vibration(shaper, f - h, zeta)
    if min(v_plus, v_minus) < 1e-4:  # too near a corner of |W|
        return
    fd = (v_plus - v_minus) / (2 * h)
    assert residual_vibration_slope(shaper, f, zeta) == pytest.approx(fd, rel=1e-4, abs=1e-7)


def test_bad_frequency_or_damping_is_refused():
    s = zv(1.0, 0.0)
    with pytest.raises(SloshshaperError, match="freq_hz must be >= 0"):
        residual_vibration(s, [1.0, -1.0])
    with pytest.raises(SloshshaperError, match=r"zeta must be in \[0, 1\)"):
        residual_vibration(s, 1.0, 1.0)
    with pytest.raises(SloshshaperError, match="must be a Shaper"):
        residual_vibration([0.5, 0.5], 1.0)


def test_insensitive_band_edges_are_where_v_equals_vtol():
    s = zvd(2.5, 0.02)
    lo, hi = insensitive_band(s, 2.5, 0.02, 0.05)
    assert lo < 2.5 < hi
    assert residual_vibration(s, [lo, hi], 0.02) == pytest.approx([0.05, 0.05], abs=2e-9)  # 1e-9 slack
    inside = np.linspace(lo, hi, 500)[1:-1]
    assert residual_vibration(s, inside, 0.02).max() <= 0.05
    assert insensitive_band(zv(2.5, 0.0), 3.0, 0.0) == (3.0, 3.0)  # V(3 Hz) > 5 %


def test_sensitivity_curve_data():
    c = sensitivity_curve(ei(2.0, 0.01), 2.0, 0.01, ratio_range=(0.5, 1.5), points=101)
    assert c.frequency_ratio[0] == pytest.approx(0.5) and c.frequency_ratio[-1] == pytest.approx(1.5)
    assert c.vibration[50] == pytest.approx(0.05, abs=1e-9)  # EI: V = V_tol at the design point
    assert c.label == "ei"
    d = c.to_dict()
    assert len(d["freq_hz"]) == len(d["vibration"]) == 101


@settings(max_examples=30, deadline=None)
@given(st.floats(0.2, 10.0), st.floats(0.0, 0.3))
def test_step_response_rings_unshaped_and_not_shaped(f, zeta):
    s = zvd(f, zeta)
    t = s.duration + np.linspace(0.0, 3.0 / f, 300)
    shaped = step_response(s, f, zeta, t)
    assert np.max(np.abs(shaped - 1.0)) < 1e-9  # no residual vibration after the last impulse
    unshaped = step_response(Shaper([1.0], [0.0]), f, zeta, t)
    # Unshaped residual amplitude is e^{−ζωt}/√(1−ζ²)-enveloped: eq. 1-5 ratio is 1 → nonzero.
    if zeta < 0.2:
        assert np.max(np.abs(unshaped - 1.0)) > 0.05


@settings(max_examples=60, deadline=None)
@given(st.sampled_from([zv, zvd, zvdd]), st.floats(0.3, 10.0), st.floats(0.0, 0.1), st.floats(1e-3, 0.02))
def test_digitizing_cost_bound(family, f, zeta, period):
    # Bound documented in Shaper.digitized: V′ ≤ e^{ζωp/2}(V + e^{ζωp/2} π f p Σ|A|).
    s = family(f, zeta)
    d = s.digitized(period)
    grow = math.exp(zeta * 2 * math.pi * f * period / 2)
    bound = grow * (residual_vibration(s, f, zeta) + grow * math.pi * f * period * np.abs(s.amplitudes).sum())
    assert residual_vibration(d, f, zeta) <= bound + 1e-12
