"""Amplitude spectra: scaling, frequency reading, segments (sloshshaper.analysis.spectra)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.analysis.spectra import amplitude_spectrum, residual_spectrum, response_spectrum


@settings(max_examples=60, deadline=None)
@given(
    amp=st.floats(1e-4, 10.0),
    cycles=st.floats(10.0, 60.0),
    phase=st.floats(0.0, 2 * np.pi),
    n=st.integers(400, 3000),
    window=st.sampled_from(["hann", "boxcar"]),
)
def test_pure_sinusoid_peak_equals_its_amplitude(amp, cycles, phase, n, window):
    # Coherent-gain normalisation (Harris 1978): a sinusoid of amplitude A peaks at ≈ A,
    # whatever the window, the length and where the frequency falls between the bins.
    fs = 200.0
    t = np.arange(n) / fs
    f0 = cycles * fs / n
    s = amplitude_spectrum(t, amp * np.sin(2 * np.pi * f0 * t + phase), window=window)
    f_peak, a_peak = s.peak()
    tol = 0.01 if window == "hann" else 0.03  # scalloping at 1/16 bin + leakage of the image
    assert a_peak == pytest.approx(amp, rel=tol)
    assert abs(f_peak - f0) <= 0.5 * s.resolution_hz


def test_padding_interpolates_but_does_not_change_the_peak_height():
    t = np.arange(1000) / 100.0
    y = 0.02 * np.sin(2 * np.pi * 2.537 * t)
    peaks = [amplitude_spectrum(t, y, pad_factor=p).peak()[1] for p in (1, 4, 8, 32)]
    # without padding the Hann scalloping loss can reach 15 % (1.42 dB, Harris 1978 table 1)
    assert peaks[-1] == pytest.approx(0.02, rel=0.002)
    assert peaks[2] == pytest.approx(0.02, rel=0.005)
    assert peaks[0] <= peaks[-1] + 1e-12


def test_two_modes_both_read_and_offset_removed():
    # thesis §3.2.2: first two modes at 2.57 and 3.93 Hz (closed form), Fig. 3-8
    t = np.arange(0.0, 8.0, 0.002)
    y = 0.5 + 0.008 * np.sin(2 * np.pi * 2.57 * t) + 0.001 * np.sin(2 * np.pi * 3.93 * t + 1.0)
    s = amplitude_spectrum(t, y)
    assert s.amplitude_near(2.57) == pytest.approx(0.008, rel=0.02)
    assert s.amplitude_near(3.93) == pytest.approx(0.001, rel=0.05)
    assert s.amplitude[0] < 1e-3 * 0.5  # the mean (0.5) is removed before the transform
    f1, _ = s.peak(2.0, 3.0)
    assert f1 == pytest.approx(2.57, abs=s.resolution_hz / 2)


def test_linear_detrend_removes_a_ramp():
    t = np.arange(0.0, 5.0, 0.01)
    y = 0.3 * t + 0.004 * np.sin(2 * np.pi * 3.0 * t)
    lin = amplitude_spectrum(t, y, detrend="linear")
    mean = amplitude_spectrum(t, y, detrend="mean")
    assert lin.amplitude_near(3.0) == pytest.approx(0.004, rel=0.03)
    assert lin.peak(0.0, 1.0)[1] < 0.1 * mean.peak(0.0, 1.0)[1]


def _fake_result(ts: float):
    # before the cart settles: a large 1 Hz sway; after: a small 3 Hz residual
    t = np.arange(0.0, 10.0, 0.005)
    y = np.where(t < ts, 0.05 * np.sin(2 * np.pi * 1.0 * t), 0.002 * np.sin(2 * np.pi * 3.0 * (t - ts)))
    # the SimResult fields residual_spectrum reads
    return SimpleNamespace(t_s=t, wall_elevation_m=y, settling_time_s=ts)


def test_residual_spectrum_uses_only_the_segment_after_settling():
    r = _fake_result(2.0)
    res = residual_spectrum(r, label="residual", mode_frequencies_hz=[2.57, 3.93], mode_excited=[True, False])
    whole = response_spectrum(r)
    assert res.t_start_s == pytest.approx(2.0, abs=0.005)
    assert res.amplitude_near(3.0) == pytest.approx(0.002, rel=0.02)
    assert res.amplitude_near(1.0, 0.2) < 0.05 * res.amplitude_near(3.0)
    assert whole.window == "boxcar"  # a transient from rest needs no taper (module docstring)
    assert whole.amplitude_near(1.0, 0.2) > 3 * whole.amplitude_near(3.0)
    assert res.mode_excited.tolist() == [True, False]
    d = res.to_dict()
    assert d["window"] == "hann" and d["n_fft"] >= 8 * d["n_samples"]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"window": "kaiser"}, "window must be one of"),
        ({"detrend": "quadratic"}, "detrend must be one of"),
        ({"pad_factor": 0}, "pad_factor"),
        ({"t_start_s": 9.99}, "at least 8"),
    ],
)
def test_bad_arguments_name_the_value(kwargs, match):
    t = np.arange(0.0, 10.0, 0.01)
    with pytest.raises(SloshshaperError, match=match):
        amplitude_spectrum(t, np.sin(t), **kwargs)


def test_non_uniform_sampling_is_refused():
    t = np.sort(np.random.default_rng(1).uniform(0, 1, 100))
    with pytest.raises(SloshshaperError, match="uniformly spaced"):
        amplitude_spectrum(t, np.sin(t))


def test_spectrum_plot_has_labels(tmp_path):
    t = np.arange(0.0, 4.0, 0.01)
    s = amplitude_spectrum(t, 0.003 * np.sin(2 * np.pi * 2.5 * t), label="ZV", mode_frequencies_hz=[2.5])
    fig = s.plot()
    ax = fig.axes[0]
    assert "Hz" in ax.get_xlabel() and "mm" in ax.get_ylabel() and ax.get_title()
    assert ax.get_legend() is not None
    assert ax.lines[0].get_color() == "tab:blue"
    fig.savefig(tmp_path / "s.png")


def test_close_mode_labels_do_not_overlap():
    """belt-servo's modes 2-4 (2.27, 2.79, 3.23 Hz) were labelled on top of one another; a label
    that would run into the one before it in its row goes one row down."""
    from _textboxes import text_problems

    t = np.arange(0.0, 20.0, 0.01)
    modes = [1.2, 2.27, 2.79, 3.23, 3.42, 3.95, 5.0]
    wall = 0.003 * np.sin(2 * np.pi * 2.3 * t)
    s = amplitude_spectrum(t, wall, label="unshaped", mode_frequencies_hz=modes)
    fig = s.plot()
    assert len(fig.axes[0].texts) == len(modes)
    assert text_problems(fig, 90) == []
