"""Section 7: closed-form shapers for comparison — sensitivity curves beside simulated robustness.

Thesis Fig. 1-6; the enumerated ZV and the DL design (shared with sections 3 and 5) are shown
beside the closed-form ZV, ZVD, ZVDD and EI shapers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import (
    NAME_DL,
    NAME_ZV,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
    cite,
)
from sloshshaper.report.sections.validity import WARNING_LEAD

if TYPE_CHECKING:
    from sloshshaper.analysis.robustness import RobustnessCurve
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.shapers.residual import SensitivityCurve
    from sloshshaper.shapers.shaper import Shaper

__all__ = ["SECTION", "ClosedFormValues", "compute", "prose"]

#: The closed-form families shown, by the name the report gives them.
FAMILIES = {
    "ZV (closed-form)": "zv",
    "ZVD (closed-form)": "zvd",
    "ZVDD (closed-form)": "zvdd",
    "EI (closed-form)": "ei",
}


@dataclass(frozen=True)
class ClosedFormValues:
    """Closed-form shapers, their sensitivity curves, the fill sweep and the linear prediction.

    Parameters
    ----------
    f1_hz, zeta1 : float
        The design point: first mode, Hz, and its damping ratio.
    dt_s : float
        The controller's time grid, s.
    closed : mapping of str to Shaper
        The closed-form shapers.
    shapers : mapping of str to Shaper
        Those and the shared ZV and DL shapers.
    sensitivity : tuple of SensitivityCurve
        Linear theory of the closed-form shapers.
    robustness : RobustnessCurve
        Every shaper over the fill.
    predicted : mapping of str to numpy.ndarray
        Linear prediction V(f_1(h)) at each fill.
    summary : tuple of SummaryRow
        The closed-form ZVD, ZVDD and EI.
    """

    f1_hz: float
    zeta1: float
    dt_s: float
    closed: Mapping[str, Shaper]
    shapers: Mapping[str, Shaper]
    sensitivity: tuple[SensitivityCurve, ...]
    robustness: RobustnessCurve
    predicted: Mapping[str, np.ndarray]
    summary: tuple[SummaryRow, ...]

    @property
    def design_index(self) -> int:
        """Index of the design fill in the sweep."""
        return int(np.argmin(np.abs(self.robustness.normalized_fill - 1.0)))


def _closed_form_rows(closed: Mapping[str, Shaper], curve: RobustnessCurve, j: int) -> tuple[SummaryRow, ...]:
    rows = []
    for n, sh in closed.items():
        if n.startswith("ZVD") or n.startswith("EI"):
            rows.append(
                SummaryRow(
                    name=n,
                    impulses=len(sh),
                    residual_mm=1e3 * curve.residual(n)[j],
                    percent=float(curve.percent_of_unshaped(n)[j]),
                    peak_mm=1e3 * curve.peak_slosh_m[curve.index(n), j],
                    settling_time_s=float(curve.settling_time_s[curve.index(n), j]),
                    added_s=float(
                        curve.settling_time_s[curve.index(n), j] - curve.unshaped_settling_time_s[j]
                    ),
                    worst_mm=1e3 * curve.worst_residual_m(n, 0.5, 1.0),
                    note="closed-form",
                )
            )
    return tuple(rows)


def compute(inp: SectionInput) -> ClosedFormValues:
    """Closed-form shapers on the controller grid, their sensitivity, the sweep and V(f_1(h)).

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``first_mode``, ``zv``, ``dl``).

    Returns
    -------
    ClosedFormValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.robustness import robustness
    from sloshshaper.shapers import get_family, residual_vibration, sensitivity_curve

    f1, z1 = inp.shared.first_mode_hz, inp.shared.first_mode_damping
    dt = float(inp.rig.command.time_resolution_s)
    closed = {name: get_family(k)(f1, z1).digitized(dt).named(name) for name, k in FAMILIES.items()}
    sens = tuple(
        sensitivity_curve(sh, f1, z1, ratio_range=(0.5, 1.5), points=401, label=name.split(" ")[0].lower())
        for name, sh in closed.items()
    )
    shapers = {**closed, NAME_ZV: inp.shared.zv_shaper, NAME_DL: inp.shared.dl_design.shaper}
    curve = robustness(
        inp.rig,
        shapers,
        normalized_fills=inp.normalized_fills(inp.fill_m),
        duration_s=inp.settings.duration_s,
    )
    # linear prediction: V(f_1(h)) of each shaper at the model's first frequency at each fill
    modes_z = [
        float(np.asarray(inp.rig.with_fill(float(h)).modes().damping_ratios)[0]) for h in curve.fills_m
    ]
    pred = {
        n: np.array(
            [
                float(residual_vibration(sh, f, z))
                for f, z in zip(curve.natural_frequency_hz, modes_z, strict=True)
            ]
        )
        for n, sh in shapers.items()
    }
    j = int(np.argmin(np.abs(curve.normalized_fill - 1.0)))
    return ClosedFormValues(
        f1_hz=f1,
        zeta1=z1,
        dt_s=dt,
        closed=MappingProxyType(closed),
        shapers=MappingProxyType(shapers),
        sensitivity=sens,
        robustness=curve,
        predicted=MappingProxyType(pred),
        summary=_closed_form_rows(closed, curve, j),
    )


def _comparison_table(v: ClosedFormValues, inp: SectionInput, s: ProseWriter) -> None:
    from sloshshaper.simulate.validity import OUT_OF_RANGE, linear_validity

    curve, pred, j = v.robustness, v.predicted, v.design_index
    band = (curve.normalized_fill >= 0.5 - 1e-9) & (curve.normalized_fill <= 1.0 + 1e-9)
    wall = float(inp.rig.tank.wall_height_m)
    fills = np.asarray(curve.fills_m, dtype=float)

    def verdicts(n: str) -> list[Any]:
        i = curve.index(n)
        elev = curve.residual_slosh_m[i]  # the cells show residuals: each is judged on its own elevation
        return [
            linear_validity(abs(float(e)), float(h), wall - float(h))
            for e, h in zip(elev, fills, strict=True)
        ]

    rows, bad = [], []
    for n, sh in v.shapers.items():
        ok = verdicts(n)
        in_band = [x for x, b in zip(ok, band, strict=True) if b]
        worst = float(np.max(curve.percent_of_unshaped(n)[band]))
        rows.append(
            (
                n,
                len(sh),
                float(sh.duration),
                float(100 * pred[n][j]),
                float(curve.percent_of_unshaped(n)[j]) if ok[j].valid else OUT_OF_RANGE,
                worst if all(x.valid for x in in_band) else OUT_OF_RANGE,
                float(curve.settling_time_s[curve.index(n), j]),
            )
        )
        bad_k = [k for k, x in enumerate(ok) if band[k] and not x.valid]
        if bad_k:
            k = max(bad_k, key=lambda q: float(curve.residual_slosh_m[curve.index(n), q]))
            bad.append(
                f"{n}: at the fill {1e3 * float(fills[k]):.3g} mm the {ok[k].reason}; computed residual "
                f"{1e3 * float(curve.residual_slosh_m[curve.index(n), k]):.4g} mm "
                f"({float(curve.percent_of_unshaped(n)[k]):.0f} % of unshaped)"
            )
    s.table(
        "closed-form",
        "Closed-form and optimized shapers at the design fill",
        (
            "shaper",
            "impulses",
            "duration [s]",
            "linear theory V [%]",
            "simulated residual [% of unshaped]",
            "worst, half to full fill [% of unshaped]",
            "settling time [s]",
        ),
        rows,
        ("", "d", ".2f", ".1f", ".0f", ".0f", ".2f"),
    )
    if bad:
        s.p(
            WARNING_LEAD + " {validity_cases}. These values are context only: linear sloshing theory holds "
            "for small waves, and the table shows them as out of the linear model's range.",
            validity_cases="; ".join(bad),
        )


def prose(v: ClosedFormValues, inp: SectionInput) -> Prose:
    """The closed-form shapers, the theory beside the rig (figure) and the comparison table.

    Parameters
    ----------
    v : ClosedFormValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """

    s = ProseWriter(inp.settings.figure_dpi, inp.settings.figures)
    sens = v.sensitivity
    s.p(
        "The closed-form shapers of the literature (ZV, ZVD, ZVDD, EI; Singer & Seering, Singhose) are "
        "designed at the first mode, {f1_hz:.4f} Hz with ζ = {zeta1:.4f}, and rounded to the {dt_s:.2f} s "
        "controller grid. The linear theory promises each a near-zero residual at the design point and a "
        "flat region around it"
        + cite(inp.is_thesis_lab, "[[Fig. 1-6]]")
        + "; the simulated rig — "
        + (
            "motor saturation, friction, "
            if getattr(inp.rig.axis, "model", "dc-motor") == "dc-motor"
            else "the axis's dynamics, "
        )
        + "the liquid pushing back — decides what is left of that promise.",
        f1_hz=v.f1_hz,
        zeta1=v.zeta1,
        dt_s=v.dt_s,
    )
    s.curve(
        "sensitivity_closed_form",
        ["frequency_ratio", *[c.label + "_vibration" for c in sens]],
        np.column_stack([sens[0].frequency_ratio, *[c.vibration for c in sens]]),
    )
    shown = ("ZV (closed-form)", "ZVD (closed-form)")
    s.fig(
        "closed-form-vs-simulated",
        Plot("report:sensitivity_beside_robustness_plot", list(sens), v.robustness,
             predicted={k: p for k, p in v.predicted.items() if k in shown}),
        "Left: the linear theory, residual vibration against the ratio of the true to the modelled frequency "
        + (
            "(thesis [[Fig. 1-6]]). Right: the same shapers on the simulated rig across fills (points), with "
            "the linear prediction at each fill's first frequency (dashed). Where the motor saturates the "
            "prediction and the rig part ways — the reason the thesis designs by simulation."
            if inp.is_thesis_lab
            else "(left). Right: the same shapers on the simulated rig across fills (points), with the "
            "linear "
            "prediction at each fill's first frequency (dashed). Where the two part ways, only a design by "
            "simulation on the rig holds."
        ),
        wide=True,
    )
    s.curve("closed_form_robustness", *v.robustness.to_rows())
    _comparison_table(v, inp, s)
    return s.done()


SECTION = SectionSpec(
    number=7,
    key="closed-form",
    title="Closed-form shapers for comparison",
    needs=frozenset({"first_mode", "zv", "dl"}),
    compute=compute,
    prose=prose,
)
