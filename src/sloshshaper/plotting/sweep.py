"""The atlas of a sweep: spill probability with its interval, peak slosh distributions, maps over the grid.

Reads only what :mod:`sloshshaper.sweep` computed (its plan, the stored columns and the
summary); draws with the object-oriented API (:mod:`sloshshaper.plotting.figure`), never
touching the user's backend. Slosh in mm, frequencies in Hz, parameters in their own units.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper._files import atomic_write
from sloshshaper.plotting.figure import new_axes, new_subplots, release

__all__ = [
    "atlas",
    "grid_map_figure",
    "peak_distribution_figure",
    "spill_probability_figure",
    "tolerance_figure",
]


def _save(fig: Any, path: Path) -> Path:
    try:
        return atomic_write(path, lambda p: fig.savefig(p, dpi=100, format="png"))
    finally:
        release(fig)


def spill_probability_figure(summary: dict[str, Any], axis: str | None = None, ax: Any = None) -> Any:
    """Spill probability per shaper with its Wilson interval: bars, or curves over ``axis``.

    Parameters
    ----------
    summary : dict
        A ``simulate`` sweep's summary (its ``tolerance`` entry).
    axis : str, optional
        A grid axis (``"TABLE.FIELD"``) to draw the probability against; None: bars of the
        whole sweep per shaper.
    ax : matplotlib Axes, optional
        Draw into this axes (default a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    tol = summary["tolerance"]
    fig, ax = new_axes(ax)
    if axis is None:
        rows = tol["overall"]
        p = np.array([r["spill_probability"] for r in rows])
        ci = np.array([r["spill_probability_ci"] for r in rows])
        x = np.arange(len(rows))
        ax.bar(x, p, color="C0", alpha=0.7)
        ax.errorbar(
            x,
            p,
            yerr=[p - ci[:, 0], ci[:, 1] - p],
            fmt="none",
            ecolor="k",
            capsize=4,
            label=f"{tol['confidence']:.0%} Wilson interval",
        )
        for xi, r in zip(x, rows, strict=True):
            ax.annotate(
                f"{r['spills']}/{r['moves']}",
                (xi, r["spill_probability"]),
                textcoords="offset points",
                xytext=(0, 4),
                ha="center",
                fontsize=8,
            )
        ax.set_xticks(x, [r["shaper"] for r in rows], fontsize=7, rotation=8)
        ax.legend(fontsize=8)
    else:
        xs = np.array([g["axes"][axis] for g in tol["grid"]])
        for i, name in enumerate(summary["shapers"]):
            p = np.array([g["shapers"][i]["spill_probability"] for g in tol["grid"]])
            ci = np.array([g["shapers"][i]["spill_probability_ci"] for g in tol["grid"]])
            order = np.argsort(xs)
            ax.plot(xs[order], p[order], marker="o", color=f"C{i}", label=name)
            ax.fill_between(xs[order], ci[order, 0], ci[order, 1], color=f"C{i}", alpha=0.2)
        ax.set_xlabel(axis)
        ax.legend(fontsize=7)
    ax.set_ylim(-0.02, 1.05)
    ax.set_ylabel("spill probability")
    ax.set_title(f"{summary['name']}: {summary['cells']} cells, {summary['moves']} moves", fontsize=9)
    return fig


def peak_distribution_figure(summary: dict[str, Any], cols: dict[str, np.ndarray], ax: Any = None) -> Any:
    """Empirical distribution of the peak slosh per shaper, with the spill limit.

    Parameters
    ----------
    summary : dict
        The sweep's summary (shaper names).
    cols : dict
        The stored columns (``shaper``, ``peak_slosh_m``, ``spill_limit_m``).
    ax : matplotlib Axes, optional
        Draw into this axes (default a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax)
    for i, name in enumerate(summary["shapers"]):
        peak = np.sort(cols["peak_slosh_m"][cols["shaper"] == i]) * 1e3
        ax.step(peak, np.arange(1, peak.size + 1) / peak.size, where="post", color=f"C{i}", label=name)
    limits = np.unique(cols["spill_limit_m"])
    if limits.size == 1:
        ax.axvline(limits[0] * 1e3, color="r", ls="--", label=f"spill limit {limits[0] * 1e3:.3g} mm")
    ax.set_xlabel("peak slosh (mm)")
    ax.set_ylabel("share of moves at or below")
    ax.legend(fontsize=7)
    return fig


def tolerance_figure(summary: dict[str, Any], cols: dict[str, np.ndarray]) -> Any:
    """Spill probability per shaper (left) beside the distribution of the peak slosh (right).

    Parameters
    ----------
    summary : dict
        A ``simulate`` sweep's summary.
    cols : dict
        The stored columns.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (left, right) = new_subplots(1, 2, figsize=(11.0, 4.0), layout="constrained")
    spill_probability_figure(summary, ax=left)
    peak_distribution_figure(summary, cols, ax=right)
    return fig


def grid_map_figure(
    plan: Any, cols: dict[str, np.ndarray], column: str, label: str, scale: float = 1.0
) -> Any:
    """A map of ``column`` (median over draws, best over shapers) over the first two grid axes.

    Parameters
    ----------
    plan : SweepPlan
        The sweep (at least two axes).
    cols : dict
        The stored columns.
    column : str
        E.g. ``"first_mode_hz"`` or ``"residual_slosh_m"``.
    label : str
        Colour bar label (with the unit after ``scale``).
    scale : float
        Multiplier for display (1e3: m → mm).

    Returns
    -------
    matplotlib.figure.Figure
    """
    a0, a1 = plan.spec.axes[0], plan.spec.axes[1]
    rest = int(np.prod([len(a.values) for a in plan.spec.axes[2:]])) if len(plan.spec.axes) > 2 else 1
    grid = plan.grid_index[cols["cell"]]
    value = np.full(plan.spec.n_grid, np.nan)
    for g in range(plan.spec.n_grid):
        at = grid == g
        per_shaper = [
            np.nanmedian(cols[column][at & (cols["shaper"] == s)])
            if "shaper" in cols
            else np.nanmedian(cols[column][at])
            for s in np.unique(cols.get("shaper", [0]))
        ]
        value[g] = np.nanmin(per_shaper) if np.any(np.isfinite(per_shaper)) else np.nan
    z = value.reshape(len(a0.values), len(a1.values), rest)[:, :, 0] * scale
    fig, ax = new_subplots(figsize=(6.0, 4.2), layout="constrained")
    mesh = ax.pcolormesh(np.arange(len(a1.values)), np.arange(len(a0.values)), z, shading="nearest")
    ax.set_xticks(np.arange(len(a1.values)), [f"{v:.4g}" for v in a1.values], fontsize=7)
    ax.set_yticks(np.arange(len(a0.values)), [f"{v:.4g}" for v in a0.values], fontsize=7)
    ax.set_xlabel(a1.parameter)
    ax.set_ylabel(a0.parameter)
    fig.colorbar(mesh, ax=ax, label=label)
    return fig


def atlas(plan: Any, cols: dict[str, np.ndarray], summary: dict[str, Any], out: Path) -> list[Path]:
    """Write the atlas figures of a finished sweep into ``out`` (PNG).

    ``simulate``: ``spill_probability.png`` (bars per shaper), ``spill_vs_<axis>.png`` per grid
    axis with more than one value, ``peak_slosh.png``, ``tolerance.png`` (the two side by side);
    with two axes or more, maps of the first mode and of the best median residual over the first
    two. ``recommend``: the maps.

    Parameters
    ----------
    plan : SweepPlan
    cols : dict
    summary : dict
    out : pathlib.Path
        An existing directory.

    Returns
    -------
    list of pathlib.Path
    """
    paths = []
    if summary["task"] in ("simulate", "family"):
        paths.append(_save(spill_probability_figure(summary), out / "spill_probability.png"))
        for a in plan.spec.axes:
            if len(a.values) > 1:
                paths.append(
                    _save(spill_probability_figure(summary, a.parameter), out / f"spill_vs_{a.parameter}.png")
                )
        paths.append(_save(peak_distribution_figure(summary, cols), out / "peak_slosh.png"))
        paths.append(_save(tolerance_figure(summary, cols), out / "tolerance.png"))
    if len(plan.spec.axes) >= 2:
        paths.append(
            _save(grid_map_figure(plan, cols, "first_mode_hz", "first mode (Hz)"), out / "first_mode.png")
        )
        res = "residual_slosh_m" if summary["task"] in ("simulate", "family") else "best_residual_m"
        paths.append(
            _save(
                grid_map_figure(plan, cols, res, "best median residual (mm)", 1e3), out / "best_residual.png"
            )
        )
    return paths
