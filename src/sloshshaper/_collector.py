"""The garbage collector's thresholds for a process that runs one command (the CLI, the render worker).

Importing numpy, scipy, numba and the library allocates ~10^6 long-lived objects, and the default
thresholds (700, 10, 10) scan them again and again (~280 collections, 0.08-0.25 s of a 1-2 s
``design zv``). Young generations are still collected (every 100 000 allocations), so cyclic
garbage of a long command (the report, a GA) stays bounded.
"""

from __future__ import annotations

import gc

__all__ = ["THRESHOLDS", "for_a_command"]

#: (generation 0, 1, 2) thresholds of :func:`gc.set_threshold` for a command's process
THRESHOLDS = (100_000, 50, 1000)


def for_a_command() -> None:
    """Set :data:`THRESHOLDS` (why: see the module)."""
    gc.set_threshold(*THRESHOLDS)
