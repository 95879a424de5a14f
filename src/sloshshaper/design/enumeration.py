"""Exhaustive enumeration of a design problem on a grid (thesis §4.3).

For the two-variable ZV shaper the thesis enumerates ``A_1`` from 0.25 to 0.75 in steps
of 0.015 (1 mm of a 0.6 m move) and ``t_2`` from 0.2 s to the unshaped settling time in
steps of 0.01 s (the controller's resolution): 34 × 105 = 3 570 moves, 18–20 minutes
in MATLAB at 0.3 s per move. Here the whole grid is one population, simulated in one
batched call. The result keeps the residual surface over (t_2, A_1) (thesis Fig. 4-4)
and the slice along t_2 through the optimum (Fig. 4-5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.design._recorder import Recorder
from sloshshaper.design.limits import SearchPlan
from sloshshaper.design.problem import DesignProblem

__all__ = ["MAX_GRID_POINTS", "THESIS_ZV_STEPS", "EnumerationSurface", "grid_axes", "run_grid"]

#: Thesis §4.3 steps: 0.015 in A_1, 0.01 s in t_2.
THESIS_ZV_STEPS: tuple[float, float] = (0.015, 0.01)
#: Refuse grids larger than this (use the GA instead): 500 000 points of one fill are
#: half the :data:`~sloshshaper.design.limits.MAX_DESIGN_MOVES` budget, and the thesis's
#: own grid has 3 570 (§4.3). The count is computed from the steps before any axis exists.
MAX_GRID_POINTS = 500_000
#: Simulate at most this many moves (grid points × fills) per plant call.
_CHUNK_MOVES = 50_000


@dataclass(frozen=True, eq=False)
class EnumerationSurface:
    """Residual surface of a two-variable enumeration (thesis Fig. 4-4, 4-5).

    Parameters
    ----------
    amplitudes : (n_a,) ndarray
        Values of A_1 on the grid.
    times_s : (n_t,) ndarray
        Values of t_2 on the grid, s.
    residual_m : (n_t, n_a) ndarray
        Residual slosh at the design fill, m.
    objective : (n_t, n_a) ndarray
        The design objective (equals ``residual_m`` for eq. 4-1).
    best : (int, int)
        Index (i_t, i_a) of the minimum objective.
    unshaped_residual_m : float
        Residual of the unshaped move at the design fill, m.
    """

    amplitudes: np.ndarray
    times_s: np.ndarray
    residual_m: np.ndarray
    objective: np.ndarray
    best: tuple[int, int]
    unshaped_residual_m: float

    @property
    def best_amplitude(self) -> float:
        return float(self.amplitudes[self.best[1]])

    @property
    def best_time_s(self) -> float:
        return float(self.times_s[self.best[0]])

    def slice_at_best(self) -> tuple[np.ndarray, np.ndarray]:
        """``(t_2 values, residual_m)`` at the optimum's A_1 (thesis Fig. 4-5).

        Returns
        -------
        times_s : (n_t,) ndarray
            The t_2 grid, s.
        residual_m : (n_t,) ndarray
            Residual slosh along it at the best A_1, m.
        """
        return self.times_s, self.residual_m[:, self.best[1]]

    def plot(self, kind: str = "surface", **kw):
        """The residual surface (thesis Fig. 4-4) or its slice through the optimum (Fig. 4-5).

        Parameters
        ----------
        kind : {"surface", "slice"}, default "surface"
            Which figure; anything but ``"surface"`` draws the slice.
        **kw
            Passed on to :func:`~sloshshaper.plotting.design.residual_surface_plot` or
            :func:`~sloshshaper.plotting.design.residual_slice_plot` (``ax``, ``title``).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on (3-D for the surface).
        """
        from sloshshaper.plotting.design import residual_slice_plot, residual_surface_plot

        return residual_surface_plot(self, **kw) if kind == "surface" else residual_slice_plot(self, **kw)


def grid_axes(problem: DesignProblem, steps: tuple[float, ...] | None = None) -> list[np.ndarray]:
    """Grid values of each design variable: ``lower + k·step`` up to ``upper``.

    Default steps: 0.015 for amplitudes (thesis §4.3), the controller grid (or 0.01 s)
    for times, 1 V/m for Kp.

    Parameters
    ----------
    problem : DesignProblem
        Its bounds, variable kinds and controller grid span the grid.
    steps : tuple of float, optional
        One step per design variable (amplitudes dimensionless, times s, Kp V/m); a time
        step is rounded to a whole number of controller-grid steps.

    Returns
    -------
    list of ndarray
        The grid values of each variable, in the order of ``problem.variable_names``.

    Raises
    ------
    SloshshaperError
        If ``steps`` does not have one value per variable, a step is not > 0, or the grid
        has more than :data:`MAX_GRID_POINTS` points.
    """
    names, kinds = problem.variable_names, problem.variable_kinds
    if steps is None:
        dt = problem.time_resolution_s or 0.01
        default = {"amplitude": THESIS_ZV_STEPS[0], "time": dt, "gain": 1.0}
        steps = tuple(default[k] for k in kinds)
    if len(steps) != len(names):
        raise SloshshaperError(f"grid steps must have {len(names)} values {names}, got {len(steps)}")
    # every axis is (start, count, stride): sized and checked before any array exists
    specs = []
    for name, kind, step, lo, hi in zip(names, kinds, steps, problem.lower, problem.upper, strict=True):
        s = check_positive(f"grid step of {name}", step)
        if kind == "time" and problem.time_resolution_s:
            dt = problem.time_resolution_s
            k0, k1 = math.ceil(lo / dt - 1e-9), math.floor(hi / dt + 1e-9)
            stride = max(1, round(min(s / dt, 1e15)))
            specs.append((k0, len(range(k0, k1 + 1, stride)), stride, dt))
        else:
            count = (hi - lo) / s + 1e-9
            specs.append((lo, math.floor(count) + 1 if math.isfinite(count) else math.inf, s, None))
    total = math.prod(float(spec[1]) for spec in specs)
    if total > MAX_GRID_POINTS:
        sizes = " × ".join(f"{float(spec[1]):g}" for spec in specs)
        raise SloshshaperError(
            f"the grid over {', '.join(names)} has {sizes} = {total:g} points (limit {MAX_GRID_POINTS}); "
            "use coarser grid steps, or the 'ga' or 'de' method (enumeration is for the 2-variable ZV "
            "problem)"
        )
    axes = []
    for start, count, stride, dt in specs:
        if dt is not None:
            vals = np.arange(start, start + count * stride, stride) * dt
        else:
            vals = start + stride * np.arange(count)
        axes.append(np.round(vals, 12))
    return axes


def run_grid(
    problem: DesignProblem, recorder: Recorder, steps: tuple[float, ...] | None = None,
    *, plan: SearchPlan | None = None,
) -> tuple[np.ndarray, EnumerationSurface | None]:
    """Evaluate every grid point; return the best x and (for 2 variables) the surface.

    The grid's moves (and those of ``plan``'s polish and robustness sweep) are checked
    against the budget of :mod:`.limits` before the first one.

    Parameters
    ----------
    problem : DesignProblem
        What is designed.
    recorder : Recorder
        Evaluates the grid (at most 50 000 moves per plant call) and counts the moves.
    steps : tuple of float, optional
        Grid steps, as :func:`grid_axes`.
    plan : SearchPlan, optional
        The run's sizes (polish, robustness sweep); default a bare grid plan.

    Returns
    -------
    x : (n_var,) ndarray
        The grid point of least objective.
    surface : EnumerationSurface or None
        The residual and objective surface when the variables are (A_1, t_2), else None.

    Raises
    ------
    SloshshaperError
        What :func:`grid_axes` refuses, or a total of moves beyond the budget of
        :mod:`.limits`.
    """
    axes = grid_axes(problem, steps)
    points = math.prod(a.size for a in axes)
    plan = SearchPlan("grid") if plan is None else plan
    plan.check(problem.n_heights, problem.n_var, float(problem.duration_s), points)
    mesh = np.meshgrid(*axes, indexing="ij")
    X = np.column_stack([m.ravel() for m in mesh])
    J = np.empty(X.shape[0])
    R = np.empty(X.shape[0])
    chunk = max(1, _CHUNK_MOVES // problem.n_heights)
    for s in range(0, X.shape[0], chunk):
        ev = recorder.evaluate(X[s : s + chunk])
        J[s : s + chunk] = ev.objective
        R[s : s + chunk] = ev.metrics["residual_slosh_m"][:, 0]
    i = int(np.argmin(J))
    surface = None
    if problem.variable_kinds == ("amplitude", "time"):
        shape = (axes[0].size, axes[1].size)  # (n_a, n_t) in ij order
        Jg = J.reshape(shape).T
        Rg = R.reshape(shape).T
        ia, it = np.unravel_index(i, shape)
        for arr in (Jg, Rg):
            arr.setflags(write=False)
        surface = EnumerationSurface(
            amplitudes=axes[0],
            times_s=axes[1],
            residual_m=Rg,
            objective=Jg,
            best=(int(it), int(ia)),
            unshaped_residual_m=float(problem.unshaped["residual_slosh_m"][0]),
        )
    return X[i].copy(), surface
