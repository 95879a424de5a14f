"""Figures of the analyses: spectra, robustness to the fill level, frequency vs fill.

Only reads result objects (:mod:`sloshshaper.analysis`); never computes physics.
Colours are consistent across every figure of the project (see :func:`shaper_style`, which
reads :data:`sloshshaper.shapers.families.STYLES`): unshaped ``tab:gray``, ZV ``tab:blue``,
ZVD ``tab:orange``, DL ``tab:green``; closed-form (linear) shapers are dashed in the colour of
their family.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

import numpy as np

from sloshshaper.plotting.figure import new_axes
from sloshshaper.shapers.families import style_of

__all__ = [
    "fill_frequency_plot",
    "robustness_plot",
    "shaper_style",
    "spectra_plot",
]

#: Colours for a label that names no kind of :data:`~sloshshaper.shapers.families.STYLES`
#: (picked by a hash of the label, so a label keeps its colour from figure to figure).
_UNKNOWN = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
#: Words of a label that mean a kind without naming it.
_LABEL_WORDS = {"step": "unshaped", "deflection": "dl"}
#: Words of a label that mark a closed-form (linear-theory) variant, drawn dashed.
_CLOSED_FORM = ("closed", "linear", "analytic", "formula")


def shaper_style(name: str) -> dict[str, Any]:
    """Matplotlib line style for a shaper label, from the registry's one colour table.

    The first word of the label that names a kind of
    :data:`sloshshaper.shapers.families.STYLES` (a family, ``unshaped``, ``dl``...) gives
    colour and line style; a closed-form variant (``"linear ZV (closed-form)"``) is dashed.

    Parameters
    ----------
    name : str
        The label of a curve (``"ZVD (GA)"``, ``"unshaped"``, ``"zv-designed"``...).

    Returns
    -------
    dict
        ``{"color": ..., "linestyle": ...}``, ready to pass to ``Axes.plot``.

    Examples
    --------
    >>> shaper_style("ZVD (GA)")["color"]
    'tab:orange'
    >>> shaper_style("unshaped")["color"]
    'tab:gray'
    >>> shaper_style("linear ZV (closed-form)")
    {'color': 'tab:blue', 'linestyle': '--'}
    """
    key = str(name).lower()
    style = None
    for word in re.split(r"[\s(),:;/-]+", key):
        style = style_of(_LABEL_WORDS.get(word, word)) if word else None
        if style is not None:
            break
    dashed = any(w in key for w in _CLOSED_FORM)
    if style is None:
        code = sum(map(ord, key.replace("-", "").replace("_", " ")))
        color, linestyle = _UNKNOWN[code % len(_UNKNOWN)], "-"
    else:
        color, linestyle = style.color, style.linestyle
    return {"color": color, "linestyle": "--" if dashed else linestyle}


def spectra_plot(
    spectra: Sequence[Any],
    ax: Any = None,
    *,
    max_freq_hz: float = 10.0,
    title: str | None = None,
    unit_scale: float = 1000.0,
    unit: str = "mm",
) -> Any:
    """Amplitude spectra overlaid, analytic mode frequencies marked (thesis Figs. 3-8, 4-8).

    Returns the figure.

    Parameters
    ----------
    spectra : sequence of Spectrum
        The spectra to overlay (:func:`~sloshshaper.analysis.residual_spectrum`, ...), each
        drawn in the colour of its label; their mode frequencies are marked once each
        (dotted, fainter for a mode lateral motion does not excite).
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    max_freq_hz : float
        Upper end of the frequency axis, Hz (default 10).
    title : str, optional
        Axes title; default names the window and the FFT length of the first spectrum.
    unit_scale : float
        Factor from the spectra's unit to the plotted one (default 1000: m to mm).
    unit : str
        The plotted unit, for the y label (default ``"mm"``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax``.
    """
    fig, ax = new_axes(ax, fixed=True)  # one title, one-line labels: no layout solver needed
    marked: dict[float, tuple[int, float, bool]] = {}
    for s in spectra:
        sel = s.freq_hz <= max_freq_hz
        ax.plot(
            s.freq_hz[sel],
            s.amplitude[sel] * unit_scale,
            label=s.label or None,
            lw=1.4,
            **shaper_style(s.label or ""),
        )
        for i, f in enumerate(s.mode_frequencies_hz):
            if f > max_freq_hz or round(float(f), 4) in marked:
                continue
            exc = bool(s.mode_excited[i]) if i < s.mode_excited.size else True
            marked[round(float(f), 4)] = (i, float(f), exc)
            ax.axvline(f, color="k", lw=0.8, ls=":" if exc else (0, (1, 4)), alpha=0.8 if exc else 0.4)
    _mode_labels(ax, sorted(marked.values(), key=lambda m: m[1]), max_freq_hz)
    ax.set_xlim(0, max_freq_hz)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"amplitude [{unit}]")
    if spectra:
        s0 = spectra[0]
        win = "Hann" if s0.window == "hann" else s0.window
        ax.set_title(title or f"Wall elevation spectrum ({win} window, {s0.n_fft}-point FFT)")
    ax.grid(alpha=0.3)
    if any(s.label for s in spectra):
        ax.legend(loc="upper right", fontsize=8)
    return fig


#: the mode labels of :func:`spectra_plot`: font size, pt, and the width of one character, em (DejaVu Sans
#: digits and lower case are 0.55-0.64 em); a label starts 3 pt right of its mode's line
_LABEL_PT, _CHAR_EM, _LABEL_GAP_PT = 7.0, 0.64, 3.0


def _mode_labels(ax: Any, modes: Sequence[tuple[int, float, bool]], max_freq_hz: float) -> None:
    """Label each mode's line at the top of the axes; a label that would run into the one before it in
    its row goes one row down (closely spaced modes: belt-servo's 2.27, 2.79 and 3.23 Hz)."""
    fig = ax.figure
    width_pt = ax.get_position().width * fig.get_size_inches()[0] * 72.0
    pt_per_hz = width_pt / max_freq_hz
    row_ends: list[float] = []  # where each row's last label ends, pt from the axes' left edge
    for i, f, exc in modes:
        text = f"mode {i + 1}\n{f:.2f} Hz"
        start = f * pt_per_hz + _LABEL_GAP_PT
        end = start + _CHAR_EM * _LABEL_PT * max(len(line) for line in text.split("\n"))
        row = next((r for r, e in enumerate(row_ends) if e + 2.0 <= start), len(row_ends))
        if row == len(row_ends):
            row_ends.append(end)
        else:
            row_ends[row] = end
        ax.annotate(
            text,
            (f, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(_LABEL_GAP_PT, -3.0 - row * 2.9 * _LABEL_PT),  # two lines and a gap per row
            textcoords="offset points",
            va="top",
            fontsize=_LABEL_PT,
            alpha=0.9 if exc else 0.5,
        )


def robustness_plot(
    curve: Any,
    kind: str = "absolute",
    ax: Any = None,
    *,
    names: Sequence[str] | None = None,
    title: str | None = None,
    band: tuple[float, float] | None = (0.5, 1.0),
) -> Any:
    """Residual slosh against normalized fill (Figs. 4-10, 4-12), as % of unshaped (Fig. 4-11),
    or the first natural frequency against normalized fill (``kind="frequency"``, Fig. 4-9).

    ``band`` shades the fill range the robust designs aim at (thesis: 0.5–1.0 of the design).

    Parameters
    ----------
    curve : RobustnessCurve
        From :func:`~sloshshaper.analysis.robustness`.
    kind : {"absolute", "percent", "frequency"}
        Residual slosh in mm (with the unshaped move when no shown shaper is the unshaped
        one), residual as % of the unshaped move, or the first slosh frequency in Hz (liquid
        model and eq. 2-7).
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    names : sequence of str, optional
        The shapers of ``curve`` to draw (default all of ``curve.names``).
    title : str, optional
        Axes title; default one per ``kind``.
    band : (float, float) or None
        Normalized fill range to shade (default ``(0.5, 1.0)``); None shades nothing. Not
        drawn for ``kind="frequency"``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax``.

    Raises
    ------
    SloshshaperError
        If ``kind`` is not one of the three.
    """
    if kind not in ("absolute", "percent", "frequency"):
        from sloshshaper._errors import SloshshaperError

        raise SloshshaperError(f"kind must be 'absolute', 'percent' or 'frequency', got {kind!r}")
    fig, ax = new_axes(ax, fixed=True)  # one title, one-line labels: no layout solver needed
    c = curve.normalized_fill
    hd_mm = curve.design_fill_m * 1e3
    if kind == "frequency":
        ax.plot(c, curve.natural_frequency_hz, "o-", color="k", ms=3, label="liquid model (FE)")
        ax.plot(c, curve.analytic_frequency_hz, "--", color="tab:red", label="analytic, eq. 2-7")
        ax.set_ylabel("first slosh frequency [Hz]")
        ax.set_title(title or "First slosh frequency vs fill")
    else:
        show = list(names) if names is not None else list(curve.names)
        if kind == "absolute" and not any(curve.shapers[curve.index(n)] is None for n in show):
            ax.plot(
                c,
                curve.unshaped_residual_slosh_m * 1000.0,
                marker="o",
                ms=3,
                label="unshaped",
                **shaper_style("unshaped"),
            )
        for n in show:
            y = curve.residual(n) * 1000.0 if kind == "absolute" else curve.percent_of_unshaped(n)
            if kind == "percent" and curve.shapers[curve.index(n)] is None:
                continue
            ax.plot(c, y, marker="o", ms=3, label=n, **shaper_style(n))
        if kind == "absolute":
            ax.set_ylabel("residual slosh [mm]")
            ax.set_title(title or "Residual slosh vs fill")
            ax.set_ylim(bottom=0)
        else:
            ax.axhline(100.0, color="tab:gray", lw=1, ls="--", label="unshaped = 100 %")
            ax.set_ylabel("residual slosh [% of unshaped]")
            ax.set_title(title or "Residual slosh relative to the unshaped move")
            ax.set_ylim(bottom=0)
    if band is not None and kind != "frequency":
        ax.axvspan(band[0], band[1], color="tab:orange", alpha=0.07, lw=0, label="robustness band")
    ax.axvline(1.0, color="k", lw=0.7, alpha=0.5)
    ax.set_xlabel(f"normalized fill h / h_design [-]  (h_design = {hd_mm:.3g} mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def fill_frequency_plot(curve: Any, ax: Any = None, *, title: str | None = None) -> Any:
    """First slosh frequency vs normalized fill: analytic law and the rig's model (Fig. 4-9).

    Parameters
    ----------
    curve : FillFrequencyCurve
        From :func:`~sloshshaper.analysis.robustness.fill_frequency_curve`; model points
        are drawn only where the fill fits the tank (``model_hz`` finite).
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    title : str, optional
        Axes title (default ``"First slosh frequency vs fill"``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax``.
    """
    fig, ax = new_axes(ax, fixed=True)  # one title, one-line labels: no layout solver needed
    ax.plot(curve.normalized_fill, curve.analytic_hz, "-", color="tab:red", label="analytic, eq. 2-7")
    ok = np.isfinite(curve.model_hz)
    if np.any(ok):
        ax.plot(
            curve.normalized_fill[ok],
            curve.model_hz[ok],
            "o",
            color="k",
            ms=3,
            label=f"{curve.model or 'model'} (fill fits the tank)",
        )
    ax.axvline(1.0, color="k", lw=0.7, alpha=0.5)
    ax.set_xlabel(f"normalized fill h / h_design [-]  (h_design = {curve.design_fill_m * 1e3:.3g} mm)")
    ax.set_ylabel("first slosh frequency [Hz]")
    ax.set_title(title or "First slosh frequency vs fill")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig
