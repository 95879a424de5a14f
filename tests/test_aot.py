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
    digest.write_text(backend.source_digest(copies) + "\n")
    assert backend.is_fresh(copies, digest)
    data = copies[edited].read_bytes()
    copies[edited].write_bytes(data.replace(b"\n", b"\n ", 1))  # one byte more, anywhere
    assert not backend.is_fresh(copies, digest)
    copies[edited].write_bytes(data)
    assert backend.is_fresh(copies, digest)


def test_the_real_digest_covers_the_engine_its_metrics_constants_and_build():
    names = {p.name for p in backend.SOURCES}
    assert {"engine.py", "kernel_metrics.py", "system.py", "_aot.py"} <= names
    assert all(p.is_file() for p in backend.SOURCES)


@pytest.mark.skipif(backend.ENGINE != "aot", reason="the compiled module is not in use")
def test_the_compiled_batch_releases_the_gil():
    """While one Python thread runs a compiled batch, this thread keeps running Python code."""
    rig = preset("thesis-lab")
    t2 = np.linspace(0.2, 1.3, 200)
    amps = np.column_stack([np.full(t2.size, 0.6), np.full(t2.size, 0.4)])
    times = np.column_stack([np.zeros(t2.size), t2])
    before = backend.get_threads()
    backend.set_threads(1)  # the call runs in its own thread only (the setting is per calling thread)
    try:
        done = threading.Event()
        worker = threading.Thread(target=lambda: (simulate_batch(rig, amps, times), done.set()))
        ticks = 0
        worker.start()
        t0 = time.perf_counter()
        while not done.is_set():
            ticks += 1
        elapsed = time.perf_counter() - t0
        worker.join()
    finally:
        backend.set_threads(before)
    # with the GIL held for the whole call this loop would run only between Python bytecodes of
    # the worker (a few hundred ticks); released, it runs all along (millions per second)
    assert elapsed > 0.01 and ticks > 10_000, (ticks, elapsed)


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

