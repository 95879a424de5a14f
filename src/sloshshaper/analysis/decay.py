"""The free decay of the water level after the cart stops: liquid damping and frequency.

:func:`free_decay` fits damped sinusoids to the record after :func:`cart_stop_time`
(thesis §3.2.2, Fig. 3-6: the thesis read ζ_K = 0.0025 s from such a decay by hand).
:func:`covariance` is the Gauss-Newton covariance both this fit and
:func:`sloshshaper.analysis.fit.fit` report their standard errors with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.io.runs import Run

__all__ = ["NULL_RTOL", "FreeDecay", "cart_stop_time", "covariance", "free_decay"]


@dataclass(frozen=True, eq=False)
class FreeDecay:
    """Liquid damping and frequency read from the free decay after the cart stops.

    Parameters
    ----------
    t_start_s, t_end_s : float
        The analysed segment, s (from the cart's stop to the end of the record).
    frequency_hz : float
        Undamped natural frequency of the first mode ``f_n = √(ω_d² + σ²)/2π``, Hz.
    damping_ratio : float
        Modal damping ratio ζ_1 = σ/ω_n of the envelope fit.
    zeta_k_s : float
        The stiffness-proportional coefficient that gives this ζ_1: ζ_K = 2ζ_1/ω_1, s
        (thesis eq. 2-19; the thesis found 0.0025 s by hand).
    frequency_stderr_hz, damping_ratio_stderr : float
        Standard errors from the Jacobian of the envelope fit.
    log_decrement_damping_ratio : float
        ζ from the logarithmic decrement of the positive peaks (a cross-check; NaN with
        fewer than three peaks above ten sensor quanta): δ = −(slope of ln y_peak vs t)·T,
        ζ = δ/√(4π² + δ²).
        Higher modes riding on the early peaks bias it upwards.
    amplitude_m : float
        Envelope amplitude of the first mode at ``t_start_s``, m.
    n_modes : int
        Damped sinusoids fitted together (the second absorbs the faster-decaying mode 2).
    rms_residual_m : float
        RMS of the fit residual, m.
    """

    t_start_s: float
    t_end_s: float
    frequency_hz: float
    damping_ratio: float
    zeta_k_s: float
    frequency_stderr_hz: float
    damping_ratio_stderr: float
    log_decrement_damping_ratio: float
    amplitude_m: float
    n_modes: int
    rms_residual_m: float

    def to_dict(self) -> dict[str, float | int]:
        """Plain-JSON description.

        Returns
        -------
        dict
            Every field by name; non-finite floats (e.g. a NaN log-decrement ζ) as None.
        """
        return {k: _jsonable(getattr(self, k)) for k in self.__dataclass_fields__}


def _jsonable(v: Any) -> Any:
    if isinstance(v, float | np.floating):
        return float(v) if math.isfinite(v) else None
    return v


def cart_stop_time(run: Run, *, tolerance_m: float | None = None) -> float:
    """First time after which the cart stays within ``tolerance_m`` of its final position, s.

    Default tolerance: the larger of 0.2 mm and 0.2 % of the travelled range, so encoder
    quantization (thesis appendix A: 0.0454 mm/count) and noise do not hide the stop.
    """
    x = run.x_m
    rng = float(np.max(x) - np.min(x))
    tol = max(2e-4, 0.002 * rng) if tolerance_m is None else check_positive("tolerance_m", tolerance_m, "m")
    final = float(np.median(x[-max(5, x.size // 50):]))
    outside = np.flatnonzero(np.abs(x - final) > tol)
    if outside.size == 0:
        return float(run.t_s[0])
    k = int(outside[-1]) + 1
    if k >= x.size:
        raise SloshshaperError("the cart never comes to rest in this run; no free decay to analyse")
    return float(run.t_s[k])


def _damped_sum(p: np.ndarray, tau: np.ndarray, n: int) -> np.ndarray:
    y = np.full_like(tau, p[0])
    for k in range(n):
        sig, om, a, b = p[1 + 4 * k: 5 + 4 * k]
        env = np.exp(-sig * tau)
        y += env * (a * np.cos(om * tau) + b * np.sin(om * tau))
    return y


def free_decay(
    run: Run,
    *,
    t_start_s: float | None = None,
    margin_s: float = 0.5,
    n_modes: int = 2,
    frequency_guess_hz: float | None = None,
) -> FreeDecay:
    """Fit the free decay of the water level after the cart stops (thesis §3.2.2, Fig. 3-6).

    Model on ``τ = t − t_start``:

    .. math:: η(τ) = c + \\sum_{k=1}^{K} e^{-σ_k τ}\\,(a_k \\cos ω_{d,k} τ + b_k \\sin ω_{d,k} τ)

    fitted by nonlinear least squares (scipy.optimize.least_squares), started from the
    FFT peak of the segment (Hann window, 8× zero padding) and the logarithmic
    decrement of its peaks. K = 2 by default: the second *excited* mode (n = 3, about
    1.9 × f_1 for the thesis tank; 4.86 Hz at 4 cm) decays faster but biases a
    single-sinusoid fit in the first seconds. Results for the first mode (the lower
    frequency): ``f_n = √(ω_d² + σ²)/2π``, ``ζ = σ/ω_n``, ``ζ_K = 2ζ/ω_n``.

    Parameters
    ----------
    run : Run
        A run whose cart comes to rest before the end of the record.
    t_start_s : float, optional
        Start of the free decay, s; default :func:`cart_stop_time` + ``margin_s``.
    margin_s : float
        Wait this long after the detected stop (default 0.5 s). Right after the stop the
        sloshing force still pushes the stuck cart past its static limit now and then;
        these small slips (and the P loop's answer) take energy out of the liquid, so a
        segment starting at the stop reads a damping several per cent too high (seen on
        synthetic runs of the thesis rig: +8 % at the stop, within 3 % after 0.5 s).
    n_modes : int
        Damped sinusoids to fit (1 or 2).
    frequency_guess_hz : float, optional
        Start value of the first-mode frequency; default the FFT peak.

    Returns
    -------
    FreeDecay
        First-mode frequency, damping, ζ_K, their errors, the log-decrement cross-check.

    Raises
    ------
    SloshshaperError
        No rest, ``n_modes`` not 1 or 2, a non-finite start or margin, a guess not > 0,
        under 16 samples or 3 periods in the segment, or a fit that does not converge.

    Examples
    --------
    >>> import numpy as np
    >>> from sloshshaper.io.runs import Run
    >>> t = np.arange(0, 8, 0.002)
    >>> x = np.minimum(t, 1.0) * 0.6
    >>> w = 2 * np.pi * 2.578
    >>> lvl = np.where(t > 1, 0.01 * np.exp(-0.02 * w * (t - 1)) * np.cos(w * np.sqrt(1 - 4e-4) * (t - 1)), 0)
    >>> d = free_decay(Run(t_s=t, x_m=x, level_m=lvl), n_modes=1)
    >>> round(d.frequency_hz, 3), round(d.damping_ratio, 4)
    (2.578, 0.02)
    """
    from scipy.optimize import least_squares

    if n_modes not in (1, 2):
        raise SloshshaperError(f"n_modes must be 1 or 2, got {n_modes!r}")
    t0 = (
        cart_stop_time(run) + check_finite("margin_s", margin_s)
        if t_start_s is None
        else check_finite("t_start_s", t_start_s)
    )
    sel = run.t_s >= t0
    tau = run.t_s[sel] - t0
    y = run.level_m[sel]
    if tau.size < 16:
        raise SloshshaperError(f"free decay from {t0:.3f} s holds only {tau.size} samples; need >= 16")
    freq, ampl = _hann_spectrum(tau, y)
    band = freq > 0.3
    f_guess = (
        float(freq[band][np.argmax(ampl[band])])
        if frequency_guess_hz is None
        else check_positive("frequency_guess_hz", frequency_guess_hz, "Hz")
    )
    if tau[-1] * f_guess < 3.0:
        raise SloshshaperError(
            f"free decay segment {t0:.3f}..{run.t_s[-1]:.3f} s spans {tau[-1] * f_guess:.1f} periods "
            f"of the {f_guess:.3g} Hz mode; record at least 3 periods after the cart stops"
        )
    zeta_ld = _log_decrement(tau, y - np.mean(y), f_guess)
    p0, lo, hi = _start_point(y, f_guess, zeta_ld, n_modes)
    scale = max(float(np.max(np.abs(y - np.mean(y)))), 1e-12)

    def resid(p: np.ndarray) -> np.ndarray:
        return (_damped_sum(p, tau, n_modes) - y) / scale

    sol = least_squares(resid, np.array(p0), bounds=(lo, hi), x_scale="jac", max_nfev=2000)
    if sol.status <= 0:
        raise SloshshaperError(f"free-decay fit did not converge: {sol.message}")
    p = sol.x
    k = 0 if n_modes == 1 or p[2] <= p[6] else 1  # the lower-frequency sinusoid is mode 1
    i_sig, i_om, i_a, i_b = 1 + 4 * k, 2 + 4 * k, 3 + 4 * k, 4 + 4 * k
    sig, om_d = float(p[i_sig]), float(p[i_om])
    om_n = math.hypot(om_d, sig)
    zeta = sig / om_n
    dof = max(1, tau.size - p.size)
    s2 = float(np.sum((sol.fun * scale) ** 2)) / dof
    cov = covariance(sol.jac * scale, s2)
    f_se, z_se = _first_mode_errors(cov[np.ix_([i_sig, i_om], [i_sig, i_om])], sig, om_d)
    return FreeDecay(
        t_start_s=float(t0),
        t_end_s=float(run.t_s[-1]),
        frequency_hz=om_n / (2 * np.pi),
        damping_ratio=zeta,
        zeta_k_s=2.0 * zeta / om_n,
        frequency_stderr_hz=f_se,
        damping_ratio_stderr=z_se,
        log_decrement_damping_ratio=zeta_ld,
        amplitude_m=float(math.hypot(p[i_a], p[i_b])),
        n_modes=n_modes,
        rms_residual_m=float(np.sqrt(np.mean((sol.fun * scale) ** 2))),
    )


def _start_point(
    y: np.ndarray, f_guess: float, zeta_ld: float, n_modes: int
) -> tuple[list[float], list[float], list[float]]:
    """(start, lower, upper) of (c, σ_1, ω_1, a_1, b_1[, σ_2, ω_2, a_2, b_2]) for the decay fit."""
    z0 = zeta_ld if math.isfinite(zeta_ld) and 0 < zeta_ld < 0.5 else 0.02
    om0 = 2 * np.pi * f_guess
    amp = float(np.max(np.abs(y - np.mean(y))))
    p0 = [float(np.mean(y)), z0 * om0, om0, amp, 0.0]
    lo = [-np.inf, 0.0, 0.5 * om0, -np.inf, -np.inf]
    hi = [np.inf, 0.5 * om0, 1.5 * om0, np.inf, np.inf]
    if n_modes == 2:
        # second excited mode (n = 3): √(3 tanh(3πh/L)/tanh(πh/L)) ≈ 1.9 × ω_1 for h/L = 0.4
        om1 = 1.9 * om0
        p0 += [z0 * om1, om1, 0.1 * amp, 0.0]
        lo += [0.0, 1.3 * om0, -np.inf, -np.inf]
        hi += [0.8 * om1, 3.0 * om0, np.inf, np.inf]
    return p0, lo, hi


def _first_mode_errors(sub: np.ndarray, sig: float, om_d: float) -> tuple[float, float]:
    """Standard errors of f_n = hypot(ω_d, σ)/2π and ζ = σ/ω_n from the (σ, ω_d) covariance ``sub``."""
    om_n = math.hypot(om_d, sig)
    g_f = np.array([sig, om_d]) / om_n / (2 * np.pi)
    g_z = np.array([1.0 / om_n - sig**2 / om_n**3, -sig * om_d / om_n**3])
    if np.all(np.isfinite(sub)):
        f_se = math.sqrt(max(float(g_f @ sub @ g_f), 0.0))
        z_se = math.sqrt(max(float(g_z @ sub @ g_z), 0.0))
    else:  # pragma: no cover - mode 1 always carries information in a decay that passed the checks
        f_se = z_se = math.inf
    return f_se, z_se


def _hann_spectrum(tau: np.ndarray, y: np.ndarray, pad_factor: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Hann-windowed, mean-removed, zero-padded amplitude spectrum (start value only)."""
    w = np.hanning(y.size)
    n_fft = 1 << math.ceil(math.log2(pad_factor * y.size))
    amp = np.abs(np.fft.rfft((y - y.mean()) * w, n=n_fft)) * 2.0 / w.sum()
    return np.fft.rfftfreq(n_fft, d=float(tau[1] - tau[0])), amp


def _log_decrement(tau: np.ndarray, y: np.ndarray, f_hz: float) -> float:
    """ζ from the log decrement: a line through ln(peak) vs time, one positive peak per period."""
    period = 1.0 / f_hz
    times, peaks = [], []
    k = 0
    while (k + 1) * period <= tau[-1]:
        sel = np.flatnonzero((tau >= k * period) & (tau < (k + 1) * period))
        if sel.size:
            j = sel[int(np.argmax(y[sel]))]
            if y[j] > 0:
                times.append(float(tau[j]))
                peaks.append(float(y[j]))
        k += 1
    # peaks within ten sensor quanta of zero carry no decay information (quantized encoders)
    levels = np.unique(np.round(y, 12))
    steps = np.diff(levels)
    quantum = float(np.min(steps)) if steps.size else 0.0
    keep = [i for i, pk in enumerate(peaks) if pk > 10 * quantum]
    times = [times[i] for i in keep]
    peaks = [peaks[i] for i in keep]
    if len(peaks) < 3:
        return math.nan
    slope = float(np.polyfit(np.array(times), np.log(np.array(peaks)), 1)[0])  # −σ
    delta = -slope * period
    return delta / math.sqrt(4 * np.pi**2 + delta**2)


#: Singular values of the Jacobian below this fraction of the largest are "no information".
NULL_RTOL = 1e-8


def covariance(jac: np.ndarray, s2: float) -> np.ndarray:
    """(JᵀJ)⁻¹·s² via the SVD.

    Directions whose singular value is below :data:`NULL_RTOL` × the largest carry no
    information: every parameter with a component along one gets an infinite variance
    (and NaN covariances) instead of the pseudo-inverse's misleading small number.
    """
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    if sv.size == 0 or sv[0] == 0.0:
        return np.full((jac.shape[1], jac.shape[1]), np.inf)
    good = sv > NULL_RTOL * sv[0]
    inv = np.zeros_like(sv)
    inv[good] = 1.0 / sv[good] ** 2
    cov = (vt.T * inv) @ vt * s2
    if not np.all(good):
        hit = np.any(np.abs(vt[~good]) > 1e-3, axis=0)
        cov[hit, :] = np.nan
        cov[:, hit] = np.nan
        cov[hit, hit] = np.inf
    return cov
