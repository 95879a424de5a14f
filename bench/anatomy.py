"""Where the thesis ZV grid's kernel time goes: the share of event location, and of stick-slip.

Issue 18 asks for >= 4 000x the plain scipy loop; ``bench/simulate.py`` measures that ratio. This
script measures what the remaining ideas could at most give, on one thread (so the host's sharing
of its two CPUs does not enter), interleaved best of ``--repeat`` rounds:

- **Event location.** The engine locates each switching event to h/2**L on dyadic sub-steps, L =
  ``SUBSTEP_LEVELS`` (8). The same grid is run with L = 8 down to 3 (tables built for each L); the
  least-squares slope per level, times L, estimates (by linear extrapolation to L = 0) what locating
  the events costs at all; free event location would leave the rest. The slope is noisy (19-30 % of
  the kernel in twelve runs) and the times are not quite linear in L.
- **Stick-slip.** The same grid with friction set to zero: no stick-slip events (the ~1.6 a move left
  are the controller's saturation), no stick tests, and no early exit. Run to 400 steps a move (the
  moves with friction end after ~399 on average, and both share the same first steps), it is the grid
  without the stick-slip machinery; run to 600 as well, the difference gives the cost of one simulated
  grid step of bare propagation and metrics (the shared first steps and the per-move costs cancel).

Each row prints the kernel time, the mean switching events and steps per move, and how far the
residuals move from L = 8 (fewer levels are not an option: the events move, and so do the results).

    .venv/bin/python bench/anatomy.py [--repeat N]

Prints, never asserts (the shares are estimates; the host's speed varies, say "under load" beside them).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from simulate import captured_grid
from sloshshaper.rig import preset
from sloshshaper.simulate import backend, engine
from sloshshaper.simulate.simulator import SUBSTEP_LEVELS
from sloshshaper.simulate.system import P_FC, P_FS, P_H

LEVELS = tuple(range(SUBSTEP_LEVELS, 2, -1))  # the engine's event resolution first, down to h/2**3
OFF_STEPS = 400  # friction off: about the steps the moves with friction take (their early exit)


def _with_levels(args: tuple, levels: int, friction: bool = True, nsteps: int | None = None) -> tuple:
    """The captured ``engine.run_mixed`` arguments with tables for ``levels``, friction or none, and
    ``nsteps`` grid steps a move (default: the captured ones)."""
    systems = []
    for prm, _, _, omega, zeta, gamma, coef, shapes in args[1]:
        if not friction:
            prm = prm.copy()
            prm[P_FC] = prm[P_FS] = 0.0
        phi, g = engine.build_tables(prm, omega, zeta, gamma, coef, levels)
        systems.append((prm, phi, g, omega, zeta, gamma, coef, shapes))
    return (args[0], systems, levels, args[3] if nsteps is None else nsteps, *args[4:])


def main(repeat: int) -> None:
    amps, args, kwargs = captured_grid(preset("thesis-lab"), 0.2)
    h = float(args[1][0][0][P_H])
    nsteps = int(args[3])
    cases = [(f"events to h/2**{lev}", _with_levels(args, lev)) for lev in LEVELS]
    off_long, off_short = f"friction off, {nsteps} steps", f"friction off, {OFF_STEPS} steps"
    cases.append((off_long, _with_levels(args, SUBSTEP_LEVELS, friction=False)))
    cases.append((off_short, _with_levels(args, SUBSTEP_LEVELS, friction=False, nsteps=OFF_STEPS)))
    backend.set_threads(1)
    out = {label: engine.run_mixed(*a, **kwargs) for label, a in cases}  # also loads the compiled code
    best = {label: float("inf") for label, _ in cases}
    for _ in range(repeat):
        for label, a in cases:
            t0 = time.perf_counter()
            engine.run_mixed(*a, **kwargs)
            best[label] = min(best[label], time.perf_counter() - t0)
    nb = amps.shape[0]
    print(f"thesis-lab ZV grid, {nb} moves of {nsteps * h:g} s ({backend.describe()}, "
          f"interleaved best of {repeat}):")
    ref = out[cases[0][0]]
    for label, _ in cases:
        o = out[label]
        steps = (o[:, 7] / h).mean()  # exit time / h: the move's grid steps (the shared first ones included)
        moved = np.max(np.abs(o[:, 1] - ref[:, 1]) / np.abs(ref[:, 1]))
        tail = "" if label.startswith("friction off") else (
            f"; residuals within {moved:.1e} relative of h/2**{SUBSTEP_LEVELS}'s")
        print(f"  {label:24s} kernel {best[label]:.4f} s ({best[label] / nb * 1e6:5.1f} us/move): "
              f"{o[:, 8].mean():5.1f} events and {steps:5.1f} grid steps per move{tail}")
    t = np.array([best[f"events to h/2**{lev}"] for lev in LEVELS])
    slope = float(np.polyfit(np.array(LEVELS, dtype=float), t, 1)[0])
    full = best[cases[0][0]]
    located = slope * SUBSTEP_LEVELS
    print(f"event location: {slope * 1e3:.2f} ms per level, so ~{located:.3f} s of the {full:.3f} s "
          f"({located / full:.0%}) locates the events to h/2**{SUBSTEP_LEVELS}; free event location "
          f"would leave {full - located:.3f} s ({(full - located) / full:.2f}x today's kernel)")
    per_step = (best[off_long] - best[off_short]) / ((nsteps - OFF_STEPS) * nb)
    bare = best[off_short]
    print(f"friction off: {per_step * 1e9:.0f} ns a simulated grid step (bare propagation and metrics; "
          f"{OFF_STEPS} to {nsteps} steps); the grid without its stick-slip machinery ({OFF_STEPS} steps a "
          f"move, with friction {(ref[:, 7] / h).mean():.0f}) {bare:.3f} s, {bare / full:.0%} of the "
          f"{full:.3f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds (best of them)")
    main(parser.parse_args().repeat)
