"""Busy-loop processes for the benches' under-load runs (bench/design.py, bench/startup.py).

Not a benchmark itself: ``make bench`` runs the scripts whose names do not start with ``_``.
"""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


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


def alternating(n_busy: int, rounds: int, one_round: Callable[[int], T]) -> tuple[list[T], list[T]]:
    """``rounds`` times ``one_round(r)`` quiet, then beside ``n_busy`` busy-loop processes (started
    before it, stopped after it, also on an error); the quiet and the loaded results, round by round.
    Alternating, because this machine's own load drifts within a minute."""
    quiet, loaded = [], []
    for r in range(rounds):
        quiet.append(one_round(r))
        procs = busy(n_busy)
        try:
            loaded.append(one_round(r))
        finally:
            stop(procs)
    return quiet, loaded
