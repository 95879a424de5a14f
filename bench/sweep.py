"""A Dask sweep of about 200 000 moves: 1 vs 2 workers, scheduler overhead, beside the in-process engine.

The sweep: the thesis-lab rig (6 s moves), ten shapers (unshaped and closed forms at the first
mode), four fills (35-45 mm) and the controller gain scattered (normal, 25 V/m ± 10 %, Latin
hypercube) — 5 000 draws per fill, 20 000 cells, 200 000 moves, chunks of 200 cells (2 000
moves, one batched engine call each). Measured in one run:

- throughput (moves/s) on a LocalCluster of 1 worker and of 2 workers (one process, one
  thread and one numba thread each; the cluster is started and warmed up before the clock), and
  their ratio (issue 17: >= 1.7 on a 2-core machine);
- scheduler overhead = 1 - (time inside the tasks) / (wall time x workers) (target <= 5 %);
- the same moves through ``simulate_batch`` in this process (numba's own threads, one call per
  fill), the engine without Dask.

    .venv/bin/python bench/sweep.py [--moves N]

Prints, never asserts. On a machine shared with other jobs the figures are lower bounds.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

from sloshshaper.simulate import simulate_batch
from sloshshaper.sweep import plan_sweep, run_sweep, sweep_spec_from_toml
from sloshshaper.sweep.run import LOCAL_CLUSTER

SHAPERS = ["unshaped", "zv", "zvd", "zvdd", "zvddd", "mzv", "ei", "ei2hump", "ei3hump", "zvd5"]
FILLS = [0.035, 0.0383, 0.0417, 0.045]


def _spec(moves: int):
    per_fill = max(moves // (len(SHAPERS) * len(FILLS)), 1)
    text = f"""
[sweep]
name = "bench: thesis-lab, 10 shapers x 4 fills x Kp scatter"
rig = "thesis-lab"
shapers = {SHAPERS!r}
chunk_size = 200
[axes]
"tank.fill_m" = {FILLS!r}
[uncertain]
samples = {per_fill}
seed = 0
[uncertain.parameters."controller.kp_v_per_m"]
distribution = "normal"
mean = 25.0
std = 2.5
"""
    return sweep_spec_from_toml(text.replace("'", '"'))


def _cluster(n: int):
    from distributed import Client, LocalCluster

    cluster = LocalCluster(**LOCAL_CLUSTER, n_workers=n)  # the sweep's embedded cluster
    return cluster, Client(cluster)


def _dask(spec, warm, n: int) -> tuple[float, float, float]:
    """(moves/s, overhead, wall s) on n workers."""
    cluster, client = _cluster(n)
    try:
        run_sweep(warm, scheduler=client, progress=False)  # imports, numba cache, liquid modes
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            res = run_sweep(spec, os.path.join(d, "s"), scheduler=client, progress=False, figures=False)
            wall = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    moves = res.plan.n_moves
    return moves / wall, 1.0 - res.task_s / (res.elapsed_s * n), wall


def _in_process(spec) -> tuple[float, float]:
    """(moves/s, wall s): the same moves through simulate_batch here, one call per fill."""
    plan = plan_sweep(spec)
    shapers = [s for _, s in plan.shapers]
    k = max(len(s) for s in shapers)
    amp = np.array([np.pad(s.amplitudes, (0, k - len(s))) for s in shapers])
    tim = np.array([np.pad(s.times_s, (0, k - len(s))) for s in shapers])
    fills = plan.values["tank.fill_m"]
    kp = plan.values["controller.kp_v_per_m"]
    rig = spec.rig
    sel0 = fills == FILLS[0]
    n0 = min(int(sel0.sum()), 500)  # warm: a batch big enough for the parallel path, loaded from cache
    simulate_batch(
        rig.with_fill(FILLS[0]),
        np.tile(amp, (n0, 1)),
        np.tile(tim, (n0, 1)),
        kp=np.repeat(kp[sel0][:n0], len(amp)),
    )
    t0 = time.perf_counter()
    for f in FILLS:
        sel = fills == f
        n = int(sel.sum())
        simulate_batch(
            rig.with_fill(f), np.tile(amp, (n, 1)), np.tile(tim, (n, 1)), kp=np.repeat(kp[sel], len(amp))
        )
    wall = time.perf_counter() - t0
    return plan.n_moves / wall, wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=200_000, help="moves in the sweep (default 200000)")
    args = ap.parse_args()
    spec = _spec(args.moves)
    warm = _spec(len(SHAPERS) * len(FILLS) * 2)
    plan = plan_sweep(spec)
    print(
        f"sweep: {spec.n_cells} cells, {plan.n_moves} moves of 6 s (thesis-lab), {plan.n_chunks} chunks of "
        f"{spec.chunk_size} cells; {os.cpu_count()} CPUs"
    )
    r_proc, w_proc = _in_process(spec)
    print(
        f"in-process simulate_batch (numba threads {os.environ.get('NUMBA_NUM_THREADS', 'default')}): "
        f"{r_proc:.0f} moves/s ({w_proc:.1f} s)"
    )
    r1, o1, w1 = _dask(spec, warm, 1)
    print(f"Dask LocalCluster, 1 worker : {r1:.0f} moves/s ({w1:.1f} s), scheduler overhead {o1:.1%}")
    r2, o2, w2 = _dask(spec, warm, 2)
    print(f"Dask LocalCluster, 2 workers: {r2:.0f} moves/s ({w2:.1f} s), scheduler overhead {o2:.1%}")
    print(
        f"ratio 2 workers / 1 worker: {r2 / r1:.2f} (target >= 1.7); 2 workers / in-process engine: "
        f"{r2 / r_proc:.2f}"
    )


if __name__ == "__main__":
    main()
