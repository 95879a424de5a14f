"""Bookkeeping shared by every driver: evaluations counted, history, best point, progress bar."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np

from sloshshaper.design.problem import DesignProblem, Evaluation

__all__ = ["Recorder", "progress_bar"]


class _NoBar:
    """The bar when none is shown: what the drivers and the recommendation call of tqdm's (a context
    manager, ``update``, ``set_postfix_str``, ``close``), doing nothing, so tqdm is not imported
    (tqdm.auto loads asyncio: ~35 ms of a scripted design's start-up)."""

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def update(self, n: float = 1) -> None:
        """Nothing to draw."""

    def set_postfix_str(self, text: str) -> None:
        """Nothing to draw."""

    def close(self) -> None:
        """Nothing to close."""


def progress_bar(total: int, desc: str, enabled: bool | None, unit: str = "gen"):
    """tqdm on stderr; ``enabled=None`` means "only when stderr is a terminal"."""
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return _NoBar()
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, file=sys.stderr, leave=False, unit=unit)


@dataclass
class Recorder:
    """Wraps :meth:`DesignProblem.evaluate`: counts moves, records one history row per call.

    ``keep_archive`` stores every evaluated X, F, G (multi-objective front selection).
    """

    problem: DesignProblem
    keep_archive: bool = False
    moves: int = 0
    history: list[dict] = field(default_factory=list)
    best_x: np.ndarray | None = None
    best_objective: float = np.inf
    archive_X: list[np.ndarray] = field(default_factory=list)
    archive_F: list[np.ndarray] = field(default_factory=list)
    archive_G: list[np.ndarray] = field(default_factory=list)
    archive_J: list[np.ndarray] = field(default_factory=list)
    min_peak_m: float = np.inf

    def evaluate(self, X: np.ndarray, *, record: bool = True) -> Evaluation:
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        ev = self.problem.evaluate(X)
        self.moves += ev.moves
        J = ev.objective
        i = int(np.argmin(J))
        if J[i] < self.best_objective:
            self.best_objective = float(J[i])
            self.best_x = np.clip(X[i], self.problem.lower, self.problem.upper).copy()
        obj = self.problem.objective
        self.min_peak_m = min(self.min_peak_m, float(np.min(obj.scoped_peak(ev.metrics))))  # type: ignore[union-attr]
        if self.keep_archive:
            self.archive_X.append(np.clip(X, self.problem.lower, self.problem.upper))
            self.archive_F.append(ev.F)
            self.archive_G.append(ev.G)
            self.archive_J.append(J)
        if record:
            self.history.append(
                {
                    "generation": len(self.history),
                    "moves": self.moves,
                    "best_objective": self.best_objective,
                    "population_best": float(J[i]),
                    "population_mean": float(np.mean(J)),
                    "feasible_fraction": float(np.mean(ev.feasible)),
                }
            )
        return ev
