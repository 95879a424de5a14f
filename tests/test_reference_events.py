"""The stick–slip events of the scipy reference path (simulate/reference.py) and of the engine.

The model's stick rule (thesis §2.2; DESIGN.md): a sliding cart sticks as soon as |ẋ| < v_stick and the
force the static friction must hold, |C1·V − Σ c_n η_n|, is below μ_s·N. The moves below are those of
the thesis §4.3 ZV grid on which the reference (or, on one, the engine) broke that rule: a stick missed
inside one solver step (A1 = 0.55, t2 = 0.98 s: 8.43 mm residual against the engine's 10.21 mm), a
flip of the friction sign repeated every 1e-12 s into the event limit (A1 = 0.415, t2 = 1.17 s at the
reference's own tolerances; 5 % of the grid's moves at scipy's default tolerances), a stick where the
held force is μ_s·N followed at once by its breakaway, again and again (A1 = 0.565, t2 = 0.68 s at
rtol 1e-3), and stick windows that the engine's checks stepped over: 0.94 ms between checks 2.5 ms
apart (A1 = 0.655, t2 = 1.0 s), 30 us inside one 39 us sub-step (A1 = 0.535, t2 = 0.96 s).
"""

import numpy as np
import pytest

from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper
from sloshshaper.simulate import simulate, simulate_reference
from sloshshaper.simulate.grid import choose_step, shaper_arrays
from sloshshaper.simulate.reference import _HybridModel, _integrate
from sloshshaper.simulate.reference_events import sliding_events, stuck_events
from sloshshaper.simulate.system import CoupledSystem

RIG = preset("thesis-lab")
MISSED_STICK = (0.55, 0.98)
FLIP_CHATTER = (0.415, 1.17)
STICK_BREAK_CHATTER = (0.565, 0.68)  # at rtol 1e-3: a stick on |F| = μ_s·N, its breakaway found at once
ENGINE_MISSED_STICK = (0.655, 1.0)  # the engine's: a 0.94 ms stick window between checks 2.5 ms apart
ENGINE_SUBSTEP_STICK = (0.535, 0.96)  # the engine's: a 30 us window inside one 39 us sub-step


def _zv(a1, t2):
    return Shaper([a1, 1.0 - a1], [0.0, t2])


def _pieces(shaper):
    """The reference's model and pieces of one 6 s move, at simulate_reference's own tolerances."""
    modes = RIG.modes()
    sys_ = CoupledSystem.from_rig(RIG, modes)
    amp, tim = shaper_arrays(shaper)
    model = _HybridModel(sys_, tim, np.cumsum(amp) * RIG.command.distance_m)
    pieces, _ = _integrate(model, 6.0, choose_step(RIG, modes, None), 1e-9, 1e-12, "DOP853")
    return model, pieces


@pytest.mark.parametrize("a1_t2", [MISSED_STICK, FLIP_CHATTER, ENGINE_MISSED_STICK, ENGINE_SUBSTEP_STICK])
def test_a_sliding_piece_never_holds_the_stick_condition(a1_t2):
    # the rule's own condition on the dense output, sampled every 0.1 ms of every sliding piece; 0.1 %
    # inside both thresholds, far beyond the event location's round-off (the missed stick was 19 % inside)
    model, pieces = _pieces(_zv(*a1_t2))
    inside = 0
    for t0, t1, dense, stuck in pieces:
        if stuck or t1 - t0 < 1e-9:
            continue
        for t in np.linspace(t0, t1, max(3, int((t1 - t0) / 1e-4))):
            y = dense(t)
            if abs(y[1]) < 0.999 * model.vst and abs(model.hold(t, y)) < 0.999 * model.fs:
                inside += 1
    assert inside == 0


@pytest.mark.parametrize(("a1_t2", "rel"), [
    (MISSED_STICK, 1e-4), (FLIP_CHATTER, 1e-4), (ENGINE_MISSED_STICK, 1e-4),
    (ENGINE_SUBSTEP_STICK, 5e-4),  # its 45 us stick taken as one instant at the sub-step's end: 1.6e-4
])
def test_reference_and_engine_agree_on_the_moves_either_got_wrong(a1_t2, rel):
    # two independent paths (exact propagation with events bisected to h/256; adaptive RK with located
    # events). The engine missed the stick of ENGINE_MISSED_STICK (13.72 mm against 17.27) until a trial
    # step across which |ẋ| < v_stick and |F| < μ_s·N swapped was halved like an inconsistent one, and that
    # of ENGINE_SUBSTEP_STICK (7.22 mm against 8.45) until such a swap inside one sub-step, h/256, stuck the
    # cart when the two margins, interpolated linearly, put a window inside
    shaper = _zv(*a1_t2)
    engine, ref = simulate(RIG, shaper), simulate_reference(RIG, shaper)
    assert ref.residual_slosh_m == pytest.approx(engine.residual_slosh_m, rel=rel)
    assert np.max(np.abs(ref.x_m - engine.x_m)) < 1e-5
    assert abs(ref.switching_events - engine.switching_events) <= 2  # ~20 events, as the engine's


@pytest.mark.parametrize("a1_t2", [(0.25, 0.97), (0.73, 0.61), FLIP_CHATTER, STICK_BREAK_CHATTER])
def test_scipy_default_tolerances_finish_the_grid_moves_that_chattered(a1_t2):
    # RK45 at rtol 1e-3, atol 1e-6 (scipy's defaults, bench/simulate.py's loop): these ended in the event
    # limit after ~50 s each; they now finish within the tolerances' accuracy of the engine's residual
    shaper = _zv(*a1_t2)
    ref = simulate_reference(RIG, shaper, method="RK45", rtol=1e-3, atol=1e-6)
    assert ref.switching_events < 100
    assert ref.residual_slosh_m == pytest.approx(simulate(RIG, shaper).residual_slosh_m, rel=1e-3)


def test_a_piece_that_starts_on_a_velocity_zero_starts_on_the_friction_signs_side():
    # the flip at ẋ = 0 leaves ẋ = 0 at the next piece's start: solve_ivp's root finder would return that
    # start as the next zero (a zero-length piece) unless the start is taken on σ's side
    for sigma in (1, -1):
        vzero, slow, weak = sliding_events(2.0, sigma, 0.025, 0.12, lambda t, y, s=sigma: -s * 0.12, False)
        y = np.zeros(4)
        assert np.sign(vzero(2.0, y)) == sigma and vzero(2.0 + 1e-9, y) == 0.0
        assert vzero.direction == -sigma
        y[1] = sigma * 0.025  # on v_stick at the start: already crossed, not found again there
        assert slow(2.0, y) < 0.0 and slow(2.0 + 1e-9, y) == 0.0
        assert weak(2.0, y) < 0.0 and weak(2.0 + 1e-9, y) == 0.0  # the held force on μ_s·N, likewise
        # after a breakaway the force has crossed μ_s·N upwards: a fall back below it is a stick
        weak = sliding_events(2.0, sigma, 0.025, 0.12, lambda t, y, s=sigma: s * 0.12, True)[2]
        assert weak(2.0, y) > 0.0 and weak(2.0 + 1e-9, y) == 0.0
    # a stick where |F| = μ_s·N starts the stuck piece below the breakaway's threshold
    (brk,) = stuck_events(2.0, 0.12, lambda t, y: 0.12)
    assert brk(2.0, np.zeros(4)) < 0.0 and brk.direction == 1


@pytest.mark.slow
def test_engine_and_reference_agree_across_the_thesis_zv_grid():
    # 200 moves drawn from the 3 876 of thesis §4.3's grid (bench/simulate.py's), the reference at rtol 1e-6.
    # Over the whole grid, before the stick-window fixes, 50 moves differed by more than 0.1 mm in
    # residual (up to 3.6 mm); after them none by more than 2.3 um
    from sloshshaper.simulate import simulate_batch

    a, t = np.meshgrid(np.round(np.arange(0.25, 0.75 + 1e-9, 0.015), 6),
                       np.round(np.arange(0.2, simulate(RIG).settling_time_s + 1e-9, 0.01), 6), indexing="ij")
    pick = np.random.default_rng(18).choice(a.size, 200, replace=False)
    amps = np.stack([a.ravel()[pick], 1.0 - a.ravel()[pick]], axis=1)
    times = np.stack([np.zeros(pick.size), t.ravel()[pick]], axis=1)
    engine = simulate_batch(RIG, amps, times).residual_slosh_m
    ref = np.array([simulate_reference(RIG, Shaper(amps[b], times[b]), method="RK45", rtol=1e-6, atol=1e-9)
                    .residual_slosh_m for b in range(pick.size)])
    assert np.max(np.abs(engine - ref)) < 1e-5
