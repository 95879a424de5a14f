"""Section 1: the rig and the tank; FE frequencies vs analytic (thesis table 2-1); mode velocity fields."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import Prose, ProseWriter, SectionSpec, SummaryRow
from sloshshaper.report.sections.thesis import THESIS

if TYPE_CHECKING:
    from sloshshaper.liquid import SloshModes, VelocityField
    from sloshshaper.report.sections.inputs import SectionInput
    from sloshshaper.rig import Rig

__all__ = ["SECTION", "RigValues", "compute", "prose"]

PER_ROW = 3  # three parameter/value pairs per table row keep the rig table short


@dataclass(frozen=True)
class RigValues:
    """The rig's parameters, the FE and analytic frequencies and the modes the simulator keeps.

    Parameters
    ----------
    rig_rows : tuple of tuple
        The rig table: three parameter/value pairs per row.
    mesh : tuple of int
        The FE mesh.
    fe : SloshModes
        Every FE mode of the fixed tank (the velocity-field figure).
    fe_hz, analytic_hz : numpy.ndarray
        First five FE and analytic (eq. 2-7) frequencies, Hz.
    fe_excited : numpy.ndarray of bool
        Which of them lateral motion excites.
    kept : SloshModes
        The modes the simulator keeps.
    fields : tuple of VelocityField
        Velocity fields of the first three modes (a rectangular tank; empty for a container).
    summary : tuple of SummaryRow
        None: the rig moves nothing.
    section : SectionFEModel or None
        A container's solved liquid section (its mesh and mode-shape figure); None for a
        rectangular tank.
    reference : str or None
        The closed form beside the FE frequencies (``"eq. 2-7"``, ``"Bessel roots"``), or None
        when the container has none (``analytic_hz`` is then all NaN).
    """

    rig_rows: tuple[tuple[Any, ...], ...]
    mesh: tuple[int, ...]
    fe: SloshModes
    fe_hz: np.ndarray
    fe_excited: np.ndarray
    analytic_hz: np.ndarray
    kept: SloshModes
    fields: tuple[VelocityField, ...]
    summary: tuple[SummaryRow, ...] = ()
    section: Any = None
    reference: str | None = "eq. 2-7"


def _rig_rows(rig_dict: Mapping[str, Any]) -> tuple[tuple[Any, ...], ...]:
    rows = []
    for comp, fields in rig_dict.items():
        if not isinstance(fields, Mapping):
            continue
        for k, val in fields.items():
            if isinstance(val, list | tuple):
                val = " × ".join(str(x) for x in val)
            rows.append((f"{comp}.{k}", val))
    rows += [("", "")] * (-len(rows) % PER_ROW)
    return tuple(
        tuple(x for pair in rows[i : i + PER_ROW] for x in pair) for i in range(0, len(rows), PER_ROW)
    )


def compute(inp: SectionInput) -> RigValues:
    """FE (full spectrum, first five) and analytic frequencies, kept modes, velocity fields.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (no shared design).

    Returns
    -------
    RigValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.liquid import cached_fe_model, liquid_modes
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz

    rig = inp.rig
    if rig.tank.container is not None:
        return _container_values(rig)
    mesh = tuple(rig.liquid.mesh)
    L, B, h = float(rig.tank.length_m), float(rig.tank.width_m), float(rig.tank.fill_m)
    fe = liquid_modes((L, B, h), model="fe", mesh=mesh, full=True)
    model = cached_fe_model(L, B, h, mesh)
    return RigValues(
        rig_rows=_rig_rows(rig.to_dict()),
        mesh=mesh,
        fe=fe,
        fe_hz=np.asarray(fe.frequencies_hz, dtype=float)[:5],
        fe_excited=np.asarray(fe.excited, dtype=bool)[:5],
        analytic_hz=rectangular_frequencies_hz(L, h, 5),
        kept=rig.modes(),
        fields=tuple(model.velocity_field(k) for k in (1, 2, 3)),
    )


def _container_values(rig: Rig) -> RigValues:
    """A container's values: its own FE modes (as the simulator's), the closed form where one exists."""
    from sloshshaper.analysis.closed_form import closed_form_frequencies_hz, closed_form_name
    from sloshshaper.liquid import liquid_modes
    from sloshshaper.liquid.container_fe import container_model
    from sloshshaper.rig.components import GRAVITY

    tank, liq = rig.tank, rig.liquid
    fe = liquid_modes(tank, model="fe", full=True, zeta_k_s=liq.zeta_k_s, damping_ratio=liq.damping_ratio,
                      gravity=GRAVITY, kinematic_viscosity_m2_s=liq.viscosity_m2_s)
    n = min(5, fe.count)
    ref = closed_form_frequencies_hz(tank, n)
    section = container_model(tank.container, tank.fill_m, density_kg_per_m3=tank.density_kg_per_m3,
                              gravity_m_per_s2=GRAVITY, mode_count=6)
    return RigValues(
        rig_rows=_rig_rows(rig.to_dict()),
        mesh=(),
        fe=fe,
        fe_hz=np.asarray(fe.frequencies_hz, dtype=float)[:n],
        fe_excited=np.asarray(fe.excited, dtype=bool)[:n],
        analytic_hz=np.full(n, np.nan) if ref is None else np.asarray(ref, dtype=float),
        kept=rig.modes(),
        fields=(),
        section=section,
        reference=closed_form_name(tank),
    )


def _container_table(v: RigValues, s: ProseWriter) -> None:
    from sloshshaper.analysis.closed_form import NO_CLOSED_FORM

    f_fe, exc, f_an = v.fe_hz, v.fe_excited, v.analytic_hz
    ref = v.reference
    rows = [
        (i + 1, "yes" if exc[i] else "no", float(f_fe[i]))
        + ((float(f_an[i]), 100.0 * (f_fe[i] - f_an[i]) / f_an[i]) if ref else (NO_CLOSED_FORM, "—"))
        for i in range(f_fe.size)
    ]
    mesh = v.section.mesh
    s.v(mesh_triangles=len(mesh.triangles), mesh_nodes=len(mesh.points))
    what = "first azimuthal harmonic, r–z half-section" if v.section.axisymmetric else "trough section"
    s.table(
        "table-2-1",
        "Slosh frequencies in the fixed container (FE of the " + what
        + ", {mesh_triangles} triangles, {mesh_nodes} nodes)",
        ("mode", "excited by lateral motion", "FE [Hz]", f"closed form, {ref or 'none'} [Hz]",
         "FE − closed form [%]"),
        rows,
        ("d", "", ".4f", ".4f", "+.2f") if ref else ("d", "", ".4f", "v", "v"),
    )
    s.curve(
        "table_2_1_frequencies",
        ["mode", "excited", "fe_hz", "analytic_hz"],
        [(i + 1, float(exc[i]), f_fe[i], f_an[i]) for i in range(f_fe.size)],
    )


def _frequency_table(v: RigValues, inp: SectionInput, s: ProseWriter) -> None:
    if v.section is not None:
        _container_table(v, s)
        return
    f_fe, exc, f_an = v.fe_hz, v.fe_excited, v.analytic_hz
    th = inp.is_thesis_lab
    rows = []
    for i in range(5):
        row = (
            i + 1,
            "yes" if exc[i] else "no",
            float(f_fe[i]),
            float(f_an[i]),
            100.0 * (f_fe[i] - f_an[i]) / f_an[i],
        )
        if th:  # the thesis's columns only beside the thesis's own rig
            row += (THESIS["table_2_1_present_hz"][i], THESIS["table_2_1_analytical_hz"][i])
        rows.append(row)
    s.v(mesh_nx=v.mesh[0], mesh_ny=v.mesh[1])
    columns = (
        "mode",
        "excited by lateral motion",
        "FE [Hz]",
        "analytic, [[eq. 2-7]] [Hz]",
        "FE − analytic [%]",
    )
    formats = ("d", "", ".4f", ".4f", "+.2f")
    s.table(
        "table-2-1",
        (
            "Slosh frequencies in the fixed tank, form of thesis [[table 2-1]]"
            if th
            else "Slosh frequencies in the fixed tank"
        )
        + " (FE mesh {mesh_nx} × {mesh_ny})",
        columns + (("thesis FE [Hz]", "thesis analytic [Hz]") if th else ()),
        rows,
        formats + ((".4f", ".4f") if th else ()),
    )
    s.curve(
        "table_2_1_frequencies",
        ["mode", "excited", "fe_hz", "analytic_hz"],
        [(i + 1, float(exc[i]), f_fe[i], f_an[i]) for i in range(5)],
    )


def _move_words(rig: Rig) -> tuple[str, dict[str, float]]:
    c = rig.command
    if c.move == "step":
        return "a step of {distance_m:.3g} m", {"distance_m": c.distance_m}
    vals = {"distance_m": c.distance_m, "move_v": c.velocity_m_per_s, "move_a": c.acceleration_m_per_s2}
    text = (
        "a {distance_m:.3g} m " + ("trapezoid" if c.move == "trapezoid" else "S-curve") + " move (velocity "
    )
    text += "{move_v:.3g} m/s, acceleration {move_a:.3g} m/s²"
    if c.move == "scurve":
        vals["move_j"] = c.jerk_m_per_s3
        text += ", jerk {move_j:.3g} m/s³"
    return text + ")", vals


def _drive_words(rig: Rig) -> tuple[str, dict[str, float]]:
    """The sentence on the axis that moves the cart and the friction that acts, from the rig itself."""
    ax = rig.axis
    model = getattr(ax, "model", "dc-motor")
    if model == "servo":
        text = (
            "A servo axis (position loop {kv:.3g} 1/s, velocity loop {vbw:.3g} Hz, limits {amax:.3g} m/s² "
            "and {vmax:.3g} m/s, moving mass {mmove:.3g} kg) drives it"
        )
        vals = {
            "kv": ax.kv_per_s,
            "vbw": ax.velocity_bandwidth_hz,
            "amax": ax.max_acceleration_m_per_s2,
            "vmax": ax.max_velocity_m_per_s,
            "mmove": ax.moving_mass_kg,
        }
        fr = []
        if ax.coulomb_n > 0:
            fr.append("Coulomb friction of {fc_n:.3g} N")
            vals["fc_n"] = ax.coulomb_n
        if ax.viscous_n_s_per_m > 0:
            fr.append("viscous friction of {fv:.3g} N·s/m")
            vals["fv"] = ax.viscous_n_s_per_m
        tail = (
            (" " + " and ".join(fr) + " act on the carriage and the liquid pushes back on it.")
            if fr
            else (" No friction is modelled; the liquid pushes back on the carriage.")
        )
        return text, {**vals, "_tail": tail}
    if model == "ideal":
        return (
            "An ideal axis (the cart follows the command exactly) drives it",
            {"_tail": " The liquid does not act back on the motion."},
        )
    vals = {"kp": rig.controller.kp_v_per_m, "vsat": rig.controller.saturation_v}
    text = (
        "A DC motor under proportional position control (Kp = {kp:.3g} V/m, saturated at ±{vsat:.3g} V) "
        "drives it"
    )
    mu = rig.friction.mu
    mus = rig.friction.mu_static if rig.friction.mu_static is not None else mu
    if mu > 0 and mus > mu:
        tail = " Coulomb (μ = {mu:.3g}) and static (μ_s = {mus:.3g}) friction act on the cart"
    elif mu > 0:
        tail = " Coulomb friction (μ = {mu:.3g}) acts on the cart"
    else:
        tail = " No friction is modelled (μ = {mu:.3g}); the liquid pushes back on the cart."
    if mu > 0:
        tail += " and the liquid pushes back on it."
    return text, {**vals, "mu": mu, "mus": mus, "_tail": tail}


def _container_words(tank) -> tuple[str, dict[str, Any]]:
    """The container as in a drawing: its shape and inside dimensions (mm), the free surface at the fill."""
    from sloshshaper.liquid.containers import Cylinder
    from sloshshaper.liquid.prismatic import Prismatic

    c = tank.container
    vals: dict[str, Any] = {"wall_mm": float(c.height_m) * 1e3}
    if isinstance(c, Cylinder):
        text = "an open upright cylinder of {radius_mm:.4g} mm inside radius and {wall_mm:.4g} mm wall height"
        return text, {**vals, "radius_mm": c.radius_m * 1e3}
    if isinstance(c, Prismatic):
        sec = c.section_yz_m * 1e3
        text = (
            "an open trough (" + str(c.name) + ") {trough_mm:.4g} mm long, moved across its section of "
            "{n_points:d} corners ({width_mm:.4g} mm wide, {wall_mm:.4g} mm deep"
        )
        vals.update(trough_mm=c.length_m * 1e3, n_points=len(sec), width_mm=float(np.ptp(sec[:, 0])))
        if len(c.baffles_yz_m):
            text += ", {n_baffles:d} baffle(s)"
            vals["n_baffles"] = len(c.baffles_yz_m)
        vals["surface_mm"] = c.free_surface_width_m(tank.fill_m) * 1e3
        return text + "; free surface {surface_mm:.4g} mm wide at this fill)", vals
    prof = c.profile_rz_m * 1e3
    vals.update(n_points=len(prof), rmax_mm=float(prof[:, 0].max()),
                surface_mm=c.free_surface_radius_m(tank.fill_m) * 1e3)
    return (
        "an open " + str(c.name) + " (a container of revolution whose inner wall profile has {n_points:d} "
        "points: largest radius {rmax_mm:.4g} mm, {wall_mm:.4g} mm high; free-surface radius "
        "{surface_mm:.4g} mm at this fill)",
        vals,
    )


def _container_paragraph(rig: Rig, s: ProseWriter) -> None:
    drive, dvals = _drive_words(rig)
    move, mvals = _move_words(rig)
    tail = dvals.pop("_tail")
    what, cvals = _container_words(rig.tank)
    s.p(
        "The cart carries " + what + ", filled to {fill_mm:.4g} mm ({liquid_kg:.3g} kg of liquid of density "
        "{density:.4g} kg/m³); the cart itself is {cart_kg:.3g} kg. "
        + drive + " through " + move + "." + tail,
        fill_mm=float(rig.tank.fill_m) * 1e3,
        liquid_kg=rig.liquid_mass_kg,
        density=float(rig.tank.density_kg_per_m3),
        cart_kg=rig.cart.mass_kg,
        **cvals,
        **dvals,
        **mvals,
    )


def _rig_paragraph(rig: Rig, thesis: bool, s: ProseWriter) -> None:
    if rig.tank.container is not None:
        _container_paragraph(rig, s)
        return
    drive, dvals = _drive_words(rig)
    move, mvals = _move_words(rig)
    tail = dvals.pop("_tail")
    cite = " ([[§2.2]], [[§2.4]], [[Appendix A]] of the thesis)" if thesis else ""
    s.p(
        "The cart carries an open rectangular tank of {length_mm:.0f} mm along the motion, "
        "{width_mm:.0f} mm across and {wall_mm:.0f} mm high, filled to {fill_mm:.0f} mm of water "
        "({liquid_kg:.3g} kg); the cart itself is {cart_kg:.3g} kg. "
        + drive
        + " through "
        + move
        + "."
        + tail[:-1]
        + cite
        + ".",
        length_mm=float(rig.tank.length_m) * 1e3,
        width_mm=float(rig.tank.width_m) * 1e3,
        wall_mm=float(rig.tank.wall_height_m) * 1e3,
        fill_mm=float(rig.tank.fill_m) * 1e3,
        liquid_kg=rig.liquid_mass_kg,
        cart_kg=rig.cart.mass_kg,
        **dvals,
        **mvals,
    )


def _damping_words(rig: Rig) -> tuple[str, dict[str, float]]:
    """Where the kept modes' damping comes from (the rig's liquid, first given wins)."""
    liq = rig.liquid
    if rig.tank.container is None or (liq.damping_ratio is None and liq.viscosity_m2_s is None):
        return "from ζ_K = {zeta_k:.4g} s, [[eq. 2-19]]", {"zeta_k": float(liq.zeta_k_s or 0.0)}
    if liq.damping_ratio is not None:
        return "as the rig's liquid gives it", {}
    return (
        "from the laminar boundary layer on the wetted walls, ν = {nu_m2_s:.3g} m²/s",
        {"nu_m2_s": float(liq.viscosity_m2_s)},
    )


def _container_figure(v: RigValues, rig: Rig, s: ProseWriter) -> None:

    c = rig.tank.container
    shown = min(3, v.section.frequencies_hz.size)
    s.fig(
        "fig-container-modes",
        Plot("container:section_plot", v.section, c, count=shown,
                     title=f"{getattr(c, 'name', rig.tank.shape)}, fill {rig.tank.fill_m * 1e3:.4g} mm"),
        "The finite element mesh of the liquid section and the potential of its first {n_shown:d} modes "
        + ("(first azimuthal harmonic, ∝ cos θ, on the r–z half-section)" if v.section.axisymmetric
           else "(on the trough's section)")
        + "; the dashed line is the free surface, the dark line the container's inner wall.",
        n_shown=shown,
    )


def prose(v: RigValues, inp: SectionInput) -> Prose:
    """The rig paragraph, table 2-1, the kept modes, the rig parameters and Fig. 2-5.

    Parameters
    ----------
    v : RigValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """

    rig = inp.rig
    s = ProseWriter(inp.settings.figure_dpi, inp.settings.figures)
    _rig_paragraph(rig, inp.is_thesis_lab, s)
    _frequency_table(v, inp, s)
    kept = v.kept
    kf = np.asarray(kept.frequencies_hz, dtype=float)
    damping, zvals = _damping_words(rig)
    s.p(
        "The simulator keeps the {n_kept} modes that lateral motion excites up to {fmax_hz:.3g} Hz "
        "(the first at {f1_hz:.4f} Hz with damping ratio {zeta1:.4f} " + damping + "); "
        "the masses of the dropped modes ride rigidly with the tank. Sloshing masses add up with the "
        "impulsive mass to the liquid mass: {imp_kg:.4g} kg impulsive + {slosh_kg:.4g} kg sloshing.",
        n_kept=int(kf.size),
        fmax_hz=float(rig.liquid.max_frequency_hz or kf[-1]),  # None: the converged set's top mode
        f1_hz=float(kf[0]),
        zeta1=float(kept.damping_ratios[0]),
        **zvals,
        imp_kg=float(kept.impulsive_mass_kg),
        slosh_kg=float(np.sum(kept.sloshing_masses_kg)),
    )
    s.table(
        "kept-modes",
        "Modes in the simulation",
        ("mode", "frequency [Hz]", "damping ratio [-]", "sloshing mass [kg]", "wall participation [-]"),
        [
            (
                i + 1,
                float(kf[i]),
                float(kept.damping_ratios[i]),
                float(kept.sloshing_masses_kg[i]),
                float(kept.wall_participation[i]),
            )
            for i in range(kf.size)
        ],
        ("d", ".4f", ".4f", ".4g", ".4f"),
    )
    s.table(
        "rig",
        "Rig parameters (the TOML layout; SI units in the names)",
        ("parameter", "value") * PER_ROW,
        list(v.rig_rows),
        ("v", "v") * PER_ROW,
    )
    if v.section is not None:
        _container_figure(v, rig, s)
        return s.done()
    s.fig(
        "fig-2-5-velocity-fields",
        Plot("liquid:modes_plot", v.fe, list(v.fields)),
        "Free-surface mode shapes and the liquid velocity field of the first three modes"
        + (" (thesis [[Fig. 2-5]])" if inp.is_thesis_lab else "")
        + "; the arrows are tangent to the walls and the bottom, as the boundary "
        "conditions require. Only the odd modes are excited by lateral motion.",
    )
    return s.done()


SECTION = SectionSpec(
    number=1,
    key="rig",
    title="The rig and the tank; FE vs analytic frequencies; mode velocity fields",
    needs=frozenset(),
    compute=compute,
    prose=prose,
)
