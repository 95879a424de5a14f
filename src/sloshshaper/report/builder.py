"""Compute everything the report shows into a frozen :class:`~sloshshaper.report.data.ReportData`.

The sections mirror the thesis (``reference/thesis-input-shapers-liquid-slosh.txt``); each is a
module of :mod:`sloshshaper.report.sections` with a compute step and a prose step. This module
only orchestrates:

1. the designs several sections share (the first mode, the unshaped move, the enumerated ZV,
   the deflection-limited design) are computed once, into a frozen
   :class:`~sloshshaper.report.sections.SharedDesigns` — only those the requested sections need,
   each when the first section that needs it runs (the sections run in :data:`_ORDER`, which
   feeds the render worker early; each design depends on the rig and the settings only);
2. every requested section computes its values from the rig, the settings and those designs,
   then words them; a section never writes into shared state, so a subset of the sections gives
   the same numbers for them as the full report;
3. the summary table and the highlights are worded from what the sections returned.

A section left out by ``sections`` is marked "unavailable" (skipped) and shows no numbers; a
section that raises, or whose shared design raised, is marked "failed" with the message. No
number is ever made up in their place.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import os
import sys
import time
from collections.abc import Callable, Collection, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from sloshshaper import __version__
from sloshshaper.report.data import ReportData, Section
from sloshshaper.report.render import drain, rendering, resolve
from sloshshaper.report.sections import (
    SECTIONS,
    Prose,
    SectionInput,
    SectionSpec,
    SharedDesigns,
    SummaryRow,
    compute_shared,
)
from sloshshaper.report.sections.executive import UNITS
from sloshshaper.report.sections.inputs import SHARED_NAMES
from sloshshaper.report.sections.s3_zv import ZVValues
from sloshshaper.report.sections.s6_pareto import ParetoValues
from sloshshaper.report.sections.summary import HeadFacts, highlights, summary_table_and_figures
from sloshshaper.report.sections.thesis import is_thesis_lab
from sloshshaper.report.settings import ReportSettings

if TYPE_CHECKING:
    from sloshshaper.rig import Rig

__all__ = ["ReportSettings", "build_report"]

DEBUG_ENV = "SLOSHSHAPER_REPORT_DEBUG"  # set it to let a failing section raise
#: the order the sections are computed in (each is shown in its place; 0: the executive summary):
#: a shared design is computed when the first section that needs it runs, so the render worker
#: gets the figures of sections 1, 2 and 0 (which needs no shared design) before the ZV and DL
#: designs are done, the GIF (section 8, its longest job, needing only those two) right after
#: them, and the last section computed leaves it little to draw after the computing ends
_ORDER = (1, 2, 0, 8, 3, 5, 4, 6, 7)


def _run_section(
    spec: SectionSpec, inp: SectionInput, requested: Collection[int] | None, debug: bool
) -> tuple[dict[str, Any], Any]:
    """The section's fields (its figures, animation and values may still be pending in the render
    worker: :func:`_finish` makes the Section) and its computed values (None unless computed)."""
    t0 = time.perf_counter()
    status, notes, values, prose = "ok", (), None, None
    failed = [inp.shared.failures[n] for n in SHARED_NAMES if n in spec.needs and n in inp.shared.failures]
    if requested is not None and spec.number not in requested:
        status, notes = "unavailable", ("skipped in this run (not among the requested sections)",)
    elif spec.key == "animation" and not inp.settings.animation:
        status, notes = "unavailable", ("left out by --quick: the full report (without --quick) animates "
                                        "the free surface",)
    elif failed:
        status, notes = "error", (failed[0],)
    else:
        try:
            values = spec.compute(inp)
            prose = spec.prose(values, inp)
        except Exception as exc:  # a failing section must not take the report down with it
            if debug:
                raise
            status, notes, values = "error", (f"{type(exc).__name__}: {exc}",), None
    fields = {"number": spec.number, "key": spec.key, "title": spec.title, "status": status, "notes": notes,
              "elapsed_s": time.perf_counter() - t0, **({} if prose is None else _section_fields(prose))}
    return fields, values


def _section_fields(prose: Prose) -> dict[str, Any]:
    return {
        "paragraphs": prose.paragraphs,
        "values": prose.values,
        "figures": prose.figures,
        "tables": prose.tables,
        "curves": prose.curves,
        "gif": prose.gif,
        "gif_caption": prose.gif_caption,
    }


def _finish(fields: dict[str, Any], debug: bool) -> Section:
    """The Section of ``fields`` once the render worker's figures, animation and values are in."""
    try:
        done = {**fields, "figures": tuple(resolve(f) for f in fields.get("figures", ())),
                "gif": resolve(fields.get("gif")),
                "values": {k: resolve(v) for k, v in fields.get("values", {}).items()}}
        return Section(**done)
    except Exception as exc:  # a figure that failed fails its section, as when drawn in the section
        if debug:
            raise
        keep = ("number", "key", "title", "elapsed_s")
        notes = (f"{type(exc).__name__}: {exc}",)
        return Section(**{k: fields[k] for k in keep}, status="error", notes=notes)


def _executive(
    rig: Rig, st: ReportSettings, requested: Collection[int] | None, say: Callable[[str], None], debug: bool
) -> tuple[dict[str, Any], dict[str, str]]:
    """The executive summary's fields (section 0, as :func:`_run_section`) and its files."""
    from sloshshaper.report.sections.executive import executive_summary

    t0 = time.perf_counter()
    fields: dict[str, Any] = {"number": 0, "key": "executive", "title": "Executive summary"}
    files: dict[str, str] = {}
    if requested is not None and 0 not in requested:
        notes = ("skipped in this run (not among the requested sections)",)
        return {**fields, "status": "unavailable", "notes": notes}, {}
    try:
        prose, files = executive_summary(rig, st, progress=say)
        fields.update(_section_fields(prose), status="ok", notes=())
    except Exception as exc:  # the summary must not take the report down with it
        if debug:
            raise
        fields.update(status="error", notes=(f"{type(exc).__name__}: {exc}",))
    fields["elapsed_s"] = time.perf_counter() - t0
    notes = fields["notes"]
    say(f"section 0 (executive): {fields['status']} in {fields['elapsed_s']:.1f} s"
        + (f" — {notes[0]}" if notes else ""))
    return fields, files


def _with_shared(
    shared: SharedDesigns, spec: SectionSpec, rig: Rig, st: ReportSettings,
    requested: Collection[int] | None, say: Callable[[str], None], debug: bool,
) -> SharedDesigns:
    """``shared`` with the designs ``spec`` needs that are not computed yet (none when it does not run).

    Each design is computed once, from the rig and the settings only, whichever section asks first,
    so a section shows the same numbers in any subset and order of sections."""
    runs = (requested is None or spec.number in requested) and (st.animation or spec.key != "animation")
    missing = [n for n in SHARED_NAMES if runs and n in spec.needs
               and getattr(shared, n) is None and n not in shared.failures]
    if not missing:
        return shared
    t0 = time.perf_counter()
    more = compute_shared(rig, st, missing, progress=say, debug=debug)
    say(f"shared designs ({', '.join(missing)}): {time.perf_counter() - t0:.1f} s")
    new = {n: getattr(more, n) for n in missing if getattr(more, n) is not None}
    return dataclasses.replace(shared, **new, failures={**shared.failures, **more.failures})


def _summary_rows(computed: Mapping[int, Any]) -> tuple[SummaryRow, ...]:
    """Every section's summary rows in section order (the first row of a name wins)."""
    rows: dict[str, SummaryRow] = {}
    for number in sorted(computed):
        for row in computed[number].summary:
            rows.setdefault(row.name, row)
    return tuple(rows.values())


def _head_facts(inp: SectionInput, computed: Mapping[int, Any]) -> HeadFacts:
    zv, pareto = computed.get(3), computed.get(6)
    fastest = pareto.fastest_feasible_s() if isinstance(pareto, ParetoValues) else None
    return HeadFacts(
        fill_m=inp.fill_m,
        max_fill_m=inp.max_fill_m,
        dl_peak_limit_m=inp.settings.dl_peak_limit_m,
        unshaped_worst_mm=zv.unshaped_worst_mm if isinstance(zv, ZVValues) else None,
        pareto_size=None if fastest is None else len(pareto.front),
        pareto_fastest_s=fastest,
    )


def _meta(rig: Rig, st: ReportSettings, source: str, command: str) -> dict[str, Any]:
    return {
        "rig": rig.name,
        "source": source,
        "mode": st.mode,
        "version": __version__,
        "created_utc": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "python": sys.version.split()[0],
        "units": UNITS,
        "command": command or "sloshshaper report" + (" --quick" if st.mode == "quick" else ""),
    }


def build_report(
    rig: Rig,
    *,
    settings: ReportSettings | None = None,
    source: str = "preset thesis-lab",
    progress: Callable[[str], None] | None = None,
    sections: Sequence[int] | None = None,
    command: str = "",
) -> ReportData:
    """Run the whole pipeline on ``rig`` and return the report's data.

    Parameters
    ----------
    rig : Rig
        The rig to report on (``sloshshaper.rig.preset("thesis-lab")`` by default in the CLI).
    settings : ReportSettings, optional
        ``ReportSettings.full()`` (default) or ``ReportSettings.quick()``.
    source : str
        Where the rig came from, shown in the header.
    progress : callable, optional
        Called with one line per step (the CLI prints them on stderr).
    sections : sequence of int, optional
        Compute only these sections (the others are listed as skipped; 0 is the executive
        summary); default all. A section shows the same numbers whichever other sections are
        computed.
    command : str
        The command line that reproduces the report, shown in its header.

    Returns
    -------
    ReportData
        Frozen; render it with :func:`~sloshshaper.report.render_html` and write it with
        :func:`~sloshshaper.report.write_report`.

    Examples
    --------
    >>> from sloshshaper.rig import preset                                         # doctest: +SKIP
    >>> from sloshshaper.report import ReportSettings, build_report, render_html, write_report
    >>> data = build_report(preset("thesis-lab"), settings=ReportSettings.quick())  # doctest: +SKIP
    >>> write_report(data, render_html(data), "out")                               # doctest: +SKIP
    PosixPath('out/report.html')
    """
    from sloshshaper.io.config import rig_to_toml

    st = settings or ReportSettings.full()
    say = progress or (lambda _msg: None)
    debug = bool(os.environ.get(DEBUG_ENV))
    t_start = time.perf_counter()
    requested = None if sections is None else frozenset(sections)
    with rendering():  # figures and the animation are drawn in a worker meanwhile (report/render.py)
        shared = SharedDesigns()
        fields: dict[int, dict[str, Any]] = {}
        computed: dict[int, Any] = {}
        by_number = {spec.number: spec for spec in SECTIONS}
        for number in _ORDER:
            if number == 0:
                executive, files = _executive(rig, st, requested, say, debug)
                continue
            spec = by_number[number]
            shared = _with_shared(shared, spec, rig, st, requested, say, debug)
            inp = SectionInput(rig=rig, settings=st, is_thesis_lab=is_thesis_lab(rig), shared=shared,
                               progress=say)
            fields[spec.number], values = _run_section(spec, inp, requested, debug)
            if values is not None:
                computed[spec.number] = values
            notes = fields[spec.number]["notes"]
            say(
                f"section {spec.number} ({spec.key}): {fields[spec.number]['status']} in "
                f"{fields[spec.number]['elapsed_s']:.1f} s" + (f" — {notes[0]}" if notes else "")
            )
        inp = SectionInput(rig=rig, settings=st, is_thesis_lab=is_thesis_lab(rig), shared=shared,
                           progress=say)
        rows = _summary_rows(computed)
        summary, sfigs = summary_table_and_figures(rows, fill_m=inp.fill_m, figure_dpi=st.figure_dpi)
        lines, values = highlights(rows, _head_facts(inp, computed))
        t0 = time.perf_counter()
        drain()  # nothing left to compute: this process draws what the worker has not started
        out = tuple(_finish(fields[spec.number], debug) for spec in SECTIONS)
        executive_section = _finish(executive, debug)
        sfigs = tuple(resolve(f) for f in sfigs)
        say(f"figures and animation (render worker): waited {time.perf_counter() - t0:.1f} s")
    return ReportData(
        title="Input shapers for liquid slosh — report",
        meta=_meta(rig, st, source, command),
        settings=st.to_dict(),
        summary=summary,
        summary_figures=sfigs,
        highlights=lines,
        highlight_values=values,
        attachments={"rig.toml": rig_to_toml(rig), **files},
        sections=out,
        executive=executive_section,
        elapsed_s=time.perf_counter() - t_start,
    )
