"""What a sweep will cost, before it starts: :func:`calibrate` and :func:`estimate_cost`.

The estimate is measured, not assumed: :func:`calibrate` runs cells of the first chunk still
to do through the very task the workers run (:func:`~sloshshaper.sweep.task.run_chunk`, one
numba thread, as on a worker) in this process, first one cell to load the compiled engine
(timed apart), then another, timed. The sweep's time is the first cell's time + that time per
cell × the cells still to do ÷ the workers. Not included: the start of a new worker (its
imports and the engine's first load, seconds each, in parallel) and of a local cluster; on
this project's 2-core machine the serial run of ``sweeps/thesis_tolerance.toml`` took 1.92 s
against an estimate of 2.23 s. A timed cell pays for its own rig (its liquid modes), so a sweep
whose cells share rigs (only the DC motor's gain varies) is overestimated, never
underestimated for that reason; a cluster's workers may be faster or slower than this
process. Before the plan exists (the ``--yes`` limit) only the fixed rough model
:data:`ROUGH_MOVE_S` is known.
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
        est = "nothing to run" if self.todo_chunks == 0 else f"roughly {self.estimate_s:.3g} s"
        return (
            f"{self.cells} cells, {self.moves} moves in {self.chunks} chunks ({self.todo_chunks} to run), "
            f"{self.rigs} distinct rigs; {est} on {self.workers} worker(s) ({self.basis})"
        )


def _one_cell(chunk: Chunk, i: int) -> Chunk:
    return Chunk(chunk.index, chunk.cells[i : i + 1], {p: v[i : i + 1] for p, v in chunk.values.items()})


def calibrate(ctx, plan: SweepPlan, todo: list[int]) -> tuple[float, str]:
    """Seconds per cell of this sweep's task, timed on its own cells in this process.

    Parameters
    ----------
    ctx : ChunkContext
        What the workers get.
    plan : SweepPlan
    todo : list of int
        Chunks still to run (the first one's cells are timed).

    Returns
    -------
    (seconds_per_cell, first_cell_s, basis) : (float, float, str)
        The timed cell, s; the first (untimed as a cell: it loads the engine), s; in words. NaN,
        0 and "nothing to run" when ``todo`` is empty.
    """
    import dataclasses

    import numba

    from sloshshaper.sweep.task import run_chunk

    if not todo:
        return float("nan"), 0.0, "nothing to run"
    chunk = plan.chunk(todo[0])
    ctx = dataclasses.replace(ctx, delay_s=0.0)
    threads = numba.get_num_threads()
    try:
        t_load = time.perf_counter()
        run_chunk(ctx, _one_cell(chunk, 0))  # loads the compiled engine: timed apart
        load_s = time.perf_counter() - t_load
        i = chunk.cells.size - 1
        t0 = time.perf_counter()
        run_chunk(ctx, _one_cell(chunk, i))
        per_cell = time.perf_counter() - t0
    finally:
        numba.set_num_threads(threads)
    which = "another" if i > 0 else "the same cell again"
    return (
        per_cell,
        load_s,
        (
            f"timed: {which} cell {int(chunk.cells[i])} took {per_cell * 1e3:.3g} ms in this process at one "
            f"numba thread, x cells to run / workers, + {load_s:.2g} s for the first cell here; a new "
            "worker's start (imports, engine load: seconds) not included"
        ),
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
        Seconds a worker's first cell takes (loading the engine), added once (workers load in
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
