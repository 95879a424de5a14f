"""The report's render worker (sloshshaper.report.render): the same bytes as drawing in-process,
errors raised where they are resolved, nothing left running."""

from __future__ import annotations

import os
import pickle
import threading

import numpy as np
import pytest

from sloshshaper import SloshshaperError
from sloshshaper.report.render import WORKERS_ENV, Plot, drain, png_of, rendering, resolve, submit

ROWS = [
    {"name": "unshaped", "residual_mm": 3.7, "peak_mm": 12.0, "settling_time_s": 1.9},
    {"name": "ZV (enumeration)", "residual_mm": 1.2, "peak_mm": 9.0, "settling_time_s": 2.1},
]


def _children() -> set[int]:
    """Pids of this process's live child processes (Linux /proc)."""
    me = str(os.getpid())
    out = set()
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat", encoding="ascii") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if fields[1] == me and fields[0] != "Z":
                out.add(int(d))
    return out


def _boom() -> None:
    raise ValueError("drawing failed on purpose")


def test_worker_bytes_equal_in_process_bytes(monkeypatch):
    plots = [Plot("report:summary_plot", ROWS, title="two moves"),
             Plot("report:history_plot", [{"best": 3.0}, {"best": 2.0, "mean": 2.5}], title="history")]
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    with rendering():
        pending = [submit(png_of, p, 70) for p in plots]
        worker = [resolve(p) for p in pending]
    here = [png_of(p, 70) for p in plots]  # outside a rendering block: drawn here, at once
    assert worker == here
    assert all(b.startswith(b"\x89PNG") for b in here)
    assert len(set(here)) == 2


def test_a_failing_job_raises_where_it_is_resolved(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    with rendering():
        pending = submit(_boom)
        with pytest.raises(ValueError, match="on purpose"):  # run again here: its own exception
            resolve(pending)


def test_an_argument_that_does_not_pickle_is_drawn_here(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    lock = threading.Lock()  # cannot be pickled
    with pytest.raises(TypeError):
        pickle.dumps(lock)
    with rendering():
        pending = submit(type, lock)
        assert resolve(pending) is type(lock)


def test_the_main_process_draws_what_the_worker_has_not_started(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    seen = []
    with rendering():
        pending = [submit(np.sum, np.arange(n)) for n in range(30)]
        drain()
        seen = [resolve(p) for p in pending]
    assert seen == [n * (n - 1) // 2 for n in range(30)]


def test_no_worker_outlives_the_block(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    before = _children()
    with rendering():
        assert len(_children() - before) == 1
        resolve(submit(png_of, Plot("report:summary_plot", ROWS), 60))
    assert _children() - before == set()
    with pytest.raises(KeyboardInterrupt), rendering():  # a signal: the worker is stopped at once
        submit(png_of, Plot("report:summary_plot", ROWS), 60)
        raise KeyboardInterrupt
    assert _children() - before == set()


def test_zero_workers_draws_in_process(monkeypatch):
    monkeypatch.setenv(WORKERS_ENV, "0")
    before = _children()
    with rendering():
        assert _children() == before
        assert resolve(submit(sum, [1, 2])) == 3


@pytest.mark.parametrize("value", ["two", "-1"])
def test_a_bad_worker_count_is_one_line(monkeypatch, value):
    monkeypatch.setenv(WORKERS_ENV, value)
    with pytest.raises(SloshshaperError, match=WORKERS_ENV), rendering():
        pass


def test_a_plot_names_a_plotting_function():
    with pytest.raises(SloshshaperError, match="MODULE:FUNCTION"):
        Plot("sloshshaper.plotting.report:moves_plot", {})  # the module is named inside the package
