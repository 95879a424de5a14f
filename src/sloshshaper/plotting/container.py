"""Container figures: the finite element mesh of the liquid section, its first modes, frequency against fill.

These functions only draw what :mod:`sloshshaper.liquid.container_fe` computed (a solved
:class:`~sloshshaper.liquid.section_fe.SectionFEModel`, or the frequencies of
:func:`~sloshshaper.liquid.container_fe.frequencies_against_fill`); lengths are drawn in mm.
"""

from __future__ import annotations

import os

import numpy as np

from sloshshaper.plotting.figure import new_subplots, save_figure

__all__ = ["fill_curve_plot", "save_fill_curve_plot", "save_path_plot", "save_section_plot", "section_plot"]


def section_plot(model, container=None, count: int = 3, title: str = ""):
    """Figure: the mesh of the liquid section, then the potential of the first ``count`` modes on it.

    Parameters
    ----------
    model : SectionFEModel
        A solved section (:func:`sloshshaper.liquid.container_fe.container_model`).
    container : Axisymmetric, Cylinder or Prismatic, optional
        Draws its whole inner wall (above the liquid too) when given.
    count : int
        Mode panels after the mesh (fewer when the model has fewer modes).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.tri as mtri

    p = model.mesh.points * 1e3
    tri = mtri.Triangulation(p[:, 0], p[:, 1], model.mesh.triangles)
    shapes = model.nodal_shapes()
    freqs = model.frequencies_hz
    n = int(min(count, shapes.shape[1]))
    wall = _wall_mm(container)
    box = p if wall is None else np.vstack([p, wall])
    aspect = float(np.ptp(box[:, 0]) / max(np.ptp(box[:, 1]), 1e-12))
    panel = min(max(1.4, 3.4 * aspect), 5.0) + 1.0
    fig, axes = new_subplots(1, 1 + n, figsize=(panel * (1 + n) + 1.0, 4.0), squeeze=False)
    first = "r" if model.axisymmetric else "y"
    for k, ax in enumerate(axes[0]):
        if wall is not None:
            ax.plot(wall[:, 0], wall[:, 1], color="0.2", lw=1.2)
        if k == 0:
            ax.triplot(tri, color="tab:blue", lw=0.3)
            ax.set_title(f"mesh: {len(model.mesh.triangles)} triangles, {len(p)} nodes", fontsize="small")
        else:
            phi = shapes[:, k - 1] / np.max(np.abs(shapes[:, k - 1]))
            c = ax.tricontourf(tri, phi, levels=np.linspace(-1, 1, 21), cmap="RdBu_r")
            ax.tricontour(tri, phi, levels=[0.0], colors="k", linewidths=0.5)
            ax.set_title(f"mode {k}: {freqs[k - 1]:.4g} Hz", fontsize="small")
            if k == n:
                fig.colorbar(c, ax=ax, label="potential / max [-]", fraction=0.05)
        ax.axhline(model.mesh.level_m * 1e3, color="tab:cyan", lw=0.8, ls="--")
        ax.set_aspect("equal")
        ax.set_xlabel(f"{first} [mm]")
        ax.set_ylabel("z [mm]" if k == 0 else "")
    what = ("first azimuthal harmonic (potential ∝ cos θ) on the r–z half-section" if model.axisymmetric
            else "potential on the trough's section")
    fig.suptitle((title + ": " if title else "") + what, fontsize="medium")
    fig.tight_layout()
    return fig


def _wall_mm(container) -> np.ndarray | None:
    if container is None:
        return None
    if hasattr(container, "as_axisymmetric"):
        container = container.as_axisymmetric()
    if hasattr(container, "profile_rz_m"):
        return container.profile_rz_m * 1e3
    pts = container.section_yz_m * 1e3
    return np.vstack([pts, pts[:1]])


def save_section_plot(path: str | os.PathLike[str], model, container=None, count: int = 3, title: str = "",
                      dpi: int = 120):
    """Write :func:`section_plot` to ``path`` atomically (the suffix gives the format).

    Parameters
    ----------
    path : str or os.PathLike
        The figure file.
    model : SectionFEModel
        The solved section.
    container : optional
        As :func:`section_plot`.
    count : int
        Mode panels.
    title : str
        Figure title.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    pathlib.Path
        The path written, as by :func:`~sloshshaper.plotting.figure.save_figure`, which also
        names what it raises (``path`` not writable).
    """
    fig = section_plot(model, container, count, title)
    return save_figure(fig, path, dpi=dpi)


def fill_curve_plot(fills_m, frequencies_hz, title: str = "", ax=None):
    """The first sloshing frequencies against the fill (one line per mode).

    Parameters
    ----------
    fills_m : (k,) array
        Fills, m (drawn in mm).
    frequencies_hz : (k, n) array
        Frequencies, Hz (NaN where a fill has fewer modes).
    title : str
        Axes title.
    ax : matplotlib Axes, optional
        Draw into this axes; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        _, ax = new_subplots(figsize=(6.4, 4.0))
    f = np.asarray(frequencies_hz, dtype=float)
    h = np.asarray(fills_m, dtype=float) * 1e3
    for j in range(f.shape[1]):
        ax.plot(h, f[:, j], marker="o", ms=2.5, label=f"mode {j + 1}")
    ax.set_xlabel("fill depth h [mm]")
    ax.set_ylabel("sloshing frequency f [Hz]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title or "frequencies against fill", fontsize="medium")
    return ax


def save_fill_curve_plot(path: str | os.PathLike[str], fills_m, frequencies_hz, title: str = "",
                         dpi: int = 120):
    """Write :func:`fill_curve_plot` to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The figure file.
    fills_m, frequencies_hz : arrays
        As :func:`fill_curve_plot`.
    title : str
        Axes title.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    pathlib.Path
        The path written, as by :func:`~sloshshaper.plotting.figure.save_figure`, which also
        names what it raises (``path`` not writable).
    """
    ax = fill_curve_plot(fills_m, frequencies_hz, title)
    fig = ax.figure
    fig.tight_layout()
    return save_figure(fig, path, dpi=dpi)


def save_path_plot(path: str | os.PathLike[str], planar_path, slosh, title: str = "", dpi: int = 120):
    """Write a figure of a planar path (x–y, mm) and the perimeter's largest wall elevation (mm) against time.

    Parameters
    ----------
    path : str or os.PathLike
        The figure file.
    planar_path : PlanarPath
        The commanded path (:class:`sloshshaper.simulate.planar.PlanarPath`).
    slosh : PathSlosh
        Its result (:func:`sloshshaper.simulate.planar.simulate_path`).
    title : str
        Figure title.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    pathlib.Path
        The path written, as by :func:`~sloshshaper.plotting.figure.save_figure`, which also
        names what it raises (``path`` not writable).
    """
    fig, axes = new_subplots(1, 2, figsize=(11, 4.0), squeeze=False)
    a, b = axes[0]
    a.plot(planar_path.x_m * 1e3, planar_path.y_m * 1e3, color="tab:blue")
    a.plot(planar_path.x_m[:1] * 1e3, planar_path.y_m[:1] * 1e3, "o", color="tab:green", label="start")
    a.set_xlabel("x [mm]")
    a.set_ylabel("y [mm]")
    a.set_aspect("equal", adjustable="datalim")
    a.legend(fontsize="small")
    a.set_title("commanded path", fontsize="medium")
    b.plot(slosh.time_s, slosh.wall_height_m * 1e3, color="tab:red", lw=1.0)
    b.set_xlabel("time t [s]")
    b.set_ylabel("largest wall elevation [mm]")
    b.grid(True, alpha=0.3)
    b.set_title("wall slosh over the perimeter", fontsize="medium")
    if title:
        fig.suptitle(title, fontsize="medium")
    fig.tight_layout()
    return save_figure(fig, path, dpi=dpi)
