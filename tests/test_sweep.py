"""Sweep spec, plan, store and statistics (no Dask here; tests/test_sweep_dask.py runs the cluster)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import qmc

from sloshshaper import SloshshaperError
from sloshshaper.rig import preset
from sloshshaper.simulate import simulate_batch
from sloshshaper.sweep import (
    SweepStore,
    load_sweep_spec,
    plan_sweep,
    run_sweep,
    spill_probability,
    sweep_spec_from_toml,
)

SPEC = """
[sweep]
name = "test"
rig = "gantry-ideal"
shapers = ["unshaped", "zv", {name = "two", amplitudes = [0.5, 0.5], times_s = [0.0, 0.3]}]
chunk_size = 3
[axes]
"command.distance_m" = [0.4, 0.8]
[uncertain]
samples = 4
seed = 7
[uncertain.parameters."tank.fill_m"]
distribution = "uniform"
low = -0.004
high = 0.004
apply = "add"
[uncertain.parameters."liquid.zeta_k_s"]
distribution = "truncnorm"
mean = 1.0
std = 0.2
low = 0.6
high = 1.4
apply = "scale"
"""


def test_cells_are_the_grid_times_the_draws_with_the_qmc_values():
    spec = sweep_spec_from_toml(SPEC)
    plan = plan_sweep(spec)
    assert (spec.n_grid, spec.n_samples, spec.n_cells, plan.n_chunks, plan.n_moves) == (2, 4, 8, 3, 24)
    # the draws are scipy's Latin hypercube of the spec's seed, shared by both grid points
    u = qmc.LatinHypercube(2, rng=np.random.default_rng(7)).random(4)
    fill = 0.08 + (-0.004 + 0.008 * u[:, 0])
    np.testing.assert_array_equal(plan.values["tank.fill_m"], np.tile(fill, 2))
    np.testing.assert_array_equal(plan.values["command.distance_m"], np.repeat([0.4, 0.8], 4))
    z = plan.values["liquid.zeta_k_s"] / 0.0025
    assert np.all((z >= 0.6) & (z <= 1.4))


@settings(max_examples=30, deadline=None)
@given(chunk=st.integers(1, 12), samples=st.integers(1, 9), seed=st.integers(0, 2**31))
def test_every_cell_is_in_exactly_one_chunk_and_its_values_do_not_depend_on_the_chunking(
    chunk, samples, seed
):
    text = SPEC.replace("chunk_size = 3", f"chunk_size = {chunk}").replace(
        "samples = 4", f"samples = {samples}"
    )
    spec = sweep_spec_from_toml(text.replace("seed = 7", f"seed = {seed}"))
    ref = plan_sweep(dataclasses.replace(spec, chunk_size=1), shapers=())
    plan = plan_sweep(spec, shapers=())
    cells = np.concatenate([plan.chunk(k).cells for k in range(plan.n_chunks)])
    np.testing.assert_array_equal(cells, np.arange(spec.n_cells))
    for k in range(plan.n_chunks):
        c = plan.chunk(k)
        for p, v in c.values.items():
            np.testing.assert_array_equal(v, ref.values[p][c.cells])


def test_a_stored_row_is_simulate_batch_on_that_cell_s_rig(tmp_path):
    spec = sweep_spec_from_toml(SPEC)
    res = run_sweep(spec, tmp_path / "s", scheduler="serial", progress=False, figures=False)
    plan = res.plan
    cell = 5
    base = preset("gantry-ideal")
    rig = dataclasses.replace(
        base,
        tank=dataclasses.replace(base.tank, fill_m=float(plan.values["tank.fill_m"][cell])),
        liquid=dataclasses.replace(base.liquid, zeta_k_s=float(plan.values["liquid.zeta_k_s"][cell])),
        command=dataclasses.replace(base.command, distance_m=float(plan.values["command.distance_m"][cell])),
    )
    shapers = [s for _, s in plan.shapers]
    k = max(len(s) for s in shapers)
    amp = np.array([np.pad(s.amplitudes, (0, k - len(s))) for s in shapers])
    tim = np.array([np.pad(s.times_s, (0, k - len(s))) for s in shapers])
    m = simulate_batch(rig, amp, tim)
    rows = res.columns["cell"] == cell
    np.testing.assert_array_equal(res.columns["peak_slosh_m"][rows], m.peak_slosh_m)
    np.testing.assert_array_equal(res.columns["residual_slosh_m"][rows], m.residual_slosh_m)
    np.testing.assert_array_equal(res.columns["spill"][rows], m.spill)  # no limit given: the rim


def test_the_store_is_parquet_with_the_spec_hash_and_refuses_another_spec(tmp_path):
    import pyarrow.parquet as pq

    spec = sweep_spec_from_toml(SPEC)
    out = tmp_path / "s"
    first = run_sweep(spec, out, scheduler="serial", progress=False, figures=False)
    files = sorted((out / "chunks").glob("chunk-*.parquet"))
    assert len(files) == 3
    meta = pq.read_schema(files[0]).metadata
    assert meta[b"sloshshaper.spec_sha256"].decode() == spec.sha256()
    again = run_sweep(spec, out, scheduler="serial", progress=False)
    assert again.computed_chunks == 0
    for n, v in first.columns.items():
        np.testing.assert_array_equal(again.columns[n], v)
    other = dataclasses.replace(spec, seed=8)
    with pytest.raises(SloshshaperError, match="holds the results of another sweep spec"):
        run_sweep(other, out, scheduler="serial", progress=False)
    files[1].unlink()
    with pytest.raises(SloshshaperError, match="holds 2 of the 3 chunks of this sweep: --resume"):
        run_sweep(spec, out, scheduler="serial", progress=False)
    done = run_sweep(spec, out, scheduler="serial", progress=False, resume=True, figures=False)
    assert done.computed_chunks == 1
    assert SweepStore(out, spec.sha256()).done() == {0, 1, 2}


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("[axes]", "[axes]\nbogus_key = 1\n[sweep2]"), "unknown key"),
        (
            ('"command.distance_m" = [0.4, 0.8]', '"command.distance_m" = []'),
            "axis 'command.distance_m' is empty",
        ),
        (("std = 0.2", "std = -0.2"), "std must be > 0"),
        (("low = -0.004\nhigh = 0.004", "low = 0.004\nhigh = -0.004"), "low 0.004 must be below high -0.004"),
        (('distribution = "uniform"', 'distribution = "weibull"'), "distribution must be one of"),
        (("chunk_size = 3", "chunk_size = 3\ncolour = 1"), r"\[sweep\] unknown key\(s\) \['colour'\]"),
        (('"tank.fill_m"]', '"tank.fil_m"]'), "no numeric field 'fil_m'"),
        (("shapers = [", 'shapers = ["nonsense", '), "nonsense"),
        (("low = 0.6\nhigh = 1.4", "low = 0.6"), "truncnorm needs mean, std, low, high"),
    ],
)
def test_bad_specs_are_refused_naming_the_key(edit, message):
    with pytest.raises(SloshshaperError, match=message):
        plan_sweep(sweep_spec_from_toml(SPEC.replace(*edit)))


def test_a_cell_that_is_not_a_valid_rig_is_refused_before_any_work():
    text = SPEC.replace('"command.distance_m" = [0.4, 0.8]', '"tank.wall_height_m" = [0.15, 0.07]')
    with pytest.raises(SloshshaperError, match=r"not a valid rig \(tank.wall_height_m = 0.07"):
        plan_sweep(sweep_spec_from_toml(text))


def test_sobol_needs_a_power_of_two():
    with pytest.raises(SloshshaperError, match="power of 2 samples, got 6; use 4 or 8"):
        sweep_spec_from_toml(SPEC.replace("samples = 4", 'samples = 6\nmethod = "sobol"'))


def test_a_sweep_over_the_limit_needs_yes(tmp_path):
    from sloshshaper.sweep import LIMIT_MOVES

    spec = sweep_spec_from_toml(SPEC.replace("samples = 4", f"samples = {LIMIT_MOVES // 6 + 1}"))
    with pytest.raises(SloshshaperError, match="runs only with --yes"):
        run_sweep(spec, tmp_path / "big", scheduler="serial", progress=False)
    assert not (tmp_path / "big").exists()


def test_wilson_interval_matches_newcombe():
    # R. G. Newcombe, "Two-sided confidence intervals for the single proportion", Statistics in
    # Medicine 17 (1998) 857-872, table II, method 3 (Wilson score): 81/263 -> 0.2553, 0.3662;
    # 15/148 -> 0.0624, 0.1605; 0/20 -> 0.0000, 0.1611; 1/29 -> 0.0061, 0.1718
    for (k, n), (lo, hi) in {
        (81, 263): (0.2553, 0.3662),
        (15, 148): (0.0624, 0.1605),
        (0, 20): (0.0, 0.1611),
        (1, 29): (0.0061, 0.1718),
    }.items():
        p, a, b = spill_probability(k, n)
        assert p == k / n
        assert (a, b) == pytest.approx((lo, hi), abs=6e-5)


def test_the_readme_example_spec_loads():
    spec = load_sweep_spec("sweeps/thesis_tolerance.toml")
    assert spec.rig.name == "thesis-lab" and spec.spill_limit_m == 0.015
    assert [u.parameter for u in spec.uncertain] == ["tank.fill_m", "liquid.zeta_k_s"]


def test_a_two_axis_grid_writes_the_atlas_and_the_summary(tmp_path):
    import json

    text = """
[sweep]
rig = "gantry-ideal"
shapers = ["unshaped", "zv"]
[axes]
"tank.fill_m" = [0.06, 0.09]
"tank.length_m" = {start = 0.15, stop = 0.25, num = 3}
"""
    res = run_sweep(sweep_spec_from_toml(text), tmp_path / "a", scheduler="serial", progress=False)
    names = sorted(p.name for p in (tmp_path / "a" / "atlas").iterdir())
    assert names == [
        "best_residual.png",
        "first_mode.png",
        "peak_slosh.png",
        "spill_probability.png",
        "spill_vs_tank.fill_m.png",
        "spill_vs_tank.length_m.png",
        "tolerance.png",
    ]
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert len(summary["tolerance"]["grid"]) == 6
    # the first mode falls with the tank length (thesis eq. 2-19: w^2 = (pi g/L) tanh(pi h/L))
    f = res.columns["first_mode_hz"].reshape(2, 3, 2)[:, :, 0]
    assert np.all(np.diff(f, axis=1) < 0)


def test_the_recommend_task_gives_one_recommendation_per_cell():
    text = """
[sweep]
rig = "gantry-ideal"
task = "recommend"
[axes]
"command.distance_m" = [0.4, 0.8]
"""
    res = run_sweep(sweep_spec_from_toml(text), scheduler="serial", progress=False)
    assert res.columns["cell"].tolist() == [0, 1]
    assert res.columns["feasible"].all()
    assert np.all(res.columns["best_residual_m"] < res.columns["unshaped_residual_m"])
    assert res.summary["recommend"]["grid"][0]["feasible"] == 1


def test_the_design_task_designs_one_shaper_per_cell_at_the_cell_s_mode():
    text = """
[sweep]
rig = "gantry-ideal"
task = "design"
design = "zv"
[axes]
"tank.length_m" = [0.15, 0.25]
"""
    res = run_sweep(sweep_spec_from_toml(text), scheduler="serial", progress=False)
    c = res.columns
    assert c["feasible"].all() and np.all(c["residual_slosh_m"] < 0.2 * c["unshaped_residual_slosh_m"])
    # a two-impulse train cancels a mode when its second impulse sits an odd number of half periods
    # after the first (Singer & Seering 1990, ZV): so does each cell's design, at its own first mode
    half = [float(t[-1]) * 2.0 * f for t, f in zip(c["times_s"], c["first_mode_hz"], strict=True)]
    assert [round(h) % 2 for h in half] == [1, 1]
    assert half == pytest.approx([round(h) for h in half], abs=0.1)


def test_the_robust_choice_is_the_shaper_with_no_spill_and_the_lowest_worst_residual(tmp_path):
    spec = sweep_spec_from_toml(
        SPEC.replace('shapers = ["unshaped", "zv", ', 'shapers = ["unshaped", "zv", "ei", ')
    )
    res = run_sweep(spec, scheduler="serial", progress=False)
    overall = res.summary["tolerance"]["overall"]
    best = min(
        (r for r in overall if r["spills"] == 0 and r["not_settled"] == 0),
        key=lambda r: r["residual_slosh"]["max_m"],
    )
    assert res.summary["tolerance"]["robust"]["shaper"] == best["shaper"]


def test_the_largest_acceleration_without_a_spill_per_format():
    text = """
[sweep]
rig = "gantry-ideal"
shapers = ["unshaped", "zvd"]
spill_limit_m = 0.01
[axes]
"tank.fill_m" = [0.06, 0.08]
"command.acceleration_m_per_s2" = [0.5, 1.5, 3.0, 6.0]
"""
    res = run_sweep(sweep_spec_from_toml(text), scheduler="serial", progress=False)
    tol = res.summary["tolerance"]
    rows = tol["largest_without_spill"]
    assert len(rows) == 4  # 2 fills x 2 shapers
    for row in rows:
        i = res.summary["shapers"].index(row["shaper"])
        points = [g for g in tol["grid"] if g["axes"]["tank.fill_m"] == row["format"]["tank.fill_m"]]
        safe = [g["axes"]["command.acceleration_m_per_s2"] for g in points if g["shapers"][i]["spills"] == 0]
        assert row["largest_without_spill"] == (max(safe) if safe else None)
    # the shaped move takes a higher acceleration than the bare one at every fill
    by = {(r["format"]["tank.fill_m"], r["shaper"]): r["largest_without_spill"] or 0.0 for r in rows}
    names = res.summary["shapers"]
    assert all(by[f, names[1]] > by[f, names[0]] for f in (0.06, 0.08))
