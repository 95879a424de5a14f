"""What the shaper figures draw, computed here: a shaped step against the unshaped one, and
the three-panel overview of one shaper (sensitivity with reference families, impulses, step).

The plotting package only reads these values (:mod:`sloshshaper.plotting.shapers`); each
result's ``plot`` method delegates to it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshshaper._errors import check_positive
from sloshshaper.shapers.families import make_shaper
from sloshshaper.shapers.residual import SensitivityCurve, sensitivity_curve, step_response
from sloshshaper.shapers.shaper import Shaper

__all__ = ["ShapedStep", "ShaperOverview", "shaped_step", "shaper_overview"]


@dataclass(frozen=True, eq=False)
class ShapedStep:
    """Shaped and unshaped unit step into one mode ω²/(s² + 2ζωs + ω²) (thesis Fig. 1-4).

    Parameters
    ----------
    t_s : (m,) ndarray
        Times, s.
    unshaped, shaped : (m,) ndarray
        Mode output / step size for the plain and the shaped step, -.
    command : (m,) ndarray
        The shaped command (staircase of the impulse amplitudes), -.
    freq_hz, zeta : float
        The mode: undamped natural frequency, Hz, and damping ratio.
    shaper : Shaper
    """

    t_s: np.ndarray
    unshaped: np.ndarray
    shaped: np.ndarray
    command: np.ndarray
    freq_hz: float
    zeta: float
    shaper: Shaper = field(repr=False)

    def plot(self, ax: Any = None) -> Any:
        """Draw it (see :func:`sloshshaper.plotting.shapers.step_response_plot`).

        Parameters
        ----------
        ax : matplotlib Axes, optional

        Returns
        -------
        matplotlib Axes
        """
        from sloshshaper.plotting.shapers import step_response_plot

        return step_response_plot(self, ax)


def shaped_step(
    shaper: Shaper, freq_hz: float, zeta: float, *, periods: float = 5.0, points: int = 1500
) -> ShapedStep:
    """Unit step into the mode with and without ``shaper``, over its duration plus ``periods``.

    Parameters
    ----------
    shaper : Shaper
    freq_hz : float
        Undamped natural frequency of the mode, Hz.
    zeta : float
        Damping ratio, in [0, 1).
    periods : float
        Undamped periods shown after the last impulse.
    points : int
        Samples of the time axis.

    Returns
    -------
    ShapedStep

    Raises
    ------
    SloshshaperError
        For a non-positive frequency or ``periods`` or a damping ratio outside [0, 1).

    Examples
    --------
    >>> from sloshshaper.shapers import zv
    >>> step = shaped_step(zv(2.0, 0.0), 2.0, 0.0)
    >>> round(float(step.shaped[-1]), 6)
    1.0
    """
    f0 = check_positive("freq_hz", freq_hz, "Hz")
    t = np.linspace(0.0, shaper.duration + check_positive("periods", periods) / f0, points)
    return ShapedStep(
        t_s=t,
        unshaped=step_response(Shaper([1.0], [0.0]), f0, zeta, t),
        shaped=step_response(shaper, f0, zeta, t),
        command=shaper.shape_step(t),
        freq_hz=f0,
        zeta=float(zeta),
        shaper=shaper,
    )


@dataclass(frozen=True, eq=False)
class ShaperOverview:
    """The three panels of ``sloshshaper shaper --plot`` for one shaper.

    Parameters
    ----------
    shaper : Shaper
    curves : tuple of SensitivityCurve
        Reference families first, ``shaper`` last.
    step : ShapedStep
    vtol : float
        Vibration tolerance drawn on the sensitivity panel, fraction of unshaped.
    band_ratio : (float, float) or None
        Design band as f / f_design, shaded when given.
    """

    shaper: Shaper = field(repr=False)
    curves: tuple[SensitivityCurve, ...] = field(repr=False)
    step: ShapedStep = field(repr=False)
    vtol: float
    band_ratio: tuple[float, float] | None

    def plot(self) -> Any:
        """Draw it (see :func:`sloshshaper.plotting.shapers.shaper_plot`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from sloshshaper.plotting.shapers import shaper_plot

        return shaper_plot(self)


def shaper_overview(
    shaper: Shaper,
    freq_hz: float,
    zeta: float,
    *,
    vtol: float = 0.05,
    compare: Sequence[str] = ("zv", "zvd", "ei"),
    band_hz: tuple[float, float] | None = None,
) -> ShaperOverview:
    """Sensitivity curves (with the ``compare`` families), impulses and step of one shaper.

    Parameters
    ----------
    shaper : Shaper
    freq_hz : float
        Design frequency, Hz.
    zeta : float
        Damping ratio.
    vtol : float
        Tolerance line of the sensitivity panel, fraction of unshaped.
    compare : sequence of str
        Registry families drawn beside ``shaper`` (one with its name is skipped).
    band_hz : (float, float), optional
        Design band, Hz; widens the sensitivity axis to cover it.

    Returns
    -------
    ShaperOverview

    Raises
    ------
    SloshshaperError
        For an unknown family in ``compare`` or an invalid design mode.
    """
    name = shaper.name or "shaper"
    refs = [make_shaper(n, freq_hz, zeta) for n in compare if n != name]
    hi = 2.0 if band_hz is None else max(2.0, 1.2 * band_hz[1] / freq_hz)
    curves = tuple(sensitivity_curve(s, freq_hz, zeta, ratio_range=(0.0, hi)) for s in [*refs, shaper])
    ratio = None if band_hz is None else (band_hz[0] / freq_hz, band_hz[1] / freq_hz)
    return ShaperOverview(
        shaper=shaper,
        curves=curves,
        step=shaped_step(shaper, freq_hz, zeta),
        vtol=vtol,
        band_ratio=ratio,
    )
