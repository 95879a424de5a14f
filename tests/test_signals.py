"""Issue 16, defect 5: SIGINT and SIGTERM end a command with one line, exit 130 / 143, nothing left.

Each test runs the command line in a subprocess and signals it either while it computes
(after a fixed short delay) or while it writes its outputs: there, a wrapper script makes
one renderer sleep once its staging directory or temporary file exists, so the signal
lands in the middle of the write every time. After the signal: the exit code, exactly
one line on stderr ("sloshshaper CMD: interrupted", after any progress lines; no
traceback), no temporary or
staging path anywhere, and the previous outputs byte for byte as they were.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

MANIFEST = ".sloshshaper-outputs.json"  # sloshshaper._files.MANIFEST (test_files checks the name)

# A bound on the time from the signal to the process's end, s. The contract is "within a
# second"; measured 0.1-0.9 s on a loaded two-core machine, most of it interpreter exit.
LATENCY_S = 3.0

_WRAPPER = """
import importlib, sys, time
m = importlib.import_module("{module}")

cls = m.{cls}
orig = cls.{attr}

def slow(*a, **k):
    out = orig(*a, **k)
    time.sleep(120)  # the signal comes during this sleep
    return out

setattr(cls, "{attr}", slow)
from sloshshaper.cli import main
sys.exit(main(sys.argv[1:]))
"""


# While computing: the wrapped compute step leaves a mark outside the command's directory and
# sleeps, so the signal lands mid-computation however fast or loaded the machine is (a fixed
# delay raced the command: on a quiet machine `design zv` ends in about 1.5 s).
_COMPUTE_WRAPPER = """
import importlib, os, sys, time
cls = getattr(importlib.import_module("{module}"), "{cls}")
orig = getattr(cls, "{attr}")

def slow(*a, **k):
    open(os.environ["SLOSHSHAPER_TEST_MARK"], "w").close()
    time.sleep(120)  # the signal comes during this sleep
    return orig(*a, **k)

setattr(cls, "{attr}", slow)
from sloshshaper.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _start_computing(argv, cwd, mark: Path, wrap):
    module, cls, attr = wrap
    code = _COMPUTE_WRAPPER.format(module=module, cls=cls, attr=attr)
    env = {**os.environ, "SLOSHSHAPER_TEST_MARK": str(mark)}
    return subprocess.Popen([sys.executable, "-c", code, *argv], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _start(argv, cwd, wrap=None):
    if wrap is None:
        cmd = [sys.executable, "-m", "sloshshaper", *argv]
    else:
        module, cls, attr = wrap
        cmd = [sys.executable, "-c", _WRAPPER.format(module=module, cls=cls, attr=attr), *argv]
    return subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(proc, found, timeout_s=180.0):
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        if found():
            return
        if proc.poll() is not None:
            pytest.fail(f"ended before the signal (exit {proc.returncode}): {proc.communicate()[1]}")
        time.sleep(0.02)
    proc.kill()
    pytest.fail("the staging path never appeared")


def _signal(proc, signum, name):
    t0 = time.monotonic()
    proc.send_signal(signum)
    _out, err = proc.communicate(timeout=60)
    latency = time.monotonic() - t0
    assert proc.returncode == 128 + signum, (proc.returncode, err)
    # one line for the interruption, after whatever progress the command had printed
    assert err.endswith(f"sloshshaper {name}: interrupted\n") and err.count("interrupted") == 1, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert latency < LATENCY_S, latency


def _tree(d: Path) -> dict[str, bytes | None]:
    return {p.relative_to(d).as_posix(): (p.read_bytes() if p.is_file() else None) for p in d.rglob("*")}


def _previous(out: Path, owner: str, files: dict[str, str]) -> dict[str, bytes | None]:
    """An earlier output of ``owner`` in ``out``, with its manifest; the tree of ``out.parent``."""
    for name, text in files.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_text(text)
    dirs = sorted({str(Path(n).parent) for n in files} - {"."})
    doc = {"written_by": owner, "files": sorted(files), "directories": dirs}
    (out / MANIFEST).write_text(json.dumps(doc))
    return _tree(out.parent)


def _stage_in(d: Path):
    """True once a staging path (a new dot entry) appears in ``d`` or beside it."""
    old = {p for q in (d, d.parent) for p in q.iterdir() if p.name.startswith(".")}
    return lambda: any(p.name.startswith(".") and p not in old for q in (d, d.parent) for p in q.iterdir())


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_report_interrupted_while_writing(tmp_path, signum):
    out = tmp_path / "out"
    before = _previous(out, "sloshshaper report", {"report.html": "old", "figures/a.png": "old png"})
    proc = _start(["report", "--quick", "--sections", "1", "--out", str(out)], tmp_path,
                  wrap=("sloshshaper.report.data", "Curve", "to_csv"))
    _wait_for(proc, _stage_in(out))
    _signal(proc, signum, "report")
    assert _tree(tmp_path) == before  # the old report, no stage, no temporaries


def test_report_interrupted_while_computing(tmp_path_factory):
    tmp_path, mark = tmp_path_factory.mktemp("cwd"), tmp_path_factory.mktemp("mark") / "computing"
    proc = _start_computing(["report", "--quick", "--out", "out"], tmp_path, mark,
                            ("sloshshaper.design.plants", "RigPlant", "run_batch"))
    _wait_for(proc, mark.exists)
    _signal(proc, signal.SIGINT, "report")
    assert list(tmp_path.iterdir()) == []


def test_design_interrupted_while_writing(tmp_path):
    out = tmp_path / "out"
    before = _previous(out, "sloshshaper design", {"shaper.json": "{}", "result.json": "{}"})
    proc = _start(["design", "zvd", "--pop", "8", "--generations", "2", "--out", str(out)], tmp_path,
                  wrap=("sloshshaper.design.result", "DesignResult", "plot"))
    _wait_for(proc, _stage_in(out))
    _signal(proc, signal.SIGTERM, "design")
    assert _tree(tmp_path) == before
    assert (out / MANIFEST).is_file()


def test_design_new_directory_interrupted_while_computing(tmp_path_factory):
    tmp_path, mark = tmp_path_factory.mktemp("cwd"), tmp_path_factory.mktemp("mark") / "computing"
    proc = _start_computing(["design", "zv", "--out", "new"], tmp_path, mark,
                            ("sloshshaper.design.plants", "RigPlant", "run_batch"))
    _wait_for(proc, mark.exists)
    _signal(proc, signal.SIGTERM, "design")
    assert list(tmp_path.iterdir()) == []


def test_simulate_plot_interrupted_while_writing(tmp_path):
    (tmp_path / "a.csv").write_text("old csv")
    (tmp_path / "b.png").write_text("old png")
    before = _tree(tmp_path)
    proc = _start(["simulate", "--csv", "a.csv", "--plot", "b.png"], tmp_path,
                  wrap=("sloshshaper.simulate.result", "SimResult", "plot"))
    _wait_for(proc, lambda: any(p.name.startswith(".b.png.") for p in tmp_path.iterdir()))
    _signal(proc, signal.SIGTERM, "simulate")
    assert _tree(tmp_path) == before


def test_a_signal_during_the_renames_is_held_back_until_they_are_done():
    from sloshshaper import _signals

    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    done = []
    with pytest.raises(_signals.Interrupted) as exc, _signals.handled():
        with _signals.deferred():
            signal.raise_signal(signal.SIGTERM)
            done.append("the block ran to its end")
        done.append("not reached")
    assert done == ["the block ran to its end"]
    assert exc.value.signum == signal.SIGTERM and _signals.exit_code(exc.value) == 143
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)) == before
    assert _signals.exit_code(KeyboardInterrupt()) == 130


def test_a_signal_ends_a_long_batched_design_promptly(tmp_path):
    """The compiled engine cannot be interrupted inside one call, so run_batch cuts a batch into
    chunks of bounded work: a SIGTERM during a long GA ends it within LATENCY_S, not after the
    current population's kernel call (a 1e308 V/m gain once ran in one call for ever)."""
    argv = ["design", "zvd", "--method", "ga", "--pop", "300", "--generations", "1000", "--seed", "1"]
    proc = _start(argv, tmp_path)
    time.sleep(3.0)  # past start-up and the first generations: in the batched kernel most of the time
    assert proc.poll() is None, "the design ended before the signal"
    _signal(proc, signal.SIGTERM, "design")


def test_a_signal_that_breaks_an_import_is_still_an_interruption(monkeypatch, capsys):
    """Found in CI: a SIGTERM landing while matplotlib's C extension `_image` was initializing
    surfaced as "ImportError: initialization failed" — a traceback and exit 1 instead of one
    line and 143. The interruption is what counts, whatever exception it turned into."""
    import sloshshaper.cli.shaper as shaper_cli
    from sloshshaper.cli import main

    def run(_args):
        try:
            signal.raise_signal(signal.SIGTERM)  # what the extension's init was doing
        except KeyboardInterrupt:
            raise ImportError("initialization failed") from None
        return 0

    monkeypatch.setattr(shaper_cli, "run", run)
    assert main(["shaper", "zv", "--freq", "2.5", "--zeta", "0.02"]) == 143
    assert capsys.readouterr().err == "sloshshaper shaper: interrupted\n"
    with pytest.raises(ImportError):  # without a signal, an error is not taken for one
        monkeypatch.setattr(shaper_cli, "run", lambda _a: (_ for _ in ()).throw(ImportError("x")))
        main(["shaper", "zv", "--freq", "2.5", "--zeta", "0.02"])
