"""The user's API: ``import sloshshaper as ss`` (issue 12, Build 6).

- ``import sloshshaper`` is cheap: it imports none of scipy, numba, matplotlib, pymoo;
- every name in ``sloshshaper.__all__`` resolves, and ``ss.simulate`` / ``ss.design`` are the
  functions whatever was imported before;
- results have a short ``repr``: a line of numbers, no array dump.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import sloshshaper as ss

HEAVY = ("scipy", "numba", "matplotlib", "pymoo")


def _run_python(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_import_is_cheap():
    heavy = _run_python(
        "import sys, sloshshaper\n"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}))"
    )
    assert heavy == "[]", f"import sloshshaper pulled in {heavy}"


@pytest.mark.parametrize("name", ss.__all__)
def test_every_public_name_resolves(name):
    value = getattr(ss, name)
    assert value is not None
    if name != "__version__":
        assert getattr(value, "__module__", "").startswith("sloshshaper") or not callable(value)


def test_all_is_sorted_unique_and_listed_by_dir():
    assert ss.__all__ == sorted(set(ss.__all__))
    assert set(ss.__all__) <= set(dir(ss))
    assert {"shapers", "simulate", "rig"} <= set(dir(ss))


def test_subpackages_are_reachable_and_unknown_names_raise():
    assert ss.shapers.Shaper is ss.Shaper
    assert ss.liquid.SloshModes is ss.SloshModes
    with pytest.raises(AttributeError, match="no_such_name"):
        ss.no_such_name  # noqa: B018


def test_simulate_and_design_are_the_functions_whatever_was_imported_first():
    # importing the subpackages first must not rebind ss.simulate / ss.design to them
    out = _run_python(
        "import sloshshaper.simulate.simulator, sloshshaper.design.run\n"
        "from sloshshaper.design import run\n"
        "from sloshshaper.simulate import SimResult\n"
        "import sloshshaper as ss\n"
        "from sloshshaper import simulate\n"
        "print(callable(ss.simulate), ss.simulate is simulate, ss.design is run.design, SimResult.__name__)"
    )
    assert out == "True True True SimResult"


# --------------------------------------------------------------------------- repr


def _check_short(obj: object) -> str:
    text = repr(obj)
    assert len(text) < 300, text
    assert "[" not in text and "\n" not in text, text
    assert text.startswith(type(obj).__name__ + "("), text
    return text


@pytest.fixture(scope="module")
def rig():
    return ss.preset("thesis-lab")


def test_short_repr_of_simulation_results(rig):
    shaper = ss.zv(2.5, 0.02)
    result = ss.simulate(rig, shaper)
    text = _check_short(result)
    assert f"steps={result.t_s.size}" in text and "mode='closed-loop'" in text
    batch = ss.simulate_batch(rig, [shaper.amplitudes] * 3, [shaper.times_s] * 3)
    assert "candidates=3" in _check_short(batch)


def test_short_repr_of_modes(rig):
    assert "model='fe'" in _check_short(rig.modes())


def test_short_repr_of_long_shapers_and_short_shapers_list_impulses():
    long = ss.Shaper(np.full(40, 1 / 40), np.arange(40) * 0.01, name="long")
    assert "impulses=40" in _check_short(long)
    assert "0.515706" in repr(ss.zv(2.5, 0.02))  # a few impulses are the shaper itself


def test_short_repr_of_design_result():
    from sloshshaper.design import LinearPlant

    result = ss.design(
        LinearPlant(time_resolution_s=0.01),
        "zv",
        time_bounds_s=(0.1, 0.3),
        grid_steps=(0.005, 0.001),
        robustness_points=0,
    )
    assert "kind='zv'" in _check_short(result)


def test_short_repr_of_robustness_curve(rig):
    curve = ss.robustness(rig, {"zv": ss.zv(2.5, 0.02), "unshaped": None}, [0.03, 0.04], duration_s=3.0)
    assert "fills=2" in _check_short(curve)


def test_short_repr_of_runs_comparisons_and_fits(rig):
    from sloshshaper.analysis import compare, fit
    from sloshshaper.analysis.fit import synthetic_run

    run = synthetic_run(rig, distance_m=0.3, duration_s=3.0, source="unshaped.csv")
    assert "label='unshaped'" in _check_short(run)
    assert "run='unshaped'" in _check_short(compare(rig, run))
    dry = synthetic_run(rig, fill_m=0.0, distance_m=0.3, duration_s=2.0, source="dry.csv")
    assert "params=" in _check_short(fit(rig, [dry], "t1"))
