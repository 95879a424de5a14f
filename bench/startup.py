"""Benchmark: start-up wall time of the command line, against ``python -c "import numpy"``.

Timed in one run, each as a fresh process started with ``subprocess`` (median of
``--runs`` runs, after one untimed warm-up run that fills the OS file cache and numba's
cache):

- baseline: ``python -c "import numpy"`` (the floor: every command imports numpy);
- ``sloshshaper --help`` (lists the commands from a static table, imports no command);
- ``sloshshaper shaper zv --freq 2.5 --zeta 0.02`` (builds and prints one shaper).

The interpreter is this one (``sys.executable``); ``sloshshaper`` is the console script
next to it (the venv's ``bin/``), so the timing includes the script's own exit path
(``os._exit`` after flushing, no garbage collection at shutdown).

    .venv/bin/python bench/startup.py [--runs N]

Prints each median beside its target (issue 12, 2-core machine: ``--help`` <= 0.3 s,
``shaper zv`` <= 0.45 s) and the ratio to ``import numpy`` (less sensitive to how loaded
the machine is); never asserts.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path


def _script() -> list[str]:
    """The ``sloshshaper`` console script beside this interpreter (or ``python -m sloshshaper``)."""
    exe = Path(sys.executable)
    script = exe.with_name("sloshshaper")
    if script.exists():
        return [str(script)]
    found = shutil.which("sloshshaper")
    return [found] if found else [sys.executable, "-m", "sloshshaper"]


def median_wall_s(argv: list[str], runs: int) -> float:
    """Median wall time of ``runs`` runs of ``argv`` (stdout and stderr discarded), s."""
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)  # warm-up
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs per command (default 7)")
    args = ap.parse_args()
    cli = _script()
    cases = [
        ('python -c "import numpy"', [sys.executable, "-c", "import numpy"], None),
        ("sloshshaper --help", [*cli, "--help"], 0.3),
        ("sloshshaper shaper zv --freq 2.5 --zeta 0.02",
         [*cli, "shaper", "zv", "--freq", "2.5", "--zeta", "0.02"], 0.45),
    ]
    print(f"start-up, median of {args.runs} runs ({' '.join(cli)})")
    base = None
    for label, argv, target in cases:
        t = median_wall_s(argv, args.runs)
        base = t if base is None else base
        met = target is not None and t <= target
        goal = "baseline" if target is None else f"target <= {target:.2f} s: {'met' if met else 'NOT met'}"
        print(f"  {label:<46} {t:6.3f} s  {t / base:5.2f} x import numpy   ({goal})")


if __name__ == "__main__":
    main()
