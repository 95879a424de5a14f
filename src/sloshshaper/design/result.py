"""`DesignResult`: a designed shaper with everything needed to judge it."""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from sloshshaper._repr import short_repr

if TYPE_CHECKING:
    from sloshshaper.analysis.robustness import RobustnessCurve
    from sloshshaper.design.drivers import ParetoFront
    from sloshshaper.design.enumeration import EnumerationSurface
    from sloshshaper.shapers import Shaper

__all__ = ["DesignResult"]


def _num(v: Any) -> float:
    """A metric as a float, NaN for an undefined (None) one."""
    return math.nan if v is None else float(v)


def _g(v: float, spec: str) -> str:
    """``format(v, spec)``, "n/a" for a metric undefined because the move did not settle."""
    return format(v, spec) if math.isfinite(v) else "n/a"


def _json_num(v: float) -> float | None:
    return v if math.isfinite(v) else None


def _robustness_columns(r: RobustnessCurve) -> dict[str, list[float | None]]:
    """The design's sweep as ``result.json`` columns (``robustness.csv`` has the same, fills_m as fill_m).

    The residual of a fill whose move did not settle is undefined: None.
    """
    ok = r.settled[0].tolist()
    return {
        "fills_m": r.fills_m.tolist(),
        "residual_m": [v if s else None for v, s in zip(r.residual_slosh_m[0].tolist(), ok, strict=True)],
        "unshaped_residual_m": r.unshaped_residual_slosh_m.tolist(),
        "peak_m": r.peak_slosh_m[0].tolist(),
        "unshaped_peak_m": r.unshaped_peak_slosh_m.tolist(),
    }


@dataclass(frozen=True, eq=False, repr=False)
class DesignResult:
    """A designed shaper, its objective broken into terms, and the reference it beat.

    Built by :func:`sloshshaper.design.design`; the fields are its constructor.

    Parameters
    ----------
    shaper : Shaper
        The design (times on the controller grid).
    kind, method : str
        ``zv``/``zvd``/``dl``/``custom`` and ``grid``/``ga``/``de``/``nsga2``.
    fill_m : float
        Design fill, m.
    x : tuple of float
        Design vector, named by ``variable_names``.
    variable_names : tuple of str
        The name of each design variable (amplitudes, times in s, ``kp_v_per_m``).
    kp_v_per_m : float or None
        Designed controller gain (when Kp was a variable).
    objective : float
        Objective value (penalties included).
    terms : dict
        ``name -> {"weight", "value", "contribution"}``; Σ contribution = objective.
    feasible : bool
        Every constraint met (peak limit, no spill, settled).
    message : str
        What the constraints came to, in words (the best peak reached when infeasible).
    metrics, unshaped : dict
        Shaped and unshaped metrics at the design fill (``simulate --json`` keys).
    heights_m : tuple of float
        Every fill the objective evaluated (design fill first).
    metrics_by_height, unshaped_by_height : tuple of dict
        The same metrics at each of ``heights_m``.
    evaluations : int
        Simulated moves, unshaped reference and robustness sweep included.
    history : tuple of dict
        One row per population evaluated: generation, moves, best_objective,
        population_best, population_mean, feasible_fraction.
    surface : EnumerationSurface or None
        Residual surface (grid method, 2 variables).
    pareto : ParetoFront or None
        Front of the multi-objective run.
    robustness : RobustnessCurve or None
        Dense sweep over fills after the design: one row, the design (named
        ``"<kind>-designed"``), beside the unshaped move at each fill (thesis Fig. 4-12).
    peak_limit_m : float or None, optional
        The peak-slosh limit the design was held to, m (None: no limit).
    seed : int or None, optional
        Random seed of a stochastic method (None for ``grid``).
    elapsed_s : float, optional
        Wall-clock time the design took, s.
    plant : str, optional
        Label of the plant the design simulated on.
    extras : dict, optional
        Further keys merged into :meth:`to_dict` (empty by default; :func:`design` puts the
        mode set there, ``mode_set``).
    degenerate : str, optional
        Why the design is degenerate, a near-step plus a late nudge
        (:mod:`sloshshaper.design.degenerate`); empty when it is not.
    design_move : dict, optional
        The move designed for, the horizon and time bounds (s), the lowest design mode's
        period (s) and which time the objective counted (``added_time_s`` for a profile).
    """

    shaper: Shaper
    kind: str
    method: str
    fill_m: float
    x: tuple[float, ...]
    variable_names: tuple[str, ...]
    kp_v_per_m: float | None
    objective: float
    terms: dict[str, dict[str, float]]
    feasible: bool
    message: str
    metrics: dict[str, Any]
    unshaped: dict[str, Any]
    heights_m: tuple[float, ...]
    metrics_by_height: tuple[dict[str, Any], ...]
    unshaped_by_height: tuple[dict[str, Any], ...]
    evaluations: int
    history: tuple[dict[str, float], ...]
    peak_limit_m: float | None = None
    seed: int | None = None
    elapsed_s: float = 0.0
    surface: EnumerationSurface | None = None
    pareto: ParetoFront | None = None
    robustness: RobustnessCurve | None = None
    plant: str = ""
    extras: dict[str, Any] = field(default_factory=dict)
    degenerate: str = ""
    design_move: dict[str, Any] = field(default_factory=dict)

    def __repr__(self) -> str:
        return short_repr(
            self,
            kind=self.kind,
            method=self.method,
            fill_m=self.fill_m,
            impulses=self.shaper.amplitudes.size,
            duration_s=self.shaper.duration,
            objective=self.objective,
            feasible=self.feasible,
            evaluations=self.evaluations,
        )

    @property
    def residual_ratio(self) -> float:
        """Residual at the design fill relative to the unshaped move."""
        return _num(self.metrics["residual_slosh_m"]) / _num(self.unshaped["residual_slosh_m"])

    @property
    def settling_increase_s(self) -> float:
        """Settling-time increase over the unshaped move at the design fill, s."""
        return _num(self.metrics["settling_time_s"]) - _num(self.unshaped["settling_time_s"])

    def shaper_dict(self) -> dict[str, Any]:
        """Shaper JSON (``Shaper.from_dict`` and ``simulate --shaper-file`` read it).

        Returns
        -------
        dict
            The shaper's ``to_dict`` keys plus ``name`` (``"<kind>-designed"``),
            ``allow_negative``, ``design_fill_m`` and, when Kp was designed, ``kp_v_per_m``.
        """
        d: dict[str, Any] = {"name": f"{self.kind}-designed"}
        d.update(self.shaper.to_dict())
        d["allow_negative"] = bool(self.shaper.allow_negative)
        d["design_fill_m"] = self.fill_m
        if self.kp_v_per_m is not None:
            d["kp_v_per_m"] = self.kp_v_per_m
        return d

    def to_dict(self) -> dict[str, Any]:
        """The ``design --json`` object: shaper, objective, terms, metrics, unshaped, evaluations, ...

        Returns
        -------
        dict
            Plain JSON types; ``pareto`` and ``robustness`` only when the result has them,
            then ``extras`` merged in.
        """
        d: dict[str, Any] = {
            "shaper": self.shaper.to_dict(),
            "objective": self.objective,
            "terms": self.terms,
            "metrics": self.metrics,
            "unshaped": self.unshaped,
            "evaluations": self.evaluations,
            "kind": self.kind,
            "method": self.method,
            "plant": self.plant,
            "fill_m": self.fill_m,
            "design_vector": dict(zip(self.variable_names, self.x, strict=True)),
            "residual_ratio": _json_num(self.residual_ratio),
            "settling_increase_s": _json_num(self.settling_increase_s),
            "feasible": self.feasible,
            "message": self.message,
            "peak_limit_m": self.peak_limit_m,
            "seed": self.seed,
            "heights_m": list(self.heights_m),
            "metrics_by_height": [
                dict(fill_m=h, **m) for h, m in zip(self.heights_m, self.metrics_by_height, strict=True)
            ],
            "unshaped_by_height": [
                dict(fill_m=h, **m) for h, m in zip(self.heights_m, self.unshaped_by_height, strict=True)
            ],
            "elapsed_s": self.elapsed_s,
            "degenerate": bool(self.degenerate),
            "degenerate_reason": self.degenerate or None,
            "design_move": self.design_move,
        }
        if self.kp_v_per_m is not None:
            d["kp_v_per_m"] = self.kp_v_per_m
        if self.pareto is not None:
            d["pareto"] = self.pareto.to_rows(self.variable_names)
            d["pareto_feasible"] = self.pareto.feasible
        if self.robustness is not None:
            d["robustness"] = _robustness_columns(self.robustness)
        d.update(self.extras)
        return d

    def history_csv(self) -> str:
        """Convergence history as CSV text (one row per evaluated population).

        Returns
        -------
        str
            Header ``generation,moves,best_objective,population_best,population_mean,
            feasible_fraction`` and one line per row of ``history``.
        """
        buf = io.StringIO()
        cols = [
            "generation",
            "moves",
            "best_objective",
            "population_best",
            "population_mean",
            "feasible_fraction",
        ]
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols)
        for row in self.history:
            w.writerow([row[c] if isinstance(row[c], int) else f"{row[c]:.9g}" for c in cols])
        return buf.getvalue()

    def summary(self) -> str:
        """A few human-readable lines.

        Returns
        -------
        str
            Impulses, residual and peak slosh (mm) and settling time against the unshaped
            move, the objective by term, and the constraint message if any.
        """
        m, u = self.metrics, self.unshaped
        sh = self.shaper
        r_mm, ru_mm = _num(m["residual_slosh_m"]) * 1e3, _num(u["residual_slosh_m"]) * 1e3
        p_mm, pu_mm = m["peak_slosh_m"] * 1e3, u["peak_slosh_m"] * 1e3
        imp = ", ".join(f"{a:.4g} @ {t:.4g} s" for a, t in zip(sh.amplitudes, sh.times_s, strict=True))
        lines = [
            f"{self.kind.upper()} shaper by {self.method} at fill {self.fill_m:.4g} m "
            f"({self.evaluations} simulated moves, {self.elapsed_s:.2f} s)",
            f"  impulses        {imp}" + (f"   Kp {self.kp_v_per_m:.3g} V/m" if self.kp_v_per_m else ""),
            f"  residual slosh  {_g(r_mm, '.3g')} mm   (unshaped {_g(ru_mm, '.3g')} mm, "
            f"{_g(100 * self.residual_ratio, '.0f')} %)",
            f"  settling time   {_g(_num(m['settling_time_s']), '.3g')} s   (unshaped "
            f"{_g(_num(u['settling_time_s']), '.3g')} s, {_g(self.settling_increase_s, '+.3g')} s)",
            f"  peak slosh      {p_mm:.3g} mm   (unshaped {pu_mm:.3g} mm)",
            f"  objective       {self.objective:.4g} = "
            + " + ".join(
                f"{t['contribution']:.3g} [{n}]" for n, t in self.terms.items() if t["contribution"]
            ),
        ]
        mv = self.design_move
        if mv:
            added = mv.get("added_time_s")
            lines.insert(4, f"  design move     {mv['move']}, {mv['duration_s']:.3g} s simulated"
                         + ("" if added is None else f", the shaper adds {added:+.3g} s to its end"))
            if "max_duration_s" in mv:
                lines.insert(5, f"  longest shaper  {mv['max_duration_s']:.4g} s: {mv['max_duration_rule']}")
        if "mode_set" in self.extras:
            lines.append(f"  mode set        {self.extras['mode_set']['text']}")
        if self.message:
            lines.append(f"  {self.message}")
        return "\n".join(lines)

    def plot(self, which: str = "all", **kw):
        """Figures of this result (delegates to :mod:`sloshshaper.plotting.design`).

        Parameters
        ----------
        which : str, optional
            ``"all"`` (dict name → Figure), ``"surface"``, ``"slice"``,
            ``"convergence"``, ``"pareto"``, ``"robustness"``.
        **kw
            Passed on to :func:`~sloshshaper.plotting.design.design_plot` (which takes no
            further options today).

        Returns
        -------
        dict of str to matplotlib.figure.Figure, or matplotlib.figure.Figure
            Every figure this result has for ``"all"``, else the one asked for.
        """
        from sloshshaper.plotting.design import design_plot

        return design_plot(self, which=which, **kw)
