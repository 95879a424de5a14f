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
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.analysis.decay import FreeDecay, cart_stop_time, covariance, free_decay
from sloshshaper.analysis.fit_result import Estimate, FitResult
from sloshshaper.analysis.synthetic import synthetic_run
from sloshshaper.io.runs import Run

if TYPE_CHECKING:
    from sloshshaper.analysis.compare import RunSetup
    from sloshshaper.rig import Rig

__all__ = [
    "DEFAULT_PARAMS",
    "MAX_NFEV",
    "MAX_WEIGHT",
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
#: Largest ``max_nfev``: each residual evaluation simulates every run (~10 ms for a 6 s
#: run on a 1 ms grid), each Jacobian P more, so 2 000 evaluations of 6 parameters are
#: ~2–3 minutes per run on two cores; 10× the default 200 and above scipy's own 100·P.
MAX_NFEV = 2_000
#: Largest channel weight: the weights scale residuals normalised to ~1, so (0, 1e6] holds
#: every useful ratio; 1e308 overflowed the residuals (scipy's SVD then raised on infs).
MAX_WEIGHT = 1e6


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

def _damping_field(rig: Rig) -> str:
    return "damping_ratio" if rig.liquid.damping_ratio is not None else "zeta_k_s"


#: Bounds of ``damping`` when the rig uses one modal damping ratio instead of ζ_K.
DAMPING_RATIO_BOUNDS = (1e-6, 0.5)


def _bounds(rig: Rig, name: str) -> tuple[float, float]:
    """Absolute bounds of ``name`` for this rig (``static``: of the ratio μ_s/μ)."""
    if name == "damping" and _damping_field(rig) == "damping_ratio":
        return DAMPING_RATIO_BOUNDS
    spec = PARAMETERS[name]
    return spec.lo, spec.hi


def _get(rig: Rig, name: str) -> float:
    spec = PARAMETERS[name]
    if name == "static":
        return float(rig.friction.static_coefficient)
    if name == "damping":
        return float(getattr(rig.liquid, _damping_field(rig)))
    return float(getattr(getattr(rig, spec.section), spec.field))


def _apply(rig: Rig, values: dict[str, float]) -> tuple[Rig, float]:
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


# ---------------------------------------------------------------------------- the fit

@dataclass
class _RunData:
    run: Run
    setup: RunSetup
    x_scale: float
    level_scale: float


def _prepare(rig: Rig, runs: Sequence[Run]) -> list[_RunData]:
    from sloshshaper.analysis.compare import run_setup

    out = []
    for run in runs:
        st = run_setup(rig, run)
        lvl_scale = max(float(np.max(np.abs(run.level_m))), 1e-3)
        out.append(_RunData(run, st, abs(st.distance_m), lvl_scale))
    return out


def _rig_for_run(base_run_rig: Rig, values_rig: Rig) -> Rig:
    """The run's rig (fill, distance, liquid density) with the fitted sections of ``values_rig``."""
    return dataclasses.replace(
        base_run_rig,
        motor=values_rig.motor,
        friction=values_rig.friction,
        controller=values_rig.controller,
        cart=values_rig.cart,
        liquid=values_rig.liquid,
    )


def _residuals(rig: Rig, data: Sequence[_RunData], weights: tuple[float, float],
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
    rig: Rig,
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
        Budget of residual evaluations, in [1, :data:`MAX_NFEV`] (each simulates every run
        once; the forward-difference Jacobians, P evaluations each, come on top).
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
    if max(wx, wl) > MAX_WEIGHT:
        raise SloshshaperError(
            f"weights must each be in (0, {MAX_WEIGHT:g}] (they scale the normalised residuals), "
            f"got {wx:g},{wl:g}"
        )
    whole = isinstance(max_nfev, int | np.integer) and not isinstance(max_nfev, bool)
    if not whole or not 1 <= max_nfev <= MAX_NFEV:
        raise SloshshaperError(
            f"max_nfev={max_nfev!r} must be a whole number in [1, {MAX_NFEV}] (each evaluation "
            "simulates every run)"
        )
    data = _prepare(rig, runs)
    liquid_runs = [d for d in data if d.setup.has_liquid]
    for nm in ("damping", "freq_scale"):
        if nm in names and (not liquid_runs or channels == "x"):
            raise SloshshaperError(
                f"parameter {nm!r} needs at least one run with liquid and the level channel"
            )
    start_vals = _start_values(rig, names, start)
    co = _Coordinates.at(rig, names, start_vals)

    def fun(th: np.ndarray) -> np.ndarray:
        return _residuals(co.rig(th), data, (wx, wl), channels)[0]

    r0, rms0 = _residuals(co.rig(co.th0), data, (wx, wl), channels)
    cost0 = 0.5 * float(r0 @ r0)
    sol = least_squares(fun, co.th0, bounds=(co.lo, co.hi), method="trf", diff_step=DIFF_STEP,
                        x_scale=1.0, max_nfev=max_nfev)
    th = sol.x
    rig_fit = co.rig(th)
    base = rig.name[:-7] if rig.name.endswith("-fitted") else rig.name
    rig_fit = dataclasses.replace(rig_fit, name=f"{base}-fitted")
    _, rms1 = _residuals(rig_fit, data, (wx, wl), channels)
    se = _standard_errors(co, sol.jac, sol.fun, th)
    corr, cond = _conditioning(sol.jac)
    phys = co.phys(th)
    estimates = {}
    for i, nm in enumerate(names):
        lo_p, hi_p = co.bounds[nm]
        if nm == "static":
            mu = phys.get("mu", float(rig.friction.mu))
            lo_p, hi_p = lo_p * mu, hi_p * mu
        at_b = bool(sol.active_mask[i] != 0)
        estimates[nm] = Estimate(nm, float(phys[nm]), float(se[i]), float(start_vals[nm]), lo_p, hi_p, at_b)
    return FitResult(
        rig=rig_fit, start_rig=rig, estimates=estimates,
        cost_before=cost0, cost_after=float(sol.cost), correlation=corr, condition_number=cond,
        n_residuals=int(sol.fun.size), nfev=int(sol.nfev), success=bool(sol.status > 0),
        message=str(sol.message), njev=int(sol.njev or 0),
        runs=tuple(r.label for r in runs), rms_before=rms0, rms_after=rms1,
        notes=_notes(data, estimates),
    )


def _start_values(rig: Rig, names: tuple[str, ...], start: dict[str, float] | None) -> dict[str, float]:
    """The rig's values of ``names``, overridden by ``start`` (physical units; ``static`` is μ_s)."""
    start_vals = {nm: _get(rig, nm) for nm in names}
    for k, v in (start or {}).items():
        nm = _ALIAS.get(k)
        if nm not in start_vals:
            raise SloshshaperError(f"start value for {k!r}, which is not fitted ({', '.join(names)})")
        start_vals[nm] = check_finite(f"start[{k}]", v)
    return start_vals


@dataclass(frozen=True, eq=False)
class _Coordinates:
    """The optimiser's coordinates θ = value / scale (``static``: the ratio μ_s/μ), and back."""

    rig0: Rig
    names: tuple[str, ...]
    scale: np.ndarray
    bounds: dict[str, tuple[float, float]]
    lo: np.ndarray
    hi: np.ndarray
    th0: np.ndarray

    @classmethod
    def at(cls, rig: Rig, names: tuple[str, ...], start_vals: dict[str, float]) -> _Coordinates:
        """Scaled coordinates around ``start_vals``, with bounds; the start nudged strictly inside."""
        th = []
        for nm in names:
            v = start_vals[nm]
            if nm == "static":
                mu = start_vals.get("mu", float(rig.friction.mu))
                v = v / mu if mu > 0 else 1.0
            th.append(v)
        theta0_phys = np.array(th)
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
        return cls(rig, names, scale, bounds, lo, hi, th0)

    def phys(self, th: np.ndarray) -> dict[str, float]:
        """Physical values at θ (``static`` as μ_s)."""
        raw = dict(zip(self.names, th * self.scale, strict=True))
        if "static" in raw:
            mu = raw.get("mu", float(self.rig0.friction.mu))
            raw["static"] = raw["static"] * mu
        return raw

    def rig(self, th: np.ndarray) -> Rig:
        """The start rig with the values at θ."""
        return _apply(self.rig0, self.phys(th))[0]


def _standard_errors(co: _Coordinates, jac: np.ndarray, res: np.ndarray, th: np.ndarray) -> np.ndarray:
    """Physical standard errors at θ from the linearised covariance (inf where not identifiable)."""
    names, scale = co.names, co.scale
    p = th.size
    s2 = float(res @ res) / max(1, res.size - p)
    cov_th = covariance(jac, s2)
    # physical covariance: p_i = θ_i·scale_i, then μ_s = ratio·μ
    g = np.diag(scale)
    if "static" in names:
        i_s = names.index("static")
        ratio = th[i_s] * scale[i_s]
        mu = co.phys(th).get("mu", float(co.rig0.friction.mu))
        row = np.zeros(p)
        row[i_s] = mu * scale[i_s]
        if "mu" in names:
            row[names.index("mu")] = ratio * scale[names.index("mu")]
        g[i_s] = row
    blind_th = ~np.isfinite(np.diag(cov_th))
    cov = g @ np.where(np.isfinite(cov_th), cov_th, 0.0) @ g.T
    blind_ph = (np.abs(g) @ blind_th.astype(float)) > 0  # μ_s inherits μ's blindness
    return np.where(blind_ph, np.inf, np.sqrt(np.clip(np.diag(cov), 0.0, None)))


def _conditioning(jac: np.ndarray) -> tuple[np.ndarray, float]:
    """(correlation matrix, condition number) of the column-normalised Jacobian.

    The correlation comes from the pseudo-inverse, so an exactly collinear pair still
    shows its ±1; a column without information gives NaN rows and an infinite condition.
    """
    jn = jac / np.maximum(np.linalg.norm(jac, axis=0), 1e-300)
    pinv = np.linalg.pinv(jn.T @ jn, rcond=1e-15, hermitian=True)
    d = np.sqrt(np.clip(np.diag(pinv), 1e-300, None))
    corr = np.clip(pinv / np.outer(d, d), -1.0, 1.0)
    zero_cols = np.linalg.norm(jac, axis=0) == 0.0
    corr[zero_cols, :] = np.nan
    corr[:, zero_cols] = np.nan
    sv = np.linalg.svd(jn, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0 and not np.any(zero_cols) else math.inf
    return corr, cond


def _notes(data: Sequence[_RunData], estimates: dict[str, Estimate]) -> tuple[str, ...]:
    """The runs' set-up notes, then the estimates on a bound and those not identifiable."""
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
    return tuple(notes)


def fit_motor(rig: Rig, runs: Sequence[Run], params: Sequence[str] | str = ("t1", "t2", "mu", "static"),
              **kwargs: Any) -> FitResult:
    """Motor and friction from runs without liquid (thesis §3.2.1): the cart position only.

    Runs must declare ``fill_m = 0`` (``# fill_m: 0``); the fit then uses the cart channel
    with a negligible liquid mass (:func:`sloshshaper.analysis.compare.without_liquid`).

    Parameters
    ----------
    rig : Rig
        The start model; everything not fitted stays as it is.
    runs : sequence of Run
        Runs without liquid (``fill_m = 0``).
    params : names, default ("t1", "t2", "mu", "static")
        From :data:`PARAMETERS`: the motor time constants and the friction coefficients.
    **kwargs
        Passed on to :func:`fit` (``weights``, ``start``, ``max_nfev``); ``channels`` is
        always ``"x"``.

    Returns
    -------
    FitResult
        The tuned rig, estimates and conditioning of the cart-only fit.

    Raises
    ------
    SloshshaperError
        If a run has liquid, or anything :func:`fit` refuses.
    """
    runs = list(runs)
    wet = [r.label for r in runs if r.has_liquid]
    if wet:
        raise SloshshaperError(
            "fit_motor takes runs without liquid (declare '# fill_m: 0'); these have liquid: "
            + ", ".join(wet)
        )
    return fit(rig, runs, params, channels="x", **kwargs)
