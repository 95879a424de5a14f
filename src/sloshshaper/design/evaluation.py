"""`Evaluation`: what :meth:`DesignProblem.evaluate` learns about a population.

Moved out of :mod:`sloshshaper.design.problem` (which re-exports it) to keep that module
within the 600-line limit once its numpydoc sections were written.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Evaluation"]


@dataclass(frozen=True)
class Evaluation:
    """Everything :meth:`DesignProblem.evaluate` learnt about a population of P candidates.

    Parameters
    ----------
    objective : (P,) ndarray
        Scalar objective (penalties included).
    terms : dict
        Term name → ``(weight, (P,) values)``; ``objective = Σ weight · value``.
    feasible : (P,) bool ndarray
        All constraints met (peak limit, no spill, settled).
    F, G : (P, m), (P, 3) ndarray
        Multi-objective values and hard constraints (feasible when G ≤ 0).
    metrics : dict
        ``simulate --json`` keys (and ``settled``) → (P, H) arrays, one column per height.
    amplitudes, times_s : (P, n) ndarray
        Decoded shapers (impulse times on the grid, ascending, s).
    kp_v_per_m : (P,) ndarray or None
        Controller gains, V/m, when Kp is designed.
    moves : int
        Simulated moves of this call (P·H).
    """

    objective: np.ndarray
    terms: dict[str, tuple[float, np.ndarray]]
    feasible: np.ndarray
    F: np.ndarray
    G: np.ndarray
    metrics: dict[str, np.ndarray]
    amplitudes: np.ndarray
    times_s: np.ndarray
    kp_v_per_m: np.ndarray | None
    moves: int

    def to_dict(self) -> dict[str, np.ndarray]:
        """Flat dict of arrays: objective, feasible, F, G, each metric (P, H), each term (P,).

        Returns
        -------
        dict of str to ndarray
            ``objective``, ``feasible``, ``F``, ``G``, ``amplitudes``, ``times``, ``kp_v_per_m``
            (when designed), every metric by its key and every term as ``term_<name>``.
        """
        out: dict[str, np.ndarray] = {
            "objective": self.objective,
            "feasible": self.feasible,
            "F": self.F,
            "G": self.G,
            "amplitudes": self.amplitudes,
            "times": self.times_s,
        }
        if self.kp_v_per_m is not None:
            out["kp_v_per_m"] = self.kp_v_per_m
        out.update(self.metrics)
        out.update({f"term_{k}": v for k, (_w, v) in self.terms.items()})
        return out
