"""Busy-loop processes for the benches' under-load runs (bench/design.py, bench/startup.py).

Not a benchmark itself: ``make bench`` runs the scripts whose names do not start with ``_``.

Where the busy loops run matters on Linux. With the scheduler's autogroups on
(``/proc/sys/kernel/sched_autogroup_enabled`` = 1, the default of most distributions' kernels and of
this machine's), the CPU time is shared between *sessions* first and between the threads of a
session after that. Loops started by the bench itself (``own_session=False``: like a job started
with ``&`` from the same shell) compete thread by thread with the command timed. Loops started in a
session of their own (``own_session=True``: another terminal's job, a service) are one group, and the
command timed gets the other half of the machine however many threads either side runs.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

_LOOP = "while True: pass"
# one process in a session of its own that forks the others: all its loops share one autogroup
_SESSION = ("import os, sys\nfor _ in range(int(sys.argv[1]) - 1):\n    if os.fork() == 0:\n        break\n"
            + _LOOP)


def autogroups() -> bool:
    """Whether this kernel shares CPU time between sessions first (sched autogroups on)."""
    try:
        return Path("/proc/sys/kernel/sched_autogroup_enabled").read_text().strip() == "1"
    except OSError:
        return False


def fair_share(tasks: int, n_busy: int, cores: int, by_session: bool = False) -> float:
    """The wall-time ratio, loaded / quiet, that equal CPU shares give ``tasks`` CPU-bound threads or
    processes (one CPU each when quiet, ``tasks`` <= ``cores``) beside ``n_busy`` busy loops: each of
    the tasks + loops gets cores / (tasks + loops) of a CPU, or, shared ``by_session`` (autogroups on,
    the loops in another session), the tasks get half the machine.

    Not a hard bound: the shares are not exactly equal over a tenth of a second, and the best of a few
    runs can fall below it."""
    if by_session:
        return max(1.0, tasks / (cores / 2))
    return max(1.0, (tasks + n_busy) / cores)


def busy(n: int, own_session: bool = False) -> list[subprocess.Popen]:
    """``n`` busy loops (one CPU each), given time to reach the run queue: ``n`` processes of this
    session, or with ``own_session`` one process group of ``n`` in a new session."""
    if own_session:
        procs = [subprocess.Popen([sys.executable, "-c", _SESSION, str(n)], start_new_session=True)]
    else:
        procs = [subprocess.Popen([sys.executable, "-c", _LOOP]) for _ in range(n)]
    time.sleep(0.5)
    return procs


def stop(procs: list[subprocess.Popen]) -> None:
    """End the processes of :func:`busy` (and the loops an own-session leader forked)."""
    for p in procs:
        try:
            if os.getpgid(p.pid) == p.pid:  # an own-session leader: its forked loops are in its group
                os.killpg(p.pid, signal.SIGKILL)
            else:
                p.kill()
        except ProcessLookupError:
            pass
        p.wait()


def alternating(n_busy: int, rounds: int, one_round: Callable[[int], T],
                own_session: bool = False) -> tuple[list[T], list[T]]:
    """``rounds`` times ``one_round(r)`` quiet, then beside ``n_busy`` busy loops (:func:`busy`; started
    before it, stopped after it, also on an error); the quiet and the loaded results, round by round.
    Alternating, because this machine's own load drifts within a minute."""
    quiet, loaded = [], []
    for r in range(rounds):
        quiet.append(one_round(r))
        procs = busy(n_busy, own_session)
        try:
            loaded.append(one_round(r))
        finally:
            stop(procs)
    return quiet, loaded
