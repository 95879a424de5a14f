"""Figures the report adds to the library's own: move comparisons, closed-form vs simulated,
summary bars, convergence history, and the PNG encoder the report embeds.

Only reads results; colours from :func:`sloshshaper.plotting.analysis.shaper_style`.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from sloshshaper.plotting.analysis import shaper_style
from sloshshaper.plotting.figure import fixed_margins, new_subplots, release

__all__ = [
    "figure_png",
    "ga_convergence_plot",
    "history_plot",
    "moves_plot",
    "sensitivity_beside_robustness_plot",
    "summary_plot",
]


def figure_png(fig: Any, *, dpi: int = 90) -> bytes:
    """PNG bytes of a matplotlib figure (the figure is closed afterwards).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to encode; released after (see :func:`~sloshshaper.plotting.figure.release`).
    dpi : int
        Resolution, dots per inch (default 90).

    Returns
    -------
    bytes
        The PNG file's bytes.
    """
    from matplotlib.backend_bases import FigureCanvasBase
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    buf = io.BytesIO()
    try:
        if type(fig.canvas) in (FigureCanvasBase, FigureCanvasAgg):
            # One draw instead of savefig's two: with a layout engine, savefig draws the
            # figure once with rendering disabled (to run the layout) and then again; the
            # Agg canvas's own print_png runs the layout inside its single draw. The pixels
            # are identical (measured on every report figure); saves ~20 % of a figure's
            # encoding time. compress_level=1: same pixels, ~5 % larger files, another ~5 %.
            fig.dpi = dpi
            FigureCanvasAgg(fig).print_png(buf, pil_kwargs={"compress_level": 1})
        else:  # a GUI (pyplot) figure keeps its canvas
            fig.savefig(buf, format="png", dpi=dpi)
    finally:
        release(fig)
    return buf.getvalue()


def moves_plot(
    results: Mapping[str, Any],
    *,
    title: str,
    peak_limit_m: float | None = None,
    show_voltage: bool = True,
    t_max_s: float | None = None,
) -> Any:
    """Cart position and command, wall elevation and motor voltage of several moves
    (thesis Figs. 3-6, 4-1, 4-3, 4-6, 4-7, 4-19 in one layout). Returns the figure.

    Parameters
    ----------
    results : mapping of str to SimResult
        The moves by legend label (the label picks the colour, :func:`shaper_style`);
        each settling time is marked with a dotted vertical.
    title : str
        Title of the top panel.
    peak_limit_m : float, optional
        Peak-slosh limit, m, drawn as ± dashed lines on the elevation panel.
    show_voltage : bool
        Add the motor-voltage panel (default True); else two panels.
    t_max_s : float, optional
        Upper end of the time axis, s (default the data's range).

    Returns
    -------
    matplotlib.figure.Figure
        Two or three panels sharing the time axis: position (m), wall elevation (mm),
        voltage (V).
    """
    rows = 3 if show_voltage else 2
    fig, axes = new_subplots(rows, 1, figsize=(8.0, 2.3 * rows + 0.6), sharex=True)
    fixed_margins(fig, top=0.3, bottom=0.5)  # ~1/3 of the drawing time less than the constrained layout
    ax_x, ax_eta = axes[0], axes[1]
    for name, res in results.items():
        st = shaper_style(name)
        t = np.asarray(res.t_s)
        ax_x.plot(t, np.asarray(res.x_m), lw=1.6, label=f"{name}: cart", **st)
        ax_x.plot(
            t,
            np.asarray(res.x_cmd_m),
            lw=0.9,
            alpha=0.8,
            color=st["color"],
            ls=(0, (4, 2)),
            label=f"{name}: command",
        )
        ax_eta.plot(t, np.asarray(res.wall_elevation_m) * 1e3, lw=1.2, label=name, **st)
        ts = float(res.settling_time_s)
        if np.isfinite(ts):
            for ax in axes[:2]:
                ax.axvline(ts, color=st["color"], lw=0.8, ls=":", alpha=0.9)
        if show_voltage:
            axes[2].plot(t, np.asarray(res.voltage_v), lw=1.0, label=name, **st)
    if peak_limit_m is not None:
        for sgn in (1, -1):
            ax_eta.axhline(
                sgn * peak_limit_m * 1e3,
                color="tab:red",
                lw=0.9,
                ls="--",
                label="peak limit" if sgn > 0 else None,
            )
    ax_x.set_ylabel("position [m]")
    ax_x.set_title(title)
    ax_x.legend(fontsize=7, ncol=2, loc="lower right")
    ax_eta.set_ylabel("wall elevation [mm]")
    ax_eta.axhline(0.0, color="k", lw=0.5)
    ax_eta.legend(fontsize=7, loc="upper right")
    if show_voltage:
        axes[2].set_ylabel("motor voltage [V]")
        axes[2].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time [s]   (dotted verticals: settling time, ±2 % band)")
    if t_max_s is not None:
        axes[-1].set_xlim(0, t_max_s)
    for ax in axes:
        ax.grid(alpha=0.3)
    return fig


def sensitivity_beside_robustness_plot(
    sensitivity: Sequence[Any],
    curve: Any,
    *,
    predicted: Mapping[str, np.ndarray] | None = None,
    title: str = "Closed-form prediction vs simulated rig",
) -> Any:
    """Left: residual vibration V(f/f_d) of closed-form shapers (thesis Fig. 1-6, linear theory).
    Right: simulated residual slosh of the same and the optimized shapers vs normalized fill,
    with the linear prediction ``V(f_1(h)/f_d)`` dashed beside the simulated points.

    Parameters
    ----------
    sensitivity : sequence of SensitivityCurve
        Residual vibration curves of the closed-form shapers
        (:func:`~sloshshaper.shapers.sensitivity_curve`), drawn in % of unshaped.
    curve : RobustnessCurve
        Simulated residual slosh of the shapers over the fills; its unshaped entries are
        the 100 % reference and are not drawn.
    predicted : mapping of str to (F,) ndarray, optional
        Linear prediction of V, fraction of unshaped, at each fill of ``curve``, by shaper
        name; drawn dotted beside that shaper's simulated points.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels side by side.
    """
    fig, (a1, a2) = new_subplots(1, 2, figsize=(12.0, 5.4), layout="constrained")
    for c in sensitivity:
        a1.plot(
            c.frequency_ratio,
            100.0 * np.asarray(c.vibration),
            lw=1.5,
            label=f"{c.label} ({c.shaper.duration:.2f} s)",
            color=shaper_style(c.label)["color"],
        )
    a1.axhline(5.0, color="k", lw=0.7, ls=":", label="5 % tolerance")
    a1.set_xlabel("mode frequency / design frequency f / f_d [-]")
    a1.set_ylabel("residual vibration V [% of unshaped]")
    a1.set_title("Linear theory: sensitivity to the frequency (Fig. 1-6)")
    a1.set_ylim(0, 105)
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    c = curve.normalized_fill
    for n in curve.names:
        if curve.shapers[curve.index(n)] is None:
            continue
        st = shaper_style(n)
        closed = st["linestyle"] != "-"  # closed-form: dash-dot with squares; optimized: solid with dots
        a2.plot(
            c,
            curve.percent_of_unshaped(n),
            ls="-." if closed else "-",
            marker="s" if closed else "o",
            mfc="white" if closed else st["color"],
            ms=3.5,
            lw=1.2 if closed else 1.8,
            label=f"{n}, simulated",
            color=st["color"],
        )
        if predicted and n in predicted:
            a2.plot(
                c,
                100.0 * np.asarray(predicted[n]),
                ls=":",
                lw=1.4,
                color=st["color"],
                label=f"{n}, linear prediction",
            )
    a2.axhline(100.0, color="tab:gray", lw=1, ls="--", label="unshaped = 100 %")
    a2.axvline(1.0, color="k", lw=0.7, alpha=0.5)
    a2.set_xlabel(f"normalized fill h / h_design [-]  (h_design = {curve.design_fill_m * 1e3:.3g} mm)")
    a2.set_ylabel("residual slosh [% of unshaped]")
    a2.set_title("Simulated rig (motor, friction, saturation)")
    a2.set_ylim(bottom=0)
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    fig.suptitle(title)
    return fig


def summary_plot(rows: Sequence[Mapping[str, Any]], *, title: str = "Shapers at the design fill") -> Any:
    """Bars: residual slosh, peak slosh and settling time per move (the one-glance comparison).

    Parameters
    ----------
    rows : sequence of mapping
        One mapping per move with ``name``, ``residual_mm`` and ``peak_mm`` (mm) and
        ``settling_time_s`` (s), as ``SummaryRow.to_dict`` gives; a None value leaves
        its bar out.
    title : str
        Figure title (default ``"Shapers at the design fill"``).

    Returns
    -------
    matplotlib.figure.Figure
        Three horizontal bar charts side by side, one bar per row, values labelled.
    """
    names = [r["name"] for r in rows]
    colors = [shaper_style(n)["color"] for n in names]
    fig, axes = new_subplots(1, 3, figsize=(12.0, 3.6), layout="constrained")
    specs = (
        ("residual_mm", "residual slosh after settling [mm]"),
        ("peak_mm", "peak slosh during the move [mm]"),
        ("settling_time_s", "cart settling time [s]"),
    )
    y = np.arange(len(names))
    for ax, (key, label) in zip(axes, specs, strict=True):
        vals = [float(r[key]) if r.get(key) is not None else np.nan for r in rows]
        ax.barh(y, vals, color=colors)
        ax.set_yticks(y, names if ax is axes[0] else [""] * len(names))
        ax.invert_yaxis()
        ax.set_xlabel(label)
        ax.grid(alpha=0.3, axis="x")
        for yi, v in zip(y, vals, strict=True):
            if np.isfinite(v):
                ax.text(v, yi, f" {v:.3g}", va="center", fontsize=8)
        finite = [v for v in vals if np.isfinite(v)]
        if finite and max(finite) > 0:  # room for the longest bar's value label inside its own axes
            ax.set_xlim(0.0, 1.15 * max(finite))
    fig.suptitle(title)
    return fig


def history_plot(history: Sequence[Mapping[str, float]], *, title: str, key: str = "best") -> Any:
    """Convergence history of an optimizer: best objective per generation (thesis appendix B).

    Parameters
    ----------
    history : sequence of mapping of str to float
        One mapping per generation: ``generation`` (default its index), the objective
        under ``key`` and optionally ``mean``; a missing value is a gap in the line.
    title : str
        Axes title.
    key : str
        The entry drawn as the best objective (default ``"best"``).

    Returns
    -------
    matplotlib.figure.Figure
        The objective (dimensionless, eq. 4-4) against the generation.
    """
    fig, ax = new_subplots(figsize=(6.4, 3.6), layout="constrained")
    gens = [h.get("generation", i) for i, h in enumerate(history)]
    for k, st in ((key, "-o"), ("mean", "--")):
        vals = [h.get(k) for h in history]
        if any(v is not None for v in vals):
            ax.plot(
                gens,
                [np.nan if v is None else v for v in vals],
                st,
                ms=3,
                label=f"{k} objective",
                color="tab:orange" if k == key else "tab:gray",
            )
    ax.set_xlabel("generation [-]")
    ax.set_ylabel("objective, eq. 4-4 [-]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def ga_convergence_plot(history: Sequence[Mapping[str, float]], *, title: str) -> Any:
    """The GA's convergence (:func:`sloshshaper.plotting.design.convergence_plot`) with its
    generation axis labelled dimensionless, as every other axis of the report.

    Parameters
    ----------
    history : sequence of mapping
        ``DesignResult.history``.
    title : str
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        The convergence figure.
    """
    from sloshshaper.plotting.design import convergence_plot

    ax = convergence_plot(history, title=title)
    ax.set_xlabel("generation [-]")  # a count: dimensionless, said so like every other axis here
    return ax.figure
