"""The report's render worker (sloshshaper.report.render): the same bytes as drawing in-process,
errors raised where they are resolved, nothing left running."""

from __future__ import annotations

import dataclasses
import os
import pickle
import threading
import time

import pytest

from sloshshaper import SloshshaperError
from sloshshaper.report.render import HELP_FROM, WORKERS_ENV, Plot, drain, png_of, rendering, resolve, submit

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


def _pid_of(n: int) -> tuple[int, int]:
    time.sleep(0.02)
    return n, os.getpid()


def test_the_main_process_draws_what_the_worker_has_not_started(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    with rendering():
        resolve(submit(_pid_of, -1))  # the worker is up
        pending = [submit(_pid_of, n) for n in range(3 * HELP_FROM)]
        drain()  # this process takes the waiting jobs from the back while the worker works
        seen = [resolve(p) for p in pending]
    assert [n for n, _ in seen] == list(range(3 * HELP_FROM))
    pids = {pid for _, pid in seen}
    assert os.getpid() in pids and len(pids) == 2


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


def _exit_marker(path: str) -> int:
    import atexit

    atexit.register(lambda: open(path, "w").close())  # runs only if the interpreter shuts down
    return os.getpid()


def test_the_worker_ends_without_the_interpreter_shutdown(monkeypatch, tmp_path):
    # its answers are flushed before it ends; the shutdown (final collection, matplotlib's teardown)
    # is what the report would wait for: os._exit skips it, and with it the atexit hooks
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    marker = tmp_path / "shutdown-ran"
    with rendering():
        pid = resolve(submit(_exit_marker, str(marker)))
        assert pid != os.getpid()
        assert resolve(submit(png_of, Plot("report:summary_plot", ROWS), 60)).startswith(b"\x89PNG")
    assert not marker.exists()
    with pytest.raises(OSError):
        os.kill(pid, 0)  # gone, and reaped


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


def test_every_job_of_a_report_pickles(monkeypatch):
    """A job that does not pickle is drawn in the main process (correct, but it costs the
    matplotlib import there and the parallelism): every figure and the GIF of a report must pickle."""
    import sloshshaper.report.render as render
    from sloshshaper.report import ReportSettings, build_report
    from sloshshaper.report.sections import s8_animation
    from sloshshaper.rig import preset

    jobs = []
    real = render.submit

    def checked(fn, *args):
        pickle.dumps((fn, args))  # raises for an argument that does not pickle
        jobs.append(fn.__name__)
        return real(fn, *args)

    monkeypatch.setattr(render, "submit", checked)
    monkeypatch.setattr(s8_animation, "submit", checked)
    st = dataclasses.replace(ReportSettings.quick(), figures="all", animation=True)
    data = build_report(preset("thesis-lab"), settings=st)
    assert all(s.status == "ok" for s in (data.executive, *data.sections))
    n_figures = sum(len(s.figures) for s in (data.executive, *data.sections)) + len(data.summary_figures)
    assert jobs.count("png_of") == n_figures >= 15 and jobs.count("gif_of") == 1
