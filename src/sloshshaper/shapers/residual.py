"""Residual vibration of a shaper on a damped second-order mode, and what follows from it.

For a mode of natural frequency ω = 2πf (undamped, rad/s) and damping ratio ζ, the
vibration left after the last impulse, as a fraction of what one unit impulse at t = 0
leaves (thesis eq. 1-5; Singer & Seering 1990), is

    V(ω, ζ) = e^{−ζωt_n} √(C² + S²),
    C = Σ_i A_i e^{ζωt_i} cos(ω_d t_i),   S = Σ_i A_i e^{ζωt_i} sin(ω_d t_i),   ω_d = ω√(1 − ζ²).

Equivalently ``V = |Σ_i A_i exp(ω (t_i − t_n)(ζ + j√(1 − ζ²)))|``, the form used here
(it never overflows: every exponent is ≤ 0). The same V multiplies the residual
amplitude of any command the shaper filters, so ``V(f)`` over a range of ``f`` is the
shaper's *sensitivity curve* (thesis Fig. 1-6).

References
----------
.. [1] N. C. Singer and W. P. Seering, "Preshaping command inputs to reduce system
   vibration", J. Dyn. Sys., Meas., Control 112(1), 76-82, 1990.
.. [2] W. Singhose, W. Seering and N. Singer, "Residual vibration reduction using vector
   diagrams to generate shaped inputs", J. Mech. Design 116(2), 654-659, 1994.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_in_range, check_positive
from sloshshaper._roots import brentq  # scipy.optimize.brentq, bit for bit, without its 0.3 s import
from sloshshaper.shapers.design_mode import DESIGN_FREQ_RANGE_HZ, DESIGN_ZETA_MAX, check_design_mode
from sloshshaper.shapers.shaper import Shaper

__all__ = [
    "DESIGN_FREQ_RANGE_HZ",
    "DESIGN_ZETA_MAX",
    "SensitivityCurve",
    "check_design_mode",
    "insensitive_band",
    "insensitivity",
    "residual_vibration",
    "residual_vibration_slope",
    "sensitivity_curve",
    "step_response",
]


def _check_zeta_array(zeta: Any) -> np.ndarray:
    z = np.asarray(zeta, dtype=np.float64)
    if not np.all(np.isfinite(z)) or np.any(z < 0.0) or np.any(z >= 1.0):
        bad = z[~(np.isfinite(z) & (z >= 0.0) & (z < 1.0))].ravel()[0]
        raise SloshshaperError(f"zeta must be in [0, 1), got {float(bad):.6g}")
    return z


def _check_freq_array(freq_hz: Any) -> np.ndarray:
    f = np.asarray(freq_hz, dtype=np.float64)
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        bad = f[~(np.isfinite(f) & (f >= 0.0))].ravel()[0]
        raise SloshshaperError(f"freq_hz must be >= 0 Hz and finite, got {float(bad):.6g}")
    return f


def _vector_sum(
    amplitudes: np.ndarray, times: np.ndarray, omega: np.ndarray, zeta: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """W = Σ A_i exp(ω τ_i s) and dW/dω, τ_i = t_i − t_n, s = ζ + j√(1−ζ²); broadcast over ω, ζ."""
    tau = times - times[-1]
    s = zeta[..., None] + 1j * np.sqrt(1.0 - zeta[..., None] ** 2)
    phase = np.exp(omega[..., None] * tau * s)
    w = (amplitudes * phase).sum(axis=-1)
    dw = (amplitudes * tau * s * phase).sum(axis=-1)
    return w, dw


def residual_vibration(shaper: Shaper, freq_hz: Any, zeta: Any = 0.0) -> np.ndarray | float:
    """Residual vibration ``V(f, ζ)`` of ``shaper`` (thesis eq. 1-5), a fraction of the unshaped one.

    Parameters
    ----------
    shaper : Shaper
    freq_hz : float or array_like
        Undamped natural frequency of the mode, Hz (≥ 0).
    zeta : float or array_like, default 0
        Damping ratio of the mode, in [0, 1). Broadcast against ``freq_hz``.

    Returns
    -------
    float or ndarray
        V ≥ 0 with the broadcast shape of ``freq_hz`` and ``zeta`` (a float for scalars).
        V = 1 at f = 0 (Σ A = 1); V = 0 where the shaper cancels the mode.

    Raises
    ------
    SloshshaperError
        If ``shaper`` is not a `Shaper`, ``freq_hz`` is negative or not finite, or ``zeta`` is
        outside [0, 1).

    References
    ----------
    Thesis eq. 1-5; Singer & Seering (1990), eq. 7.

    Examples
    --------
    >>> from sloshshaper.shapers import zv
    >>> s = zv(2.0, 0.05)
    >>> round(float(residual_vibration(s, 2.0, 0.05)), 12)
    0.0
    >>> residual_vibration(zv(2.0, 0.0), [0.0, 1.0, 2.0]).round(6).tolist()  # undamped mode
    [1.0, 0.707107, 0.0]
    """
    if not isinstance(shaper, Shaper):
        raise SloshshaperError(f"shaper must be a Shaper, got {type(shaper).__name__}")
    f = _check_freq_array(freq_hz)
    z = _check_zeta_array(zeta)
    f, z = np.broadcast_arrays(f, z)
    w, _ = _vector_sum(shaper.amplitudes, shaper.times_s, 2.0 * np.pi * f, z)
    v = np.abs(w)
    return float(v) if v.ndim == 0 else v


def residual_vibration_slope(shaper: Shaper, freq_hz: Any, zeta: Any = 0.0) -> np.ndarray | float:
    """∂V/∂f (per Hz) at fixed ζ, analytic; where V = 0 it returns 0 (V has a corner there).

    A ZVD-type shaper has zero slope at its design point (Singer & Seering 1990).

    Parameters
    ----------
    shaper : Shaper
        The shaper.
    freq_hz : float or array_like
        Undamped natural frequency of the mode, Hz (>= 0).
    zeta : float or array_like
        Damping ratio, in [0, 1); broadcast against ``freq_hz``.

    Returns
    -------
    float or ndarray
        ∂V/∂f, 1/Hz, of the broadcast shape (a float for scalars).

    Raises
    ------
    SloshshaperError
        If ``freq_hz`` is negative or not finite, or ``zeta`` is outside [0, 1).
    """
    f = _check_freq_array(freq_hz)
    z = _check_zeta_array(zeta)
    f, z = np.broadcast_arrays(f, z)
    w, dw = _vector_sum(shaper.amplitudes, shaper.times_s, 2.0 * np.pi * f, z)
    v = np.abs(w)
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = np.where(v > 0.0, np.real(np.conj(w) * dw) / np.where(v > 0.0, v, 1.0), 0.0)
    slope = 2.0 * np.pi * slope
    return float(slope) if slope.ndim == 0 else slope


def insensitive_band(
    shaper: Shaper,
    freq_hz: float,
    zeta: float = 0.0,
    vtol: float = 0.05,
    *,
    max_ratio: float = 10.0,
) -> tuple[float, float]:
    """The frequency interval ``(f_lo, f_hi)`` around ``freq_hz`` on which V ≤ ``vtol``, Hz.

    The connected interval containing the design frequency (V is allowed ``1e-9`` above
    ``vtol`` there so an EI shaper, whose V equals V_tol at its design point, counts).
    Edges are found on a scan of 1e-4 relative steps and refined with Brent's method;
    an interval that is still open at ``max_ratio · freq_hz`` is cut there. Returns
    ``(freq_hz, freq_hz)`` when V(freq_hz) > vtol.

    Parameters
    ----------
    shaper : Shaper
        The shaper.
    freq_hz : float
        Design frequency, Hz, in :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ`.
    zeta : float
        Damping ratio of the mode, in [0, 1).
    vtol : float
        Vibration tolerance, fraction of unshaped, in (0, 1).
    max_ratio : float
        Upper end of the search, f / freq_hz, in (1, 1000].

    Returns
    -------
    (float, float)
        ``(f_lo, f_hi)``, Hz.

    Raises
    ------
    SloshshaperError
        If an argument is out of range, or V is not finite on the scan (impulse times × frequency
        overflow).
    """
    f0 = check_in_range("freq_hz", freq_hz, *DESIGN_FREQ_RANGE_HZ, unit="Hz")
    z = check_in_range("zeta", zeta, 0.0, 1.0, hi_open=True)
    vt = check_in_range("vtol", vtol, 0.0, 1.0, lo_open=True, hi_open=True)
    check_in_range("max_ratio", max_ratio, 1.0, 1e3, lo_open=True)
    slack = vt + 1e-9

    def excess(ratio: float) -> float:
        v = float(residual_vibration(shaper, ratio * f0, z))
        if not math.isfinite(v):
            raise SloshshaperError(
                f"residual vibration of {shaper.name or 'the shaper'} is not finite at {ratio * f0:.6g} Hz "
                f"(zeta {z:.6g}); its impulse times x frequency overflow"
            )
        return v - slack

    if excess(1.0) > 0.0:
        return (f0, f0)
    step = 1e-4
    up = np.arange(1.0, max_ratio + step / 2, step)
    down = np.arange(1.0, 0.0, -step)

    def edge(ratios: np.ndarray) -> float:
        v = np.asarray(residual_vibration(shaper, ratios * f0, z)) - slack
        out = np.nonzero(~(v <= 0.0))[0]  # NaN counts as out, and excess() then names it
        if out.size == 0:
            return float(ratios[-1]) if ratios[-1] > 1.0 else 0.0
        k = int(out[0])
        return brentq(excess, float(ratios[k - 1]), float(ratios[k]), xtol=1e-12)

    return (edge(down) * f0, edge(up) * f0)


def insensitivity(shaper: Shaper, freq_hz: float, zeta: float = 0.0, vtol: float = 0.05) -> float:
    """Insensitivity: width of the band where V ≤ vtol, relative to the design frequency.

    ``I = (f_hi − f_lo) / freq_hz`` for the interval of :func:`insensitive_band`
    (Singhose, Seering & Singer 1994). Undamped textbook values at 5 %: ZV ≈ 0.063,
    ZVD ≈ 0.287, EI ≈ 0.399 (pinned in ``tests/test_shapers_families.py``).

    Parameters
    ----------
    shaper : Shaper
        The shaper.
    freq_hz : float
        Design frequency, Hz.
    zeta : float
        Damping ratio of the mode, in [0, 1).
    vtol : float
        Vibration tolerance, fraction of unshaped, in (0, 1).

    Returns
    -------
    float
        I, dimensionless (0 when V(freq_hz) > vtol).

    Raises
    ------
    SloshshaperError
        As :func:`insensitive_band`.

    Examples
    --------
    >>> from sloshshaper.shapers import zvd
    >>> round(insensitivity(zvd(1.0, 0.0), 1.0, 0.0, 0.05), 3)
    0.287
    """
    lo, hi = insensitive_band(shaper, freq_hz, zeta, vtol)
    return (hi - lo) / float(freq_hz)


@dataclass(frozen=True, eq=False)
class SensitivityCurve:
    """V against frequency for one shaper designed at ``design_freq_hz`` (thesis Fig. 1-6).

    Parameters
    ----------
    freq_hz : (m,) ndarray
        Mode frequencies evaluated, Hz.
    vibration : (m,) ndarray
        Residual vibration V(f, ζ), fraction of unshaped.
    design_freq_hz, zeta : float
        The design point and the damping ratio used for every f.
    label : str
        Legend text (the shaper name).
    shaper : Shaper
    """

    freq_hz: np.ndarray
    vibration: np.ndarray
    design_freq_hz: float
    zeta: float
    label: str
    shaper: Shaper = field(repr=False)

    @property
    def frequency_ratio(self) -> np.ndarray:
        """f / f_design (the x axis of thesis Fig. 1-6)."""
        return self.freq_hz / self.design_freq_hz

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON form.

        Returns
        -------
        dict
            ``label``, ``design_freq_hz`` (Hz), ``zeta``, and the lists ``freq_hz`` (Hz) and
            ``vibration`` (fraction of unshaped).
        """
        return {
            "label": self.label,
            "design_freq_hz": self.design_freq_hz,
            "zeta": self.zeta,
            "freq_hz": self.freq_hz.tolist(),
            "vibration": self.vibration.tolist(),
        }

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw this curve (see :func:`sloshshaper.plotting.shapers.sensitivity_plot`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure when None.
        **kwargs
            Passed to :func:`~sloshshaper.plotting.shapers.sensitivity_plot`.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from sloshshaper.plotting.shapers import sensitivity_plot

        return sensitivity_plot([self], ax=ax, **kwargs)


def sensitivity_curve(
    shaper: Shaper,
    design_freq_hz: float,
    zeta: float = 0.0,
    *,
    ratio_range: tuple[float, float] = (0.0, 2.0),
    points: int = 801,
    label: str | None = None,
) -> SensitivityCurve:
    """Sample V(f, ζ) for f/f_design in ``ratio_range`` (thesis Fig. 1-6 data).

    Parameters
    ----------
    shaper : Shaper
        The shaper.
    design_freq_hz : float
        The frequency f_design the ratios refer to, Hz (> 0).
    zeta : float
        Damping ratio of the mode at every f, in [0, 1).
    ratio_range : (float, float)
        f / f_design from ``lo >= 0`` to ``hi > lo``.
    points : int
        Number of frequencies, 2 … 1e7.
    label : str, optional
        Legend text; default the shaper's name.

    Returns
    -------
    SensitivityCurve
        With read-only arrays.

    Raises
    ------
    SloshshaperError
        If an argument is out of range or not finite.

    Examples
    --------
    >>> from sloshshaper.shapers import zv
    >>> c = sensitivity_curve(zv(2.0, 0.0), 2.0, points=5)
    >>> c.frequency_ratio.tolist(), c.vibration.round(3).tolist()
    ([0.0, 0.5, 1.0, 1.5, 2.0], [1.0, 0.707, 0.0, 0.707, 1.0])
    """
    f0 = check_positive("design_freq_hz", design_freq_hz, "Hz")
    z = check_in_range("zeta", zeta, 0.0, 1.0, hi_open=True)
    lo = check_in_range("ratio_range[0]", ratio_range[0], 0.0, np.inf)
    hi = check_in_range("ratio_range[1]", ratio_range[1], lo, np.inf, lo_open=True)
    n = int(check_in_range("points", points, 2, 10**7))
    f = np.linspace(lo, hi, n) * f0
    v = np.asarray(residual_vibration(shaper, f, z))
    f.setflags(write=False)
    v.setflags(write=False)
    name = label if label is not None else (shaper.name or "shaper")
    return SensitivityCurve(f, v, f0, z, name, shaper)


def step_response(shaper: Shaper, freq_hz: float, zeta: float, t: Any) -> np.ndarray:
    """Response of the mode ω²/(s² + 2ζωs + ω²) to the shaped unit step, at times ``t`` (s).

    ``y(t) = Σ_i A_i g(t − t_i)`` with g the unit step response
    ``g(τ) = 1 − e^{−ζωτ}(cos ω_dτ + ζ/√(1−ζ²) sin ω_dτ)`` for τ ≥ 0 (0 before).
    With ``Shaper([1], [0])`` it is the unshaped response (thesis Fig. 1-4).

    Parameters
    ----------
    shaper : Shaper
        The shaper (``Shaper([1], [0])`` for the unshaped step).
    freq_hz : float
        Undamped natural frequency of the mode, Hz (> 0).
    zeta : float
        Damping ratio, in [0, 1).
    t : float or array_like
        Times, s (flattened).

    Returns
    -------
    (k,) ndarray
        Mode output per unit step, dimensionless.

    Raises
    ------
    SloshshaperError
        If ``freq_hz`` is not finite and > 0, ``zeta`` is outside [0, 1), or ``t`` is not finite.
    """
    f0 = check_positive("freq_hz", freq_hz, "Hz")
    z = check_in_range("zeta", zeta, 0.0, 1.0, hi_open=True)
    tt = as_float_array("t", np.atleast_1d(np.asarray(t, dtype=np.float64)).ravel())
    w = 2.0 * np.pi * f0
    beta = np.sqrt(1.0 - z * z)
    tau = tt[:, None] - shaper.times_s
    pos = np.maximum(tau, 0.0)
    g = 1.0 - np.exp(-z * w * pos) * (np.cos(w * beta * pos) + z / beta * np.sin(w * beta * pos))
    g = np.where(tau >= 0.0, g, 0.0)
    return (g * shaper.amplitudes).sum(axis=1)
