"""Batched compiled engine vs a plain per-move scipy ``solve_ivp`` loop, measured in one run.

The thesis ZV enumeration (§4.3): A1 from 0.25 to 0.75 step 0.015 × t2 from 0.2 s to the
unshaped settling time step 0.01 s, 6 s moves of the thesis-lab rig. The thesis needed
0.3 s per move in MATLAB ode45 (18–20 min for the grid). Prints, never asserts.

Then the cost per move of each axis model (issue 13): the same kind of two-impulse ZV grid
(A1 0.25–0.75 × t2 over one period of the rig's first mode) shaping each preset's own move
(dc-motor thesis-lab: step, 6 s; servo belt-servo: trapezoid; ideal gantry-ideal: S-curve; the
automatic horizons) in the batched engine, beside the scipy path of the same moves
(``simulate_reference``: solve_ivp with events; for the ideal axis ``simulate_prescribed``,
scipy's expm per mode).

Issue 18's targets are printed beside the figures: the grid's kernel time (the compiled calls
alone, ``engine.run_mixed``) on two threads ≤ 0.08 s and ≥ 4 000x the plain scipy loop per move;
issue 13's: each axis model's cost per move ≤ 2x thesis-lab's.

With ``--against OLD/engine.py`` (a previous version of src/sloshshaper/simulate/engine.py, e.g.
``git show main:src/sloshshaper/simulate/engine.py > /tmp/engine_main.py``) the grid's kernel, and that of
the same kind of ZV grid of belt-servo's and gantry-ideal's own (shaped profile) moves, is also timed with
that engine, interleaved with this one in the same run (best of 5 each, so a change of the
machine's load hits both alike), and the rows are compared: an optimization is kept only if this shows it.
Both are then compiled by numba's JIT (``SLOSHSHAPER_ENGINE=jit``, which ``--against`` requires): the module
``make`` compiles ahead of time is bit-identical to it and as fast (tests/test_aot.py).

    .venv/bin/python bench/simulate.py [--against OLD/engine.py]
"""

from __future__ import annotations

import argparse
import atexit
import importlib.util
import os
import shutil
import tempfile
import time

import numpy as np

from sloshshaper import SloshshaperError
from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper
from sloshshaper.simulate import (
    backend,
    engine,
    simulate,
    simulate_batch,
    simulate_prescribed,
    simulate_reference,
)

N_BASELINE = 20
KERNEL_TARGET_S = 0.08  # issue 18: the ZV grid's kernel time on two threads
RATIO_TARGET = 4000  # issue 18: batched / plain per-move solve_ivp
AXIS_TARGET = 2.0  # issue 13: each axis model's cost per move / thesis-lab's


class KernelClock:
    """Sums the wall time inside the compiled batch calls (``engine.run_mixed``) and counts them while
    active; with ``captured``, keeps the last call's arguments there (``captured["call"]``)."""

    def __init__(self, captured: dict | None = None) -> None:
        self.total = 0.0
        self.calls = 0
        self._orig = engine.run_mixed
        self._captured = captured  # the last call's arguments, to rerun the same kernel (--against)

    def __enter__(self) -> KernelClock:
        def timed(*args, **kwargs):
            if self._captured is not None:
                self._captured["call"] = (args, kwargs)
            t0 = time.perf_counter()
            try:
                return self._orig(*args, **kwargs)
            finally:
                self.total += time.perf_counter() - t0
                self.calls += 1

        engine.run_mixed = timed
        return self

    def __exit__(self, *exc) -> None:
        engine.run_mixed = self._orig
#: (label, method, rtol, atol): scipy's defaults (as the thesis's ode45 defaults) and a tight setting
BASELINES = (("plain defaults", "RK45", 1e-3, 1e-6), ("tight", "RK45", 1e-6, 1e-9))


def _load(path: str):
    # a fresh copy each run: numba caches the old engine's compiled functions beside its file, and
    # reloading a cache of a module loaded from a path fails ("No module named '<dynamic>'")
    tmp = tempfile.mkdtemp(prefix="sloshshaper-against-")
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    copy = os.path.join(tmp, "engine_against.py")
    shutil.copyfile(path, copy)
    spec = importlib.util.spec_from_file_location("engine_against", copy)
    old = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(old)
    old.given_path = path  # what the output names
    return old


def against(old, label: str, args: tuple, kwargs: dict) -> None:
    """One batch's kernel with the engine ``old`` beside this one: interleaved best of 5, rows compared."""
    new_out, old_out = engine.run_mixed(*args, **kwargs), old.run_mixed(*args, **kwargs)  # also compiles
    same = np.all((new_out == old_out) | (np.isnan(new_out) & np.isnan(old_out)), axis=1)
    scale = np.maximum(np.abs(old_out[:, :4]), 1e-300)
    rel = float(np.max(np.abs(new_out[:, :4] - old_out[:, :4]) / scale))
    best = {"this": float("inf"), "previous": float("inf")}
    for _ in range(5):
        for which, mod in (("this", engine), ("previous", old)):
            t0 = time.perf_counter()
            mod.run_mixed(*args, **kwargs)
            best[which] = min(best[which], time.perf_counter() - t0)
    print(f"kernel vs {old.given_path}, {label}: this {best['this']:.3f} s, "
          f"previous {best['previous']:.3f} s, ratio {best['this'] / best['previous']:.3f} "
          f"(interleaved best of 5); rows bit-identical "
          f"{int(same.sum())}/{same.size}, largest relative metric difference {rel:.1e}")


def one_thread_kernel_s(args: tuple, kwargs: dict, repeat: int = 3) -> float:
    """Best wall time of one captured kernel call (``engine.run_mixed``) run on a single thread, s."""
    before = backend.get_threads()
    backend.set_threads(1)
    try:
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            engine.run_mixed(*args, **kwargs)
            best = min(best, time.perf_counter() - t0)
    finally:
        backend.set_threads(before)
    return best


def _zv_axes(t2_from: float, t2_to: float) -> tuple[np.ndarray, np.ndarray]:
    """Thesis §4.3's grid axes: A1 0.25-0.75 step 0.015, t2 from ``t2_from`` to ``t2_to`` step 0.01 s."""
    return (np.round(np.arange(0.25, 0.75 + 1e-9, 0.015), 6),
            np.round(np.arange(t2_from, t2_to + 1e-9, 0.01), 6))


def _two_impulse_grid(a1: np.ndarray, t2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(amplitudes, times) of the shapers A1 at 0 and 1 - A1 at t2 for every (A1, t2), A1-major."""
    a, t = np.meshgrid(a1, t2, indexing="ij")
    return np.stack([a.ravel(), 1.0 - a.ravel()], axis=1), np.stack([np.zeros(a.size), t.ravel()], axis=1)


def captured_grid(rig, t2_from: float) -> tuple[np.ndarray, tuple, dict]:
    """(amplitudes, args, kwargs): ``rig``'s two-impulse ZV grid (:func:`_zv_axes` from ``t2_from`` to the
    unshaped move's settling time) and the arguments of its kernel call (``engine.run_mixed``), captured
    from one ``simulate_batch``, to run that kernel again alone."""
    amps, times = _two_impulse_grid(*_zv_axes(t2_from, simulate(rig).settling_time_s))
    captured: dict = {}
    with KernelClock(captured):
        simulate_batch(rig, amps, times)
    args, kwargs = captured["call"]
    return amps, args, kwargs


def against_profiles(old) -> None:
    """``against`` on the same kind of ZV grid of belt-servo's and gantry-ideal's own (profile) moves."""
    for name in ("belt-servo", "gantry-ideal"):
        amps, args, kwargs = captured_grid(preset(name), 0.1)
        against(old, f"{name} ZV grid ({amps.shape[0]} moves)", args, kwargs)


def main(against_path: str | None = None) -> None:
    if against_path is not None and backend.ENGINE != "jit":
        raise SystemExit("bench/simulate.py: --against compiles both engines with numba's JIT: run it with "
                         "SLOSHSHAPER_ENGINE=jit")
    rig = preset("thesis-lab")
    t0 = time.perf_counter()
    unshaped = simulate(rig)
    t_first = time.perf_counter() - t0
    ts_unshaped = unshaped.settling_time_s
    a1, t2 = _zv_axes(0.2, ts_unshaped)
    amps, times = _two_impulse_grid(a1, t2)
    nb = amps.shape[0]
    print(f"thesis-lab rig, liquid model {rig.liquid.model} {rig.liquid.mesh}, {rig.modes().count} modes "
          f"up to {rig.modes().frequencies_hz.max():.2f} Hz; {os.cpu_count()} CPUs")
    print(f"unshaped 0.6 m move: settling {ts_unshaped:.3f} s, "
          f"residual {unshaped.residual_slosh_m * 1e3:.2f} mm, peak {unshaped.peak_slosh_m * 1e3:.2f} mm "
          f"(first call incl. loading compiled code {t_first:.2f} s)")
    print(f"ZV grid: {a1.size} A1 x {t2.size} t2 = {nb} moves of 6 s")

    t0 = time.perf_counter()
    simulate_batch(rig, amps[:4], times[:4])
    t_warm = time.perf_counter() - t0
    runs = []
    kernel = []
    captured = {}
    for _ in range(5):
        with KernelClock(captured) as clock:
            t0 = time.perf_counter()
            m = simulate_batch(rig, amps, times)
            runs.append(time.perf_counter() - t0)
        kernel.append(clock.total)
    t_batch = min(runs)
    rate_batch = nb / t_batch
    print(f"batched engine: {t_batch:.3f} s for the grid (best of 5: {', '.join(f'{r:.3f}' for r in runs)}; "
          f"first small batch {t_warm:.2f} s) -> {rate_batch:,.0f} moves/s")
    print(f"kernel time (compiled calls only, {backend.describe()}): "
          f"{min(kernel):.3f} s, {min(kernel) / nb * 1e6:.0f} us/move (target <= {KERNEL_TARGET_S} s on two "
          f"threads, quiet machine)")
    threads = backend.get_threads()
    if threads > 1:
        one = one_thread_kernel_s(*captured["call"])
        print(f"the same kernel on one thread: {one:.3f} s, {one / nb * 1e6:.0f} us/move; {threads} threads "
              f"are {one / min(kernel):.2f}x one (about {threads}x when each has a CPU to itself; less "
              f"when the CPUs are shared, e.g. a VM's two CPUs on one host core)")
    if against_path is not None:
        old = _load(against_path)
        against(old, f"thesis ZV grid ({nb} moves)", *captured["call"])
        against_profiles(old)

    rng = np.random.default_rng(4)
    pick = rng.choice(nb, N_BASELINE, replace=False)
    # the loop's one-time cost, scipy.integrate's import (~0.3 s; the engine's path never imports it), is
    # paid by a first, untimed move, as the engine's is by its first small batch. Timed within the 20
    # moves it added ~16 ms to each (63-70 ms per move instead of ~48 ms): the ratio read 30-45 % high
    t0 = time.perf_counter()
    simulate_reference(rig, rtol=BASELINES[0][2], atol=BASELINES[0][3], method=BASELINES[0][1])
    print(f"per-move solve_ivp: first call (the unshaped move, not timed below) "
          f"{time.perf_counter() - t0:.2f} s")
    rates = {}
    for label, method, rtol, atol in BASELINES:
        per, dev, failed = [], [], []
        for b in pick:
            t0 = time.perf_counter()
            try:
                r = simulate_reference(rig, Shaper(amps[b], times[b]), rtol=rtol, atol=atol, method=method)
            except SloshshaperError as err:  # e.g. chattering into the reference's event limit
                failed.append((b, time.perf_counter() - t0, str(err)))
                continue
            per.append(time.perf_counter() - t0)
            dev.append(abs(r.residual_slosh_m - m.residual_slosh_m[b]) / m.residual_slosh_m[b])
        per = np.array(per)
        rates[label] = 1.0 / per.mean()
        print(f"per-move solve_ivp, {label} ({method}, rtol {rtol:g}, atol {atol:g}, events at switches): "
              f"{per.sum():.2f} s for {per.size} moves -> {rates[label]:,.1f} moves/s (per move: mean "
              f"{per.mean() * 1e3:.1f} ms, sd {per.std() * 1e3:.1f} ms); residual slosh within "
              f"{max(dev) * 100:.2f} % of the engine's")
        for b, t, err in failed:  # a failed move is not counted in the loop's rate (it gave no result)
            print(f"  failed, not counted: A1 = {amps[b, 0]:.3f}, t2 = {times[b, 1]:.2f} s, after {t:.1f} s: "
                  f"{err}")
    for label, rate in rates.items():
        print(f"ratio batched / per-move ({label}): {rate_batch / rate:,.0f}x (target >= {RATIO_TARGET:,}x)")
    best = int(np.argmin(m.residual_slosh_m))
    print(f"grid optimum (min residual): A1 = {amps[best, 0]:.3f}, t2 = {times[best, 1]:.2f} s, residual "
          f"{m.residual_slosh_m[best] * 1e3:.2f} mm, settling {m.settling_time_s[best]:.3f} s "
          f"(thesis appendix C: A1 = 0.4, t2 = 0.52 s with its FE/experiment tuning); "
          f"all settled: {bool(m.settled.all())}")


def axis_costs() -> None:
    """Per-move cost of each axis model, batched engine beside the scipy path, in one run.

    The batched timings are interleaved (one round over the three presets, best of 7 rounds), so
    a change in the machine's load hits every model alike and the ratio to thesis-lab holds.
    """
    print("\ncost per move by axis model (two-impulse ZV grid on each preset's own move and horizon):")
    from sloshshaper.simulate.modeset import with_mode_set

    cases = []
    for name in ("thesis-lab", "belt-servo", "gantry-ideal"):
        # each preset's default mode set (the converged one; thesis-lab keeps its 10 Hz cut-off), the same
        # for the batched engine and the reference path
        rig = with_mode_set(preset(name))
        f1 = float(rig.modes().frequencies_hz[0])
        a1 = np.linspace(0.25, 0.75, 21)
        t2 = np.round(np.linspace(0.2, 0.2 + 1.0 / f1, 24), 2)
        amps, times = _two_impulse_grid(a1, t2)
        simulate_batch(rig, amps[:4], times[:4])  # load the compiled code
        cases.append((name, rig, amps, times))
    best = {name: float("inf") for name, *_ in cases}
    result = {}
    for _ in range(7):
        for name, rig, amps, times in cases:
            t0 = time.perf_counter()
            result[name] = simulate_batch(rig, amps, times)
            best[name] = min(best[name], time.perf_counter() - t0)
    base = best["thesis-lab"] / cases[0][2].shape[0]
    for name, rig, amps, times in cases:
        modes = rig.modes()
        nb = amps.shape[0]
        t_b, m = best[name], result[name]
        per = t_b / nb
        h, dur = m.dt_s, m.duration_s
        prof = rig.command.profile()
        pick = np.random.default_rng(1).choice(nb, 5, replace=False)
        t0 = time.perf_counter()
        for b in pick:
            sh = Shaper(amps[b], times[b])
            if rig.axis.model == "ideal":  # the scipy path of an ideal axis: simulate_prescribed
                simulate_prescribed(rig, simulate(rig, sh, duration_s=dur).x_cmd_m, dt_s=h)
            elif prof is not None:
                simulate_reference(rig, command=simulate(rig, sh, duration_s=dur).x_cmd_m, duration_s=dur)
            else:
                simulate_reference(rig, sh, duration_s=dur)
        per_ref = (time.perf_counter() - t0) / pick.size
        move = "step" if prof is None else type(prof).__name__
        print(f"  {name:12s} {rig.axis.model:8s} {move:16s} {modes.count:2d} modes, {round(dur / h)} steps "
              f"of {h * 1e3:g} ms: batched {per * 1e3:.3f} ms/move ({nb} moves in {t_b:.2f} s; "
              f"{per / base:.2f}x thesis-lab, target <= {AXIS_TARGET:g}x), "
              f"scipy {per_ref * 1e3:.0f} ms/move, "
              f"ratio {per_ref / per:,.0f}x")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", metavar="ENGINE_PY", help="a previous engine.py to time beside this one")
    main(parser.parse_args().against)
    axis_costs()
