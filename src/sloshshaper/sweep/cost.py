"""What a sweep will cost, before it starts: :func:`calibrate` and :func:`estimate_cost`.

The estimate is measured, not assumed: :func:`calibrate` runs cells of the first chunk still
to do through the very task the workers run (:func:`~sloshshaper.sweep.task.run_chunk`, one
engine thread, as on a worker) in this process, first one cell to load the compiled engine
(timed apart), then another, timed; when the sweep starts new workers (the embedded
cluster) a new process also imports the task and runs one cell, timed: the start each worker
pays once, in parallel. The sweep's time is that start (or the first cell here) + the time per
cell × the cells still to do ÷ the workers; the cluster's own start is not included. A timed
cell pays for its own rig (its liquid modes), so a sweep whose cells share rigs (only the DC
motor's gain varies) is overestimated for that reason. Workers that share their cores with
other work run slower than the timed cell: on this project's 2-core machine, shared with
other jobs (load average ~3.5), the README's tolerance sweep was estimated at 3.6 s on two
workers and took 10.9 s; serially 2.2 s against 1.9 s. Before the plan exists (the ``--yes``
limit) only the fixed rough model :data:`ROUGH_MOVE_S` is known.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from sloshshaper.sweep.plan import Chunk, SweepPlan

__all__ = ["ROUGH_MOVE_S", "SweepCost", "calibrate", "estimate_cost"]

#: a rough engine time per simulated move, s, used only before a plan exists (the ``--yes``
#: limit message): the batched engine on a thesis-lab-sized move with one thread
ROUGH_MOVE_S = 3.0e-4


@dataclass(frozen=True)
class SweepCost:
    """What a sweep will cost, before it starts.

    Parameters
    ----------
    cells, moves, chunks, rigs : int
        Cells, simulated moves, tasks, distinct rigs (each needs its liquid modes).
    todo_chunks : int
        Chunks not yet in the store.
    estimate_s : float
        Wall time on ``workers`` workers, s (NaN: nothing timed).
    workers : int
        Workers the estimate assumes.
    basis : str
        What the estimate is based on (the timed cell, s per cell).
    """

    cells: int
    moves: int
    chunks: int
    rigs: int
    todo_chunks: int
    estimate_s: float
    workers: int
    basis: str = "not timed"

    def text(self) -> str:
        """One line for the user.

        Returns
        -------
        str
        """
        head = (
            f"{self.cells} cells, {self.moves} moves in {self.chunks} chunks ({self.todo_chunks} to run), "
            f"{self.rigs} distinct rigs"
        )
        if self.todo_chunks == 0:
            return f"{head}; nothing to run"
        return f"{head}; roughly {self.estimate_s:.3g} s on {self.workers} worker(s) ({self.basis})"


def _duration(s: float) -> str:
    return f"{s:.3g} s" if s >= 1.0 else f"{s * 1e3:.3g} ms"


def _one_cell(chunk: Chunk, i: int) -> Chunk:
    return Chunk(chunk.index, chunk.cells[i : i + 1], {p: v[i : i + 1] for p, v in chunk.values.items()})


#: a new process that imports the task and runs one cell (what a new worker's first task does)
_FRESH = (
    "import pickle, sys, time\n"
    "t0 = time.perf_counter()\n"
    "from sloshshaper.sweep.task import run_chunk\n"
    "ctx, chunk = pickle.loads(sys.stdin.buffer.read())\n"
    "run_chunk(ctx, chunk)\n"
    "print(time.perf_counter() - t0)\n"
)
#: longest the new-process probe may take before it is given up (the estimate then leaves it out), s
FRESH_TIMEOUT_S = 60.0


def _fresh_start_s(ctx, chunk: Chunk) -> float | None:
    """Seconds a new process takes to import the task and run ``chunk`` (None if it failed)."""
    import os
    import pickle
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    try:
        done = subprocess.run(
            [sys.executable, "-c", _FRESH],
            input=pickle.dumps((ctx, chunk)),
            capture_output=True,
            timeout=FRESH_TIMEOUT_S,
            env=env,
            check=True,
        )
        return float(done.stdout.decode().strip().splitlines()[-1])
    except (OSError, ValueError, IndexError, subprocess.SubprocessError):
        return None


def calibrate(
    ctx, plan: SweepPlan, todo: list[int], *, new_workers: bool = False
) -> tuple[float, float, str]:
    """Seconds per cell of this sweep's task, timed on its own cells in this process.

    Parameters
    ----------
    ctx : ChunkContext
        What the workers get.
    plan : SweepPlan
    todo : list of int
        Chunks still to run (the first one's cells are timed).
    new_workers : bool
        The sweep starts new worker processes (the embedded cluster): also time a new process
        that imports the task and runs the first cell, the start each worker pays once.

    Returns
    -------
    (seconds_per_cell, start_s, basis) : (float, float, str)
        The timed cell, s; what is paid once before it (the first cell here, or a new worker's
        start), s; in words. NaN, 0 and "nothing to run" when ``todo`` is empty.
    """
    import dataclasses

    from sloshshaper.simulate import backend
    from sloshshaper.sweep.task import run_chunk

    if not todo:
        return float("nan"), 0.0, "nothing to run"
    chunk = plan.chunk(todo[0])
    ctx = dataclasses.replace(ctx, delay_s=0.0)
    threads = backend.get_threads()
    try:
        t_load = time.perf_counter()
        run_chunk(ctx, _one_cell(chunk, 0))  # loads the compiled engine: timed apart
        start_s = time.perf_counter() - t_load
        i = chunk.cells.size - 1
        t0 = time.perf_counter()
        run_chunk(ctx, _one_cell(chunk, i))
        per_cell = time.perf_counter() - t0
    finally:
        backend.set_threads(threads)
    which = "another" if i > 0 else "the same cell again"
    start = f"+ {start_s:.2g} s for the first cell here"
    if new_workers:
        fresh = _fresh_start_s(ctx, _one_cell(chunk, 0))
        if fresh is None:
            start += "; a new worker's start (imports, engine load) not included: its probe failed"
        else:
            start_s = fresh
            start = (
                f"+ {fresh:.2g} s for a new worker's start (a new process timed: imports, engine, one cell)"
            )
    return (
        per_cell,
        start_s,
        f"timed: {which} cell {int(chunk.cells[i])} took {_duration(per_cell)} in this process at one "
        f"engine thread, x cells to run / workers, {start}",
    )


def estimate_cost(
    plan: SweepPlan,
    workers: int,
    todo_chunks: int | None = None,
    per_cell_s: float | None = None,
    first_cell_s: float = 0.0,
    basis: str | None = None,
) -> SweepCost:
    """The sweep's size and its time: ``first_cell_s`` + ``per_cell_s`` × cells to run ÷ ``workers``.

    Parameters
    ----------
    plan : SweepPlan
    workers : int
        Workers that share the work.
    todo_chunks : int, optional
        Chunks still to run (default all).
    per_cell_s : float, optional
        Seconds per cell (:func:`calibrate`); None: :data:`ROUGH_MOVE_S` per move, stated so.
    first_cell_s : float
        Seconds paid once before the cells (:func:`calibrate`'s start: the workers start in
        parallel).
    basis : str, optional
        What ``per_cell_s`` is based on (default: the rough model in words).

    Returns
    -------
    SweepCost
    """
    todo = plan.n_chunks if todo_chunks is None else todo_chunks
    share = todo / plan.n_chunks if plan.n_chunks else 0.0
    if per_cell_s is None:
        per_cell_s = ROUGH_MOVE_S * plan.spec.moves_per_cell
        basis = f"not timed: a rough {ROUGH_MOVE_S * 1e3:g} ms per move"
    est = share * plan.spec.n_cells * per_cell_s / max(workers, 1) + (first_cell_s if todo else 0.0)
    return SweepCost(
        plan.spec.n_cells,
        plan.n_moves,
        plan.n_chunks,
        plan.n_rigs(),
        todo,
        float(est),
        workers,
        basis or "timed",
    )
