"""The executive summary's figure: the recommended shaper and the unshaped move over the fill band.

Only reads arrays; colours from :func:`sloshshaper.plotting.analysis.shaper_style`. Units: slosh
and fill in mm (the report's convention).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from sloshshaper.plotting.analysis import shaper_style
from sloshshaper.plotting.figure import fixed_margins, new_subplots

__all__ = ["band_plot"]


def band_plot(
    fills_m: np.ndarray,
    series: Mapping[str, tuple[np.ndarray, np.ndarray]],
    *,
    peak_limit_m: float,
    valid_max_m: np.ndarray | None = None,
    title: str,
) -> Any:
    """Residual and peak slosh against the fill, one curve per move, the peak limit dashed.

    Parameters
    ----------
    fills_m : (n,) array
        The fills of the band, m.
    series : mapping of str to ((n,) array, (n,) array)
        Label (picks the colour) to (residual slosh, peak slosh), m, at each fill.
    peak_limit_m : float
        The peak-slosh limit, m (dashed on the peak panel).
    valid_max_m : (n,) array, optional
        The largest elevation inside the linear model's range at each fill, m (dotted on
        both panels; :func:`sloshshaper.simulate.validity.linear_validity`).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels side by side: residual slosh (mm) and peak slosh (mm) against fill (mm).
    """
    fills = 1e3 * np.asarray(fills_m, dtype=float)  # mm, as the axis says (it plotted metres before)
    fig, axes = new_subplots(1, 2, figsize=(11.0, 3.8))
    # a suptitle above one-line axis labels: no layout solver needed; room for log-scale tick labels
    fixed_margins(fig, left=1.0, top=0.45, wspace=1.1)
    labels = ("residual slosh after settling [mm]", "peak slosh during the move [mm]")
    for k, (ax, ylabel) in enumerate(zip(axes, labels, strict=True)):
        for name, pair in series.items():
            ax.plot(
                fills,
                1e3 * np.asarray(pair[k], dtype=float),
                marker="o",
                ms=4,
                label=name,
                **shaper_style(name),
            )
        if valid_max_m is not None:
            ax.plot(
                fills,
                1e3 * np.asarray(valid_max_m, dtype=float),
                ":",
                color="0.45",
                label="linear model's range ends",
            )
        if k == 1:
            ax.axhline(1e3 * peak_limit_m, ls="--", color="0.2", lw=1.0, label="peak limit")
        ax.set_xlabel("fill [mm]")
        ax.set_ylabel(ylabel)
        ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(title)
    return fig
