"""Compute everything the report shows into a frozen :class:`~sloshshaper.report.data.ReportData`.

The sections mirror the thesis (``reference/thesis-input-shapers-liquid-slosh.txt``):

1. the rig and tank; FE frequencies vs analytic (table 2-1); mode velocity fields (Fig. 2-5);
2. the unshaped move and the linear (closed-form) ZV shaper — why it fails (§4.1, Figs. 3-8, 4-1, 4-3);
3. ZV by enumeration: surface, slice, time response, spectrum, robustness (§4.3, Figs. 4-4 … 4-11);
4. ZVD by GA: robustness vs fill, table in the form of table 4-1 (§4.4, Fig. 4-12);
5. the deflection-limited shaper (§4.5, Fig. 4-19);
6. the Pareto front (NSGA-II; beyond the thesis);
7. closed-form shapers for comparison: sensitivity curves beside simulated robustness (Fig. 1-6);
8. the free-surface animation.

A section whose capability is missing from this build is marked "not available yet"
and shows no numbers; a section that raises is marked "failed" with the message. No
number is ever made up in their place.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import importlib
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper import __version__
from sloshshaper.report.data import Curve, Figure, ReportData, Section, Table
from sloshshaper.simulate.result import metric_value

__all__ = ["ReportSettings", "build_report"]

#: Thesis numbers shown beside ours (only for the thesis-lab rig). Sources in the thesis text.
THESIS = {
    # table 2-1, "Present" (FE 20×20) and "Analytical" columns, Hz
    "table_2_1_present_hz": (2.5783, 3.9355, 4.8631, 5.6415, 6.3415),
    "table_2_1_analytical_hz": (2.5762, 3.9255, 4.8368, 5.5878, 6.2476),
    # appendix C: linear ZV (0.5 @ 0, 0.5 @ 0.19 s) and enumerated ZV (0.4 @ 0, 0.6 @ 0.52 s)
    "linear_zv": (0.5, 0.19),
    "zv": (0.4, 0.52),
    # §4.3: the ZV enumeration grid has 3570 scenarios, about 18 to 20 minutes at 0.3 s a run
    "zv_enumeration_runs": 3570,
    "zv_enumeration_minutes": (18, 20),
    # §4.3.3: ZV residual ≈ 28 % of unshaped at the design height (numerical, Fig. 4-11)
    "zv_percent_numerical": 28.0,
    # §4.3.1: measured 0.92 cm -> 0.16 cm residual, settling 1.01 s -> 1.34 s
    "zv_measured_cm": (0.92, 0.16),
    "zv_settling_measured_s": (1.01, 1.34),
    # §4.4.2: worst residual over 0.5-1.0 of the design height, ZVD 2.75 mm vs ZV 10 mm
    "worst_zvd_mm": 2.75,
    "worst_zv_mm": 10.0,
    # table 4-1: residual amplitude [cm], (numerical, experimental) at 3, 4, 5 cm
    "table_4_1": {
        "ZVD": ((0.21, 0.44), (0.22, 0.21), (0.15, 0.10)),
        "ZV": ((0.60, 0.55), (0.21, 0.26), (0.13, 0.21)),
        "unshaped": ((0.79, 0.66), (0.47, 1.00), (0.34, 0.50)),
    },
    # §4.5: unshaped peak 2.3 cm and residual 0.95 cm; DL peak 0.9 cm, residual 0.15 cm; +0.42 s
    "dl_measured_cm": (2.3, 0.95, 0.9, 0.15),
    "dl_rise_increase_s": 0.42,
    # §3.2.2: low spectral hump at 1/T_s (0.66 Hz for T_s = 1.5 s)
    "hump_hz": 0.66,
}

NAME_UNSHAPED = "unshaped"
NAME_LINEAR = "linear ZV (closed-form)"
NAME_ZV = "ZV (enumeration)"
NAME_ZVD = "ZVD (GA)"
NAME_DL = "DL (GA)"


@dataclass(frozen=True)
class ReportSettings:
    """How much work the report does; ``quick()`` for tests, ``full()`` for ``make demo``."""

    mode: str
    duration_s: float
    zv_amplitude_step: float
    zv_time_step_s: float
    ga_population: int
    ga_generations: int
    nsga2_population: int
    nsga2_generations: int
    fill_step: float
    frequency_curve_max: float
    frequency_curve_step: float
    pareto_band_points: int
    animation_fps: float
    animation_duration_s: float
    seed: int = 0
    dl_peak_limit_m: float = 0.015
    zvd_design_factor: float = 1.25
    robust_fill_max: float = 3.0
    figure_dpi: int = 90

    @classmethod
    def full(cls) -> ReportSettings:
        """Thesis settings: ZV grid 0.015 × 0.01 s (§4.3), GA 60 × 20 (appendix B)."""
        return cls(
            mode="full",
            duration_s=6.0,
            zv_amplitude_step=0.015,
            zv_time_step_s=0.01,
            ga_population=60,
            ga_generations=20,
            nsga2_population=60,
            nsga2_generations=30,
            fill_step=0.05,
            frequency_curve_max=5.0,
            frequency_curve_step=0.1,
            pareto_band_points=11,
            animation_fps=15.0,
            animation_duration_s=5.0,
        )

    @classmethod
    def quick(cls) -> ReportSettings:
        """Coarse settings for tests and a first look (the report says which were used)."""
        return cls(
            mode="quick",
            duration_s=5.0,
            zv_amplitude_step=0.05,
            zv_time_step_s=0.02,
            ga_population=16,
            ga_generations=5,
            nsga2_population=16,
            nsga2_generations=5,
            fill_step=0.25,
            frequency_curve_max=5.0,
            frequency_curve_step=0.25,
            pareto_band_points=4,
            animation_fps=6.0,
            animation_duration_s=3.0,
            figure_dpi=70,
        )

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


class _Missing(Exception):
    """A capability this section needs is not in this build."""


def _need(module: str, *names: str) -> Any:
    """Import ``module`` and return the attributes ``names`` (or the module); raise _Missing."""
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise _Missing(f"{module} is not available yet ({exc})") from None
    if not names:
        return mod
    out = []
    for n in names:
        if not hasattr(mod, n):
            raise _Missing(f"{module}.{n} is not available yet")
        out.append(getattr(mod, n))
    return out[0] if len(out) == 1 else tuple(out)




def _tank_m(rig: Any) -> Any:
    """Tank sizes of a rig in metres, whichever spelling its Tank uses (``fill`` or ``fill_m``)."""
    from types import SimpleNamespace

    t = rig.tank

    def get(name: str) -> float:
        v = getattr(t, f"{name}_m", None)
        return float(getattr(t, name) if v is None else v)

    return SimpleNamespace(
        length_m=get("length"), width_m=get("width"), wall_height_m=get("wall_height"), fill_m=get("fill")
    )


def _fig_of(obj: Any) -> Any:
    """The matplotlib Figure of an Axes, an array of Axes or a Figure."""
    if isinstance(obj, list | tuple | np.ndarray):
        obj = np.ravel(np.asarray(obj, dtype=object))[0]
    return getattr(obj, "figure", obj) if not hasattr(obj, "savefig") else obj


class _Parts:
    """Mutable scratch pad of one section while it is computed (frozen into a Section)."""

    def __init__(self, ctx: _Ctx) -> None:
        self.ctx = ctx
        self.paragraphs: list[str] = []
        self.values: dict[str, Any] = {}
        self.figures: list[Figure] = []
        self.tables: list[Table] = []
        self.curves: list[Curve] = []
        self.gif: bytes | None = None
        self.gif_caption = ""

    def p(self, text: str, **values: Any) -> None:
        self.values.update(values)
        self.paragraphs.append(text)

    def v(self, **values: Any) -> None:
        self.values.update(values)

    def fig(self, key: str, figure: Any, caption: str, *, wide: bool = False, **values: Any) -> None:
        from sloshshaper.plotting.report import figure_png

        self.values.update(values)
        png = figure_png(_fig_of(figure), dpi=self.ctx.settings.figure_dpi)
        self.figures.append(Figure(key, caption, png, wide=wide))

    def table(
        self,
        key: str,
        caption: str,
        columns: tuple[str, ...],
        rows: list[tuple[Any, ...]],
        formats: tuple[str, ...],
    ) -> None:
        self.tables.append(Table(key, caption, columns, tuple(rows), formats))

    def curve(self, key: str, header: list[str] | tuple[str, ...], rows: Any) -> None:
        self.curves.append(Curve(key, tuple(header), tuple(tuple(float(v) for v in r) for r in rows)))


@dataclass
class _Ctx:
    rig: Any
    settings: ReportSettings
    is_thesis_lab: bool
    progress: Callable[[str], None]
    cache: dict[str, Any] = dataclasses.field(default_factory=dict)
    summary: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)

    @property
    def fill_m(self) -> float:
        return _tank_m(self.rig).fill_m

    @property
    def max_fill_m(self) -> float:
        """Largest fill the sweeps use: 95 % of the wall height (the rig refuses a full tank)."""
        return 0.95 * _tank_m(self.rig).wall_height_m

    def first_mode(self) -> tuple[float, float]:
        if "f1" not in self.cache:
            modes = self.rig.modes()
            exc = np.asarray(modes.excited, dtype=bool)
            self.cache["f1"] = float(np.asarray(modes.frequencies_hz)[exc][0])
            self.cache["zeta1"] = float(np.asarray(modes.damping_ratios)[exc][0])
        return self.cache["f1"], self.cache["zeta1"]

    def simulate(self, shaper: Any, *, rig: Any = None, keep_nodes: bool = False) -> Any:
        simulate = _need("sloshshaper.simulate", "simulate")
        return simulate(
            self.rig if rig is None else rig,
            shaper,
            duration_s=self.settings.duration_s,
            keep_nodes=keep_nodes,
        )

    def unshaped(self) -> Any:
        if "unshaped" not in self.cache:
            self.cache["unshaped"] = self.simulate(None)
        return self.cache["unshaped"]

    def design(self, key: str, kind: str, **kw: Any) -> Any:
        if key not in self.cache:
            design = _need("sloshshaper.design", "design")
            t0 = time.perf_counter()
            self.cache[key] = design(
                self.rig,
                kind,
                seed=self.settings.seed,
                progress=False,
                robustness_points=0,
                duration_s=self.settings.duration_s,
                **kw,
            )
            self.progress(f"  design {key}: {time.perf_counter() - t0:.1f} s")
        return self.cache[key]

    def zv_design(self, fill_m: float | None = None) -> Any:
        s = self.settings
        key = "zv" if fill_m is None else f"zv@{fill_m:.6g}"
        extra = {} if fill_m is None else {"fill_m": fill_m}
        return self.design(
            key, "zv", method="grid", grid_steps=(s.zv_amplitude_step, s.zv_time_step_s), **extra
        )

    def normalized_fills(self, design_fill_m: float, lo: float = 0.5) -> np.ndarray:
        hi = min(self.settings.robust_fill_max, self.max_fill_m / design_fill_m)
        c = np.arange(lo, hi + 1e-9, self.settings.fill_step)
        return np.unique(np.round(np.r_[c, 1.0], 6))

    def add_summary(
        self, name: str, metrics: Mapping[str, Any], shaper: Any, worst_m: float | None = None, note: str = ""
    ) -> None:
        un = self.unshaped()
        self.summary[name] = {
            "name": name,
            "impulses": 1 if shaper is None else len(shaper),
            "residual_mm": 1e3 * metric_value(metrics, "residual_slosh_m"),
            "percent": 100.0
            * metric_value(metrics, "residual_slosh_m")
            / metric_value(un, "residual_slosh_m"),
            "peak_mm": 1e3 * metric_value(metrics, "peak_slosh_m"),
            "settling_time_s": metric_value(metrics, "settling_time_s"),
            "added_s": round(
                metric_value(metrics, "settling_time_s") - metric_value(un, "settling_time_s"), 9
            )
            + 0.0,
            "worst_mm": None if worst_m is None else 1e3 * worst_m,
            "note": note,
        }


# ---------------------------------------------------------------------------- helpers
def _series_rows(results: Mapping[str, Any]) -> tuple[list[str], list[list[float]]]:
    names = list(results)
    t = np.asarray(results[names[0]].t_s, dtype=float)
    header = ["t_s"]
    cols = [t]
    for n in names:
        r = results[n]
        key = "".join(ch if ch.isalnum() else "_" for ch in n.lower()).strip("_")
        for attr in ("x_m", "x_cmd_m", "voltage_v", "wall_elevation_m"):
            header.append(f"{key}_{attr}")
            series = np.asarray(getattr(r, attr), dtype=float)
            cols.append(np.interp(t, np.asarray(r.t_s, dtype=float), series))
    step = max(1, t.size // 1500)
    return header, np.column_stack(cols)[::step].tolist()


def _excited_modes(modes: Any) -> tuple[np.ndarray, np.ndarray]:
    f = np.asarray(modes.frequencies_hz, dtype=float)
    return f, np.asarray(modes.excited, dtype=bool)


def _analytic_marks(ctx: _Ctx, fill_m: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz

    h = ctx.fill_m if fill_m is None else fill_m
    f = rectangular_frequencies_hz(_tank_m(ctx.rig).length_m, h, 4)
    return f, np.arange(1, f.size + 1) % 2 == 1


# ---------------------------------------------------------------------------- sections
def _s1_rig(ctx: _Ctx, s: _Parts) -> None:
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz

    rig = ctx.rig
    tank = _tank_m(rig)
    s.p(
        "The cart carries an open rectangular tank of {length_mm:.0f} mm along the motion, "
        "{width_mm:.0f} mm across and {wall_mm:.0f} mm high, filled to {fill_mm:.0f} mm of water "
        "({liquid_kg:.3g} kg); the cart itself is {cart_kg:.3g} kg. A DC motor under proportional position "
        "control (Kp = {kp:.3g} V/m, saturated at ±{vsat:.3g} V) moves it {distance_m:.3g} m. Coulomb and "
        "static friction act on the cart and the liquid pushes back on it ([[§2.2]], [[§2.4]], "
        "[[Appendix A]] of the thesis).",
        length_mm=tank.length_m * 1e3,
        width_mm=tank.width_m * 1e3,
        wall_mm=tank.wall_height_m * 1e3,
        fill_mm=tank.fill_m * 1e3,
        liquid_kg=rig.liquid_mass_kg,
        cart_kg=rig.cart.mass_kg,
        kp=rig.controller.kp_v_per_m,
        vsat=rig.controller.saturation_v,
        distance_m=rig.command.distance_m,
    )
    rows = []
    for comp, fields in rig.to_dict().items():
        if not isinstance(fields, Mapping):
            continue
        for k, val in fields.items():
            if isinstance(val, list | tuple):
                val = " × ".join(str(x) for x in val)
            rows.append((f"{comp}.{k}", val))
    per = 3  # three parameter/value pairs per table row keep the table short
    rows += [("", "")] * (-len(rows) % per)
    rig_rows = [tuple(x for pair in rows[i : i + per] for x in pair) for i in range(0, len(rows), per)]
    liquid_modes = _need("sloshshaper.liquid", "liquid_modes")
    mesh = tuple(rig.liquid.mesh)
    L, B, h = float(tank.length_m), float(tank.width_m), float(tank.fill_m)
    fe = liquid_modes((L, B, h), model="fe", mesh=mesh, full=True)
    f_fe = np.asarray(fe.frequencies_hz, dtype=float)[:5]
    exc = np.asarray(fe.excited, dtype=bool)[:5]
    f_an = rectangular_frequencies_hz(L, h, 5)
    rows = []
    for i in range(5):
        thesis_p = THESIS["table_2_1_present_hz"][i] if ctx.is_thesis_lab else None
        thesis_a = THESIS["table_2_1_analytical_hz"][i] if ctx.is_thesis_lab else None
        rows.append(
            (
                i + 1,
                "yes" if exc[i] else "no",
                float(f_fe[i]),
                float(f_an[i]),
                100.0 * (f_fe[i] - f_an[i]) / f_an[i],
                thesis_p,
                thesis_a,
            )
        )
    s.v(mesh_nx=mesh[0], mesh_ny=mesh[1])
    s.table(
        "table-2-1",
        "Slosh frequencies in the fixed tank, form of thesis [[table 2-1]] (FE mesh {mesh_nx} × {mesh_ny})",
        (
            "mode",
            "excited by lateral motion",
            "FE [Hz]",
            "analytic, [[eq. 2-7]] [Hz]",
            "FE − analytic [%]",
            "thesis FE [Hz]",
            "thesis analytic [Hz]",
        ),
        rows,
        ("d", "", ".4f", ".4f", "+.2f", ".4f", ".4f"),
    )
    s.curve(
        "table_2_1_frequencies",
        ["mode", "excited", "fe_hz", "analytic_hz"],
        [(i + 1, float(exc[i]), f_fe[i], f_an[i]) for i in range(5)],
    )
    kept = rig.modes()
    kf = np.asarray(kept.frequencies_hz, dtype=float)
    s.p(
        "The simulator keeps the {n_kept} modes that lateral motion excites up to {fmax_hz:.3g} Hz "
        "(the first at {f1_hz:.4f} Hz with damping ratio {zeta1:.4f} from ζ_K = {zeta_k:.4g} s, "
        "[[eq. 2-19]]); "
        "the masses of the dropped modes ride rigidly with the tank. Sloshing masses add up with the "
        "impulsive mass to the liquid mass: {imp_kg:.4g} kg impulsive + {slosh_kg:.4g} kg sloshing.",
        n_kept=int(kf.size),
        fmax_hz=float(rig.liquid.max_frequency_hz),
        f1_hz=float(kf[0]),
        zeta1=float(kept.damping_ratios[0]),
        zeta_k=float(rig.liquid.zeta_k_s or 0.0),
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
        ("parameter", "value") * per,
        rig_rows,
        ("v", "v") * per,
    )
    cached_fe_model = _need("sloshshaper.liquid", "cached_fe_model")
    modes_figure = _need("sloshshaper.plotting.liquid", "modes_figure")
    model = cached_fe_model(L, B, h, mesh)
    fields = [model.velocity_field(k) for k in (1, 2, 3)]
    s.fig(
        "fig-2-5-velocity-fields",
        modes_figure(fe, fields),
        "Free-surface mode shapes and the liquid velocity field of the first three modes "
        "(thesis [[Fig. 2-5]]); the arrows are tangent to the walls and the bottom, as the boundary "
        "conditions require. Only the odd modes are excited by lateral motion.",
    )


def _s2_unshaped(ctx: _Ctx, s: _Parts) -> None:
    get_family = _need("sloshshaper.shapers", "get_family")
    from sloshshaper.analysis.spectra import response_spectrum
    from sloshshaper.plotting.analysis import spectra_plot
    from sloshshaper.plotting.report import moves_figure

    rig = ctx.rig
    f1, z1 = ctx.first_mode()
    dt = float(rig.command.time_resolution_s)
    lin = get_family("zv")(f1, z1).digitized(dt).named(NAME_LINEAR)
    un = ctx.unshaped()
    lr = ctx.simulate(lin)
    ctx.cache["linear"] = lin
    r_un, r_lin = metric_value(un, "residual_slosh_m"), metric_value(lr, "residual_slosh_m")
    t = np.asarray(lr.t_s, dtype=float)
    v = np.asarray(lr.voltage_v, dtype=float)
    vsat = float(rig.controller.saturation_v)
    sat = np.abs(v) >= 0.999 * vsat
    sat_end = float(t[np.flatnonzero(sat)[-1]]) if np.any(sat) else 0.0
    t2 = float(lin.times_s[-1])
    x_t2 = float(np.interp(t2, t, np.asarray(lr.x_m, dtype=float)))
    dist = float(rig.command.distance_m)
    diff_pct = 100.0 * (r_lin - r_un) / r_un
    s.p(
        "The unshaped move (a step command of {dist_mm:.0f} mm) settles in {ts_un:.2f} s and leaves "
        "{res_un_mm:.2f} mm of residual slosh at the wall; the surface peaks at {peak_un_mm:.1f} mm during "
        "the move.",
        dist_mm=dist * 1e3,
        ts_un=metric_value(un, "settling_time_s"),
        res_un_mm=r_un * 1e3,
        peak_un_mm=metric_value(un, "peak_slosh_m") * 1e3,
    )
    thesis = ""
    if ctx.is_thesis_lab:
        thesis = (
            " The thesis's linear shaper ([[Appendix C]]) is {th_a1:.2g} at once and "
            "{th_a1:.2g} at t = {th_t2:.2f} s."
        )
        s.v(th_a1=THESIS["linear_zv"][0], th_t2=THESIS["linear_zv"][1])
    s.p(
        "The textbook (linear) ZV shaper for the first mode ({f1_hz:.4f} Hz, ζ = {zeta1:.4f}; "
        "[[eq. 1-9]], [[eq. 1-10]]), rounded to the controller's {dt_s:.2f} s grid, is {a1:.3f} at once "
        "and {a2:.3f} at t = {t2_s:.2f} s." + thesis,
        f1_hz=f1,
        zeta1=z1,
        dt_s=dt,
        a1=float(lin.amplitudes[0]),
        a2=float(lin.amplitudes[-1]),
        t2_s=t2,
    )
    verdict = (
        "the same as the unshaped move to within {diff_abs_pct:.1f} %"
        if abs(diff_pct) <= 5.0
        else "{diff_abs_pct:.0f} % " + ("above" if diff_pct > 0 else "below") + " the unshaped move"
    )
    if sat_end > t2:
        why = (
            "Why it fails ([[§4.1]]): the motor is saturated at ±{vsat:.3g} V until t = {sat_end_s:.2f} s. "
            "When the second impulse of the command arrives at {t2_s:.2f} s the cart has covered only "
            "{x_t2_mm:.0f} mm of the {dist_mm:.0f} mm — it is still accelerating at full voltage, so the "
            "step in the command is swallowed by the saturation and the cart moves almost exactly as "
            "without the shaper. "
        )
    else:
        why = (
            "On this rig the motor leaves saturation at t = {sat_end_s:.2f} s (±{vsat:.3g} V), before the "
            "second impulse at {t2_s:.2f} s, when the cart has covered {x_t2_mm:.0f} mm of the {dist_mm:.0f} "
            "mm, so the thesis's explanation ([[§4.1]]: a saturated motor cannot follow the command) does "
            "not apply in full. "
        )
    s.p(
        why + "Residual slosh with the linear ZV: {res_lin_mm:.2f} mm, " + verdict + " (the thesis measured "
        'them "perfectly identical", [[Fig. 4-1]]).',
        vsat=vsat,
        sat_end_s=sat_end,
        x_t2_mm=x_t2 * 1e3,
        res_lin_mm=r_lin * 1e3,
        diff_abs_pct=abs(diff_pct),
        ts_lin=metric_value(lr, "settling_time_s"),
    )
    s.fig(
        "fig-4-1-4-3-linear-zv",
        moves_figure({NAME_UNSHAPED: un, NAME_LINEAR: lr}, title="Unshaped move and the linear ZV shaper"),
        "Cart position and command (top), wall elevation (middle) and motor voltage (bottom) of the "
        "unshaped move and the linear ZV shaper (thesis [[Figs. 4-1]] and [[4-3]]): the saturated motor "
        "cannot follow the shaped command, so the slosh is the same.",
    )
    s.curve("moves_unshaped_linear_zv", *_series_rows({NAME_UNSHAPED: un, NAME_LINEAR: lr}))
    fm, em = _analytic_marks(ctx)
    spec = response_spectrum(un, label=NAME_UNSHAPED, mode_frequencies_hz=fm, mode_excited=em)
    f_pk, a_pk = spec.peak(0.5 * f1, 1.5 * f1)
    ts_un = metric_value(un, "settling_time_s")
    lo_f, _ = spec.peak(0.1, 0.8 * f1)
    s.fig(
        "fig-3-8-response-spectrum",
        spectra_plot([spec], title="Spectrum of the whole unshaped response"),
        "Amplitude spectrum of the wall elevation over the whole unshaped run (thesis [[Fig. 3-8]]; "
        "boxcar window, {nfft}-point FFT, resolution {res_hz:.3f} Hz), analytic mode frequencies "
        "dotted (odd modes excited). First-mode peak at {fpk_hz:.3f} Hz ({apk_mm:.2f} mm). The low hump at "
        "{flo_hz:.2f} Hz is the start-and-stop of the cart: one over the settling time is "
        "{inv_ts_hz:.2f} Hz ([[§3.2.2]]).",
        nfft=spec.n_fft,
        res_hz=spec.resolution_hz,
        fpk_hz=f_pk,
        apk_mm=a_pk * 1e3,
        flo_hz=lo_f,
        inv_ts_hz=1.0 / ts_un,
    )
    s.curve(
        "spectrum_unshaped_whole_response",
        ["freq_hz", "amplitude_m"],
        np.column_stack([spec.freq_hz, spec.amplitude])[spec.freq_hz <= 12.0],
    )
    ctx.add_summary(NAME_UNSHAPED, un, None)
    ctx.add_summary(NAME_LINEAR, lr, lin)


def _s3_zv(ctx: _Ctx, s: _Parts) -> None:
    from sloshshaper.analysis.robustness import fill_frequency_curve, robustness
    from sloshshaper.analysis.spectra import residual_spectrum
    from sloshshaper.plotting.analysis import fill_frequency_plot, robustness_plot, spectra_plot
    from sloshshaper.plotting.report import moves_figure

    st = ctx.settings
    r = ctx.zv_design()
    zv = r.shaper.named(NAME_ZV)
    ctx.cache["zv_shaper"] = zv
    un = ctx.unshaped()
    zr = ctx.simulate(zv)
    surf = r.surface
    s.p(
        "Enumeration over the two ZV parameters ([[§4.3]]): A₁ from {a_lo:.2f} to {a_hi:.2f} in steps of "
        "{a_step:.3g} and t₂ from {t_lo:.2f} s to {t_hi:.2f} s in steps of {t_step:.3g} s — {n_grid} "
        "simulated "
        "moves at the design fill of {fill_cm:.3g} cm, in {elapsed_s:.2f} s (the thesis: about {thesis_runs} "
        "runs, {thesis_min_lo}–{thesis_min_hi} minutes).",
        a_lo=float(surf.amplitudes[0]),
        a_hi=float(surf.amplitudes[-1]),
        a_step=st.zv_amplitude_step,
        t_lo=float(surf.times_s[0]),
        t_hi=float(surf.times_s[-1]),
        t_step=st.zv_time_step_s,
        n_grid=int(surf.amplitudes.size * surf.times_s.size),
        fill_cm=ctx.fill_m * 100,
        elapsed_s=float(r.elapsed_s),
        thesis_runs=THESIS["zv_enumeration_runs"],
        thesis_min_lo=THESIS["zv_enumeration_minutes"][0],
        thesis_min_hi=THESIS["zv_enumeration_minutes"][1],
    )
    pct = 100.0 * r.residual_ratio
    thesis = ""
    if ctx.is_thesis_lab:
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
        pct=pct,
        ts=float(r.metrics["settling_time_s"]),
        ts_un=float(r.unshaped["settling_time_s"]),
        dts=float(r.settling_increase_s),
    )
    s.fig(
        "fig-4-4-surface",
        surf.plot(kind="surface"),
        "Residual slosh over the ZV parameters (thesis [[Fig. 4-4]]): smooth in A₁, harmonic in t₂.",
    )
    s.fig(
        "fig-4-5-slice",
        surf.plot(kind="slice"),
        "Slice through the optimum at fixed A₁ (thesis [[Fig. 4-5]]): the global minimum among the "
        "harmonics that would trap a local search.",
    )
    s.curve(
        "zv_surface",
        ["t2_s", *[f"a1_{a:.3f}" for a in surf.amplitudes]],
        np.column_stack([surf.times_s, surf.residual_m]),
    )
    s.fig(
        "fig-4-6-4-7-zv-move",
        moves_figure({NAME_UNSHAPED: un, NAME_ZV: zr}, title="ZV shaper by enumeration vs unshaped"),
        "Time response with the enumerated ZV shaper against the unshaped move (thesis [[Figs. 4-6]], "
        "[[4-7]]): the residual slosh drops, the settling time grows.",
    )
    s.curve("moves_zv", *_series_rows({NAME_UNSHAPED: un, NAME_ZV: zr}))
    fm, em = _analytic_marks(ctx)
    su = residual_spectrum(un, label=NAME_UNSHAPED, mode_frequencies_hz=fm, mode_excited=em)
    sz = residual_spectrum(zr, label=NAME_ZV, mode_frequencies_hz=fm, mode_excited=em)
    f1 = ctx.first_mode()[0]
    a_u, a_z = su.amplitude_near(f1, 0.15 * f1), sz.amplitude_near(f1, 0.15 * f1)
    f3 = float(fm[2])
    pad, pad_zv = su.n_fft / su.n_samples, sz.n_fft / sz.n_samples  # the padding actually applied
    a3_u, a3_z = su.amplitude_near(f3, 0.1 * f3), sz.amplitude_near(f3, 0.1 * f3)
    s.fig(
        "fig-4-8-residual-spectrum",
        spectra_plot([su, sz], title="Spectrum of the residual slosh"),
        "Amplitude spectrum of the residual slosh after the cart settles (thesis [[Fig. 4-8]]; Hann "
        "window, zero-padded ×{pad:.3g}"
        + ("" if abs(pad_zv - pad) < 0.05 else " (unshaped), ×{pad_zv:.3g} (ZV)")
        + ", a sinusoid of amplitude A shows a peak A). The shaper takes the first "
        "mode from {a1u_mm:.3f} mm to {a1z_mm:.3f} mm ({red_pct:.0f} % less); the third mode goes from "
        "{a3u_mm:.3f} mm to {a3z_mm:.3f} mm"
        + (
            " — a two-impulse shaper cancels one frequency, as the thesis found for its second mode."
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
    # ZV sensitivity (§4.3.3)
    cf = np.round(np.arange(0.5, st.frequency_curve_max + 1e-9, st.frequency_curve_step), 6)
    fc = fill_frequency_curve(ctx.rig, cf, max_fill_m=ctx.max_fill_m)
    s.fig(
        "fig-4-9-frequency-vs-fill",
        fill_frequency_plot(fc),
        "First slosh frequency against the fill (thesis [[Fig. 4-9]]): it falls steeply below the design "
        "fill and saturates above it at the deep-water limit of {deep_hz:.3f} Hz. The liquid model is "
        "evaluated where the fill fits in the tank; the analytic law beyond.",
        deep_hz=float(np.sqrt(9.81 * np.pi / _tank_m(ctx.rig).length_m) / (2 * np.pi)),
    )
    s.curve("frequency_vs_fill", *fc.rows())
    curve = robustness(
        ctx.rig,
        {NAME_UNSHAPED: None, NAME_ZV: zv},
        normalized_fills=ctx.normalized_fills(ctx.fill_m),
        duration_s=st.duration_s,
    )
    ctx.cache["zv_robustness"] = curve
    band = (curve.normalized_fill >= 0.5 - 1e-9) & (curve.normalized_fill <= 1.0 + 1e-9)
    ctx.cache["unshaped_worst_mm"] = float(np.max(curve.unshaped_residual_slosh_m[band]) * 1e3)
    hi = float(curve.normalized_fill[-1])
    s.fig(
        "fig-4-10-zv-robustness",
        robustness_plot(curve, "absolute", title="ZV: residual slosh vs fill"),
        "Residual slosh of the ZV shaper and the unshaped move as the fill changes (thesis [[Fig. 4-10]]). "
        "The sweep stops at {hi:.2f} of the design fill, where the tank ({wall_cm:.3g} cm) is nearly full "
        "(the thesis's numerical sweep ignored the wall).",
        hi=hi,
        wall_cm=_tank_m(ctx.rig).wall_height_m * 100,
    )
    s.fig(
        "fig-4-11-zv-percent",
        robustness_plot(curve, "percent", title="ZV: residual relative to unshaped"),
        "The same as a percentage of the unshaped move at each fill (thesis [[Fig. 4-11]]): "
        "{pct_design:.0f} % at the design fill, {pct_lo:.0f} % at half of it.",
        pct_design=float(curve.percent_of_unshaped(NAME_ZV)[np.argmin(np.abs(curve.normalized_fill - 1))]),
        pct_lo=float(curve.percent_of_unshaped(NAME_ZV)[0]),
    )
    s.curve("robustness_zv", *curve.rows())
    ctx.add_summary(NAME_ZV, zr, zv, worst_m=curve.worst_residual_m(NAME_ZV, 0.5, 1.0))


def _s4_zvd(ctx: _Ctx, s: _Parts) -> None:
    from sloshshaper.analysis.robustness import robustness
    from sloshshaper.plotting.analysis import robustness_plot
    from sloshshaper.plotting.report import moves_figure

    st = ctx.settings
    plot_convergence = _need("sloshshaper.plotting.design", "plot_convergence")
    h5 = round(st.zvd_design_factor * ctx.fill_m, 6)
    if h5 >= ctx.max_fill_m:
        h5 = ctx.fill_m
    r = ctx.design(
        "zvd", "zvd", method="ga", fill_m=h5, pop_size=st.ga_population, generations=st.ga_generations
    )
    zvd = r.shaper.named(NAME_ZVD)
    ctx.cache["zvd_shaper"] = zvd
    zv5 = ctx.zv_design(h5).shaper.named(NAME_ZV)
    s.p(
        "A genetic algorithm (pymoo, real-coded; population {pop}, {gens} generations, seed {seed}; the "
        "thesis "
        "used {th_pop} × {th_gen}, [[Appendix B]]) designs a three-impulse shaper at {h_cm:.3g} cm against "
        "the weighted "
        "objective of [[eq. 4-4]]: residual at the design fill and at three quarters and half of it, "
        "relative "
        "to the unshaped move, plus the relative settling-time increase (weights {w1:.3g}, {w2:.3g}, "
        "{w3:.3g}, "
        "{w4:.3g}). {moves} simulated moves, {elapsed_s:.2f} s.",
        pop=st.ga_population,
        gens=st.ga_generations,
        th_pop=60,
        th_gen=20,
        seed=st.seed,
        h_cm=h5 * 100,
        w1=_weight(r, 0),
        w2=_weight(r, 1),
        w3=_weight(r, 2),
        w4=_weight(r, 3),
        moves=int(r.evaluations),
        elapsed_s=float(r.elapsed_s),
    )
    s.p(
        "Result (amplitude at time): {impulses}" + _merged_note(zvd, 3) + "; objective {obj:.3f}. For "
        "comparison the ZV shaper is enumerated at the same fill: {zv_a1:.3f} at once and "
        "{zv_a2:.3f} at {zv_t2:.2f} s.",
        impulses=_impulses(zvd),
        amplitudes=zvd.amplitudes.tolist(),
        times_s=zvd.times_s.tolist(),
        obj=float(r.objective),
        zv_a1=float(zv5.amplitudes[0]),
        zv_a2=float(zv5.amplitudes[1]),
        zv_t2=float(zv5.times_s[1]),
    )
    _terms_table(s, "zvd-terms", "Objective of the ZVD design broken into its terms ([[eq. 4-4]])", r)
    conv = plot_convergence(r.history, title="ZVD by GA: convergence")
    conv_ax = conv if hasattr(conv, "set_xlabel") else _fig_of(conv).axes[0]
    conv_ax.set_xlabel("generation [-]")  # a count: dimensionless, said so like every other axis here
    s.fig(
        "appendix-b-ga-convergence",
        conv,
        "Convergence of the GA (thesis [[Appendix B]] figure): best objective so far, population best "
        "and mean per generation.",
    )
    s.curve(
        "zvd_ga_history",
        ["generation", "moves", "best_objective", "population_mean"],
        [(h["generation"], h["moves"], h["best_objective"], h["population_mean"]) for h in r.history],
    )
    curve = robustness(
        ctx.rig,
        {NAME_UNSHAPED: None, NAME_ZV: zv5, NAME_ZVD: zvd},
        normalized_fills=ctx.normalized_fills(h5),
        design_fill_m=h5,
        duration_s=st.duration_s,
    )
    w_zv, w_zvd = curve.worst_residual_m(NAME_ZV, 0.5, 1.0), curve.worst_residual_m(NAME_ZVD, 0.5, 1.0)
    better = "below" if w_zvd < w_zv else "not below"
    thesis = ""
    if ctx.is_thesis_lab:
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
        robustness_plot(curve, "absolute", title="ZV, ZVD and unshaped vs fill"),
        "Residual slosh of the ZVD (GA), the ZV (enumeration) and the unshaped move over the fill, all "
        "designed at {h_cm:.3g} cm (thesis [[Fig. 4-12]]); the shaded band is half to full design fill.",
    )
    s.fig(
        "zvd-percent",
        robustness_plot(curve, "percent", title="ZV and ZVD relative to unshaped"),
        "The same relative to the unshaped move at each fill.",
    )
    s.curve("robustness_zv_zvd", *curve.rows())
    # table 4-1 at 0.75, 1.0, 1.25 x the rig's fill (3, 4, 5 cm on the lab rig)
    fills = [round(c * ctx.fill_m, 6) for c in (0.75, 1.0, 1.25)]
    fills = [f for f in fills if f < ctx.max_fill_m]
    tab = robustness(
        ctx.rig,
        {NAME_ZVD: zvd, NAME_ZV: zv5, NAME_UNSHAPED: None},
        fills_m=fills,
        design_fill_m=h5,
        duration_s=st.duration_s,
    )
    rows = []
    for name, key in ((NAME_ZVD, "ZVD"), (NAME_ZV, "ZV"), (NAME_UNSHAPED, "unshaped")):
        for j, f in enumerate(tab.fills_m):
            th = THESIS["table_4_1"][key][j] if ctx.is_thesis_lab and len(tab.fills_m) == 3 else (None, None)
            rows.append(
                (
                    name,
                    float(f * 100),
                    float(tab.residual(name)[j] * 100),
                    float(tab.percent_of_unshaped(name)[j]),
                    th[0],
                    th[1],
                )
            )
    s.table(
        "table-4-1",
        "Residual amplitude at three fills, form of thesis [[table 4-1]] (shapers designed at {h_cm:.3g} cm)",
        (
            "shaper",
            "fill [cm]",
            "residual, this model [cm]",
            "of unshaped [%]",
            "thesis numerical [cm]",
            "thesis experimental [cm]",
        ),
        rows,
        ("", ".3g", ".3f", ".0f", ".2f", ".2f"),
    )
    s.curve(
        "table_4_1",
        ["fill_m", *[f"{n}_residual_m" for n in ("zvd", "zv", "unshaped")]],
        np.column_stack(
            [tab.fills_m, tab.residual(NAME_ZVD), tab.residual(NAME_ZV), tab.residual(NAME_UNSHAPED)]
        ),
    )
    rig5 = ctx.rig.with_fill(h5)
    res5 = {
        NAME_UNSHAPED: ctx.simulate(None, rig=rig5),
        NAME_ZV: ctx.simulate(zv5, rig=rig5),
        NAME_ZVD: ctx.simulate(zvd, rig=rig5),
    }
    s.fig(
        "fig-4-18-moves-design-fill",
        moves_figure(res5, title=f"Moves at the design fill ({h5 * 100:.3g} cm)", show_voltage=False),
        "Unshaped, ZV and ZVD moves at the design fill (thesis [[Fig. 4-18]]).",
    )
    s.curve("moves_zvd_design_fill", *_series_rows(res5))
    j4 = int(np.argmin(np.abs(tab.fills_m - ctx.fill_m)))
    ctx.add_summary(
        NAME_ZVD,
        {
            "residual_slosh_m": tab.residual(NAME_ZVD)[j4],
            "peak_slosh_m": tab.peak_slosh_m[tab.index(NAME_ZVD), j4],
            "settling_time_s": tab.settling_time_s[tab.index(NAME_ZVD), j4],
        },
        zvd,
        note="designed at a higher fill",
    )


def _impulses(shaper: Any) -> str:
    """``"0.241 @ 0.00 s, 0.759 @ 0.14 s"``: the impulses of a shaper as shown in the report."""
    return ", ".join(f"{a:.3f} @ {t:.2f} s" for a, t in zip(shaper.amplitudes, shaper.times_s, strict=True))


def _merged_note(shaper: Any, designed: int) -> str:
    if len(shaper) < designed:
        return " (impulses that met on the controller grid are merged into one)"
    return ""


def _terms_table(s: _Parts, key: str, caption: str, r: Any) -> None:
    rows = [(name, t["weight"], t["value"], t["contribution"]) for name, t in r.terms.items()]
    rows.append(("total (the objective)", None, None, float(r.objective)))
    s.table(key, caption, ("term", "weight", "value", "contribution"), rows, ("v", ".3g", ".4g", ".4g"))


def _weight(r: Any, i: int) -> float | None:
    w = [t["weight"] for t in r.terms.values()]
    return float(w[i]) if i < len(w) else None


def _s5_dl(ctx: _Ctx, s: _Parts) -> None:
    from sloshshaper.analysis.robustness import robustness
    from sloshshaper.plotting.report import moves_figure

    st = ctx.settings
    lim = st.dl_peak_limit_m
    r = ctx.design(
        "dl", "dl", method="ga", peak_limit_m=lim, pop_size=st.ga_population, generations=st.ga_generations
    )
    retry = None
    if not r.feasible:  # the designer's own advice: more impulses; keep the design with the lower peak
        r5 = ctx.design(
            "dl5",
            "dl",
            method="ga",
            peak_limit_m=lim,
            pop_size=st.ga_population,
            generations=st.ga_generations,
            n_impulses=5,
        )
        retry = (r, r5)
        if r5.feasible or r5.metrics["peak_slosh_m"] < r.metrics["peak_slosh_m"]:
            r = r5
    dl = r.shaper.named(NAME_DL)
    designed = 5 if retry is not None and r is retry[1] else 3
    ctx.cache["dl_shaper"] = dl
    un = ctx.unshaped()
    dr = ctx.simulate(dl)
    peak = metric_value(dr, "peak_slosh_m")
    met = bool(peak <= lim * (1 + 1e-9))
    s.p(
        "A deflection-limiting shaper ([[§4.5]]) keeps the peak slosh over the whole move and every surface "
        "node under a limit — here {lim_mm:.0f} mm, against the {peak_un_mm:.1f} mm of the unshaped move — "
        "so the liquid cannot spill, with the weights {w1:.3g}, {w2:.3g}, {w3:.3g}, {w4:.3g} of [[eq. 4-4]] "
        "and the limit as a penalty (GA, population {pop}, {gens} generations).",
        lim_mm=lim * 1e3,
        peak_un_mm=metric_value(un, "peak_slosh_m") * 1e3,
        w1=_weight(r, 0),
        w2=_weight(r, 1),
        w3=_weight(r, 2),
        w4=_weight(r, 3),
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
        "Result (amplitude at time): {impulses}" + _merged_note(dl, designed) + ". Peak slosh "
        "{peak_mm:.1f} mm (limit met: {met}), residual {res_mm:.2f} mm against {res_un_mm:.2f} mm unshaped, "
        "settling time {ts:.2f} s (+{dts:.2f} s). The designer's verdict: {message}.",
        impulses=_impulses(dl),
        amplitudes=dl.amplitudes.tolist(),
        times_s=dl.times_s.tolist(),
        peak_mm=peak * 1e3,
        met=met,
        res_mm=metric_value(dr, "residual_slosh_m") * 1e3,
        res_un_mm=metric_value(un, "residual_slosh_m") * 1e3,
        ts=metric_value(dr, "settling_time_s"),
        dts=metric_value(dr, "settling_time_s") - metric_value(un, "settling_time_s"),
        message=str(r.message),
    )
    _terms_table(
        s,
        "dl-terms",
        "Objective of the DL design broken into its terms ([[eq. 4-4]] and the peak penalty)",
        r,
    )
    if ctx.is_thesis_lab:
        m = THESIS["dl_measured_cm"]
        s.p(
            "The thesis measured (float sensor, [[Fig. 4-19]]) an unshaped peak of {th_pk_un:.2g} cm and "
            "residual of {th_res_un:.2g} cm, and with its DL shaper {th_pk_dl:.2g} cm and "
            "{th_res_dl:.2g} cm, "
            "for {th_dt:.2f} s more rise time.",
            th_pk_un=m[0],
            th_res_un=m[1],
            th_pk_dl=m[2],
            th_res_dl=m[3],
            th_dt=THESIS["dl_rise_increase_s"],
        )
    s.fig(
        "fig-4-19-dl-move",
        moves_figure({NAME_UNSHAPED: un, NAME_DL: dr}, title="Deflection-limited shaper", peak_limit_m=lim),
        "The DL move against the unshaped one with the peak limit dashed (thesis [[Fig. 4-19]]); the wall "
        "node is drawn, the limit applies to every surface node.",
    )
    s.curve("moves_dl", *_series_rows({NAME_UNSHAPED: un, NAME_DL: dr}))
    curve = ctx.cache.get("zv_robustness")
    worst = None
    if curve is not None:
        rc = robustness(
            ctx.rig, {NAME_DL: dl}, fills_m=curve.fills_m, design_fill_m=ctx.fill_m, duration_s=st.duration_s
        )
        worst = rc.worst_residual_m(NAME_DL, 0.5, 1.0)
        ctx.cache["dl_robustness"] = rc
    ctx.add_summary(NAME_DL, dr, dl, worst_m=worst)


def _s6_pareto(ctx: _Ctx, s: _Parts) -> None:
    st = ctx.settings
    lim = st.dl_peak_limit_m
    h = ctx.fill_m
    r = ctx.design(
        "pareto",
        "dl",
        method="nsga2",
        peak_limit_m=lim,
        pop_size=st.nsga2_population,
        generations=st.nsga2_generations,
        fill_range_m=(0.5 * h, h),
        band_points=st.pareto_band_points,
    )
    front = r.pareto
    ctx.cache["pareto_front"] = front
    names = list(front.names)
    F = np.asarray(front.F)
    s.p(
        "NSGA-II (pymoo; population {pop}, {gens} generations) searches three-impulse shapers for the "
        "trade-off the weighted sums of the thesis hide: residual slosh at the design fill, settling-time "
        "increase and worst residual over half to full fill ({band_points} fills), with the {lim_mm:.0f} mm "
        "peak limit as a hard constraint. {n_front} designs are on the front ({moves} simulated moves, "
        "{elapsed_s:.1f} s); "
        "feasible designs found: {feasible}.",
        pop=st.nsga2_population,
        gens=st.nsga2_generations,
        lim_mm=lim * 1e3,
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
        front.plot(chosen=chosen),
        "Pareto front: residual vs settling-time increase (colour: worst residual over the fills) and the "
        "peak slosh of each member against the limit. The star is the member with the lowest weighted "
        "objective.",
        wide=True,
    )
    rows_d = front.to_rows(r.variable_names)
    s.curve("pareto_front", list(rows_d[0].keys()) if rows_d else names, [list(d.values()) for d in rows_d])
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


def _s7_closed_form(ctx: _Ctx, s: _Parts) -> None:
    get_family, sensitivity_curve, residual_vibration = _need(
        "sloshshaper.shapers", "get_family", "sensitivity_curve", "residual_vibration"
    )
    from sloshshaper.analysis.robustness import robustness
    from sloshshaper.plotting.report import sensitivity_beside_robustness_figure

    st = ctx.settings
    f1, z1 = ctx.first_mode()
    dt = float(ctx.rig.command.time_resolution_s)
    fams = {
        "ZV (closed-form)": "zv",
        "ZVD (closed-form)": "zvd",
        "ZVDD (closed-form)": "zvdd",
        "EI (closed-form)": "ei",
    }
    closed = {name: get_family(k)(f1, z1).digitized(dt).named(name) for name, k in fams.items()}
    sens = [
        sensitivity_curve(sh, f1, z1, ratio_range=(0.5, 1.5), points=401, label=name.split(" ")[0].lower())
        for name, sh in closed.items()
    ]
    s.p(
        "The closed-form shapers of the literature (ZV, ZVD, ZVDD, EI; Singer & Seering, Singhose) are "
        "designed at the first mode, {f1_hz:.4f} Hz with ζ = {zeta1:.4f}, and rounded to the {dt_s:.2f} s "
        "controller grid. The linear theory promises each a near-zero residual at the design point and a "
        "flat region around it (thesis [[Fig. 1-6]]); the simulated rig — motor saturation, friction, the "
        "liquid pushing back — decides what is left of that promise.",
        f1_hz=f1,
        zeta1=z1,
        dt_s=dt,
    )
    s.curve(
        "sensitivity_closed_form",
        ["frequency_ratio", *[c.label + "_vibration" for c in sens]],
        np.column_stack([sens[0].frequency_ratio, *[c.vibration for c in sens]]),
    )
    shapers: dict[str, Any] = dict(closed)
    if "zv_shaper" in ctx.cache:
        shapers[NAME_ZV] = ctx.cache["zv_shaper"]
    if "dl_shaper" in ctx.cache:
        shapers[NAME_DL] = ctx.cache["dl_shaper"]
    curve = robustness(
        ctx.rig, shapers, normalized_fills=ctx.normalized_fills(ctx.fill_m), duration_s=st.duration_s
    )
    # linear prediction: V(f_1(h)) of each shaper at the model's first frequency at each fill
    modes_z = []
    for h in curve.fills_m:
        m = ctx.rig.with_fill(float(h)).modes()
        modes_z.append(float(np.asarray(m.damping_ratios)[0]))
    pred = {
        n: np.array(
            [
                float(residual_vibration(sh, f, z))
                for f, z in zip(curve.natural_frequency_hz, modes_z, strict=True)
            ]
        )
        for n, sh in shapers.items()
    }
    s.fig(
        "closed-form-vs-simulated",
        sensitivity_beside_robustness_figure(
            sens,
            curve,
            predicted={k: v for k, v in pred.items() if k in ("ZV (closed-form)", "ZVD (closed-form)")},
        ),
        "Left: the linear theory, residual vibration against the ratio of the true to the modelled frequency "
        "(thesis [[Fig. 1-6]]). Right: the same shapers on the simulated rig across fills (points), with "
        "the linear prediction at each fill's first frequency (dashed). Where the motor saturates the "
        "prediction and the rig part ways — the reason the thesis designs by simulation.",
        wide=True,
    )
    s.curve("closed_form_robustness", *curve.rows())
    j = int(np.argmin(np.abs(curve.normalized_fill - 1.0)))
    band = (curve.normalized_fill >= 0.5 - 1e-9) & (curve.normalized_fill <= 1.0 + 1e-9)
    rows = []
    for n, sh in shapers.items():
        rows.append(
            (
                n,
                len(sh),
                float(sh.duration),
                float(100 * pred[n][j]),
                float(curve.percent_of_unshaped(n)[j]),
                float(np.max(curve.percent_of_unshaped(n)[band])),
                float(curve.settling_time_s[curve.index(n), j]),
            )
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
    for n, sh in closed.items():
        if n.startswith("ZVD") or n.startswith("EI"):
            ctx.summary.setdefault(
                n,
                {
                    "name": n,
                    "impulses": len(sh),
                    "residual_mm": 1e3 * curve.residual(n)[j],
                    "percent": float(curve.percent_of_unshaped(n)[j]),
                    "peak_mm": 1e3 * curve.peak_slosh_m[curve.index(n), j],
                    "settling_time_s": float(curve.settling_time_s[curve.index(n), j]),
                    "added_s": float(
                        curve.settling_time_s[curve.index(n), j] - curve.unshaped_settling_time_s[j]
                    ),
                    "worst_mm": 1e3 * curve.worst_residual_m(n, 0.5, 1.0),
                    "note": "closed-form",
                },
            )


def _s8_animation(ctx: _Ctx, s: _Parts) -> None:
    from sloshshaper.analysis.animation import free_surface_animation

    st = ctx.settings
    shapers: dict[str, Any] = {NAME_UNSHAPED: None}
    for key, name in (("zv_shaper", NAME_ZV), ("dl_shaper", NAME_DL)):
        if key in ctx.cache:
            shapers[name] = ctx.cache[key]
    if len(shapers) == 1 and "linear" in ctx.cache:
        shapers[NAME_LINEAR] = ctx.cache["linear"]
    anim = free_surface_animation(ctx.rig, shapers, duration_s=st.animation_duration_s, fps=st.animation_fps)
    s.gif = anim.to_gif()
    s.gif_caption = (
        "The free surface to true scale through the finite element surface nodes, and the cart on "
        "its track with its command (triangle), for {n_moves} moves at the design fill; "
        "{fps:.0f} frames per second over {dur_s:.1f} s."
    )
    s.v(
        n_moves=len(shapers),
        fps=st.animation_fps,
        dur_s=st.animation_duration_s,
        frames=int(anim.t_s.size),
        gif_kb=len(s.gif) / 1024,
    )
    s.p(
        "Side by side: " + ", ".join(shapers) + ". {frames} frames, {gif_kb:.0f} kB; the same file is "
        "animation.gif next to this report."
    )


SECTIONS: tuple[tuple[int, str, str, Callable[[_Ctx, _Parts], None]], ...] = (
    (1, "rig", "The rig and the tank; FE vs analytic frequencies; mode velocity fields", _s1_rig),
    (2, "unshaped", "The unshaped move and the linear ZV shaper: why it fails", _s2_unshaped),
    (3, "zv", "ZV shaper by enumeration", _s3_zv),
    (4, "zvd", "ZVD shaper by genetic algorithm: robustness to the fill", _s4_zvd),
    (5, "dl", "Deflection-limited shaper: no spill", _s5_dl),
    (6, "pareto", "Pareto front: residual vs move time vs robustness", _s6_pareto),
    (7, "closed-form", "Closed-form shapers for comparison", _s7_closed_form),
    (8, "animation", "Free-surface animation", _s8_animation),
)


def _highlights(ctx: _Ctx) -> tuple[tuple[str, ...], dict[str, Any]]:
    """A few plain sentences for the reader in a hurry, from the summary rows (every number traced)."""
    rows = ctx.summary
    un = rows.get(NAME_UNSHAPED)
    if un is None:
        return (), {}
    out: list[str] = []
    v: dict[str, Any] = {
        "un_res_mm": un["residual_mm"],
        "un_peak_mm": un["peak_mm"],
        "un_ts_s": un["settling_time_s"],
        "fill_cm": ctx.fill_m * 100,
        "freeboard_mm": (ctx.max_fill_m / 0.95 - ctx.fill_m) * 1e3,
    }
    out.append(
        "Unshaped, the move settles in {un_ts_s:.2f} s and leaves {un_res_mm:.2f} mm of slosh at the "
        "wall; the surface peaks at {un_peak_mm:.1f} mm against {freeboard_mm:.0f} mm of freeboard "
        "({fill_cm:.3g} cm fill)."
    )
    if NAME_LINEAR in rows:
        v["lin_pct"] = rows[NAME_LINEAR]["percent"]
        if abs(v["lin_pct"] - 100.0) <= 5.0:
            out.append(
                "The textbook ZV shaper does nothing on this rig ({lin_pct:.0f} % of the unshaped "
                "slosh): the saturated motor cannot follow it (section two)."
            )
        else:
            out.append("The textbook ZV shaper leaves {lin_pct:.0f} % of the unshaped slosh (section two).")
    shaped = [r for r in rows.values() if r["name"] not in (NAME_UNSHAPED, NAME_LINEAR)]
    if shaped:
        best = min(shaped, key=lambda r: r["residual_mm"])
        v.update(
            best_name=best["name"],
            best_res_mm=best["residual_mm"],
            best_pct=best["percent"],
            best_added_s=best["added_s"],
        )
        out.append(
            "Lowest residual at this fill: {best_name}, {best_res_mm:.2f} mm ({best_pct:.0f} % of "
            "unshaped) for {best_added_s:+.2f} s of move time."
        )
    robust = [r for r in shaped if r["worst_mm"] is not None]
    if robust and "unshaped_worst_mm" in ctx.cache:
        rb = min(robust, key=lambda r: r["worst_mm"])
        v.update(rob_name=rb["name"], rob_worst_mm=rb["worst_mm"], un_worst_mm=ctx.cache["unshaped_worst_mm"])
        out.append(
            "Most robust when the tank is half to fully filled: {rob_name}, worst residual "
            "{rob_worst_mm:.2f} mm (unshaped: up to {un_worst_mm:.2f} mm)."
        )
    if NAME_DL in rows:
        d = rows[NAME_DL]
        lim_mm = ctx.settings.dl_peak_limit_m * 1e3
        v.update(
            dl_peak_mm=d["peak_mm"], dl_limit_mm=lim_mm, dl_res_mm=d["residual_mm"], dl_added_s=d["added_s"]
        )
        if d["peak_mm"] <= lim_mm * (1 + 1e-9):
            out.append(
                "Spill guard: the deflection-limited shaper keeps the peak at {dl_peak_mm:.1f} mm (limit "
                "{dl_limit_mm:.0f} mm) with {dl_res_mm:.2f} mm residual, for {dl_added_s:+.2f} s."
            )
        else:
            out.append(
                "Spill guard: in this run the deflection-limited design did not meet its limit — peak "
                "{dl_peak_mm:.1f} mm against {dl_limit_mm:.0f} mm (section five says what it reached)."
            )
            front = ctx.cache.get("pareto_front")
            if front is not None and front.feasible and len(front):
                names = list(front.names)
                dts = np.asarray(front.F)[:, names.index("settling_increase_s")]
                v.update(pf_n=len(front), pf_fastest_s=float(np.min(dts)))
                out.append(
                    "The Pareto search (section six) did find {pf_n} designs within the limit; the "
                    "fastest adds {pf_fastest_s:+.2f} s to the move."
                )
    return tuple(out), v


def _summary(ctx: _Ctx) -> tuple[Table | None, tuple[Figure, ...]]:
    if not ctx.summary:
        return None, ()
    rows = []
    for r in ctx.summary.values():
        rows.append(
            (
                r["name"],
                r["impulses"],
                r["residual_mm"],
                r["percent"],
                r["peak_mm"],
                r["settling_time_s"],
                r["added_s"],
                r["worst_mm"],
                r["note"] or "—",
            )
        )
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
        tuple(rows),
        ("", "d", ".2f", ".0f", ".1f", ".2f", "+.2f", ".2f", ""),
    )
    from sloshshaper.plotting.report import figure_png, summary_figure

    fig = summary_figure(list(ctx.summary.values()), title=f"Moves at {ctx.fill_m * 100:.3g} cm fill")
    return table, (
        Figure(
            "summary",
            "Residual slosh, peak slosh and settling time of every move at the "
            "rig's fill (colours: unshaped gray, ZV blue, ZVD orange, DL green).",
            figure_png(fig, dpi=ctx.settings.figure_dpi),
        ),
    )


def _is_thesis_lab(rig: Any) -> bool:
    """True only for the thesis's rig itself (every parameter equal): thesis numbers are shown beside."""
    try:
        from sloshshaper.rig import preset

        return bool(rig == preset("thesis-lab"))
    except Exception:  # a rig object that does not compare: show no thesis columns
        return False


def build_report(
    rig: Any,
    *,
    settings: ReportSettings | None = None,
    source: str = "preset thesis-lab",
    progress: Callable[[str], None] | None = None,
    sections: tuple[int, ...] | None = None,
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
    sections : tuple of int, optional
        Compute only these sections (the others are listed as skipped); default all.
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
    st = settings or ReportSettings.full()
    say = progress or (lambda _msg: None)
    t_start = time.perf_counter()
    ctx = _Ctx(rig=rig, settings=st, is_thesis_lab=_is_thesis_lab(rig), progress=say)
    out: list[Section] = []
    for number, key, title, fn in SECTIONS:
        t0 = time.perf_counter()
        parts = _Parts(ctx)
        status, notes = "ok", ()
        if sections is not None and number not in sections:
            status, notes = "unavailable", ("skipped in this run (--sections)",)
        else:
            try:
                fn(ctx, parts)
            except _Missing as exc:
                status, notes = "unavailable", (str(exc),)
            except Exception as exc:  # a failing section must not take the report down with it
                status, notes = "error", (f"{type(exc).__name__}: {exc}",)
                if os.environ.get("SLOSHSHAPER_REPORT_DEBUG"):
                    raise
        elapsed = time.perf_counter() - t0
        if status != "ok":
            parts = _Parts(ctx)
        out.append(
            Section(
                number=number,
                key=key,
                title=title,
                status=status,
                paragraphs=tuple(parts.paragraphs),
                values=parts.values,
                figures=tuple(parts.figures),
                tables=tuple(parts.tables),
                curves=tuple(parts.curves),
                notes=notes,
                elapsed_s=elapsed,
                gif=parts.gif,
                gif_caption=parts.gif_caption,
            )
        )
        say(f"section {number} ({key}): {status} in {elapsed:.1f} s" + (f" — {notes[0]}" if notes else ""))
    summary, sfigs = _summary(ctx)
    highlights, hvalues = _highlights(ctx)
    meta = {
        "rig": getattr(rig, "name", "custom"),
        "source": source,
        "mode": st.mode,
        "version": __version__,
        "created_utc": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "python": sys.version.split()[0],
        "command": command or "sloshshaper report" + (" --quick" if st.mode == "quick" else ""),
    }
    attachments = {}
    try:
        from sloshshaper.io.config import rig_to_toml

        attachments["rig.toml"] = rig_to_toml(rig)
    except (ImportError, AttributeError, TypeError, ValueError) as exc:
        say(f"rig.toml not written: {exc}")
    return ReportData(
        title="Input shapers for liquid slosh — report",
        meta=meta,
        settings=st.to_dict(),
        summary=summary,
        summary_figures=sfigs,
        highlights=highlights,
        highlight_values=hvalues,
        attachments=attachments,
        sections=tuple(out),
        elapsed_s=time.perf_counter() - t_start,
    )
