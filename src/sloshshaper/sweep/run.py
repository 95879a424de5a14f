"""Run a sweep on Dask: :func:`run_sweep` (embedded local cluster, an existing scheduler, or serial).

The chunks of the plan (:mod:`sloshshaper.sweep.plan`) go to the workers as independent
tasks (:func:`~sloshshaper.sweep.task.run_chunk`); each result comes back to this process,
which stores it (:class:`~sloshshaper.sweep.store.SweepStore`) before it counts as done, so
the workers need no shared file system. A worker that dies loses only its tasks in flight,
which the scheduler runs again elsewhere; a stopped run (Ctrl-C, a crash) keeps every stored
chunk, ``resume=True`` computes the rest, and a finished sweep runs nothing. The embedded
default is ``LocalCluster(n_workers=N, threads_per_worker=1, processes=True)`` with
``NUMBA_NUM_THREADS=1`` in each worker's environment (the nanny does not cap the engine's threads;
both engines honour it).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.sweep.cost import ROUGH_MOVE_S, SweepCost, calibrate, estimate_cost
from sloshshaper.sweep.plan import SweepPlan, plan_sweep
from sloshshaper.sweep.spec import SweepSpec
from sloshshaper.sweep.store import SweepStore
from sloshshaper.sweep.task import COLUMNS, ChunkContext, run_chunk

__all__ = ["CONNECT_TIMEOUT_S", "LIMIT_MOVES", "SweepCost", "SweepResult", "estimate_cost", "run_sweep"]

#: a sweep of more simulated moves than this runs only when confirmed (``--yes``, ``yes=True``)
LIMIT_MOVES = 2_000_000
#: the embedded cluster: process workers, one thread and one engine thread each, no dashboard (its
#: HTTP routes on a free port, so several sweeps on one machine do not compete for 8787)
LOCAL_CLUSTER = {
    "threads_per_worker": 1,
    "processes": True,
    "dashboard_address": None,
    "scheduler_kwargs": {"dashboard_address": ":0"},
    "silence_logs": logging.ERROR,
    "env": {"NUMBA_NUM_THREADS": "1"},
}
#: how long connecting to a scheduler may take before the address is called unreachable, s
CONNECT_TIMEOUT_S = 5.0


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A finished sweep: every stored row and the summary.

    Parameters
    ----------
    plan : SweepPlan
    columns : dict
        ``{name: (rows,) ndarray}`` in cell order (:data:`~sloshshaper.sweep.task.COLUMNS`).
    summary : dict
        What ``summary.json`` holds.
    out : pathlib.Path or None
        The store directory.
    computed_chunks : int
        Chunks computed by this call (0: the store already held them all).
    elapsed_s : float
        Wall time of the computing part, s.
    task_s : float
        Time spent inside the tasks of this call, s (summed over workers).
    workers : int
        Workers used (1 for a serial run).
    """

    plan: SweepPlan
    columns: dict[str, np.ndarray]
    summary: dict[str, Any]
    out: Path | None
    computed_chunks: int
    elapsed_s: float
    task_s: float
    workers: int
    figures: tuple[Path, ...] = field(default=())


def _quiet_resource_tracker() -> None:
    """Keep multiprocessing's resource tracker from warning about the workers' semaphores.

    A run stopped by Ctrl-C closes the embedded cluster within a second instead of waiting for
    the chunks in flight; the worker processes then end with this one, and the tracker (a
    separate process, started with this interpreter's ``-W`` options) frees the semaphores they
    held, warning about each. It still frees them; only the warning, which would follow the
    one "interrupted" line, is silenced.
    """
    import sys

    rule = "ignore::UserWarning:multiprocessing.resource_tracker"
    if rule not in sys.warnoptions:
        sys.warnoptions.append(rule)


def _connect(scheduler: Any, workers: int) -> tuple[Any, Any, int]:
    """(client, cluster to close or None, worker count)."""
    from distributed import Client

    if not isinstance(scheduler, str):
        return scheduler, None, max(len(scheduler.scheduler_info().get("workers", {})), 1)
    if scheduler == "local":
        from distributed import LocalCluster

        _quiet_resource_tracker()
        cluster = LocalCluster(**LOCAL_CLUSTER, n_workers=workers)
        return Client(cluster), cluster, workers
    if "://" not in scheduler:
        raise SloshshaperError(
            f'scheduler {scheduler!r} must be "local", "serial" or an address like tcp://host:8786'
        )
    try:
        client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise SloshshaperError(
            f"cannot reach the Dask scheduler at {scheduler} within {CONNECT_TIMEOUT_S:g} s "
            f"({type(exc).__name__})"
        ) from None
    except Exception as exc:  # something else answered: its bytes decoded as a Dask handshake fail anyhow
        raise SloshshaperError(
            f"no Dask scheduler at {scheduler}: the address answered, but not as a Dask scheduler "
            f"({type(exc).__name__})"
        ) from None
    return client, None, max(len(client.scheduler_info().get("workers", {})), 1)


def _bar(progress: bool | None, total: int, initial: int):
    import sys

    from tqdm.auto import tqdm

    enabled = sys.stderr.isatty() if progress is None else bool(progress)
    return tqdm(
        total=total,
        initial=initial,
        unit="cell",
        disable=not enabled,
        dynamic_ncols=True,
        desc="sweep",
        smoothing=0.1,
    )


class _Runner:
    """Stores each finished chunk, drives the bar, adds up the task time."""

    def __init__(self, plan, store, bar, on_chunk, total_done):
        self.plan, self.store, self.bar, self.on_chunk = plan, store, bar, on_chunk
        self.done, self.task_s, self.moves, self.t0 = total_done, 0.0, 0, time.perf_counter()
        self.results: dict[int, dict[str, np.ndarray]] = {}

    def stored(self, res: dict[str, Any]) -> None:
        k = res["index"]
        if self.store is not None:
            self.store.write_chunk(k, res["columns"])
        else:
            self.results[k] = res["columns"]
        self.task_s += res["task_s"]
        n = self.plan.chunk(k).cells.size
        self.moves += n * self.plan.spec.moves_per_cell
        self.done += 1
        self.bar.update(n)
        rate = self.moves / max(time.perf_counter() - self.t0, 1e-9)
        self.bar.set_postfix_str(f"{rate:.0f} moves/s")
        if self.on_chunk is not None:
            self.on_chunk(self.done, self.plan.n_chunks)


def _serial(ctx: ChunkContext, plan: SweepPlan, todo: list[int], runner: _Runner) -> None:
    from sloshshaper.simulate import backend

    threads = backend.get_threads()
    try:
        for k in todo:
            runner.stored(run_chunk(ctx, plan.chunk(k)))
    finally:
        backend.set_threads(threads)


def _distributed(
    client: Any, ctx: ChunkContext, plan: SweepPlan, todo: list[int], runner: _Runner, tag: str
) -> None:
    from distributed import as_completed

    futures = [
        client.submit(run_chunk, ctx, plan.chunk(k), key=f"sloshshaper-sweep-{tag}-{k}", pure=False)
        for k in todo
    ]
    try:
        for fut in as_completed(futures):
            runner.stored(fut.result())
    finally:
        client.cancel([f for f in futures if not f.done()])


def _manifest(spec: SweepSpec, plan: SweepPlan) -> dict[str, Any]:
    return {
        "spec": spec.to_dict(),
        "rig_source": spec.rig_source,
        "cells": spec.n_cells,
        "moves": plan.n_moves,
        "chunks": plan.n_chunks,
        "shapers": [{"name": n, **s.to_dict()} for n, s in plan.shapers],
        **({"family_design": plan.family} if plan.family is not None else {}),
        "columns": {
            **COLUMNS[spec.task],
            **{p: "varied parameter, its unit in the name" for p in plan.values},
        },
    }


def _open(spec: SweepSpec, out: Path | None, resume: bool) -> tuple[SweepStore | None, SweepPlan, set[int]]:
    if out is None:
        return None, plan_sweep(spec), set()
    store = SweepStore(out, spec.sha256())
    manifest = store.manifest()
    if manifest is None:
        plan = plan_sweep(spec)
        store.create(_manifest(spec, plan))
        return store, plan, set()
    from sloshshaper.shapers.shaper import Shaper

    shapers = tuple(
        (d["name"], Shaper.from_dict(d, allow_negative=True)) for d in manifest.get("shapers", [])
    )
    plan = plan_sweep(spec, shapers=shapers, family=manifest.get("family_design"))
    done = store.done()
    if done and len(done) < plan.n_chunks and not resume:
        raise SloshshaperError(
            f"{out} holds {len(done)} of the {plan.n_chunks} chunks of this sweep: "
            f"--resume to complete it (or delete it to start over)"
        )
    return store, plan, done


def run_sweep(
    spec: SweepSpec,
    out: str | os.PathLike[str] | None = None,
    *,
    scheduler: Any = "local",
    workers: int = 2,
    resume: bool = False,
    yes: bool = False,
    progress: bool | None = None,
    figures: bool = True,
    on_chunk: Callable[[int, int], None] | None = None,
    on_cost: Callable[[SweepCost], None] | None = None,
    delay_s: float = 0.0,
) -> SweepResult:
    """Run ``spec``: chunks on Dask workers, each stored as it comes back; then the summary.

    Parameters
    ----------
    spec : SweepSpec
    out : path, optional
        The result store (:mod:`sloshshaper.sweep.store`); None keeps the results in memory only.
    scheduler : str or distributed.Client
        ``"local"`` (default: an embedded ``LocalCluster`` of ``workers`` processes, one thread
        and one engine thread each), ``"serial"`` (this process, no Dask), a scheduler address
        ``"tcp://host:8786"`` (refused after :data:`CONNECT_TIMEOUT_S` if unreachable), or a
        ``Client`` (used as it is, not closed).
    workers : int
        Workers of the local cluster (default 2).
    resume : bool
        Complete a store that holds some chunks of this spec (without it such a store is refused).
    yes : bool
        Run although the sweep has more than :data:`LIMIT_MOVES` moves.
    progress : bool, optional
        tqdm bar on stderr (cells done, moves/s, time left); default only on a terminal.
    figures : bool
        Write the atlas figures into ``out/atlas/`` when the sweep is complete (default True).
    on_chunk : callable, optional
        Called as ``on_chunk(done, total)`` after each chunk is stored.
    on_cost : callable, optional
        Called with the :class:`SweepCost` once the store is read, before any work.
    delay_s : float
        Extra seconds each task waits before returning (0; for tests that need chunks in flight).

    Returns
    -------
    SweepResult

    Raises
    ------
    SloshshaperError
        A store of another spec, or a partial one without ``resume``; a sweep over the limit
        without ``yes``; an unreachable scheduler; a cell that is not a valid rig; a task's error.
    """
    n_workers = workers if isinstance(workers, int) and not isinstance(workers, bool) else 0
    if n_workers < 1:
        raise SloshshaperError(f"workers must be a whole number >= 1, got {workers!r}")
    used = 1 if scheduler == "serial" else n_workers
    moves = spec.n_cells * spec.moves_per_cell
    if moves > LIMIT_MOVES and not yes:  # before the plan: its draws and rig checks take time too
        rough = moves * ROUGH_MOVE_S / used
        raise SloshshaperError(
            f"this sweep is large: {spec.n_cells} cells, {moves} moves, roughly {rough:.3g} s "
            f"on {used} worker(s); more than {LIMIT_MOVES} moves runs only with --yes"
        )
    remote = None
    if isinstance(scheduler, str) and scheduler not in ("local", "serial"):
        remote = _connect(scheduler, n_workers)  # an unreachable address is the only message
        used = remote[2]
    try:
        store, plan, done = _open(spec, None if out is None else Path(out), resume)
        todo = [k for k in range(plan.n_chunks) if k not in done]
        ctx = ChunkContext(
            spec.rig,
            spec.task,
            plan.shapers,
            spec.spill_limit_m,
            spec.design,
            spec.seed,
            float(delay_s),
            spec.choices,
        )
        if on_cost is not None:
            timed = calibrate(ctx, plan, todo, new_workers=scheduler == "local")
            on_cost(estimate_cost(plan, used, len(todo), *timed))
        runner = _Runner(
            plan,
            store,
            _bar(progress, spec.n_cells, sum(plan.chunk(k).cells.size for k in done)),
            on_chunk,
            len(done),
        )
        t0 = time.perf_counter()
        used = _execute(scheduler, n_workers, remote, ctx, plan, todo, runner)
        elapsed = time.perf_counter() - t0
    finally:
        if remote is not None:
            remote[0].close(timeout=5)
    return _finish(plan, store, runner, len(todo), elapsed, used, figures)


def _execute(
    scheduler: Any,
    n_workers: int,
    remote: tuple | None,
    ctx: ChunkContext,
    plan: SweepPlan,
    todo: list[int],
    runner: _Runner,
) -> int:
    """Run the chunks ``todo``; the number of workers that shared them."""
    try:
        if not todo:
            return 0
        if scheduler == "serial":
            _serial(ctx, plan, todo, runner)
            return 1
        client, cluster, used = remote if remote is not None else _connect(scheduler, n_workers)
        try:
            _distributed(client, ctx, plan, todo, runner, ctx_tag(plan))
        except BaseException:  # Ctrl-C, a task's error: the stored chunks stay, end quickly
            _shutdown(client, cluster, 1.0)
            raise
        _shutdown(client, cluster, 5.0)
        return used
    finally:
        runner.bar.close()


def _shutdown(client: Any, cluster: Any, timeout_s: float) -> None:
    """Close the embedded cluster (a cluster given by the caller stays up)."""
    if cluster is None:
        return
    try:
        client.close(timeout=timeout_s)
        cluster.close(timeout=timeout_s)
    except (TimeoutError, OSError):
        pass  # a worker still inside a task: its process ends with this one (distributed's parent pipe)


def ctx_tag(plan: SweepPlan) -> str:
    """The prefix of the sweep's task keys (the spec's hash)."""
    return plan.spec.sha256()[:12]


def _finish(
    plan: SweepPlan,
    store: SweepStore | None,
    runner: _Runner,
    computed: int,
    elapsed: float,
    used: int,
    figures: bool,
) -> SweepResult:
    from sloshshaper.sweep.outputs import summarize, write_outputs

    if store is None:
        parts = [runner.results[k] for k in sorted(runner.results)]
        cols = {n: np.concatenate([p[n] for p in parts]) for n in parts[0]}
    else:
        cols = store.read()
    summary = summarize(plan, cols)
    paths: tuple[Path, ...] = ()
    if store is not None and (computed or not (store.root / "summary.json").exists()):
        paths = write_outputs(plan, cols, summary, store.root, figures)
    return SweepResult(
        plan,
        cols,
        summary,
        None if store is None else store.root,
        computed,
        elapsed,
        runner.task_s,
        used,
        paths,
    )
