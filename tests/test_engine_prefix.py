"""A batch candidate that resumes the previous one's run where their commands part is bit-identical.

The batched engine sorts step-command candidates by their steps and starts each from the state
the previous candidate in its block saved at its last step, when their steps before it are the
same (``engine._batch_block``). The oracle is the engine itself on each candidate alone, which
has nothing to resume: every row must be equal bit for bit.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper.rig import preset
from sloshshaper.simulate import backend, engine, simulate_batch

RIG = preset("thesis-lab")


def _captured(monkeypatch, rig, amps, times, **kw):
    """The arguments simulate_batch hands the kernel, and its rows."""
    calls = []
    orig = engine.run_mixed

    def spy(*args, **kwargs):
        calls.append((args, kwargs))
        return orig(*args, **kwargs)

    monkeypatch.setattr(engine, "run_mixed", spy)
    simulate_batch(rig, amps, times, **kw)
    monkeypatch.setattr(engine, "run_mixed", orig)
    assert len(calls) == 1
    return calls[0]


def _alone(args, kwargs, b):
    """Row b run as a batch of one (nothing to resume)."""
    kind, systems, levels, nsteps, ctrl_every, sys_idx, cmd_idx, cmd_val, kps, distance = args
    one = slice(b, b + 1)
    return engine.run_mixed(kind, systems, levels, nsteps, ctrl_every, sys_idx[one], cmd_idx[one],
                            cmd_val[one], kps[one], distance, **kwargs)[0]


def _assert_rows_alone(args, kwargs, rows):
    together = engine.run_mixed(*args, **kwargs)
    for b in rows:
        assert np.array_equal(together[b], _alone(args, kwargs, b), equal_nan=True), b


def _zv_grid(a1, t2):
    a, t = np.meshgrid(a1, t2, indexing="ij")
    return (np.stack([a.ravel(), 1.0 - a.ravel()], axis=1),
            np.stack([np.zeros(a.size), t.ravel()], axis=1))


def _step(name):
    """A preset moved by a plain step command (the servo's and the ideal axis's own moves are profiles)."""
    return preset(name).with_command(move="step", velocity_m_per_s=None, acceleration_m_per_s2=None,
                                     jerk_m_per_s3=None)


@pytest.mark.parametrize(
    "rig",
    [RIG, RIG.with_controller(sample_period_s=0.01), _step("belt-servo"), _step("gantry-ideal")],
    ids=["closed", "discrete", "servo", "ideal"],
)
def test_a_zv_grid_gives_each_row_its_own_run(monkeypatch, rig):
    """Thesis §4.3's grid (A1 × t2): each t2 after the first at the same A1 resumes the one before,
    in blocks on two threads (contiguous ranges of the sorted batch) as in a real design."""
    amps, times = _zv_grid(np.array([0.3, 0.45, 0.6, 0.7]), np.round(np.arange(0.2, 0.9, 0.02), 6))
    args, kwargs = _captured(monkeypatch, rig, amps, times)
    if backend.max_threads() >= 2:  # the batch is large enough for engine._launch to use both
        assert amps.shape[0] * args[3] >= engine.SERIAL_STEPS and backend.get_threads() >= 2
    _assert_rows_alone(args, kwargs, range(amps.shape[0]))


class _BlockSpy:
    """The compiled module, with the (block, blocks) of each of its batch_block calls recorded."""

    def __init__(self, module):
        self._module = module
        self.calls = []

    def __getattr__(self, name):
        return getattr(self._module, name)

    def batch_block(self, *args):
        self.calls.append(args[-2:])
        return self._module.batch_block(*args)


@pytest.mark.skipif(engine._AOT is None or backend.max_threads() < 2,
                    reason="the compiled module's blocks on two threads")
def test_a_zv_grid_cut_into_many_blocks_gives_each_row_its_own_run(monkeypatch):
    """Blocks of a few candidates each (engine.BLOCK_MIN_STEPS lowered): every contiguous range starts
    afresh and resumes within itself, no row is left out, and each block runs once."""
    amps, times = _zv_grid(np.array([0.3, 0.45, 0.6, 0.7]), np.round(np.arange(0.2, 0.9, 0.02), 6))
    args, kwargs = _captured(monkeypatch, RIG, amps, times)
    spy = _BlockSpy(engine._AOT)
    monkeypatch.setattr(engine, "_AOT", spy)
    monkeypatch.setattr(engine, "BLOCK_MIN_STEPS", 1)
    _assert_rows_alone(args, kwargs, range(amps.shape[0]))
    nblk = min(amps.shape[0], backend.get_threads() * engine.BLOCKS_PER_THREAD)
    assert nblk > 2
    assert sorted(c for c in spy.calls if c[1] == nblk) == [(b, nblk) for b in range(nblk)]
    assert all(c[1] in (1, nblk) for c in spy.calls)  # the batch, then each row alone


@pytest.mark.parametrize("name", ["belt-servo", "gantry-ideal"])
def test_a_zv_grid_of_profile_moves_gives_each_row_its_own_run(monkeypatch, name):
    """Their own moves (trapezoid, S-curve) are shaped sample by sample: the samples before the second
    impulse are the same at one A1, and so is the run up to it."""
    rig = preset(name)
    amps, times = _zv_grid(np.array([0.35, 0.5]), np.round(np.arange(0.1, 0.6, 0.05), 6))
    args, kwargs = _captured(monkeypatch, rig, amps, times)
    assert kwargs.get("unit") is not None
    _assert_rows_alone(args, kwargs, range(amps.shape[0]))


@settings(max_examples=12, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.sampled_from([0.3, 0.5, 0.7]),  # shared first impulses
            st.sampled_from([0.0, 0.1, 0.3]),
            st.integers(0, 60),  # t2, grid steps
            st.integers(0, 60),  # t3 - t2
            st.sampled_from([0.04, 0.05]),  # fill: a second table
        ),
        min_size=2,
        max_size=10,
    )
)
def test_any_batch_of_shared_first_steps_gives_each_row_its_own_run(rows):
    """Duplicates, zero amplitudes, coinciding times, a second fill: resuming changes no bit."""
    amps = np.array([[a1, a2, 1.0 - a1 - a2] for a1, a2, _, _, _ in rows])
    times = np.array([[0.0, 0.01 * k2, 0.01 * (k2 + k3)] for _, _, k2, k3, _ in rows])
    times[:, 1:] = np.maximum.accumulate(times[:, 1:], axis=1)
    fills = np.array([r[4] for r in rows])
    with pytest.MonkeyPatch.context() as mp:
        args, kwargs = _captured(mp, RIG, amps, times, fills_m=fills)
    _assert_rows_alone(args, kwargs, range(amps.shape[0]))


def test_the_batch_order_puts_the_same_first_steps_together():
    tab = np.array([1, 0, 0, 0])
    idx = np.array([[0, 5], [0, 9], [0, 5], [0, 7]])
    val = np.array([[0.4, 0.6], [0.4, 0.6], [0.3, 0.7], [0.4, 0.6]])
    # table 0 first; in it by the first step's size, then the second step's index
    assert engine._prefix_order(tab, idx, val).tolist() == [2, 3, 1, 0]
