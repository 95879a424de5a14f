"""Benchmark: start-up wall time of the command line, against ``python -c "import numpy"``.

Timed in one run, each as a fresh process started with ``subprocess`` (best of and median
of ``--runs`` runs, after one untimed warm-up run that fills the OS file cache and numba's
cache):

- floor: ``python -c "import numpy"`` (every command that computes imports numpy);
- ``sloshshaper --help`` (lists the commands from a static table, imports no command, no numpy);
- ``sloshshaper shaper zv --freq 2.5 --zeta 0.02`` (builds and prints one shaper);
- ``sloshshaper simulate`` (one thesis-lab move; issue 18: <= 1.5 s after ``make demo``);
- ``sloshshaper design zv --fill 0.04`` (the thesis §4.3 grid and its 22-fill robustness sweep);
- ``sloshshaper design zvd --method ga --pop 60 --generations 20 --heights 0.04,0.05,0.06 --fill 0.05``
  (issue 18's GA ZVD 60 × 20 at three fills, whole process: <= 0.8 s).

The engine that ran is printed first (:mod:`sloshshaper.simulate.backend`: the module compiled
ahead of time by ``make``, which imports no numba, or numba's JIT with its disk cache).

The interpreter is this one (``sys.executable``); ``sloshshaper`` is the console script
next to it (the venv's ``bin/``), so the timing includes the script's own exit path
(``os._exit`` after flushing, no garbage collection at shutdown). With
``--baseline DIR`` the same commands also run with ``DIR/.venv/bin/sloshshaper`` (another
checkout, e.g. main) in the same run, interleaved, and the ratio baseline / this is printed.

    .venv/bin/python bench/startup.py [--runs N] [--baseline ../main]

Prints each figure beside its target (issue 12 and 18, 2-core machine, quiet: ``--help``
<= 0.3 s, ``shaper zv`` <= 0.45 s, ``simulate`` <= 1.5 s, ``design zv`` <= 0.6 s, the GA <= 0.8 s)
and the ratio to ``import numpy`` (less sensitive to how loaded the machine is); then the two design
commands beside one and one-per-core busy-loop processes of this session and beside one per core in
another session, against their quiet runs (issue 18: <= 1.5x; :func:`under_load`), beside two controls
of known parallelism timed the same way: a pure CPU loop on one process and the same loop on two (the
floor fair sharing sets, whatever the code). Never asserts.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import _competitors as competitors  # bench/_competitors.py (this script's directory is on sys.path)


def _script() -> list[str]:
    """The ``sloshshaper`` console script beside this interpreter (or ``python -m sloshshaper``)."""
    exe = Path(sys.executable)
    script = exe.with_name("sloshshaper")
    if script.exists():
        return [str(script)]
    found = shutil.which("sloshshaper")
    return [found] if found else [sys.executable, "-m", "sloshshaper"]


def _wall_s(argv: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t0


def timings(argvs: list[list[str]], runs: int) -> list[list[float]]:
    """Wall times, s, of ``runs`` runs of each of ``argvs``, interleaved (one warm-up run each first)."""
    for argv in argvs:
        _wall_s(argv)
    times: list[list[float]] = [[] for _ in argvs]
    for _ in range(runs):
        for i, argv in enumerate(argvs):
            times[i].append(_wall_s(argv))
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs per command (default 7)")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="another checkout whose .venv/bin/sloshshaper runs the same commands")
    args = ap.parse_args()
    cli = _script()
    base_cli = None
    if args.baseline is not None:
        base_cli = [str(args.baseline / ".venv" / "bin" / "sloshshaper")]
    cases = [
        ("--help", ["--help"], 0.3),
        ("shaper zv --freq 2.5 --zeta 0.02", ["shaper", "zv", "--freq", "2.5", "--zeta", "0.02"], 0.45),
        ("simulate", ["simulate"], 1.5),
        ("design zv --fill 0.04", ["design", "zv", "--fill", "0.04"], 0.6),
        ("design zvd GA 60x20, 3 fills", ["design", "zvd", "--method", "ga", "--pop", "60", "--generations",
                                          "20", "--heights", "0.04,0.05,0.06", "--fill", "0.05"], 0.8),
    ]
    probe = "from sloshshaper.simulate import backend; print(backend.describe())"
    engine = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    print(f"engine: {engine.strip()}")
    floor = min(timings([[sys.executable, "-c", "import numpy"]], args.runs)[0])
    print(f"start-up, best (median) of {args.runs} runs ({' '.join(cli)})"
          + (f" vs baseline {base_cli[0]}" if base_cli else ""))
    floor_label = 'python -c "import numpy"'
    print(f"  {floor_label:<36} {floor:6.3f} s  (floor)")
    quiet_best = {}  # each command's best, s: the controls are sized to the design commands'
    for label, argv, target in cases:
        argvs = [[*cli, *argv]] + ([[*base_cli, *argv]] if base_cli else [])
        got = timings(argvs, args.runs)
        best, med = min(got[0]), statistics.median(got[0])
        quiet_best[label] = best
        met = target is not None and best <= target
        goal = "" if target is None else f"  target <= {target:.2f} s: {'met' if met else 'NOT met'}"
        line = f"  {label:<36} {best:6.3f} s ({med:6.3f})  {best / floor:5.2f} x import numpy{goal}"
        if base_cli:
            b_best, b_med = min(got[1]), statistics.median(got[1])
            line += (f"\n  {'  baseline':<36} {b_best:6.3f} s ({b_med:6.3f})  "
                     f"baseline / this {b_best / best:5.2f} x")
        print(line)
    design = [(label, [*cli, *argv], None) for label, argv, _ in cases if label.startswith("design")]
    under_load([*design, *controls(max(quiet_best[label] for label, _, _ in design))], args.runs)


def _count_loop(n: int, procs: int) -> list[str]:
    """A pure CPU loop of ``n`` additions in each of ``procs`` processes (the parent forks the others
    and waits for them): no I/O, no threads, nothing for a scheduler to favour."""
    code = (f"import os\nkids = []\nfor _ in range({procs - 1}):\n    pid = os.fork()\n"
            f"    if pid == 0:\n        kids = None\n        break\n    kids.append(pid)\n"
            f"x = 0\nfor i in range({n}):\n    x += i\n"
            f"if kids is None:\n    os._exit(0)\nfor pid in kids:\n    os.waitpid(pid, 0)\n")
    return [sys.executable, "-c", code]


def controls(seconds: float) -> list[tuple[str, list[str], int]]:
    """The controls for :func:`under_load`: the loop sized to take about ``seconds`` quiet, on one process
    and on one per core (so as long quiet, each on a CPU of its own).

    Under fair sharing they bound what any command can get. Beside two busy loops of this session the
    one-process loop is one of three runnable tasks on two CPUs (2/3 of a CPU: 1.5x) and each of the
    two-process loop's is one of four (2x); a command that is serial for a time s and uses both cores
    for a time p then takes (1.5 s + 2 p) / (s + p) >= 1.5 its quiet time, equal only for p = 0."""
    cores = os.cpu_count() or 2
    probe = 2_000_000
    rate = probe / min(timings([_count_loop(probe, 1)], 3)[0])  # additions/s, with the start-up
    n = max(probe, int(rate * seconds))
    return [("control: CPU loop, 1 process", _count_loop(n, 1), 1),
            (f"control: CPU loop, {cores} processes", _count_loop(n, cores), cores)]


def under_load(cases: list[tuple[str, list[str], int | None]], runs: int) -> None:
    """The design commands, whole process, quiet and beside 1 and then one-per-core busy-loop processes.

    Issue 18: with another process keeping both cores busy, ``design zv`` and the GA design take at
    most 1.5x their quiet times. The quiet and loaded runs alternate (quiet, then loaded, ``runs``
    times for each competitor count: this machine's own load drifts within a minute); best and median
    of each, and their ratios. For the in-process figures (the library call alone, without the
    single-threaded start-up), see bench/design.py.

    The loops run in this session (1, then one per core), then one per core in a session of their own.
    With the scheduler's autogroups on, the last shares the machine by session: the command timed gets
    half of it, a whole CPU for its single-threaded start-up and one CPU for its two kernel threads.
    In this session each thread gets an equal share: 2/3 of a CPU for the start-up beside two loops,
    half a CPU per kernel thread (:mod:`_competitors`). The controls (:func:`controls`) print the ratio
    equal shares give them (:func:`_competitors.fair_share`) instead of the target.
    """
    cores = os.cpu_count() or 2
    grouped = competitors.autogroups()
    groups = "on" if grouped else "off"
    print(f"under load, whole process, best (median) of {runs} runs, quiet and loaded alternating "
          f"(sched autogroups {groups}; bench/_competitors.py):")
    # (busy loops, in a session of their own?): this session's 1 and one per core, as a job started with
    # '&' from the same shell; then one per core in another session, as another terminal's job
    for n_busy, own in [*sorted({(1, False), (cores, False)}), (cores, True)]:
        rounds = competitors.alternating(n_busy, runs, lambda _r: [_wall_s(argv) for _, argv, _ in cases],
                                         own_session=own)
        quiet, loaded = (list(zip(*side, strict=True)) for side in rounds)  # per case, its runs
        where = "in another session" if own else "in this session"
        for i, (label, _, procs) in enumerate(cases):
            qb, qm = min(quiet[i]), statistics.median(quiet[i])
            lb, lm = min(loaded[i]), statistics.median(loaded[i])
            if procs is None:
                verdict = f"target <= 1.5x: {'met' if lb / qb <= 1.5 else 'NOT met'}"
            else:
                share = competitors.fair_share(procs, n_busy, cores, own and grouped)
                verdict = f"equal shares give {share:4.2f}x"
            print(f"  {label:<30} quiet {qb:6.3f} s ({qm:6.3f}), beside {n_busy} busy {where} {lb:6.3f} s "
                  f"({lm:6.3f})  ratio {lb / qb:4.2f}x ({lm / qm:4.2f}x)  {verdict}")


if __name__ == "__main__":
    main()
