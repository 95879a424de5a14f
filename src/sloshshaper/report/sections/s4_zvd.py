"""Section 4: the ZVD shaper by genetic algorithm — robustness to the fill (thesis §4.4, Fig. 4-12).

With a table in the form of thesis table 4-1 and the moves at the design fill (Fig. 4-18).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import (
    NAME_UNSHAPED,
    NAME_ZV,
    NAME_ZVD,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
    cite,
    impulses_text,
    merged_note,
    series_rows,
    summary_row,
    terms_table,
    weight,
)
from sloshshaper.report.sections.thesis import THESIS

if TYPE_CHECKING:
    from sloshshaper.analysis.robustness import RobustnessCurve
    from sloshshaper.design.result import DesignResult
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = ["SECTION", "ZVDValues", "compute", "prose"]


@dataclass(frozen=True)
class ZVDValues:
    """The GA ZVD and the ZV at its design fill, their fill sweep, table 4-1 and the moves there.

    Parameters
    ----------
    design_fill_m : float
        The design fill, m (above the rig's).
    design : DesignResult
        The GA design.
    shaper, zv_shaper : Shaper
        The ZVD and the ZV enumerated at the same fill.
    robustness : RobustnessCurve
        Both and unshaped over the fill (Fig. 4-12).
    table : RobustnessCurve
        At 0.75, 1 and 1.25 of the rig's fill (table 4-1).
    moves : mapping of str to SimResult
        The moves at the design fill (Fig. 4-18).
    summary : tuple of SummaryRow
        The ZVD at the rig's fill.
    """

    design_fill_m: float
    design: DesignResult
    shaper: Shaper
    zv_shaper: Shaper
    robustness: RobustnessCurve
    table: RobustnessCurve
    moves: Mapping[str, SimResult]
    summary: tuple[SummaryRow, ...]


def compute(inp: SectionInput) -> ZVDValues:
    """Design the ZVD (GA) and the ZV (enumeration) above the rig's fill; sweep and table them.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``unshaped``).

    Returns
    -------
    ZVDValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.robustness import robustness

    st = inp.settings
    h5 = st.design_fill(inp.fill_m, inp.max_fill_m)
    r = inp.design(
        "zvd", "zvd", method="ga", fill_m=h5, pop_size=st.ga_population, generations=st.ga_generations
    )
    zvd = r.shaper.named(NAME_ZVD)
    zv5 = inp.zv_design(h5).shaper.named(NAME_ZV)
    curve = robustness(
        inp.rig,
        {NAME_UNSHAPED: None, NAME_ZV: zv5, NAME_ZVD: zvd},
        normalized_fills=inp.normalized_fills(h5),
        design_fill_m=h5,
        duration_s=st.duration_s,
    )
    # table 4-1 at 0.75, 1.0, 1.25 x the rig's fill (3, 4, 5 cm on the lab rig)
    fills = [round(c * inp.fill_m, 6) for c in (0.75, 1.0, 1.25)]
    fills = [f for f in fills if f < inp.max_fill_m]
    tab = robustness(
        inp.rig,
        {NAME_ZVD: zvd, NAME_ZV: zv5, NAME_UNSHAPED: None},
        fills_m=fills,
        design_fill_m=h5,
        duration_s=st.duration_s,
    )
    rig5 = inp.rig.with_fill(h5)
    moves = {
        NAME_UNSHAPED: inp.simulate(None, rig=rig5),
        NAME_ZV: inp.simulate(zv5, rig=rig5),
        NAME_ZVD: inp.simulate(zvd, rig=rig5),
    }
    j4 = int(np.argmin(np.abs(tab.fills_m - inp.fill_m)))
    row = summary_row(
        NAME_ZVD,
        residual_m=tab.residual(NAME_ZVD)[j4],
        peak_m=tab.peak_slosh_m[tab.index(NAME_ZVD), j4],
        settling_time_s=tab.settling_time_s[tab.index(NAME_ZVD), j4],
        unshaped=inp.shared.unshaped_run,
        shaper=zvd,
        note="designed at a higher fill",
    )
    return ZVDValues(
        design_fill_m=h5,
        design=r,
        shaper=zvd,
        zv_shaper=zv5,
        robustness=curve,
        table=tab,
        moves=MappingProxyType(moves),
        summary=(row,),
    )


def _design_paragraphs(v: ZVDValues, inp: SectionInput, s: ProseWriter) -> None:

    st, r, zvd, zv5 = inp.settings, v.design, v.shaper, v.zv_shaper
    s.p(
        "A genetic algorithm (pymoo, real-coded; population {pop}, {gens} generations, seed {seed}"
        + cite(inp.is_thesis_lab, "used {th_pop} × {th_gen}, [[Appendix B]]", lead="; the thesis ", tail="")
        + ") designs a three-impulse shaper at {h_mm:.3g} mm against "
        "the weighted "
        "objective of [[eq. 4-4]]: residual at the design fill and at three quarters and half of it, "
        "relative "
        "to the unshaped move, plus the relative settling-time increase (weights {w1:.3g}, {w2:.3g}, "
        "{w3:.3g}, "
        "{w4:.3g}). {moves} simulated moves, {elapsed_s:.2f} s.",
        pop=st.ga_population,
        gens=st.ga_generations,
        seed=st.seed,
        h_mm=v.design_fill_m * 1e3,
        w1=weight(r, 0),
        w2=weight(r, 1),
        w3=weight(r, 2),
        w4=weight(r, 3),
        moves=int(r.evaluations),
        elapsed_s=float(r.elapsed_s),
    )
    if inp.is_thesis_lab:
        s.v(th_pop=60, th_gen=20)  # thesis appendix B: 60 x 20
    s.p(
        "Result (amplitude at time): {impulses}" + merged_note(zvd, 3) + "; objective {obj:.3f}. For "
        "comparison the ZV shaper is enumerated at the same fill: {zv_a1:.3f} at once and "
        "{zv_a2:.3f} at {zv_t2:.2f} s.",
        impulses=impulses_text(zvd),
        amplitudes=zvd.amplitudes.tolist(),
        times_s=zvd.times_s.tolist(),
        obj=float(r.objective),
        zv_a1=float(zv5.amplitudes[0]),
        zv_a2=float(zv5.amplitudes[1]),
        zv_t2=float(zv5.times_s[1]),
    )
    terms_table(s, "zvd-terms", "Objective of the ZVD design broken into its terms ([[eq. 4-4]])", r)
    s.fig(
        "appendix-b-ga-convergence",
        Plot("report:ga_convergence_plot", r.history, title="ZVD by GA: convergence"),
        "Convergence of the GA"
        + cite(inp.is_thesis_lab, "[[Appendix B]] figure")
        + ": best objective so far, population best "
        "and mean per generation.",
    )
    s.curve(
        "zvd_ga_history",
        ["generation", "moves", "best_objective", "population_mean"],
        [(h["generation"], h["moves"], h["best_objective"], h["population_mean"]) for h in r.history],
    )


def _robustness(v: ZVDValues, inp: SectionInput, s: ProseWriter) -> None:

    curve = v.robustness
    w_zv, w_zvd = curve.worst_residual_m(NAME_ZV, 0.5, 1.0), curve.worst_residual_m(NAME_ZVD, 0.5, 1.0)
    better = "below" if w_zvd < w_zv else "not below"
    thesis = ""
    if inp.is_thesis_lab:
        thesis = " (thesis [[Fig. 4-12]]: {th_zvd_mm:.3g} mm vs {th_zv_mm:.3g} mm)"
        s.v(th_zvd_mm=THESIS["worst_zvd_mm"], th_zv_mm=THESIS["worst_zv_mm"])
    s.p(
        "Robustness: over half to full design fill the worst residual of the ZVD is {worst_zvd_mm:.2f} mm, "
        + better
        + " the {worst_zv_mm:.2f} mm of the ZV designed at the same fill"
        + thesis
        + ".",
        worst_zvd_mm=w_zvd * 1e3,
        worst_zv_mm=w_zv * 1e3,
    )
    s.fig(
        "fig-4-12-zvd-robustness",
        Plot("analysis:robustness_plot", curve, "absolute", title="ZV, ZVD and unshaped vs fill"),
        "Residual slosh of the ZVD (GA), the ZV (enumeration) and the unshaped move over the fill, all "
        "designed at {h_mm:.3g} mm"
        + cite(inp.is_thesis_lab, "[[Fig. 4-12]]")
        + "; the shaded band is half to full design fill.",
    )
    s.fig(
        "zvd-percent",
        Plot("analysis:robustness_plot", curve, "percent", title="ZV and ZVD relative to unshaped"),
        "The same relative to the unshaped move at each fill.",
    )
    s.curve("robustness_zv_zvd", *curve.to_rows())


def _table_4_1(v: ZVDValues, inp: SectionInput, s: ProseWriter) -> None:
    tab = v.table
    thesis = inp.is_thesis_lab and len(tab.fills_m) == 3  # the thesis's columns only beside its own rig
    rows = []
    for name, key in ((NAME_ZVD, "ZVD"), (NAME_ZV, "ZV"), (NAME_UNSHAPED, "unshaped")):
        for j, f in enumerate(tab.fills_m):
            row = (
                name,
                float(f * 1e3),
                float(tab.residual(name)[j] * 1e3),
                float(tab.percent_of_unshaped(name)[j]),
            )
            # the thesis's table is in cm; shown in mm like every slosh value of the report
            rows.append(row + (tuple(10.0 * x for x in THESIS["table_4_1"][key][j]) if thesis else ()))
    s.table(
        "table-4-1",
        (
            "Residual amplitude at three fills, form of thesis [[table 4-1]]"
            if thesis
            else "Residual amplitude at three fills"
        )
        + " (shapers designed at {h_mm:.3g} mm)",
        ("shaper", "fill [mm]", "residual, this model [mm]", "of unshaped [%]")
        + (("thesis numerical [mm]", "thesis experimental [mm]") if thesis else ()),
        rows,
        ("", ".3g", ".2f", ".0f") + ((".1f", ".1f") if thesis else ()),
    )
    s.curve(
        "table_4_1",
        ["fill_m", *[f"{n}_residual_m" for n in ("zvd", "zv", "unshaped")]],
        np.column_stack(
            [tab.fills_m, tab.residual(NAME_ZVD), tab.residual(NAME_ZV), tab.residual(NAME_UNSHAPED)]
        ),
    )


def prose(v: ZVDValues, inp: SectionInput) -> Prose:
    """The GA design, its convergence, Fig. 4-12, table 4-1 and Fig. 4-18.

    Parameters
    ----------
    v : ZVDValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """

    s = ProseWriter(inp.settings.figure_dpi, inp.settings.figures)
    _design_paragraphs(v, inp, s)
    _robustness(v, inp, s)
    _table_4_1(v, inp, s)
    h5 = v.design_fill_m
    s.fig(
        "fig-4-18-moves-design-fill",
        Plot(
            "report:moves_plot", dict(v.moves),  # a plain dict: a mappingproxy does not pickle
            title=f"Moves at the design fill ({h5 * 1e3:.3g} mm)", show_voltage=False
        ),
        "Unshaped, ZV and ZVD moves at the design fill" + cite(inp.is_thesis_lab, "[[Fig. 4-18]]") + ".",
    )
    s.curve("moves_zvd_design_fill", *series_rows(v.moves))
    return s.done()


SECTION = SectionSpec(
    number=4,
    key="zvd",
    title="ZVD shaper by genetic algorithm: robustness to the fill",
    needs=frozenset({"unshaped"}),
    compute=compute,
    prose=prose,
)
