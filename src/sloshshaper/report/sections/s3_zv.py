"""Section 3: the ZV shaper by enumeration — surface, slice, time response, spectrum, robustness.

Thesis §4.3, Figs. 4-4 … 4-11.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import (
    NAME_UNSHAPED,
    NAME_ZV,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
    analytic_marks,
    cite,
    run_summary_row,
    series_rows,
)
from sloshshaper.report.sections.thesis import THESIS

if TYPE_CHECKING:
    from sloshshaper.analysis.robustness import FillFrequencyCurve, RobustnessCurve
    from sloshshaper.analysis.spectra import Spectrum
    from sloshshaper.design.result import DesignResult
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = ["SECTION", "ZVValues", "compute", "prose"]


@dataclass(frozen=True)
class ZVValues:
    """The enumerated ZV design, its move, residual spectra, frequency vs fill and robustness.

    Parameters
    ----------
    design : DesignResult
        The shared ZV enumeration (with its residual surface).
    shaper : Shaper
        The enumerated ZV.
    unshaped, run : SimResult
        The unshaped and the ZV moves.
    spectrum_unshaped, spectrum_zv : Spectrum
        Residual spectra (Fig. 4-8).
    first_mode_hz, third_mode_hz : float
        Where the spectra are read, Hz: the first and the second excited mode (the third mode of a
        rectangular tank, whose second is not excited).
    frequency_curve : FillFrequencyCurve
        First frequency against the fill (Fig. 4-9).
    robustness : RobustnessCurve
        Unshaped and ZV over the fill (Figs. 4-10, 4-11).
    unshaped_worst_mm : float
        Worst unshaped residual over half to full fill, mm.
    summary : tuple of SummaryRow
        The ZV move.
    second_excited : int
        The number of the mode at ``third_mode_hz`` (3 for a rectangular tank).
    """

    design: DesignResult
    shaper: Shaper
    unshaped: SimResult
    run: SimResult
    spectrum_unshaped: Spectrum
    spectrum_zv: Spectrum
    first_mode_hz: float
    third_mode_hz: float
    frequency_curve: FillFrequencyCurve
    robustness: RobustnessCurve
    unshaped_worst_mm: float
    summary: tuple[SummaryRow, ...]
    second_excited: int = 3


def compute(inp: SectionInput) -> ZVValues:
    """The ZV move, residual spectra, the first frequency against the fill and the fill sweep.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``first_mode``, ``unshaped``, ``zv``).

    Returns
    -------
    ZVValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.robustness import fill_frequency_curve, robustness
    from sloshshaper.analysis.spectra import residual_spectrum

    st = inp.settings
    r = inp.shared.zv_design
    zv = inp.shared.zv_shaper
    un = inp.shared.unshaped_run
    zr = inp.simulate(zv)
    fm, em = analytic_marks(inp.rig)
    su = residual_spectrum(un, label=NAME_UNSHAPED, mode_frequencies_hz=fm, mode_excited=em)
    sz = residual_spectrum(zr, label=NAME_ZV, mode_frequencies_hz=fm, mode_excited=em)
    cf = np.round(np.arange(0.5, st.frequency_curve_max + 1e-9, st.frequency_curve_step), 6)
    fc = fill_frequency_curve(inp.rig, cf, max_fill_m=inp.max_fill_m)
    curve = robustness(
        inp.rig,
        {NAME_UNSHAPED: None, NAME_ZV: zv},
        normalized_fills=inp.normalized_fills(inp.fill_m),
        duration_s=st.duration_s,
    )
    band = (curve.normalized_fill >= 0.5 - 1e-9) & (curve.normalized_fill <= 1.0 + 1e-9)
    excited = np.flatnonzero(em)
    second = int(excited[1]) if excited.size > 1 else 2  # the second excited mode (index 2 in a box)
    return ZVValues(
        design=r,
        shaper=zv,
        unshaped=un,
        run=zr,
        spectrum_unshaped=su,
        spectrum_zv=sz,
        first_mode_hz=inp.shared.first_mode_hz,
        third_mode_hz=float(fm[second]),
        frequency_curve=fc,
        robustness=curve,
        unshaped_worst_mm=float(np.max(curve.unshaped_residual_slosh_m[band]) * 1e3),
        summary=(run_summary_row(NAME_ZV, zr, un, zv, worst_m=curve.worst_residual_m(NAME_ZV, 0.5, 1.0)),),
        second_excited=second + 1,
    )


def _design_paragraphs(v: ZVValues, inp: SectionInput, s: ProseWriter) -> None:
    st, r, zv = inp.settings, v.design, v.shaper
    surf = r.surface
    s.p(
        "Enumeration over the two ZV parameters ([[§4.3]]): A₁ from {a_lo:.2f} to {a_hi:.2f} in steps of "
        "{a_step:.3g} and t₂ from {t_lo:.2f} s to {t_hi:.2f} s in steps of {t_step:.3g} s — {n_grid} "
        "simulated "
        "moves at the design fill of {fill_mm:.3g} mm, in {elapsed_s:.2f} s"
        + cite(
            inp.is_thesis_lab,
            "about {thesis_runs} runs, {thesis_min_lo}–{thesis_min_hi} minutes",
            lead=" (the thesis: ",
        )
        + ".",
        a_lo=float(surf.amplitudes[0]),
        a_hi=float(surf.amplitudes[-1]),
        a_step=st.zv_amplitude_step,
        t_lo=float(surf.times_s[0]),
        t_hi=float(surf.times_s[-1]),
        t_step=st.zv_time_step_s,
        n_grid=int(surf.amplitudes.size * surf.times_s.size),
        fill_mm=inp.fill_m * 1e3,
        elapsed_s=float(r.elapsed_s),
    )
    if inp.is_thesis_lab:
        s.v(
            thesis_runs=THESIS["zv_enumeration_runs"],
            thesis_min_lo=THESIS["zv_enumeration_minutes"][0],
            thesis_min_hi=THESIS["zv_enumeration_minutes"][1],
        )
    thesis = ""
    if inp.is_thesis_lab:
        thesis = (
            " The thesis found {th_a1:.2g} at once and {th_a2:.2g} at {th_t2:.2f} s ([[Appendix C]]), "
            "about {th_pct:.0f} % of the unshaped residual numerically, and measured the settling "
            "time grow from {th_ts0:.2f} s to {th_ts1:.2f} s ([[Fig. 4-7]])."
        )
        s.v(
            th_a1=THESIS["zv"][0],
            th_a2=1 - THESIS["zv"][0],
            th_t2=THESIS["zv"][1],
            th_pct=THESIS["zv_percent_numerical"],
            th_ts0=THESIS["zv_settling_measured_s"][0],
            th_ts1=THESIS["zv_settling_measured_s"][1],
        )
    s.p(
        "Optimum: {a1:.3f} at once and {a2:.3f} at t = {t2_s:.2f} s. Residual slosh {res_mm:.2f} mm against "
        "{res_un_mm:.2f} mm unshaped — {pct:.0f} % of it — for a settling time of {ts:.2f} s instead of "
        "{ts_un:.2f} s (+{dts:.2f} s)." + thesis,
        a1=float(zv.amplitudes[0]),
        a2=float(zv.amplitudes[1]),
        t2_s=float(zv.times_s[1]),
        res_mm=r.metrics["residual_slosh_m"] * 1e3,
        res_un_mm=r.unshaped["residual_slosh_m"] * 1e3,
        pct=100.0 * r.residual_ratio,
        ts=float(r.metrics["settling_time_s"]),
        ts_un=float(r.unshaped["settling_time_s"]),
        dts=float(r.settling_increase_s),
    )


def _surface_and_move(v: ZVValues, s: ProseWriter, th: bool) -> None:

    surf = v.design.surface
    s.fig(
        "fig-4-4-surface",
        Plot(surf.plot, kind="surface"),
        "Residual slosh over the ZV parameters"
        + cite(th, "[[Fig. 4-4]]")
        + ": smooth in A₁, harmonic in t₂.",
    )
    s.fig(
        "fig-4-5-slice",
        Plot(surf.plot, kind="slice"),
        "Slice through the optimum at fixed A₁" + cite(th, "[[Fig. 4-5]]") + ": the global minimum among the "
        "harmonics that would trap a local search.",
    )
    s.curve(
        "zv_surface",
        ["t2_s", *[f"a1_{a:.3f}" for a in surf.amplitudes]],
        np.column_stack([surf.times_s, surf.residual_m]),
    )
    moves = {NAME_UNSHAPED: v.unshaped, NAME_ZV: v.run}
    s.fig(
        "fig-4-6-4-7-zv-move",
        Plot("report:moves_plot", moves, title="ZV shaper by enumeration vs unshaped"),
        "Time response with the enumerated ZV shaper against the unshaped move"
        + cite(th, "[[Figs. 4-6]], [[4-7]]")
        + ": the residual slosh drops, the settling time grows.",
    )
    s.curve("moves_zv", *series_rows(moves))


_ORDINAL = {2: "second", 3: "third", 4: "fourth"}


def _residual_spectrum(v: ZVValues, s: ProseWriter, th: bool) -> None:

    su, sz, f1, f3 = v.spectrum_unshaped, v.spectrum_zv, v.first_mode_hz, v.third_mode_hz
    a_u, a_z = su.amplitude_near(f1, 0.15 * f1), sz.amplitude_near(f1, 0.15 * f1)
    pad, pad_zv = su.n_fft / su.n_samples, sz.n_fft / sz.n_samples  # the padding actually applied
    a3_u, a3_z = su.amplitude_near(f3, 0.1 * f3), sz.amplitude_near(f3, 0.1 * f3)
    s.fig(
        "fig-4-8-residual-spectrum",
        Plot("analysis:spectra_plot", [su, sz], title="Spectrum of the residual slosh"),
        "Amplitude spectrum of the residual slosh after the cart settles ("
        + cite(th, "[[Fig. 4-8]]", lead="thesis ", tail="; ")
        + "Hann window, zero-padded ×{pad:.3g}"
        + ("" if abs(pad_zv - pad) < 0.05 else " (unshaped), ×{pad_zv:.3g} (ZV)")
        + ", a sinusoid of amplitude A shows a peak A). The shaper takes the first "
        "mode from {a1u_mm:.3f} mm to {a1z_mm:.3f} mm ({red_pct:.0f} % less); the "
        + _ORDINAL.get(v.second_excited, "next excited")
        + " mode goes from "
        "{a3u_mm:.3f} mm to {a3z_mm:.3f} mm"
        + (
            " — a two-impulse shaper cancels one frequency"
            + cite(th, "found for its second mode", lead=", as the thesis ", tail="")
            + "."
            if a3_z > 0.7 * a3_u
            else ", a side effect of the move's changed timing rather than of the shaper's design point."
        ),
        pad=pad,
        pad_zv=pad_zv,
        a1u_mm=a_u * 1e3,
        a1z_mm=a_z * 1e3,
        red_pct=100 * (1 - a_z / a_u),
        a3u_mm=a3_u * 1e3,
        a3z_mm=a3_z * 1e3,
    )
    s.curve(
        "spectrum_residual_unshaped_zv",
        ["freq_hz", "unshaped_amplitude_m", "zv_amplitude_m"],
        np.column_stack([su.freq_hz, su.amplitude, np.interp(su.freq_hz, sz.freq_hz, sz.amplitude)])[
            su.freq_hz <= 12.0
        ],
    )


def _container_fill_figure(v: ZVValues, inp: SectionInput, s: ProseWriter) -> None:
    """Fig. 4-9 for a container: its own model, the closed form only where one exists."""
    from sloshshaper.analysis.closed_form import closed_form_name, deep_water_first_hz

    deep = deep_water_first_hz(inp.rig.tank)
    if deep is None:
        text = (
            ": the container's finite element model at each fill that fits in it. This container has no "
            "closed form, so no analytic law and no deep-water limit are drawn."
        )
        vals: dict[str, float] = {}
    else:
        text = (
            ": it falls steeply below the design fill and saturates above it at the deep-water limit of "
            "{deep_hz:.3f} Hz (" + str(closed_form_name(inp.rig.tank)) + ", tanh → 1). The liquid model is "
            "evaluated where the fill fits in the container; the closed form beyond."
        )
        vals = {"deep_hz": deep}
    s.fig("fig-4-9-frequency-vs-fill", Plot("analysis:fill_frequency_plot", v.frequency_curve),
          "First slosh frequency against the fill" + text, **vals)


def _sensitivity(v: ZVValues, inp: SectionInput, s: ProseWriter) -> None:

    th = inp.is_thesis_lab
    if inp.rig.tank.container is not None:
        _container_fill_figure(v, inp, s)
    else:
        length_m = float(inp.rig.tank.length_m)
        s.fig(
            "fig-4-9-frequency-vs-fill",
            Plot("analysis:fill_frequency_plot", v.frequency_curve),
            "First slosh frequency against the fill"
            + cite(th, "[[Fig. 4-9]]")
            + ": it falls steeply below the design "
            "fill and saturates above it at the deep-water limit of {deep_hz:.3f} Hz. The liquid model is "
            "evaluated where the fill fits in the tank; the analytic law beyond.",
            deep_hz=float(np.sqrt(9.81 * np.pi / length_m) / (2 * np.pi)),
        )
    s.curve("frequency_vs_fill", *v.frequency_curve.to_rows())
    curve = v.robustness
    s.fig(
        "fig-4-10-zv-robustness",
        Plot("analysis:robustness_plot", curve, "absolute", title="ZV: residual slosh vs fill"),
        "Residual slosh of the ZV shaper and the unshaped move as the fill changes"
        + cite(th, "[[Fig. 4-10]]")
        + ". "
        "The sweep stops at {hi:.2f} of the design fill, where the tank ({wall_mm:.3g} mm) is nearly full"
        + cite(th, "numerical sweep ignored the wall", lead=" (the thesis's ")
        + ".",
        hi=float(curve.normalized_fill[-1]),
        wall_mm=float(inp.rig.tank.wall_height_m) * 1e3,
    )
    s.fig(
        "fig-4-11-zv-percent",
        Plot("analysis:robustness_plot", curve, "percent", title="ZV: residual relative to unshaped"),
        "The same as a percentage of the unshaped move at each fill" + cite(th, "[[Fig. 4-11]]") + ": "
        "{pct_design:.0f} % at the design fill, {pct_lo:.0f} % at half of it.",
        pct_design=float(curve.percent_of_unshaped(NAME_ZV)[np.argmin(np.abs(curve.normalized_fill - 1))]),
        pct_lo=float(curve.percent_of_unshaped(NAME_ZV)[0]),
    )
    s.curve("robustness_zv", *curve.to_rows())


def prose(v: ZVValues, inp: SectionInput) -> Prose:
    """The enumeration, the optimum, Figs. 4-4 … 4-11 and their data.

    Parameters
    ----------
    v : ZVValues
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
    _surface_and_move(v, s, inp.is_thesis_lab)
    _residual_spectrum(v, s, inp.is_thesis_lab)
    _sensitivity(v, inp, s)
    return s.done()


SECTION = SectionSpec(
    number=3,
    key="zv",
    title="ZV shaper by enumeration",
    needs=frozenset({"first_mode", "unshaped", "zv"}),
    compute=compute,
    prose=prose,
)
