"""Figures without pyplot: the one place the plotting package creates and releases figures.

Every figure of the project is a :class:`matplotlib.figure.Figure` built with the
object-oriented API, so drawing never selects or switches the user's matplotlib backend
(the backend is never selected here; python-control's ``*_plot`` functions behave the same way).
``fig.savefig`` picks the canvas from the file format on its own; a script that wants a
particular interactive backend chooses it itself.

Examples
--------
>>> fig, ax = new_axes(figsize=(3.0, 2.0))
>>> type(fig).__name__
'Figure'
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from sloshshaper._files import atomic_write

__all__ = ["agg_canvas", "new_axes", "new_figure", "new_subplots", "release", "save_figure"]


def new_figure(**kwargs: Any) -> Figure:
    """A new figure not registered with pyplot.

    Parameters
    ----------
    **kwargs
        Passed to :class:`matplotlib.figure.Figure` (``figsize``, ``layout``, ...).

    Returns
    -------
    matplotlib.figure.Figure
    """
    return Figure(**kwargs)


def new_subplots(
    nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] | None = None,
    layout: str | None = None, **kwargs: Any,
) -> tuple[Figure, Any]:
    """``(fig, axes)`` as :func:`matplotlib.pyplot.subplots` returns them, without pyplot.

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    figsize : (float, float), optional
        Width and height in inches.
    layout : str, optional
        Layout engine (``"constrained"``, ``"tight"``, ...).
    **kwargs
        Passed to :meth:`matplotlib.figure.Figure.subplots` (``sharex``, ``squeeze``,
        ``gridspec_kw``, ...).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : Axes or ndarray of Axes
    """
    fig = new_figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def new_axes(ax: Any = None, *, figsize: tuple[float, float] = (6.4, 3.8)) -> tuple[Any, Any]:
    """``(fig, ax)``: the given axes and its figure, or a new figure with one axes.

    Parameters
    ----------
    ax : matplotlib Axes, optional
        Draw into this axes when given.
    figsize : (float, float)
        Size of a new figure, inches (constrained layout).

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib Axes
    """
    if ax is not None:
        return ax.figure, ax
    return new_subplots(figsize=figsize, layout="constrained")


def agg_canvas(fig: Figure) -> Any:
    """Attach an Agg canvas to ``fig`` (pixel buffers for frame-by-frame rendering).

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    matplotlib.backends.backend_agg.FigureCanvasAgg
        The figure's new canvas; the global backend is not touched.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    return FigureCanvasAgg(fig)


def release(fig: Any) -> None:
    """Forget ``fig`` once written: closes it in pyplot if pyplot manages it (a figure the
    caller made with pyplot and passed in as axes), otherwise nothing is needed.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    """
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close(fig)


def save_figure(fig: Any, path: str | os.PathLike[str], *, dpi: int = 120) -> Path:
    """Write ``fig`` atomically (format from the suffix) and release it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to write; released afterwards, even when writing fails.
    path : str or os.PathLike
        The figure file; its suffix gives the format.
    dpi : int
        Resolution, dots per inch (default 120).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    SloshshaperError
        If ``path`` is a directory or its directory does not exist or cannot be written.
    """
    try:
        return atomic_write(path, lambda p: fig.savefig(p, dpi=dpi))
    finally:
        release(fig)
