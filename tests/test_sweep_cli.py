"""``sloshshaper sweep``: Ctrl-C then --resume gives the uninterrupted numbers; bad input: one line, exit 2"""

from __future__ import annotations

import contextlib
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sloshshaper.cli import main
from sloshshaper.sweep import SweepStore, load_sweep_spec, run_sweep

SPEC = """
[sweep]
rig = "gantry-ideal"
shapers = ["unshaped", "zv"]
chunk_size = 1
[uncertain]
samples = 40
seed = 1
[uncertain.parameters."tank.fill_m"]
distribution = "uniform"
low = 0.07
high = 0.09
[uncertain.parameters."liquid.zeta_k_s"]
distribution = "uniform"
low = 0.7
high = 1.3
apply = "scale"
"""


def _spec(tmp_path: Path, text: str = SPEC) -> Path:
    p = tmp_path / "spec.toml"
    p.write_text(text)
    return p


def _serial(spec_path: Path, out: Path, *extra: str) -> int:
    """``sloshshaper sweep SPEC --out OUT --scheduler serial [extra]`` in this process; its exit code."""
    return main(["sweep", str(spec_path), "--out", str(out), "--scheduler", "serial", *extra])


def _cli(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "sloshshaper", "sweep", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_sigint_mid_sweep_then_resume_gives_the_uninterrupted_result(tmp_path):
    spec_path = _spec(tmp_path)
    out = tmp_path / "out"
    proc = _cli(str(spec_path), "--out", str(out), "--workers", "2", "--no-figures")
    chunks = out / "chunks"
    t0 = time.monotonic()
    while time.monotonic() - t0 < 60 and not (chunks.is_dir() and any(chunks.glob("chunk-*.parquet"))):
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert err.strip().endswith("interrupted")
    spec = load_sweep_spec(spec_path)
    store = SweepStore(out, spec.sha256())
    partial = store.done()
    assert 0 < len(partial) < 40, "SIGINT did not land mid-sweep"
    assert not list(chunks.glob(".tmp-*"))
    # without --resume a partial store is refused; with it the rest is computed
    again = _cli(str(spec_path), "--out", str(out), "--scheduler", "serial")
    _, err = again.communicate(timeout=60)
    assert again.returncode == 2 and "--resume to complete it" in err and err.count("\n") == 1
    done = _cli(str(spec_path), "--out", str(out), "--resume", "--scheduler", "serial", "--no-figures")
    _, err = done.communicate(timeout=120)
    assert done.returncode == 0, err
    assert store.done() == set(range(40))
    full = run_sweep(spec, scheduler="serial", progress=False)
    resumed = store.read()
    for n, v in full.columns.items():
        np.testing.assert_array_equal(resumed[n], v)
    # a second run of the finished sweep computes nothing and rewrites nothing
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    assert _serial(spec_path, out) == 0
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == stamps


def test_a_store_of_another_spec_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    assert _serial(_spec(tmp_path, SPEC.replace("samples = 40", "samples = 2")), out, "--no-figures") == 0
    capsys.readouterr()
    assert _serial(_spec(tmp_path, SPEC.replace("samples = 40", "samples = 3")), out) == 2
    err = capsys.readouterr().err
    assert "holds the results of another sweep spec" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("seed = 1", "seed = 1\nsead = 2"), "unknown key(s) ['sead']"),
        (("[uncertain]", '[axes]\n"tank.fill_m" = []\n[uncertain]'), "axis 'tank.fill_m' is empty"),
        (("low = 0.07\nhigh = 0.09", "low = 0.09\nhigh = 0.07"), "low 0.09 must be below high 0.07"),
        (("samples = 40", "samples = 2000000"), "runs only with --yes"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, edit, message):
    t0 = time.monotonic()
    assert _serial(_spec(tmp_path, SPEC.replace(*edit)), tmp_path / "o") == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and err.startswith("sloshshaper sweep: error:")
    assert time.monotonic() - t0 < 10


def test_an_unreachable_scheduler_is_one_line_within_10_s(tmp_path):
    t0 = time.monotonic()
    proc = _cli(str(_spec(tmp_path)), "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:9")
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 10
    assert proc.returncode == 2
    assert err.count("\n") == 1 and "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in err


def test_an_address_that_is_not_a_dask_scheduler_is_one_line(tmp_path):
    # a server that answers with other bytes (here an HTTP reply): Dask reads its first 8 bytes
    # as a frame count and fails in its own way (a MemoryError for "HTTP/1.1"), never a traceback
    import socket
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    port = server.getsockname()[1]

    def answer():
        with contextlib.suppress(OSError):
            while True:
                conn, _ = server.accept()
                with conn:
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n" * 4)

    threading.Thread(target=answer, daemon=True).start()
    try:
        t0 = time.monotonic()
        proc = _cli(str(_spec(tmp_path)), "--out", str(tmp_path / "o"), "--scheduler", f"tcp://127.0.0.1:{port}")
        _, err = proc.communicate(timeout=30)
    finally:
        server.close()
    assert time.monotonic() - t0 < 10
    assert proc.returncode == 2, err
    assert err.count("\n") == 1 and f"no Dask scheduler at tcp://127.0.0.1:{port}" in err, err
    assert not (tmp_path / "o").exists()
