"""The batch layer's one-launch form (issue 18): a batch mixing fills and gains, the table cache, threads.

The invariant behind every speed-up here: each candidate's metrics depend only on that candidate
(its shaper, fill and gain), never on which other candidates share the kernel call, in what order,
on how many threads, or whether the propagator tables came from the cache — bit for bit.
"""

import threading

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper.rig import preset
from sloshshaper.simulate import backend, engine, simulate_batch
from sloshshaper.simulate.simulator import SUBSTEP_LEVELS
from sloshshaper.simulate.system import P_KP, CoupledSystem

RIG = preset("thesis-lab")
FIELDS = ("residual_slosh_m", "settling_time_s", "peak_slosh_m", "final_position_m", "exit_time_s",
          "saturation_time_s", "settled", "kp_v_per_m", "fill_m")
FILLS = (0.03, 0.04, 0.05)
GAINS = (RIG.controller.kp_v_per_m, 25.0, 60.0)


def _candidates(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    a1 = rng.uniform(0.25, 0.75, n)
    t2 = np.round(rng.uniform(0.2, 1.0, n), 2)
    return np.stack([a1, 1.0 - a1], axis=1), np.stack([np.zeros(n), t2], axis=1)


def _row(m, b: int) -> tuple:
    return tuple(np.asarray(getattr(m, f))[b] for f in FIELDS)


def _same(x: tuple, y: tuple) -> bool:
    return all(np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
               for a, b in zip(x, y, strict=True))


@given(
    fill_of=st.lists(st.integers(0, len(FILLS) - 1), min_size=1, max_size=8),
    gain_of=st.lists(st.integers(0, len(GAINS) - 1), min_size=8, max_size=8),
    seed=st.integers(0, 1000),
)
@settings(max_examples=15, deadline=None)
def test_a_mixed_batch_row_equals_that_candidate_alone(fill_of, gain_of, seed):
    n = len(fill_of)
    amps, times = _candidates(n, seed)
    fills = np.array([FILLS[i] for i in fill_of])
    kps = np.array([GAINS[gain_of[b]] for b in range(n)])
    mixed = simulate_batch(RIG, amps, times, fills_m=fills, kp=kps, duration_s=6.0)
    for b in range(n):
        alone = simulate_batch(RIG, amps[b:b + 1], times[b:b + 1], fills_m=fills[b:b + 1], kp=kps[b:b + 1],
                               duration_s=6.0)
        assert _same(_row(mixed, b), _row(alone, 0)), (b, fills[b], kps[b])


def test_order_and_thread_count_do_not_change_a_row():
    n = 48  # above engine.SERIAL_STEPS at 600 steps a move: the parallel path
    amps, times = _candidates(n, 7)
    fills = np.array(FILLS * (n // len(FILLS)))
    ref = simulate_batch(RIG, amps, times, fills_m=fills, duration_s=6.0)
    perm = np.random.default_rng(3).permutation(n)
    threads = backend.get_threads()
    try:
        backend.set_threads(1)
        serial = simulate_batch(RIG, amps[perm], times[perm], fills_m=fills[perm], duration_s=6.0)
    finally:
        backend.set_threads(threads)
    assert backend.get_threads() == threads
    for i, b in enumerate(perm):
        assert _same(_row(serial, i), _row(ref, b))


def test_small_batches_leave_the_thread_count_as_it_was():
    threads = backend.get_threads()
    amps, times = _candidates(2, 1)  # below SERIAL_STEPS: runs on one thread
    simulate_batch(RIG, amps, times)
    assert backend.get_threads() == threads


def test_concurrent_calls_from_two_python_threads_agree():
    # the workqueue layer aborts the process on concurrent launches unless they are serialized
    amps, times = _candidates(64, 11)
    ref = simulate_batch(RIG, amps, times)
    results, errors = [], []

    def work():
        try:
            results.append(simulate_batch(RIG, amps, times))
        except Exception as exc:  # reported below
            errors.append(exc)

    workers = [threading.Thread(target=work) for _ in range(3)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    assert not errors
    assert len(results) == 3
    for r in results:
        assert all(_same(_row(r, b), _row(ref, b)) for b in range(64))


def _system(fill: float):
    sys_ = CoupledSystem.from_rig(RIG.with_fill(fill))
    return sys_, sys_.params(0.01)


def test_cached_tables_are_keyed_by_their_inputs():
    sys_, prm = _system(0.04)
    args = (sys_.omega, sys_.zeta, sys_.gamma, sys_.coef, SUBSTEP_LEVELS)
    phi, _ = engine.build_tables(prm, *args)
    again, _ = engine.build_tables(prm.copy(), *(a.copy() if hasattr(a, "copy") else a for a in args))
    assert again is phi  # same bytes: the cached table
    other = prm.copy()
    other[P_KP] *= 1.5
    phi_k, _ = engine.build_tables(other, *args)
    assert phi_k is not phi and not np.array_equal(phi_k, phi)  # a changed gain is a new table
    sys5, prm5 = _system(0.05)
    phi5, _ = engine.build_tables(prm5, sys5.omega, sys5.zeta, sys5.gamma, sys5.coef, SUBSTEP_LEVELS)
    assert not np.array_equal(phi5[:, :, :phi.shape[2], :phi.shape[2]], phi)  # a changed fill too


def test_a_batch_mixing_servo_axes_row_equals_that_axis_alone():
    from dataclasses import replace

    from sloshshaper.simulate.modeset import with_mode_set

    belt = with_mode_set(preset("belt-servo"))
    axes = [belt.axis, replace(belt.axis, kv_per_s=belt.axis.kv_per_s * 0.6),
            replace(belt.axis, max_acceleration_m_per_s2=2.5)]
    amps, times = _candidates(6, 5)
    axis_of = [axes[b % 3] for b in range(6)]
    fills = np.array([0.10, 0.12] * 3)
    dur = 5.0
    mixed = simulate_batch(belt, amps, times, fills_m=fills, axes=axis_of, duration_s=dur)
    for b in range(6):
        alone = simulate_batch(belt.with_axis(axis_of[b]), amps[b:b + 1], times[b:b + 1],
                               fills_m=fills[b:b + 1], duration_s=dur)
        assert _same(_row(mixed, b), _row(alone, 0)), b
    assert len({float(r) for r in mixed.residual_slosh_m}) > 1  # the axes do differ


def test_axes_of_another_model_or_count_are_refused():
    import pytest

    from sloshshaper._errors import SloshshaperError
    from sloshshaper.rig import IdealAxis

    amps, times = _candidates(2, 0)
    with pytest.raises(SloshshaperError, match="axis model"):
        simulate_batch(RIG, amps, times, axes=[RIG.axis, IdealAxis()])
    with pytest.raises(SloshshaperError, match="one axis per candidate"):
        simulate_batch(RIG, amps, times, axes=[RIG.axis])
