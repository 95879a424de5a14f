"""The install-time warm-up (``python -m sloshshaper._warm``, run by ``make``): it reaches every
axis model and every move form through the public paths, and a warmed cache compiles nothing."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from sloshshaper._warm import warm_calls
from sloshshaper.rig import AXIS_MODELS, PRESETS


def test_warm_up_reaches_every_axis_model_move_form_and_path():
    labels = [label for label, _ in warm_calls()]
    assert len(labels) == len(set(labels))
    axes = {rig.axis.model for rig in PRESETS.values()}
    assert axes == set(AXIS_MODELS), "a preset per axis model: the warm-up reaches each through the presets"
    for name, rig in PRESETS.items():
        forms = ["(own move)"] + [f for f in ("step", "trapezoid", "scurve") if f != rig.command.move]
        for path in ("simulate", "simulate unshaped", "simulate_batch", "simulate_batch fills+gains"):
            for form in forms:
                assert f"{path} {name} {form}" in labels
        if rig.axis.model == "dc-motor":  # the open-loop voltage drive exists for the motor only
            assert f"simulate_voltage {name} (own move)" in labels
    assert {"design zv grid", "design zvd ga", "stream shaper"} <= set(labels)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="nothing is compiled without numba")
def test_after_the_warm_up_a_command_compiles_nothing():
    """Run the warm-up, then ``simulate`` of the servo preset in a fresh process: numba reports
    cache loads, never a save (a save is a compilation the warm-up missed)."""
    warm = subprocess.run([sys.executable, "-m", "sloshshaper._warm", "-q"], capture_output=True, text=True,
                          timeout=1800, check=True)
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1"}
    assert "numba cache warm" in warm.stdout
    run = subprocess.run([sys.executable, "-m", "sloshshaper", "simulate", "--preset", "belt-servo"],
                         capture_output=True, text=True, timeout=600, check=True, env=env)
    assert "data loaded" in run.stdout + run.stderr
    assert "data saved" not in run.stdout + run.stderr
