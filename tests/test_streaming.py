"""Streaming shaper: grid rounding, fixed memory, equivalence with the offline filter."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper._errors import SloshshaperError
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import StreamingShaper, round_to_grid

# ZVD at 2.578 Hz (thesis table 2-1 first mode), ζ = 0.02: Singer & Seering 1990 closed form.
F_HZ, ZETA = 2.578, 0.02


def zvd(f_hz=F_HZ, zeta=ZETA):
    k = np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    td = 1.0 / (f_hz * np.sqrt(1 - zeta**2))
    a = np.array([1.0, 2 * k, k * k])
    return Shaper(a / a.sum(), [0.0, td / 2, td], name="zvd")


def signals(rng):
    n = 700
    step = np.ones(n)
    ramp = np.minimum(np.arange(n) / 300.0, 1.0) * 0.6
    rand = rng.normal(size=n)
    return {"step": step, "ramp": ramp, "random": rand}


def stream_by_push(s, u):
    s.reset(float(u[0]))
    tail = np.full(s.delay_samples, u[-1])
    return np.array([s.push(v) for v in np.concatenate([u, tail])])


@pytest.mark.parametrize("fs", [100.0, 500.0, 1000.0, 1234.5])
def test_equivalence_offline_digitized_python_push_block(fs):
    """streaming(fs) == shaper.digitized(1/fs).shape(u, fs) on steps, ramps and random signals."""
    sh = zvd()
    rng = np.random.default_rng(8)
    for name, u in signals(rng).items():
        offline = sh.digitized(1.0 / fs).shape(u, fs)
        s = StreamingShaper(sh, fs)
        by_push = stream_by_push(s, u)
        by_block = StreamingShaper(sh, fs).run(u)
        assert by_push.shape == offline.shape, name
        np.testing.assert_array_equal(by_push, by_block, err_msg=name)
        scale = np.max(np.abs(u))
        assert np.max(np.abs(by_push - offline)) <= 1e-12 * scale, name


def test_equivalence_exact_on_grid_shaper():
    """A shaper already on the grid: the streaming output is the offline Shaper.shape itself."""
    fs = 200.0
    sh = Shaper([0.2, 0.3, 0.5], [0.0, 0.05, 0.125])  # 0, 10, 25 samples
    u = np.random.default_rng(1).normal(size=400)
    offline = sh.shape(u, fs)
    np.testing.assert_allclose(StreamingShaper(sh, fs).run(u), offline, rtol=0, atol=1e-12)


def test_offline_interpolates_off_grid_so_plain_shape_differs():
    """Documented difference: Shaper.shape interpolates an off-grid impulse, the stream rounds it."""
    fs = 100.0
    sh = Shaper([0.5, 0.5], [0.0, 0.1937])  # 19.37 samples
    u = np.r_[np.zeros(5), np.ones(100)]
    y = StreamingShaper(sh, fs).run(u)
    diff = np.max(np.abs(y - sh.shape(u, fs)[: y.size]))
    assert diff > 0.1  # a half-step lands one sample apart


def test_rounding_report():
    fs = 100.0
    sh = Shaper([0.25, 0.5, 0.25], [0.0, 0.1937, 0.3874])
    r = round_to_grid(sh, fs)
    assert r.delays_samples.tolist() == [0, 19, 39]
    np.testing.assert_allclose(r.time_errors_s, [0.0, 0.19 - 0.1937, 0.39 - 0.3874], atol=1e-15)
    assert np.all(np.abs(r.time_errors_s) <= 0.5 / fs + 1e-15)
    assert r.max_abs_time_error_s == pytest.approx(0.0037)
    assert r.buffer_len == 40
    assert r.delay_s == pytest.approx(0.39)
    np.testing.assert_array_equal(r.shaper.times_s, sh.digitized(1 / fs).times_s)
    d = r.to_dict()
    assert d["delays_samples"] == [0, 19, 39] and d["buffer_len"] == 40


def test_rounding_uses_digitized_rounding_on_ties():
    """Half-sample ties round like Shaper.digitized (half to even), so the two never disagree."""
    fs = 10.0
    sh = Shaper([0.5, 0.25, 0.25], [0.0, 0.25, 0.55])  # 2.5 and 5.5 samples
    np.testing.assert_allclose(round_to_grid(sh, fs).rounded_times_s, sh.digitized(0.1).times_s)


@given(
    st.lists(st.floats(0.01, 1.0), min_size=1, max_size=5),
    st.lists(st.floats(0.002, 0.3), min_size=4, max_size=4),
    st.floats(50.0, 2000.0),
)
@settings(max_examples=60, deadline=None)
def test_rounding_error_bounded_and_residual_reported(amps, gaps, fs):
    a = np.array(amps) / np.sum(amps)
    t = np.r_[0.0, np.cumsum(gaps[: a.size - 1])]
    sh = Shaper(a, t)
    try:
        r = round_to_grid(sh, fs)
    except SloshshaperError as exc:
        assert "too low" in str(exc)
        assert np.min(np.diff(t)) * fs < 1.0 + 1e-9
        return
    assert np.all(np.abs(r.time_errors_s) <= 0.5 / fs * (1 + 1e-9))
    assert np.all(np.diff(r.delays_samples) >= 1)


def test_residual_cost_reported_with_the_design_mode():
    r = round_to_grid(zvd(), 100.0, freq_hz=F_HZ, zeta=ZETA)
    assert r.residual_exact < 1e-9  # ZVD is exact at its design point (Singer & Seering 1990)
    assert r.residual_rounded > r.residual_exact
    # digitized() docstring bound: ΔV ≲ π f_d period Σ|A|
    assert r.residual_rounded <= np.pi * F_HZ * 0.01 * 1.0 * 1.05


def test_sample_rate_too_low_is_refused():
    sh = Shaper([0.5, 0.5], [0.0, 0.004])
    with pytest.raises(SloshshaperError, match=r"too low.*below one sample period.*>= 250 Hz"):
        StreamingShaper(sh, 100.0)
    StreamingShaper(sh, 250.0)  # exactly one sample apart is fine
    # exactly one period apart but both on half-sample ties: half-to-even rounding collides
    with pytest.raises(SloshshaperError, match="round to the same sample"):
        round_to_grid(Shaper([0.2, 0.3, 0.5], [0.0, 0.375, 0.625]), 4.0)  # 1.5, 2.5 samples
    # the explicit way to accept merging: digitize first
    merged = sh.digitized(0.01)
    assert len(StreamingShaper(merged, 100.0).rounding.delays_samples) == 1


@given(
    st.lists(st.floats(0.01, 1.0), min_size=1, max_size=5),
    st.lists(st.floats(0.003, 0.2), min_size=4, max_size=4),
    st.lists(st.integers(0, 90), min_size=1, max_size=6),
    st.integers(0, 2**32 - 1),
)
@settings(max_examples=80, deadline=None)
def test_push_many_equals_push_sample_by_sample_bit_for_bit(amps, gaps, blocks, seed):
    # the block path is vectorized over the samples (numpy) and the scalar path is a Python
    # loop: the same sums in the same order, so the same roundings, across any block split
    a = np.array(amps) / np.sum(amps)
    sh = Shaper(a, np.r_[0.0, np.cumsum(gaps[: a.size - 1])])
    x = np.random.default_rng(seed).normal(size=sum(blocks))
    one, many = StreamingShaper(sh, 500.0, initial=0.3), StreamingShaper(sh, 500.0, initial=0.3)
    scalar = np.array([one.push(v) for v in x])
    cuts = np.cumsum([0, *blocks])
    block = np.concatenate([many.push_many(x[lo:hi]) for lo, hi in itertools.pairwise(cuts)])
    assert scalar.tobytes() == block.tobytes()
    assert one._np_buf.tobytes() == many._np_buf.tobytes() and one._head == many._head


def test_fixed_memory_and_no_reallocation():
    sh = zvd()
    fs = 500.0
    s = StreamingShaper(sh, fs)
    assert s.buffer_len == round(sh.duration * fs) + 1
    buf_id, addr = id(s._np_buf), s._np_buf.ctypes.data
    x = np.random.default_rng(3).normal(size=2000)
    out = np.empty_like(x)
    res = s.push_many(x, out=out)
    assert res is out
    for v in x[:50]:
        s.push(v)
    assert id(s._np_buf) == buf_id and s._np_buf.ctypes.data == addr and s._np_buf.size == s.buffer_len


def test_reset_means_axis_at_rest_at_initial():
    s = StreamingShaper(zvd(), 1000.0, initial=0.3)
    assert s.push(0.3) == pytest.approx(0.3, abs=1e-15)
    s.reset(-1.0)
    assert s.push(-1.0) == pytest.approx(-1.0, abs=1e-15)
    s.reset(0.0)
    y = [s.push(1.0) for _ in range(s.buffer_len)]
    assert y[0] == pytest.approx(s.rounding.amplitudes[0])
    assert y[-1] == pytest.approx(1.0, abs=1e-12)


def test_negative_amplitudes_stream():
    sh = Shaper([1.0, -1.0, 1.0], [0.0, 0.1, 0.2], allow_negative=True)  # UM-ZV form (Singhose 1997)
    u = np.ones(50)
    y = StreamingShaper(sh, 100.0).run(u, initial=0.0)
    assert y[0] == 1.0 and y[10] == 0.0 and y[-1] == 1.0


def test_bad_inputs():
    s = StreamingShaper(zvd(), 100.0)
    with pytest.raises(SloshshaperError, match="1-D"):
        s.push_many(np.ones((2, 2)))
    with pytest.raises(SloshshaperError, match="finite"):
        s.push_many(np.array([1.0, np.nan]))
    with pytest.raises(SloshshaperError, match="out must be"):
        s.push_many(np.ones(3), out=np.ones(4))
    with pytest.raises(SloshshaperError, match="sample_rate_hz must be > 0"):
        StreamingShaper(zvd(), 0.0)
    with pytest.raises(SloshshaperError, match="must be a Shaper"):
        round_to_grid([0.5, 0.5], 100.0)
