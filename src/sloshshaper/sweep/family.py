"""One shaper designed against a whole family: :func:`design_family` (the ``family`` task).

The family is every cell of the sweep (grid points × draws). When it holds more than
``members`` cells (:data:`FAMILY_MEMBERS` by default), the design sees a deterministic
subsample: the cells ``round(linspace(0, n_cells − 1, members))``, evenly spread over the
grid (the first axis slowest) and the draws. The shaper is then simulated on *every* cell by
the ordinary chunk tasks, so the reported worst residual and spill probability are over the
whole family, not only over the members the optimizer saw.

The design vector and its bounds are those of :func:`sloshshaper.design.build_problem` for the
spec's family (``design = "zv" | "zvd" | "dl" | "custom"``: 2, 3, 3 or 4 impulses) on the base
rig, and the optimizer is the design package's GA (:func:`~sloshshaper.design.drivers.run_ga`,
seeded with the closed-form shapers at the base rig's mode, 40 individuals, 15 generations)
followed by its compass polish (:func:`~sloshshaper.design.drivers.polish`). Only the objective
differs: with ``R_c`` the residual slosh of the candidate on member ``c`` (m), ``R_{u,c}`` the
unshaped move's, and ``q`` the spec's ``family_percentile`` (100: the worst),

    J = 2 · P_q(R) / P_q(R_u) + 1 · mean(R) / mean(R_u) + 0.5 · mean_c(ΔT_c) / mean_c(T_{s,u,c})

— the fill-band objective's weights (:data:`~sloshshaper.design.objectives.BAND_WEIGHTS`)
without its design-fill term: the worst (percentile) residual over the family in metres,
its mean, and the duration term (``ΔT`` the time the shaped move adds to the end of the
unshaped one, :func:`~sloshshaper.simulate.simulate_batch`'s ``added_time_s``: on a step the
shaper's length; ``T_{s,u}`` the unshaped move's settling time). Constraints, as
penalties ``10 Σk`` each so that every feasible shaper beats every infeasible one: a member
spills (peak slosh at or above the cell's spill limit: the spec's ``spill_limit_m`` or the
freeboard), a member does not settle, a degenerate shaper
(:func:`~sloshshaper.design.degenerate.degenerate_mask`); the spill penalty grows with the
share of members that spill and with their mean relative excess over the limit,
``mean_c max(0, peak_c / limit_c − 1)`` (so that a search whose candidates all spill still
moves towards lower peaks).

Every evaluation is batched: the members that share a rig apart from the fill and the
controller gain share one :func:`~sloshshaper.simulate.simulate_batch` call (the fill and
the gain vary per candidate inside it), all candidates of a generation in it. The design
runs in the process that runs the sweep (the driver), before any chunk: it is one
optimizer whose generations depend on each other, so it is not split into tasks; the
chunks that follow (on the Dask workers) simulate it on every cell. The same seed gives the
same shaper.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.sweep.rigs import rig_with

__all__ = ["FAMILY_MEMBERS", "FAMILY_WEIGHTS", "FamilyDesign", "design_family", "family_members"]

#: most cells the family design evaluates every candidate on (a larger family is subsampled)
FAMILY_MEMBERS = 64
#: weights of (percentile residual, mean residual, duration), each over the unshaped move's
FAMILY_WEIGHTS = (2.0, 1.0, 0.5)
#: the GA's size for the family design (population, generations) and the polish's iterations
GA_SIZE, POLISH_ITER = (40, 15), 30


def family_members(n_cells: int, members: int) -> np.ndarray:
    """The cells the family design evaluates on: all, or ``members`` evenly spread ones.

    Parameters
    ----------
    n_cells : int
        Cells of the sweep.
    members : int
        Most cells to use (>= 1).

    Returns
    -------
    (m,) int64 ndarray
        Ascending cell indices, ``round(linspace(0, n_cells - 1, members))`` when
        ``n_cells > members``.

    Examples
    --------
    >>> family_members(10, 4).tolist()
    [0, 3, 6, 9]
    """
    if n_cells <= members:
        return np.arange(n_cells, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n_cells - 1, members)).astype(np.int64))


@dataclass(frozen=True)
class FamilyDesign:
    """The shaper designed against the family, with what the optimizer saw.

    Parameters
    ----------
    shaper : Shaper
        The design.
    kind : str
        The family (``"zv"``, ``"zvd"``, ``"dl"``: its impulse count and bounds).
    objective : float
        Its objective (module docstring; penalties included).
    feasible : bool
        No member spilled or failed to settle, not degenerate.
    members : int
        Cells the optimizer evaluated each candidate on.
    cells : int
        Cells of the family.
    worst_residual_m, spill_fraction : float
        Its percentile residual over the members (m) and the share of members that spilled.
    moves : int
        Moves the design simulated.
    elapsed_s : float
        Wall time of the design, s.
    """

    shaper: Any
    kind: str
    objective: float
    feasible: bool
    members: int
    cells: int
    worst_residual_m: float
    spill_fraction: float
    moves: int
    elapsed_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI units).

        Returns
        -------
        dict
        """
        return {
            "kind": self.kind,
            "amplitudes": self.shaper.amplitudes.tolist(),
            "times_s": self.shaper.times_s.tolist(),
            "objective": self.objective,
            "feasible": self.feasible,
            "members": self.members,
            "cells": self.cells,
            "members_residual_m": self.worst_residual_m,
            "members_spill_fraction": self.spill_fraction,
            "moves": self.moves,
            "design_s": self.elapsed_s,
        }


def _groups(rig: Any, values: dict[str, np.ndarray]) -> list[tuple[dict[str, float], np.ndarray]]:
    """(rig values, member positions) per rig apart from the fill and the DC motor's gain."""
    mixed = {"tank.fill_m"} | ({"controller.kp_v_per_m"} if rig.axis.model == "dc-motor" else set())
    keys = [p for p in values if p not in mixed]
    n = next(iter(values.values())).size if values else 1
    if not keys:
        return [({}, np.arange(n))]
    uniq, inv = np.unique(np.column_stack([values[p] for p in keys]), axis=0, return_inverse=True)
    inv = inv.ravel()
    return [(dict(zip(keys, uniq[i], strict=True)), np.flatnonzero(inv == i)) for i in range(uniq.shape[0])]


class _Members:
    """The members' rigs, grouped for batched calls; simulates P candidates on all of them."""

    def __init__(self, rig: Any, values: dict[str, np.ndarray], spill_limit_m: float | None, choices: dict):
        self.n = next(iter(values.values())).size if values else 1
        self.groups = []
        for vals, pos in _groups(rig, values):
            grig = rig_with(rig, vals, choices)
            fills = values["tank.fill_m"][pos] if "tank.fill_m" in values else None
            kp = values.get("controller.kp_v_per_m")
            kp = kp[pos] if kp is not None and grig.axis.model == "dc-motor" else None
            f = np.full(pos.size, grig.tank.fill_m) if fills is None else fills
            limit = grig.tank.wall_height_m - f if spill_limit_m is None else np.full(pos.size, spill_limit_m)
            self.groups.append((grig, pos, fills, kp, limit))
        self.moves, self.step = 0, True

    def run(self, amps: np.ndarray, times: np.ndarray) -> dict[str, np.ndarray]:
        """(P, n_members) residual, peak, settled, spill, time-added arrays."""
        from sloshshaper.simulate import simulate_batch

        P = amps.shape[0]
        keys = ("residual", "peak", "settled", "spill", "excess", "time", "ts")
        out = {k: np.zeros((P, self.n)) for k in keys}
        for grig, pos, fills, kp, limit in self.groups:
            m = pos.size
            A, T = np.repeat(amps, m, axis=0), np.repeat(times, m, axis=0)
            kw: dict[str, Any] = {}
            if fills is not None:
                kw["fills_m"] = np.tile(fills, P)
            if kp is not None:
                kw["kp"] = np.tile(kp, P)
            r = simulate_batch(grig, A, T, **kw)
            self.moves += P * m
            self.step = r.added_time_s is None
            added = np.asarray(r.settling_time_s if self.step else r.added_time_s, dtype=float)
            cols = {
                "residual": r.residual_slosh_m,
                "peak": r.peak_slosh_m,
                "settled": r.settled,
                "spill": np.asarray(r.peak_slosh_m) >= np.tile(limit, P),
                "excess": np.maximum(np.asarray(r.peak_slosh_m) / np.tile(limit, P) - 1.0, 0.0),
                "time": added,
                "ts": r.settling_time_s,
            }
            for k, v in cols.items():
                out[k][:, pos] = np.asarray(v, dtype=float).reshape(P, m)
        return out


class _FamilyProblem:
    """A :class:`~sloshshaper.design.DesignProblem` (its vector, bounds, seeds) judged on the family.

    Everything but :meth:`evaluate` is the base problem's.
    """

    def __init__(self, base: Any, members: _Members, percentile: float):
        from sloshshaper.design.objectives import Objective

        self.base, self.members, self.q = base, members, float(percentile)
        n = base.n_impulses
        u = members.run(np.eye(1, n), np.zeros((1, n)))
        self.unshaped = {k: v[0] for k, v in u.items()}
        self.ru_q = float(np.percentile(self.unshaped["residual"], self.q))
        self.ru_mean = float(np.mean(self.unshaped["residual"]))
        self.tsu = float(np.mean(self.unshaped["ts"]))
        if not self.ru_q > 0:
            raise SloshshaperError(
                "the unshaped move leaves no residual slosh on the family: nothing to design"
            )
        self.objective = Objective(mode="residual", weights=(1.0,), height_factors=(1.0,), peak_scope="all")

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, name)

    def terms(self, m: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(objective, feasible, percentile residual, spill fraction) of each candidate."""
        big = 1e9  # an unsettled member's residual, m: far above any real one (and penalized)
        res = np.where(m["settled"] > 0, m["residual"], big)
        rq = np.percentile(res, self.q, axis=1)
        mean = np.mean(res, axis=1)
        added = m["time"] - self.unshaped["ts"] if self.members.step else m["time"]
        w = FAMILY_WEIGHTS
        J = w[0] * rq / self.ru_q + w[1] * mean / self.ru_mean + w[2] * np.mean(added, axis=1) / self.tsu
        spill = np.mean(m["spill"] > 0, axis=1)
        unsettled = np.any(m["settled"] == 0, axis=1)
        excess = np.mean(m["excess"], axis=1)  # how far over the limit, on average: a slope to follow
        J = J + 10.0 * sum(w) * ((spill > 0) * (1.0 + spill + excess) + unsettled + m["degenerate"])
        feasible = (spill == 0) & ~unsettled & ~m["degenerate"]
        return np.where(np.isfinite(J), J, 1e12), feasible, rq, spill

    def evaluate(self, X: np.ndarray) -> Any:
        from sloshshaper.design.degenerate import degenerate_mask
        from sloshshaper.design.evaluation import Evaluation

        amps, times, kp = self.base.decode(X)
        m = self.members.run(amps, times)
        m["degenerate"] = degenerate_mask(amps, times, self.base.lowest_period_s)
        J, feasible, rq, spill = self.terms(m)
        P = amps.shape[0]
        return Evaluation(
            objective=J,
            terms={"percentile_residual_m": (1.0, rq), "spill_fraction": (1.0, spill)},
            feasible=feasible,
            F=J[:, None],
            G=np.zeros((P, 3)),
            metrics={"peak_slosh_m": m["peak"], "residual_slosh_m": m["residual"]},
            amplitudes=amps,
            times_s=times,
            kp_v_per_m=kp,
            moves=P * self.members.n,
        )


def design_family(plan: Any, *, progress: bool | None = False) -> FamilyDesign:
    """Design one shaper against every cell of ``plan`` (or its stated subsample): module docstring.

    Parameters
    ----------
    plan : SweepPlan
        A ``family`` sweep (its spec's ``design`` family, ``family_members``,
        ``family_percentile``, ``spill_limit_m`` and ``seed``).
    progress : bool, optional
        The optimizer's progress bars on stderr (default off).

    Returns
    -------
    FamilyDesign

    Raises
    ------
    SloshshaperError
        If the unshaped move leaves no residual on the members, or the design's problem
        cannot be built on the base rig.
    """
    import time

    from sloshshaper.design._recorder import Recorder
    from sloshshaper.design.drivers import polish, run_ga
    from sloshshaper.design.run import KINDS, build_problem

    t0 = time.perf_counter()
    spec = plan.spec
    cells = family_members(spec.n_cells, spec.family_members)
    values = {p: v[cells] for p, v in plan.values.items()}
    base = build_problem(spec.rig, spec.design, n_impulses=KINDS[spec.design][0])
    members = _Members(spec.rig, values, spec.spill_limit_m, spec.choices)
    problem = _FamilyProblem(base, members, spec.family_percentile)
    rec = Recorder(problem)  # type: ignore[arg-type]
    x = run_ga(
        problem,
        rec,
        pop_size=GA_SIZE[0],
        generations=GA_SIZE[1],
        seed=spec.seed,  # type: ignore[arg-type]
        progress=progress,
    )
    x = polish(problem, rec, x, max_iter=POLISH_ITER, progress=progress)  # type: ignore[arg-type]
    ev = problem.evaluate(x[None, :])
    return FamilyDesign(
        shaper=base.shaper(x),
        kind=spec.design,
        objective=float(ev.objective[0]),
        feasible=bool(ev.feasible[0]),
        members=int(cells.size),
        cells=spec.n_cells,
        worst_residual_m=float(ev.terms["percentile_residual_m"][1][0]),
        spill_fraction=float(ev.terms["spill_fraction"][1][0]),
        moves=int(members.moves),
        elapsed_s=time.perf_counter() - t0,
    )
