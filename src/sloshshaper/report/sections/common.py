"""What every section uses: the move names, the prose writer, summary rows and small wording helpers.

A section is two steps: ``compute`` returns a frozen values object, ``prose`` words it into a
frozen :class:`Prose` (paragraphs, values, figures, tables, curves) with a :class:`ProseWriter`,
a scratch pad local to that one step.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.report.data import KEY, Curve, Figure, Table

if TYPE_CHECKING:
    from sloshshaper.design.result import DesignResult
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.rig import Rig
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = [
    "KEY_FIGURES",
    "NAME_DL",
    "NAME_LINEAR",
    "NAME_UNSHAPED",
    "NAME_ZV",
    "NAME_ZVD",
    "Prose",
    "ProseWriter",
    "SectionSpec",
    "SummaryRow",
    "analytic_marks",
    "cite",
    "impulses_text",
    "merged_note",
    "series_rows",
    "summary_row",
    "terms_table",
    "weight",
]

#: The figures a report with ``figures="key"`` (``--quick``) draws: the summary, the executive
#: summary's band, and per section the figure its result stands on (the moves, the robustness
#: over the fill, the Pareto front; the container's own modes and first frequency).
KEY_FIGURES = frozenset({
    "executive-band", "fig-container-modes", "fig-4-1-4-3-linear-zv", "fig-4-9-frequency-vs-fill",
    "fig-4-10-zv-robustness", "fig-4-12-zvd-robustness", "fig-4-19-dl-move", "pareto-front",
})

NAME_UNSHAPED = "unshaped"
NAME_LINEAR = "linear ZV (closed-form)"
NAME_ZV = "ZV (enumeration)"
NAME_ZVD = "ZVD (GA)"
NAME_DL = "DL (GA)"


@dataclass(frozen=True)
class SummaryRow:
    """One move in the report's summary table (millimetres and seconds, as shown).

    Parameters
    ----------
    name : str
        The move's name.
    impulses : int
        Impulses of its shaper (1: unshaped).
    residual_mm, peak_mm : float
        Residual slosh after the cart settles and peak slosh during the move, mm.
    percent : float
        Residual as a percentage of the unshaped move's.
    settling_time_s, added_s : float
        Settling time and what the shaper adds to it, s.
    worst_mm : float or None
        Worst residual over half to full fill, mm (None when not swept).
    note : str
        Shown in the last column.
    """

    name: str
    impulses: int
    residual_mm: float
    percent: float
    peak_mm: float
    settling_time_s: float
    added_s: float
    worst_mm: float | None
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The row as the summary figure reads it.

        Returns
        -------
        dict
            Field name to value, for every field (mm and s, as shown).
        """
        return {
            "name": self.name,
            "impulses": self.impulses,
            "residual_mm": self.residual_mm,
            "percent": self.percent,
            "peak_mm": self.peak_mm,
            "settling_time_s": self.settling_time_s,
            "added_s": self.added_s,
            "worst_mm": self.worst_mm,
            "note": self.note,
        }


def summary_row(
    name: str,
    *,
    residual_m: float,
    peak_m: float,
    settling_time_s: float,
    unshaped: SimResult,
    shaper: Shaper | None,
    worst_m: float | None = None,
    note: str = "",
) -> SummaryRow:
    """A summary row of a move at the rig's fill, relative to the unshaped move.

    Parameters
    ----------
    name : str
        The move's name in the report.
    residual_m, peak_m : float
        Residual slosh after the cart settles and peak slosh during the move, m.
    settling_time_s : float
        Settling time of the move, s.
    unshaped : SimResult
        The unshaped move at the same fill (the percentage and the added time refer to it).
    shaper : Shaper or None
        The shaper of the move (None: unshaped, one impulse).
    worst_m : float, optional
        Worst residual over half to full fill, m.
    note : str
        Shown in the table's last column.

    Returns
    -------
    SummaryRow
        In millimetres and seconds, as shown.
    """
    residual_m, settling_time_s = float(residual_m), float(settling_time_s)
    un_residual_m, un_settling_s = float(unshaped.residual_slosh_m), float(unshaped.settling_time_s)
    return SummaryRow(
        name=name,
        impulses=1 if shaper is None else len(shaper),
        residual_mm=1e3 * residual_m,
        percent=100.0 * residual_m / un_residual_m,
        peak_mm=1e3 * float(peak_m),
        settling_time_s=settling_time_s,
        added_s=round(settling_time_s - un_settling_s, 9) + 0.0,
        worst_mm=None if worst_m is None else 1e3 * worst_m,
        note=note,
    )


def run_summary_row(
    name: str, run: SimResult, unshaped: SimResult, shaper: Shaper | None, worst_m: float | None = None
) -> SummaryRow:
    """:func:`summary_row` of a simulated move.

    Parameters
    ----------
    name : str
        The move's name in the report.
    run : SimResult
        The move.
    unshaped : SimResult
        The unshaped move at the same fill.
    shaper : Shaper or None
        The shaper of the move (None: unshaped).
    worst_m : float, optional
        Worst residual over half to full fill, m.

    Returns
    -------
    SummaryRow
        The row of ``run``.
    """
    return summary_row(
        name,
        residual_m=run.residual_slosh_m,
        peak_m=run.peak_slosh_m,
        settling_time_s=run.settling_time_s,
        unshaped=unshaped,
        shaper=shaper,
        worst_m=worst_m,
        note="" if run.settled else "NOT settled",  # its T_s and residual are NaN: n/a in the table
    )


@dataclass(frozen=True)
class Prose:
    """The worded section: what :class:`~sloshshaper.report.data.Section` shows.

    Parameters
    ----------
    paragraphs : tuple of str
        Texts with ``{key:spec}`` placeholders into ``values`` and ``[[ref]]`` marks.
    values : mapping
        Every number the texts show.
    figures, tables, curves : tuple
        :class:`~sloshshaper.report.data.Figure`, ``Table`` and ``Curve`` objects (a figure or
        a value may be a :class:`~sloshshaper.report.render.Pending` the builder resolves).
    gif : bytes, Pending or None
        The animation.
    gif_caption : str
        Its caption.
    """

    paragraphs: tuple[str, ...] = ()
    values: Mapping[str, Any] = field(default_factory=dict)
    figures: tuple[Any, ...] = ()
    tables: tuple[Table, ...] = ()
    curves: tuple[Curve, ...] = ()
    gif: Any = field(default=None, repr=False)
    gif_caption: str = ""


class ProseWriter:
    """Scratch pad of one prose step; :meth:`done` freezes it into a :class:`Prose`.

    Parameters
    ----------
    figure_dpi : int
        Resolution of the embedded PNGs.
    figures : str
        ``"all"`` (default) or ``"key"``: draw only :data:`KEY_FIGURES` (the others' values are
        kept; :meth:`done` adds a paragraph saying how many were left out).
    """

    def __init__(self, figure_dpi: int, figures: str = "all") -> None:
        self._dpi = figure_dpi
        self._only_key = figures == "key"
        self._left_out = 0
        self._paragraphs: list[str] = []
        self._values: dict[str, Any] = {}
        self._figures: list[Any] = []  # Figure, or Pending (the render worker's job)
        self._tables: list[Table] = []
        self._curves: list[Curve] = []
        self._gif: Any = None
        self._gif_caption = ""

    def p(self, text: str, **values: Any) -> None:
        """A paragraph; ``{key:spec}`` in ``text`` refers to ``values``.

        Parameters
        ----------
        text : str
            The paragraph in the report markup (``{key:spec}`` placeholders, ``[[ref]]``
            marks).
        **values
            Values the text (or a later one) refers to, added to the section's values.
        """
        self._values.update(values)
        self._paragraphs.append(text)

    def v(self, **values: Any) -> None:
        """Values the texts refer to.

        Parameters
        ----------
        **values
            Added to the section's values (stored in ``report.json``).
        """
        self._values.update(values)

    def fig(self, key: str, figure: Any, caption: str, *, wide: bool = False, **values: Any) -> None:
        """Embed a figure as a PNG: a :class:`~sloshshaper.report.render.Plot` (drawn in the
        report's render worker, :mod:`sloshshaper.report.render`) or a matplotlib Figure (encoded
        now and closed).

        Parameters
        ----------
        key : str
            File stem of ``figures/<key>.png``, lower-case ``[a-z0-9_-]``.
        figure : Plot or matplotlib.figure.Figure
            The figure, encoded at the writer's ``figure_dpi`` (a Figure is released).
        caption : str
            Caption in the report markup.
        wide : bool
            Show the figure across the page width (default False).
        **values
            Values the caption refers to, added to the section's values.

        Raises
        ------
        SloshshaperError
            If ``key`` is not lower-case ``[a-z0-9_-]``.
        """
        from sloshshaper.report.render import Plot, png_of, submit

        if not KEY.match(key):
            raise SloshshaperError(f"figure key must be lower-case [a-z0-9_-], got {key!r}")
        self._values.update(values)
        if self._only_key and key not in KEY_FIGURES:
            self._left_out += 1
            if not isinstance(figure, Plot):
                import sloshshaper.plotting.figure as plotting_figure

                plotting_figure.release(figure)
            return
        if isinstance(figure, Plot):  # resolved by the builder once every section has run
            pending = submit(png_of, figure, self._dpi)
            self._figures.append(pending.map(lambda png: Figure(key, caption, png, wide=wide)))
            return
        import sloshshaper.plotting.report as plotting_report

        png = plotting_report.figure_png(figure, dpi=self._dpi)
        self._figures.append(Figure(key, caption, png, wide=wide))

    def table(
        self,
        key: str,
        caption: str,
        columns: tuple[str, ...],
        rows: Sequence[tuple[Any, ...]],
        formats: tuple[str, ...],
    ) -> None:
        """A table; ``formats`` has one format spec per column.

        Parameters
        ----------
        key : str
            Name of the table in ``report.json``.
        caption : str
            Caption in the report markup.
        columns : tuple of str
            Column headers (units in the header).
        rows : sequence of tuple
            One tuple per row, one cell (str or number) per column.
        formats : tuple of str
            One Python format spec per column.

        Raises
        ------
        SloshshaperError
            If ``formats`` or a row does not have one entry per column.
        """
        self._tables.append(Table(key, caption, columns, tuple(rows), formats))

    def curve(self, key: str, header: Sequence[str], rows: Any) -> None:
        """Data of a plotted curve set, written to ``csv/<key>.csv``.

        Parameters
        ----------
        key : str
            File stem, lower-case ``[a-z0-9_-]``.
        header : sequence of str
            Column names with their SI unit suffix.
        rows : iterable of sequences of float
            One row of ``len(header)`` values each (a 2-D array works).

        Raises
        ------
        SloshshaperError
            If ``key`` is not lower-case ``[a-z0-9_-]`` or a row's length differs from
            the header's.
        """
        self._curves.append(Curve(key, tuple(header), tuple(tuple(float(v) for v in r) for r in rows)))

    def animation(self, gif: Any, caption: str) -> None:
        """The section's animated GIF.

        Parameters
        ----------
        gif : bytes or Pending
            The GIF file's bytes, or the render worker's job making them.
        caption : str
            Its caption, in the report markup.
        """
        self._gif, self._gif_caption = gif, caption

    def done(self) -> Prose:
        """The frozen prose.

        Returns
        -------
        Prose
            Everything written so far: paragraphs, values, figures, tables, curves and the
            animation.
        """
        if self._left_out:
            self.p("This quick report (--quick) leaves out {quick_figures_left_out:d} of this section's "
                   "figures; the full report (sloshshaper report without --quick) draws every one.",
                   quick_figures_left_out=self._left_out)
            self._left_out = 0
        return Prose(
            paragraphs=tuple(self._paragraphs),
            values=dict(self._values),
            figures=tuple(self._figures),
            tables=tuple(self._tables),
            curves=tuple(self._curves),
            gif=self._gif,
            gif_caption=self._gif_caption,
        )


@dataclass(frozen=True)
class SectionSpec:
    """A numbered section: its needs among the shared designs, its compute and its prose step.

    Parameters
    ----------
    number : int
        1 to 8, the order of the thesis.
    key, title : str
        Short key and the title shown.
    needs : frozenset of str
        The shared designs it reads (names in :data:`~.inputs.SHARED_NAMES`).
    compute : callable
        ``compute(inp) -> values`` (a frozen dataclass with a ``summary`` tuple of rows).
    prose : callable
        ``prose(values, inp) -> Prose``.
    """

    number: int
    key: str
    title: str
    needs: frozenset[str]
    compute: Callable[[SectionInput], Any]
    prose: Callable[[Any, SectionInput], Prose]


# ---------------------------------------------------------------------------- wording helpers
def series_rows(results: Mapping[str, SimResult]) -> tuple[list[str], list[list[float]]]:
    """CSV header and rows of the time series of several moves on the first one's time grid.

    Parameters
    ----------
    results : mapping of str to SimResult
        The moves by name (closed loop: each has a command and a voltage).

    Returns
    -------
    header : list of str
        ``t_s`` and, per move, position, command, voltage and wall elevation (SI units).
    rows : list of list of float
        At most about 1500 rows.
    """
    names = list(results)
    t = np.asarray(results[names[0]].t_s, dtype=float)
    header = ["t_s"]
    cols = [t]
    for n in names:
        r = results[n]
        key = "".join(ch if ch.isalnum() else "_" for ch in n.lower()).strip("_")
        series = (("x", "m", r.x_m), ("x_cmd", "m", r.x_cmd_m), ("voltage", "v", r.voltage_v))
        for attr, unit, y in (*series, ("wall_elevation", "m", r.wall_elevation_m)):
            header.append(f"{key}_{attr}_{unit}")
            cols.append(np.interp(t, np.asarray(r.t_s, dtype=float), np.asarray(y, dtype=float)))
    step = max(1, t.size // 1500)
    return header, np.column_stack(cols)[::step].tolist()


def analytic_marks(rig: Rig, fill_m: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form frequencies of the first four modes and which of them lateral motion excites.

    A rectangular tank: thesis eq. 2-7 (the odd modes excited); a cylinder: the Bessel-root
    theory (every mode excited); a container without a closed form: its own first four finite
    element modes (:mod:`sloshshaper.analysis.closed_form`).

    Parameters
    ----------
    rig : Rig
        Its tank is used.
    fill_m : float, optional
        Fill, m; default the rig's.

    Returns
    -------
    frequencies_hz : numpy.ndarray
        The mode frequencies, Hz.
    excited : numpy.ndarray of bool
        Which of them lateral motion excites.
    """
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz

    h = float(rig.tank.fill_m) if fill_m is None else fill_m
    if rig.tank.container is not None:
        return _container_marks(rig, h)
    f = rectangular_frequencies_hz(float(rig.tank.length_m), h, 4)
    return f, np.arange(1, f.size + 1) % 2 == 1


def _container_marks(rig: Rig, h: float) -> tuple[np.ndarray, np.ndarray]:
    from sloshshaper.analysis.closed_form import closed_form_excited, closed_form_frequencies_hz

    tank = rig.tank.with_fill(h) if h != rig.tank.fill_m else rig.tank
    f = closed_form_frequencies_hz(tank, 4)
    if f is not None:
        return f, closed_form_excited(tank, 4)
    from sloshshaper.liquid import liquid_modes

    fe = liquid_modes(tank, model="fe", full=True, damping_ratio=0.0)
    return np.asarray(fe.frequencies_hz, dtype=float)[:4], np.asarray(fe.excited, dtype=bool)[:4]


def impulses_text(shaper: Shaper) -> str:
    """``"0.241 @ 0.00 s, 0.759 @ 0.14 s"``: the impulses of a shaper as shown in the report.

    Parameters
    ----------
    shaper : Shaper
        The shaper.

    Returns
    -------
    str
        Amplitude at time of every impulse.
    """
    return ", ".join(f"{a:.3f} @ {t:.2f} s" for a, t in zip(shaper.amplitudes, shaper.times_s, strict=True))


def merged_note(shaper: Shaper, designed: int) -> str:
    """A note when impulses of a ``designed``-impulse shaper met on the controller grid.

    Parameters
    ----------
    shaper : Shaper
        The shaper as executed.
    designed : int
        How many impulses were designed.

    Returns
    -------
    str
        The note, or ``""`` when no impulses were merged.
    """
    if len(shaper) < designed:
        return " (impulses that met on the controller grid are merged into one)"
    return ""


def terms_table(s: ProseWriter, key: str, caption: str, r: DesignResult) -> None:
    """Add the table of the objective of a design broken into its terms.

    Parameters
    ----------
    s : ProseWriter
        Where the table goes.
    key, caption : str
        The table's key and caption.
    r : DesignResult
        The design.
    """
    rows = [(name, t["weight"], t["value"], t["contribution"]) for name, t in r.terms.items()]
    rows.append(("total (the objective)", None, None, float(r.objective)))
    s.table(key, caption, ("term", "weight", "value", "contribution"), rows, ("v", ".3g", ".4g", ".4g"))


def weight(r: DesignResult, i: int) -> float | None:
    """Weight of the ``i``-th objective term of a design.

    Parameters
    ----------
    r : DesignResult
        The design.
    i : int
        Index of the term.

    Returns
    -------
    float or None
        None when the design has fewer terms.
    """
    w = [t["weight"] for t in r.terms.values()]
    return float(w[i]) if i < len(w) else None


def cite(thesis: bool, refs: str, *, lead: str = " (thesis ", tail: str = ")") -> str:
    """A citation of the thesis, shown only in the report on the thesis's own rig.

    Parameters
    ----------
    thesis : bool
        Whether the report is on the ``thesis-lab`` rig
        (:func:`~sloshshaper.report.sections.thesis.is_thesis_lab`).
    refs : str
        The reference marks, e.g. ``"[[Fig. 4-9]]"``.
    lead, tail : str
        Text around them (default ``" (thesis "`` and ``")"``).

    Returns
    -------
    str
        ``lead + refs + tail`` on the thesis rig, else ``""`` (no thesis wording on another rig).
    """
    return f"{lead}{refs}{tail}" if thesis else ""
