"""Figures of model-vs-measurement comparisons (thesis Figs. 3-5, 3-6, 3-7, 3-8).

Only reads :class:`sloshshaper.analysis.compare.Comparison` objects; computes nothing.
Colours: measured ``black``, closed-loop model ``tab:red``, prescribed-motion model
``tab:purple``, command ``tab:gray`` (dashed). Shaper family colours (unshaped gray, ZV
blue, ZVD orange, DL green) are left to the shaper figures.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from sloshshaper.plotting.figure import new_subplots, release

__all__ = ["STYLES", "comparison_plot", "comparisons_plot"]

#: Line styles of the traces.
STYLES: dict[str, dict[str, Any]] = {
    "measured": {"color": "black", "linewidth": 1.2},
    "closed-loop": {"color": "tab:red", "linewidth": 1.0},
    "prescribed": {"color": "tab:purple", "linewidth": 1.0, "linestyle": "--"},
    "command": {"color": "tab:gray", "linewidth": 0.9, "linestyle": ":"},
}


def _draw(cmp: Any, axes: Sequence[Any], *, max_freq_hz: float) -> None:
    ax_x, ax_l, ax_s = axes
    run = cmp.run
    t = run.t_s
    name = run.label
    if run.x_cmd_m is not None:
        ax_x.plot(t, run.x_cmd_m, label="command (recorded)", **STYLES["command"])
    elif cmp.closed_loop.x_cmd_m is not None:
        ax_x.plot(t, cmp.closed_loop.x_cmd_m, label="command (model)", **STYLES["command"])
    ax_x.plot(t, run.x_m, label="measured", **STYLES["measured"])
    ax_x.plot(t, cmp.closed_loop.x_m, label="model, closed loop", **STYLES["closed-loop"])
    ax_x.set_xlabel("time (s)")
    ax_x.set_ylabel("cart position (m)")
    ax_x.set_title(f"{name}: cart position")
    ax_x.legend(loc="lower right", fontsize="small")
    ax_x.grid(True, alpha=0.3)

    ax_l.plot(t, run.level_m * 100, label="measured", **STYLES["measured"])
    if cmp.has_liquid:
        ax_l.plot(t, cmp.closed_loop.level_m * 100, label="model, closed loop", **STYLES["closed-loop"])
        if cmp.prescribed is not None:
            ax_l.plot(t, cmp.prescribed.level_m * 100, label="model, measured cart motion",
                      **STYLES["prescribed"])
        ts = cmp.measured.settling_time_s
        if ts is not None and np.isfinite(ts):
            ax_l.axvline(ts, color="0.6", linewidth=0.8, linestyle="-.", label=f"cart settled {ts:.2f} s")
    ax_l.set_xlabel("time (s)")
    ax_l.set_ylabel("water level at the wall (cm)")
    ax_l.set_title(f"{name}: water level, model vs measurement")
    ax_l.legend(loc="upper right", fontsize="small")
    ax_l.grid(True, alpha=0.3)

    for key, spec in cmp.spectra.items():
        sel = spec.freq_hz <= max_freq_hz
        style = STYLES.get(key, {})
        label = {"measured": "measured", "closed-loop": "model, closed loop",
                 "prescribed": "model, measured cart motion"}.get(key, key)
        ax_s.plot(spec.freq_hz[sel], spec.amplitude[sel] * 1000, label=label, **style)
    for k, f in enumerate(cmp.mode_frequencies_hz):
        if f <= max_freq_hz:
            ax_s.axvline(f, color="0.7", linewidth=0.8, linestyle=":",
                         label="model modes" if k == 0 else None)
    if not cmp.has_liquid:
        for ax in (ax_l, ax_s):
            ax.text(0.5, 0.5, "run without liquid (fill 0):\nthe level is not modelled",
                    transform=ax.transAxes, ha="center", va="center", color="0.35",
                    bbox={"facecolor": "white", "edgecolor": "0.8"})
    ax_s.set_xlim(0, max_freq_hz)
    ax_s.set_xlabel("frequency (Hz)")
    ax_s.set_ylabel("amplitude (mm)")
    ax_s.set_title(f"{name}: water-level spectrum")
    if cmp.spectra:
        ax_s.legend(loc="upper right", fontsize="small")
    ax_s.grid(True, alpha=0.3)


def comparison_plot(cmp: Any, path: str | os.PathLike[str] | None = None, *,
                    max_freq_hz: float = 8.0) -> Any:
    """Cart position, water level and spectra of one run, model vs measured.

    Returns the figure; with ``path`` it is also saved (PNG/SVG/PDF by suffix).

    Parameters
    ----------
    cmp : Comparison
        A measured run and the model's runs of it (:func:`~sloshshaper.analysis.compare`).
    path : str or os.PathLike, optional
        Also save the figure here, atomically, at 110 dpi in the format its suffix names.
    max_freq_hz : float
        Upper end of the spectrum's frequency axis, Hz (default 8).

    Returns
    -------
    matplotlib.figure.Figure
        One row of three panels (see :func:`comparisons_plot`).

    Raises
    ------
    SloshshaperError
        If ``path`` has no or an unknown figure suffix, or cannot be written.
    """
    return comparisons_plot([cmp], path, max_freq_hz=max_freq_hz)


def comparisons_plot(cmps: Sequence[Any], path: str | os.PathLike[str] | None = None, *,
                     max_freq_hz: float = 8.0) -> Any:
    """One row of three panels (position, level, spectrum) per comparison.

    Parameters
    ----------
    cmps : sequence of Comparison
        The comparisons, one row each (at least one).
    path : str or os.PathLike, optional
        Also save the figure here, atomically, at 110 dpi in the format its suffix names;
        the saved figure is then released (drawing into it afterwards is not supported).
    max_freq_hz : float
        Upper end of the spectra's frequency axis, Hz (default 8).

    Returns
    -------
    matplotlib.figure.Figure
        Cart position (m), water level at the wall (cm) and water-level spectrum (mm) of
        each run: measured, closed-loop model, and the model driven by the measured cart
        motion when there is one.

    Raises
    ------
    SloshshaperError
        If ``path`` has no or an unknown figure suffix, or cannot be written.
    """
    n = len(cmps)
    fig, axes = new_subplots(n, 3, figsize=(15, 3.8 * n), layout="constrained", squeeze=False)
    for row, cmp in zip(axes, cmps, strict=True):
        _draw(cmp, row, max_freq_hz=max_freq_hz)
    if path is not None:
        from sloshshaper._files import atomic_write, check_figure_path

        fmt = check_figure_path(path)
        atomic_write(path, lambda p: fig.savefig(p, dpi=110, format=fmt))
        release(fig)
    return fig
