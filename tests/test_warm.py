"""The install-time warm-up (``python -m sloshshaper._warm``, run by ``make``): it reaches every
axis model and every move form through the public paths, and a warmed cache compiles nothing."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from sloshshaper._warm import warm_calls
from sloshshaper.rig import AXIS_MODELS, PRESETS
from sloshshaper.simulate import backend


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
    assert {"design zv grid", "design zvd ga"} <= set(labels)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="nothing is compiled without numba")
@pytest.mark.skipif(backend.ENGINE == "aot", reason="with the compiled module a command imports no numba "
                    "at all (tests/test_aot.py::test_a_command_imports_no_numba); this checks numba's cache")
def test_after_the_warm_up_a_command_compiles_nothing():
    """Run the warm-up, then ``simulate`` of the servo preset in a fresh process: numba never reports
    a cache save (a save is a compilation the warm-up missed). With the engine compiled ahead of
    time the command loads no numba at all (tests/test_aot.py); with the JIT it loads the cache."""
    warm = subprocess.run([sys.executable, "-m", "sloshshaper._warm", "-q"], capture_output=True, text=True,
                          timeout=1800, check=True)
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1"}
    assert "warm-up done" in warm.stdout and f"engine {backend.ENGINE}" in warm.stdout
    run = subprocess.run([sys.executable, "-m", "sloshshaper", "simulate", "--preset", "belt-servo"],
                         capture_output=True, text=True, timeout=600, check=True, env=env)
    assert "data saved" not in run.stdout + run.stderr
    assert "data loaded" in run.stdout + run.stderr


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="nothing is cached without numba")
def test_an_edited_compiled_source_is_rebuilt_not_run_stale(tmp_path):
    """What the warmed cache relies on: numba keys a cached kernel on its source file's content.

    The edit keeps the file's size and modification time (so only the content tells), the first
    run saves the kernel, the second loads it, the edited source's run must compile again and
    return the new value. (An edit of *another* module whose compiled functions or constants a
    kernel embeds is not seen this way: the engine guards kernel_metrics.py with a sha256 constant,
    tests/test_move_metrics.py.)"""
    src = tmp_path / "kern.py"
    src.write_text("from numba import njit\n\n@njit(cache=True)\ndef f(x):\n    return x + 1.0\n")
    code = "import sys; sys.path.insert(0, sys.argv[1]); import kern; print(kern.f(1.0))"
    # no .pyc: Python's own bytecode cache is keyed on (mtime, size), which this edit keeps, so
    # with bytecode written the stale module would run whatever numba does (a real edit changes
    # the mtime, which both caches see); here only numba's cache is under test
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1", "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
           "PYTHONDONTWRITEBYTECODE": "1"}

    def run() -> tuple[str, str]:
        res = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True,
                             timeout=600, check=True, env=env)
        value = res.stdout.strip().splitlines()[-1]
        return value, res.stdout + res.stderr

    first, log = run()
    assert first == "2.0" and "data saved" in log
    again, log = run()
    assert again == "2.0" and "data loaded" in log and "data saved" not in log
    stat = src.stat()
    src.write_text(src.read_text().replace("x + 1.0", "x + 2.0"))  # same length
    os.utime(src, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert src.stat().st_size == stat.st_size and src.stat().st_mtime_ns == stat.st_mtime_ns
    edited, log = run()
    assert edited == "3.0" and "data saved" in log
