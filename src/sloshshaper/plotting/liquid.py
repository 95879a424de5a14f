"""Liquid figures: free-surface mode shapes and modal velocity fields (thesis Fig. 2-5).

These functions only draw results computed by :mod:`sloshshaper.liquid`
(:class:`~sloshshaper.liquid.SloshModes`, :class:`~sloshshaper.liquid.VelocityField`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from sloshshaper.plotting.figure import new_subplots, save_figure

__all__ = ["mode_shapes_plot", "modes_plot", "save_modes_plot", "velocity_field_plot"]

_MAX_ARROWS = (22, 9)  # along x, along z


def mode_shapes_plot(modes, ax=None, count: int = 6):
    """Surface elevation shapes (wall node = 1) of the first ``count`` modes; excited ones solid.

    Parameters
    ----------
    modes : SloshModes
        The modes of the liquid model (:meth:`Rig.modes`, ...); unexcited modes are dashed.
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.
    count : int
        How many modes to draw, from the first (default 6; fewer when the model has fewer).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 3))
    x_mm = modes.surface_x_m * 1e3
    for n in range(min(count, modes.count)):
        ex = bool(modes.excited[n])
        marker = "." if modes.surface_x_m.size <= 41 else None
        ax.plot(x_mm, modes.shapes[n], ls="-" if ex else "--", marker=marker,
                label=f"mode {n + 1}: {modes.frequencies_hz[n]:.3f} Hz{'' if ex else ' (not excited)'}")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("x along the motion [mm]")
    ax.set_ylabel("elevation / wall elevation [-]")
    ax.set_title(f"Free-surface mode shapes ({modes.model} model, fill {modes.fill_m * 1e3:g} mm)")
    ax.set_ylim(-1.15, 2.0)
    ax.legend(fontsize="x-small", ncol=3, loc="upper center")
    return ax


def _thin(field) -> tuple[np.ndarray, ...]:
    """Subsample a gridded field to at most ``_MAX_ARROWS`` arrows per direction."""
    xs, zs = np.unique(field.x_m), np.unique(field.z_m)
    if xs.size * zs.size != field.x_m.size:
        return field.x_m, field.z_m, field.u, field.w
    shape = (zs.size, xs.size)
    # evenly spread picks that keep the first and last columns/rows (both walls, bottom and surface)
    ix = np.unique(np.round(np.linspace(0, xs.size - 1, min(xs.size, _MAX_ARROWS[0]))).astype(int))
    iz = np.unique(np.round(np.linspace(0, zs.size - 1, min(zs.size, _MAX_ARROWS[1]))).astype(int))
    order = np.lexsort((field.x_m, field.z_m))  # rows of constant z, x ascending
    arrays = (field.x_m, field.z_m, field.u, field.w)
    return tuple(np.asarray(a)[order].reshape(shape)[np.ix_(iz, ix)].ravel() for a in arrays)


def velocity_field_plot(field, ax=None):
    """Arrows of the modal velocity over the liquid region, coloured by speed (thesis Fig. 2-5).

    A gridded field is thinned to at most 22 × 9 arrows (keeping the walls, the bottom and
    the surface); speeds are normalized by the largest.

    Parameters
    ----------
    field : VelocityField
        The velocity field of one mode (:class:`~sloshshaper.liquid.VelocityField`).
    ax : matplotlib Axes, optional
        Draw into this axes (a colour bar is added beside it); default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    if ax is None:
        _, ax = new_subplots(figsize=(7, 3))
    x, z, u, w = _thin(field)
    speed = np.hypot(u, w)
    vmax = float(speed.max()) if speed.size and speed.max() > 0 else 1.0
    arrow_mm = 1.5 * 1e3 * field.length_m / _MAX_ARROWS[0]  # longest arrow: 1.5 grid spacings
    q = ax.quiver(x * 1e3, z * 1e3, u / vmax, w / vmax, speed / vmax, cmap="viridis", pivot="mid",
                  angles="xy", scale_units="xy", scale=1.0 / arrow_mm, width=0.004)
    L_mm, h_mm = field.length_m * 1e3, field.fill_m * 1e3
    ax.plot([0, 0, L_mm, L_mm], [0, -h_mm, -h_mm, 0], color="k", lw=1.5, label="tank walls and bottom")
    ax.plot([0, L_mm], [0, 0], color="tab:blue", lw=1.0, ls=":", label="still free surface")
    ax.set_xlim(-0.03 * L_mm, 1.03 * L_mm)
    ax.set_ylim(-1.32 * h_mm, 0.12 * h_mm)
    ax.set_aspect("equal")
    ax.set_anchor("C")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"Mode {field.mode} ({field.frequency_hz:.4f} Hz): velocity field, {field.model} model")
    ax.legend(loc="lower center", fontsize="x-small", ncol=2, frameon=False)
    ax.figure.colorbar(q, ax=ax, label="|v| / max |v| [-]", fraction=0.03, pad=0.02)
    return ax


def modes_plot(modes, fields: Sequence = ()):
    """Figure: the mode shapes on top, one velocity-field panel per entry of ``fields`` below.

    Parameters
    ----------
    modes : SloshModes
        The modes whose shapes are drawn (:func:`mode_shapes_plot`).
    fields : sequence of VelocityField
        Velocity fields to draw below, one panel each (default none).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, ``1 + len(fields)`` panels high.
    """
    rows = 1 + len(fields)
    fig, axes = new_subplots(rows, 1, figsize=(8, 3.2 + 3.9 * len(fields)), squeeze=False)
    mode_shapes_plot(modes, ax=axes[0, 0])
    for ax, fld in zip(axes[1:, 0], fields, strict=True):
        velocity_field_plot(fld, ax=ax)
    fig.tight_layout()
    return fig


def save_modes_plot(path: str | os.PathLike[str], modes, fields: Sequence = (), dpi: int = 120):
    """Write :func:`modes_plot` to ``path`` atomically (PNG, or any format matplotlib infers).

    Parameters
    ----------
    path : str or os.PathLike
        The figure file; its suffix gives the format.
    modes : SloshModes
        The modes whose shapes are drawn.
    fields : sequence of VelocityField
        Velocity fields to draw below the shapes (default none).
    dpi : int
        Resolution, dots per inch (default 120).

    Returns
    -------
    pathlib.Path
        The path written, as by :func:`~sloshshaper.plotting.figure.save_figure`, which also
        names what it raises (``path`` not writable).
    """
    fig = modes_plot(modes, fields)
    return save_figure(fig, path, dpi=dpi)
