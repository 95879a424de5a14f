"""Section 2: the unshaped move and the linear (closed-form) ZV shaper — why it fails (thesis §4.1).

Figures in the form of thesis Figs. 3-8, 4-1 and 4-3.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import (
    NAME_LINEAR,
    NAME_UNSHAPED,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
    analytic_marks,
    run_summary_row,
    series_rows,
)
from sloshshaper.report.sections.thesis import THESIS
from sloshshaper.report.sections.validity import validity_note

if TYPE_CHECKING:
    from sloshshaper.analysis.spectra import Spectrum
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = ["SECTION", "UnshapedValues", "compute", "prose"]


@dataclass(frozen=True)
class UnshapedValues:
    """The unshaped move, the linear ZV shaper and its move, and the whole-response spectrum.

    Parameters
    ----------
    f1_hz, zeta1 : float
        First mode, Hz, and its damping ratio.
    dt_s : float
        The controller's time grid, s.
    linear : Shaper
        The closed-form ZV on that grid.
    unshaped, linear_run : SimResult
        The two moves.
    saturation_end_s : float
        Last time the linear move's motor is saturated, s (0: never).
    x_at_t2_m : float
        Cart position at the second impulse, m.
    spectrum : Spectrum
        Of the whole unshaped response (Fig. 3-8).
    peak_hz, peak_m : float
        Its first-mode peak.
    hump_hz : float
        Its low hump (the start-and-stop of the cart).
    summary : tuple of SummaryRow
        The unshaped and the linear ZV moves.
    """

    f1_hz: float
    zeta1: float
    dt_s: float
    linear: Shaper
    unshaped: SimResult
    linear_run: SimResult
    saturation_end_s: float
    x_at_t2_m: float
    spectrum: Spectrum
    peak_hz: float
    peak_m: float
    hump_hz: float
    summary: tuple[SummaryRow, ...]

    @property
    def t2_s(self) -> float:
        """Time of the linear shaper's last impulse, s."""
        return float(self.linear.times_s[-1])


def compute(inp: SectionInput) -> UnshapedValues:
    """The linear ZV shaper on the controller grid, both moves, the saturation and the spectrum.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``first_mode``, ``unshaped``).

    Returns
    -------
    UnshapedValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.spectra import response_spectrum
    from sloshshaper.shapers import get_family

    rig = inp.rig
    f1, z1 = inp.shared.first_mode_hz, inp.shared.first_mode_damping
    dt = float(rig.command.time_resolution_s)
    lin = get_family("zv")(f1, z1).digitized(dt).named(NAME_LINEAR)
    un = inp.shared.unshaped_run
    if not (float(un.residual_slosh_m) > 0.0 and float(un.settling_time_s) > 0.0):  # both divide below
        raise SloshshaperError(
            f"the unshaped move of {float(rig.command.distance_m):g} m leaves no residual slosh (it ends "
            f"{abs(float(un.final_error_m)) * 1e3:.3g} mm from the target): the cart does not move, so "
            "there is no slosh to compare with; check the rig's motor, controller and friction"
        )
    lr = inp.simulate(lin)
    t = np.asarray(lr.t_s, dtype=float)
    v = np.asarray(lr.voltage_v, dtype=float)
    sat = np.abs(v) >= 0.999 * float(rig.controller.saturation_v)
    sat_end = float(t[np.flatnonzero(sat)[-1]]) if np.any(sat) else 0.0
    x_t2 = float(np.interp(float(lin.times_s[-1]), t, np.asarray(lr.x_m, dtype=float)))
    fm, em = analytic_marks(rig)
    spec = response_spectrum(un, label=NAME_UNSHAPED, mode_frequencies_hz=fm, mode_excited=em)
    f_pk, a_pk = spec.peak(0.5 * f1, 1.5 * f1)
    lo_f, _ = spec.peak(0.1, 0.8 * f1)
    return UnshapedValues(
        f1_hz=f1,
        zeta1=z1,
        dt_s=dt,
        linear=lin,
        unshaped=un,
        linear_run=lr,
        saturation_end_s=sat_end,
        x_at_t2_m=x_t2,
        spectrum=spec,
        peak_hz=f_pk,
        peak_m=a_pk,
        hump_hz=lo_f,
        summary=(
            run_summary_row(NAME_UNSHAPED, un, un, None),
            run_summary_row(NAME_LINEAR, lr, un, lin),
        ),
    )


def _why_it_fails(v: UnshapedValues, inp: SectionInput, s: ProseWriter) -> None:
    r_un, r_lin = float(v.unshaped.residual_slosh_m), float(v.linear_run.residual_slosh_m)
    diff_pct = 100.0 * (r_lin - r_un) / r_un
    verdict = (
        "the same as the unshaped move to within {diff_abs_pct:.1f} %"
        if abs(diff_pct) <= 5.0
        else "{diff_abs_pct:.0f} % " + ("above" if diff_pct > 0 else "below") + " the unshaped move"
    )
    th = inp.is_thesis_lab
    dc = getattr(inp.rig.axis, "model", "dc-motor") == "dc-motor"
    if not dc:
        why = (
            "The axis follows the shaped command (no motor saturation in this axis model); at the second "
            "impulse, {t2_s:.2f} s, the cart has covered {x_t2_m:.3f} m of the {dist_m:.3g} m. "
        )
    elif v.saturation_end_s > v.t2_s:
        why = (
            "Why it fails ([[§4.1]]): the motor is saturated at ±{vsat:.3g} V until t = {sat_end_s:.2f} s. "
            "When the second impulse of the command arrives at {t2_s:.2f} s the cart has covered only "
            "{x_t2_m:.3f} m of the {dist_m:.3g} m — it is still accelerating at full voltage, so the "
            "step in the command is swallowed by the saturation and the cart moves almost exactly as "
            "without the shaper. "
        )
    else:
        why = (
            "On this rig the motor leaves saturation at t = {sat_end_s:.2f} s (±{vsat:.3g} V), before the "
            "second impulse at {t2_s:.2f} s, when the cart has covered {x_t2_m:.3f} m of the {dist_m:.3g} "
            "m, so "
            + ("the thesis's explanation ([[§4.1]]: " if th else "the explanation (")
            + "a saturated motor cannot follow the command) does not apply in full. "
        )
    s.p(
        why
        + "Residual slosh with the linear ZV: {res_lin_mm:.2f} mm, "
        + verdict
        + (' (the thesis measured them "perfectly identical", [[Fig. 4-1]]).' if th else "."),
        vsat=float(inp.rig.controller.saturation_v),
        sat_end_s=v.saturation_end_s,
        x_t2_m=v.x_at_t2_m,
        res_lin_mm=r_lin * 1e3,
        diff_abs_pct=abs(diff_pct),
        ts_lin=float(v.linear_run.settling_time_s),
    )


def prose(v: UnshapedValues, inp: SectionInput) -> Prose:
    """The unshaped move, the linear shaper, why it fails, Figs. 4-1/4-3 and 3-8.

    Parameters
    ----------
    v : UnshapedValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """

    s = ProseWriter(inp.settings.figure_dpi, inp.settings.figures)
    un, lr, lin = v.unshaped, v.linear_run, v.linear
    s.p(
        "The unshaped move ("
        + ("a step command" if inp.rig.command.move == "step" else inp.rig.command.move + " move")
        + " of {dist_m:.3g} m) settles in {ts_un:.2f} s and leaves "
        "{res_un_mm:.2f} mm of residual slosh at the wall; the surface peaks at {peak_un_mm:.1f} mm during "
        "the move.",
        dist_m=float(inp.rig.command.distance_m),
        ts_un=float(un.settling_time_s),
        res_un_mm=float(un.residual_slosh_m) * 1e3,
        peak_un_mm=float(un.peak_slosh_m) * 1e3,
    )
    validity_note(s, inp, float(un.peak_slosh_m), "the unshaped peak")
    thesis = ""
    if inp.is_thesis_lab:
        thesis = (
            " The thesis's linear shaper ([[Appendix C]]) is {th_a1:.2g} at once and "
            "{th_a1:.2g} at t = {th_t2:.2f} s."
        )
        s.v(th_a1=THESIS["linear_zv"][0], th_t2=THESIS["linear_zv"][1])
    s.p(
        "The textbook (linear) ZV shaper for the first mode ({f1_hz:.4f} Hz, ζ = {zeta1:.4f}; "
        "[[eq. 1-9]], [[eq. 1-10]]), rounded to the controller's {dt_s:.2f} s grid, is {a1:.3f} at once "
        "and {a2:.3f} at t = {t2_s:.2f} s." + thesis,
        f1_hz=v.f1_hz,
        zeta1=v.zeta1,
        dt_s=v.dt_s,
        a1=float(lin.amplitudes[0]),
        a2=float(lin.amplitudes[-1]),
        t2_s=v.t2_s,
    )
    _why_it_fails(v, inp, s)
    s.fig(
        "fig-4-1-4-3-linear-zv",
        Plot(
            "report:moves_plot", {NAME_UNSHAPED: un, NAME_LINEAR: lr},
            title="Unshaped move and the linear ZV shaper"
        ),
        "Cart position and command (top), wall elevation (middle) and motor voltage (bottom) of the "
        "unshaped move and the linear ZV shaper"
        + (
            " (thesis [[Figs. 4-1]] and [[4-3]]): the saturated motor cannot follow the shaped command, "
            "so the "
            "slosh is the same."
            if inp.is_thesis_lab
            else "."
        ),
    )
    s.curve("moves_unshaped_linear_zv", *series_rows({NAME_UNSHAPED: un, NAME_LINEAR: lr}))
    spec = v.spectrum
    s.fig(
        "fig-3-8-response-spectrum",
        Plot("analysis:spectra_plot", [spec], title="Spectrum of the whole unshaped response"),
        "Amplitude spectrum of the wall elevation over the whole unshaped run ("
        + ("thesis [[Fig. 3-8]]; " if inp.is_thesis_lab else "")
        + "boxcar window, {nfft}-point FFT, resolution {res_hz:.3f} Hz), "
        + _marks_words(inp.rig)
        + ". First-mode peak at {fpk_hz:.3f} Hz ({apk_mm:.2f} mm). The low hump at "
        "{flo_hz:.2f} Hz is the start-and-stop of the cart: one over the settling time is "
        "{inv_ts_hz:.2f} Hz" + (" ([[§3.2.2]])." if inp.is_thesis_lab else "."),
        nfft=spec.n_fft,
        res_hz=spec.resolution_hz,
        fpk_hz=v.peak_hz,
        apk_mm=v.peak_m * 1e3,
        flo_hz=v.hump_hz,
        inv_ts_hz=1.0 / float(un.settling_time_s),
    )
    s.curve(
        "spectrum_unshaped_whole_response",
        ["freq_hz", "amplitude_m"],
        np.column_stack([spec.freq_hz, spec.amplitude])[spec.freq_hz <= 12.0],
    )
    return s.done()


SECTION = SectionSpec(
    number=2,
    key="unshaped",
    title="The unshaped move and the linear ZV shaper: why it fails",
    needs=frozenset({"first_mode", "unshaped"}),
    compute=compute,
    prose=prose,
)


def _marks_words(rig) -> str:
    """What the dotted lines of the spectrum are (:func:`~.common.analytic_marks`)."""
    if rig.tank.container is None:
        return "analytic mode frequencies dotted (odd modes excited)"
    from sloshshaper.analysis.closed_form import closed_form_name

    name = closed_form_name(rig.tank)
    if name is not None:
        return f"the container's mode frequencies from the closed form ({name}) dotted, every one excited"
    return "the container's finite element mode frequencies dotted (no closed form exists)"
