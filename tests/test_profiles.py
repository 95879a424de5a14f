"""Motion profiles: kinematics honour their limits, CSV setpoints, shaping never raises peaks."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sloshshaper._errors import SloshshaperError
from sloshshaper.shapers.profiles import (
    SampledProfile,
    SCurveProfile,
    TrapezoidProfile,
    parse_profile_spec,
    peak_acceleration,
    peak_velocity,
    read_profile_csv,
    shape_profile,
)
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import StreamingShaper


def check_kinematics(p, dist, v, a, j=None):
    """Continuity, limits and end state by dense evaluation and numerical differentiation."""
    t = np.linspace(0.0, p.duration_s, 40001)
    x, vel, acc = p.position(t), p.velocity(t), p.acceleration(t)
    assert x[0] == pytest.approx(p.start_m, abs=1e-15)
    assert x[-1] == pytest.approx(p.start_m + dist, abs=1e-12)
    assert p.position(np.array([p.duration_s + 1.0]))[0] == pytest.approx(p.start_m + dist, abs=1e-15)
    assert np.max(np.abs(vel)) <= v * (1 + 1e-12)
    assert np.max(np.abs(acc)) <= a * (1 + 1e-12)
    assert abs(vel[0]) < 1e-12 and abs(vel[-1]) < 1e-9
    dt = t[1] - t[0]
    # velocity is the derivative of position (central differences, O(dt²))
    np.testing.assert_allclose(np.gradient(x, dt)[1:-1], vel[1:-1], atol=a * dt * 2)
    if j is not None:
        assert np.max(np.abs(np.gradient(acc, dt))) <= j * (1 + 1e-6)
        assert abs(acc[-1]) < 1e-9 and abs(acc[0]) < 1e-12
    # monotone move in the direction of the distance
    assert np.all(np.sign(dist) * np.diff(x) >= -1e-15)


@pytest.mark.parametrize("dist", [0.6, -0.6, 0.05, 1e-4])
def test_trapezoid(dist):
    v, a = 0.5, 2.0
    p = TrapezoidProfile(dist, v, a, start_m=0.1)
    check_kinematics(p, dist, v, a)
    vp = min(v, math.sqrt(abs(dist) * a))  # Biagiotti & Melchiorri 2008 eq. 3.9
    assert p.peak_velocity_m_s == pytest.approx(vp)
    assert p.duration_s == pytest.approx(abs(dist) / vp + vp / a)


@pytest.mark.parametrize(
    "dist,v,a,j",
    [(0.6, 0.5, 2.0, 20.0), (-0.6, 0.5, 2.0, 20.0), (0.6, 0.5, 2.0, 5.0), (0.05, 0.5, 2.0, 20.0),
     (0.01, 0.5, 2.0, 20.0), (2.0, 0.3, 5.0, 10.0)],
)
def test_scurve(dist, v, a, j):
    p = SCurveProfile(dist, v, a, j)
    check_kinematics(p, dist, v, a, j)
    # whichever limit binds is reached
    t = np.linspace(0, p.duration_s, 40001)
    reached_v = np.max(np.abs(p.velocity(t))) >= v * (1 - 1e-6)
    reached_a = np.max(np.abs(p.acceleration(t))) >= a * (1 - 1e-6)
    short = abs(dist) < v * (v / a + a / j) if v * j >= a * a else abs(dist) < 2 * v * math.sqrt(v / j)
    assert reached_v or short
    assert reached_a or v * j < a * a or short


def test_scurve_duration_closed_form():
    # all limits reached: T = D/v + v/a + a/j (Biagiotti & Melchiorri 2008 §3.4)
    p = SCurveProfile(0.6, 0.5, 2.0, 20.0)
    assert p.duration_s == pytest.approx(0.6 / 0.5 + 0.5 / 2.0 + 2.0 / 20.0)
    assert p.peak_acceleration_m_s2 == 2.0


def test_scurve_tends_to_trapezoid_for_large_jerk():
    s = SCurveProfile(0.6, 0.5, 2.0, 1e6)
    tr = TrapezoidProfile(0.6, 0.5, 2.0)
    t = np.linspace(0, 2, 2001)
    assert np.max(np.abs(s.position(t) - tr.position(t))) < 1e-6
    assert s.duration_s == pytest.approx(tr.duration_s, abs=1e-5)


def test_sample_grid():
    p = TrapezoidProfile(0.6, 0.5, 2.0)
    t, x = p.sample(100.0)
    assert t[0] == 0.0 and t.size == 146 and t[-1] == pytest.approx(1.45)
    assert x[-1] == pytest.approx(0.6, abs=1e-15)
    assert np.all(np.diff(t) == pytest.approx(0.01))
    t2, _ = p.sample(33.0)
    assert t2[-1] >= p.duration_s and t2[-2] < p.duration_s
    # sampled finite-difference peaks stay within the limits (triangular-window averages)
    _, x3 = p.sample(1000.0)
    assert peak_velocity(x3, 1000.0) <= 0.5 * (1 + 1e-9)
    assert peak_acceleration(x3, 1000.0) <= 2.0 * (1 + 1e-6)


def test_parse_spec():
    p = parse_profile_spec("trapezoid:distance=0.6,v=0.5,a=2")
    assert isinstance(p, TrapezoidProfile) and p.distance_m == 0.6 and p.a_max_m_s2 == 2.0
    q = parse_profile_spec("SCurve: distance_m=-0.3, v_max=0.5, a_max=2, j_max=20, start=0.1")
    assert isinstance(q, SCurveProfile) and q.distance_m == -0.3 and q.start_m == 0.1
    assert q.j_max_m_s3 == 20.0


@pytest.mark.parametrize(
    "spec,msg",
    [
        ("trapezoid", "must look like"),
        ("sine:distance=1", "unknown profile kind"),
        ("trapezoid:distance=0.6,v=0.5", "missing a"),
        ("trapezoid:distance=0.6,v=0.5,a=2,j=3", "unknown key 'j'"),
        ("scurve:distance=0.6,v=0.5,a=2,j=x", "j='x' is not a number"),
        ("trapezoid:distance=0.6,v=0.5,v=1,a=2", "given twice"),
        ("trapezoid:distance=0.6,v=-1,a=2", "v_max_m_s must be > 0"),
        ("trapezoid:distance=0,v=1,a=2", "distance_m must be non-zero"),
        ("trapezoid:distance=0.6 v=1", "'0.6 v=1' is not a number"),
        ("trapezoid:distance=0.6,v", "expected key=value"),
        ("csv:", "needs a file path"),
        ("csv:/no/such/file.csv", "cannot read profile CSV"),
    ],
)
def test_parse_spec_errors(spec, msg):
    with pytest.raises(SloshshaperError, match=msg):
        parse_profile_spec(spec)


def test_read_csv(tmp_path):
    f = tmp_path / "move.csv"
    f.write_text("# recorded move\ntime_s;extra;setpoint_m\n1.0;x;0.0\n1.5;y;0.2\n2.0;z;0.3\n\n")
    p = read_profile_csv(f)
    assert isinstance(p, SampledProfile)
    assert p.t_s.tolist() == [0.0, 0.5, 1.0] and p.distance_m == pytest.approx(0.3)
    t, x = p.sample(10.0)
    assert t.size == 11 and x[5] == pytest.approx(0.2) and x[-1] == pytest.approx(0.3)
    assert parse_profile_spec(f"csv:{f}").duration_s == 1.0


@pytest.mark.parametrize(
    "body,msg",
    [
        ("", "is empty"),
        ("t,x\n0,0\n1,1\n", "missing time_s, setpoint_m"),
        ("time_s,setpoint_m\n0,0\n", "at least 2 data rows"),
        ("time_s,setpoint_m\n0,0\n1,abc\n", "line 3 column setpoint_m: not a number"),
        ("time_s,setpoint_m\n0,0\n1,1\n1,2\n", "line 4: time_s must increase"),
        ("time_s,setpoint_m\n0,0\n1\n", "line 3: missing column setpoint_m"),
        ("time_s,setpoint_m\n0,0\n1,nan\n", "not finite"),
    ],
)
def test_read_csv_errors(tmp_path, body, msg):
    f = tmp_path / "bad.csv"
    f.write_text(body)
    with pytest.raises(SloshshaperError, match=msg):
        read_profile_csv(f)


def test_shape_profile_report():
    td = 1 / 2.578
    sh = Shaper([0.25, 0.5, 0.25], [0.0, td / 2, td])  # undamped ZVD (Singer & Seering 1990)
    fs = 500.0
    p = TrapezoidProfile(0.6, 0.5, 2.0)
    sp = shape_profile(p, sh, fs)
    d_max = StreamingShaper(sh, fs).delay_samples
    assert sp.added_move_time_s == pytest.approx(d_max / fs)
    assert sp.move_time_s == pytest.approx(1.45)
    assert sp.shaped_m[-1] == pytest.approx(0.6, abs=1e-12)
    assert sp.shaped_m.size == sp.t_s.size == sp.unshaped_m.size
    # ZVD spreads the 0.25 s acceleration ramp over td = 0.39 s: the peak acceleration drops
    assert sp.shaped_peak_acceleration_m_s2 < 0.8 * sp.peak_acceleration_m_s2
    assert sp.shaped_peak_velocity_m_s == pytest.approx(0.5, rel=1e-9)
    d = sp.to_dict()
    assert set(d) >= {"added_move_time_s", "shaped_peak_velocity_m_s", "shaped_peak_acceleration_m_s2"}
    with pytest.raises(SloshshaperError, match="must be a Profile"):
        shape_profile("trapezoid", sh, fs)


profile_strategy = st.one_of(
    st.builds(
        TrapezoidProfile,
        st.floats(-2.0, 2.0).filter(lambda d: abs(d) > 1e-3),
        st.floats(0.05, 2.0),
        st.floats(0.5, 20.0),
    ),
    st.builds(
        SCurveProfile,
        st.floats(-2.0, 2.0).filter(lambda d: abs(d) > 1e-3),
        st.floats(0.05, 2.0),
        st.floats(0.5, 20.0),
        st.floats(5.0, 500.0),
    ),
)


@given(
    profile_strategy,
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=6),
    st.lists(st.floats(0.01, 0.4), min_size=5, max_size=5),
    st.sampled_from([100.0, 250.0, 1000.0]),
)
@settings(max_examples=80, deadline=None)
def test_nonnegative_shaper_never_increases_peaks(profile, amps, gaps, fs):
    """Δy = Σ A_i Δx[k − d_i] with A_i ≥ 0, Σ A_i = 1: |Δy| ≤ max|Δx| (and for Δ²)."""
    assume(sum(amps) > 0.05)
    a = np.array(amps) / np.sum(amps)
    t = np.r_[0.0, np.cumsum(gaps[: a.size - 1])]
    # the property is about shapers the sample grid can carry: two impulses that round to one
    # sample are refused by round_to_grid (tested in test_streaming), not a counterexample
    assume(np.all(np.diff(np.round(t * fs)) > 0))
    sh = Shaper(a, t)
    sp = shape_profile(profile, sh, fs)
    total = float(np.sum(np.abs(sh.amplitudes)))  # 1 up to Σ-rounding (≤ 1e-9, Shaper SUM_TOL)
    tol = total * (1 + 1e-12)
    assert sp.shaped_peak_velocity_m_s <= sp.peak_velocity_m_s * tol + 1e-12
    assert sp.shaped_peak_acceleration_m_s2 <= sp.peak_acceleration_m_s2 * tol + 1e-9
    assert sp.added_move_time_s <= sp.rounding.delay_s + 1e-9
    if a[-1] > 1e-3 and a[0] > 1e-3:  # the first and last impulse really act
        assert sp.added_move_time_s == pytest.approx(sp.rounding.delay_s, abs=1.5 / fs)


def test_negative_amplitudes_can_raise_peaks():
    """The property needs A_i ≥ 0: a UM-ZV shaper (Singhose 1997 form 1, −1, 1) overshoots."""
    sh = Shaper([1.0, -1.0, 1.0], [0.0, 0.06, 0.12], allow_negative=True)
    # triangular move with 0.06 s ramps: the impulse copies' accelerations add up to 2 a_max
    sp = shape_profile(TrapezoidProfile(2.0 * 0.06**2, 10.0, 2.0), sh, 500.0)
    assert sp.shaped_peak_acceleration_m_s2 > 1.5 * sp.peak_acceleration_m_s2
