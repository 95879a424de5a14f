"""The engine compiled ahead of time (``sloshshaper._aot``, run by ``make``) and its fallback.

- after ``make`` the engine is the compiled module and a command imports no numba at all;
- the module is used only while the digest of its sources matches (an edit of any one of them
  switches to numba's JIT, which compiles the edited source);
- its functions release the GIL (the engine runs a batch's blocks on Python threads);
- (slow) the compiled module and numba's JIT give the same rows bit for bit, for every axis model
  and command form: both are the same numba source, compiled for the same CPU.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from sloshshaper.rig import preset
from sloshshaper.simulate import backend, simulate_batch

JIT_ASKED = os.environ.get("SLOSHSHAPER_ENGINE", "").strip().lower() == "jit"


@pytest.mark.skipif(JIT_ASKED, reason="SLOSHSHAPER_ENGINE=jit asks for numba's JIT")
def test_make_built_the_engine_from_the_current_sources():
    assert backend.is_fresh(), "the compiled engine is missing or older than its sources: run `make`"
    assert backend.ENGINE == "aot" and backend.aot_module() is not None


@pytest.mark.skipif(JIT_ASKED, reason="SLOSHSHAPER_ENGINE=jit asks for numba's JIT")
@pytest.mark.parametrize("argv", [["simulate", "--preset", "belt-servo", "--json"],
                                  ["design", "zv", "--fill", "0.04", "--json"]])
def test_a_command_imports_no_numba(argv):
    code = ("import json, sys; from sloshshaper.cli import main; sys.argv = ['sloshshaper', *sys.argv[1:]]\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'llvmlite'))))")
    run = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=600,
                         check=True)
    assert json.loads(run.stdout.strip().splitlines()[-1]) == []


@pytest.mark.parametrize("edited", range(len(backend.SOURCES)))
def test_an_edit_of_any_source_makes_the_module_stale(tmp_path, edited):
    copies = []
    for i, src in enumerate(backend.SOURCES):
        dst = tmp_path / f"{i}-{src.name}"
        dst.write_bytes(src.read_bytes())
        copies.append(dst)
    digest = tmp_path / "digest"
    assert not backend.is_fresh(copies, digest)  # no digest: never fresh
    digest.write_text(backend.build_stamp(copies))
    assert backend.is_fresh(copies, digest)
    data = copies[edited].read_bytes()
    copies[edited].write_bytes(data.replace(b"\n", b"\n ", 1))  # one byte more, anywhere
    assert not backend.is_fresh(copies, digest)
    copies[edited].write_bytes(data)
    assert backend.is_fresh(copies, digest)


_TERMINATED_BUILD = """
import pathlib, sys
from sloshshaper.simulate import backend
backend.DIGEST_FILE = pathlib.Path(sys.argv[1]) / "_engine_aot.sha256"  # build into the test's directory
from sloshshaper import _aot
raise SystemExit(_aot.main(["-q"]))
"""


def test_a_terminated_build_leaves_nothing_behind(tmp_path):
    """SIGTERM (a CI timeout, ``kill``) during the build: exit status 143 and its directory empty again.

    Python's default SIGTERM ends the process without unwinding, which left the build's temporary
    directory (and any half-compiled module in it) next to the engine."""
    out = tmp_path / "out"
    out.mkdir()
    env = {**os.environ, "SLOSHSHAPER_ENGINE": "jit", "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}
    proc = subprocess.Popen([sys.executable, "-c", _TERMINATED_BUILD, str(out)], env=env)
    try:
        deadline = time.monotonic() + 120
        while not list(out.glob("_engine_aot.build-*")):  # the build has started compiling
            assert proc.poll() is None, "the build ended before it made its directory"
            assert time.monotonic() < deadline, "no build directory after 120 s"
            time.sleep(0.02)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=120) == 128 + signal.SIGTERM
    finally:
        if proc.poll() is None:
            proc.kill()
    assert list(out.iterdir()) == []


def test_a_module_built_for_another_cpu_is_not_loaded(tmp_path):
    src = tmp_path / "engine.py"
    src.write_text("x = 1\n")
    digest = tmp_path / "digest"
    digest.write_text(f"{backend.source_digest([src])}\n{backend.machine_key()}\n")
    assert backend.is_fresh([src], digest)
    digest.write_text(f"{backend.source_digest([src])}\nx86_64 0123456789abcdef\n")  # another CPU's flags
    assert not backend.is_fresh([src], digest)


def test_the_digest_covers_every_compiled_module_and_the_makefile_rule():
    """Every module that defines numba functions, the constants they freeze, the build script; and
    ``make`` rebuilds on a change of exactly these files (two lists kept by hand must agree)."""
    from pathlib import Path

    src = Path(backend.__file__).resolve().parents[1]
    compiled = {p for p in src.rglob("*.py") if "backend import njit" in p.read_text(encoding="utf-8")}
    sources = set(backend.SOURCES)
    assert compiled and compiled <= sources, compiled - sources
    assert {p.name for p in sources} == {"engine.py", "kernel_metrics.py", "system.py", "_aot.py"}
    makefile = (src.parents[1] / "Makefile").read_text(encoding="utf-8")
    line = next(x for x in makefile.splitlines() if x.startswith("ENGINE_SOURCES"))
    listed = line.split("addprefix src/sloshshaper/,")[1].rstrip(")").split()
    assert {src / p for p in listed} == sources


def _grid(n):
    rig = preset("thesis-lab")
    t2 = np.linspace(0.2, 1.3, n)
    return rig, np.column_stack([np.full(n, 0.6), np.full(n, 0.4)]), np.column_stack([np.zeros(n), t2])


@pytest.mark.skipif(backend.ENGINE != "aot", reason="the compiled module is not in use")
def test_the_compiled_batch_releases_the_gil():
    """While another thread is inside one compiled call (nothing but that call between the two flag
    writes), this thread keeps running Python code: a call holding the GIL would allow none."""
    from sloshshaper.simulate import engine

    rig, amps, times = _grid(300)
    captured = {}
    launch = engine._launch
    engine._launch = lambda *a: captured.setdefault("args", a)  # capture one launch's arguments
    try:
        simulate_batch(rig, amps, times)
    finally:
        engine._launch = launch
    kind, stack, levels, nsteps, ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, _, rows = (
        captured["args"])
    prms, phis, gs, modal, shapes, smax, nmodes, kts = stack
    out = np.zeros((rows.size, engine.N_OUT))
    args = (kind, prms, phis, gs, modal[0], modal[1], modal[2], modal[3], shapes, smax, nmodes, kts, levels,
            nsteps, ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, out, 0, 1)
    inside = threading.Event()
    done = threading.Event()

    def call():
        inside.set()
        backend.aot_module().batch_block(*args)
        done.set()

    worker = threading.Thread(target=call)
    worker.start()
    inside.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
    worker.join()
    assert np.all(out[:, 4] == 1.0)  # the call ran: every move settled
    assert ticks > 1000, ticks


def test_a_forked_child_runs_a_threaded_batch():
    """The pool's threads do not survive fork(): the child starts its own (it hung on the parent's)."""
    rig, amps, times = _grid(64)  # above SERIAL_STEPS: the threaded path, so the pool exists here
    parent = simulate_batch(rig, amps, times).residual_slosh_m
    pid = os.fork()
    if pid == 0:  # the child: exit 0 only with the parent's numbers
        try:
            ok = np.array_equal(simulate_batch(rig, amps, times).residual_slosh_m, parent)
        finally:
            os._exit(0 if ok else 1)
    deadline = time.monotonic() + 120.0
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, 9)
            os.waitpid(pid, 0)
            pytest.fail("the forked child's batch did not finish in 120 s")
        time.sleep(0.05)
    assert os.waitstatus_to_exitcode(status) == 0


def test_the_engine_api_takes_any_float_layout():
    """Non-contiguous, integer or list inputs at the engine's public entry points give the same rows
    as C-contiguous float64 ones (the compiled wrappers read raw memory: the engine converts)."""
    from sloshshaper.simulate import engine
    from sloshshaper.simulate.grid import choose_step
    from sloshshaper.simulate.simulator import SUBSTEP_LEVELS
    from sloshshaper.simulate.system import CoupledSystem

    rig = preset("thesis-lab")
    m = rig.modes()
    sys_ = CoupledSystem.from_rig(rig, m)
    prm = sys_.params(choose_step(rig, m))
    phi, g = engine.build_tables(prm, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    wide = np.zeros((sys_.omega.size, 2))
    wide[:, 0] = sys_.omega  # a strided column view
    engine._TABLES.clear()  # built again, not the cached arrays
    levels = np.int32(SUBSTEP_LEVELS)
    phi2, g2 = engine.build_tables(list(prm), wide[:, 0], sys_.zeta, sys_.gamma, sys_.coef, levels)
    assert np.array_equal(phi, phi2) and np.array_equal(g, g2)
    common = (sys_.kind, prm, phi, g, sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, sys_.shapes,
              SUBSTEP_LEVELS, 300, 1, np.array([0]), np.array([0.6]), np.zeros(0), 0.6, False)
    a = engine.run_single(*common)
    strided = np.asfortranarray(sys_.shapes)
    b = engine.run_single(sys_.kind, prm, phi, g, wide[:, 0], sys_.zeta, sys_.gamma, sys_.coef, strided,
                          SUBSTEP_LEVELS, 300, 1, [0], [0.6], np.zeros(0), 0.6, False)
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x, y, equal_nan=True)


_CASES = r"""
import dataclasses, hashlib, json
import numpy as np
from sloshshaper.rig import preset
from sloshshaper.simulate import backend, simulate, simulate_batch


def digests(obj):  # sha256 of the bytes of every numeric array and float field: exact, NaN and -0.0 too
    out = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, (float, np.ndarray)) and np.asarray(v).dtype.kind in "fiub":
            out[f.name] = hashlib.sha256(np.ascontiguousarray(v).tobytes()).hexdigest()
    return out


rows = {"engine": backend.ENGINE}
for name in ("thesis-lab", "belt-servo", "gantry-ideal"):
    rig = preset(name)
    f = rig.modes().frequencies_hz[0]
    a1 = np.linspace(0.3, 0.7, 9)
    amps = np.column_stack([a1, 1 - a1])
    times = np.column_stack([np.zeros(9), np.linspace(0.3, 0.7, 9) / f])
    fills = rig.tank.fill_m * np.linspace(0.8, 1.2, 9)
    kp = np.linspace(20.0, 40.0, 9) if rig.axis.model == "dc-motor" else None
    rows[name] = digests(simulate_batch(rig, amps, times, fills_m=fills, kp=kp))
    rows[name + " one move"] = digests(simulate(rig, keep_nodes=True))
print(json.dumps(rows))
"""


@pytest.mark.slow
@pytest.mark.skipif(backend.ENGINE != "aot", reason="the compiled module is not in use")
def test_compiled_module_and_jit_agree_bit_for_bit():
    """The same batches and single moves (every axis model, fills and gains mixed) in two processes:
    the compiled module's and numba's JIT's (which compiles them here: minutes)."""
    runs = {}
    for eng in ("aot", "jit"):
        env = {**os.environ, "SLOSHSHAPER_ENGINE": "jit" if eng == "jit" else ""}
        out = subprocess.run([sys.executable, "-c", _CASES], capture_output=True, text=True, timeout=1800,
                             check=True, env=env)
        runs[eng] = json.loads(out.stdout.strip().splitlines()[-1])
    assert runs["aot"].pop("engine") == "aot" and runs["jit"].pop("engine") == "jit"
    assert runs["aot"].keys() == runs["jit"].keys()
    for key in runs["aot"]:
        assert len(runs["aot"][key]) >= 5, key  # the arrays were found
        assert runs["aot"][key] == runs["jit"][key], key


def test_describe_names_the_jit_before_its_first_parallel_call():
    # numba.threading_layer() raises until a parallel kernel has run; describe() is printed by the benches
    code = "from sloshshaper.simulate import backend; print(backend.describe())"
    env = {**os.environ, "SLOSHSHAPER_ENGINE": "jit"}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, env=env)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("numba JIT, ") and "threads" in run.stdout
