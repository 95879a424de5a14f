"""A predicted wall slosh height against a measured one recorded on another clock.

A camera record of the slosh height (e.g. the UNIBO planar experiments in ``data/unibo/``)
starts at some unknown time relative to the commanded trajectory the prediction was computed
on. :func:`compare_wall_height` finds the lag L of best correlation, measured(t) ≈
predicted(t − L), over a window of the trajectory clock, and reports over that window the
peak error (predicted − measured maximum, relative to the measured) and the RMS error, as
the peers' validation of those experiments does (Di Leva et al. 2025, their
``HeightComparisons.m``; ``data/unibo/README.md``). The measured height is compared as |h|: a
camera estimate of the highest surface point can dip below zero, a true maximum cannot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array

__all__ = ["HeightComparison", "compare_wall_height"]


@dataclass(frozen=True, eq=False)
class HeightComparison:
    """Predicted against measured wall height over a window, after the best lag (SI units).

    Parameters
    ----------
    lag_s : float
        Lag L, s: the measured sample at t_meas is compared with the prediction at t_meas − L.
    correlation : float
        Pearson correlation of measured |h| and predicted height at that lag, over the window.
    time_s : (k,) ndarray
        The measured sample times inside the window, on the prediction's clock (t_meas − L), s.
    measured_m, predicted_m : (k,) ndarray
        |measured height| and the prediction interpolated at ``time_s``, m.
    """

    lag_s: float
    correlation: float
    time_s: np.ndarray
    measured_m: np.ndarray
    predicted_m: np.ndarray

    @property
    def measured_peak_m(self) -> float:
        """Largest |measured height| in the window, m."""
        return float(self.measured_m.max())

    @property
    def predicted_peak_m(self) -> float:
        """Largest predicted height in the window, m."""
        return float(self.predicted_m.max())

    @property
    def peak_error_pct(self) -> float:
        """(predicted − measured peak) / measured peak, %."""
        return 100.0 * (self.predicted_peak_m - self.measured_peak_m) / self.measured_peak_m

    @property
    def rms_error_m(self) -> float:
        """RMS of predicted − |measured| over the window, m."""
        return float(np.sqrt(np.mean((self.predicted_m - self.measured_m) ** 2)))


def _check_series(name: str, t, h) -> tuple[np.ndarray, np.ndarray]:
    t = as_float_array(f"{name}_time_s", t)
    h = as_float_array(f"{name}_height_m", h)
    if t.ndim != 1 or t.shape != h.shape or t.size < 2:
        raise SloshshaperError(f"{name} time and height must be equal 1-D arrays of >= 2 samples, "
                               f"got shapes {t.shape} and {h.shape}")
    if np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
        raise SloshshaperError(f"{name} times must increase: sample {k} has t = {t[k]:g} s "
                               f"after {t[k - 1]:g} s")
    return t, h


def compare_wall_height(
    predicted_time_s,
    predicted_height_m,
    measured_time_s,
    measured_height_m,
    *,
    window_s: tuple[float, float],
    lag_step_s: float | None = None,
) -> HeightComparison:
    """Align a measured wall height on a prediction by the best correlation, then compare them.

    Parameters
    ----------
    predicted_time_s, predicted_height_m : (N,) array_like
        The prediction on its own clock, s, and its wall height, m (e.g.
        :attr:`sloshshaper.simulate.planar.PlanarSlosh.wall_height_m`).
    measured_time_s, measured_height_m : (M,) array_like
        The record on its clock, s, and its height, m (compared as |h|).
    window_s : (float, float)
        Start and end of the compared window on the prediction's clock, s (inside the
        prediction; e.g. the motion and some seconds after it).
    lag_step_s : float, optional
        Step of the lag search, s; default half the median interval of the record.

    Returns
    -------
    HeightComparison
        The lag, the compared samples and the peak and RMS errors.

    Raises
    ------
    SloshshaperError
        If a series is not 1-D, increasing and of equal lengths, the window is not inside the
        prediction, the record is shorter than the window, or ``lag_step_s`` is not > 0.
    """
    tp, hp = _check_series("predicted", predicted_time_s, predicted_height_m)
    tm, hm = _check_series("measured", measured_time_s, measured_height_m)
    start, end = (float(v) for v in window_s)
    if not (tp[0] <= start < end <= tp[-1]):
        raise SloshshaperError(f"window_s must lie inside the prediction ({tp[0]:g} to {tp[-1]:g} s) "
                               f"with start < end, got ({start:g}, {end:g}) s")
    step = 0.5 * float(np.median(np.diff(tm))) if lag_step_s is None else float(lag_step_s)
    if not (np.isfinite(step) and step > 0):
        raise SloshshaperError(f"lag_step_s must be > 0, got {lag_step_s!r}")
    inside = (tp >= start) & (tp <= end)
    tw, hw = tp[inside], hp[inside]
    lags = np.arange(tm[0] - tw[0], tm[-1] - tw[-1], step)
    if lags.size == 0:
        raise SloshshaperError(f"the record ({tm[-1] - tm[0]:g} s) is shorter than the window "
                               f"({tw[-1] - tw[0]:g} s)")
    best, best_lag = -np.inf, float(lags[0])
    for lag in lags:
        with np.errstate(invalid="ignore", divide="ignore"):  # a flat stretch of record: no correlation
            c = np.corrcoef(np.interp(tw + lag, tm, np.abs(hm)), hw)[0, 1]
        if c > best:
            best, best_lag = float(c), float(lag)
    shifted = tm - best_lag
    keep = (shifted >= start) & (shifted <= end)
    times = shifted[keep]
    measured = np.abs(hm[keep])
    predicted = np.interp(times, tp, hp)
    for a in (times, measured, predicted):
        a.setflags(write=False)
    return HeightComparison(lag_s=best_lag, correlation=best, time_s=times,
                            measured_m=measured, predicted_m=predicted)
