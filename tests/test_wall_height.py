"""Predicted against measured wall height on another clock (analysis.wall_height, the UNIBO validation)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.analysis import compare_wall_height

T_PRED = np.arange(0.0, 12.0, 0.01)


def _slosh(t):
    """A wall height of a damped 3 Hz slosh rising from t = 1 s (non-periodic envelope, one best lag)."""
    on = np.clip(t - 1.0, 0.0, None)
    return 0.02 * np.abs(np.sin(2 * np.pi * 3.0 * on)) * on * np.exp(-0.4 * on)


@settings(max_examples=15, deadline=None)
@given(st.floats(2.0, 9.0))
def test_the_lag_of_a_shifted_record_is_found_to_the_search_step(lag):
    t_meas = np.arange(0.0, 25.0, 1 / 60)  # 60 frames/s, the UNIBO cameras
    c = compare_wall_height(T_PRED, _slosh(T_PRED), t_meas, _slosh(t_meas - lag), window_s=(1.0, 9.0))
    assert abs(c.lag_s - lag) <= 1 / 120 + 1e-9  # the default step: half the frame interval
    assert c.correlation > 0.99
    assert abs(c.peak_error_pct) < 2.0
    assert c.time_s.min() >= 1.0 and c.time_s.max() <= 9.0


def test_peak_and_rms_errors_are_their_definitions():
    # the record is 0.8 times the prediction with its sign flipped: compared as |h|, the peak error is
    # (1 − 0.8)/0.8 = +25 %, the RMS error is 0.2 times the RMS of the prediction
    t_meas = np.arange(0.0, 20.0, 0.01)
    c = compare_wall_height(T_PRED, _slosh(T_PRED), t_meas, -0.8 * _slosh(t_meas - 4.0),
                            window_s=(1.0, 9.0), lag_step_s=0.01)
    assert c.lag_s == pytest.approx(4.0, abs=1e-9)
    assert c.peak_error_pct == pytest.approx(25.0, rel=1e-6)
    assert c.rms_error_m == pytest.approx(0.2 * np.sqrt(np.mean(c.predicted_m**2)), rel=1e-6)
    assert c.measured_peak_m == pytest.approx(0.8 * c.predicted_peak_m, rel=1e-9)
    assert not c.measured_m.flags.writeable


@pytest.mark.parametrize(("kw", "match"), [
    (dict(window_s=(0.0, 20.0)), r"window_s must lie inside the prediction \(0 to 11\.99 s\)"),
    (dict(window_s=(5.0, 2.0)), "with start < end"),
    (dict(window_s=(1.0, 9.0), lag_step_s=0.0), "lag_step_s must be > 0"),
])
def test_a_bad_window_or_step_is_refused_naming_it(kw, match):
    t = np.arange(0.0, 20.0, 0.01)
    with pytest.raises(SloshshaperError, match=match):
        compare_wall_height(T_PRED, _slosh(T_PRED), t, _slosh(t), **kw)


def test_bad_series_are_refused_naming_them():
    with pytest.raises(SloshshaperError, match=r"measured times must increase: sample 2"):
        compare_wall_height(T_PRED, _slosh(T_PRED), [0.0, 1.0, 1.0], [0.0, 0.0, 0.0], window_s=(1.0, 2.0))
    with pytest.raises(SloshshaperError, match="predicted time and height must be equal 1-D arrays"):
        compare_wall_height(T_PRED, _slosh(T_PRED)[:-1], T_PRED, _slosh(T_PRED), window_s=(1.0, 2.0))
    with pytest.raises(SloshshaperError, match=r"the record \(1 s\) is shorter than the window"):
        compare_wall_height(T_PRED, _slosh(T_PRED), [0.0, 0.5, 1.0], [0.0, 0.1, 0.0], window_s=(1.0, 9.0))
