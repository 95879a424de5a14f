"""Benchmark: the one-command report, whole process, against its time budget (issues 6 and 18).

Runs ``sloshshaper report`` as a user does — a fresh process, imports and the cached numba
kernels included — with ``--quick`` (issue 18: <= 2 s) and in full (``make demo``, <= 4 s) on
the thesis-lab preset: best of ``--runs`` wall times each, with the CPU time (user + system, the
render worker included) of that run beside it: on a loaded machine the wall time of a report that
draws in a second process depends on the other load, its CPU time much less. With ``--baseline DIR`` the same
runs use ``DIR/.venv/bin/python`` too (another checkout, e.g. main), interleaved with this
tree's, and the ratio baseline / this is printed, so both see the same machine load; the median wall
time of the runs is printed beside the best (one best-of-N moves by ~10 % run to run here). Beside each
mode: the median time from the "wrote ..." line to the process's end (the exit, which waits for
the render worker's).

Then one instrumented run each (``--split``, default on): the same command in a fresh
process whose engine entry points (``engine.run_batch``, ``run_single``, ``build_tables``,
and every other ``engine.run_*``) and figure jobs (``plotting.jobs.png_of``, ``gif_of``) are wrapped
with timers, so each step the report prints (shared designs, each section, the recommendation)
is split into kernel time, figures drawn in this process and the rest (Python: set-up, optimizer,
prose). The figures and the GIF are drawn in a worker process meanwhile
(``sloshshaper.report.render``), so the figures column counts only what this process drew itself (the
worker's leftovers), and the step "figures and animation (render worker): waited" is the time the
report waited for the worker at the end. The worker runs the same ``serve()`` with each job's span
logged, and a timeline lists every figure job of both processes (which is the critical path: the
worker, when it finishes after this process's last section). The instrumented run is slower than a
plain one by the timers only: the figure jobs are wrapped where the sections take them from, so this
process imports matplotlib only when it helps draw, as in a plain run; it sets up the BLAS threads and the
garbage collector as the console script does (``console_main``).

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

#: runs in the measured interpreter: cli.main with timers around the kernels and the figure jobs this
#: process draws itself; prints one JSON line on stdout: the steps the report names on stderr, each with
#: its split, and the timeline (each step's end, each figure job's span; s from this code's first line)
_INSTRUMENTED = r"""
import functools, json, os, sys, time
T = {"kernel": 0.0, "png": 0.0, "kernel_calls": 0}
DEPTH = {"kernel": 0, "png": 0}
T0 = time.time()
SPANS = []  # [who, what, start, end]: figure jobs drawn here, then the worker's
def timed(fn, key):
    @functools.wraps(fn)  # the same name and module: a wrapped job still pickles by reference
    def wrapper(*a, **k):
        DEPTH[key] += 1
        t = time.perf_counter()
        t_abs = time.time()
        try:
            return fn(*a, **k)
        finally:
            DEPTH[key] -= 1
            if DEPTH[key] == 0:  # the outermost call only: entry points call one another
                T[key] += time.perf_counter() - t
                if key == "kernel":
                    T["kernel_calls"] += 1
                else:
                    make = getattr(a[0], "make", fn.__name__) if a else fn.__name__
                    what = getattr(make, "__qualname__", str(make))
                    SPANS.append(["main", what, t_abs - T0, time.time() - T0])
    return wrapper
t_start = time.perf_counter()
from sloshshaper.cli import _setup_process
_setup_process()  # as the console script sets up a command, before numpy is imported
from sloshshaper.simulate import engine
import sloshshaper.plotting.jobs as jobs
import sloshshaper.report.render as render
for name in [n for n in dir(engine) if n.startswith("run_")] + ["build_tables"]:
    if callable(getattr(engine, name, None)):
        setattr(engine, name, timed(getattr(engine, name), "kernel"))
# the figure jobs, wrapped where the sections take them from (not plotting.report: importing it here
# would load matplotlib into this process, which the report does only when this process helps draw)
for name in ("png_of", "gif_of"):
    wrapped = timed(getattr(jobs, name), "png")
    setattr(jobs, name, wrapped)
    setattr(render, name, wrapped)
# the render worker: the same serve(), each job's span appended to a file
TRACE = os.environ["SLOSHSHAPER_BENCH_TRACE"]
WORKER = (
    "import functools, json, sys, time\n"
    "import sloshshaper.plotting.jobs as j\n"
    "out = open(sys.argv[1], 'a')\n"
    "def traced(fn):\n"
    "    @functools.wraps(fn)\n"
    "    def w(*a):\n"
    "        t0 = time.time()\n"
    "        try:\n"
    "            return fn(*a)\n"
    "        finally:\n"
    "            make = getattr(a[0], 'make', fn.__name__) if a else fn.__name__\n"
    "            what = getattr(make, '__qualname__', str(make))\n"
    "            out.write(json.dumps(['worker', what, t0, time.time()]) + '\\n')\n"
    "            out.flush()\n"
    "    return w\n"
    "for name in ('png_of', 'gif_of', 'preload'):\n"
    "    setattr(j, name, traced(getattr(j, name)))\n"
    "j.serve()\n"
)
class Popen(render.subprocess.Popen):
    def __init__(self, args, *a, **k):
        if len(args) == 3 and args[1] == "-c" and "serve()" in args[2]:
            args = [args[0], "-c", WORKER, TRACE]
        super().__init__(args, *a, **k)
shim = type(sys)("subprocess_traced")
shim.__dict__.update(render.subprocess.__dict__)
shim.Popen = Popen
render.subprocess = shim
steps, mark = [], {"t": time.perf_counter(), "kernel": 0.0, "png": 0.0, "kernel_calls": 0}
class Steps:
    def write(self, text):
        for line in text.splitlines():
            if line and not line.startswith(" ") and (" s" in line or "ok in" in line):
                now = time.perf_counter()
                steps.append({"step": line.strip()[:60], "wall_s": now - mark["t"], "end_s": time.time() - T0,
                              **{k: T[k] - mark[k] for k in ("kernel", "png", "kernel_calls")}})
                mark.update(t=now, **{k: T[k] for k in ("kernel", "png", "kernel_calls")})
        return len(text)
    def flush(self):
        pass
sys.stderr = Steps()
from sloshshaper.cli import main
rc = main(sys.argv[1:])
if os.path.exists(TRACE):
    for line in open(TRACE):
        who, what, a, b = json.loads(line)
        SPANS.append([who, what, a - T0, b - T0])
print(json.dumps({"rc": rc, "total_s": time.perf_counter() - t_start, "steps": steps,
                  "spans": sorted(SPANS, key=lambda s: s[2]), **T}))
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
    trace = out.parent / f"{out.name}.trace"
    env = {**os.environ, "SLOSHSHAPER_BENCH_TRACE": str(trace)}
    res = subprocess.run([python, "-c", _INSTRUMENTED, *argv], check=True, capture_output=True, text=True,
                         env=env)
    return json.loads(res.stdout.splitlines()[-1])


def _print_split(label: str, doc: dict) -> None:
    k, p, tot = doc["kernel"], doc["png"], doc["total_s"]
    print(f"  {label}: {tot:5.1f} s in process = kernel {k:5.1f} s ({doc['kernel_calls']} calls) "
          f"+ figures drawn here {p:4.1f} s + rest {tot - k - p:5.1f} s")
    for s in doc["steps"]:
        rest = s["wall_s"] - s["kernel"] - s["png"]
        print(f"      {s['step']:<46} {s['wall_s']:5.1f} s (ends {s['end_s']:4.1f} s): "
              f"kernel {s['kernel']:5.1f} ({s['kernel_calls']:4d}), figures {s['png']:4.1f}, "
              f"rest {rest:5.1f}")
    spans = doc.get("spans", [])
    worker = [sp for sp in spans if sp[0] == "worker"]
    if worker:  # the first job (preload) is taken as soon as the worker is up
        busy = sum(b - a for _, what, a, b in worker if what != "preload")
        print(f"    timeline, s from the instrumented process's first line: worker up at "
              f"{worker[0][2]:.2f} s, "
              f"drawing {busy:.2f} s, its last job done at {max(b for *_, b in worker):.2f} s; "
              f"process done at {doc['total_s']:.2f} s")
    for who, what, a, b in spans:
        print(f"      {who:6s} {a:5.2f}-{b:5.2f} s  {what[:60]}")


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
            walls: dict[str, list[float]] = {name: [] for name in trees}  # every run's, for the median
            for i in range(args.runs):
                for name, tree in trees.items():
                    t, c, tail = plain(_python(tree), mode, Path(tmp) / f"{mode}-{name}-{i}")
                    tails[name].append(tail)
                    walls[name].append(t)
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
            med = {name: statistics.median(v) for name, v in walls.items()}
            ratio = f" (baseline / this {med['baseline'] / med['this']:.2f} x)" if "baseline" in med else ""
            print("       median wall of the runs: "
                  + ", ".join(f"{name} {m:.2f} s" for name, m in med.items()) + ratio)
            print("       from the report written to the process's end (median): " + ", ".join(
                f"{name} {statistics.median(v):.3f} s" for name, v in tails.items()))
            if not args.no_split:
                for name, tree in trees.items():
                    _print_split(name, split(_python(tree), mode, Path(tmp) / f"{mode}-{name}-split"))
    print("load average (1, 5, 15 min) at end:   {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))


if __name__ == "__main__":
    main()
