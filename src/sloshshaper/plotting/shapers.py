"""Shaper figures: sensitivity curves (thesis Fig. 1-6), impulse stems, shaped vs unshaped step.

These functions only draw data computed by :mod:`sloshshaper.shapers`
(:class:`~sloshshaper.shapers.SensitivityCurve`, :class:`~sloshshaper.shapers.ShapedStep`,
:class:`~sloshshaper.shapers.ShaperOverview`); colours from the registry's table via
:func:`sloshshaper.plotting.analysis.shaper_style`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from sloshshaper.plotting.analysis import shaper_style
from sloshshaper.plotting.figure import new_subplots, save_figure

if TYPE_CHECKING:
    from sloshshaper.shapers.overview import ShapedStep, ShaperOverview

__all__ = [
    "impulses_plot",
    "save_figure",
    "sensitivity_plot",
    "shaper_plot",
    "step_response_plot",
]

def sensitivity_plot(
    curves: Sequence[Any],
    ax: Any = None,
    *,
    vtol: float | None = 0.05,
    band_ratio: tuple[float, float] | None = None,
    title: str | None = None,
) -> Any:
    """Residual vibration V against f/f_design for several shapers on one axes (thesis Fig. 1-6).

    Parameters
    ----------
    curves : sequence of SensitivityCurve
        The curves (:func:`~sloshshaper.shapers.sensitivity_curve`), each labelled with its
        shaper's duration in ms; the first gives the axis range and the default title.
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    vtol : float or None
        Draw the tolerance as a dashed horizontal line (fraction of unshaped, default
        0.05); None draws none.
    band_ratio : (lo, hi), optional
        Shade a design band (in f/f_design).
    title : str, optional
        Axes title; default names the design frequency and damping ratio of the first curve.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (V in % of unshaped against f/f_design).
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 4))
    for c in curves:
        label = f"{c.label} ({c.shaper.duration * 1e3:.0f} ms)"
        colour = shaper_style(c.label)["color"]
        ax.plot(c.frequency_ratio, c.vibration * 100.0, label=label, color=colour, lw=1.6)
    if vtol is not None:
        ax.axhline(vtol * 100.0, color="k", ls="--", lw=0.8, label=f"V_tol = {vtol * 100:g} %")
    if band_ratio is not None:
        ax.axvspan(*band_ratio, color="tab:green", alpha=0.12, label="design band")
    ax.axvline(1.0, color="k", lw=0.5, alpha=0.5)
    ax.set_xlabel("actual / modelled frequency  f / f_design  [-]")
    ax.set_ylabel("residual vibration V [% of unshaped]")
    if curves:
        c0 = curves[0]
        default = f"Sensitivity curves (f_design = {c0.design_freq_hz:.4g} Hz, ζ = {c0.zeta:.3g})"
        ax.set_xlim(float(c0.frequency_ratio[0]), float(c0.frequency_ratio[-1]))
    else:
        default = "Sensitivity curves"
    ax.set_ylim(0.0, 105.0)
    ax.set_title(title or default)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper center", ncol=2)
    return ax


def impulses_plot(shapers: Sequence[Any], ax: Any = None, *, title: str | None = None) -> Any:
    """Stem plot of impulse amplitudes against time, one colour per shaper (slightly offset).

    Parameters
    ----------
    shapers : sequence of Shaper
        The shapers to draw, each in the colour of its name; the stems of each are
        shifted by a small fraction of the longest duration so coinciding impulses stay
        visible.
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    title : str, optional
        Axes title (default ``"Impulse sequences (Σ A_i = 1)"``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (amplitude against time in ms).
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 3))
    span = max((s.duration for s in shapers), default=1.0) or 1.0
    for k, s in enumerate(shapers):
        offset = (k - (len(shapers) - 1) / 2) * 0.006 * span
        colour = shaper_style(s.name or f"shaper {k}")["color"]
        label = s.name or f"shaper {k}"
        markers, stems, base = ax.stem((s.times_s + offset) * 1e3, s.amplitudes, label=label)
        markers.set_color(colour)
        stems.set_color(colour)
        base.set_visible(False)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("impulse time t_i [ms]")
    ax.set_ylabel("amplitude A_i [-]")
    ax.set_title(title or "Impulse sequences (Σ A_i = 1)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def step_response_plot(step: ShapedStep, ax: Any = None) -> Any:
    """Shaped vs unshaped unit step into the mode ω²/(s² + 2ζωs + ω²) (thesis Fig. 1-4).

    Parameters
    ----------
    step : ShapedStep
        From :func:`sloshshaper.shapers.shaped_step`.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 3))
    shaper = step.shaper
    colour = shaper_style(shaper.name or "shaped")["color"]
    ax.plot(step.t_s, step.unshaped, color=shaper_style("unshaped")["color"], label="unshaped response")
    ax.plot(step.t_s, step.shaped, color=colour, label=f"{shaper.name or 'shaped'} response")
    ax.step(step.t_s, step.command, where="post", color=colour, ls=":", lw=1.0, label="shaped command")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("mode output / step size [-]")
    ax.set_title(f"Unit step into a {step.freq_hz:.4g} Hz, ζ = {step.zeta:.3g} mode")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    return ax


def shaper_plot(overview: ShaperOverview) -> Any:
    """Three panels for one shaper: sensitivity (with reference families), impulses, step response.

    Parameters
    ----------
    overview : ShaperOverview
        From :func:`sloshshaper.shapers.shaper_overview`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    shaper = overview.shaper
    fig, axes = new_subplots(3, 1, figsize=(8, 10), gridspec_kw={"height_ratios": [1.6, 1, 1]})
    sensitivity_plot(list(overview.curves), axes[0], vtol=overview.vtol, band_ratio=overview.band_ratio)
    title = f"{shaper.name or 'shaper'}: {len(shaper)} impulses, duration {shaper.duration:.4f} s"
    impulses_plot([shaper], axes[1], title=title)
    step_response_plot(overview.step, axes[2])
    fig.tight_layout()
    return fig
