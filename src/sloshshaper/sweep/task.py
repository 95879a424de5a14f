"""What one chunk computes, in whatever process runs it (a Dask worker or this one).

A chunk's cells are grouped by rig: cells that differ only in the DC motor's gain share one
batched engine call (:func:`~sloshshaper.simulate.simulate_batch`, the gain per candidate),
every other parameter makes its own rig (its own liquid modes and step). Each call holds all
the shapers of its cells, so a move's numbers depend only on its own rig and the spec's
shapers, never on which other cells share its chunk or worker. The engine runs one thread per task
(:func:`one_engine_thread`): the workers are the parallelism, and a Dask nanny does not cap
the engine's own threads.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.sweep.plan import Chunk
from sloshshaper.sweep.rigs import rig_with

__all__ = ["COLUMNS", "ChunkContext", "one_engine_thread", "run_chunk"]

#: result columns of each task (besides the varied parameters), with their meaning
COLUMNS = {
    "simulate": {
        "cell": "cell index",
        "shaper": "shaper index (the manifest names them)",
        "residual_slosh_m": "largest wall elevation after the move ended and settled, m (NaN: unsettled)",
        "peak_slosh_m": "largest surface elevation over the run, m",
        "settling_time_s": "settling time, s (NaN: not settled)",
        "settled": "the axis settled in the run",
        "added_time_s": "time the shaper adds to the move, s",
        "freeboard_m": "wall height - fill, m",
        "spill_limit_m": "the spill limit of the cell, m",
        "spill": "peak slosh >= spill limit",
        "first_mode_hz": "first sloshing mode of the cell's rig, Hz",
    },
    "recommend": {
        "cell": "cell index",
        "best": "the recommended shaper's name ('' when none is feasible)",
        "feasible": "some candidate is feasible",
        "best_residual_m": "its worst residual over the band, m",
        "best_peak_m": "its worst peak over the band, m",
        "added_time_s": "time it adds to the move, s",
        "unshaped_residual_m": "the unshaped move's worst residual over the band, m",
        "unshaped_peak_m": "the unshaped move's worst peak over the band, m",
        "first_mode_hz": "first sloshing mode of the cell's rig, Hz",
    },
    "design": {
        "cell": "cell index",
        "feasible": "the design meets its constraints",
        "objective": "the design's objective value",
        "amplitudes": "the designed impulse amplitudes",
        "times_s": "the designed impulse times, s",
        "residual_slosh_m": "its residual slosh at the cell's fill, m (NaN: unsettled)",
        "peak_slosh_m": "its peak slosh at the cell's fill, m",
        "unshaped_residual_slosh_m": "the unshaped move's residual slosh, m",
        "first_mode_hz": "first sloshing mode of the cell's rig, Hz",
    },
}
COLUMNS["family"] = {
    **COLUMNS["simulate"],
    "shaper": "shaper index (0: the family design; the manifest names them)",
}


@dataclass(frozen=True)
class ChunkContext:
    """What every chunk of a sweep shares (sent with each task; small).

    Parameters
    ----------
    rig : Rig
        The base rig.
    task : str
        ``"simulate"``, ``"recommend"`` or ``"design"``.
    shapers : tuple of (str, Shaper)
        The shapers of ``simulate``.
    spill_limit_m : float or None
        The spill limit, m (None: each cell's freeboard).
    design : str
        The family of the ``design`` task (``"zv"``, ``"zvd"``, ``"dl"``).
    seed : int
        The seed of the ``design`` task's optimizer (the same for every cell).
    delay_s : float
        Extra time each chunk sleeps before it returns, s (0; the fault-tolerance tests use it
        to hold chunks in flight).
    choices : dict
        The categorical axes' choices (:attr:`~sloshshaper.sweep.spec.SweepSpec.choices`).
    """

    rig: Any
    task: str
    shapers: tuple
    spill_limit_m: float | None
    design: str = "zv"
    seed: int = 0
    delay_s: float = 0.0
    choices: dict = field(default_factory=dict)


def one_engine_thread() -> None:
    """Run this task's thread's batches on one engine thread (the worker is the parallelism)."""
    from sloshshaper.simulate import backend

    if backend.get_threads() != 1:
        backend.set_threads(1)


def _groups(rig: Any, chunk: Chunk) -> list[tuple[dict[str, float], np.ndarray]]:
    """(rig values, positions in the chunk) per distinct rig; the DC motor's gain stays per cell."""
    keys = [p for p in chunk.values if not (p == "controller.kp_v_per_m" and rig.axis.model == "dc-motor")]
    n = chunk.cells.size
    if not keys:
        return [({}, np.arange(n))]
    rows = np.column_stack([chunk.values[p] for p in keys])
    uniq, inv = np.unique(rows, axis=0, return_inverse=True)
    inv = inv.ravel()
    return [(dict(zip(keys, uniq[i], strict=True)), np.flatnonzero(inv == i)) for i in range(uniq.shape[0])]


def _nan_columns(rows: int, *names: str) -> dict[str, np.ndarray]:
    """``{name: (rows,) NaN array}``: the numeric columns a task fills cell by cell."""
    return {k: np.full(rows, np.nan) for k in names}


def _cell_rigs(ctx: ChunkContext, chunk: Chunk) -> Iterator[tuple[int, Any]]:
    """``(position, rig)`` for each cell of the chunk: the base rig with that cell's values."""
    for i in range(chunk.cells.size):
        yield i, rig_with(ctx.rig, {p: v[i] for p, v in chunk.values.items()}, ctx.choices)


def _padded(shapers: tuple) -> tuple[np.ndarray, np.ndarray]:
    k = max(len(s) for _, s in shapers)
    amp, tim = np.zeros((len(shapers), k)), np.zeros((len(shapers), k))
    for i, (_, s) in enumerate(shapers):
        amp[i, : len(s)] = s.amplitudes
        tim[i, : len(s)] = s.times_s
    return amp, tim


def _simulate(ctx: ChunkContext, chunk: Chunk) -> dict[str, np.ndarray]:
    from sloshshaper.simulate import simulate_batch

    ns, n = len(ctx.shapers), chunk.cells.size
    amp, tim = _padded(ctx.shapers)
    out = _nan_columns(
        n * ns,
        "residual_slosh_m",
        "peak_slosh_m",
        "settling_time_s",
        "added_time_s",
        "freeboard_m",
        "spill_limit_m",
        "first_mode_hz",
    )
    settled = np.zeros(n * ns, bool)
    kp_all = chunk.values.get("controller.kp_v_per_m")
    for vals, pos in _groups(ctx.rig, chunk):
        rig = rig_with(ctx.rig, vals, ctx.choices)
        kp = None
        if kp_all is not None and rig.axis.model == "dc-motor":
            kp = np.repeat(kp_all[pos], ns)
        m = simulate_batch(rig, np.tile(amp, (pos.size, 1)), np.tile(tim, (pos.size, 1)), kp=kp)
        rows = (pos[:, None] * ns + np.arange(ns)[None, :]).ravel()
        out["residual_slosh_m"][rows] = m.residual_slosh_m
        out["peak_slosh_m"][rows] = m.peak_slosh_m
        out["settling_time_s"][rows] = m.settling_time_s
        out["added_time_s"][rows] = m.added_time_s
        board = rig.tank.wall_height_m - rig.tank.fill_m
        out["freeboard_m"][rows] = board
        out["spill_limit_m"][rows] = board if ctx.spill_limit_m is None else ctx.spill_limit_m
        out["first_mode_hz"][rows] = float(rig.modes().frequencies_hz[0])
        settled[rows] = m.settled
    not_settled = ~settled
    out["residual_slosh_m"][not_settled] = np.nan
    out["settling_time_s"][not_settled] = np.nan
    cols: dict[str, np.ndarray] = {
        "cell": np.repeat(chunk.cells, ns),
        "shaper": np.tile(np.arange(ns, dtype=np.int16), n),
        **out,
        "settled": settled,
        "spill": out["peak_slosh_m"] >= out["spill_limit_m"],
    }
    for p, v in chunk.values.items():
        cols[p] = np.repeat(v, ns)
    return cols


def _recommend(ctx: ChunkContext, chunk: Chunk) -> dict[str, np.ndarray]:
    from sloshshaper.design.recommend import recommend

    n = chunk.cells.size
    num = _nan_columns(
        n,
        "best_residual_m",
        "best_peak_m",
        "added_time_s",
        "unshaped_residual_m",
        "unshaped_peak_m",
        "first_mode_hz",
    )
    best, feasible = np.empty(n, dtype=object), np.zeros(n, bool)
    for i, rig in _cell_rigs(ctx, chunk):
        rec = recommend(rig, designed=False, progress=False)
        top = rec.best
        best[i], feasible[i] = ("", False) if top is None else (top.name, True)
        if top is not None:
            num["best_residual_m"][i], num["best_peak_m"][i] = top.worst_residual_m, top.worst_peak_m
            num["added_time_s"][i] = top.added_time_s
        num["unshaped_residual_m"][i] = rec.unshaped.worst_residual_m
        num["unshaped_peak_m"][i] = rec.unshaped.worst_peak_m
        num["first_mode_hz"][i] = float(rig.modes().frequencies_hz[0])
    return {
        "cell": chunk.cells.copy(),
        "best": best.astype(str),
        "feasible": feasible,
        **num,
        **{p: v.copy() for p, v in chunk.values.items()},
    }


def _num(v: Any) -> float:
    return float("nan") if v is None else float(v)


def _design(ctx: ChunkContext, chunk: Chunk) -> dict[str, Any]:
    from sloshshaper.design import design

    n = chunk.cells.size
    num = _nan_columns(
        n, "objective", "residual_slosh_m", "peak_slosh_m", "unshaped_residual_slosh_m", "first_mode_hz"
    )
    feasible, amps, times = np.zeros(n, bool), [], []
    for i, rig in _cell_rigs(ctx, chunk):
        res = design(rig, ctx.design, seed=ctx.seed, progress=False, robustness_points=0)
        feasible[i], num["objective"][i] = res.feasible, res.objective
        num["residual_slosh_m"][i] = _num(res.metrics.get("residual_slosh_m"))
        num["peak_slosh_m"][i] = _num(res.metrics.get("peak_slosh_m"))
        num["unshaped_residual_slosh_m"][i] = _num(res.unshaped.get("residual_slosh_m"))
        num["first_mode_hz"][i] = float(rig.modes().frequencies_hz[0])
        amps.append(res.shaper.amplitudes.tolist())
        times.append(res.shaper.times_s.tolist())
    obj = np.empty(n, dtype=object)
    obj2 = np.empty(n, dtype=object)
    obj[:], obj2[:] = amps, times
    return {
        "cell": chunk.cells.copy(),
        "feasible": feasible,
        "amplitudes": obj,
        "times_s": obj2,
        **num,
        **{p: v.copy() for p, v in chunk.values.items()},
    }


_TASKS = {"simulate": _simulate, "recommend": _recommend, "design": _design, "family": _simulate}


def _where(chunk: Chunk) -> str:
    first = int(chunk.cells[0]) if chunk.cells.size else -1
    vals = ", ".join(f"{p} = {float(v[0]):.6g}" for p, v in chunk.values.items() if v.size)
    last = int(chunk.cells[-1]) if chunk.cells.size else -1
    return f"chunk {chunk.index} (cells {first}..{last}; first cell {first}{': ' + vals if vals else ''}): "


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    msg = text[0] if text else ""
    return msg if isinstance(exc, SloshshaperError) else f"{type(exc).__name__}: {msg}"


def run_chunk(ctx: ChunkContext, chunk: Chunk) -> dict[str, Any]:
    """Compute one chunk; the function a Dask worker runs.

    Parameters
    ----------
    ctx : ChunkContext
    chunk : Chunk

    Returns
    -------
    dict
        ``index`` (the chunk), ``columns`` (``{name: (rows,) ndarray}``, :data:`COLUMNS` and the
        varied parameters), ``task_s`` (time spent in the task, s), ``pid`` (the process).

    Raises
    ------
    SloshshaperError
        Whatever goes wrong inside the task, as one line that starts with the chunk, its
        cells and the first cell's parameter values.
    """
    t0 = time.perf_counter()
    one_engine_thread()
    try:
        cols = _TASKS[ctx.task](ctx, chunk)
    except Exception as exc:  # one line that says where: the chunk, its first cell and its values
        raise SloshshaperError(_where(chunk) + _first_line(exc)) from None
    if ctx.delay_s > 0:
        time.sleep(ctx.delay_s)
    return {"index": chunk.index, "columns": cols, "task_s": time.perf_counter() - t0, "pid": os.getpid()}
