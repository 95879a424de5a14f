"""Section 6: the Pareto front of residual, move time and robustness (NSGA-II; beyond the thesis)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import Prose, ProseWriter, SectionSpec, SummaryRow

if TYPE_CHECKING:
    from sloshshaper.design.drivers import ParetoFront
    from sloshshaper.design.result import DesignResult
    from sloshshaper.report.sections.inputs import SectionInput

__all__ = ["SECTION", "ParetoValues", "compute", "prose"]


@dataclass(frozen=True)
class ParetoValues:
    """The NSGA-II design and its front.

    Parameters
    ----------
    design : DesignResult
        The NSGA-II design (the member with the lowest weighted objective).
    front : ParetoFront
        Its front.
    summary : tuple of SummaryRow
        None.
    """

    design: DesignResult
    front: ParetoFront
    summary: tuple[SummaryRow, ...] = ()

    def fastest_feasible_s(self) -> float | None:
        """Smallest settling-time increase on a feasible, non-empty front (None otherwise), s.

        Returns
        -------
        float or None
            ``min F[:, "settling_increase_s"]`` of the front, s; None when the front is
            empty or infeasible.
        """
        front = self.front
        if not (front.feasible and len(front)):
            return None
        names = list(front.names)
        return float(np.min(np.asarray(front.F)[:, names.index("settling_increase_s")]))


def compute(inp: SectionInput) -> ParetoValues:
    """NSGA-II over three-impulse DL shapers, half to full fill, the peak limit as a constraint.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (no shared design).

    Returns
    -------
    ParetoValues
        Frozen; worded by :func:`prose`.
    """
    st = inp.settings
    h = inp.fill_m
    r = inp.design(
        "pareto",
        "dl",
        method="nsga2",
        peak_limit_m=st.dl_peak_limit_m,
        pop_size=st.nsga2_population,
        generations=st.nsga2_generations,
        fill_range_m=(0.5 * h, h),
        band_points=st.pareto_band_points,
    )
    return ParetoValues(design=r, front=r.pareto)


def _members_table(front: ParetoFront, s: ProseWriter) -> None:
    names = list(front.names)
    F = np.asarray(front.F)
    order = np.argsort(F[:, names.index("settling_increase_s")])
    pick = np.unique(np.round(np.linspace(0, len(order) - 1, min(6, len(order)))).astype(int))
    rows = []
    for k in pick:
        i = int(order[k])
        row = F[i]
        rows.append(
            (
                float(row[names.index("settling_increase_s")]),
                float(row[names.index("residual_slosh_m")] * 1e3),
                float(row[names.index("worst_residual_m")] * 1e3) if "worst_residual_m" in names else None,
                float(front.peak_slosh_m[i] * 1e3),
            )
        )
    s.table(
        "pareto-members",
        "Members of the front, from the fastest to the slowest",
        (
            "added settling time [s]",
            "residual at design fill [mm]",
            "worst residual, half to full fill [mm]",
            "peak slosh [mm]",
        ),
        rows,
        (".2f", ".2f", ".2f", ".1f"),
    )


def prose(v: ParetoValues, inp: SectionInput) -> Prose:
    """The search, the front figure, its data and a few members.

    Parameters
    ----------
    v : ParetoValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """
    st, r, front = inp.settings, v.design, v.front
    s = ProseWriter(st.figure_dpi, st.figures)
    s.p(
        "NSGA-II (pymoo; population {pop}, {gens} generations) searches three-impulse shapers for the "
        "trade-off "
        + ("the weighted sums of the thesis hide" if inp.is_thesis_lab else "a weighted sum hides")
        + ": residual slosh at the design fill, settling-time "
        "increase and worst residual over half to full fill ({band_points} fills), with the {lim_mm:.0f} mm "
        "peak limit as a hard constraint. {n_front} designs are on the front ({moves} simulated moves, "
        "{elapsed_s:.1f} s); "
        "feasible designs found: {feasible}.",
        pop=st.nsga2_population,
        gens=st.nsga2_generations,
        lim_mm=st.dl_peak_limit_m * 1e3,
        band_points=st.pareto_band_points,
        n_front=len(front),
        moves=int(r.evaluations),
        elapsed_s=float(r.elapsed_s),
        feasible=bool(front.feasible),
    )
    chosen = (
        float(r.settling_increase_s),
        float(r.metrics["residual_slosh_m"]),
        float(r.metrics["peak_slosh_m"]),
    )
    s.fig(
        "pareto-front",
        Plot(front.plot, chosen=chosen),
        "Pareto front: residual vs settling-time increase (colour: worst residual over the fills) and the "
        "peak slosh of each member against the limit. The star is the member with the lowest weighted "
        "objective.",
        wide=True,
    )
    rows_d = front.to_rows(r.variable_names)
    header = list(rows_d[0].keys()) if rows_d else list(front.names)
    s.curve("pareto_front", header, [list(d.values()) for d in rows_d])
    _members_table(front, s)
    return s.done()


SECTION = SectionSpec(
    number=6,
    key="pareto",
    title="Pareto front: residual vs move time vs robustness",
    needs=frozenset(),
    compute=compute,
    prose=prose,
)
