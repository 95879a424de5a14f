"""Busy-loop processes for the benches' under-load runs (bench/design.py, bench/startup.py).

Not a benchmark itself: ``make bench`` runs the scripts whose names do not start with ``_``.
"""

from __future__ import annotations

import subprocess
import sys
import time


def busy(n: int) -> list[subprocess.Popen]:
    """``n`` busy-loop processes (one CPU each), given time to reach the run queue."""
    procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    time.sleep(0.5)
    return procs


def stop(procs: list[subprocess.Popen]) -> None:
    """End the processes of :func:`busy`."""
    for p in procs:
        p.kill()
        p.wait()
