"""Render the report's figures and animation in a worker process while the report computes.

Drawing and encoding the ~20 figures and the GIF is about half of a report's time and needs
nothing the later sections compute, so :func:`rendering` starts one worker process (the
machine this was measured on has two cores; the main process keeps computing on the other)
and a section hands its figure over as a :class:`Plot` — a picklable recipe: the plotting
function, by name or as a callable, and its arguments. :func:`submit` returns a
:class:`Pending` that the builder resolves once every section has run, so the worker's
queue drains while the optimizers run. Measured on the thesis-lab report: see
``bench/report.py``.

- The worker is a fresh interpreter (``python -c``, not a fork: numba's thread pool does not
  survive a fork) running :func:`sloshshaper.plotting.jobs.serve`, fed pickled jobs on a pipe;
  nothing of the main process's state (rcParams aside, read from the same files) leaks in. The
  bytes are the same as in-process rendering (``tests/test_report_render.py``).
- A plotting function named by its string (``"report:moves_plot"``: ``sloshshaper.plotting.report``)
  is imported only in the worker, so the main process never imports matplotlib (~0.4 s).
- Nothing is ever half-written: the pending results are resolved before
  :func:`~sloshshaper.report.build_report` returns; the report is written after that, as
  before. A job the worker could not run (it died, an argument did not pickle, the plotting
  function raised) is run again in this process, so an error is raised here with its own
  traceback and fails its section as before.
- ``SLOSHSHAPER_REPORT_WORKERS=0`` renders everything in this process (tests that inspect
  the figures as they are made use it); no worker is started outside :func:`rendering`.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import contextlib
import os
import pickle
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

from sloshshaper._errors import SloshshaperError
from sloshshaper.plotting.jobs import Plot, gif_of, png_of, preload  # what the worker runs, by name

__all__ = ["HELP_FROM", "WORKERS_ENV", "Pending", "Plot", "drain", "gif_of", "png_of", "rendering", "resolve",
           "submit"]

#: environment variable: ``0`` draws everything in this process (default: one worker process)
WORKERS_ENV = "SLOSHSHAPER_REPORT_WORKERS"

#: waiting jobs from which the main process helps the worker although it has not loaded matplotlib
#: (importing it and drawing a first figure ~0.6-0.8 s here, a report figure ~0.1-0.4 s there). 4, not 8:
#: the quick report ends its compute with 4-5 figures waiting, and with 4 its whole process took 1.96 /
#: 2.51 s (best / median of 10 alternating runs) against 2.13 / 2.70 s with 8; the full report, whose
#: compute ends with more waiting, is unchanged (5.01 / 6.79 s against 5.36 / 6.88 s, 5 runs)
HELP_FROM = 4

_POOL: ContextVar[_Worker | None] = ContextVar("sloshshaper_report_worker", default=None)


class Pending:
    """A result the worker is producing; :meth:`get` waits for it.

    Parameters
    ----------
    future : concurrent.futures.Future
        The job's future.
    job : (callable, tuple)
        The job, run again in this process when the worker could not run it.
    then : callable, optional
        Applied to the result (e.g. wrap the PNG into a report Figure).
    """

    def __init__(self, future: cf.Future, job: tuple[Callable[..., Any], tuple[Any, ...]],
                 then: Callable[[Any], Any] | None = None) -> None:
        self._future, self._job, self._then = future, job, then

    def map(self, then: Callable[[Any], Any]) -> Pending:
        """The same job with ``then`` applied to its result.

        Parameters
        ----------
        then : callable
            Applied to the result (after any earlier ``then``).

        Returns
        -------
        Pending
        """
        first = self._then
        return Pending(self._future, self._job, then if first is None else (lambda r: then(first(r))))

    def get(self) -> Any:
        """The result (waits for the worker).

        Returns
        -------
        object
            The job's result, ``then`` applied.
        """
        try:
            out = self._future.result()
        except Exception:  # the worker died, an argument did not pickle, or the job raised:
            fn, args = self._job  # run it here, so a real error is raised with its own traceback
            out = fn(*args)
        return out if self._then is None else self._then(out)


def resolve(value: Any) -> Any:
    """``value``, or its result when it is :class:`Pending`.

    Parameters
    ----------
    value : object
        Anything.

    Returns
    -------
    object
        ``value.get()`` for a :class:`Pending`, else ``value``.
    """
    return value.get() if isinstance(value, Pending) else value


def submit(fn: Callable[..., Any], *args: Any) -> Pending:
    """Run ``fn(*args)`` in the worker of the current :func:`rendering` block, or here.

    Parameters
    ----------
    fn : callable
        A module-level function (pickled by name).
    *args
        Its arguments (pickled).

    Returns
    -------
    Pending
        Its result; computed here, at once, outside a :func:`rendering` block.
    """
    pool = _POOL.get()
    if pool is not None:
        try:
            return Pending(pool.submit(fn, args), (fn, args))
        except cf.BrokenExecutor:
            pass  # the worker is gone: render here
    done: cf.Future = cf.Future()
    _run_into(done, fn, args)
    return Pending(done, (fn, args))


class _Worker:
    """One worker process and the two threads that feed it and read its answers.

    The worker is sent one job at a time, when it is idle; the rest wait here, so
    :meth:`submit` never waits and, once the report has computed everything, :meth:`help`
    lets the main process draw the waiting jobs itself (from the back of the queue, while the
    worker takes them from the front): both cores draw the last figures.
    """

    def __init__(self) -> None:
        code = "from sloshshaper.plotting.jobs import serve; serve()"
        # own session: a Ctrl-C at the terminal reaches the main process only, which stops the worker
        # this process's module path, so the worker unpickles whatever a caller's Plot refers to
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
        self._proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, start_new_session=True, env=env)
        self._waiting: collections.deque[tuple[cf.Future, Callable[..., Any], tuple[Any, ...]]] = (
            collections.deque())
        self._sent: dict[int, cf.Future] = {}
        self._cond = threading.Condition()
        self._next = 0
        self._closing = self._broken = False
        self._threads = [threading.Thread(target=t, daemon=True, name=f"sloshshaper-render-{t.__name__}")
                         for t in (self._write, self._read)]
        for t in self._threads:
            t.start()

    def submit(self, fn: Callable[..., Any], args: tuple[Any, ...]) -> cf.Future:
        fut: cf.Future = cf.Future()
        with self._cond:
            if self._broken or self._closing:
                raise cf.BrokenExecutor("the render worker stopped")
            self._waiting.append((fut, fn, args))
            self._cond.notify_all()
        return fut

    def help(self) -> None:
        """Draw the jobs not yet sent to the worker in this process, last first.

        Only when it pays: the first figure drawn here costs ~0.6 s (importing matplotlib, loading
        the fonts) — about four figures' worth of the worker's time — so this process joins in only
        when matplotlib is already loaded here or at least :data:`HELP_FROM` jobs wait.
        """
        with self._cond:
            if "matplotlib.backends.backend_agg" not in sys.modules and len(self._waiting) < HELP_FROM:
                return
        while True:
            with self._cond:
                if not self._waiting:
                    return
                fut, fn, args = self._waiting.pop()
            _run_into(fut, fn, args)

    def _write(self) -> None:
        stdin = self._proc.stdin
        assert stdin is not None
        try:
            while True:
                with self._cond:  # one job at a time: the others stay here for help()
                    self._cond.wait_for(lambda: self._broken or (not self._sent and self._waiting)
                                        or (self._closing and not self._sent))
                    if self._broken or not self._waiting:
                        return
                    fut, fn, args = self._waiting.popleft()
                    job_id, self._next = self._next, self._next + 1
                    self._sent[job_id] = fut
                try:
                    data = pickle.dumps((job_id, fn, args), protocol=pickle.HIGHEST_PROTOCOL)
                except Exception:  # an argument that does not pickle: draw it in this process
                    with self._cond:
                        self._sent.pop(job_id)
                    _run_into(fut, fn, args)
                    continue
                stdin.write(data)
                stdin.flush()
        except OSError:
            pass  # the worker is gone: the reader fails what is left
        finally:
            with contextlib.suppress(OSError):
                stdin.close()

    def _read(self) -> None:
        stdout = self._proc.stdout
        assert stdout is not None
        try:
            while True:
                job_id, ok, result = pickle.load(stdout)
                with self._cond:
                    fut = self._sent.pop(job_id)
                    self._cond.notify_all()
                if ok:
                    fut.set_result(result)
                else:
                    fut.set_exception(RuntimeError(result))
        except Exception:  # EOFError at the end, or a worker that died mid-answer
            with self._cond:
                self._broken = True
                left = [*self._sent.values(), *(w[0] for w in self._waiting)]
                self._sent, self._waiting = {}, collections.deque()
                self._cond.notify_all()
            for fut in left:
                fut.set_exception(cf.BrokenExecutor("the render worker stopped"))

    def close(self, *, now: bool) -> None:
        """Stop: after the jobs (``now`` False: this process helps draw the waiting ones) or at once."""
        if now:
            self._proc.terminate()
        else:
            self.help()
        with self._cond:
            self._closing = True
            self._cond.notify_all()
        for t in self._threads:
            t.join()
        self._proc.wait()


def drain() -> None:
    """Draw the jobs the worker has not started yet in this process (called once the report has
    computed everything, so both cores draw the last figures); nothing outside :func:`rendering`.
    """
    pool = _POOL.get()
    if pool is not None:
        pool.help()


def _run_into(fut: cf.Future, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
    try:
        fut.set_result(fn(*args))
    except Exception as exc:  # Pending.get runs it again and raises it where it is resolved
        fut.set_exception(exc)


def _workers() -> int:
    text = os.environ.get(WORKERS_ENV, "1").strip()
    try:
        n = int(text)
    except ValueError:
        raise SloshshaperError(f"{WORKERS_ENV} must be a whole number >= 0, got {text!r}") from None
    if n < 0:
        raise SloshshaperError(f"{WORKERS_ENV} must be a whole number >= 0, got {text!r}")
    return n


@contextmanager
def rendering() -> Iterator[None]:
    """Inside the block, :func:`submit` runs its jobs in a worker process.

    The worker starts at once (its imports overlap the report's set-up) and is stopped when
    the block ends: after its jobs when the block ends normally, at once when it ends by an
    exception (a signal: the worker must not outlive the report).

    Yields
    ------
    None
    """
    if _workers() == 0 or _POOL.get() is not None:
        yield
        return
    try:
        worker = _Worker()
    except OSError:  # no process to be had: draw in this one
        yield
        return
    # while the worker waits for its first figure: the moves it will draw are results of
    # sloshshaper.simulate, whose import loads numba (~0.4 s), and the designs' of sloshshaper.design
    worker.submit(preload, ("sloshshaper.simulate.result", "sloshshaper.design"))
    token = _POOL.set(worker)
    try:
        yield
    except BaseException:
        worker.close(now=True)
        raise
    finally:
        _POOL.reset(token)
    worker.close(now=False)
