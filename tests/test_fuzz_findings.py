"""The failures the CLI fuzz suite found (issue 16, tests/test_fuzz_cli.py), each pinned at its source.

Objective and fit weights are bounded to a finite range (1e308 overflowed the objective to nan and
the fit's residuals to inf); a run's move distance has a minimum (1e-300 m overflowed the residuals
normalised by it); the fit's text output says "n/a" with the reason where the stderr or the
condition number is infinite.
"""

from __future__ import annotations

import re

import pytest

from sloshshaper._errors import SloshshaperError
from sloshshaper.analysis.fit import MAX_WEIGHT as FIT_MAX_WEIGHT
from sloshshaper.analysis.fit import fit, synthetic_run
from sloshshaper.cli import main
from sloshshaper.design.objectives import MAX_WEIGHT, Objective
from sloshshaper.io.runs import Run
from sloshshaper.rig import preset


@pytest.mark.parametrize("mode", ["weighted", "band"])
def test_objective_weights_above_the_range_are_refused(mode):
    kw = {"fill_range_m": (0.02, 0.06)} if mode == "band" else {}
    match = r"objective weights \(weights\) must each be in \[0, 1e\+06\]"
    with pytest.raises(SloshshaperError, match=match):
        Objective(mode=mode, weights=(1e308, 1e308, 1e308, 1e308), **kw)
    assert Objective(mode=mode, weights=(MAX_WEIGHT, 0.0, 0.0, 1.0), **kw).weights[0] == MAX_WEIGHT


def test_design_cli_names_the_weights_flag_and_its_range(capsys):
    rc = main(["design", "zv", "--duration", "3", "--weights", "1e308,1e308,1e308,1e308", "--json"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert "(--weights) must each be in [0, 1e+06]" in err


def test_fit_weights_above_the_range_are_refused():
    rig = preset("thesis-lab")
    run = synthetic_run(rig, fill_m=0.0, distance_m=0.3, duration_s=1.0, seed=1)
    with pytest.raises(SloshshaperError, match=r"weights must each be in \(0, 1e\+06\]"):
        fit(rig, [run], "t1", weights=(1e308, 1e308), max_nfev=2)
    with pytest.raises(SloshshaperError, match=r"weights must each be in"):
        fit(rig, [run], "t1", weights=(1.0, FIT_MAX_WEIGHT * 2), max_nfev=2)


@pytest.mark.parametrize("d", [1e-300, -1e-5, 9.99e-5])
def test_a_run_distance_below_the_minimum_is_refused(d):
    with pytest.raises(SloshshaperError, match=r"distance_m must have \|distance\| >= 0.0001 m"):
        Run(t_s=[0.0, 0.01], x_m=[0.0, 0.0], level_m=[0.0, 0.0], distance_m=d)
    assert Run(t_s=[0.0, 0.01], x_m=[0.0, 0.0], level_m=[0.0, 0.0], distance_m=-1e-4).distance_m == -1e-4


@pytest.fixture
def short_run(tmp_path, monkeypatch):
    """The fuzz suite's recorded run (1.5 s at 10 ms): its static friction is not identifiable."""
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--duration", "1.5", "--dt", "0.01", "--csv", "run.csv"]) == 0
    return tmp_path / "run.csv"


def test_fit_cli_refuses_a_tiny_distance_in_one_line(short_run, capsys):
    capsys.readouterr()
    rc = main(["fit", str(short_run), "--max-nfev", "2", "--distance", "1e-300", "--json"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "RuntimeWarning" not in err
    assert "|distance| >= 0.0001 m, got 1e-300" in err


def test_fit_text_says_n_a_for_what_is_not_identifiable(short_run, capsys):
    capsys.readouterr()
    assert main(["fit", str(short_run), "--max-nfev", "2", "--out", "tuned.toml"]) == 0
    out = capsys.readouterr().out
    assert not re.search(r"\binf\b", out)
    static = next(line for line in out.splitlines() if line.startswith("static "))
    assert "n/a" in static and "(not identifiable)" in static
    assert "condition number n/a (a parameter is not identifiable)" in out
    head = [ln for ln in (short_run.parent / "tuned.toml").read_text().splitlines() if ln.startswith("#   ")]
    assert not any(re.search(r"\binf\b", ln) for ln in head)
    assert any(ln.startswith("#   static = ") and ln.endswith(" ± n/a (not identifiable)") for ln in head)
