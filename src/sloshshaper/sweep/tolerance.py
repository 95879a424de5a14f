"""Tolerance statistics of a sweep: spill probability and slosh percentiles per shaper.

For each grid point and shaper the draws of the uncertain parameters give a sample of moves.
The spill probability is the share of them whose peak slosh reaches the spill limit, with a
95 % Wilson score interval (E. B. Wilson, "Probable inference, the law of succession, and
statistical inference", JASA 22 (1927) 209-212; computed by
:meth:`scipy.stats.binomtest(...).proportion_ci(method="wilson") <scipy.stats.binomtest>`),
which stays inside [0, 1] and is not empty at 0 or n spills. Residual slosh percentiles are
over the moves that settled (a move that does not settle has no residual and is counted
apart).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["CONFIDENCE", "PERCENTILES", "ROBUST_RULE", "SPEED_AXES", "spill_probability", "tolerance_summary"]

#: level of the spill probability's interval
CONFIDENCE = 0.95
#: how the one shaper for the whole family is chosen among the sweep's shapers
ROBUST_RULE = (
    "the fewest spills over every cell of the sweep, then every move settled, then the lowest worst "
    "residual slosh over the cells, then the lowest 95th percentile"
)
#: percentiles of residual and peak slosh reported
PERCENTILES = (5, 50, 95)


def spill_probability(spills: int, n: int) -> tuple[float, float, float]:
    """Share of spilled moves and its Wilson score interval at :data:`CONFIDENCE`.

    Parameters
    ----------
    spills : int
        Moves that spilled.
    n : int
        Moves, > 0.

    Returns
    -------
    (p, low, high) : tuple of float

    Examples
    --------
    >>> p, lo, hi = spill_probability(0, 100)
    >>> p, lo, round(hi, 4)
    (0.0, 0.0, 0.037)
    """
    from scipy.stats import binomtest

    ci = binomtest(int(spills), int(n)).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return spills / n, float(max(ci.low, 0.0)), float(min(ci.high, 1.0))


def _stats(x: np.ndarray) -> dict[str, float | None]:
    ok = x[np.isfinite(x)]
    if ok.size == 0:
        return {f"p{q}_m": None for q in PERCENTILES} | {"max_m": None}
    qs = np.percentile(ok, PERCENTILES)
    return {f"p{q}_m": float(v) for q, v in zip(PERCENTILES, qs, strict=True)} | {"max_m": float(ok.max())}


def _shaper_stats(name: str, sel: np.ndarray, cols: dict[str, np.ndarray]) -> dict[str, Any]:
    n = int(sel.sum())
    k = int(cols["spill"][sel].sum())
    p, lo, hi = spill_probability(k, n)
    return {
        "shaper": name,
        "moves": n,
        "spills": k,
        "spill_probability": p,
        "spill_probability_ci": [lo, hi],
        "not_settled": int((~cols["settled"][sel]).sum()),
        "residual_slosh": _stats(cols["residual_slosh_m"][sel]),
        "peak_slosh": _stats(cols["peak_slosh_m"][sel]),
        "spill_limit_m": _stats(cols["spill_limit_m"][sel])["p50_m"],
    }


#: grid axes along which the summary gives the largest value without a spill (per shaper and format)
SPEED_AXES = ("command.acceleration_m_per_s2", "command.velocity_m_per_s", "command.jerk_m_per_s3")


def _largest_safe(spec: Any, grid: list[dict[str, Any]], names: list[str]) -> list[dict[str, Any]]:
    """Per speed axis, per shaper, per combination of the other axes ("format"): the largest value
    of the axis at which no draw spilled (None: it spills at every value)."""
    out = []
    for ax in (a for a in spec.axes if a.parameter in SPEED_AXES):
        others = [a.parameter for a in spec.axes if a.parameter != ax.parameter]
        formats: dict[tuple, list[dict[str, Any]]] = {}
        for g in grid:
            formats.setdefault(tuple(g["axes"][o] for o in others), []).append(g)
        for fmt, points in formats.items():
            for i, name in enumerate(names):
                safe = [p["axes"][ax.parameter] for p in points if p["shapers"][i]["spills"] == 0]
                out.append(
                    {
                        "axis": ax.parameter,
                        "format": dict(zip(others, fmt, strict=True)),
                        "shaper": name,
                        "largest_without_spill": max(safe) if safe else None,
                    }
                )
    return out


def tolerance_summary(plan: Any, cols: dict[str, np.ndarray]) -> dict[str, Any]:
    """Per grid point and shaper: spill probability (with its interval) and slosh percentiles.

    Parameters
    ----------
    plan : SweepPlan
        The sweep (its axes, shapers and cells).
    cols : dict
        The stored columns of a ``simulate`` sweep (:meth:`SweepStore.read`).

    Returns
    -------
    dict
        ``confidence``, ``grid``: one entry per grid point with its axis values and ``shapers``
        (per shaper: ``moves``, ``spills``, ``spill_probability``, ``spill_probability_ci``,
        ``not_settled``, ``residual_slosh`` and ``peak_slosh`` percentiles in m), and
        ``overall`` (the same per shaper over the whole sweep) and ``robust``: the one shaper for
        the whole family by :data:`ROBUST_RULE`; ``largest_without_spill``: for each grid axis of
        :data:`SPEED_AXES` (e.g. the acceleration), per shaper and per combination of the other
        axes (a format), the largest value of that axis at which no draw spilled.
    """
    spec = plan.spec
    names = [n for n, _ in plan.shapers]
    grid_of_row = plan.grid_index[cols["cell"]]
    grid = []
    for g in range(spec.n_grid):
        first = g * spec.n_samples
        point = {
            a.parameter: spec.axis_value(a.parameter, plan.values[a.parameter][first]) for a in spec.axes
        }
        at = grid_of_row == g
        grid.append(
            {
                "axes": point,
                "shapers": [_shaper_stats(n, at & (cols["shaper"] == i), cols) for i, n in enumerate(names)],
            }
        )
    overall = [_shaper_stats(n, cols["shaper"] == i, cols) for i, n in enumerate(names)]

    def key(r: dict[str, Any]) -> tuple:
        inf = float("inf")
        res = r["residual_slosh"]
        return (
            r["spills"],
            r["not_settled"],
            res["max_m"] if res["max_m"] is not None else inf,
            res["p95_m"] if res["p95_m"] is not None else inf,
        )

    robust = min(overall, key=key)["shaper"] if overall else None
    return {
        "confidence": CONFIDENCE,
        "percentiles": list(PERCENTILES),
        "grid": grid,
        "overall": overall,
        "robust": {"shaper": robust, "rule": ROBUST_RULE},
        "largest_without_spill": _largest_safe(spec, grid, names),
    }
