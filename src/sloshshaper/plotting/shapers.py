"""Shaper figures: sensitivity curves (thesis Fig. 1-6), impulse stems, shaped vs unshaped step.

These functions only draw data computed by :mod:`sloshshaper.shapers`
(:class:`~sloshshaper.shapers.SensitivityCurve`, :func:`~sloshshaper.shapers.step_response`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from sloshshaper._files import atomic_write

__all__ = [
    "SHAPER_COLOURS",
    "plot_impulses",
    "plot_sensitivity",
    "plot_step_response",
    "save_figure",
    "shaper_colour",
    "shaper_figure",
]

#: Project colours (common brief): unshaped gray, ZV blue, ZVD orange, DL green; others fixed here.
SHAPER_COLOURS = {
    "unshaped": "tab:gray",
    "zv": "tab:blue",
    "zvd": "tab:orange",
    "dl": "tab:green",
    "zvdd": "tab:purple",
    "zvddd": "tab:brown",
    "mzv": "tab:olive",
    "ei": "tab:red",
    "2hump_ei": "tab:pink",
    "3hump_ei": "tab:cyan",
    "um_zv": "black",
    "si": "darkred",
}


def shaper_colour(name: str, fallback: str | None = None) -> str | None:
    """The project colour of a shaper family (``None``/fallback for unknown names)."""
    return SHAPER_COLOURS.get(str(name).lower(), fallback)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_sensitivity(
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
    ax : matplotlib Axes, optional
    vtol : float or None
        Draw the tolerance as a dashed horizontal line.
    band_ratio : (lo, hi), optional
        Shade a design band (in f/f_design).
    """
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4))
    for c in curves:
        label = f"{c.label} ({c.shaper.duration * 1e3:.0f} ms)"
        ax.plot(c.frequency_ratio, c.vibration * 100.0, label=label, color=shaper_colour(c.label), lw=1.6)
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


def plot_impulses(shapers: Sequence[Any], ax: Any = None, *, title: str | None = None) -> Any:
    """Stem plot of impulse amplitudes against time, one colour per shaper (slightly offset)."""
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    span = max((s.duration for s in shapers), default=1.0) or 1.0
    for k, s in enumerate(shapers):
        offset = (k - (len(shapers) - 1) / 2) * 0.006 * span
        colour = shaper_colour(s.name, f"C{k}")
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


def plot_step_response(
    shaper: Any, freq_hz: float, zeta: float, ax: Any = None, *, periods: float = 5.0
) -> Any:
    """Shaped vs unshaped unit step into the mode ω²/(s² + 2ζωs + ω²) (thesis Fig. 1-4)."""
    from sloshshaper.shapers import Shaper, step_response

    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    t = np.linspace(0.0, shaper.duration + periods / freq_hz, 1500)
    unshaped = step_response(Shaper([1.0], [0.0]), freq_hz, zeta, t)
    shaped = step_response(shaper, freq_hz, zeta, t)
    colour = shaper_colour(shaper.name, "tab:blue")
    ax.plot(t, unshaped, color="tab:gray", label="unshaped response")
    ax.plot(t, shaped, color=colour, label=f"{shaper.name or 'shaped'} response")
    ax.step(t, shaper.shape_step(t), where="post", color=colour, ls=":", lw=1.0, label="shaped command")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("mode output / step size [-]")
    ax.set_title(f"Unit step into a {freq_hz:.4g} Hz, ζ = {zeta:.3g} mode")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    return ax


def shaper_figure(
    shaper: Any,
    freq_hz: float,
    zeta: float,
    *,
    vtol: float = 0.05,
    compare: Sequence[str] = ("zv", "zvd", "ei"),
    band_hz: tuple[float, float] | None = None,
) -> Any:
    """Three panels for one shaper: sensitivity (with reference families), impulses, step response."""
    from sloshshaper.shapers import make_shaper, sensitivity_curve

    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), gridspec_kw={"height_ratios": [1.6, 1, 1]})
    name = shaper.name or "shaper"
    refs = [make_shaper(n, freq_hz, zeta) for n in compare if n != name]
    hi = 2.0 if band_hz is None else max(2.0, 1.2 * band_hz[1] / freq_hz)
    curves = [sensitivity_curve(s, freq_hz, zeta, ratio_range=(0.0, hi)) for s in [*refs, shaper]]
    ratio = None if band_hz is None else (band_hz[0] / freq_hz, band_hz[1] / freq_hz)
    plot_sensitivity(curves, axes[0], vtol=vtol, band_ratio=ratio)
    title = f"{name}: {len(shaper)} impulses, duration {shaper.duration:.4f} s"
    plot_impulses([shaper], axes[1], title=title)
    plot_step_response(shaper, freq_hz, zeta, axes[2])
    fig.tight_layout()
    return fig


def save_figure(fig: Any, path: str | os.PathLike[str], *, dpi: int = 120) -> None:
    """Write ``fig`` atomically (format from the suffix) and close it."""
    plt = _plt()
    try:
        atomic_write(path, lambda p: fig.savefig(p, dpi=dpi))
    finally:
        plt.close(fig)
