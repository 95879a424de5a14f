"""
A sweep with its tolerance analysis
===================================

A shaper is designed for one rig; the machines it ships on scatter around it. Here the thesis
lab rig's fill scatters ±5 mm around the design fill and its liquid damping ζ_K ±30 %, drawn
by a seeded Latin hypercube (:mod:`scipy.stats.qmc`), for two move distances (a grid axis),
and three shapers are simulated on every drawn rig: the unshaped move, the closed-form ZVD
shaper for the nominal rig's first mode, and the shaper ``sloshshaper recommend`` picks for the
nominal rig ("recommended"). A move *spills* here when its peak slosh
reaches the thesis's 15 mm deflection limit; the spill probability comes with its 95 % Wilson
interval. :func:`sloshshaper.sweep.run_sweep` runs the chunks of cells on Dask workers (a local
cluster by default, or a scheduler's address); this page runs them in its own process
(``scheduler="serial"``: the same numbers, bit for bit). The same spec as a file runs with
``sloshshaper sweep SPEC.toml --out DIR``.
"""

# %%
from sloshshaper.plotting.sweep import spill_probability_figure, tolerance_figure
from sloshshaper.sweep import run_sweep, sweep_spec_from_toml

spec = sweep_spec_from_toml("""
[sweep]
name = "thesis-lab: fill +-5 mm, damping +-30 %"
rig = "thesis-lab"
task = "simulate"
shapers = ["unshaped", "zvd", "recommended"]
spill_limit_m = 0.015

[axes]
"command.distance_m" = [0.4, 0.6]

[uncertain]
samples = 64
method = "lhs"
seed = 0

[uncertain.parameters."tank.fill_m"]
distribution = "uniform"
low = -0.005
high = 0.005
apply = "add"

[uncertain.parameters."liquid.zeta_k_s"]
distribution = "uniform"
low = 0.7
high = 1.3
apply = "scale"
""")
result = run_sweep(spec, scheduler="serial", progress=False, figures=False)
print(f"{len(result.columns['cell'])} moves, {result.elapsed_s:.1f} s")

# %%
# Spill probability and slosh percentiles per shaper, at each move distance.
summary = result.summary
tolerance = summary["tolerance"]
print(summary["spill_rule"])
print(f"shapers: {', '.join(summary['shapers'])}; {tolerance['confidence']:.0%} Wilson intervals")
for point in tolerance["grid"]:
    print(f"distance {point['axes']['command.distance_m']} m:")
    for s in point["shapers"]:
        lo, hi = s["spill_probability_ci"]
        res, peak = s["residual_slosh"], s["peak_slosh"]
        print(f"  {s['shaper']}\n      P(spill) {s['spill_probability']:.3f} [{lo:.3f}, {hi:.3f}], "
              f"residual p50/p95 {1e3 * res['p50_m']:.2f}/{1e3 * res['p95_m']:.2f} mm, "
              f"peak p50/p95 {1e3 * peak['p50_m']:.1f}/{1e3 * peak['p95_m']:.1f} mm")

# %%
# The one shaper for the whole family, and the rule that picked it.
print(f"for every rig of the sweep: {tolerance['robust']['shaper']}")
print(f"  ({tolerance['robust']['rule']})")

# %%
# The spill probability over the grid axis, and over the whole sweep beside the distribution
# of the peak slosh.
fig_axis = spill_probability_figure(summary, axis="command.distance_m")
fig_tolerance = tolerance_figure(summary, result.columns)
