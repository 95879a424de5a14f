"""A finished sweep's outputs: ``summary.json`` and the atlas figures (``atlas/*.png``).

The summary of a ``simulate`` sweep is :func:`~sloshshaper.sweep.tolerance.tolerance_summary`
(spill probability with its interval, residual and peak percentiles, per grid point and
shaper); of a ``recommend`` sweep, per grid point the recommended shapers and how often each
was chosen, with the percentiles of their worst residual. The figures are drawn by
:mod:`sloshshaper.plotting.sweep`, imported only here.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper.sweep.tolerance import tolerance_summary

__all__ = ["summarize", "write_outputs"]


def _recommend_summary(plan: Any, cols: dict[str, np.ndarray]) -> dict[str, Any]:
    spec = plan.spec
    grid_of_row = plan.grid_index[cols["cell"]]
    out = []
    for g in range(spec.n_grid):
        first = g * spec.n_samples
        at = grid_of_row == g
        res = cols["best_residual_m"][at]
        ok = res[np.isfinite(res)]
        out.append(
            {
                "axes": {
                    a.parameter: spec.axis_value(a.parameter, plan.values[a.parameter][first])
                    for a in spec.axes
                },
                "cells": int(at.sum()),
                "feasible": int(cols["feasible"][at].sum()),
                "best": dict(Counter(str(b) for b in cols["best"][at] if b).most_common()),
                "best_residual_p50_m": float(np.median(ok)) if ok.size else None,
                "best_residual_max_m": float(ok.max()) if ok.size else None,
                "first_mode_hz": float(np.median(cols["first_mode_hz"][at])),
            }
        )
    return {"grid": out}


def _design_summary(plan: Any, cols: dict[str, np.ndarray]) -> dict[str, Any]:
    spec = plan.spec
    grid_of_row = plan.grid_index[cols["cell"]]
    out = []
    for g in range(spec.n_grid):
        at = grid_of_row == g
        res = cols["residual_slosh_m"][at]
        ok = res[np.isfinite(res)]
        un = cols["unshaped_residual_slosh_m"][at]
        out.append(
            {
                "axes": {
                    a.parameter: spec.axis_value(a.parameter, plan.values[a.parameter][g * spec.n_samples])
                    for a in spec.axes
                },
                "cells": int(at.sum()),
                "feasible": int(cols["feasible"][at].sum()),
                "residual_p50_m": float(np.median(ok)) if ok.size else None,
                "residual_max_m": float(ok.max()) if ok.size else None,
                "unshaped_residual_p50_m": float(np.nanmedian(un)) if np.any(np.isfinite(un)) else None,
                "first_mode_hz": float(np.median(cols["first_mode_hz"][at])),
            }
        )
    return {"design": spec.design, "grid": out}


def _family_summary(plan: Any, tol: dict[str, Any], cols: dict[str, np.ndarray]) -> dict[str, Any]:
    """The family design (shaper 0) over every cell, beside the reference shapers."""
    from sloshshaper.sweep.family import FAMILY_WEIGHTS

    def row(i: int, r: dict[str, Any]) -> dict[str, Any]:
        added = cols["added_time_s"][cols["shaper"] == i]
        return {
            "shaper": r["shaper"],
            "mean_added_time_s": float(np.mean(added)) if added.size else None,
            "worst_residual_m": r["residual_slosh"]["max_m"],
            "p95_residual_m": r["residual_slosh"]["p95_m"],
            "spill_probability": r["spill_probability"],
            "spill_probability_ci": r["spill_probability_ci"],
            "not_settled": r["not_settled"],
        }

    rows = [row(i, r) for i, r in enumerate(tol["overall"])]
    return {
        **(plan.family or {}),
        "name": rows[0]["shaper"],
        "weights": list(FAMILY_WEIGHTS),
        "rule": "designed against the family's cells (all, or the stated even subsample): minimizes "
        "2 P_q(R)/P_q(R_u) + mean(R)/mean(R_u) + 0.5 mean added time / unshaped settling time, "
        "a spill or an unsettled member penalized (sloshshaper.sweep.family)",
        "where": "designed in the driver process before the chunks; its numbers here are over every cell",
        "over_family": rows[0],
        "references": rows[1:],
    }


def summarize(plan: Any, cols: dict[str, np.ndarray]) -> dict[str, Any]:
    """The summary of a complete sweep (what ``summary.json`` holds).

    Parameters
    ----------
    plan : SweepPlan
    cols : dict
        Every stored row.

    Returns
    -------
    dict
        ``name``, ``spec_sha256``, ``task``, ``cells``, ``moves``, ``shapers`` and ``tolerance``
        (``simulate``), ``recommend`` or ``design`` (those tasks); SI units, the unit in each name.
    """
    spec = plan.spec
    base = {
        "name": spec.name,
        "spec_sha256": spec.sha256(),
        "task": spec.task,
        "rig": spec.rig.name,
        "cells": spec.n_cells,
        "moves": plan.n_moves,
        "rows": int(cols["cell"].size),
        "spill_limit_m": spec.spill_limit_m,
        "spill_rule": "a move spills when its peak slosh is at or above the spill limit "
        + (
            "(the cell's freeboard: wall height - fill)"
            if spec.spill_limit_m is None
            else f"({spec.spill_limit_m:g} m, given by the spec)"
        ),
        "shapers": [n for n, _ in plan.shapers],
    }
    if spec.task == "simulate":
        return {**base, "tolerance": tolerance_summary(plan, cols)}
    if spec.task == "family":
        tol = tolerance_summary(plan, cols)
        return {**base, "tolerance": tol, "family_design": _family_summary(plan, tol, cols)}
    if spec.task == "design":
        return {**base, "design": _design_summary(plan, cols)}
    return {**base, "recommend": _recommend_summary(plan, cols)}


def write_outputs(
    plan: Any, cols: dict[str, np.ndarray], summary: dict[str, Any], root: Path, figures: bool
) -> tuple[Path, ...]:
    """Write ``summary.json`` and (``figures``) the atlas into ``root``.

    Parameters
    ----------
    plan : SweepPlan
    cols : dict
    summary : dict
    root : pathlib.Path
        The store directory.
    figures : bool
        Draw the atlas figures into ``root / "atlas"``.

    Returns
    -------
    tuple of pathlib.Path
        The files written.
    """
    from sloshshaper._files import write_json

    paths = [write_json(root / "summary.json", summary)]
    if figures:
        from sloshshaper.plotting.sweep import atlas

        (root / "atlas").mkdir(exist_ok=True)
        paths += atlas(plan, cols, summary, root / "atlas")
    return tuple(paths)
