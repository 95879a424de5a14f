"""The family task (one shaper designed against every cell), categorical axes, the cost line, task errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sloshshaper import SloshshaperError
from sloshshaper.rig import preset
from sloshshaper.simulate import simulate_batch
from sloshshaper.sweep import estimate_cost, plan_sweep, run_sweep, sweep_spec_from_toml
from sloshshaper.sweep.family import design_family, family_members

# belt-servo (first mode 1.49 Hz at 0.12 m) over the fills 0.08..0.12 m with the liquid damping
# scattered +-30 %: a family whose first mode spans ~1.3..1.5 Hz
FAMILY = """
[sweep]
name = "belt family"
rig = "belt-servo"
task = "family"
shapers = ["unshaped", "zvd"]
chunk_size = 4
[axes]
"tank.fill_m" = [0.08, 0.12]
[uncertain]
samples = 2
seed = 3
[uncertain.parameters."liquid.zeta_k_s"]
distribution = "uniform"
low = 0.7
high = 1.3
apply = "scale"
"""


@pytest.fixture(scope="module")
def family_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("family") / "s"
    spec = sweep_spec_from_toml(FAMILY)
    return spec, run_sweep(spec, out, scheduler="serial", progress=False, figures=False), out


def test_the_family_design_beats_the_closed_form_zvd_over_the_whole_family(family_run):
    _spec, res, _ = family_run
    names = [n for n, _ in res.plan.shapers]
    assert names[0].startswith("family design: ZVD over 4 of 4 cells")
    assert names[2].startswith("ZVD @ ")  # the registry's closed-form ZVD at the base rig's first mode
    cols = res.columns
    worst = [float(np.nanmax(cols["residual_slosh_m"][cols["shaper"] == i])) for i in range(3)]
    # every cell settled, so the worst is over all 4 cells
    assert np.all(cols["settled"])
    assert worst[0] <= worst[2], worst
    assert worst[0] < worst[1]
    fam = res.summary["family_design"]
    assert fam["over_family"]["worst_residual_m"] == pytest.approx(worst[0], rel=0, abs=0)
    assert fam["over_family"]["spill_probability"] == float(np.mean(cols["spill"][cols["shaper"] == 0]))
    assert fam["members"] == 4 and fam["cells"] == 4 and fam["kind"] == "zvd"
    assert len(fam["amplitudes"]) == 3 and sum(fam["amplitudes"]) == pytest.approx(1.0)


def test_the_family_design_is_deterministic_for_a_seed_and_not_redesigned_on_a_second_run(family_run):
    spec, res, out = family_run
    plan = plan_sweep(spec, shapers=res.plan.shapers)
    again = design_family(plan)
    first = res.plan.shapers[0][1]
    np.testing.assert_array_equal(again.shaper.amplitudes, first.amplitudes)
    np.testing.assert_array_equal(again.shaper.times_s, first.times_s)
    rerun = run_sweep(spec, out, scheduler="serial", progress=False, figures=False)
    assert rerun.computed_chunks == 0
    assert rerun.summary["family_design"]["amplitudes"] == first.amplitudes.tolist()


def test_a_large_family_is_subsampled_evenly_and_says_so():
    np.testing.assert_array_equal(family_members(4, 8), [0, 1, 2, 3])
    np.testing.assert_array_equal(family_members(9, 3), [0, 4, 8])
    spec = sweep_spec_from_toml(FAMILY.replace('task = "family"', 'task = "family"\nfamily_members = 3'))
    plan = plan_sweep(spec)
    assert plan.shapers[0][0].startswith("family design: ZVD over 3 of 4 cells")
    assert plan.family["members"] == 3


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (('task = "family"', 'task = "family"\nfamily_members = 0'), "family_members must be a whole number"),
        (
            ('task = "family"', 'task = "family"\nfamily_percentile = 0'),
            r"family_percentile must be .* \(0, 100\]",
        ),
        (
            ('task = "family"', 'task = "family"\ndesign = "zvdd"'),
            "design must be one of zv, zvd, dl, custom",
        ),
    ],
)
def test_bad_family_keys_are_refused_naming_them(edit, message):
    with pytest.raises(SloshshaperError, match=message):
        sweep_spec_from_toml(FAMILY.replace(*edit))


CATEGORICAL = """
[sweep]
rig = "belt-servo"
shapers = ["unshaped"]
[axes]
"tank.container" = [
  {shape = "rectangular", length_m = 0.3, width_m = 0.15, wall_height_m = 0.2},
  {shape = "cylinder", radius_mm = 80, height_mm = 200},
]
"command.move" = ["step", "scurve"]
"command.jerk_m_per_s3" = [40.0]
"""


def test_a_container_axis_and_a_move_axis_are_the_rigs_built_by_hand():
    from sloshshaper.liquid import Cylinder
    from sloshshaper.liquid.tank import Tank

    res = run_sweep(sweep_spec_from_toml(CATEGORICAL), scheduler="serial", progress=False)
    base = preset("belt-servo")
    box = dataclasses.replace(base, tank=Tank(0.3, 0.15, 0.2, base.tank.fill_m))
    cyl = base.with_container(Cylinder.from_mm(80, 200), base.tank.fill_m)
    step = dict(move="step", velocity_m_per_s=None, acceleration_m_per_s2=None, jerk_m_per_s3=None)
    scurve = dict(move="scurve", jerk_m_per_s3=40.0)
    # cells in C order: (box, step), (box, scurve), (cylinder, step), (cylinder, scurve)
    for cell, (rig, cmd) in enumerate([(box, step), (box, scurve), (cyl, step), (cyl, scurve)]):
        rig = dataclasses.replace(rig, command=dataclasses.replace(rig.command, **cmd))
        m = simulate_batch(rig, np.array([[1.0]]), np.array([[0.0]]))
        row = res.columns["cell"] == cell
        np.testing.assert_array_equal(res.columns["peak_slosh_m"][row], m.peak_slosh_m)
        np.testing.assert_array_equal(res.columns["first_mode_hz"][row], float(rig.modes().frequencies_hz[0]))
    grid = res.summary["tolerance"]["grid"]
    assert grid[3]["axes"]["tank.container"] == "cylinder radius_mm=80 height_mm=200"
    assert grid[3]["axes"]["command.move"] == "scurve"
    # the cylinder's first mode differs from the box's: the axis did change the container
    assert res.columns["first_mode_hz"][2] != res.columns["first_mode_hz"][0]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            ('"command.move" = ["step", "scurve"]', '"command.move" = ["step", "jog"]'),
            r"axis 'command.move': 'jog' is not one of step, trapezoid, scurve",
        ),
        (('"command.move" = ["step", "scurve"]', '"command.move" = []'), "axis 'command.move' is empty"),
        (("radius_mm = 80,", "radius_mm = 80, colour = 1,"), r"axis 'tank.container' \[1\].*colour"),
        (
            ("radius_mm = 80,", "fill_mm = 50, radius_mm = 80,"),
            r"axis 'tank.container' \[1\]: leave the fill out",
        ),
        (
            ('shape = "rectangular", length_m = 0.3,', 'shape = "rectangular",'),
            r"axis 'tank.container' \[0\]: a rectangular tank takes .*missing \['length_m'\]",
        ),
        (('shape = "cylinder"', 'shape = "sphere"'), r"\[1\]: shape must be one of rectangular"),
        (
            (
                "[axes]",
                '[uncertain.parameters."command.move"]\ndistribution = "uniform"\nlow = 0\nhigh = 1\n[axes]',
            ),
            "'command.move' is a grid axis",
        ),
    ],
)
def test_bad_categorical_axes_are_one_line_naming_the_key(edit, message):
    text = CATEGORICAL.replace(*edit)
    with pytest.raises(SloshshaperError, match=message) as err:
        sweep_spec_from_toml(text)
    assert "\n" not in str(err.value)


def test_the_cost_line_is_timed_on_the_sweep_s_own_cells():
    spec = sweep_spec_from_toml(CATEGORICAL)
    seen = []
    res = run_sweep(spec, scheduler="serial", progress=False, on_cost=seen.append)
    cost = seen[0]
    assert cost.basis.startswith("timed: another cell 3 took ")
    assert "timed" in cost.text() and cost.todo_chunks == 1
    assert cost.estimate_s > 0 and res.computed_chunks == 1
    # the estimate is the timed seconds per cell x cells / workers
    twice = estimate_cost(res.plan, 2, per_cell_s=0.5, basis="given")
    assert twice.estimate_s == 0.5 * 4 / 2 and twice.basis == "given"


def test_a_task_error_names_its_chunk_and_first_cell():
    text = """
[sweep]
rig = "thesis-lab"
shapers = [{name = "late", amplitudes = [0.5, 0.5], times_s = [0.0, 7.0]}]
chunk_size = 2
[axes]
"tank.fill_m" = [0.03, 0.04, 0.05]
"""
    with pytest.raises(SloshshaperError) as err:
        run_sweep(sweep_spec_from_toml(text), scheduler="serial", progress=False)
    msg = str(err.value)
    assert msg.startswith("chunk 0 (cells 0..1; first cell 0: tank.fill_m = 0.03): ")
    assert "shorter than the shaped move" in msg and "\n" not in msg


def test_spill_is_a_constraint_of_the_family_design():
    # thesis-lab with the thesis's 15 mm deflection limit: the closed-form ZVD at the nominal mode
    # (2.58 Hz) peaks at ~22 mm on every cell; a 4-impulse family design must keep every cell below
    text = """
[sweep]
rig = "thesis-lab"
task = "family"
design = "custom"
shapers = ["zvd"]
spill_limit_m = 0.015
chunk_size = 8
[uncertain]
samples = 6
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
"""
    res = run_sweep(sweep_spec_from_toml(text), scheduler="serial", progress=False)
    cols = res.columns
    fam = res.summary["family_design"]
    assert np.all(cols["spill"][cols["shaper"] == 1])  # the closed-form ZVD spills everywhere
    assert fam["feasible"] and fam["members_spill_fraction"] == 0.0
    assert not np.any(cols["spill"][cols["shaper"] == 0])
    assert np.max(cols["peak_slosh_m"][cols["shaper"] == 0]) < 0.015
    assert len(fam["amplitudes"]) <= 4
