"""The Shaper value object: validation, convolution, filtering, digitizing, exchange."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.shapers import Shaper


def test_arrays_are_read_only_float64():
    s = Shaper([0.5, 0.5], [0, 1])
    assert s.amplitudes.dtype == np.float64 and s.times_s.dtype == np.float64
    with pytest.raises(ValueError):
        s.amplitudes[0] = 1.0
    with pytest.raises(ValueError):
        s.times_s[1] = 2.0


@pytest.mark.parametrize(
    ("amps", "times", "fragment"),
    [
        ([0.5, 0.5], [0.0], "equal lengths"),
        ([], [], "at least one"),
        ([0.5, 0.5], [0.1, 0.2], "t_1 must be 0"),
        ([0.5, 0.5], [0.0, 0.0], "strictly ascending"),
        ([0.3, 0.3, 0.4], [0.0, 0.2, 0.1], "strictly ascending"),
        ([0.5, 0.6], [0.0, 0.1], "sum to 1"),
        ([1.2, -0.2], [0.0, 0.1], "A[1] = -0.2"),
        ([0.5, float("nan")], [0.0, 0.1], "finite"),
        ([0.5, 0.5], [0.0, float("inf")], "finite"),
    ],
)
def test_invalid_shapers_are_refused_with_the_value(amps, times, fragment):
    with pytest.raises(SloshshaperError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        Shaper(amps, times)


def test_negative_amplitudes_need_the_flag_and_are_recorded():
    s = Shaper([1.0, -1.0, 1.0], [0.0, 0.1, 0.2], allow_negative=True)
    assert s.allow_negative and s.has_negative
    assert not Shaper([1.0], [0.0]).has_negative


def test_sum_tolerance_is_1e_9():
    Shaper([0.5, 0.5 + 5e-10], [0.0, 0.1])
    with pytest.raises(SloshshaperError):
        Shaper([0.5, 0.5 + 5e-9], [0.0, 0.1])


def test_round_trip_through_dict_and_json():
    s = Shaper([0.25, 0.5, 0.25], [0.0, 0.1, 0.2])
    d = s.to_dict()
    assert set(d) == {"amplitudes", "times"}
    assert Shaper.from_dict(json.loads(json.dumps(d))) == s
    extra = {**d, "name": "zvd", "freq_hz": 5.0, "duration_s": 0.2}
    assert Shaper.from_dict(extra).name == "zvd"
    with pytest.raises(SloshshaperError, match="missing times"):
        Shaper.from_dict({"amplitudes": [1.0]})


def test_pickle_keeps_validation_and_read_only_arrays():
    import pickle

    s = Shaper([1.0, -1.0, 1.0], [0.0, 0.1, 0.2], allow_negative=True, name="um")
    t = pickle.loads(pickle.dumps(s))
    assert t == s and t.name == "um" and t.allow_negative
    assert not t.amplitudes.flags.writeable and not t.times_s.flags.writeable


def test_convolution_merges_coincident_impulses():
    a = Shaper([0.5, 0.5], [0.0, 0.1])
    b = Shaper([0.5, 0.5], [0.0, 0.1 + 1e-13])
    c = a.convolved(b)
    assert c.times_s.tolist() == pytest.approx([0.0, 0.1, 0.2])
    assert c.amplitudes.tolist() == pytest.approx([0.25, 0.5, 0.25])


positive_shapers = st.integers(1, 6).flatmap(
    lambda n: st.tuples(
        st.lists(st.floats(0.01, 1.0), min_size=n, max_size=n),
        st.lists(st.floats(1e-3, 0.5), min_size=n - 1, max_size=n - 1),
    )
).map(lambda ab: Shaper(np.array(ab[0]) / sum(ab[0]), np.concatenate([[0.0], np.cumsum(ab[1])])))


@settings(max_examples=60, deadline=None)
@given(positive_shapers, positive_shapers)
def test_convolution_and_step_invariants(a, b):
    c = a.convolved(b)
    assert c.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert c.duration == pytest.approx(a.duration + b.duration)
    t = np.linspace(-0.1, c.duration + 0.1, 200)
    step = c.shape_step(t)
    assert step[0] == 0.0 and step[-1] == pytest.approx(1.0, abs=1e-12)
    assert c.shape_step(c.duration) == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.diff(step) >= -1e-12)  # positive impulses: monotone step


@settings(max_examples=40, deadline=None)
@given(positive_shapers, st.floats(20.0, 1000.0))
def test_shape_of_a_step_matches_shape_step_on_the_grid(s, fs):
    d = s.digitized(1.0 / fs)
    u = np.ones(50)
    u[0] = 0.0  # step at sample 1
    y = d.shape(u, fs)
    k = np.arange(y.size)
    assert y == pytest.approx(d.shape_step((k - 1) / fs + 1e-9 / fs), abs=1e-9)
    assert y[-1] == pytest.approx(1.0, abs=1e-12)


def test_shape_holds_end_values_and_splits_fractional_delays():
    y = Shaper([0.5, 0.5], [0.0, 0.015]).shape([0.0, 1.0, 1.0], 100.0)
    # delay 1.5 samples: second impulse spread over samples 1 and 2 of the delay.
    assert y.tolist() == pytest.approx([0.0, 0.5, 0.75, 1.0, 1.0][: y.size])
    assert y.size == 3 + 2


@settings(max_examples=60, deadline=None)
@given(positive_shapers, st.floats(1e-3, 0.05))
def test_digitized_is_on_the_grid_and_keeps_the_sum(s, period):
    d = s.digitized(period)
    assert np.allclose(d.times_s / period, np.round(d.times_s / period), atol=1e-9)
    assert d.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert d.duration <= s.duration + period / 2 + 1e-12
