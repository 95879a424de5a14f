"""Benchmark: the one-command report, whole process, against its time budget (issues 6 and 18).

Runs ``sloshshaper report`` as a user does — a fresh process, imports and the cached numba
kernels included — with ``--quick`` (issue 18: <= 2 s) and in full (``make demo``, <= 4 s) on
the thesis-lab preset: best of ``--runs`` wall times each, with the CPU time (user + system, the
render worker included) of that run beside it: on a loaded machine the wall time of a report that
draws in a second process depends on the other load, its CPU time much less. With ``--baseline DIR`` the same
runs use ``DIR/.venv/bin/python`` too (another checkout, e.g. main), interleaved with this
tree's, and the ratio baseline / this is printed, so both see the same machine load. Beside each
mode: the median time from the "wrote ..." line to the process's end (the exit, which waits for
the render worker's).

Then one instrumented run each (``--split``, default on): the same command in a fresh
process whose engine entry points (``engine.run_batch``, ``run_single``, ``build_tables``,
and every other ``engine.run_*``) and PNG encoder (``plotting.report.figure_png``) are wrapped
with timers, so each step the report prints (shared designs, each section, the recommendation)
is split into kernel time, PNG encoding and the rest (Python: set-up, optimizer, prose). The figures
and the GIF are drawn in a worker process meanwhile (``sloshshaper.report.render``), so the PNG
column counts only what this process drew itself (the worker's leftovers), and the step "figures
and animation (render worker): waited" is the time the report waited for the worker at the end.
The instrumented run is slower than a plain one by the timers only.

    .venv/bin/python bench/report.py [--runs N] [--baseline ../main] [--no-split]

Prints, never asserts. The machine is shared: say "under load" beside any figure from it.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BUDGET_S = {"quick": 2.0, "full": 4.0}  # issue 18: whole process, 2-core machine, quiet

#: runs in the measured interpreter: cli.main with timers around the kernels and the PNG encoder;
#: prints one JSON line on stdout: the steps the report names on stderr, each with its split
_INSTRUMENTED = r"""
import json, sys, time
T = {"kernel": 0.0, "png": 0.0, "kernel_calls": 0}
DEPTH = {"kernel": 0, "png": 0}
def timed(fn, key):
    def wrapper(*a, **k):
        DEPTH[key] += 1
        t = time.perf_counter()
        try:
            return fn(*a, **k)
        finally:
            DEPTH[key] -= 1
            if DEPTH[key] == 0:  # the outermost call only: entry points call one another
                T[key] += time.perf_counter() - t
                if key == "kernel":
                    T["kernel_calls"] += 1
    return wrapper
t_start = time.perf_counter()
from sloshshaper.simulate import engine
import sloshshaper.plotting.report as plotting_report
for name in [n for n in dir(engine) if n.startswith("run_")] + ["build_tables"]:
    if callable(getattr(engine, name, None)):
        setattr(engine, name, timed(getattr(engine, name), "kernel"))
plotting_report.figure_png = timed(plotting_report.figure_png, "png")
steps, mark = [], {"t": time.perf_counter(), "kernel": 0.0, "png": 0.0, "kernel_calls": 0}
class Steps:
    def write(self, text):
        for line in text.splitlines():
            if line and not line.startswith(" ") and (" s" in line or "ok in" in line):
                now = time.perf_counter()
                steps.append({"step": line.strip()[:60], "wall_s": now - mark["t"],
                              **{k: T[k] - mark[k] for k in ("kernel", "png", "kernel_calls")}})
                mark.update(t=now, **{k: T[k] for k in ("kernel", "png", "kernel_calls")})
        return len(text)
    def flush(self):
        pass
sys.stderr = Steps()
from sloshshaper.cli import main
rc = main(sys.argv[1:])
print(json.dumps({"rc": rc, "total_s": time.perf_counter() - t_start, "steps": steps, **T}))
"""


def _python(tree: Path | None) -> str:
    return sys.executable if tree is None else str(tree / ".venv" / "bin" / "python")


def plain(python: str, mode: str, out: Path) -> tuple[float, float, float]:
    """Wall time, CPU time (user + system, the render worker included) and the time from the
    "wrote ..." line to the process's end (the exit: the render worker's too), s, of one
    ``sloshshaper report`` process (``--quick`` when ``mode`` is quick)."""
    quick = ["--quick"] if mode == "quick" else []
    cmd = [python, "-m", "sloshshaper", "report", "--out", str(out), *quick]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=err, text=True)
        assert proc.stdout is not None
        t_wrote = math.nan
        for line in proc.stdout:
            if line.startswith("wrote ") and math.isnan(t_wrote):
                t_wrote = time.perf_counter()
        rc = proc.wait()
        wall = time.perf_counter() - t0
        if rc != 0:
            err.seek(0)
            raise SystemExit(f"{' '.join(cmd)} failed ({rc}): {err.read().decode(errors='replace')[-2000:]}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), t0 + wall - t_wrote


def split(python: str, mode: str, out: Path) -> dict:
    """The instrumented run's JSON (see the module docstring)."""
    argv = ["report", "--out", str(out), *(["--quick"] if mode == "quick" else [])]
    res = subprocess.run([python, "-c", _INSTRUMENTED, *argv], check=True, capture_output=True, text=True)
    return json.loads(res.stdout.splitlines()[-1])


def _print_split(label: str, doc: dict) -> None:
    k, p, tot = doc["kernel"], doc["png"], doc["total_s"]
    print(f"  {label}: {tot:5.1f} s in process = kernel {k:5.1f} s ({doc['kernel_calls']} calls) "
          f"+ PNG {p:4.1f} s + rest {tot - k - p:5.1f} s")
    for s in doc["steps"]:
        rest = s["wall_s"] - s["kernel"] - s["png"]
        print(f"      {s['step']:<46} {s['wall_s']:5.1f} s: kernel {s['kernel']:5.1f} "
              f"({s['kernel_calls']:4d}), PNG {s['png']:4.1f}, rest {rest:5.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1, help="plain runs per mode and tree (default 1)")
    ap.add_argument("--baseline", type=Path, default=None, help="another checkout with a .venv")
    ap.add_argument("--no-split", action="store_true", help="skip the instrumented runs")
    args = ap.parse_args()
    trees = {"this": None, **({"baseline": args.baseline} if args.baseline else {})}
    # the machine is shared: the load beside the figures says how far they are from quiet ones
    print("load average (1, 5, 15 min) at start: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    if os.environ.get("PYTHONDONTWRITEBYTECODE"):
        print("note: PYTHONDONTWRITEBYTECODE is set: every run recompiles this tree's modules "
              "(~0.1 s a user with .pyc files does not pay)")
    with tempfile.TemporaryDirectory() as tmp:
        for mode in ("quick", "full"):
            best: dict[str, float] = {}
            cpu: dict[str, float] = {}  # CPU of the best run: less sensitive to the machine's load
            tails: dict[str, list[float]] = {name: [] for name in trees}
            for i in range(args.runs):
                for name, tree in trees.items():
                    t, c, tail = plain(_python(tree), mode, Path(tmp) / f"{mode}-{name}-{i}")
                    tails[name].append(tail)
                    if t < best.get(name, float("inf")):
                        best[name], cpu[name] = t, c
            doc = json.loads((Path(tmp) / f"{mode}-this-0" / "report.json").read_text(encoding="utf-8"))
            this, budget = best["this"], BUDGET_S[mode]
            line = (f"{mode:5s}: {this:6.1f} s wall, best of {args.runs} "
                    f"({doc['elapsed_s']:.1f} s computing, {cpu['this']:.1f} s CPU), "
                    f"budget {budget:.0f} s -> {this / budget:.2f} of budget")
            if "baseline" in best:
                base = best["baseline"]
                line += (f"; baseline {base:.1f} s ({cpu['baseline']:.1f} s CPU), "
                         f"baseline / this {base / this:.2f} x")
            print(line)
            print("       from the report written to the process's end (median): " + ", ".join(
                f"{name} {statistics.median(v):.3f} s" for name, v in tails.items()))
            if not args.no_split:
                for name, tree in trees.items():
                    _print_split(name, split(_python(tree), mode, Path(tmp) / f"{mode}-{name}-split"))
    print("load average (1, 5, 15 min) at end:   {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))


if __name__ == "__main__":
    main()
