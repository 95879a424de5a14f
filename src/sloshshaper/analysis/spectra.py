"""Amplitude spectra of the slosh response (thesis §3.2.2 Figs. 3-7, 3-8 and §4.3.2 Fig. 4-8).

The thesis reads its runs in the frequency domain: the spectrum of the *whole*
wall-elevation response (Fig. 3-8) shows the first two slosh modes and a low hump
at 1/T_s from the start-and-stop of the cart; the spectrum of the *residual*
slosh after the motor settles (Fig. 4-8) shows what a shaper removes — the ZV
shaper takes out the first mode and leaves the higher ones.

Method
------
For samples ``y_k = y(t_0 + k Δt)``, ``k = 0..N−1`` of a uniformly sampled segment:

1. remove the segment mean (``detrend="mean"``; the static tilt of the surface
   during a move and any offset would otherwise pile up at 0 Hz and leak into the
   low bins), or ``"linear"`` (least-squares line), or ``"none"``;
2. multiply by a window ``w_k``: Hann ``w_k = ½(1 − cos(2πk/(N−1)))`` (default, and
   for the residual segment, which starts abruptly at T_s; sidelobes −31 dB, so the weak
   higher modes are not buried under the leakage of the first) or ``"boxcar"`` (no
   window; the default of :func:`response_spectrum`, whose record starts at rest);
3. zero-pad to ``n_fft = pad_factor · N`` rounded up to a power of two (default
   ``pad_factor = 8``). Padding adds no resolution — that stays ``1/(N Δt)`` — but it
   interpolates the spectrum between the bins, so the peak of a line that falls
   between bins is read to within the Hann scalloping loss at 1/16 bin (< 0.5 %);
4. one-sided amplitude ``A(f_j) = 2 |Σ_k w_k y_k e^{−2πi jk/n_fft}| / Σ_k w_k``
   (the DC and Nyquist bins are not doubled).

With this *coherent-gain* normalisation a sinusoid ``A sin(2πf t + φ)`` shows a peak
of height ≈ A at f, in the units of the signal (metres for the wall elevation),
whatever the window, the length or the padding (tested in ``tests/test_spectra.py``).
A decaying residual shows its mean amplitude over the segment.

References
----------
.. [1] F. J. Harris, "On the use of windows for harmonic analysis with the discrete
   Fourier transform", Proc. IEEE 66(1), 51-83, 1978 (coherent gain, scalloping loss).
.. [2] Thesis (``reference/thesis-input-shapers-liquid-slosh.txt``) §3.2.2 and §4.3.2.

Examples
--------
>>> import numpy as np
>>> t = np.arange(0.0, 4.0, 0.001)
>>> s = amplitude_spectrum(t, 0.01 * np.sin(2 * np.pi * 2.5 * t))
>>> f, a = s.peak()
>>> round(f, 2), round(a, 4)
(2.5, 0.01)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive

if TYPE_CHECKING:
    from sloshshaper.simulate.result import SimResult

__all__ = ["Spectrum", "amplitude_spectrum", "residual_spectrum", "response_spectrum"]

WINDOWS = ("hann", "boxcar")
DETRENDS = ("mean", "linear", "none")


@dataclass(frozen=True, eq=False)
class Spectrum:
    """One-sided amplitude spectrum of a sampled segment (see the module docstring).

    Parameters
    ----------
    freq_hz : (n,) array
        Frequencies, Hz, from 0 to the Nyquist frequency, spacing ``sample_rate_hz / n_fft``.
    amplitude : (n,) array
        Amplitude in the units of the signal (m for an elevation): a sinusoid of amplitude A
        shows a peak ≈ A.
    label : str
        Legend label (e.g. ``"unshaped"``).
    t_start_s, t_end_s : float
        The analysed segment, s.
    sample_rate_hz : float
        Sampling rate of the segment, Hz.
    n_samples, n_fft : int
        Samples in the segment and FFT length after zero-padding.
    window, detrend : str
        The window (``"hann"`` or ``"boxcar"``) and the detrending used.
    mode_frequencies_hz : (k,) array
        Analytic mode frequencies to mark on plots, Hz (may be empty).
    mode_excited : (k,) bool array
        Which of those modes lateral motion excites (all, when its length differs).

    Raises
    ------
    SloshshaperError
        If ``freq_hz`` and ``amplitude`` differ in length or a value is not finite.
    """

    freq_hz: np.ndarray
    amplitude: np.ndarray
    label: str
    t_start_s: float
    t_end_s: float
    sample_rate_hz: float
    n_samples: int
    n_fft: int
    window: str = "hann"
    detrend: str = "mean"
    mode_frequencies_hz: np.ndarray = field(default_factory=lambda: np.zeros(0))
    mode_excited: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))

    def __post_init__(self) -> None:
        f = as_float_array("freq_hz", self.freq_hz)
        a = as_float_array("amplitude", self.amplitude)
        if f.shape != a.shape:
            raise SloshshaperError(f"freq_hz and amplitude differ in length: {f.size} vs {a.size}")
        m = as_float_array("mode_frequencies_hz", self.mode_frequencies_hz)
        e = np.array(self.mode_excited, dtype=bool).reshape(-1)
        if e.size != m.size:
            e = np.ones(m.size, dtype=bool)
        e.setflags(write=False)
        for name, val in (("freq_hz", f), ("amplitude", a), ("mode_frequencies_hz", m), ("mode_excited", e)):
            object.__setattr__(self, name, val)

    @property
    def resolution_hz(self) -> float:
        """True frequency resolution ``1 / (N Δt)``, Hz (padding does not improve it)."""
        return self.sample_rate_hz / self.n_samples

    def peak(self, lo_hz: float = 0.0, hi_hz: float | None = None) -> tuple[float, float]:
        """Frequency (Hz) and amplitude of the largest value in ``[lo_hz, hi_hz]``.

        Parameters
        ----------
        lo_hz : float, default 0.0
            Lower end of the band, Hz.
        hi_hz : float, optional
            Upper end of the band, Hz; default the Nyquist frequency.

        Returns
        -------
        freq_hz : float
            Frequency of the largest bin, Hz.
        amplitude : float
            Its amplitude, in the units of the signal.

        Raises
        ------
        SloshshaperError
            If no bin lies in the band.
        """
        hi = self.freq_hz[-1] if hi_hz is None else hi_hz
        sel = (self.freq_hz >= lo_hz) & (self.freq_hz <= hi)
        if not np.any(sel):
            raise SloshshaperError(
                f"no spectrum bin in [{lo_hz:g}, {hi:g}] Hz; the spectrum spans 0..{self.freq_hz[-1]:g} Hz"
            )
        idx = np.flatnonzero(sel)
        j = idx[int(np.argmax(self.amplitude[idx]))]
        return float(self.freq_hz[j]), float(self.amplitude[j])

    def amplitude_near(self, freq_hz: float, half_width_hz: float | None = None) -> float:
        """Largest amplitude within ``freq_hz ± half_width_hz`` (default one resolution bin).

        Parameters
        ----------
        freq_hz : float
            Centre of the band, Hz.
        half_width_hz : float, optional
            Half-width of the band, Hz; default :attr:`resolution_hz`.

        Returns
        -------
        float
            The largest amplitude in the band, in the units of the signal.
        """
        hw = self.resolution_hz if half_width_hz is None else float(half_width_hz)
        return self.peak(max(0.0, freq_hz - hw), freq_hz + hw)[1]

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON description (the settings; the curve itself goes to CSV).

        Returns
        -------
        dict
            Label, segment (s), sample rate and resolution (Hz), sample and FFT counts,
            window and detrending.
        """
        return {
            "label": self.label,
            "t_start_s": self.t_start_s,
            "t_end_s": self.t_end_s,
            "sample_rate_hz": self.sample_rate_hz,
            "n_samples": self.n_samples,
            "n_fft": self.n_fft,
            "resolution_hz": self.resolution_hz,
            "window": self.window,
            "detrend": self.detrend,
        }

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw this spectrum (see :func:`sloshshaper.plotting.analysis.spectra_plot`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Draw into it; default a new figure.
        **kwargs
            Passed on to :func:`~sloshshaper.plotting.analysis.spectra_plot`
            (``max_freq_hz``, ``title``, ``unit_scale``, ``unit``, ...).

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on.
        """
        from sloshshaper.plotting.analysis import spectra_plot

        return spectra_plot([self], ax=ax, **kwargs)


def _next_pow2(n: int) -> int:
    return 1 << max(0, math.ceil(math.log2(max(n, 1))))


def amplitude_spectrum(
    t: np.ndarray,
    signal: np.ndarray,
    *,
    t_start_s: float | None = None,
    t_end_s: float | None = None,
    window: str = "hann",
    pad_factor: int = 8,
    detrend: str = "mean",
    label: str = "",
    mode_frequencies_hz: np.ndarray | None = None,
    mode_excited: np.ndarray | None = None,
) -> Spectrum:
    """One-sided amplitude spectrum of ``signal(t)`` on ``[t_start_s, t_end_s]``.

    Parameters
    ----------
    t : (N,) array
        Uniformly spaced sample times, s (checked to 1e-6 relative).
    signal : (N,) array
        Samples (any unit; the amplitude comes out in the same unit).
    t_start_s, t_end_s : float, optional
        Segment to analyse (default: the whole record). At least 8 samples.
    window : {"hann", "boxcar"}
        Taper applied before the transform.
    pad_factor : int
        Zero-pad to ``pad_factor · N`` rounded up to a power of two (≥ 1).
    detrend : {"mean", "linear", "none"}
        What to subtract from the segment first.
    label : str
        Legend label.
    mode_frequencies_hz, mode_excited : array, optional
        Mode frequencies (Hz) to mark on plots, and which lateral motion excites.

    Returns
    -------
    Spectrum
        Frequencies from 0 to Nyquist and the amplitude in the signal's unit.

    Raises
    ------
    SloshshaperError
        If ``t`` and ``signal`` differ in length or are not finite, an unknown window or
        detrend, ``pad_factor`` not a whole number ≥ 1, ``t`` not uniformly spaced and
        ascending, or fewer than 8 samples in the record or the segment.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 2.0, 2001)
    >>> s = amplitude_spectrum(t, 3.0 * np.cos(2 * np.pi * 5.0 * t), window="boxcar")
    >>> round(s.peak()[1], 1)
    3.0
    """
    tt = as_float_array("t", t)
    y = as_float_array("signal", signal)
    if tt.shape != y.shape:
        raise SloshshaperError(f"t and signal must have equal lengths, got {tt.size} and {y.size}")
    if window not in WINDOWS:
        raise SloshshaperError(f"window must be one of {', '.join(WINDOWS)}, got {window!r}")
    if detrend not in DETRENDS:
        raise SloshshaperError(f"detrend must be one of {', '.join(DETRENDS)}, got {detrend!r}")
    if int(pad_factor) != pad_factor or pad_factor < 1:
        raise SloshshaperError(f"pad_factor must be a whole number >= 1, got {pad_factor!r}")
    if tt.size < 8:
        raise SloshshaperError(f"need at least 8 samples for a spectrum, got {tt.size}")
    dt = np.diff(tt)
    step = float(np.mean(dt))
    if step <= 0 or np.max(np.abs(dt - step)) > 1e-6 * step + 1e-12:
        raise SloshshaperError("t must be uniformly spaced and ascending for an FFT spectrum")
    lo = tt[0] if t_start_s is None else float(t_start_s)
    hi = tt[-1] if t_end_s is None else float(t_end_s)
    sel = (tt >= lo - 1e-9 * step) & (tt <= hi + 1e-9 * step)
    n = int(np.count_nonzero(sel))
    if n < 8:
        raise SloshshaperError(
            f"the segment {lo:.6g}..{hi:.6g} s holds {n} samples; a spectrum needs at least 8 "
            f"(record spans {tt[0]:.6g}..{tt[-1]:.6g} s)"
        )
    seg = y[sel].copy()
    ts = tt[sel]
    if detrend == "mean":
        seg -= seg.mean()
    elif detrend == "linear":
        coef = np.polyfit(ts - ts[0], seg, 1)
        seg -= np.polyval(coef, ts - ts[0])
    w = np.hanning(n) if window == "hann" else np.ones(n)
    n_fft = _next_pow2(int(pad_factor) * n)
    spec = np.fft.rfft(seg * w, n=n_fft)
    amp = np.abs(spec) * (2.0 / w.sum())
    amp[0] *= 0.5
    if n_fft % 2 == 0:
        amp[-1] *= 0.5
    fs = 1.0 / step
    freq = np.fft.rfftfreq(n_fft, d=step)
    modes = np.zeros(0) if mode_frequencies_hz is None else np.asarray(mode_frequencies_hz, dtype=float)
    exc = np.ones(modes.size, dtype=bool) if mode_excited is None else np.asarray(mode_excited, dtype=bool)
    return Spectrum(
        freq_hz=freq,
        amplitude=amp,
        label=label,
        t_start_s=float(ts[0]),
        t_end_s=float(ts[-1]),
        sample_rate_hz=fs,
        n_samples=n,
        n_fft=n_fft,
        window=window,
        detrend=detrend,
        mode_frequencies_hz=modes,
        mode_excited=exc,
    )


def residual_spectrum(
    result: SimResult,
    *,
    label: str = "",
    mode_frequencies_hz: np.ndarray | None = None,
    mode_excited: np.ndarray | None = None,
    window: str = "hann",
    pad_factor: int = 8,
) -> Spectrum:
    """Spectrum of the wall elevation after the cart settles (thesis Fig. 4-8).

    ``result`` is a :class:`sloshshaper.simulate.SimResult` (``t_s``, ``wall_elevation_m``
    and ``settling_time_s``); the segment is ``T_s ≤ t ≤ T_f``.

    Parameters
    ----------
    result : SimResult
        The simulated move (``t_s``, ``wall_elevation_m``, ``settling_time_s``).
    label : str, optional
        Legend label.
    mode_frequencies_hz, mode_excited : (k,) array, optional
        Mode frequencies (Hz) to mark on plots, and which lateral motion excites.
    window : {"hann", "boxcar"}, default "hann"
        Taper applied before the transform.
    pad_factor : int, default 8
        Zero-pad to ``pad_factor · N`` rounded up to a power of two (≥ 1).

    Returns
    -------
    Spectrum
        The amplitude spectrum, m, of the wall elevation for T_s ≤ t ≤ T_f.

    Raises
    ------
    SloshshaperError
        If the settling time is not > 0, or the segment after it is too short
        (:func:`amplitude_spectrum`).
    """
    ts = check_positive("settling_time_s", float(result.settling_time_s), "s")
    t = np.asarray(result.t_s, dtype=float)
    return amplitude_spectrum(
        t,
        np.asarray(result.wall_elevation_m, dtype=float),
        t_start_s=ts,
        window=window,
        pad_factor=pad_factor,
        label=label,
        mode_frequencies_hz=mode_frequencies_hz,
        mode_excited=mode_excited,
    )


def response_spectrum(
    result: SimResult,
    *,
    label: str = "",
    mode_frequencies_hz: np.ndarray | None = None,
    mode_excited: np.ndarray | None = None,
    window: str = "boxcar",
    pad_factor: int = 8,
) -> Spectrum:
    """Spectrum of the whole wall-elevation record, move included (thesis Figs. 3-7, 3-8).

    The default window here is ``"boxcar"``: the record starts with the liquid at rest and
    ends with the slosh decayed, so it has no end discontinuity to taper, and a Hann window
    would weight the move itself (the first second) almost to zero.

    Parameters
    ----------
    result : SimResult
        The simulated move (``t_s``, ``wall_elevation_m``).
    label : str, optional
        Legend label.
    mode_frequencies_hz, mode_excited : (k,) array, optional
        Mode frequencies (Hz) to mark on plots, and which lateral motion excites.
    window : {"hann", "boxcar"}, default "boxcar"
        Taper applied before the transform.
    pad_factor : int, default 8
        Zero-pad to ``pad_factor · N`` rounded up to a power of two (≥ 1).

    Returns
    -------
    Spectrum
        The amplitude spectrum, m, of the whole wall-elevation record.

    Raises
    ------
    SloshshaperError
        What :func:`amplitude_spectrum` refuses (a bad window or pad factor).
    """
    return amplitude_spectrum(
        np.asarray(result.t_s, dtype=float),
        np.asarray(result.wall_elevation_m, dtype=float),
        window=window,
        pad_factor=pad_factor,
        label=label,
        mode_frequencies_hz=mode_frequencies_hz,
        mode_excited=mode_excited,
    )
