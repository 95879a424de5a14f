"""--axis, --profile, --settle-tolerance and --duration on the commands; check_move in the library."""

import argparse
import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _clicheck import refused
from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.cli._args import (
    AXIS_KEYS,
    add_axis_argument,
    add_move_arguments,
    apply_axis_and_move,
    parse_axis,
)
from sloshshaper.io.config import rig_from_toml
from sloshshaper.rig import DcMotorAxis, IdealAxis, ServoAxis, check_move, preset
from sloshshaper.shapers import SCurveProfile, TrapezoidProfile


def _args(*argv: str) -> argparse.Namespace:
    p = argparse.ArgumentParser()
    add_axis_argument(p)
    add_move_arguments(p)
    p.add_argument("--distance")
    return p.parse_args(list(argv))


# ------------------------------------------------------------------------------------- parse_axis


def test_short_and_full_keys_give_the_same_axis():
    short = parse_axis(
        "servo:kv=30,bw=40,a_max=5,v_max=1.5,mass=4,zeta=0.8,vff=off,aff=on,b=2,fc=1,v_stick=0.01"
    )
    full = parse_axis(
        "servo:kv_per_s=30,velocity_bandwidth_hz=40,max_acceleration_m_per_s2=5,max_velocity_m_per_s=1.5,"
        "moving_mass_kg=4,velocity_damping=0.8,velocity_feedforward=false,acceleration_feedforward=true,"
        "viscous_n_s_per_m=2,coulomb_n=1,stick_velocity_m_per_s=0.01"
    )
    assert short == full == ServoAxis(30, 40, 0.8, False, True, 5, 1.5, 4, 2, 1, 0.01)
    assert set(AXIS_KEYS.values()) == {f for f in ServoAxis.__dataclass_fields__}


def test_keys_not_given_keep_the_rigs_servo_values_or_the_defaults():
    mine = ServoAxis(kv_per_s=50.0, moving_mass_kg=9.0)
    kept = ServoAxis(kv_per_s=50.0, moving_mass_kg=9.0, velocity_bandwidth_hz=80.0)
    assert parse_axis("servo:bw=80", mine) == kept
    assert parse_axis("servo:bw=80", DcMotorAxis()) == ServoAxis(velocity_bandwidth_hz=80.0)
    assert parse_axis("servo") == ServoAxis()
    assert parse_axis("ideal") == IdealAxis() and parse_axis("DC-Motor") == DcMotorAxis()


@pytest.mark.parametrize(("text", "needle"), [
    ("stepper", "unknown axis model 'stepper'; accepted: dc-motor, servo, ideal"),
    ("", "unknown axis model ''"),
    ("servo:kp=3", "unknown key 'kp'"),
    ("servo:kv", "expected key=value, got 'kv'"),
    ("servo:kv=1,kv_per_s=2", "kv_per_s given twice"),
    ("servo:kv=abc", "--axis servo: kv must be a number"),
    ("servo:kv=nan", "--axis servo: kv must be finite"),
    ("servo:vff=maybe", "vff must be on or off"),
    ("ideal:kv=3", "--axis ideal takes no keys"),
    ("dc-motor:kp=25", "--axis dc-motor takes no keys"),
    *[(f"servo:{k}=0", f"axis.{f} must be > 0")
      for k, f in AXIS_KEYS.items()
      if not f.endswith("feedforward") and f not in ("viscous_n_s_per_m", "coulomb_n")],
    *[(f"servo:{k}=-1", f"axis.{f} must be")
      for k, f in AXIS_KEYS.items() if not f.endswith("feedforward")],
])
def test_bad_axis_text_is_refused_naming_the_key(text, needle):
    with pytest.raises(SloshshaperError, match=None) as exc:
        parse_axis(text)
    assert needle in str(exc.value) and "\n" not in str(exc.value)


# ------------------------------------------------------------------------------------- check_move


def test_check_move_names_both_numbers():
    rig = preset("belt-servo")  # a_max 5 m/s², v_max 1.5 m/s (issue 13's typical drive)
    with pytest.raises(SloshshaperError) as exc:
        check_move(rig, TrapezoidProfile(1.2, 1.0, 6.0))
    assert str(exc.value) == "the profile asks 6 m/s² but axis.max_acceleration_m_per_s2 is 5 m/s²"
    with pytest.raises(SloshshaperError) as exc:
        check_move(rig, SCurveProfile(1.2, 2.0, 4.0, 40.0))
    assert str(exc.value) == "the profile asks 2 m/s but axis.max_velocity_m_per_s is 1.5 m/s"
    check_move(rig, None)  # a step asks no particular velocity or acceleration
    check_move(rig.with_axis(IdealAxis()), TrapezoidProfile(1.2, 100.0, 600.0))


@given(
    d=st.floats(0.01, 5.0), v=st.floats(0.01, 3.0), a=st.floats(0.01, 20.0),
    v_max=st.floats(0.01, 3.0), a_max=st.floats(0.01, 20.0),
)
@settings(max_examples=60, deadline=None)
def test_check_move_refuses_exactly_the_profiles_above_the_limits(d, v, a, v_max, a_max):
    axis = ServoAxis(max_velocity_m_per_s=v_max, max_acceleration_m_per_s2=a_max)
    rig = preset("belt-servo").with_axis(axis)
    prof = TrapezoidProfile(d, v, a)
    over = prof.peak_acceleration_m_s2 > a_max * (1 + 1e-9) or prof.peak_velocity_m_s > v_max * (1 + 1e-9)
    try:
        check_move(rig, prof)
        refused = False
    except SloshshaperError:
        refused = True
    assert refused == over


def test_a_profile_that_cannot_reach_its_distance_within_a_day_is_refused():
    with pytest.raises(SloshshaperError, match="longer than the longest horizon"):
        check_move(preset("thesis-lab"), TrapezoidProfile(1.0, 1e-300, 1.0))


# -------------------------------------------------------------------------------- apply_axis_and_move


def test_the_rigs_own_move_is_the_default():
    rig, prof = apply_axis_and_move(preset("belt-servo"), _args())
    assert rig == preset("belt-servo")
    assert isinstance(prof, TrapezoidProfile)
    assert (prof.distance_m, prof.v_max_m_s, prof.a_max_m_s2) == (1.2, 1.0, 4.0)
    rig, prof = apply_axis_and_move(preset("thesis-lab"), _args())
    assert prof is None and rig == preset("thesis-lab")


def test_flags_change_the_rig():
    rig, prof = apply_axis_and_move(
        preset("thesis-lab"),
        _args("--axis", "servo:a_max=8", "--profile", "scurve:distance=0.5,v=0.4,a=3,j=30",
              "--settle-tolerance", "0.002", "--duration", "7"),
    )
    assert rig.axis == ServoAxis(max_acceleration_m_per_s2=8.0)
    c = rig.command
    assert (c.move, c.distance_m, c.velocity_m_per_s, c.acceleration_m_per_s2, c.jerk_m_per_s3) == (
        "scurve", 0.5, 0.4, 3.0, 30.0)
    assert (c.settle_tolerance_m, c.settle_fraction, c.duration_s) == (0.002, None, 7.0)
    assert isinstance(prof, SCurveProfile) and prof.peak_velocity_m_s == 0.4
    rig, prof = apply_axis_and_move(preset("belt-servo"), _args("--distance", "0.6"))
    assert prof.distance_m == 0.6 == rig.command.distance_m


def test_the_axis_limit_is_checked_against_the_rigs_own_move():
    with pytest.raises(SloshshaperError, match=r"asks 4 m/s² but axis\.max_acceleration_m_per_s2 is 3 m/s²"):
        apply_axis_and_move(preset("belt-servo"), _args("--axis", "servo:a_max=3"))


# ------------------------------------------------------------------------------------- commands


@pytest.mark.parametrize(("argv", "words"), [
    (["simulate", "--preset", "belt-servo", "--profile", "trapezoid:distance=1.2,v=1,a=6"],
     ["the profile asks 6 m/s² but axis.max_acceleration_m_per_s2 is 5 m/s²"]),
    (["simulate", "--preset", "belt-servo", "--profile", "trapezoid:distance=1.2,v=2,a=4"],
     ["2 m/s", "axis.max_velocity_m_per_s is 1.5 m/s"]),
    (["simulate", "--axis", "servo:a_max=2", "--profile", "trapezoid:distance=0.6,v=0.5,a=3"],
     ["3 m/s²", "axis.max_acceleration_m_per_s2 is 2 m/s²"]),
    (["simulate", "--axis", "servo:kv=0"], ["--axis", "axis.kv_per_s must be > 0"]),
    (["simulate", "--axis", "servo:bw=-40"], ["axis.velocity_bandwidth_hz must be > 0"]),
    (["simulate", "--axis", "servo:a_max=0"], ["axis.max_acceleration_m_per_s2 must be > 0"]),
    (["simulate", "--axis", "servo:v_max=-1"], ["axis.max_velocity_m_per_s must be > 0"]),
    (["simulate", "--axis", "linear-motor"], ["unknown axis model 'linear-motor'"]),
    (["simulate", "--axis", "servo:gain=3"], ["unknown key 'gain'"]),
    (["simulate", "--settle-tolerance", "0"], ["--settle-tolerance must be > 0"]),
    (["simulate", "--settle-tolerance=-1e-3"], ["--settle-tolerance must be > 0"]),
    (["simulate", "--settle-tolerance", "nan"], ["--settle-tolerance must be finite"]),
    (["simulate", "--duration", "0"], ["--duration must be > 0"]),
    (["simulate", "--duration", "0.5", "--shaper", "zv", "--freq", "0.3", "--zeta", "0"],
     ["--duration 0.5 s", "1.67 s"]),
    (["simulate", "--profile", "trapezoid:distance=1,v=1e-300,a=1"], ["longer than the longest horizon"]),
    (["simulate", "--profile", "scurve:distance=1,v=1,a=1e-300,j=1"], ["longer than the longest horizon"]),
    (["simulate", "--profile", "trapezoid:distance=1,v=0,a=1"], ["v_max_m_s must be > 0"]),
    (["simulate", "--profile", "trapezoid:distance=0,v=1,a=1"], ["distance"]),
    (["rig", "show", "--axis", "servo:mass=0"], ["axis.moving_mass_kg must be > 0"]),
    (["report", "--axis", "servo:kv=-1", "--out", "never"], ["axis.kv_per_s must be > 0"]),
    (["report", "--profile", "csv:move.csv", "--out", "never"], ["report --profile takes a trapezoid"]),
    (["report", "--preset", "belt-servo", "--axis", "servo:v_max=0.5", "--out", "never"],
     ["axis.max_velocity_m_per_s is 0.5 m/s"]),
    (["fit", "x.csv", "--preset", "belt-servo"],
     ["this rig's axis is 'servo'", "--params damping,freq_scale"]),
])
def test_bad_axis_and_move_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    refused(capsys, argv, *words)
    assert not (tmp_path / "never").exists()


def test_simulate_prints_the_axis_and_the_definitions(capsys):
    assert main(["simulate", "--settle-tolerance", "0.005"]) == 0
    out = capsys.readouterr().out
    assert "axis            dc-motor (thesis): Kp 25 V/m" in out
    defs = out.split("definitions\n", 1)[1]
    assert "5 mm" in defs
    assert main(["simulate", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["axis"] == {"model": "dc-motor"}
    assert "2 %" in d["definitions"]["settled"]  # thesis-lab keeps the thesis rule
    assert d["residual_slosh_m"] == pytest.approx(3.70e-3, abs=0.005e-3)  # thesis §4.2: 3.70 mm unshaped


def test_simulate_json_names_the_rigs_own_profile(capsys):
    assert main(["simulate", "--preset", "thesis-lab", "--distance", "0.4", "--profile",
                 "trapezoid:distance=0.4,v=0.5,a=2", "--json"]) in (0, 1)
    d = json.loads(capsys.readouterr().out)
    assert d["profile"]["spec"] == "trapezoid:distance=0.4,v=0.5,a=2" and d["profile"]["distance_m"] == 0.4


@pytest.mark.parametrize("name", ["belt-servo", "gantry-ideal", "thesis-lab"])
def test_rig_show_prints_a_working_file(capsys, tmp_path, name):
    assert main(["rig", "show", "--preset", name]) == 0
    text = capsys.readouterr().out
    assert rig_from_toml(text) == preset(name)
    (tmp_path / "r.toml").write_text(text, encoding="utf-8")
    assert main(["rig", "show", "--config", str(tmp_path / "r.toml"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["axis"]["model"] == preset(name).axis.model
    assert ("c1_n_per_v" in d["derived"]) == (name == "thesis-lab")


def test_rig_show_axis_writes_a_servo_file(capsys):
    assert main(["rig", "show", "--axis", "servo:kv=50,mass=2"]) == 0
    back = rig_from_toml(capsys.readouterr().out)
    assert back.axis == ServoAxis(kv_per_s=50.0, moving_mass_kg=2.0)
    assert back.tank == preset("thesis-lab").tank


def test_axis_help_documents_the_short_keys(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for key in AXIS_KEYS:
        assert f"{key} (" in text
    assert "--settle-tolerance" in text and "automatic" in text


def test_a_setpoint_table_faster_than_the_servo_is_refused(capsys, tmp_path):
    from sloshshaper.shapers import SampledProfile

    # rows 0 → 1.0 m in 0.5 s: 2 m/s between them, above belt-servo's 1.5 m/s
    with pytest.raises(SloshshaperError, match=r"asks 2 m/s but axis\.max_velocity_m_per_s is 1\.5 m/s"):
        check_move(preset("belt-servo"), SampledProfile([0.0, 0.5, 1.5], [0.0, 1.0, 1.2]))
    check_move(preset("belt-servo"), SampledProfile([0.0, 1.0, 2.0], [0.0, 1.0, 1.2]))
    csv = tmp_path / "fast.csv"
    csv.write_text("time_s,setpoint_m\n0,0\n0.5,1.0\n1.5,1.2\n", encoding="utf-8")
    err = refused(capsys, ["simulate", "--preset", "belt-servo", "--profile", f"csv:{csv}"], "1.5 m/s")
    assert err.startswith(f"sloshshaper simulate: error: --profile csv:{csv}: the profile asks 2 m/s")


def test_the_library_refuses_the_move_before_any_work(monkeypatch):
    """simulate() checks the move against the axis before it computes the modes."""
    from sloshshaper.rig import Rig
    from sloshshaper.simulate import simulate

    def no_work(self):
        raise AssertionError("the modes were computed before the move was checked")

    monkeypatch.setattr(Rig, "modes", no_work)
    with pytest.raises(SloshshaperError, match=r"asks 6 m/s² but axis\.max_acceleration_m_per_s2 is 5 m/s²"):
        simulate(preset("belt-servo"), command=TrapezoidProfile(1.2, 1.0, 6.0))
    rig = preset("belt-servo").with_command(acceleration_m_per_s2=7.0)  # the rig's own move
    with pytest.raises(SloshshaperError, match=r"asks 7 m/s²"):
        simulate(rig)


@given(
    kv=st.floats(0.01, 1e4), bw=st.floats(0.01, 1e4), zeta=st.floats(0.01, 10.0), vff=st.booleans(),
    aff=st.booleans(), a_max=st.floats(1e-3, 1e5), v_max=st.floats(1e-3, 1e3), mass=st.floats(1e-3, 1e6),
    b=st.floats(0.0, 1e9), fc=st.floats(0.0, 1e9), stick=st.floats(1e-6, 1.0), short=st.booleans(),
)
@settings(max_examples=60, deadline=None)
def test_parse_axis_reads_back_any_servo(kv, bw, zeta, vff, aff, a_max, v_max, mass, b, fc, stick, short):
    """Any valid ServoAxis written as --axis text (short keys or field names) parses to itself."""
    axis = ServoAxis(kv, bw, zeta, vff, aff, a_max, v_max, mass, b, fc, stick)
    names = {f: k for k, f in AXIS_KEYS.items()} if short else {f: f for f in AXIS_KEYS.values()}

    def word(v):
        return ("on" if v else "off") if isinstance(v, bool) else repr(v)

    text = "servo:" + ",".join(f"{names[f]}={word(getattr(axis, f))}" for f in AXIS_KEYS.values())
    assert parse_axis(text, DcMotorAxis()) == axis


def test_report_carries_the_axis_and_move_flags_into_its_rig():
    from sloshshaper.cli import build_parser
    from sloshshaper.cli.report import _load_rig

    argv = ["report", "--preset", "belt-servo", "--axis", "servo:kv=40", "--profile",
            "scurve:distance=1,v=1,a=4,j=40", "--settle-tolerance", "0.002"]
    rig, source = _load_rig(build_parser("report").parse_args(argv))
    assert source == "preset belt-servo with " + " ".join(argv[3:])
    assert rig.axis == ServoAxis(kv_per_s=40.0)
    c = rig.command
    assert (c.move, c.distance_m, c.jerk_m_per_s3, c.settle_tolerance_m) == ("scurve", 1.0, 40.0, 0.002)
    with pytest.raises(SystemExit):  # the report's horizons are its settings': no --duration
        build_parser("report").parse_args(["report", "--duration", "3"])


def test_rig_show_writes_the_move_flags_into_the_file(capsys):
    argv = ["rig", "show", "--axis", "servo", "--profile", "trapezoid:distance=0.8,v=1,a=3",
            "--settle-tolerance", "0.0005", "--duration", "5"]
    assert main(argv) == 0
    back = rig_from_toml(capsys.readouterr().out)
    c = back.command
    assert back.axis == ServoAxis()
    assert (c.move, c.distance_m, c.velocity_m_per_s, c.acceleration_m_per_s2) == ("trapezoid", 0.8, 1.0, 3.0)
    assert (c.settle_tolerance_m, c.settle_fraction, c.duration_s) == (0.0005, None, 5.0)
    refused(capsys, ["rig", "show", "--profile", "csv:move.csv"], "rig show --profile takes a trapezoid")
    refused(capsys, ["rig", "show", "--preset", "belt-servo", "--axis", "servo:a_max=2"],
             "the rig's move: the profile asks 4 m/s² but axis.max_acceleration_m_per_s2 is 2 m/s²")
