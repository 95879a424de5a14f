"""Product-family sweeps and tolerance analysis on Dask: many rigs, many moves, resumable.

- the spec (:mod:`sloshshaper.sweep.spec`): a base rig, grid axes, uncertain parameters with
  distributions (sampled by :mod:`scipy.stats.qmc`), the task per cell — :func:`load_sweep_spec`,
  :class:`SweepSpec`;
- the plan (:mod:`sloshshaper.sweep.plan`): cells with a deterministic index, grouped into
  chunks — :func:`plan_sweep`;
- the run (:mod:`sloshshaper.sweep.run`): each chunk one task on a Dask worker and one batched
  engine call per rig — :func:`run_sweep`, :func:`estimate_cost`;
- the store (:mod:`sloshshaper.sweep.store`): one Parquet file per chunk, tied to the spec's hash;
- the statistics (:mod:`sloshshaper.sweep.tolerance`): spill probability with its interval,
  slosh percentiles;
- the family design (:mod:`sloshshaper.sweep.family`, task ``"family"``): one shaper designed
  against every cell — :func:`design_family`;
- the cost before a run (:mod:`sloshshaper.sweep.cost`), timed on the sweep's own cells —
  :func:`calibrate`, :func:`estimate_cost`.

Examples
--------
>>> from sloshshaper.sweep import sweep_spec_from_toml, run_sweep
>>> spec = sweep_spec_from_toml('''
... [sweep]
... rig = "gantry-ideal"
... shapers = ["unshaped", "zv"]
... [axes]
... "command.distance_m" = [0.4, 0.8]
... ''')
>>> res = run_sweep(spec, scheduler="serial", progress=False)
>>> res.columns["cell"].tolist(), res.columns["shaper"].tolist()
([0, 0, 1, 1], [0, 1, 0, 1])
"""

from sloshshaper.sweep.cost import SweepCost, calibrate, estimate_cost
from sloshshaper.sweep.family import FamilyDesign, design_family
from sloshshaper.sweep.plan import Chunk, SweepPlan, plan_sweep
from sloshshaper.sweep.run import LIMIT_MOVES, SweepResult, run_sweep
from sloshshaper.sweep.spec import (
    Distribution,
    SweepAxis,
    SweepSpec,
    UncertainParameter,
)
from sloshshaper.sweep.spec_toml import load_sweep_spec, sweep_spec_from_toml
from sloshshaper.sweep.store import SweepStore
from sloshshaper.sweep.tolerance import spill_probability, tolerance_summary

__all__ = [
    "LIMIT_MOVES",
    "Chunk",
    "Distribution",
    "FamilyDesign",
    "SweepAxis",
    "SweepCost",
    "SweepPlan",
    "SweepResult",
    "SweepSpec",
    "SweepStore",
    "UncertainParameter",
    "calibrate",
    "design_family",
    "estimate_cost",
    "load_sweep_spec",
    "plan_sweep",
    "run_sweep",
    "spill_probability",
    "sweep_spec_from_toml",
    "tolerance_summary",
]
