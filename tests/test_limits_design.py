"""Issue 16, defect 4: every size a user gives a design or a recorded run is bounded, and
refused in one line naming the input and the limit BEFORE anything is simulated or allocated.

Each test makes the simulator (or the resampler) fail if it is reached, so it proves that
the check comes first; none allocates more than a few MB, on this branch or before it.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.design import LinearPlant, build_problem, design, plants
from sloshshaper.design.limits import (
    MAX_DESIGN_MOVES,
    MAX_EVALUATION_MOVES,
    MAX_FILLS,
    MAX_GENERATIONS,
    MAX_IMPULSES,
    MAX_POPULATION,
    SearchPlan,
)


class Reached(AssertionError):
    """The simulator was called: a limit was checked too late."""


def _boom(*args, **kwargs):
    raise Reached("a move was simulated before the limit was checked")


@pytest.fixture
def no_moves(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every plant and the batched simulator fail if called."""
    sim = importlib.import_module("sloshshaper.simulate")  # the subpackage, not ss.simulate the function
    monkeypatch.setattr(plants.RigPlant, "run_batch", _boom)
    monkeypatch.setattr(plants.LinearPlant, "run_batch", _boom)
    monkeypatch.setattr(sim, "simulate_batch", _boom)


def _fails(capsys: pytest.CaptureFixture[str], argv: list[str], *words: str) -> str:
    """Run the CLI: exit 2 and exactly one stderr line holding every word."""
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


# --------------------------------------------------------------------------- the CLI, no move simulated
@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["design", "zvd", "--pop", str(MAX_POPULATION + 1)], ("--pop", "2001", "2 000")),
        (["design", "zvd", "--pop", "1000000000000"], ("--pop", "1000000000000", "2 000")),
        (["design", "zvd", "--generations", str(MAX_GENERATIONS + 1)], ("--generations", "10001", "10 000")),
        (["design", "zvd", "--generations", "1000000000"], ("--generations", "1000000000")),
        (["design", "zvd", "--fill-range", "0.03:0.05", "--band-points", "1000000"],
         ("--band-points", "1000000", "1 000")),
        (["design", "custom", "--impulses", str(MAX_IMPULSES + 1)], ("--impulses", "21", "20")),
        # each flag within its limit, the product not: refused before the unshaped reference
        (["design", "zvd", "--pop", "2000", "--generations", "10000"],
         ("60 000 050 moves", "population 2000 × 10000 generations × 3 fills", "1 000 000")),
        (["design", "zvd", "--pop", "1000", "--fill-range", "0.03:0.05", "--band-points", "1000"],
         ("one generation", "1 001 000 moves", "250 000")),
        (["design", "zvd", "--generations", "100", "--duration", "600"],
         ("600 s moves", "1 000 000 of 6 s")),
    ],
)
def test_design_sizes_are_refused_before_any_move(
    capsys: pytest.CaptureFixture[str], no_moves: None, argv: list[str], words: tuple[str, ...]
) -> None:
    _fails(capsys, argv, *words)


# --------------------------------------------------------------------------- the library refuses alike
@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"pop_size": MAX_POPULATION + 1}, "pop_size=2001 exceeds the limit of 2 000"),
        ({"generations": MAX_GENERATIONS + 1}, "generations=10001 exceeds"),
        ({"fill_range_m": (0.03, 0.05), "band_points": MAX_FILLS + 1}, "band_points=1001 exceeds"),
        ({"heights": tuple(np.linspace(0.5, 1.0, MAX_FILLS + 2)), "weights": (1.0,) * (MAX_FILLS + 3)},
         r"height factors \(heights\) exceed the limit"),
        ({"n_impulses": MAX_IMPULSES + 1}, "n_impulses=21 exceeds"),
        ({"robustness_points": MAX_FILLS + 1}, "robustness_points=1001"),
        ({"pop_size": 2000, "generations": 10_000}, "the design would simulate"),
        ({"pop_size": 2000, "generations": 10_000, "method": "de"}, "the design would simulate"),
        ({"pop_size": 2000, "generations": 10_000, "method": "nsga2"}, "the design would simulate"),
        ({"pop_size": 1.5}, "whole number"),
        ({"pop_size": float("nan")}, "whole number"),
    ],
)
def test_design_limits_in_the_library(no_moves: None, kw: dict, match: str) -> None:
    kind = "custom" if "n_impulses" in kw else "zvd"
    with pytest.raises(SloshshaperError, match=match) as info:
        design(LinearPlant(), kind, **kw)
    assert "\n" not in str(info.value)


def test_drivers_and_grid_check_a_ready_problem(monkeypatch: pytest.MonkeyPatch) -> None:
    """A problem built first (its reference simulated), then handed to a driver or the grid."""
    from sloshshaper.design._recorder import Recorder
    from sloshshaper.design.drivers import polish, run_ga
    from sloshshaper.design.enumeration import grid_axes, run_grid

    prob = build_problem(LinearPlant(), "zvd")
    zv = build_problem(LinearPlant(), "zv", heights=(1.0, 0.75, 0.5), weights=(3, 2, 2, 1), method="grid")
    monkeypatch.setattr(plants.LinearPlant, "run_batch", _boom)
    rec = Recorder(prob)
    with pytest.raises(SloshshaperError, match="pop_size=2001"):
        run_ga(prob, rec, pop_size=MAX_POPULATION + 1)
    with pytest.raises(SloshshaperError, match="the design would simulate"):
        run_ga(prob, rec, pop_size=2000, generations=10_000)
    with pytest.raises(SloshshaperError, match="the design would simulate"):
        design(LinearPlant(), "zvd", problem=prob, pop_size=2000, generations=10_000)
    with pytest.raises(SloshshaperError, match="sweep over 1002 fills exceeds the limit of 1001"):
        prob.sweep(prob.lower, np.linspace(0.03, 0.05, MAX_FILLS + 2))
    with pytest.raises(SloshshaperError, match="max_iter=1000000000"):
        polish(prob, rec, prob.lower, max_iter=10**9)
    # a grid step so fine NumPy could not even size the axis: refused from the counts alone
    with pytest.raises(SloshshaperError, match="points"):
        grid_axes(prob, (1e-300, 1e-300, 0.01, 0.01))
    # 3 fills × a grid under its own point limit (500 000), over the move budget
    from sloshshaper.design.enumeration import MAX_GRID_POINTS

    n_t = grid_axes(zv, (0.015, 0.01))[1].size
    n_a = -(-400_000 // n_t)
    steps = ((zv.upper[0] - zv.lower[0]) / (n_a - 1), 0.01)
    points = grid_axes(zv, steps)[0].size * n_t
    assert MAX_DESIGN_MOVES < points * zv.n_heights and points <= MAX_GRID_POINTS
    with pytest.raises(SloshshaperError, match=r"grid points × 3 fills\), above the limit of 1 000 000"):
        run_grid(zv, Recorder(zv), steps)


def test_the_documented_sizes_fit_the_limits() -> None:
    """The thesis GA, the report's full settings and bench/ stay far inside the budget."""
    from sloshshaper.report.settings import ReportSettings

    st = ReportSettings.full()
    assert SearchPlan("ga", 60, 20, robustness_points=21).moves(3, 4) < MAX_DESIGN_MOVES // 100
    SearchPlan("ga", st.ga_population, st.ga_generations).check(3, 8, st.duration_s)  # the 5-impulse DL
    SearchPlan("nsga2", st.nsga2_population, st.nsga2_generations).check(
        st.pareto_band_points + 1, 4, st.duration_s
    )
    assert st.nsga2_population * (st.pareto_band_points + 1) < MAX_EVALUATION_MOVES
    # the limits themselves are accepted
    plan = SearchPlan("ga", MAX_POPULATION, MAX_GENERATIONS, robustness_points=MAX_FILLS)
    assert (plan.pop_size, plan.generations) == (MAX_POPULATION, MAX_GENERATIONS)
    SearchPlan("ga", 4, MAX_DESIGN_MOVES // 4 // 1000).check(1, 2, 6.0)


def test_a_small_design_still_runs() -> None:
    r = design(LinearPlant(), "zvd", method="ga", pop_size=8, generations=3, robustness_points=3)
    assert r.evaluations > 0
    # the largest robustness sweep accepted (the design fill joins its MAX_FILLS fills)
    r = design(LinearPlant(), "zv", method="ga", pop_size=4, generations=1, robustness_points=MAX_FILLS)
    assert r.robustness is not None and r.robustness.fills_m.size == MAX_FILLS + 1


# --------------------------------------------------------------------------- recorded runs
def _run_text(times: np.ndarray) -> str:
    head = "# shaper: 0.5@0, 0.5@0.19\n# distance_m: 0.6\n# fill_m: 0.04\nt_s,x_m,level_m\n"
    return head + "".join(f"{t:.6f},{min(t, 1.0) * 0.6:.6f},0\n" for t in times)


@pytest.fixture
def no_resampling(monkeypatch: pytest.MonkeyPatch) -> None:
    reader = importlib.import_module("sloshshaper.io.run_reader")
    monkeypatch.setattr(reader, "resample_run", _boom)


def test_a_corrupt_last_timestamp_is_refused_before_resampling(
    tmp_path, capsys: pytest.CaptureFixture[str], no_resampling: None
) -> None:
    """The reviewer's case: a 1 kHz run whose last time reads 1e6 s asked for 7.45 GiB."""
    from sloshshaper.io import read_run

    t = np.arange(6000) * 0.001
    t[-1] = 1e6
    p = tmp_path / "run.csv"
    p.write_text(_run_text(t))
    line = _fails(capsys, ["compare", str(p)], "line 6004", "1000000 s", "0.001 s", "100 ×")
    assert str(p) in line
    with pytest.raises(SloshshaperError, match="line 6004, column 1 't_s': time jumps"):
        read_run(p)


def test_a_long_gap_in_the_middle_is_refused(tmp_path, no_resampling: None) -> None:
    from sloshshaper.io import read_run

    t = np.arange(3000) * 0.001
    t[1500:] += 5.0  # five seconds lost after row 1500
    p = tmp_path / "gap.csv"
    p.write_text(_run_text(t))
    with pytest.raises(SloshshaperError, match=r"line 1505, column 1 't_s': time jumps from 1.499 s to 6.5"):
        read_run(p)


def test_a_resampled_run_larger_than_the_limit_is_refused(tmp_path, no_resampling: None) -> None:
    """Every step within 100 × the median, but the uniform grid would exceed MAX_RUN_SAMPLES."""
    from sloshshaper.io import read_run
    from sloshshaper.io.run_types import MAX_RUN_SAMPLES

    n = MAX_RUN_SAMPLES // 50 + 10  # ~40 000 steps of 1 ms (the median) and as many of 50 ms
    steps = np.concatenate([np.full(n + 1, 0.001), np.full(n, 0.05)])
    t = np.concatenate([[0.0], np.cumsum(steps)])
    p = tmp_path / "long.csv"
    p.write_text("t_s,x_m,level_m\n" + "".join(f"{v:.4f},0,0\n" for v in t))
    with pytest.raises(SloshshaperError, match=f"above the limit of {MAX_RUN_SAMPLES} samples"):
        read_run(p)


def test_resampling_and_compare_check_the_grid_size_first(monkeypatch: pytest.MonkeyPatch) -> None:
    from sloshshaper.analysis.compare import compare
    from sloshshaper.io import Run
    from sloshshaper.rig import preset
    from sloshshaper.shapers import Shaper

    run = Run(t_s=[0.0, 0.01, 0.02], x_m=[0.0, 0.0, 0.0], level_m=[0.0, 0.0, 0.0])
    with pytest.raises(SloshshaperError, match="samples, above the limit"):
        run.resampled(1e-300)
    sim = importlib.import_module("sloshshaper.simulate")
    for name in ("simulate", "simulate_prescribed", "simulate_voltage"):
        monkeypatch.setattr(sim, name, _boom)
    long = Run(t_s=[0.0, 1e300], x_m=[0.0, 0.6], level_m=[0.0, 0.0], distance_m=0.6,
               shaper=Shaper([1.0], [0.0]))
    with pytest.raises(SloshshaperError, match="model steps"):
        compare(preset("thesis-lab"), long)


def test_fit_evaluation_budget_is_bounded() -> None:
    from sloshshaper.analysis.fit import MAX_NFEV, fit
    from sloshshaper.io import Run
    from sloshshaper.rig import preset

    run = Run(t_s=[0.0, 0.01, 0.02], x_m=[0.0, 0.0, 0.0], level_m=[0.0, 0.0, 0.0], distance_m=0.6)
    for bad in (0, MAX_NFEV + 1, 10**9, 2.5):
        with pytest.raises(SloshshaperError, match=r"max_nfev=.* must be a whole number in \[1, 2000\]"):
            fit(preset("thesis-lab"), [run], "t1", max_nfev=bad)
