"""The report's head: the summary table and figure of every move, and the highlights.

Both are worded from what the computed sections returned (their summary rows and a few facts),
never from state the sections left behind.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sloshshaper.report.data import Figure, Table
from sloshshaper.report.sections.common import NAME_DL, NAME_LINEAR, NAME_UNSHAPED, SummaryRow

__all__ = ["HeadFacts", "highlights", "summary_table_and_figures"]


@dataclass(frozen=True)
class HeadFacts:
    """What the highlights need beyond the summary rows (None when its section did not run).

    Parameters
    ----------
    fill_m, max_fill_m : float
        The rig's fill and the largest fill the sweeps use, m.
    dl_peak_limit_m : float
        The deflection limit, m.
    unshaped_worst_mm : float or None
        Worst unshaped residual over half to full fill, mm (section 3).
    pareto_size : int or None
        Members of a feasible Pareto front (section 6).
    pareto_fastest_s : float or None
        Smallest settling-time increase on it, s.
    """

    fill_m: float
    max_fill_m: float
    dl_peak_limit_m: float
    unshaped_worst_mm: float | None = None
    pareto_size: int | None = None
    pareto_fastest_s: float | None = None


def highlights(rows: Sequence[SummaryRow], facts: HeadFacts) -> tuple[tuple[str, ...], dict[str, Any]]:
    """A few plain sentences for the reader in a hurry, from the summary rows (every number traced).

    Parameters
    ----------
    rows : sequence of SummaryRow
        Every move of the computed sections.
    facts : HeadFacts
        What else the sentences cite.

    Returns
    -------
    sentences : tuple of str
        With ``{key:spec}`` placeholders.
    values : dict
        The values they refer to.
    """
    by_name = {r.name: r for r in rows}
    un = by_name.get(NAME_UNSHAPED)
    if un is None:
        return (), {}
    out: list[str] = []
    v: dict[str, Any] = {
        "un_res_mm": un.residual_mm,
        "un_peak_mm": un.peak_mm,
        "un_ts_s": un.settling_time_s,
        "fill_mm": facts.fill_m * 1e3,
        "freeboard_mm": (facts.max_fill_m / 0.95 - facts.fill_m) * 1e3,
    }
    out.append(
        "Unshaped, the move settles in {un_ts_s:.2f} s and leaves {un_res_mm:.2f} mm of slosh at the "
        "wall; the surface peaks at {un_peak_mm:.1f} mm against {freeboard_mm:.0f} mm of freeboard "
        "({fill_mm:.3g} mm fill)."
    )
    if NAME_LINEAR in by_name:
        v["lin_pct"] = by_name[NAME_LINEAR].percent
        if abs(v["lin_pct"] - 100.0) <= 5.0:
            out.append(
                "The textbook ZV shaper does nothing on this rig ({lin_pct:.0f} % of the unshaped "
                "slosh): the saturated motor cannot follow it (section two)."
            )
        else:
            out.append("The textbook ZV shaper leaves {lin_pct:.0f} % of the unshaped slosh (section two).")
    shaped = [r for r in by_name.values() if r.name not in (NAME_UNSHAPED, NAME_LINEAR)]
    if shaped:
        best = min(shaped, key=lambda r: r.residual_mm)
        v.update(
            best_name=best.name,
            best_res_mm=best.residual_mm,
            best_pct=best.percent,
            best_added_s=best.added_s,
        )
        out.append(
            "Lowest residual at this fill: {best_name}, {best_res_mm:.2f} mm ({best_pct:.0f} % of "
            "unshaped) for {best_added_s:+.2f} s of move time."
        )
    robust = [r for r in shaped if r.worst_mm is not None]
    if robust and facts.unshaped_worst_mm is not None:
        rb = min(robust, key=lambda r: r.worst_mm if r.worst_mm is not None else float("inf"))
        v.update(rob_name=rb.name, rob_worst_mm=rb.worst_mm, un_worst_mm=facts.unshaped_worst_mm)
        out.append(
            "Most robust when the tank is half to fully filled: {rob_name}, worst residual "
            "{rob_worst_mm:.2f} mm (unshaped: up to {un_worst_mm:.2f} mm)."
        )
    if NAME_DL in by_name:
        out += _spill_guard(by_name[NAME_DL], facts, v)
    return tuple(out), v


def _spill_guard(d: SummaryRow, facts: HeadFacts, v: dict[str, Any]) -> list[str]:
    lim_mm = facts.dl_peak_limit_m * 1e3
    v.update(dl_peak_mm=d.peak_mm, dl_limit_mm=lim_mm, dl_res_mm=d.residual_mm, dl_added_s=d.added_s)
    if d.peak_mm <= lim_mm * (1 + 1e-9):
        return [
            "Spill guard: the deflection-limited shaper keeps the peak at {dl_peak_mm:.1f} mm (limit "
            "{dl_limit_mm:.0f} mm) with {dl_res_mm:.2f} mm residual, for {dl_added_s:+.2f} s."
        ]
    out = [
        "Spill guard: in this run the deflection-limited design did not meet its limit — peak "
        "{dl_peak_mm:.1f} mm against {dl_limit_mm:.0f} mm (section five says what it reached)."
    ]
    if facts.pareto_size is not None and facts.pareto_fastest_s is not None:
        v.update(pf_n=facts.pareto_size, pf_fastest_s=facts.pareto_fastest_s)
        out.append(
            "The Pareto search (section six) did find {pf_n} designs within the limit; the "
            "fastest adds {pf_fastest_s:+.2f} s to the move."
        )
    return out


def summary_table_and_figures(
    rows: Sequence[SummaryRow], *, fill_m: float, figure_dpi: int
) -> tuple[Table | None, tuple[Any, ...]]:
    """The summary table of every move at the rig's fill and its bar figure.

    Parameters
    ----------
    rows : sequence of SummaryRow
        Every move of the computed sections.
    fill_m : float
        The rig's fill, m (in the figure's title).
    figure_dpi : int
        Resolution of the PNG.

    Returns
    -------
    table : Table or None
        None when there are no rows.
    figures : tuple of Pending
        The bar figure, drawn by the render worker (:mod:`sloshshaper.report.render`; empty when
        there are no rows).
    """
    if not rows:
        return None, ()
    table_rows = [
        (
            r.name,
            r.impulses,
            r.residual_mm,
            r.percent,
            r.peak_mm,
            r.settling_time_s,
            r.added_s,
            r.worst_mm,
            r.note or "—",
        )
        for r in rows
    ]
    table = Table(
        "summary",
        "Every move at the rig's fill — residual slosh after the cart settles, the peak "
        "during the move, and what the shaper costs in move time",
        (
            "move",
            "impulses",
            "residual [mm]",
            "of unshaped [%]",
            "peak slosh [mm]",
            "settling time [s]",
            "added time [s]",
            "worst residual, half to full fill [mm]",
            "note",
        ),
        tuple(table_rows),
        ("", "d", ".2f", ".0f", ".1f", ".2f", "+.2f", ".2f", ""),
    )
    from sloshshaper.report.render import Plot, png_of, submit

    caption = ("Residual slosh, peak slosh and settling time of every move at the "
               "rig's fill (colours: unshaped gray, ZV blue, ZVD orange, DL green).")
    plot = Plot("report:summary_plot", [r.to_dict() for r in rows],
                title=f"Moves at {fill_m * 1e3:.3g} mm fill")
    return table, (submit(png_of, plot, figure_dpi).map(lambda png: Figure("summary", caption, png)),)
