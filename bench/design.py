"""Benchmark: shaper design on the thesis-lab rig, beside the thesis's 18-20 minutes.

Fast path: the design drivers hand whole populations to the batched simulator
(``simulate_batch``, compiled, parallel over candidates):

1. the full ZV enumeration of thesis §4.3 at h = 4 cm (A1 0.25..0.75 step 0.015 × t2
   0.2 s..T_s,u step 0.01 s, about 3 900 moves), target ≤ 1 s;
2. a 60 × 20 GA ZVD design over the three heights of eq. 4-4 at h = 5 cm (3 600 moves),
   target ≤ 2 s.

Baselines, in the same run: the same simulator called one candidate at a time (what a
per-candidate optimizer loop would do), timed on a sample and extrapolated; and the
thesis's MATLAB figure, 0.3 s per move (§4.3: "3570 possible scenarios ... 18 to 20
minutes").

    .venv/bin/python bench/design.py

Then each design quiet and with a competitor (one busy-loop process per core, started and stopped
by this script), the quiet and loaded runs alternating, best and median of 8 each, and the ratio
loaded / quiet (issue 18: ≤ 1.5×), with the engine's blocks per thread and with one (the baseline,
alternating), beside the kernel's own share of the time (``engine.run_mixed``, summed over the
design's calls) and the threading layer (``NUMBA_THREADING_LAYER=omp`` in the environment compares
OpenMP).

Prints, never asserts.
"""

from __future__ import annotations

import os
import time

import numpy as np

import _competitors as competitors  # bench/_competitors.py (this script's directory is on sys.path)
from simulate import KernelClock  # bench/simulate.py
from sloshshaper.design import build_problem, design
from sloshshaper.rig import preset
from sloshshaper.simulate import backend, engine, simulate_batch

THESIS_S_PER_MOVE = 0.3  # thesis §4.3
THESIS_ZV_MOVES = 3570  # thesis §4.3
SAMPLE = 40
GA_COMPUTE_TARGET_S = 0.3  # issue 18: GA ZVD 60 x 20 at three fills, compute


def one_at_a_time_s_per_move(rig, problem, X: np.ndarray) -> float:
    """Seconds per move when each candidate (at each height) is its own simulate_batch call."""
    a, t, _ = problem.decode(X)
    hs = problem.heights_m
    t0 = time.perf_counter()
    n = 0
    for i in range(a.shape[0]):
        for h in hs:
            simulate_batch(
                rig, a[i : i + 1], t[i : i + 1], fills_m=np.array([h]), duration_s=problem.duration_s
            )
            n += 1
    return (time.perf_counter() - t0) / n


def main() -> None:
    rig = preset("thesis-lab")
    t0 = time.perf_counter()
    design(rig, "zv", fill_m=0.04, grid_steps=(0.25, 0.3), robustness_points=0)  # compile / load the cache
    print(f"warm-up (loading the compiled engine, {backend.ENGINE}): {time.perf_counter() - t0:.2f} s")

    rng = np.random.default_rng(0)
    rows = []

    with KernelClock() as zv_clock:
        t0 = time.perf_counter()
        zv = design(rig, "zv", fill_m=0.04, robustness_points=0)
        t_zv = time.perf_counter() - t0
    pz = build_problem(rig, "zv", fill_m=0.04)
    per_zv = one_at_a_time_s_per_move(
        rig, pz, pz.lower + rng.random((SAMPLE, pz.n_var)) * (pz.upper - pz.lower)
    )
    rows.append(("ZV enumeration, h = 4 cm", zv.evaluations, t_zv, per_zv, 1.0))

    with KernelClock() as ga_clock:
        t0 = time.perf_counter()
        zvd = design(rig, "zvd", method="ga", fill_m=0.05, seed=0, robustness_points=0)
        t_ga = time.perf_counter() - t0
    pg = build_problem(rig, "zvd", fill_m=0.05)
    per_ga = one_at_a_time_s_per_move(
        rig, pg, pg.lower + rng.random((SAMPLE // 3, pg.n_var)) * (pg.upper - pg.lower)
    )
    rows.append(("GA ZVD 60x20, 3 heights, h = 5 cm", zvd.evaluations, t_ga, per_ga, 2.0))

    print()
    print(
        f"{'design':36s} {'moves':>6s} {'batched':>9s} {'moves/s':>8s} {'1-at-a-time':>12s} "
        f"{'ratio':>6s} {'thesis':>9s} {'ratio':>7s} {'target':>7s}"
    )
    for name, moves, t, per, target in rows:
        seq = per * moves
        tgt = f"<= {target:.0f} s"
        thesis = THESIS_S_PER_MOVE * moves
        print(
            f"{name:36s} {moves:6d} {t:8.2f}s {moves / t:8.0f} {seq:11.1f}s {seq / t:6.1f} "
            f"{thesis / 60:7.1f}min {thesis / t:7.0f} {tgt:>7s}"
        )
    print()
    print(f"compute (the compiled kernel calls): ZV enumeration {zv_clock.total:.3f} s in {zv_clock.calls} "
          f"calls; "
          f"GA ZVD {ga_clock.total:.3f} s in {ga_clock.calls} calls (issue 18: <= {GA_COMPUTE_TARGET_S} s, "
          f"quiet machine), whole design {t_ga:.3f} s")
    print(
        f"thesis §4.3: {THESIS_ZV_MOVES} moves × {THESIS_S_PER_MOVE} s = "
        f"{THESIS_ZV_MOVES * THESIS_S_PER_MOVE / 60:.1f} min ('18 to 20 minutes')"
    )
    print(
        f"ZV optimum: {zv.shaper}  residual {100 * zv.residual_ratio:.0f} % of unshaped, "
        f"+{zv.settling_increase_s:.3f} s settling"
    )
    print(f"ZVD (GA):   {zvd.shaper}  objective {zvd.objective:.3f}")


def timed_design(run, repeat: int = 3) -> tuple[float, float, int]:
    """Best of ``repeat``: (wall s, kernel s, kernel calls) of one design."""
    best = (float("inf"), 0.0, 0)
    for _ in range(repeat):
        with KernelClock() as clock:
            t0 = time.perf_counter()
            run()
            wall = time.perf_counter() - t0
        if wall < best[0]:
            best = (wall, clock.total, clock.calls)
    return best


def under_load(repeat: int = 8) -> None:
    """Each design quiet and beside 1 and then one-per-core busy-loop processes; ratio loaded / quiet.

    The quiet and loaded runs alternate (quiet, then loaded, ``repeat`` times for each competitor
    count), and the ratio is of the best of each, with the median beside it: this machine's own load
    drifts by tens of per cent within a minute, and a quiet reference taken before all the loaded runs
    moved as much as the ratio (issue 18's last stops: 0.79x beside two busy processes).

    Each run is made with the engine's blocks per thread (up to ``engine.BLOCKS_PER_THREAD``, of at
    least ``engine.BLOCK_MIN_STEPS`` time steps each) and, as the baseline, with one block per thread
    (each thread a fixed share of the call), alternating.

    The fair-share figure of the ratio for CPU-bound work with T threads on C cores beside N busy
    processes is (T + N) / C when T + N > C (:func:`_competitors.fair_share`): 1.5x for one competitor
    on two threads, 2x for two, what equal shares for every thread give. It is not a hard bound (the
    scheduler's shares are not exactly equal over a tenth of a second, and the best of 8 runs can fall
    below it); a ratio well above it is time lost waiting (OpenMP's barrier, or a fixed share of the
    work on a thread that shares its CPU).
    """
    rig = preset("thesis-lab")
    runs = {
        "design zv, h = 4 cm": lambda: design(rig, "zv", fill_m=0.04, robustness_points=0),
        "GA ZVD 60x20, 3 heights": lambda: design(rig, "zvd", method="ga", fill_m=0.05, seed=0,
                                                  robustness_points=0),
    }
    # the engine's policy: up to BLOCKS_PER_THREAD blocks per thread of at least BLOCK_MIN_STEPS steps
    # each (the GA's calls of ~180 moves stay at one block per thread, so its two rows differ by noise)
    blocks = {f"<= {engine.BLOCKS_PER_THREAD} blocks/thread": engine.BLOCKS_PER_THREAD,
              "1 block/thread (baseline)": 1}
    cores = os.cpu_count() or 2
    threads = backend.get_threads()
    print()
    print(f"under load: {backend.describe()}, {cores} CPUs (quiet and loaded runs alternate, best and "
          f"median of {repeat} each; the machine's own load is not controlled)")

    def one_round(r, own=engine.BLOCKS_PER_THREAD):
        """Each design with each block policy: {(design, policy): (wall s, kernel s, calls)}."""
        got = {}
        for name, run in runs.items():
            # the order flips each round: the first run after the competitors start is not always one
            for label, nblk in (reversed(blocks.items()) if r % 2 else blocks.items()):
                engine.BLOCKS_PER_THREAD = nblk
                try:
                    got[name, label] = timed_design(run, repeat=1)
                finally:
                    engine.BLOCKS_PER_THREAD = own
        return got

    for n_busy in sorted({1, cores}):
        rounds = competitors.alternating(n_busy, repeat, one_round)
        quiet, loaded = ({key: [got[key] for got in side] for key in side[0]} for side in rounds)
        floor = competitors.fair_share(threads, n_busy, cores)
        for name, label in quiet:
            q, lo = quiet[name, label], loaded[name, label]
            (wq, kq, nq), (wl, kl, _) = min(q), min(lo)
            mq = float(np.median([sample[0] for sample in q]))
            ml = float(np.median([sample[0] for sample in lo]))
            print(f"  {name:24s} {label:26s} quiet {wq:6.3f} s (kernel {kq:.3f} s, {nq} calls), beside "
                  f"{n_busy} busy {wl:6.3f} s (kernel {kl:.3f} s)  ratio {wl / wq:4.2f}x, medians "
                  f"{ml / mq:4.2f}x (fair share {floor:.2f}x; target <= 1.5x)")


if __name__ == "__main__":
    main()
    under_load()
