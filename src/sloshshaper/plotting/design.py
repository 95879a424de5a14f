"""Design figures: residual surface (thesis Fig. 4-4), its slice (Fig. 4-5), GA convergence
(appendix B), Pareto front, and the robustness of a design across fills (Fig. 4-12).

These functions only draw results computed by :mod:`sloshshaper.design`.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.plotting.analysis import robustness_plot, shaper_style
from sloshshaper.plotting.figure import fixed_margins, new_figure, new_subplots

__all__ = [
    "convergence_plot",
    "design_plot",
    "pareto_plot",
    "residual_slice_plot",
    "residual_surface_plot",
]


def residual_surface_plot(surface, ax=None, *, title: str | None = None):
    """3-D residual slosh (mm) over t_2 (s) and A_1 from a grid enumeration (thesis Fig. 4-4).

    Parameters
    ----------
    surface : EnumerationSurface
        The grid enumeration of a ZV design (``DesignResult.surface``); its optimum is marked.
    ax : matplotlib 3-D Axes, optional
        Draw into this axes (made with ``projection="3d"``); default a new figure.
    title : str, optional
        Axes title; default ``"ZV enumeration: residual slosh vs shaper parameters"``.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn into (its figure is ``ax.figure``).
    """
    if ax is None:
        fig = new_figure(figsize=(7.5, 5.5))
        ax = fig.add_subplot(projection="3d")
    T, A = np.meshgrid(surface.times_s, surface.amplitudes, indexing="ij")
    R = surface.residual_m * 1e3
    ax.plot_surface(T, A, R, cmap="viridis", linewidth=0, antialiased=True, alpha=0.9)
    it, ia = surface.best
    ax.scatter(
        [surface.times_s[it]],
        [surface.amplitudes[ia]],
        [R[it, ia]],
        color="tab:red",
        s=40,
        label=f"optimum A1 = {surface.best_amplitude:.3f}, t2 = {surface.best_time_s:.2f} s",
        depthshade=False,
    )
    ax.set_xlabel("t2 [s]")
    ax.set_ylabel("A1 [-]")
    ax.set_zlabel("residual slosh [mm]")
    ax.set_title(title or "ZV enumeration: residual slosh vs shaper parameters")
    ax.legend(loc="upper left", fontsize="small")
    return ax


def residual_slice_plot(surface, ax=None, *, title: str | None = None):
    """Residual slosh vs t_2 at the optimum's A_1 (thesis Fig. 4-5), unshaped level dashed.

    Parameters
    ----------
    surface : EnumerationSurface
        The grid enumeration of a ZV design (``DesignResult.surface``).
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    title : str, optional
        Axes title; default ``"ZV enumeration: slice through the optimum"``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 4))
    t, r = surface.slice_at_best()
    zv_color = shaper_style("zv")["color"]
    ax.plot(t, r * 1e3, color=zv_color, label=f"ZV, A1 = {surface.best_amplitude:.3f}")
    gray = shaper_style("unshaped")["color"]
    ax.axhline(surface.unshaped_residual_m * 1e3, color=gray, ls="--", label="unshaped")
    ax.plot(
        [surface.best_time_s],
        [surface.residual_m[surface.best] * 1e3],
        "o",
        color="tab:red",
        label=f"global optimum t2 = {surface.best_time_s:.2f} s",
    )
    ax.set_xlabel("t2 [s]")
    ax.set_ylabel("residual slosh [mm]")
    ax.set_title(title or "ZV enumeration: slice through the optimum")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def convergence_plot(history, ax=None, *, title: str | None = None, color: str = "tab:orange"):
    """Best-so-far, population best and mean objective per generation (thesis appendix B figure).

    The objective axis is logarithmic when the mean spans more than 30 times the best.

    Parameters
    ----------
    history : sequence of dict
        One dict per generation with ``generation``, ``best_objective``,
        ``population_best`` and ``population_mean`` (``DesignResult.history``).
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    title : str, optional
        Axes title (default ``"Convergence history"``).
    color : str
        Matplotlib colour of the best-so-far and population-best lines (default
        ``"tab:orange"``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 4))
    gen = np.array([h["generation"] for h in history])
    best = np.array([h["best_objective"] for h in history])
    pbest = np.array([h["population_best"] for h in history])
    mean = np.array([h["population_mean"] for h in history])
    ax.plot(gen, best, color=color, lw=2, label="best so far")
    ax.plot(gen, pbest, color=color, ls=":", label="population best")
    ax.plot(gen, mean, color="tab:gray", ls="--", label="population mean")
    if np.all(mean > 0) and mean.max() / max(best.min(), 1e-300) > 30:
        ax.set_yscale("log")
    ax.set_xlabel("generation")
    ax.set_ylabel("objective [-]")
    ax.set_title(title or "Convergence history")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def pareto_plot(front, axes=None, *, title: str | None = None, chosen=None):
    """Pareto front: residual vs settling-time increase (colour: worst residual), and peak vs it.

    ``chosen`` is an optional (settling_increase_s, residual_m, peak_m) of the picked design.

    Parameters
    ----------
    front : ParetoFront
        The front of a multi-objective design (``DesignResult.pareto``); its objectives
        must include ``settling_increase_s`` and ``residual_slosh_m``.
    axes : pair of matplotlib Axes, optional
        Draw into these two axes; default a new figure with two side by side.
    title : str, optional
        Figure title (default ``"NSGA-II Pareto front"``).
    chosen : (float, float, float), optional
        Settling-time increase (s), residual slosh (m) and peak slosh (m) of the design
        picked from the front, marked with a star.

    Returns
    -------
    pair of matplotlib Axes
        The axes drawn into (residual vs move time, peak vs move time).
    """
    own = axes is None  # a figure of its own: fixed margins, no tight_layout's extra draw (~0.05 s of ~0.19)
    if own:
        fig, axes = new_subplots(1, 2, figsize=(11, 4.2))
        # the 1.2 in gap holds the colorbar's label and the right axes' tick labels and y label
        fixed_margins(fig, left=0.75, right=0.2, top=0.6, bottom=0.55, wspace=1.2)
    else:
        fig = axes[0].figure
    names = list(front.names)
    F = front.F
    dts = F[:, names.index("settling_increase_s")]
    res = F[:, names.index("residual_slosh_m")] * 1e3
    c = F[:, names.index("worst_residual_m")] * 1e3 if "worst_residual_m" in names else None
    ax0, ax1 = axes
    sc = ax0.scatter(dts, res, c=c if c is not None else "tab:green", cmap="viridis", s=25)
    if c is not None:
        fig.colorbar(sc, ax=ax0, label="worst residual over the fills [mm]")
    ax0.set_xlabel("settling-time increase [s]")
    ax0.set_ylabel("residual slosh at the design fill [mm]")
    ax0.set_title("Residual vs move time" + ("" if front.feasible else " (no feasible design)"))
    ax0.grid(alpha=0.3)
    ax1.plot(dts, front.peak_slosh_m * 1e3, "o", color="tab:green", ms=4, alpha=0.5, label="front members")
    tx, ty = front.tradeoff("settling_increase_s", "peak_slosh_m")
    ax1.step(tx, ty * 1e3, where="post", color="tab:green", lw=2, label="peak vs move-time trade-off")
    if front.peak_limit_m is not None:
        ax1.axhline(front.peak_limit_m * 1e3, color="tab:red", ls="--", label="peak limit")
    if chosen is not None:
        ax0.plot([chosen[0]], [chosen[1] * 1e3], "*", color="tab:red", ms=12, label="chosen")
        ax1.plot([chosen[0]], [chosen[2] * 1e3], "*", color="tab:red", ms=12, label="chosen")
        ax0.legend(fontsize="small")
    ax1.set_xlabel("settling-time increase [s]")
    ax1.set_ylabel("peak slosh over the move [mm]")
    ax1.set_title("Peak slosh vs move time")
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize="small")
    fig.suptitle(title or "NSGA-II Pareto front")
    if not own:
        fig.tight_layout()
    return axes


def design_plot(result, which: str = "all"):
    """Figures of a :class:`~sloshshaper.design.DesignResult`: dict name → Figure, or one Figure.

    Parameters
    ----------
    result : DesignResult
        The design whose figures are drawn: ``"surface"`` and ``"slice"`` (grid
        enumeration), ``"convergence"`` (GA, DE, NSGA-II with a history), ``"pareto"``
        (multi-objective) and ``"robustness"`` (when computed) — those the result has.
    which : str
        ``"all"`` (default) or the name of one of those figures.

    Returns
    -------
    dict of str to matplotlib.figure.Figure, or matplotlib.figure.Figure
        Every available figure by name for ``which="all"``, else the one asked for.

    Raises
    ------
    SloshshaperError
        If ``which`` names a figure this result does not have (the message lists the
        available ones).
    """
    color = shaper_style(result.kind)["color"]
    label = f"{result.kind.upper()} ({result.method})"
    makers = {}
    if result.surface is not None:
        makers["surface"] = lambda: residual_surface_plot(result.surface).figure
        makers["slice"] = lambda: residual_slice_plot(result.surface).figure
    if result.method in ("ga", "de", "nsga2") and result.history:
        makers["convergence"] = lambda: (
            convergence_plot(result.history, color=color, title=f"{label} convergence").figure
        )
    if result.pareto is not None:
        chosen = (
            result.settling_increase_s,
            result.metrics["residual_slosh_m"],
            max(m["peak_slosh_m"] for m in result.metrics_by_height),
        )
        makers["pareto"] = lambda: pareto_plot(result.pareto, chosen=chosen)[0].figure
    if result.robustness is not None:
        fill_mm = result.robustness.design_fill_m * 1e3
        makers["robustness"] = lambda: robustness_plot(
            result.robustness, "absolute", title=f"{label}: robustness to fill (design fill {fill_mm:.3g} mm)"
        ).figure
    if which == "all":
        return {name: make() for name, make in makers.items()}
    if which not in makers:
        available = ", ".join(makers) or "none"
        raise SloshshaperError(f"no {which!r} figure for this result; available: {available}")
    return makers[which]()
