"""Optimizers over a :class:`DesignProblem`, each handing whole populations to the simulator.

- :func:`run_ga` — real-coded genetic algorithm (thesis §4.4, appendix B: 60 individuals,
  20 generations), pymoo's ``GA`` (SBX crossover, polynomial mutation, tournament
  selection) rather than the thesis's hand-tuned GAOT operator mix.
- :func:`run_de` — scipy ``differential_evolution`` with ``vectorized=True`` (every
  generation is one call) and ``updating="deferred"``.
- :func:`run_nsga2` — pymoo ``NSGA2``: the Pareto front of residual slosh vs
  settling-time increase vs worst residual over the fills (and peak slosh for a
  deflection-limiting design), with the peak limit as a hard constraint.
- :func:`polish` — a batched compass (pattern) search from the best point: each step
  evaluates the 2·n_var neighbours in one call, time steps never finer than the
  controller grid. Gradient or simplex methods (scipy ``minimize``) stall here because
  the objective is piecewise constant in the impulse times, which live on a 0.01 s grid.

Each pymoo driver wraps the problem in a pymoo ``Problem`` subclass whose vectorized
``_evaluate`` receives the whole population. Same seed → same shaper (pymoo's
``seed`` and ``np.random.default_rng(seed)`` for scipy).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sloshshaper.design._recorder import Recorder, progress_bar
from sloshshaper.design.limits import MAX_POLISH_ITERATIONS, SearchPlan, check_count
from sloshshaper.design.problem import DesignProblem

__all__ = ["ParetoFront", "polish", "run_de", "run_ga", "run_nsga2"]


def _check_sizes(problem: DesignProblem, method: str, pop_size: int, generations: int) -> tuple[int, int]:
    """Population and generations within :mod:`.limits`, and the whole run within its budget."""
    plan = SearchPlan(method, pop_size, generations)
    plan.check(problem.n_heights, problem.n_var, float(problem.duration_s))
    return plan.pop_size, plan.generations


def _pymoo_problem(problem: DesignProblem, recorder: Recorder, multi: bool):
    from pymoo.core.problem import Problem

    n_obj = len(problem.objective.multi_names(problem.n_heights)) if multi else 1  # type: ignore[union-attr]

    class _Wrapped(Problem):
        """pymoo view of a DesignProblem: ``_evaluate`` gets the whole population."""

        def __init__(self) -> None:
            super().__init__(
                n_var=problem.n_var,
                n_obj=n_obj,
                n_ieq_constr=3 if multi else 0,
                xl=problem.lower,
                xu=problem.upper,
            )

        def _evaluate(self, x, out, *args, **kwargs):
            ev = recorder.evaluate(x)
            if multi:
                out["F"] = ev.F
                out["G"] = ev.G
            else:
                out["F"] = ev.objective[:, None]

    return _Wrapped()


def _run_pymoo(algorithm, wrapped, generations: int, seed: int, progress: bool | None, desc: str):
    algorithm.setup(wrapped, termination=("n_gen", generations), seed=int(seed), verbose=False)
    with progress_bar(generations, desc, progress) as bar:
        while algorithm.has_next():
            algorithm.next()
            bar.update(1)
    return algorithm


def _duplicates():
    """pymoo's default duplicate elimination (two candidates closer than 1e-16 are one) with the
    distances computed by numpy: pymoo's own ``cdist`` imports scipy.spatial, ~0.12 s of every GA
    or NSGA-II command's start (issue 18), for a 60 × 60 distance table."""
    from pymoo.core.duplicate import DefaultDuplicateElimination

    class NumpyDistances(DefaultDuplicateElimination):
        def calc_dist(self, pop, other=None):
            X = np.asarray(self.func(pop), dtype=np.float64)
            Y = X if other is None else np.asarray(self.func(other), dtype=np.float64)
            D = np.sqrt(((X[:, None, :] - Y[None, :, :]) ** 2).sum(axis=2))  # Euclidean, as scipy's
            if other is None:
                D[np.triu_indices(len(X))] = np.inf  # each candidate against the earlier ones only
            return D

    return NumpyDistances()


def run_ga(
    problem: DesignProblem,
    recorder: Recorder,
    *,
    pop_size: int = 60,
    generations: int = 20,
    seed: int = 0,
    progress: bool | None = None,
) -> np.ndarray:
    """Real-coded GA (thesis appendix B sizes); returns the best design vector found.

    The first population holds the family's closed-form shapers at the design fills
    (:func:`~sloshshaper.design.seeds.closed_form_seeds`, at most half of it) and uniform
    random points of the box for the rest.

    Parameters
    ----------
    problem : DesignProblem
        What is designed (bounds, objective, plant).
    recorder : Recorder
        Evaluates the populations through ``problem``, counts the moves and keeps the
        history and the best point.
    pop_size : int, default 60
        Population size (≥ 4).
    generations : int, default 20
        Generations (≥ 1).
    seed : int, default 0
        Random seed; the same seed gives the same result.
    progress : bool, optional
        Progress bar on stderr; default only when stderr is a terminal.

    Returns
    -------
    (n_var,) ndarray
        The best design vector the recorder saw.

    Raises
    ------
    SloshshaperError
        If ``pop_size`` or ``generations`` is not a whole number within :mod:`.limits`, or
        the run's total moves exceed the budget.
    """
    from pymoo.algorithms.soo.nonconvex.ga import GA

    from sloshshaper.design.seeds import closed_form_seeds

    pop_size, generations = _check_sizes(problem, "ga", pop_size, generations)
    wrapped = _pymoo_problem(problem, recorder, multi=False)
    seeds = closed_form_seeds(problem)[: pop_size // 2]
    rng = np.random.default_rng(int(seed))
    rest = rng.uniform(problem.lower, problem.upper, size=(pop_size - seeds.shape[0], problem.n_var))
    first = np.vstack([seeds, rest])  # the closed-form shapers start the search (design.seeds)
    ga = GA(pop_size=pop_size, sampling=first, eliminate_duplicates=_duplicates())
    _run_pymoo(ga, wrapped, generations, seed, progress, "GA")
    assert recorder.best_x is not None
    return recorder.best_x.copy()


def run_de(
    problem: DesignProblem,
    recorder: Recorder,
    *,
    pop_size: int = 60,
    generations: int = 20,
    seed: int = 0,
    progress: bool | None = None,
) -> np.ndarray:
    """scipy differential evolution, vectorized: one call per generation of ≈ ``pop_size``.

    Parameters
    ----------
    problem : DesignProblem
        What is designed (bounds, objective, plant).
    recorder : Recorder
        Evaluates the populations through ``problem``, counts the moves and keeps the
        history and the best point.
    pop_size : int, default 60
        Population size (≥ 4); scipy's ``popsize`` is ``ceil(pop_size / n_var)``.
    generations : int, default 20
        Generations (≥ 1).
    seed : int, default 0
        Random seed; the same seed gives the same result.
    progress : bool, optional
        Progress bar on stderr; default only when stderr is a terminal.

    Returns
    -------
    (n_var,) ndarray
        The best design vector the recorder saw.

    Raises
    ------
    SloshshaperError
        If ``pop_size`` or ``generations`` is not a whole number within :mod:`.limits`, or
        the run's total moves exceed the budget.
    """
    from scipy.optimize import differential_evolution

    pop_size, generations = _check_sizes(problem, "de", pop_size, generations)
    n = problem.n_var

    def func(x: np.ndarray) -> np.ndarray:  # x: (n_var, S)
        return recorder.evaluate(np.asarray(x).T).objective

    with progress_bar(generations, "DE", progress) as bar:
        differential_evolution(
            func,
            bounds=list(zip(problem.lower.tolist(), problem.upper.tolist(), strict=True)),
            popsize=max(1, math.ceil(pop_size / n)),
            maxiter=max(generations - 1, 1),
            rng=np.random.default_rng(int(seed)),
            polish=False,
            vectorized=True,
            updating="deferred",
            tol=0.0,
            atol=0.0,
            init="latinhypercube",
            callback=lambda intermediate_result: bar.update(1),
        )
    assert recorder.best_x is not None
    return recorder.best_x.copy()


def polish(
    problem: DesignProblem,
    recorder: Recorder,
    x0: np.ndarray,
    *,
    max_iter: int = 40,
    progress: bool | None = None,
) -> np.ndarray:
    """Batched compass search from ``x0``: move to the best neighbour, else halve the steps.

    Neighbours are ``x ± step_i e_i`` and, for each pair of amplitude entries, the exchanges
    ``x ± step (e_i − e_j)`` (with ``A_i = x_i`` they keep the last amplitude fixed; with
    the stick-breaking entries of ``n ≥ 3`` non-negative impulses they are diagonal moves
    in that box); all are evaluated in one call per iteration.

    Amplitude/Kp steps start at 1/10 of their range and stop below 1e-3 of it; time
    steps start at 1/10 of the range and stop at the controller grid.

    Parameters
    ----------
    problem : DesignProblem
        What is designed (bounds, variable kinds, controller grid).
    recorder : Recorder
        Evaluates the neighbours through ``problem`` and counts the moves.
    x0 : (n_var,) ndarray
        The starting design vector (clipped onto the bounds).
    max_iter : int, default 40
        Most iterations (one batched evaluation each).
    progress : bool, optional
        Progress bar on stderr; default only when stderr is a terminal.

    Returns
    -------
    (n_var,) ndarray
        The polished design vector, never worse than ``x0`` in objective.

    Raises
    ------
    SloshshaperError
        If ``max_iter`` is not a whole number in [1, :data:`~.limits.MAX_POLISH_ITERATIONS`].
    """
    max_iter = check_count(
        "max_iter", max_iter, 1, MAX_POLISH_ITERATIONS, "polish steps, one batched call each"
    )
    lo, hi = problem.lower, problem.upper
    names, kinds = problem.variable_names, problem.variable_kinds
    dt = problem.time_resolution_s
    is_t = np.array([k == "time" for k in kinds])
    step = 0.1 * (hi - lo)
    min_step = np.where(is_t, dt if dt else 1e-4 * (hi - lo), 1e-3 * (hi - lo))
    if dt:
        step = np.where(is_t, np.maximum(np.round(step / dt), 1.0) * dt, step)
    # amplitude exchanges ±(e_i − e_j) (diagonal moves of the amplitude entries, see the docstring)
    amp_idx = [i for i, k in enumerate(kinds) if k == "amplitude"]
    pairs = [(i, j) for k, i in enumerate(amp_idx) for j in amp_idx[k + 1 :]]
    pair_dirs = np.zeros((2 * len(pairs), len(names)))
    for k, (i, j) in enumerate(pairs):
        pair_dirs[2 * k, [i, j]] = (1.0, -1.0)
        pair_dirs[2 * k + 1, [i, j]] = (-1.0, 1.0)
    x = np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    fx = float(recorder.evaluate(x[None, :], record=False).objective[0])
    with progress_bar(max_iter, "polish", progress) as bar:
        for _ in range(max_iter):
            if np.all(step < min_step - 1e-15):
                break
            dirs = np.vstack([np.diag(step), -np.diag(step), pair_dirs * step])
            cand = np.clip(x[None, :] + dirs, lo, hi)
            J = recorder.evaluate(cand).objective
            j = int(np.argmin(J))
            if J[j] < fx - 1e-15:
                x, fx = cand[j].copy(), float(J[j])
            else:
                new = step / 2.0
                if dt:
                    new = np.where(
                        is_t, np.where(step > dt + 1e-12, np.maximum(np.round(new / dt), 1) * dt, 0.0), new
                    )
                new = np.where(~is_t & (new < min_step), 0.0, new)
                step = new
            bar.update(1)
    return x


class ParetoFront:
    """Non-dominated feasible designs of a multi-objective run.

    Parameters
    ----------
    names : tuple of str
        Objective names with units (``residual_slosh_m``, ``settling_increase_s``, ...).
    X : (m, n_var) ndarray
        Design vectors of the front, sorted by settling-time increase.
    F : (m, n_obj) ndarray
        Their objective values.
    peak_slosh_m : (m,) ndarray
        Largest peak slosh over the evaluated fills.
    feasible : bool
        False when no evaluated design met the constraints (then the front holds the
        least-violating designs).
    peak_limit_m : float or None
        The peak-slosh limit of the run, m (None: no limit).
    """

    def __init__(
        self,
        names: Sequence[str],
        X: np.ndarray,
        F: np.ndarray,
        peak_slosh_m: np.ndarray,
        feasible: bool,
        peak_limit_m: float | None,
    ) -> None:
        self.names = tuple(names)
        self.X = np.asarray(X)
        self.F = np.asarray(F)
        self.peak_slosh_m = np.asarray(peak_slosh_m)
        self.feasible = bool(feasible)
        self.peak_limit_m = peak_limit_m
        for a in (self.X, self.F, self.peak_slosh_m):
            a.setflags(write=False)

    def __len__(self) -> int:
        return int(self.X.shape[0])

    def tradeoff(
        self, x: str = "settling_increase_s", y: str = "peak_slosh_m"
    ) -> tuple[np.ndarray, np.ndarray]:
        """The two-objective trade-off inside the front: members not dominated in (x, y) alone.

        Parameters
        ----------
        x, y : str, default "settling_increase_s", "peak_slosh_m"
            Two of :attr:`names` or ``"peak_slosh_m"``.

        Returns
        -------
        x_values, y_values : ndarray
            Sorted by x; y then falls as x grows (e.g. the peak slosh a longer move buys).
        """
        cols = {n: self.F[:, i] for i, n in enumerate(self.names)}
        cols["peak_slosh_m"] = self.peak_slosh_m
        xs, ys = np.asarray(cols[x]), np.asarray(cols[y])
        order = np.lexsort((ys, xs))
        keep, best = [], np.inf
        for i in order:
            if ys[i] < best - 1e-15:
                keep.append(i)
                best = ys[i]
        k = np.array(keep, dtype=int)
        return xs[k], ys[k]

    def to_rows(self, variable_names: Sequence[str]) -> list[dict[str, float]]:
        """One row per member: its design vector (named), objectives and peak slosh.

        Parameters
        ----------
        variable_names : sequence of str
            The name of each design-vector entry (``DesignProblem.variable_names``).

        Returns
        -------
        list of dict
            Per member, the variables by name, the objectives by :attr:`names` and
            ``peak_slosh_m`` (m), as floats.
        """
        rows = []
        for x, f, p in zip(self.X, self.F, self.peak_slosh_m, strict=True):
            row = {n: float(v) for n, v in zip(variable_names, x, strict=True)}
            row.update({n: float(v) for n, v in zip(self.names, f, strict=True)})
            row["peak_slosh_m"] = float(p)
            rows.append(row)
        return rows

    def plot(self, **kw):
        """The front: residual vs settling-time increase, and peak vs it.

        Parameters
        ----------
        **kw
            Passed on to :func:`~sloshshaper.plotting.design.pareto_plot` (``axes``,
            ``title``, ``chosen``).

        Returns
        -------
        ndarray of matplotlib.axes.Axes
            The two axes drawn on.
        """
        from sloshshaper.plotting.design import pareto_plot

        return pareto_plot(self, **kw)


def run_nsga2(
    problem: DesignProblem,
    recorder: Recorder,
    *,
    pop_size: int = 60,
    generations: int = 30,
    seed: int = 0,
    progress: bool | None = None,
) -> ParetoFront:
    """NSGA-II with the peak limit, spill and settling as hard constraints; returns the front.

    Parameters
    ----------
    problem : DesignProblem
        What is designed (bounds, objective, plant).
    recorder : Recorder
        Evaluates the populations through ``problem``, counts the moves and keeps the
        history and the best point.
    pop_size : int, default 60
        Population size (≥ 4).
    generations : int, default 30
        Generations (≥ 1).
    seed : int, default 0
        Random seed; the same seed gives the same result.
    progress : bool, optional
        Progress bar on stderr; default only when stderr is a terminal.

    Returns
    -------
    ParetoFront
        The non-dominated feasible designs of every evaluated population, duplicates
        dropped, sorted by settling-time increase (the 10 least-violating when none is
        feasible).

    Raises
    ------
    SloshshaperError
        If ``pop_size`` or ``generations`` is not a whole number within :mod:`.limits`, or
        the run's total moves exceed the budget.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    pop_size, generations = _check_sizes(problem, "nsga2", pop_size, generations)
    recorder.keep_archive = True
    wrapped = _pymoo_problem(problem, recorder, multi=True)
    nsga2 = NSGA2(pop_size=pop_size, eliminate_duplicates=_duplicates())
    _run_pymoo(nsga2, wrapped, generations, seed, progress, "NSGA-II")
    X = np.vstack(recorder.archive_X)
    F = np.vstack(recorder.archive_F)
    G = np.vstack(recorder.archive_G)
    cv = np.maximum(G, 0.0).sum(axis=1)
    feas = cv <= 0.0
    names = problem.objective.multi_names(problem.n_heights)  # type: ignore[union-attr]
    if np.any(feas):
        idx = np.flatnonzero(feas)
        front = idx[NonDominatedSorting().do(F[idx], only_non_dominated_front=True)]
        ok = True
    else:
        front = np.argsort(cv, kind="stable")[: min(10, cv.size)]
        ok = False
    # drop duplicates (same decoded shaper) and sort by settling-time increase
    _, uniq = np.unique(np.round(F[front], 12), axis=0, return_index=True)
    front = front[np.sort(uniq)]
    front = front[np.argsort(F[front, 1], kind="stable")]
    # peak of each front member: peak constraint g = peak - limit, or recompute
    lim = problem.objective.peak_limit_m  # type: ignore[union-attr]
    if "peak_slosh_m" in names:
        peak = F[front, names.index("peak_slosh_m")]
    elif lim is not None:
        peak = G[front, 0] + lim
    else:
        peak = problem.evaluate(X[front]).metrics["peak_slosh_m"].max(axis=1)
        recorder.moves += len(front) * problem.n_heights
    return ParetoFront(names, X[front], F[front], peak, ok, lim)
