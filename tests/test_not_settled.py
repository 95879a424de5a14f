"""Issue 16, defect 3: a move that never reaches its target is "not settled" everywhere.

A cart that cannot move (the controller's gain and saturation 1e-9, μ 100, a 1e9 kg cart)
ends at 0 of a 0.6 m move. It has no settling time and no residual slosh: simulate, the
batch, design, compare and report say "not settled" with the reason, never a settling
time of 0 s, and a design whose moves do not reach the target is infeasible.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from sloshshaper.cli import main
from sloshshaper.rig import preset
from sloshshaper.simulate import (
    simulate,
    simulate_batch,
    simulate_prescribed,
    simulate_reference,
    simulate_voltage,
)

RIG = preset("thesis-lab")
STUCK_EDITS = {"mass_kg": "1e9", "mu": "100.0", "kp_v_per_m": "1e-9", "saturation_v": "1e-9"}


@pytest.fixture(scope="module")
def stuck_toml(tmp_path_factory):
    """The thesis rig file (`rig show --preset thesis-lab`) edited into a cart that cannot move."""
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["rig", "show", "--preset", "thesis-lab"]) == 0
    lines = []
    for line in buf.getvalue().splitlines():
        key = line.split("=")[0].strip()
        lines.append(f"{key} = {STUCK_EDITS[key]}" if key in STUCK_EDITS else line)
    path = tmp_path_factory.mktemp("stuck") / "stuck.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def stuck_rig(stuck_toml):
    from sloshshaper.io.config import load_rig

    return load_rig(stuck_toml)


def _assert_not_settled(r):
    assert not r.settled
    assert math.isnan(r.settling_time_s) and math.isnan(r.residual_slosh_m)
    assert "target" in r.not_settled_reason
    d = r.to_dict()
    assert d["settled"] is False and d["settling_time_s"] is None and d["residual_slosh_m"] is None
    assert "target" in d["not_settled_reason"]
    json.dumps(d, allow_nan=False)


def test_a_cart_that_cannot_move_is_not_settled_on_every_path(stuck_rig):
    r = simulate(stuck_rig)
    assert abs(r.final_error_m + 0.6) < 1e-6
    _assert_not_settled(r)
    _assert_not_settled(simulate_voltage(stuck_rig, np.zeros(10)))
    _assert_not_settled(simulate_reference(stuck_rig, duration_s=2.0))
    _assert_not_settled(simulate_prescribed(RIG, np.zeros(601), duration_s=6.0))
    b = simulate_batch(stuck_rig, np.array([[1.0], [1.0]]), np.array([[0.0], [0.0]]))
    assert not b.settled.any()
    rows = b.to_rows()
    assert all(row["settling_time_s"] is None and row["residual_slosh_m"] is None for row in rows)
    assert all("target" in row["not_settled_reason"] for row in rows)
    json.dumps(rows, allow_nan=False)
    # the ordinary move is untouched
    ok = simulate(RIG)
    assert ok.settled and ok.not_settled_reason is None and "not_settled_reason" not in ok.to_dict()


def test_a_cart_that_stops_short_is_not_settled():
    # stuck by friction 3 cm short of a 0.6 m move (static friction above Kp·e·C1): at rest,
    # but outside the ±2 % band around the target
    rig = RIG.with_controller(kp_v_per_m=1.5)
    r = simulate(rig, duration_s=12.0)
    assert abs(r.final_error_m) > 0.012
    _assert_not_settled(r)
    b = simulate_batch(rig, np.array([[1.0]]), np.array([[0.0]]), duration_s=12.0)
    assert not b.settled[0] and b.final_error_m[0] == pytest.approx(r.final_error_m, rel=1e-9)


def test_simulate_cli_says_not_settled_and_exits_1(stuck_toml, capsys):
    assert main(["simulate", "--config", str(stuck_toml), "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["settled"] is False and d["settling_time_s"] is None and d["residual_slosh_m"] is None
    assert main(["simulate", "--config", str(stuck_toml)]) == 1
    out = capsys.readouterr().out
    assert "NOT settled: " in out and "target" in out and "0.000 s" not in out
    assert main(["simulate", "--preset", "thesis-lab"]) == 0


def test_a_design_whose_moves_never_reach_the_target_is_infeasible(capsys):
    from sloshshaper.design import design

    r = design(RIG, "zv", kp_bounds_v_per_m=(1e-6, 1e-5), robustness_points=0)
    assert not r.feasible
    assert r.metrics["settling_time_s"] is None and r.metrics["residual_slosh_m"] is None
    assert r.metrics["settled"] is False and r.metrics["not_settled_reason"]
    d = r.to_dict()
    assert d["residual_ratio"] is None and d["settling_increase_s"] is None
    json.dumps(d, allow_nan=False)
    assert "target" in r.message and "n/a" in r.summary()
    assert main(["design", "zv", "--preset", "thesis-lab", "--kp-range", "1e-6:1e-5", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["feasible"] is False and out["metrics"]["residual_slosh_m"] is None
    assert all(v is None for v in out["robustness"]["residual_m"])


def test_compare_gives_a_run_that_never_moved_no_settling_time(stuck_rig, stuck_toml, capsys, tmp_path):
    from sloshshaper.analysis.compare import compare
    from sloshshaper.analysis.fit import synthetic_run
    from sloshshaper.io.runs import write_run

    run = synthetic_run(stuck_rig, distance_m=0.6, duration_s=3.0, noise_counts=0.0, source="still.csv")
    c = compare(stuck_rig, run)
    for m in (c.measured, c.closed_loop.metrics):
        assert not m.settled and math.isnan(m.settling_time_s) and "target" in m.not_settled_reason
    d = c.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["measured"]["settling_time_s"] is None and d["measured"]["settled"] is False
    assert d["closed_loop"]["metrics"]["residual_slosh_m"] is None
    path = tmp_path / "still.csv"
    write_run(path, run)
    assert main(["compare", "--config", str(stuck_toml), str(path)]) == 0
    out = capsys.readouterr().out
    assert "NOT settled" in out and "n/a" in out
