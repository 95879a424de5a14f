"""Design for profile moves, the time window and degenerate designs (issue 13).

Every design metric is checked against an independent :func:`simulate` of the designed
shaper on the same move; the degeneracy rule against the bound |Σ A_i e^{jωt_i}| ≥ 2A_max − 1
of the linear residual (thesis eq. 1-5 through the shaper library's ``residual_vibration``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.design import RigPlant, build_problem, design
from sloshshaper.design.degenerate import DOMINANT_SHARE, degenerate_mask, describe_degenerate
from sloshshaper.design.timing import DEFAULT_MAX_DURATION_PERIODS
from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper, TrapezoidProfile, residual_vibration, zvd
from sloshshaper.shapers.profiles import shape_profile
from sloshshaper.simulate import simulate

LAB = preset("thesis-lab")
MOVE = TrapezoidProfile(0.6, 0.5, 2.0)
#: the lab rig without its explicit 6 s horizon: the design's horizon is automatic
LAB_AUTO = LAB.with_command(duration_s=None)


def _engine_has_servo() -> bool:
    """Whether the engine runs the servo axis (before engine13 it simulated every rig's DC motor)."""
    from sloshshaper.rig.axis import DcMotorAxis

    belt = preset("belt-servo")
    try:
        servo = simulate(belt, command=belt.command.profile(), duration_s=4.0)
    except SloshshaperError:
        return False
    motor = simulate(belt.with_axis(DcMotorAxis()), command=belt.command.profile(), duration_s=4.0)
    return not np.array_equal(servo.x_m, motor.x_m)


def test_profile_design_simulates_the_profile_on_the_rig():
    r = design(LAB, "zvd", profile=MOVE, fill_m=0.04, pop_size=12, generations=3, robustness_points=0)
    assert "added_time_ratio" in r.terms and "settling_increase_ratio" not in r.terms
    assert r.design_move["time_term"] == "added_time_s"
    ref = simulate(LAB, r.shaper, command=MOVE, duration_s=r.design_move["duration_s"])
    assert r.metrics["residual_slosh_m"] == pytest.approx(ref.residual_slosh_m, rel=1e-9, abs=1e-12)
    assert r.metrics["peak_slosh_m"] == pytest.approx(ref.peak_slosh_m, rel=1e-9)
    un = simulate(LAB, command=MOVE, duration_s=r.design_move["duration_s"])
    assert r.unshaped["residual_slosh_m"] == pytest.approx(un.residual_slosh_m, rel=1e-9)


def test_rig_plant_takes_the_rigs_own_move_by_default():
    assert RigPlant(LAB).profile is None  # thesis-lab: a step
    belt = preset("belt-servo")
    assert repr(RigPlant(belt).profile) == repr(belt.command.profile())
    assert RigPlant(belt, profile=None).profile is None
    with pytest.raises(SloshshaperError, match="motion Profile"):
        RigPlant(LAB, profile="trapezoid")


def test_automatic_horizon_follows_the_time_bounds():
    p = build_problem(LAB_AUTO, "zvd", fill_m=0.04, time_bounds_s=(0.01, 6.79))
    assert p.duration_s > 6.79  # was: "time bounds reach 6.79 s but each move is simulated for 6 s"
    with pytest.raises(SloshshaperError, match=r"reach 6\.79 s but each move is simulated for 6 s"):
        build_problem(LAB_AUTO, "zvd", fill_m=0.04, time_bounds_s=(0.01, 6.79), duration_s=6.0)


def test_default_max_duration_is_three_periods_of_the_lowest_design_mode():
    p = build_problem(LAB, "zvd", fill_m=0.05)  # eq. 4-4 fills 5, 3.75, 2.5 cm
    f_low = min(RigPlant(LAB).frequencies_hz(np.array([0.05, 0.0375, 0.025]))[0])
    assert DEFAULT_MAX_DURATION_PERIODS == 3.0
    assert p.time_bounds_s[1] == pytest.approx(3.0 / f_low)
    assert p.time_bounds_s[1] > 1.22  # the thesis appendix C ZVD (0.2 @ 0, 0.19 @ 1.02, 0.61 @ 1.22 s) fits
    shaper = zvd(f_low, 0.0)
    assert shaper.duration < p.time_bounds_s[1]  # and a ZVD (Singer & Seering 1990) at the lowest mode
    q = build_problem(LAB, "zvd", fill_m=0.05, max_duration_s=0.8)
    assert q.time_bounds_s[1] == pytest.approx(0.8)
    z = build_problem(LAB, "zv", fill_m=0.04)  # ZV keeps the thesis §4.3 window (0.2 s .. T_s,u)
    assert z.time_bounds_s == (0.2, pytest.approx(z.unshaped_settling_time_s))


def test_issue_13_degenerate_zvd_is_detected_and_rejected():
    """The 5 cm GA "ZVD" of issue 13: 0.963 @ 0, 0.008 @ 0.34, 0.029 @ 1.98 s."""
    p = build_problem(LAB, "zvd", fill_m=0.05, time_bounds_s=(0.01, 2.5))
    bad = p.encode([0.963, 0.008, 0.029], [0.0, 0.34, 1.98])
    thesis = p.encode([0.2, 0.19, 0.61], [0.0, 1.02, 1.22])  # thesis appendix C ZVD
    ev = p.evaluate(np.vstack([bad, thesis]))
    assert ev.metrics["degenerate"].tolist() == [True, False]
    assert not ev.feasible[0] and ev.terms["constraint_penalty"][1][0] > 0.0
    assert ev.objective[0] > ev.objective[1]
    text = describe_degenerate([0.963, 0.008, 0.029], [0.0, 0.34, 1.98], p.lowest_period_s)
    assert text.startswith("degenerate design: 96 % of the move in one impulse")


def test_a_design_that_ends_degenerate_says_so(capsys):
    """Bounds that admit only near-steps with a late tail: the design says so, text and JSON, exit 1."""
    args = ["design", "custom", "--impulses", "3", "--amp-bounds", "0.92:1", "--time-bounds", "1:2",
            "--pop", "8", "--generations", "2", "--fill", "0.04"]
    assert main(args) == 1
    out = capsys.readouterr()
    assert "degenerate design" in out.out and "degenerate design" in out.err
    assert main([*args, "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["degenerate"] is True and d["degenerate_reason"].startswith("degenerate design")
    assert d["feasible"] is False


@settings(max_examples=60, deadline=None)
@given(
    a=st.lists(st.floats(0.0, 1.0), min_size=2, max_size=5).filter(lambda v: sum(v) > 0.1),
    gaps=st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4),
    f=st.floats(0.5, 5.0),
)
def test_degenerate_shapers_cannot_cancel_vibration(a, gaps, f):
    """A flagged train leaves V ≥ 2 A_max − 1 ≥ 0.8 at every frequency (eq. 1-5, ζ = 0)."""
    amps = np.array(a) / np.sum(a)
    times = np.concatenate([[0.0], np.cumsum(gaps)[: amps.size - 1]])
    flagged = bool(degenerate_mask(amps[None, :], times[None, :], 1.0 / f)[0])
    if flagged:
        bound = 2.0 * amps.max() - 1.0
        assert bound >= 2 * DOMINANT_SHARE - 1 - 1e-12
        keep = amps > 0
        v = residual_vibration(Shaper(amps[keep], times[keep]), np.linspace(0.1, 10.0, 60))
        assert np.all(v >= bound - 1e-9)
    if amps.max() < DOMINANT_SHARE:
        assert not flagged
    # time shifts do not change the verdict
    assert bool(degenerate_mask(amps[None, :], times[None, :] + 0.7, 1.0 / f)[0]) == flagged


def test_bands_need_seven_fills():
    with pytest.raises(SloshshaperError, match="band_points=3 must be a whole number >= 7"):
        build_problem(LAB, "zvd", fill_m=0.04, fill_range_m=(0.03, 0.05), band_points=3)


def test_belt_servo_designed_zvd_beats_the_closed_form_over_the_band(capsys):
    """Issue 13: `design zvd --preset belt-servo --fill-range 0.08:0.12` (no other flag) gives a
    worst residual over the band no larger than the closed-form ZVD's (Singer & Seering 1990, at
    the first mode's frequency and damping of the rig's own 0.12 m fill) and adds at most one
    period of the first mode to the move. "The first mode" is the one the closed-form ZVD is
    tuned to, the rig's at 0.12 m (0.672 s): the shortest first-mode period over the band, so
    the strictest reading (the band's lowest fill, 0.08 m, has 0.749 s)."""
    assert _engine_has_servo(), "the engine simulates belt-servo's DC motor, not its servo axis"
    rig = preset("belt-servo")
    move = rig.command.profile()
    assert main(["design", "zvd", "--preset", "belt-servo", "--fill-range", "0.08:0.12", "--json"]) in (0, 1)
    d = json.loads(capsys.readouterr().out)
    designed = Shaper(d["shaper"]["amplitudes"], d["shaper"]["times"])
    modes = rig.modes()
    f1, z1 = float(modes.frequencies_hz[0]), float(modes.damping_ratios[0])
    closed = zvd(f1, z1)  # Singer & Seering 1990 at the first mode of the 0.12 m fill
    fills = np.linspace(0.08, 0.12, 9)  # not the design's 11 band fills: a check between them
    dur = d["design_move"]["duration_s"]

    def residuals(shaper):
        return np.array([simulate(rig.with_fill(float(h)), shaper, command=move, duration_s=dur)
                         .residual_slosh_m for h in fills])

    r_design, r_closed = residuals(designed), residuals(closed)
    un = simulate(rig, command=move, duration_s=dur)
    period = 1.0 / f1
    added = shape_profile(move, designed, 1.0 / rig.command.time_resolution_s).added_move_time_s
    print(f"belt-servo unshaped {un.residual_slosh_m * 1e3:.3f} mm; worst over 0.08..0.12 m (9 fills): "
          f"designed {r_design.max() * 1e3:.3f} mm, closed-form ZVD {r_closed.max() * 1e3:.3f} mm; added "
          f"{d['design_move']['added_time_s']:.3f} s, first-mode period at 0.12 m {period:.4f} s")
    assert r_closed.max() > 0.5 * r_closed.min()  # the reference is not degenerate (both read)
    assert r_design.max() <= r_closed.max()
    assert d["design_move"]["added_time_s"] <= period
    assert added <= period and added == pytest.approx(d["design_move"]["added_time_s"], abs=1e-9)
    assert d["design_move"]["max_duration_s"] == pytest.approx(period, rel=1e-9)  # the default rule
    assert d["design_move"]["max_duration_rule"] == "1 period of the first mode at the design fill 0.12 m"
    assert not d["degenerate"]


def test_default_max_duration_of_a_profile_move_is_one_period_at_the_design_fill():
    """On a profile move the shaper's length is the time it adds: by default at most the first
    mode's period at the design fill (a closed-form ZVD's length), whatever the band's lowest mode."""
    belt = preset("belt-servo")
    p = build_problem(belt, "zvd", fill_range_m=(0.08, 0.12), band_points=7)
    period = 1.0 / float(belt.modes().frequencies_hz[0])
    assert p.time_bounds_s[1] == pytest.approx(period, rel=1e-9)
    assert p.lowest_period_s == pytest.approx(1.0 / float(belt.with_fill(0.08).modes().frequencies_hz[0]))
    assert p.lowest_period_s > 1.1 * period  # the band's lowest mode would have allowed more
    # times that round up past the bound (0.6718 s -> 0.68 s on the 0.01 s grid) stay inside it
    _amps, times, _ = p.decode(np.array([[0.3, 0.5, p.time_bounds_s[1], p.time_bounds_s[1]]]))
    assert times.max() <= p.time_bounds_s[1] and times.max() == pytest.approx(0.67)
    q = build_problem(belt, "zvd", fill_m=0.1, fill_range_m=(0.08, 0.12), band_points=7)
    assert q.time_bounds_s[1] == pytest.approx(1.0 / float(belt.with_fill(0.1).modes().frequencies_hz[0]))
    s = build_problem(belt, "zvd", fill_range_m=(0.08, 0.12), band_points=7, max_duration_s=1.0)
    assert s.time_bounds_s[1] == 1.0 and s.max_duration_rule == "given (max_duration_s)"
