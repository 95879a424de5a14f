"""`design()`: one call from a rig and a shaper family to a :class:`DesignResult`.

The families are the thesis's designs (chapter 4, appendix C) plus a general one:

============  =========  ==============================================  ===============
kind          impulses   objective (default)                            method (default)
============  =========  ==============================================  ===============
``zv``        2          eq. 4-1, residual at the design fill (§4.3)     ``grid``
``zvd``       3          eq. 4-4, k = (3, 2, 2, 1), c = (1, 0.75, 0.5)   ``ga``
``dl``        3          eq. 4-4, k = (3, 1, 1, 0.5) + 1 cm peak limit   ``ga``
``custom``    n (4)      eq. 4-4, k = (3, 2, 2, 1)                       ``ga``
============  =========  ==============================================  ===============

A fill range switches any of them to the band-robustness objective
(:class:`~sloshshaper.design.Objective` mode ``"band"``, default weights
:data:`~sloshshaper.design.objectives.BAND_WEIGHTS` = (1, 2, 1, 0.5) whatever the family:
its four weights mean design fill, worst, mean, settling, not eq. 4-4's); ``nsga2`` returns the Pareto
front and picks from it the member with the lowest scalar objective.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_in_range
from sloshshaper.design._recorder import Recorder
from sloshshaper.design.degenerate import describe_degenerate
from sloshshaper.design.drivers import polish as polish_fn
from sloshshaper.design.drivers import run_de, run_ga, run_nsga2
from sloshshaper.design.enumeration import run_grid
from sloshshaper.design.limits import MAX_IMPULSES, REFERENCE_MOVE_S, SearchPlan, check_count
from sloshshaper.design.objectives import BAND_WEIGHTS, DL_WEIGHTS, HEIGHT_FACTORS, ZVD_WEIGHTS, Objective
from sloshshaper.design.plants import METRIC_KEYS, Plant, RigPlant, as_plant
from sloshshaper.design.problem import MAX_DURATION_S, DesignProblem, Evaluation
from sloshshaper.design.result import DesignResult
from sloshshaper.rig import Rig

if TYPE_CHECKING:
    from sloshshaper.analysis.robustness import RobustnessCurve
    from sloshshaper.design.drivers import ParetoFront
    from sloshshaper.design.enumeration import EnumerationSurface
    from sloshshaper.shapers import Shaper
    from sloshshaper.shapers.profiles import Profile

__all__ = ["KINDS", "METHODS", "build_problem", "design"]

#: kind -> (impulses, default weights or None for eq. 4-1, default peak limit m, default method)
KINDS: dict[str, tuple[int, tuple[float, ...] | None, float | None, str]] = {
    "zv": (2, None, None, "grid"),
    "zvd": (3, ZVD_WEIGHTS, None, "ga"),
    "dl": (3, DL_WEIGHTS, 0.01, "ga"),
    "custom": (4, ZVD_WEIGHTS, None, "ga"),
}
METHODS = ("grid", "ga", "de", "nsga2")
#: Fills of the robustness sweep after a design.
ROBUSTNESS_POINTS = 21


def build_problem(
    model: Rig | Plant,
    kind: str = "zv",
    *,
    fill_m: float | None = None,
    method: str | None = None,
    n_impulses: int | None = None,
    weights: Sequence[float] | None = None,
    heights: Sequence[float] | None = None,
    fill_range_m: tuple[float, float] | None = None,
    band_points: int = 11,
    peak_limit_m: float | None = None,
    peak_scope: str = "design",
    allow_negative: bool = False,
    amplitude_bounds: tuple[float, float] | None = None,
    time_bounds_s: tuple[float, float] | None = None,
    kp_bounds_v_per_m: tuple[float, float] | None = None,
    duration_s: float | None = None,
    time_resolution_s: float | None = None,
    max_duration_s: float | None = None,
    profile: Profile | str | None = "rig",
    plan: SearchPlan | None = None,
) -> DesignProblem:
    """The :class:`DesignProblem` of a family with the thesis defaults (see the module table).

    ``heights`` are factors ``c_i`` of the design fill (eq. 4-4); ``fill_range_m`` is an
    absolute band ``(lo, hi)`` in m; they exclude each other.

    Parameters
    ----------
    model, fill_m : Rig or Plant, float or None
        What every candidate is simulated on; the design fill, m (default the model's).
    kind, method, n_impulses : str, str or None, int or None
        Family (:data:`KINDS`: its impulses, weights, peak limit, method), optimizer
        (``"nsga2"`` makes the DL peak an objective), impulses (fixed for ZV, ZVD).
    weights, heights, fill_range_m, band_points, peak_limit_m, peak_scope :
        Weights k_i, factors c_i (default 1, 0.75, 0.5), fill band (m) and its points, peak
        limit (m; DL 0.01) and its scope (``"design"``/``"all"`` fills): :class:`Objective`.
    allow_negative, amplitude_bounds, time_bounds_s, kp_bounds_v_per_m, duration_s, time_resolution_s :
        As in :class:`DesignProblem` (times and durations s, Kp V/m; ``duration_s`` None:
        automatic, :mod:`sloshshaper.design.timing`).
    max_duration_s : float, optional
        Longest shaper, s. Default for 3+ impulses
        (:func:`~sloshshaper.design.timing.default_max_duration_s`): on a profile move 1
        period of the first mode at the design fill (the closed-form ZVD's length, so the
        design adds at most that), on a step 3 periods of the lowest design mode.
    profile : Profile, None or "rig", default "rig"
        The move the impulses are applied to on a Rig (:class:`RigPlant`): the rig's own
        (``rig.command.profile()`` or its step), a given motion profile, or None for the step.
    plan : SearchPlan, optional
        Checked against the move budget (:mod:`.limits`) before the unshaped reference.

    Returns
    -------
    DesignProblem
        The problem with the family's objective (eq. 4-1, eq. 4-4 or the fill band).

    Raises
    ------
    SloshshaperError
        A bad kind, method or impulse count, both ``heights`` and ``fill_range_m``, a plan
        over budget, or what :class:`Objective` / :class:`DesignProblem` refuse.
    """
    if kind not in KINDS:
        raise SloshshaperError(f"shaper kind must be one of {', '.join(KINDS)}, got {kind!r}")
    n_default, w_default, peak_default, m_default = KINDS[kind]
    method = m_default if method is None else method
    if method not in METHODS:
        raise SloshshaperError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    n = n_default if n_impulses is None else n_impulses
    if kind in ("zv", "zvd") and n != n_default:
        raise SloshshaperError(
            f"a {kind.upper()} shaper has {n_default} impulses, got n_impulses={n}; use 'custom' or 'dl'"
        )
    if heights is not None and fill_range_m is not None:
        raise SloshshaperError(
            "give either height factors (heights) or a fill range (fill_range_m), not both"
        )
    limit = peak_default if peak_limit_m is None else peak_limit_m
    common = dict(peak_limit_m=limit, peak_objective=kind == "dl" and method == "nsga2",
                  peak_scope=peak_scope)
    obj = _objective(w_default, method, weights, heights, fill_range_m, band_points, common)
    if isinstance(model, Rig):
        model = RigPlant(model, profile=profile)
    elif not (isinstance(profile, str) and profile == "rig"):
        raise SloshshaperError(f"a design move (profile) needs a Rig, not the {as_plant(model).label}")
    if plan is not None:
        _check_plan(plan, model, obj, n, fill_m, kp_bounds_v_per_m, duration_s)
    return DesignProblem(
        model,
        fill_m=fill_m,
        n_impulses=n,
        objective=obj,
        allow_negative=allow_negative,
        amplitude_bounds=amplitude_bounds,
        time_bounds_s=time_bounds_s,
        kp_bounds_v_per_m=kp_bounds_v_per_m,
        duration_s=duration_s,
        time_resolution_s=time_resolution_s,
        max_duration_s=max_duration_s,
    )


def _objective(
    w_default: tuple[float, ...] | None, method: str, weights: Sequence[float] | None,
    heights: Sequence[float] | None, fill_range_m: tuple[float, float] | None, band_points: int,
    common: dict[str, Any],
) -> Objective:
    """The family's objective: the fill band, eq. 4-1 (ZV) or eq. 4-4 (module table)."""
    if fill_range_m is not None:
        w = tuple(weights) if weights is not None else BAND_WEIGHTS  # not the family's eq. 4-4 weights
        return Objective(mode="band", weights=w, fill_range_m=tuple(fill_range_m), band_points=band_points,
                         **common)
    if w_default is None and weights is None and heights is None and method != "nsga2":
        return Objective(mode="residual", weights=(1.0,), height_factors=(1.0,), **common)
    c = tuple(heights) if heights is not None else HEIGHT_FACTORS
    if weights is not None:
        w = tuple(weights)
    elif len(c) == 3 and w_default is not None:
        w = w_default
    else:
        w = (3.0, *([2.0] * (len(c) - 1)), 1.0)
    return Objective(mode="weighted", weights=w, height_factors=c, **common)


def _check_plan(
    plan: SearchPlan, model: Rig | Plant, obj: Objective, n: int, fill_m: float | None,
    kp_bounds_v_per_m: tuple[float, float] | None, duration_s: float | None,
) -> None:
    """The plan's moves within budget, counted from the objective's fills before any move
    (an automatic horizon is counted as :data:`REFERENCE_MOVE_S`, then checked again once known)."""
    n = check_count("n_impulses", n, 2, MAX_IMPULSES,
                    "impulses of a shaper: the polish's pairwise amplitude exchanges grow as n²")
    duration = REFERENCE_MOVE_S if duration_s is None else check_in_range(
        "duration", duration_s, 0.0, MAX_DURATION_S, lo_open=True, unit="s")
    fill = as_plant(model).nominal_fill_m if fill_m is None else check_finite("design fill", fill_m)
    n_var = 2 * (n - 1) + (kp_bounds_v_per_m is not None)
    plan.check(int(obj.heights(fill).size), n_var, duration)


def _robustness_heights(problem: DesignProblem, points: int) -> np.ndarray:
    h = float(problem.fill_m)  # type: ignore[arg-type]
    obj = problem.objective
    _lo_t, hi_t = problem.plant.fill_limits_m
    if obj.mode == "band":  # type: ignore[union-attr]
        lo, hi = obj.fill_range_m  # type: ignore[union-attr, misc]
    else:
        lo, hi = 0.5 * h, min(1.5 * h, 0.95 * hi_t) if np.isfinite(hi_t) else 1.5 * h
        lo = min(lo, min(obj.heights(h)))  # type: ignore[union-attr]
    hs = np.union1d(np.linspace(lo, hi, points), [h])
    return hs[(hs > 0) & (hs < hi_t)]


def design(
    model: Rig | Plant,
    kind: str = "zv",
    *,
    method: str | None = None,
    problem: DesignProblem | None = None,
    seed: int = 0,
    pop_size: int = 60,
    generations: int | None = None,
    polish: bool = False,
    grid_steps: tuple[float, ...] | None = None,
    progress: bool | None = None,
    robustness_points: int = ROBUSTNESS_POINTS,
    **problem_kw: Any,
) -> DesignResult:
    """Design a shaper by optimizing simulated moves (thesis chapter 4).

    Parameters
    ----------
    model : Rig or LinearPlant
        What every candidate is simulated on.
    kind : {"zv", "zvd", "dl", "custom"}
        Shaper family (module table for the defaults).
    method : {"grid", "ga", "de", "nsga2"}, optional
        Optimizer; default per family.
    problem : DesignProblem, optional
        A ready problem (then ``problem_kw`` must be empty).
    seed : int, default 0
        Seed of the GA/DE/NSGA-II; the same seed gives the same shaper.
    pop_size, generations : int
        Population and generations (thesis appendix B: 60 and 20; NSGA-II default 30 generations).
    polish : bool, default False
        Refine the best point with a batched compass search on the controller grid.
    grid_steps : tuple, optional
        Enumeration steps (default 0.015 in amplitude, 0.01 s in time, thesis §4.3).
    progress : bool, optional
        Progress bars on stderr; default only when stderr is a terminal.
    robustness_points : int, default 21
        Fills of the robustness sweep after the design (0 to skip).
    **problem_kw
        Passed to :func:`build_problem`: ``fill_m``, ``n_impulses``, ``weights``,
        ``heights``, ``fill_range_m``, ``peak_limit_m``, bounds, ``kp_bounds_v_per_m``,
        ``profile`` (the move, default the rig's own), ``max_duration_s`` (longest shaper),
        ``duration_s`` (default automatic) ...

    Notes
    -----
    On a :class:`~sloshshaper.rig.Rig` the result's ``extras["mode_set"]`` says which
    liquid modes the design used. A rig with a cut-off (thesis-lab's 10 Hz) keeps it and
    the effect of one more mode on the designed move is measured
    (:func:`~sloshshaper.simulate.modeset.cutoff_effect`); a rig with the default
    converged set is designed on the set the unshaped move needs, the set is checked with
    the designed shaper and the design repeated on more modes when it needs them (at most
    :data:`MODE_PASSES` designs; ``designed_with`` is the count used).

    Returns
    -------
    DesignResult
        The designed shaper, its objective by term, its metrics beside the unshaped move,
        the history and, when asked, surface, Pareto front and robustness sweep.

    Raises
    ------
    SloshshaperError
        Both ``problem`` and ``problem_kw``, an unknown kind or method, a bad problem
        option, or a size beyond
        :mod:`sloshshaper.design.limits` (population, generations, fills, impulses,
        robustness points, or the total moves of the run) — checked before any move.

    Examples
    --------
    ZV on the linear model of the lab tank recovers the closed-form ZV (eq. 1-9, 1-10):

    >>> from sloshshaper.design import LinearPlant
    >>> r = design(LinearPlant(zeta=0.0, time_resolution_s=0.001), "zv", time_bounds_s=(0.05, 0.4),
    ...            grid_steps=(0.005, 0.001), robustness_points=0)
    >>> r.shaper.amplitudes.round(2).tolist(), r.shaper.times_s.round(3).tolist()
    ([0.5, 0.5], [0.0, 0.194])
    """
    t0 = time.perf_counter()
    if problem is None and isinstance(model, Rig) and _converged_default(model):
        return _design_converged(model, kind, method=method, seed=seed, pop_size=pop_size,
                                 generations=generations, polish=polish, grid_steps=grid_steps,
                                 progress=progress, robustness_points=robustness_points, t0=t0,
                                 **problem_kw)
    result = _design(model, kind, method=method, problem=problem, seed=seed, pop_size=pop_size,
                     generations=generations, polish=polish, grid_steps=grid_steps, progress=progress,
                     robustness_points=robustness_points, t0=t0, **problem_kw)
    if isinstance(model, Rig):
        from sloshshaper.simulate.modeset import cutoff_effect

        result.extras["mode_set"] = cutoff_effect(model.with_fill(result.fill_m), result.shaper).to_dict()
    return result


def _converged_default(rig: Rig) -> bool:
    return rig.liquid.max_frequency_hz is None and rig.liquid.max_modes is None


#: Designs a converged mode set may take: the first with the modes the unshaped move
#: needs, then again while the designed shaper needs more (module docstring).
MODE_PASSES = 3


def _design_converged(rig: Rig, kind: str, *, t0: float, **kw: Any) -> DesignResult:
    """Design on the converged mode set of the design move, checked with the designed shaper.

    The set is converged at the design fill for the unshaped move first (:func:`~sloshshaper.simulate.modeset.
    with_mode_set`); a shaper that cancels the first mode leaves a residual made of the
    higher ones, so the set is checked again with the designed shaper and, when it needs
    more modes, the design is repeated on them (at most :data:`MODE_PASSES` designs).
    """
    from sloshshaper.simulate.modeset import apply_mode_set, converged_mode_count

    at_fill = rig if kw.get("fill_m") is None else rig.with_fill(float(kw["fill_m"]))
    used = converged_mode_count(at_fill)
    evaluations = 0
    for _ in range(MODE_PASSES):
        result = _design(apply_mode_set(rig, used), kind, t0=t0, **kw)
        evaluations += result.evaluations
        check = converged_mode_count(at_fill, result.shaper)
        if (check.mesh, check.count) == (used.mesh, used.count) or (
                check.mesh == used.mesh and check.count < used.count):
            break
        used = check
    result.extras["mode_set"] = {**check.to_dict(), "designed_with": int(used.count),
                                 "designed_with_mesh": used.mesh}
    object.__setattr__(result, "evaluations", evaluations)
    return result


def _design(
    model: Rig | Plant,
    kind: str,
    *,
    method: str | None,
    problem: DesignProblem | None = None,
    seed: int,
    pop_size: int,
    generations: int | None,
    polish: bool,
    grid_steps: tuple[float, ...] | None,
    progress: bool | None,
    robustness_points: int,
    t0: float,
    **problem_kw: Any,
) -> DesignResult:
    """One design on ``model`` as it is (its mode set included): :func:`design` without the mode check."""
    if kind not in KINDS:
        raise SloshshaperError(f"shaper kind must be one of {', '.join(KINDS)}, got {kind!r}")
    method = KINDS[kind][3] if method is None else method
    if method not in METHODS:
        raise SloshshaperError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    gens = generations if generations is not None else (30 if method == "nsga2" else 20)
    # every size within its limit, and the whole run within the move budget, before any move
    plan = SearchPlan(method, pop_size, gens, polish, robustness_points)
    if problem is None:
        problem = build_problem(model, kind, method=method, plan=plan, **problem_kw)
    elif problem_kw:
        raise SloshshaperError(
            f"give either a problem or problem options, not both ({', '.join(problem_kw)})"
        )
    if method != "grid":
        plan.check(problem.n_heights, problem.n_var, float(problem.duration_s))
    rec = Recorder(problem)
    x, surface, pareto = _search(problem, rec, method, seed, plan, grid_steps, progress)
    if polish:
        x = polish_fn(problem, rec, x, progress=progress)
    final = rec.evaluate(x[None, :], record=False)
    shaper = problem.shaper(x).named(f"{kind}-designed")
    moves = rec.moves + problem.n_heights  # + the unshaped reference
    robust = None
    if robustness_points:
        robust = _robustness(problem, x, shaper, robustness_points)
        moves += 2 * robust.fills_m.size
    return _result(
        problem, rec, final, x, shaper, kind=kind, method=method, seed=seed, moves=moves, t0=t0,
        surface=surface, pareto=pareto, robustness=robust,
    )


def _search(
    problem: DesignProblem,
    rec: Recorder,
    method: str,
    seed: int,
    plan: SearchPlan,
    grid_steps: tuple[float, ...] | None,
    progress: bool | None,
) -> tuple[np.ndarray, EnumerationSurface | None, ParetoFront | None]:
    """Run the optimizer ``method``: (best design vector, surface of the grid, NSGA-II front)."""
    if method == "grid":
        x, surface = run_grid(problem, rec, grid_steps, plan=plan)
        return x, surface, None
    kw = dict(pop_size=plan.pop_size, generations=plan.generations, seed=seed, progress=progress)
    if method == "ga":
        return run_ga(problem, rec, **kw), None, None
    if method == "de":
        return run_de(problem, rec, **kw), None, None
    pareto = run_nsga2(problem, rec, **kw)
    ev = rec.evaluate(pareto.X, record=False)
    return pareto.X[int(np.argmin(ev.objective))].copy(), None, pareto


def _robustness(problem: DesignProblem, x: np.ndarray, shaper: Shaper, points: int) -> RobustnessCurve:
    """The design and the unshaped move over ``points`` fills (one plant call), as a curve."""
    from sloshshaper.analysis.robustness import RobustnessCurve

    hs = _robustness_heights(problem, points)
    shaped, un = problem.sweep(x, hs)
    natural_hz, analytic_hz = problem.plant.frequencies_hz(hs)
    return RobustnessCurve(
        names=(str(shaper.name),),
        shapers=(shaper,),
        design_fill_m=float(problem.fill_m),  # type: ignore[arg-type]
        fills_m=hs,
        natural_frequency_hz=natural_hz,
        analytic_frequency_hz=analytic_hz,
        residual_slosh_m=shaped["residual_slosh_m"][None, :],
        settling_time_s=shaped["settling_time_s"][None, :],
        peak_slosh_m=shaped["peak_slosh_m"][None, :],
        unshaped_residual_slosh_m=un["residual_slosh_m"],
        unshaped_settling_time_s=un["settling_time_s"],
        unshaped_peak_slosh_m=un["peak_slosh_m"],
        duration_s=float(problem.duration_s),
        settled=shaped["settled"][None, :],
    )


def _metrics_at(m: dict[str, np.ndarray], j: int) -> dict[str, float | bool | str | None]:
    """One move's metrics (the ``simulate --json`` keys) from (H,) arrays at index j."""
    keys = (*METRIC_KEYS, "added_time_s") if "added_time_s" in m else METRIC_KEYS
    out: dict[str, float | bool | str | None] = {
        k: bool(m[k][j]) if k == "spill" else float(m[k][j]) for k in keys
    }
    if "settled" in m and not bool(m["settled"][j]):  # undefined for a move that did not settle
        out.update(settling_time_s=None, residual_slosh_m=None, settled=False, not_settled_reason=(
            "the axis is not at rest at the target (its settling rule) by the end of the run"))
    return out


def _result(
    problem: DesignProblem,
    rec: Recorder,
    final: Evaluation,
    x: np.ndarray,
    shaper: Shaper,
    *,
    kind: str,
    method: str,
    seed: int,
    moves: int,
    t0: float,
    surface: EnumerationSurface | None,
    pareto: ParetoFront | None,
    robustness: RobustnessCurve | None,
) -> DesignResult:
    """Assemble the :class:`DesignResult` of design ``x`` from its ``final`` evaluation."""
    m = {k: v[0] for k, v in final.metrics.items() if k != "degenerate"}
    degenerate = describe_degenerate(shaper.amplitudes, shaper.times_s, problem.lowest_period_s)
    terms = {
        name: {"weight": float(w), "value": float(v[0]), "contribution": float(w * v[0])}
        for name, (w, v) in final.terms.items()
    }
    feasible = bool(final.feasible[0])
    H = problem.n_heights
    return DesignResult(
        shaper=shaper,
        kind=kind,
        method=method,
        fill_m=float(problem.fill_m),  # type: ignore[arg-type]
        x=tuple(float(v) for v in x),
        variable_names=problem.variable_names,
        kp_v_per_m=None if final.kp_v_per_m is None else float(final.kp_v_per_m[0]),
        objective=float(final.objective[0]),
        terms=terms,
        feasible=feasible,
        message="; ".join(x for x in (_message(problem, m, feasible, rec.min_peak_m), degenerate) if x),
        metrics=_metrics_at(m, 0),
        unshaped=_metrics_at(problem.unshaped, 0),
        heights_m=tuple(float(h) for h in problem.heights_m),
        metrics_by_height=tuple(_metrics_at(m, j) for j in range(H)),
        unshaped_by_height=tuple(_metrics_at(problem.unshaped, j) for j in range(H)),
        evaluations=int(moves),
        history=tuple(rec.history),
        peak_limit_m=problem.objective.peak_limit_m,  # type: ignore[union-attr]
        seed=None if method == "grid" else int(seed),
        elapsed_s=time.perf_counter() - t0,
        surface=surface,
        pareto=pareto,
        robustness=robustness,
        plant=str(problem.plant.label),
        degenerate=degenerate,
        design_move=_design_move(problem, m),
    )


def _design_move(problem: DesignProblem, m: dict[str, np.ndarray]) -> dict[str, Any]:
    """The move designed for and the time window (JSON-ready): what the time term counted."""
    plant = problem.plant
    label = getattr(plant, "move_label", "step (linear model)")
    added = m.get("added_time_s")
    return {
        "move": str(label),
        "duration_s": float(problem.duration_s),  # type: ignore[arg-type]
        "time_bounds_s": [float(v) for v in problem.time_bounds_s],  # type: ignore[union-attr]
        "lowest_mode_period_s": float(problem.lowest_period_s),
        "max_duration_s": float(problem.time_bounds_s[1]),  # type: ignore[index]
        "max_duration_rule": str(problem.max_duration_rule),
        "time_term": "added_time_s" if added is not None else "settling_increase_s",
        "added_time_s": None if added is None else float(added[0]),
    }


def _message(problem: DesignProblem, m: dict[str, np.ndarray], feasible: bool, min_peak_m: float) -> str:
    objective = problem.objective
    lim = objective.peak_limit_m  # type: ignore[union-attr]
    def scoped(metrics: dict[str, np.ndarray]) -> float:
        return float(objective.scoped_peak({"peak_slosh_m": np.atleast_2d(metrics["peak_slosh_m"])})[0])  # type: ignore[union-attr]

    peak = scoped(m)
    where = "over all evaluated fills" if objective.peak_scope == "all" else "at the design fill"  # type: ignore[union-attr]
    parts = []
    if lim is not None:
        if peak <= lim:
            parts.append(f"peak slosh {peak * 1e3:.3g} mm meets the {lim * 1e3:.3g} mm limit {where}")
        else:
            parts.append(
                f"could not meet the {lim * 1e3:.3g} mm peak-slosh limit: best peak reached "
                f"{min(peak, min_peak_m) * 1e3:.3g} mm {where} (this design {peak * 1e3:.3g} mm, unshaped "
                f"{scoped(problem.unshaped) * 1e3:.3g} mm); try more impulses "
                f"(n_impulses={problem.n_impulses + 2}), another seed, more generations or a looser limit"
            )
    if np.any(m["spill"]):
        parts.append("the design spills (peak slosh above the freeboard) at some evaluated fill")
    if not np.all(m["settled"]):
        parts.append(
            f"the axis does not settle at the target by the end of the {problem.duration_s:g} s "
            "run at some evaluated fill"
        )
    if not feasible and not parts:
        parts.append("constraints not met")
    return "; ".join(parts)
