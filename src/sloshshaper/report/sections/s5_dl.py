"""Section 5: the deflection-limited shaper — no spill (thesis §4.5, Fig. 4-19)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import (
    NAME_DL,
    NAME_UNSHAPED,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
    cite,
    impulses_text,
    merged_note,
    run_summary_row,
    series_rows,
    terms_table,
    weight,
)
from sloshshaper.report.sections.thesis import THESIS

if TYPE_CHECKING:
    from sloshshaper.report.sections.inputs import DeflectionLimitedDesign, SectionInput
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = ["SECTION", "DLValues", "compute", "prose"]


@dataclass(frozen=True)
class DLValues:
    """The DL design (shared), its move against the unshaped one and whether it met the limit.

    Parameters
    ----------
    design : DeflectionLimitedDesign
        The shared DL design.
    shaper : Shaper
        Its shaper.
    unshaped, run : SimResult
        The unshaped and the DL moves.
    limit_met : bool
        Whether the DL move's peak slosh is within the limit.
    summary : tuple of SummaryRow
        The DL move, with its worst residual over half to full fill.
    """

    design: DeflectionLimitedDesign
    shaper: Shaper
    unshaped: SimResult
    run: SimResult
    limit_met: bool
    summary: tuple[SummaryRow, ...]


def compute(inp: SectionInput) -> DLValues:
    """The DL move and its worst residual over half to full fill (the fills of the ZV sweep).

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``unshaped``, ``dl``).

    Returns
    -------
    DLValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.robustness import robustness

    d = inp.shared.dl_design
    dl = d.shaper
    un = inp.shared.unshaped_run
    dr = inp.simulate(dl)
    rc = robustness(
        inp.rig,
        {NAME_DL: dl},
        normalized_fills=inp.normalized_fills(inp.fill_m),
        design_fill_m=inp.fill_m,
        duration_s=inp.settings.duration_s,
    )
    worst = rc.worst_residual_m(NAME_DL, 0.5, 1.0)
    return DLValues(
        design=d,
        shaper=dl,
        unshaped=un,
        run=dr,
        limit_met=bool(dr.peak_slosh_m <= inp.settings.dl_peak_limit_m * (1 + 1e-9)),
        summary=(run_summary_row(NAME_DL, dr, un, dl, worst_m=worst),),
    )


def _paragraphs(v: DLValues, inp: SectionInput, s: ProseWriter) -> None:
    st, r, retry, dl, un, dr = inp.settings, v.design.result, v.design.retry, v.shaper, v.unshaped, v.run
    s.p(
        "A deflection-limiting shaper ([[§4.5]]) keeps the peak slosh over the whole move and every surface "
        "node under a limit — here {lim_mm:.0f} mm, against the {peak_un_mm:.1f} mm of the unshaped move — "
        "so the liquid cannot spill, with the weights {w1:.3g}, {w2:.3g}, {w3:.3g}, {w4:.3g} of [[eq. 4-4]] "
        "and the limit as a penalty (GA, population {pop}, {gens} generations).",
        lim_mm=st.dl_peak_limit_m * 1e3,
        peak_un_mm=float(un.peak_slosh_m) * 1e3,
        w1=weight(r, 0),
        w2=weight(r, 1),
        w3=weight(r, 2),
        w4=weight(r, 3),
        pop=st.ga_population,
        gens=st.ga_generations,
    )
    if retry is not None:
        s.p(
            "The three-impulse design missed the limit (peak {p3_mm:.1f} mm over the optimizer's fills), so "
            "a five-impulse design was run too (peak {p5_mm:.1f} mm, limit met: {p5_ok}); the one with the "
            "lower peak, with {n_imp} impulses, is shown.",
            p3_mm=max(m["peak_slosh_m"] for m in retry[0].metrics_by_height) * 1e3,
            p5_mm=max(m["peak_slosh_m"] for m in retry[1].metrics_by_height) * 1e3,
            p5_ok=bool(retry[1].feasible),
            n_imp=len(dl),
        )
    s.p(
        "Result (amplitude at time): {impulses}"
        + merged_note(dl, v.design.designed_impulses)
        + ". Peak slosh "
        "{peak_mm:.1f} mm (limit met: {met}), residual {res_mm:.2f} mm against {res_un_mm:.2f} mm unshaped, "
        "settling time {ts:.2f} s (+{dts:.2f} s). The designer counts it feasible: {feasible}.",
        impulses=impulses_text(dl),
        amplitudes=dl.amplitudes.tolist(),
        times_s=dl.times_s.tolist(),
        peak_mm=float(dr.peak_slosh_m) * 1e3,
        met=v.limit_met,
        res_mm=float(dr.residual_slosh_m) * 1e3,
        res_un_mm=float(un.residual_slosh_m) * 1e3,
        ts=float(dr.settling_time_s),
        dts=float(dr.settling_time_s) - float(un.settling_time_s),
        feasible=bool(r.feasible),  # its own message words the limit in cm; the report keeps to mm
    )


def prose(v: DLValues, inp: SectionInput) -> Prose:
    """The DL design, its result and terms, the thesis's measurement and Fig. 4-19.

    Parameters
    ----------
    v : DLValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """

    s = ProseWriter(inp.settings.figure_dpi, inp.settings.figures)
    _paragraphs(v, inp, s)
    terms_table(
        s,
        "dl-terms",
        "Objective of the DL design broken into its terms ([[eq. 4-4]] and the peak penalty)",
        v.design.result,
    )
    if inp.is_thesis_lab:
        m = [10.0 * x for x in THESIS["dl_measured_cm"]]  # cm in the thesis, mm here
        s.p(
            "The thesis measured (float sensor, [[Fig. 4-19]]) an unshaped peak of {th_pk_un:.2g} mm and "
            "residual of {th_res_un:.2g} mm, and with its DL shaper {th_pk_dl:.2g} mm and "
            "{th_res_dl:.2g} mm, "
            "for {th_dt:.2f} s more rise time.",
            th_pk_un=m[0],
            th_res_un=m[1],
            th_pk_dl=m[2],
            th_res_dl=m[3],
            th_dt=THESIS["dl_rise_increase_s"],
        )
    moves = {NAME_UNSHAPED: v.unshaped, NAME_DL: v.run}
    s.fig(
        "fig-4-19-dl-move",
        Plot(
            "report:moves_plot", moves,
            title="Deflection-limited shaper", peak_limit_m=inp.settings.dl_peak_limit_m
        ),
        "The DL move against the unshaped one with the peak limit dashed"
        + cite(inp.is_thesis_lab, "[[Fig. 4-19]]")
        + "; the wall "
        "node is drawn, the limit applies to every surface node.",
    )
    s.curve("moves_dl", *series_rows(moves))
    return s.done()


SECTION = SectionSpec(
    number=5,
    key="dl",
    title="Deflection-limited shaper: no spill",
    needs=frozenset({"unshaped", "dl"}),
    compute=compute,
    prose=prose,
)
