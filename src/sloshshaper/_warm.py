"""Run every command path once at install time, so that no command a user runs waits for a compiler.

``make`` (the engine step that ``make demo`` and ``make test`` depend on) builds the engine ahead
of time (:mod:`sloshshaper._aot`), then runs ``python -m sloshshaper._warm``. The engine's paths
then run from the compiled module (the engine is the only numba code), so this checks at install,
in about a second, that each reaches it with the argument types it was compiled for. Without the
compiled module (``SLOSHSHAPER_ENGINE=jit``, or a source edited since the build) the same calls
compile the kernels into numba's cache next to their source (``__pycache__/*.nbi``/``*.nbc``):
30-90 s on a 2-core machine, which a new user would otherwise pay inside the first ``simulate``
and again inside the first ``design``.

The warm-up calls the *public* paths on tiny problems (0.1 m moves, two candidates, a
3×3 design grid, a 3×2 GA), never the private kernels: which kernels and which argument
types a command reaches is the engine's business and changes with it; these paths reach
them the way the commands do. Every axis model (dc-motor, servo, ideal) runs each
command form (step, trapezoid, S-curve; one move, a batch, a batch over fills and gains,
the open-loop voltage drive), and the two design methods run once.

A changed source is never run stale: the compiled module is used only while the sha256 of its
sources matches (:mod:`sloshshaper.simulate.backend`), numba keys each cache entry on the
source file's modification time and size, and the engine's metrics module is guarded by a
sha256 of its source (``kernel_metrics``).

    python -m sloshshaper._warm [-q]

Prints what it warmed and the time it took.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from functools import partial

__all__ = ["main", "warm_calls"]

_DISTANCE_M = 0.1  # every warm-up move is this short: the kernels' types, not their run time, matter


def _rigs() -> Iterator[tuple[str, object]]:
    """(label, rig) for every preset and every move form its axis takes."""
    from sloshshaper.rig import PRESETS

    forms = {
        "step": {"move": "step"},
        "trapezoid": {"move": "trapezoid", "velocity_m_per_s": 0.5, "acceleration_m_per_s2": 2.0},
        "scurve": {"move": "scurve", "velocity_m_per_s": 0.5, "acceleration_m_per_s2": 2.0,
                   "jerk_m_per_s3": 20.0},
    }
    for name, full in PRESETS.items():
        rig = full.with_command(distance_m=_DISTANCE_M, duration_s=None)
        yield f"{name} (own move)", rig
        for form, changes in forms.items():
            if form == rig.command.move:
                continue
            base = {"move": "step", "velocity_m_per_s": None, "acceleration_m_per_s2": None,
                    "jerk_m_per_s3": None}
            yield f"{name} {form}", rig.with_command(**{**base, **changes})


def warm_calls() -> list[tuple[str, Callable[[], object]]]:
    """The warm-up: (label, call) pairs, each a public path on a tiny problem.

    Returns
    -------
    list of (str, callable)
        Calling each in turn compiles (or loads) every kernel signature the commands use.
    """
    import numpy as np

    from sloshshaper.design.run import design
    from sloshshaper.shapers import zv
    from sloshshaper.simulate import simulate, simulate_batch, simulate_voltage

    calls: list[tuple[str, Callable[[], object]]] = []
    for label, rig in _rigs():
        f = rig.modes().frequencies_hz[0]
        amps = np.array([[0.5, 0.5], [0.4, 0.6]])
        times = np.array([[0.0, 0.5 / f], [0.0, 0.45 / f]])
        fills = np.array([rig.tank.fill_m, 0.9 * rig.tank.fill_m])
        kp = np.array([20.0, 30.0]) if rig.axis.model == "dc-motor" else None  # gains: the motor's only
        calls += [
            (f"simulate {label}", partial(simulate, rig, zv(f, 0.02))),
            (f"simulate unshaped {label}", partial(simulate, rig, keep_nodes=True)),
            (f"simulate_batch {label}", partial(simulate_batch, rig, amps, times)),
            (f"simulate_batch fills+gains {label}",
             partial(simulate_batch, rig, amps, times, fills_m=fills, kp=kp)),
        ]
        if rig.axis.model == "dc-motor":
            calls.append((f"simulate_voltage {label}", partial(simulate_voltage, rig, np.full(50, 1.0))))
    from sloshshaper.rig import preset

    lab = preset("thesis-lab")
    calls += [
        ("design zv grid", lambda: design(lab, "zv", grid_steps=(0.2, 0.2), robustness_points=3,
                                          progress=False)),
        ("design zvd ga", lambda: design(lab, "zvd", method="ga", pop_size=4, generations=2,
                                         robustness_points=0, progress=False)),
    ]
    return calls


def main(argv: list[str] | None = None) -> int:
    """Run every warm-up call; print one line each (unless ``-q``) and the total time.

    Parameters
    ----------
    argv : list of str, optional
        ``["-q"]`` for the total only (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    quiet = "-q" in (sys.argv[1:] if argv is None else argv)
    t0 = time.perf_counter()
    for label, call in warm_calls():
        t = time.perf_counter()
        call()
        if not quiet:
            print(f"  warmed {label}: {time.perf_counter() - t:.1f} s", flush=True)
    from sloshshaper.simulate import backend

    print(f"warm-up done ({time.perf_counter() - t0:.0f} s, engine {backend.ENGINE}): no command compiles a "
          "kernel on first use")
    return 0


if __name__ == "__main__":
    sys.exit(main())
