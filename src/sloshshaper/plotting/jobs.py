"""What the report's render worker runs (:mod:`sloshshaper.report.render`): a figure's recipe
(:class:`Plot`), the jobs drawing it (:func:`png_of`) and the animation (:func:`gif_of`), and the
worker's loop (:func:`serve`).

A module of its own, importing nothing of the library at load time: the worker unpickles its jobs
by reference to these names, so it loads only what the figures need, not the report package.
"""

from __future__ import annotations

import importlib
import os
import pickle
import re
import sys
from collections.abc import Callable
from typing import Any

from sloshshaper import _collector
from sloshshaper._errors import SloshshaperError

__all__ = ["Plot", "gif_of", "png_of", "preload", "serve"]


class Plot:
    """A figure to draw: ``make(*args, **kwargs)`` returns a matplotlib Figure (or an Axes).

    Parameters
    ----------
    make : str or callable
        ``"MODULE:FUNCTION"`` of ``sloshshaper.plotting`` (imported where the figure is drawn) or a
        picklable callable (a module-level function or a bound method of a picklable object).
    *args, **kwargs
        Its arguments; picklable.

    Raises
    ------
    SloshshaperError
        If ``make`` is a string not of the form ``MODULE:FUNCTION``.
    """

    def __init__(self, make: str | Callable[..., Any], *args: Any, **kwargs: Any) -> None:
        if isinstance(make, str) and not re.fullmatch(r"[a-z_]+:[a-z_]+", make):
            raise SloshshaperError(f"a plot is drawn by a sloshshaper.plotting MODULE:FUNCTION, got {make!r}")
        self.make, self.args, self.kwargs = make, args, kwargs

    def figure(self) -> Any:
        """Draw it: the matplotlib Figure.

        Returns
        -------
        matplotlib.figure.Figure
            What ``make`` returned, or the figure of the Axes it returned.
        """
        make: Any = self.make
        if isinstance(make, str):
            module, _, name = make.partition(":")
            make = getattr(importlib.import_module(f"sloshshaper.plotting.{module}"), name)
        out = make(*self.args, **self.kwargs)
        if isinstance(out, tuple):  # e.g. ParetoFront.plot: (axes, ...)
            out = out[0]
        out = getattr(out, "flat", [out])[0]  # an array of axes: their figure
        return out if hasattr(out, "savefig") else out.figure


def png_of(plot: Plot, dpi: int) -> bytes:
    """The PNG bytes of ``plot`` at ``dpi`` (what the worker runs for a figure).

    Parameters
    ----------
    plot : Plot
        The figure's recipe.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    bytes
        The PNG file.
    """
    import sloshshaper.plotting.report as plotting_report

    return plotting_report.figure_png(plot.figure(), dpi=dpi)


def gif_of(animation: Any) -> bytes:
    """The GIF bytes of a :class:`~sloshshaper.analysis.animation.SloshAnimation` (a worker job).

    Parameters
    ----------
    animation : SloshAnimation
        The frames.

    Returns
    -------
    bytes
        ``animation.to_gif()``.
    """
    gif: bytes = animation.to_gif()
    return gif


def preload(*modules: str) -> None:
    """Import ``modules`` now (a worker job: the caller knows what its later jobs will unpickle).

    Parameters
    ----------
    *modules : str
        Module names.
    """
    for name in modules:
        importlib.import_module(name)


def serve() -> None:
    """The worker's loop: read pickled ``(id, fn, args)`` jobs on stdin, answer ``(id, ok, result)``.

    Started by :func:`rendering` as ``python -c "...; serve()"``; ends at the end of its input, by
    :func:`os._exit` once its answers are flushed (as the CLI does: no interpreter shutdown).
    Its stdout is the answer pipe: whatever the plotting code prints goes to stderr instead.
    """
    _collector.for_a_command()  # as the CLI: no rescans of the imported modules' objects
    answers = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    import sloshshaper.plotting.report as plotting_report

    # warm up while the report computes its first designs: the first figure drawn in a process
    # loads the fonts and fills matplotlib's caches (~0.2 s more than the next one)
    plotting_report.figure_png(plotting_report.history_plot([{"best": 1.0}], title="warm-up"), dpi=30)

    jobs = sys.stdin.buffer
    while True:
        try:
            job_id, fn, args = pickle.load(jobs)
        except EOFError:
            # every answer is flushed: end without the interpreter's shutdown (the final collection
            # and matplotlib's teardown, 0.26-0.60 s measured here), which the report waits for
            answers.close()
            sys.stderr.flush()
            os._exit(0)
        try:
            answer = (job_id, True, fn(*args))
        except Exception as exc:  # re-run in the main process (Pending.get), which raises it there
            answer = (job_id, False, f"{type(exc).__name__}: {exc}")
        pickle.dump(answer, answers, protocol=pickle.HIGHEST_PROTOCOL)
        answers.flush()
