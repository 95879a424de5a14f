"""Specified-insensitivity shapers: V ≤ V_tol on the whole band, and no longer than needed."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.shapers import Shaper, residual_vibration, si, si_design, zvd, zvdd
from sloshshaper.shapers.specified import _CHECK_MARGIN, _COS, _first_possible, _Programme


def _max_v(shaper, lo, hi, zetas, n=20001):
    f = np.linspace(lo, hi, n)
    return float(np.max(residual_vibration(shaper, f[:, None], np.atleast_1d(zetas)[None, :])))


@settings(max_examples=8, deadline=None)
@given(
    st.floats(0.5, 5.0),
    st.floats(1.05, 1.8),
    st.floats(0.0, 0.05),
    st.sampled_from([0.02, 0.05, 0.1]),
)
def test_si_meets_vtol_on_the_whole_band_dense(f_lo, ratio, zeta, vtol):
    f_hi = f_lo * ratio
    d = si_design(f_lo, f_hi, zeta, vtol)
    s = d.shaper
    assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(s.amplitudes > 0)
    assert _max_v(s, f_lo, f_hi, [zeta]) <= vtol * (1 + 1e-9)  # 10x denser than the design check
    assert d.max_vibration <= vtol


def test_si_over_a_damping_range():
    d = si_design(2.2, 3.0, (0.0, 0.05), 0.05)
    assert _max_v(d.shaper, 2.2, 3.0, np.linspace(0.0, 0.05, 21)) <= 0.05 * (1 + 1e-9)


@pytest.mark.parametrize(("lo", "hi", "zeta", "vtol"), [(2.3, 2.9, 0.02, 0.05), (1.0, 1.2, 0.0, 0.05),
                                                        (4.0, 5.5, 0.01, 0.1), (2.4, 2.8, 0.0, 0.02)])
def test_si_is_shorter_than_zvdd_when_zvdd_also_meets_the_band(lo, hi, zeta, vtol):
    ref = zvdd(0.5 * (lo + hi), zeta)
    assert _max_v(ref, lo, hi, [zeta]) <= vtol  # the premise: ZVDD at the band centre meets it
    s = si(lo, hi, zeta, vtol)
    assert s.duration < ref.duration
    # ... and shorter than ZVD too where ZVD meets it
    ref2 = zvd(0.5 * (lo + hi), zeta)
    if _max_v(ref2, lo, hi, [zeta]) <= vtol:
        assert s.duration < ref2.duration + 1.0 / (40 * hi)


def test_si_is_the_shortest_on_its_grid():
    d = si_design(2.0, 3.0, 0.02, 0.05)
    n = round(d.shaper.duration / d.dt_s)
    prog = _Programme(d.dt_s, np.linspace(2.0, 3.0, 200), np.array([0.02]))
    assert prog.solve(n)[0] <= 0.05 * _COS * 1.01
    assert prog.solve(n - 1)[0] > 0.05 * _CHECK_MARGIN * _COS  # one grid step shorter cannot


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(0.01, 1.0), min_size=2, max_size=8),
    st.floats(0.05, 0.99),  # ω_d·D / π
    st.floats(0.0, 0.3),
    st.floats(0.2, 20.0),
    st.randoms(use_true_random=False),
)
def test_the_si_search_bound_is_below_every_positive_shaper(amps, spread, zeta, f, rnd):
    """|W| ≥ e^{−ζωD}·cos(ω_d D/2) for positive impulses within D (the projection on the middle
    phase), which lets si_design skip the grids it rules out; checked against eq. 1-5 itself."""
    wd = 2.0 * np.pi * f * np.sqrt(1.0 - zeta**2)
    duration = spread * np.pi / wd
    inner = [rnd.uniform(0.01, 0.99) * duration for _ in amps[2:]]
    times = np.unique([0.0, duration, *inner])
    assume(times.size == len(amps))
    a = np.array(amps) / np.sum(amps)
    v = float(residual_vibration(Shaper(a, times), f, zeta))
    bound = np.exp(-zeta * 2.0 * np.pi * f * duration) * np.cos(0.5 * wd * duration)
    assert v >= bound * (1 - 1e-12)


def test_the_si_search_starts_where_the_bound_allows_and_still_finds_the_shortest():
    """The bound's first grid is infeasible one step shorter; si_design's grid is the first feasible."""
    lo, hi, zeta, vt, dt = 1.3, 1.5, 0.004, 0.05, 0.01
    start = _first_possible(lo, zeta, vt, dt, 1000)
    prog = _Programme(dt, np.linspace(lo, hi, 37), np.array([zeta]))
    assert prog.solve(start - 1)[0] > vt * _CHECK_MARGIN * _COS  # the bound is right to skip it
    d = si_design(lo, hi, zeta, vt, dt=dt)
    n = round(d.shaper.duration / dt)
    assert n >= start
    assert prog.solve(n - 1)[0] > vt * _CHECK_MARGIN * _COS


def test_si_on_a_controller_grid_needs_no_rounding():
    d = si_design(2.2, 2.9, 0.02, 0.05, dt=0.01)
    assert np.allclose(d.shaper.times_s / 0.01, np.round(d.shaper.times_s / 0.01), atol=1e-9)
    assert d.shaper.digitized(0.01) == d.shaper


@pytest.mark.parametrize(
    ("args", "kwargs", "fragment"),
    [
        ((3.0, 2.0), {}, "f_lo < f_hi"),
        ((0.0, 2.0), {}, "f_lo must be > 0"),
        ((1.0, 2.0, 1.2), {}, r"zeta must be in \[0, 1\)"),
        ((1.0, 2.0, (0.1, 0.05)), {}, "zeta_hi must be in"),
        ((1.0, 2.0, 0.0, 0.0), {}, "vtol must be in"),
        ((1.0, 1.5, 0.0, 0.05), {"max_duration": 0.2}, "no shaper up to 0.2 s"),
    ],
)
def test_si_bad_input(args, kwargs, fragment):
    with pytest.raises(SloshshaperError, match=fragment):
        si_design(*args, **kwargs)
