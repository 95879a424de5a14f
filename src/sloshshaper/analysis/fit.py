"""Identification: tune the rig model to recorded runs (thesis §3.2, done properly).

The thesis tuned its model by hand (§3.2.1: C1 −10 %, C2 +10 %; §3.2.2: ζ_K = 0.0025 s
"by trial and error") and noted that a more rigorous procedure could be used. This
module is that procedure.

Least squares over all runs
---------------------------
:func:`fit` minimises, with :func:`scipy.optimize.least_squares` (trust-region
reflective, bounds), the stacked residual over every run r and channel c

.. math:: \rho_{r,c,k} = \frac{y^{model}_{r,c}(t_k;\\,p) - y^{meas}_{r,c}(t_k)}{s_{r,c}\\,\\sqrt{N_r}},
          \\qquad \\mathrm{cost} = \tfrac12 \\sum \rho^2,

with the closed-loop model of each run (its shaper or recorded command, its distance and
fill, :func:`sloshshaper.analysis.compare.run_setup`). Channels: the cart position
(scale ``s = |distance|``) and, for runs with liquid, the wall water level (scale
``s = max |η_meas|``, at least 1 mm). Dividing by the measurement scale and by √N gives
each channel of each run the weight of its mean squared *relative* error, whatever its
units, length or sample rate; ``weights`` multiplies the two channels (default 1, 1).

Parameters (names as in the rig TOML; :data:`PARAMETERS`): ``t1``, ``t2`` (motor tuning
factors), ``mu`` (Coulomb), ``static`` (static limit μ_s; fitted as the ratio μ_s/μ ≥ 1
so the rig's constraint μ_s ≥ μ always holds), ``damping`` (ζ_K, s, or the modal ratio
when the rig uses one), ``freq_scale`` (the rig's ``[liquid] frequency_scale``, a
multiplier on every slosh frequency of the liquid model: the thesis saw the measured
period drift from the model's, §3.2.2), and optionally ``kp``, ``mass``.
Every parameter is a field of the rig, and each residual simulates the rig exactly as
:meth:`sloshshaper.rig.Rig.modes` and the simulator see it, so the tuned rig — in memory
or written by ``--out`` and read back — reproduces the fitted model. In particular
``freq_scale`` multiplies the retained modes' frequencies and the damping follows the
*scaled* frequencies (ζ_n = ζ_K·s·ω_n/2 with ζ_K; a modal ``damping_ratio`` stays as
it is): the fit identifies the physical frequency, and ζ_K is the physical damping
coefficient of C = ζ_K·K (thesis eq. 2-19).
Internally each parameter is divided by its start value, so the optimiser works on
numbers near 1; the Jacobian is by forward differences with a relative step 1e-3 (large
enough to step over the located stick–slip switching events).

Standard errors are the usual linearisation at the solution,
``cov = (JᵀJ)⁻¹·s²`` with ``s² = Σρ²/(M − P)``, mapped back to physical units (for
``static`` by the delta method through μ_s = ratio·μ). They treat the weighted
residuals as independent with equal variance — true for white sensor noise, optimistic
for model error, which is correlated in time. On synthetic runs of the thesis rig
(0.5 count noise, quantized) the actual errors are 0.9–2.2 standard errors rms over six
seeds (``tests/test_fit.py``): the standard errors are right to within a factor ~2.
The result also gives the parameter correlation matrix and the condition number of
the column-normalised Jacobian: large values mean the runs cannot tell some
parameters apart.

Identifiability (what the runs must contain)
--------------------------------------------
* ``t1`` (C1) sets the force per volt: while saturated the cart accelerates with
  C1·V_sat/M, unsaturated the loop gain is C1·Kp. ``t1`` and ``kp`` are therefore only
  separable from runs that contain both phases — fit ``kp`` only with several distances.
* ``t2`` (C2) sets the slope of the saturated cruise (terminal velocity
  (C1·V_sat − μN)/C2); ``mu`` shifts that velocity by μN/C2 — about 1.5 % on the thesis
  rig — and is separated from ``t2`` by runs of different distance (different cruise
  lengths) and by a run without liquid (different N).
* ``static`` only shows in the final rest offset (≈ μ_s N/(C1 Kp) for the P loop, a few
  mm) and in when the cart sticks; it is the worst-conditioned parameter.
* ``damping`` and ``freq_scale`` come from the free decay of the water level after the
  cart stops (see also :func:`free_decay`).

:func:`fit_motor` is the thesis §3.2.1 step alone: motor and friction from runs without
liquid (the cart position only).

References
----------
.. [1] Thesis §3.2 (tuning), appendix A (values); ``reference/thesis-input-shapers-liquid-slosh.txt``.
.. [2] J. Nocedal and S. J. Wright, *Numerical Optimization*, 2nd ed., Springer 2006, §10
   (nonlinear least squares, Gauss-Newton covariance).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.io.runs import Calibration, Run

__all__ = [
    "DEFAULT_PARAMS",
    "PARAMETERS",
    "Estimate",
    "FitResult",
    "FreeDecay",
    "ParameterSpec",
    "cart_stop_time",
    "fit",
    "fit_motor",
    "free_decay",
    "parse_params",
    "synthetic_run",
]


@dataclass(frozen=True)
class ParameterSpec:
    """One identifiable parameter: where it lives in the rig and its absolute bounds."""

    name: str
    section: str
    field: str
    lo: float
    hi: float
    unit: str
    description: str
    aliases: tuple[str, ...] = ()


#: The parameters ``fit`` knows (names = rig TOML keys; aliases accepted on the command line).
PARAMETERS: dict[str, ParameterSpec] = {
    p.name: p
    for p in (
        ParameterSpec("t1", "motor", "t1", 0.05, 5.0, "", "volt tuning factor (C1)"),
        ParameterSpec("t2", "motor", "t2", 0.05, 5.0, "", "back-emf tuning factor (C2)"),
        ParameterSpec("mu", "friction", "mu", 1e-5, 0.5, "", "Coulomb friction coefficient"),
        ParameterSpec("static", "friction", "mu_static", 1.0, 50.0, "",
                      "static friction limit coefficient μ_s (fitted as μ_s/μ in [1, 50])", ("mu_static",)),
        ParameterSpec("damping", "liquid", "zeta_k_s", 1e-6, 0.05, "s",
                      "liquid damping ζ_K (or the modal ratio when the rig sets damping_ratio)",
                      ("zeta_k_s", "damping_ratio")),
        ParameterSpec("freq_scale", "liquid", "frequency_scale", 0.7, 1.3, "",
                      "multiplier on every slosh frequency ([liquid] frequency_scale)",
                      ("frequency_scale",)),
        ParameterSpec("kp", "controller", "kp_v_per_m", 0.1, 1000.0, "V/m", "controller gain",
                      ("kp_v_per_m",)),
        ParameterSpec("mass", "cart", "mass_kg", 0.01, 100.0, "kg", "cart mass", ("mass_kg",)),
    )
}
_ALIAS = {a: p.name for p in PARAMETERS.values() for a in (p.name, *p.aliases)}

#: What ``sloshshaper fit`` fits when ``--params`` is not given.
DEFAULT_PARAMS = ("t1", "t2", "mu", "static", "damping", "freq_scale")

#: Relative forward-difference step of the Jacobian (on parameters scaled to ~1).
DIFF_STEP = 1e-3


def parse_params(text: str | Sequence[str]) -> tuple[str, ...]:
    """``"t1,t2,mu"`` → ``("t1", "t2", "mu")``; unknown or repeated names are an error.

    Examples
    --------
    >>> parse_params("t1, t2, zeta_k_s")
    ('t1', 't2', 'damping')
    """
    items = [s.strip() for s in (text.split(",") if isinstance(text, str) else text)]
    out: list[str] = []
    for it in items:
        if not it:
            continue
        name = _ALIAS.get(it.lower())
        if name is None:
            raise SloshshaperError(
                f"unknown parameter {it!r} in params; accepted: {', '.join(PARAMETERS)}"
            )
        if name in out:
            raise SloshshaperError(f"parameter {it!r} given twice in params")
        out.append(name)
    if not out:
        raise SloshshaperError("params must name at least one parameter, e.g. t1,t2,mu")
    return tuple(out)


# ---------------------------------------------------------------------------- parameter <-> rig

def _damping_field(rig: Any) -> str:
    return "damping_ratio" if rig.liquid.damping_ratio is not None else "zeta_k_s"


#: Bounds of ``damping`` when the rig uses one modal damping ratio instead of ζ_K.
DAMPING_RATIO_BOUNDS = (1e-6, 0.5)


def _bounds(rig: Any, name: str) -> tuple[float, float]:
    """Absolute bounds of ``name`` for this rig (``static``: of the ratio μ_s/μ)."""
    if name == "damping" and _damping_field(rig) == "damping_ratio":
        return DAMPING_RATIO_BOUNDS
    spec = PARAMETERS[name]
    return spec.lo, spec.hi


def _get(rig: Any, name: str) -> float:
    spec = PARAMETERS[name]
    if name == "static":
        return float(rig.friction.static_coefficient)
    if name == "damping":
        return float(getattr(rig.liquid, _damping_field(rig)))
    return float(getattr(getattr(rig, spec.section), spec.field))


def _apply(rig: Any, values: dict[str, float]) -> tuple[Any, float]:
    """(rig with ``values`` set, its ``liquid.frequency_scale``). ``values['static']`` is μ_s.

    Every parameter, ``freq_scale`` included, is a rig field; the second element is kept
    for callers that unpack a pair.
    """
    changes: dict[str, dict[str, float]] = {}
    for name, v in values.items():
        spec = PARAMETERS[name]
        fld = _damping_field(rig) if name == "damping" else spec.field
        changes.setdefault(spec.section, {})[fld] = float(v)
    out = rig
    for section, ch in changes.items():
        out = dataclasses.replace(out, **{section: dataclasses.replace(getattr(out, section), **ch)})
    return out, float(out.liquid.frequency_scale)


# ---------------------------------------------------------------------------- results

@dataclass(frozen=True)
class Estimate:
    """One fitted parameter: value, standard error, start value and bounds (physical units)."""

    name: str
    value: float
    stderr: float
    start: float
    lo: float
    hi: float
    at_bound: bool

    @property
    def relative_stderr(self) -> float:
        return self.stderr / abs(self.value) if self.value else math.inf

    def to_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "stderr": self.stderr if math.isfinite(self.stderr) else None,
            "start": self.start,
            "bounds": [self.lo, self.hi],
            "at_bound": self.at_bound,
        }


@dataclass(frozen=True, eq=False)
class FitResult:
    """Outcome of :func:`fit`: the tuned rig, estimates, costs and conditioning.

    ``rig`` holds every fitted parameter (``freq_scale`` as ``rig.liquid.frequency_scale``):
    simulating it — or the file :meth:`to_toml` writes — reproduces the fitted model.
    """

    rig: Any
    start_rig: Any
    estimates: dict[str, Estimate]
    cost_before: float
    cost_after: float
    correlation: np.ndarray
    condition_number: float
    n_residuals: int
    nfev: int
    success: bool
    message: str
    runs: tuple[str, ...]
    rms_before: dict = field(default_factory=dict)
    rms_after: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    njev: int = 0

    @property
    def model_evaluations(self) -> int:
        """Residual evaluations including those of the finite-difference Jacobians."""
        return self.nfev + self.njev * len(self.estimates)

    @property
    def params(self) -> tuple[str, ...]:
        return tuple(self.estimates)

    @property
    def freq_scale(self) -> float:
        """The tuned rig's ``liquid.frequency_scale`` (1 unless fitted or set in the start rig)."""
        return float(self.rig.liquid.frequency_scale)

    def modes_for(self, rig: Any | None = None) -> Any:
        """The fitted model's modes for ``rig`` (default the tuned rig): ``rig.modes()``."""
        return (self.rig if rig is None else rig).modes()

    def first_frequency_hz(self) -> float:
        """First excited slosh frequency of the fitted model at the tuned rig's fill, Hz."""
        m = self.modes_for()
        return float(np.asarray(m.frequencies_hz)[np.asarray(m.excited)][0])

    def to_dict(self) -> dict[str, Any]:
        """The ``sloshshaper fit --json`` object."""
        return {
            "estimates": {k: e.to_dict() for k, e in self.estimates.items()},
            "cost_before": self.cost_before,
            "cost_after": self.cost_after,
            "rms_before": self.rms_before,
            "rms_after": self.rms_after,
            "first_frequency_hz": self.first_frequency_hz(),
            "condition_number": self.condition_number if math.isfinite(self.condition_number) else None,
            "correlation": {
                "params": list(self.estimates),
                "matrix": [[float(v) if math.isfinite(v) else None for v in row] for row in self.correlation],
            },
            "n_residuals": self.n_residuals,
            "nfev": self.nfev,
            "njev": self.njev,
            "model_evaluations": self.model_evaluations,
            "success": self.success,
            "message": self.message,
            "runs": list(self.runs),
            "notes": list(self.notes),
        }

    def to_toml(self) -> str:
        """The tuned rig as TOML (:func:`sloshshaper.io.config.rig_to_toml`), estimates in the header.

        Every fitted parameter is a key of the file (``freq_scale`` is ``[liquid]
        frequency_scale``), written at full precision, so ``simulate --config`` and
        ``design --config`` on it use the fitted model.
        """
        from sloshshaper.io.config import rig_to_toml

        text = rig_to_toml(self.rig)
        head = ["# tuned by `sloshshaper fit` on: " + ", ".join(self.runs)]
        for k, e in self.estimates.items():
            head.append(f"#   {k} = {e.value:.6g} ± {e.stderr:.2g}")
        return "\n".join(head) + "\n" + text


# ---------------------------------------------------------------------------- the fit

@dataclass
class _RunData:
    run: Run
    setup: Any
    x_scale: float
    level_scale: float


def _prepare(rig: Any, runs: Sequence[Run]) -> list[_RunData]:
    from sloshshaper.analysis.compare import run_setup

    out = []
    for run in runs:
        st = run_setup(rig, run)
        lvl_scale = max(float(np.max(np.abs(run.level_m))), 1e-3)
        out.append(_RunData(run, st, abs(st.distance_m), lvl_scale))
    return out


def _rig_for_run(base_run_rig: Any, values_rig: Any) -> Any:
    """The run's rig (fill, distance, liquid density) with the fitted sections of ``values_rig``."""
    return dataclasses.replace(
        base_run_rig,
        motor=values_rig.motor,
        friction=values_rig.friction,
        controller=values_rig.controller,
        cart=values_rig.cart,
        liquid=values_rig.liquid,
    )


def _residuals(rig: Any, data: Sequence[_RunData], weights: tuple[float, float],
               channels: str) -> tuple[np.ndarray, dict[str, dict[str, float]]]:
    from sloshshaper.analysis.compare import model_on_run

    parts = []
    rms: dict[str, dict[str, float]] = {}
    for d in data:
        rr = _rig_for_run(d.setup.rig, rig)
        st = dataclasses.replace(d.setup, rig=rr)
        # the run's rig simulated as it is: its own modes (frequency_scale and damping applied by
        # Rig.modes, the model's modes cached), exactly what `simulate --config tuned.toml` runs
        x, lvl, _ = model_on_run(st, d.run)
        n = d.run.t_s.size
        ex = x - d.run.x_m
        parts.append(weights[0] * ex / (d.x_scale * math.sqrt(n)))
        entry = {"x_rms_m": float(np.sqrt(np.mean(ex**2)))}
        if channels == "both" and d.setup.has_liquid:
            el = lvl - d.run.level_m
            parts.append(weights[1] * el / (d.level_scale * math.sqrt(n)))
            entry["level_rms_m"] = float(np.sqrt(np.mean(el**2)))
        key = d.run.label if d.run.label not in rms else f"{d.run.label}#{len(rms) + 1}"
        rms[key] = entry
    return np.concatenate(parts), rms


def fit(
    rig: Any,
    runs: Sequence[Run],
    params: Sequence[str] | str = DEFAULT_PARAMS,
    *,
    weights: tuple[float, float] = (1.0, 1.0),
    start: dict[str, float] | None = None,
    max_nfev: int = 200,
    channels: str = "both",
) -> FitResult:
    """Fit ``params`` of ``rig`` to ``runs`` by bounded nonlinear least squares.

    Parameters
    ----------
    rig : Rig
        The start model (preset or TOML); everything not fitted stays as it is.
    runs : sequence of Run
        The measurements; each is simulated closed loop with its own command, distance
        and fill (runs with ``fill_m == 0`` fit the cart position only).
    params : names
        From :data:`PARAMETERS` (default :data:`DEFAULT_PARAMS`).
    weights : (w_x, w_level)
        Channel weights on the normalised residuals (module docstring).
    start : dict, optional
        Start values overriding the rig's (physical units; ``static`` is μ_s).
    max_nfev : int
        Budget of residual evaluations (each simulates every run once; the
        forward-difference Jacobians, P evaluations each, come on top).
    channels : {"both", "x"}
        ``"x"``: fit the cart position only (what :func:`fit_motor` uses).

    Returns
    -------
    FitResult

    Raises
    ------
    SloshshaperError
        No runs, an unknown parameter, ``damping``/``freq_scale`` without any liquid run,
        a start value outside the bounds.

    Examples
    --------
    A cart whose motor pulls 5 % less than the preset says, recorded without liquid:

    >>> import dataclasses
    >>> from sloshshaper.rig import preset
    >>> rig = preset("thesis-lab")
    >>> weak = dataclasses.replace(rig, motor=dataclasses.replace(rig.motor, t1=0.855))
    >>> run = synthetic_run(weak, fill_m=0.0, distance_m=0.3, duration_s=2.0, seed=1)
    >>> res = fit(rig, [run], "t1,t2")
    >>> round(res.estimates["t1"].value, 3), round(res.estimates["t2"].value, 3)
    (0.855, 1.1)
    """
    from scipy.optimize import least_squares

    names = parse_params(params) if isinstance(params, str) else parse_params(list(params))
    runs = list(runs)
    if not runs:
        raise SloshshaperError("fit needs at least one run")
    if channels not in ("both", "x"):
        raise SloshshaperError(f"channels must be 'both' or 'x', got {channels!r}")
    wx, wl = (check_positive("weights[0]", weights[0]), check_positive("weights[1]", weights[1]))
    data = _prepare(rig, runs)
    liquid_runs = [d for d in data if d.setup.has_liquid]
    for nm in ("damping", "freq_scale"):
        if nm in names and (not liquid_runs or channels == "x"):
            raise SloshshaperError(
                f"parameter {nm!r} needs at least one run with liquid and the level channel"
            )
    start_vals = {nm: _get(rig, nm) for nm in names}
    for k, v in (start or {}).items():
        nm = _ALIAS.get(k)
        if nm not in start_vals:
            raise SloshshaperError(f"start value for {k!r}, which is not fitted ({', '.join(names)})")
        start_vals[nm] = check_finite(f"start[{k}]", v)

    # internal coordinates θ = value / scale (static: ratio μ_s/μ)
    def phys_to_theta(vals: dict[str, float]) -> np.ndarray:
        th = []
        for nm in names:
            v = vals[nm]
            if nm == "static":
                mu = vals.get("mu", float(rig.friction.mu))
                v = v / mu if mu > 0 else 1.0
            th.append(v)
        return np.array(th)

    theta0_phys = phys_to_theta(start_vals)
    scale = np.where(np.abs(theta0_phys) > 0, np.abs(theta0_phys), 1.0)
    bounds = {nm: _bounds(rig, nm) for nm in names}
    if "mu" in names and "static" not in names and rig.friction.mu_static is not None:
        # μ alone must stay below the rig's fixed μ_s (the rig requires μ_s ≥ μ)
        bounds["mu"] = (bounds["mu"][0], min(bounds["mu"][1], float(rig.friction.mu_static)))
    lo = np.array([bounds[nm][0] for nm in names]) / scale
    hi = np.array([bounds[nm][1] for nm in names]) / scale
    th0 = theta0_phys / scale
    for i, nm in enumerate(names):
        if not (lo[i] <= th0[i] <= hi[i]):
            raise SloshshaperError(
                f"start value of {nm} = {start_vals[nm]:.6g} is outside its bounds "
                f"[{bounds[nm][0]:g}, {bounds[nm][1]:g}]"
            )
    # least_squares needs a strictly feasible start; nudge values sitting on a bound inwards
    th0 = np.clip(th0, lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo))

    def theta_to_phys(th: np.ndarray) -> dict[str, float]:
        raw = dict(zip(names, th * scale, strict=True))
        if "static" in raw:
            mu = raw.get("mu", float(rig.friction.mu))
            raw["static"] = raw["static"] * mu
        return raw

    def model_rig(th: np.ndarray) -> Any:
        return _apply(rig, theta_to_phys(th))[0]

    def fun(th: np.ndarray) -> np.ndarray:
        return _residuals(model_rig(th), data, (wx, wl), channels)[0]

    r0, rms0 = _residuals(model_rig(th0), data, (wx, wl), channels)
    cost0 = 0.5 * float(r0 @ r0)
    sol = least_squares(fun, th0, bounds=(lo, hi), method="trf", diff_step=DIFF_STEP,
                        x_scale=1.0, max_nfev=max_nfev)
    th = sol.x
    rig_fit = model_rig(th)
    if hasattr(rig_fit, "name"):
        base = rig.name[:-7] if rig.name.endswith("-fitted") else rig.name
        rig_fit = dataclasses.replace(rig_fit, name=f"{base}-fitted")
    _, rms1 = _residuals(rig_fit, data, (wx, wl), channels)
    m_res, p = sol.fun.size, th.size
    s2 = float(sol.fun @ sol.fun) / max(1, m_res - p)
    cov_th = _covariance(sol.jac, s2)
    # physical covariance: p_i = θ_i·scale_i, then μ_s = ratio·μ
    g = np.diag(scale)
    if "static" in names:
        i_s = names.index("static")
        ratio = th[i_s] * scale[i_s]
        mu = theta_to_phys(th).get("mu", float(rig.friction.mu))
        row = np.zeros(p)
        row[i_s] = mu * scale[i_s]
        if "mu" in names:
            row[names.index("mu")] = ratio * scale[names.index("mu")]
        g[i_s] = row
    blind_th = ~np.isfinite(np.diag(cov_th))
    cov = g @ np.where(np.isfinite(cov_th), cov_th, 0.0) @ g.T
    blind_ph = (np.abs(g) @ blind_th.astype(float)) > 0  # μ_s inherits μ's blindness
    se = np.where(blind_ph, np.inf, np.sqrt(np.clip(np.diag(cov), 0.0, None)))
    # correlation and conditioning from the column-normalised Jacobian (pseudo-inverse, so
    # an exactly collinear pair still shows its ±1)
    jn = sol.jac / np.maximum(np.linalg.norm(sol.jac, axis=0), 1e-300)
    pinv = np.linalg.pinv(jn.T @ jn, rcond=1e-15, hermitian=True)
    d = np.sqrt(np.clip(np.diag(pinv), 1e-300, None))
    corr = np.clip(pinv / np.outer(d, d), -1.0, 1.0)
    zero_cols = np.linalg.norm(sol.jac, axis=0) == 0.0
    corr[zero_cols, :] = np.nan
    corr[:, zero_cols] = np.nan
    sv = np.linalg.svd(jn, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 and not np.any(zero_cols) else math.inf
    phys = theta_to_phys(th)
    estimates = {}
    for i, nm in enumerate(names):
        lo_p, hi_p = bounds[nm]
        if nm == "static":
            mu = phys.get("mu", float(rig.friction.mu))
            lo_p, hi_p = lo_p * mu, hi_p * mu
        at_b = bool(sol.active_mask[i] != 0)
        estimates[nm] = Estimate(nm, float(phys[nm]), float(se[i]), float(start_vals[nm]), lo_p, hi_p, at_b)
    notes = []
    for d_ in data:
        notes.extend(f"{d_.run.label}: {n}" for n in d_.setup.notes)
    bound = [e.name for e in estimates.values() if e.at_bound]
    if bound:
        notes.append(f"on a bound: {', '.join(bound)} (standard errors there are not meaningful)")
    blind = [e.name for e in estimates.values() if not math.isfinite(e.stderr)]
    if blind:
        notes.append("not identifiable from these runs (no information in the residuals): "
                     + ", ".join(blind))
    return FitResult(
        rig=rig_fit, start_rig=rig, estimates=estimates,
        cost_before=cost0, cost_after=float(sol.cost), correlation=corr, condition_number=cond,
        n_residuals=int(m_res), nfev=int(sol.nfev), success=bool(sol.status > 0), message=str(sol.message),
        njev=int(sol.njev or 0),
        runs=tuple(r.label for r in runs), rms_before=rms0, rms_after=rms1, notes=tuple(notes),
    )


def fit_motor(rig: Any, runs: Sequence[Run], params: Sequence[str] | str = ("t1", "t2", "mu", "static"),
              **kwargs: Any) -> FitResult:
    """Motor and friction from runs without liquid (thesis §3.2.1): the cart position only.

    Runs must declare ``fill_m = 0`` (``# fill_m: 0``); the fit then uses the cart channel
    with a negligible liquid mass (:func:`sloshshaper.analysis.compare.without_liquid`).
    """
    runs = list(runs)
    wet = [r.label for r in runs if r.has_liquid]
    if wet:
        raise SloshshaperError(
            "fit_motor takes runs without liquid (declare '# fill_m: 0'); these have liquid: "
            + ", ".join(wet)
        )
    return fit(rig, runs, params, channels="x", **kwargs)


# ---------------------------------------------------------------------------- synthetic runs

def synthetic_run(
    rig: Any,
    *,
    shaper: Any | None = None,
    distance_m: float | None = None,
    fill_m: float | None = None,
    freq_scale: float = 1.0,
    duration_s: float = 6.0,
    sample_period_s: float = 0.002,
    noise_counts: float = 0.5,
    calibration: Calibration | None = None,
    seed: int = 0,
    source: str = "",
    voltage_v: np.ndarray | None = None,
) -> Run:
    """A run as the rig's encoders would record it: simulated, noisy, quantized to counts.

    The closed-loop model of ``rig`` (with ``freq_scale`` on its slosh frequencies, on
    top of ``rig.liquid.frequency_scale``) is simulated on the grid ``sample_period_s``,
    Gaussian noise of ``noise_counts`` counts (standard deviation) is added, and both
    channels are rounded to whole encoder counts with ``calibration`` (default thesis
    appendix A: cart 0.00454 cm/count, water level 0.0087 cm/count). ``fill_m = 0``
    gives a motor-only run (the level reads 0).
    ``voltage_v`` (samples on the ``sample_period_s`` grid) makes it an open-loop run: the
    voltage is applied with no controller, as in a breakaway test, and recorded.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> r = synthetic_run(preset("thesis-lab"), duration_s=3.0, seed=1)
    >>> bool(abs(r.x_m[-1] - 0.6) < 0.01)
    True
    """
    from sloshshaper.analysis.compare import tank_fill_m, without_liquid
    from sloshshaper.simulate import simulate

    cal = Calibration() if calibration is None else calibration
    if shaper is None and voltage_v is None:
        from sloshshaper.shapers import Shaper

        shaper = Shaper([1.0], [0.0], name="unshaped")
    r = rig if distance_m is None else rig.with_command(distance_m=distance_m)
    dry = fill_m is not None and fill_m == 0.0
    if dry:
        r = without_liquid(r)
    elif fill_m is not None:
        r = r.with_fill(fill_m)
    if freq_scale != 1.0:
        fs = check_positive("freq_scale", freq_scale)
        r = r.with_liquid(frequency_scale=r.liquid.frequency_scale * fs)
    if voltage_v is not None:
        res = simulate(r, command=np.asarray(voltage_v, dtype=float), mode="open-loop",
                       duration_s=duration_s, dt_s=sample_period_s)
    else:
        res = simulate(r, shaper, duration_s=duration_s, dt_s=sample_period_s)
    rng = np.random.default_rng(seed)
    xc = np.rint(np.asarray(res.x) / cal.cart_m_per_count + rng.normal(0, noise_counts, res.t.size))
    lv = np.zeros(res.t.size) if dry else np.asarray(res.wall_elevation)
    lc = np.rint(lv / cal.level_m_per_count + rng.normal(0, noise_counts, res.t.size))
    return Run(
        t_s=np.asarray(res.t), x_m=xc * cal.cart_m_per_count, level_m=lc * cal.level_m_per_count,
        x_cmd_m=None if res.x_cmd is None else np.asarray(res.x_cmd), shaper=shaper,
        voltage_v=None if voltage_v is None else np.asarray(res.voltage),
        distance_m=None if voltage_v is not None else r.command.distance_m,
        fill_m=0.0 if dry else tank_fill_m(r), source=source,
        notes=(f"synthetic: simulated, noise {noise_counts:g} counts rms, quantized to counts",),
    )


# ---------------------------------------------------------------------------- free decay


@dataclass(frozen=True, eq=False)
class FreeDecay:
    """Liquid damping and frequency read from the free decay after the cart stops.

    Parameters
    ----------
    t_start_s, t_end_s : float
        The analysed segment, s (from the cart's stop to the end of the record).
    frequency_hz : float
        Undamped natural frequency of the first mode ``f_n = √(ω_d² + σ²)/2π``, Hz.
    damping_ratio : float
        Modal damping ratio ζ_1 = σ/ω_n of the envelope fit.
    zeta_k_s : float
        The stiffness-proportional coefficient that gives this ζ_1: ζ_K = 2ζ_1/ω_1, s
        (thesis eq. 2-19; the thesis found 0.0025 s by hand).
    frequency_stderr_hz, damping_ratio_stderr : float
        Standard errors from the Jacobian of the envelope fit.
    log_decrement_damping_ratio : float
        ζ from the logarithmic decrement of the positive peaks (a cross-check; NaN with
        fewer than three peaks above ten sensor quanta): δ = −(slope of ln y_peak vs t)·T,
        ζ = δ/√(4π² + δ²).
        Higher modes riding on the early peaks bias it upwards.
    amplitude_m : float
        Envelope amplitude of the first mode at ``t_start_s``, m.
    n_modes : int
        Damped sinusoids fitted together (the second absorbs the faster-decaying mode 2).
    rms_residual_m : float
        RMS of the fit residual, m.
    """

    t_start_s: float
    t_end_s: float
    frequency_hz: float
    damping_ratio: float
    zeta_k_s: float
    frequency_stderr_hz: float
    damping_ratio_stderr: float
    log_decrement_damping_ratio: float
    amplitude_m: float
    n_modes: int
    rms_residual_m: float

    def to_dict(self) -> dict[str, float | int]:
        """Plain-JSON description."""
        return {k: _jsonable(getattr(self, k)) for k in self.__dataclass_fields__}


def _jsonable(v: Any) -> Any:
    if isinstance(v, float | np.floating):
        return float(v) if math.isfinite(v) else None
    return v


def cart_stop_time(run: Run, *, tolerance_m: float | None = None) -> float:
    """First time after which the cart stays within ``tolerance_m`` of its final position, s.

    Default tolerance: the larger of 0.2 mm and 0.2 % of the travelled range, so encoder
    quantization (thesis appendix A: 0.0454 mm/count) and noise do not hide the stop.
    """
    x = run.x_m
    rng = float(np.max(x) - np.min(x))
    tol = max(2e-4, 0.002 * rng) if tolerance_m is None else check_positive("tolerance_m", tolerance_m, "m")
    final = float(np.median(x[-max(5, x.size // 50):]))
    outside = np.flatnonzero(np.abs(x - final) > tol)
    if outside.size == 0:
        return float(run.t_s[0])
    k = int(outside[-1]) + 1
    if k >= x.size:
        raise SloshshaperError("the cart never comes to rest in this run; no free decay to analyse")
    return float(run.t_s[k])


def _damped_sum(p: np.ndarray, tau: np.ndarray, n: int) -> np.ndarray:
    y = np.full_like(tau, p[0])
    for k in range(n):
        sig, om, a, b = p[1 + 4 * k: 5 + 4 * k]
        env = np.exp(-sig * tau)
        y += env * (a * np.cos(om * tau) + b * np.sin(om * tau))
    return y


def free_decay(
    run: Run,
    *,
    t_start_s: float | None = None,
    margin_s: float = 0.5,
    n_modes: int = 2,
    frequency_guess_hz: float | None = None,
) -> FreeDecay:
    """Fit the free decay of the water level after the cart stops (thesis §3.2.2, Fig. 3-6).

    Model on ``τ = t − t_start``:

    .. math:: η(τ) = c + \\sum_{k=1}^{K} e^{-σ_k τ}\\,(a_k \\cos ω_{d,k} τ + b_k \\sin ω_{d,k} τ)

    fitted by nonlinear least squares (scipy.optimize.least_squares), started from the
    FFT peak of the segment (Hann window, 8× zero padding) and the logarithmic
    decrement of its peaks. K = 2 by default: the second *excited* mode (n = 3, about
    1.9 × f_1 for the thesis tank; 4.86 Hz at 4 cm) decays faster but biases a
    single-sinusoid fit in the first seconds. Results for the first mode (the lower
    frequency): ``f_n = √(ω_d² + σ²)/2π``, ``ζ = σ/ω_n``, ``ζ_K = 2ζ/ω_n``.

    Parameters
    ----------
    run : Run
        A run whose cart comes to rest before the end of the record.
    t_start_s : float, optional
        Start of the free decay, s; default :func:`cart_stop_time` + ``margin_s``.
    margin_s : float
        Wait this long after the detected stop (default 0.5 s). Right after the stop the
        sloshing force still pushes the stuck cart past its static limit now and then;
        these small slips (and the P loop's answer) take energy out of the liquid, so a
        segment starting at the stop reads a damping several per cent too high (seen on
        synthetic runs of the thesis rig: +8 % at the stop, within 3 % after 0.5 s).
    n_modes : int
        Damped sinusoids to fit (1 or 2).
    frequency_guess_hz : float, optional
        Start value of the first-mode frequency; default the FFT peak.

    Raises
    ------
    SloshshaperError
        No rest, a segment shorter than three periods, or a fit that does not converge.

    Examples
    --------
    >>> import numpy as np
    >>> from sloshshaper.io.runs import Run
    >>> t = np.arange(0, 8, 0.002)
    >>> x = np.minimum(t, 1.0) * 0.6
    >>> w = 2 * np.pi * 2.578
    >>> lvl = np.where(t > 1, 0.01 * np.exp(-0.02 * w * (t - 1)) * np.cos(w * np.sqrt(1 - 4e-4) * (t - 1)), 0)
    >>> d = free_decay(Run(t_s=t, x_m=x, level_m=lvl), n_modes=1)
    >>> round(d.frequency_hz, 3), round(d.damping_ratio, 4)
    (2.578, 0.02)
    """
    from scipy.optimize import least_squares

    if n_modes not in (1, 2):
        raise SloshshaperError(f"n_modes must be 1 or 2, got {n_modes!r}")
    t0 = (
        cart_stop_time(run) + check_finite("margin_s", margin_s)
        if t_start_s is None
        else check_finite("t_start_s", t_start_s)
    )
    sel = run.t_s >= t0
    tau = run.t_s[sel] - t0
    y = run.level_m[sel]
    if tau.size < 16:
        raise SloshshaperError(f"free decay from {t0:.3f} s holds only {tau.size} samples; need >= 16")
    freq, ampl = _hann_spectrum(tau, y)
    band = freq > 0.3
    f_guess = (
        float(freq[band][np.argmax(ampl[band])])
        if frequency_guess_hz is None
        else check_positive("frequency_guess_hz", frequency_guess_hz, "Hz")
    )
    if tau[-1] * f_guess < 3.0:
        raise SloshshaperError(
            f"free decay segment {t0:.3f}..{run.t_s[-1]:.3f} s spans {tau[-1] * f_guess:.1f} periods "
            f"of the {f_guess:.3g} Hz mode; record at least 3 periods after the cart stops"
        )
    zeta_ld = _log_decrement(tau, y - np.mean(y), f_guess)
    z0 = zeta_ld if math.isfinite(zeta_ld) and 0 < zeta_ld < 0.5 else 0.02
    om0 = 2 * np.pi * f_guess
    amp = float(np.max(np.abs(y - np.mean(y))))
    p0 = [float(np.mean(y)), z0 * om0, om0, amp, 0.0]
    lo = [-np.inf, 0.0, 0.5 * om0, -np.inf, -np.inf]
    hi = [np.inf, 0.5 * om0, 1.5 * om0, np.inf, np.inf]
    if n_modes == 2:
        # second excited mode (n = 3): √(3 tanh(3πh/L)/tanh(πh/L)) ≈ 1.9 × ω_1 for h/L = 0.4
        om1 = 1.9 * om0
        p0 += [z0 * om1, om1, 0.1 * amp, 0.0]
        lo += [0.0, 1.3 * om0, -np.inf, -np.inf]
        hi += [0.8 * om1, 3.0 * om0, np.inf, np.inf]
    scale = max(amp, 1e-12)

    def resid(p: np.ndarray) -> np.ndarray:
        return (_damped_sum(p, tau, n_modes) - y) / scale

    sol = least_squares(resid, np.array(p0), bounds=(lo, hi), x_scale="jac", max_nfev=2000)
    if sol.status <= 0:
        raise SloshshaperError(f"free-decay fit did not converge: {sol.message}")
    p = sol.x
    k = 0 if n_modes == 1 or p[2] <= p[6] else 1  # the lower-frequency sinusoid is mode 1
    i_sig, i_om, i_a, i_b = 1 + 4 * k, 2 + 4 * k, 3 + 4 * k, 4 + 4 * k
    sig, om_d = float(p[i_sig]), float(p[i_om])
    om_n = math.hypot(om_d, sig)
    zeta = sig / om_n
    dof = max(1, tau.size - p.size)
    s2 = float(np.sum((sol.fun * scale) ** 2)) / dof
    cov = _covariance(sol.jac * scale, s2)
    # f_n = hypot(om_d, sig)/2π, ζ = sig/ω_n: first-order error propagation
    sub = cov[np.ix_([i_sig, i_om], [i_sig, i_om])]
    g_f = np.array([sig, om_d]) / om_n / (2 * np.pi)
    g_z = np.array([1.0 / om_n - sig**2 / om_n**3, -sig * om_d / om_n**3])
    if np.all(np.isfinite(sub)):
        f_se = math.sqrt(max(float(g_f @ sub @ g_f), 0.0))
        z_se = math.sqrt(max(float(g_z @ sub @ g_z), 0.0))
    else:  # pragma: no cover - mode 1 always carries information in a decay that passed the checks
        f_se = z_se = math.inf
    return FreeDecay(
        t_start_s=float(t0),
        t_end_s=float(run.t_s[-1]),
        frequency_hz=om_n / (2 * np.pi),
        damping_ratio=zeta,
        zeta_k_s=2.0 * zeta / om_n,
        frequency_stderr_hz=f_se,
        damping_ratio_stderr=z_se,
        log_decrement_damping_ratio=zeta_ld,
        amplitude_m=float(math.hypot(p[i_a], p[i_b])),
        n_modes=n_modes,
        rms_residual_m=float(np.sqrt(np.mean((sol.fun * scale) ** 2))),
    )


def _hann_spectrum(tau: np.ndarray, y: np.ndarray, pad_factor: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Hann-windowed, mean-removed, zero-padded amplitude spectrum (start value only)."""
    w = np.hanning(y.size)
    n_fft = 1 << math.ceil(math.log2(pad_factor * y.size))
    amp = np.abs(np.fft.rfft((y - y.mean()) * w, n=n_fft)) * 2.0 / w.sum()
    return np.fft.rfftfreq(n_fft, d=float(tau[1] - tau[0])), amp


def _log_decrement(tau: np.ndarray, y: np.ndarray, f_hz: float) -> float:
    """ζ from the log decrement: a line through ln(peak) vs time, one positive peak per period."""
    period = 1.0 / f_hz
    times, peaks = [], []
    k = 0
    while (k + 1) * period <= tau[-1]:
        sel = np.flatnonzero((tau >= k * period) & (tau < (k + 1) * period))
        if sel.size:
            j = sel[int(np.argmax(y[sel]))]
            if y[j] > 0:
                times.append(float(tau[j]))
                peaks.append(float(y[j]))
        k += 1
    # peaks within ten sensor quanta of zero carry no decay information (quantized encoders)
    levels = np.unique(np.round(y, 12))
    steps = np.diff(levels)
    quantum = float(np.min(steps)) if steps.size else 0.0
    keep = [i for i, pk in enumerate(peaks) if pk > 10 * quantum]
    times = [times[i] for i in keep]
    peaks = [peaks[i] for i in keep]
    if len(peaks) < 3:
        return math.nan
    slope = float(np.polyfit(np.array(times), np.log(np.array(peaks)), 1)[0])  # −σ
    delta = -slope * period
    return delta / math.sqrt(4 * np.pi**2 + delta**2)


#: Singular values of the Jacobian below this fraction of the largest are "no information".
NULL_RTOL = 1e-8


def _covariance(jac: np.ndarray, s2: float) -> np.ndarray:
    """(JᵀJ)⁻¹·s² via the SVD.

    Directions whose singular value is below :data:`NULL_RTOL` × the largest carry no
    information: every parameter with a component along one gets an infinite variance
    (and NaN covariances) instead of the pseudo-inverse's misleading small number.
    """
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    if sv.size == 0 or sv[0] == 0.0:
        return np.full((jac.shape[1], jac.shape[1]), np.inf)
    good = sv > NULL_RTOL * sv[0]
    inv = np.zeros_like(sv)
    inv[good] = 1.0 / sv[good] ** 2
    cov = (vt.T * inv) @ vt * s2
    if not np.all(good):
        hit = np.any(np.abs(vt[~good]) > 1e-3, axis=0)
        cov[hit, :] = np.nan
        cov[:, hit] = np.nan
        cov[hit, hit] = np.inf
    return cov
