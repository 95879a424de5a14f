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

__all__ = ["agg_canvas", "fixed_margins", "new_axes", "new_figure", "new_subplots", "release", "save_figure"]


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
    layout: str | None = None, dpi: float | None = None, **kwargs: Any,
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
    dpi : float, optional
        The figure's resolution, dots per inch (default: matplotlib's ``figure.dpi``).
    **kwargs
        Passed to :meth:`matplotlib.figure.Figure.subplots` (``sharex``, ``squeeze``,
        ``gridspec_kw``, ...).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : Axes or ndarray of Axes
    """
    fig = new_figure(figsize=figsize, layout=layout, dpi=dpi)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def new_axes(
    ax: Any = None, *, figsize: tuple[float, float] = (6.4, 3.8), fixed: bool = False
) -> tuple[Any, Any]:
    """``(fig, ax)``: the given axes and its figure, or a new figure with one axes.

    Parameters
    ----------
    ax : matplotlib Axes, optional
        Draw into this axes when given.
    figsize : (float, float)
        Size of a new figure, inches.
    fixed : bool
        Place a new figure's axes with :func:`fixed_margins` (for a title, tick labels and axis
        labels of one line each) instead of the constrained layout (default False).

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib Axes
    """
    if ax is not None:
        return ax.figure, ax
    if fixed:
        fig, ax = new_subplots(figsize=figsize)
        fixed_margins(fig)
        return fig, ax
    return new_subplots(figsize=figsize, layout="constrained")


def fixed_margins(
    fig: Figure, *, left: float = 0.8, right: float = 0.15, bottom: float = 0.55, top: float = 0.35,
    hspace: float = 0.15, wspace: float = 0.9,
) -> None:
    """Place the figure's grid of axes with fixed margins and gaps, inches, instead of a layout engine.

    The constrained layout measures every tick label twice before each draw: about 40 % of a
    simple figure's drawing time (measured on the report's figures). With margins that fit one
    line of title and axis label and tick labels of up to ~6 characters, that is not needed;
    ``tests/test_report.py`` checks that no text of any report figure is clipped or overlaps another.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure of one grid of subplots (``new_subplots``) without a layout engine.
    left, right, bottom, top : float
        Margins between the figure's edge and the grid, inches.
    hspace, wspace : float
        Gaps between rows and between columns of axes, inches.
    """
    w, h = fig.get_size_inches()
    nrows, ncols = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    ax_h = (h - bottom - top - (nrows - 1) * hspace) / nrows
    ax_w = (w - left - right - (ncols - 1) * wspace) / ncols
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                        hspace=hspace / ax_h, wspace=wspace / ax_w)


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
