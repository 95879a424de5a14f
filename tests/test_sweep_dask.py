"""Sweeps on a real two-worker LocalCluster: the serial numbers bit for bit, a killed worker loses nothing."""

from __future__ import annotations

import importlib
import os
import signal

import numpy as np
import pytest

from sloshshaper.sweep import SweepStore, run_sweep, sweep_spec_from_toml
from sloshshaper.sweep.run import LOCAL_CLUSTER

distributed = pytest.importorskip("distributed")

SPEC = """
[sweep]
rig = "gantry-ideal"
shapers = ["unshaped", "zvd"]
chunk_size = 2
[axes]
"command.distance_m" = [0.4, 0.8]
[uncertain]
samples = 6
seed = 3
[uncertain.parameters."tank.fill_m"]
distribution = "normal"
mean = 0.08
std = 0.002
"""


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(**LOCAL_CLUSTER, n_workers=2)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def _equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for n in a:
        if a[n].dtype.kind == "f":
            np.testing.assert_array_equal(a[n], b[n])  # NaN equals NaN here, every other bit must match
        else:
            assert a[n].tolist() == b[n].tolist(), n


def test_two_workers_give_the_serial_numbers_bit_for_bit(client, tmp_path):
    spec = sweep_spec_from_toml(SPEC)
    serial = run_sweep(spec, scheduler="serial", progress=False)
    dask = run_sweep(spec, tmp_path / "d", scheduler=client, progress=False, figures=False)
    assert dask.workers == 2 and dask.computed_chunks == 6
    _equal(serial.columns, dask.columns)
    # each worker ran with one engine thread
    threads = client.run(lambda: importlib.import_module("sloshshaper.simulate.backend").get_threads())
    assert set(threads.values()) == {1}


def test_a_worker_killed_mid_sweep_loses_no_cell(client, tmp_path):
    spec = sweep_spec_from_toml(SPEC)
    serial = run_sweep(spec, scheduler="serial", progress=False)
    pids = client.run(os.getpid)
    killed = []

    def kill_one(done: int, total: int) -> None:
        if not killed and done < total - 2:  # chunks still in flight on both workers
            pid = next(iter(pids.values()))
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    res = run_sweep(
        spec, tmp_path / "k", scheduler=client, progress=False, figures=False, on_chunk=kill_one, delay_s=0.4
    )
    assert killed, "the worker was never killed: the sweep ended too soon"
    assert killed[0] not in client.run(os.getpid).values()  # the nanny started a new process
    cells, counts = np.unique(res.columns["cell"], return_counts=True)
    assert cells.tolist() == list(range(spec.n_cells)) and set(counts.tolist()) == {2}
    assert SweepStore(tmp_path / "k", spec.sha256()).done() == set(range(6))
    _equal(serial.columns, res.columns)


def test_the_family_task_on_two_workers_gives_the_serial_design_and_numbers(client, tmp_path):
    text = SPEC.replace('shapers = ["unshaped", "zvd"]', 'task = "family"\nfamily_members = 6').replace(
        "samples = 6", "samples = 3"
    )
    spec = sweep_spec_from_toml(text)
    serial = run_sweep(spec, scheduler="serial", progress=False)
    dask = run_sweep(spec, tmp_path / "f", scheduler=client, progress=False, figures=False)
    assert dask.workers == 2
    assert serial.summary["family_design"]["amplitudes"] == dask.summary["family_design"]["amplitudes"]
    assert serial.summary["family_design"]["times_s"] == dask.summary["family_design"]["times_s"]
    _equal(serial.columns, dask.columns)
