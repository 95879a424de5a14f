"""TOML rig files: round trip, and one clear message naming the key for every kind of bad file."""

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.io.config import load_rig, rig_from_toml, rig_to_dict, rig_to_toml, save_rig
from sloshshaper.rig import preset

TOML = rig_to_toml(preset("thesis-lab"))


def test_round_trip_preset(tmp_path):
    p = save_rig(tmp_path / "rig.toml", preset("thesis-lab"))
    assert load_rig(p) == preset("thesis-lab")


def test_round_trip_optional_fields_and_inf():
    r = (
        preset("thesis-lab")
        .with_friction(mu_static=0.015)
        .with_controller(sample_period_s=0.001, saturation_v=math.inf)
        .with_liquid(damping_ratio=0.02, max_modes=3, model="analytic", mesh=(10, 8))
    )
    text = rig_to_toml(r)
    assert "saturation_v    = inf" in text
    assert rig_from_toml(text) == r
    assert rig_to_dict(r, json_safe=True)["controller"]["saturation_v"] == "inf"


@given(
    kp=st.floats(1.0, 200.0), fill=st.floats(0.005, 0.079), mu=st.floats(0.0, 0.2),
    dist=st.floats(-2.0, 2.0).filter(lambda d: abs(d) > 1e-3), mass=st.floats(0.1, 10.0),
)
@settings(max_examples=40, deadline=None)
def test_round_trip_property(kp, fill, mu, dist, mass):
    import dataclasses

    r = preset("thesis-lab").with_controller(kp_v_per_m=kp).with_fill(fill).with_friction(mu=mu)
    r = r.with_command(distance_m=dist)
    r = dataclasses.replace(r, cart=dataclasses.replace(r.cart, mass_kg=mass))
    assert rig_from_toml(rig_to_toml(r)) == r


def _edit(old: str, new: str) -> str:
    assert old in TOML
    return TOML.replace(old, new)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (_edit("kp_v_per_m      = 25.0", 'kp_v_per_m = "25"'), r"\[controller\] kp_v_per_m must be a"),
        (_edit("mass_kg = 0.815", "mass_kg = true"), r"\[cart\] mass_kg must be a number"),
        (_edit("mass_kg = 0.815", "mass_kg = 0.815\nmass_lb = 2"), r"\[cart\] unknown key\(s\) \['mass_lb"),
        (_edit("[command]", "[commands]"), r"unknown table"),
        (_edit("rm_ohm          = 2.6", ""), r"\[motor\] missing key rm_ohm"),
        (_edit("mesh             = [20, 20]", "mesh = [20]"), r"\[liquid\] mesh must be two whole numbers"),
        (_edit('model            = "fe"', "model = 3"), r"\[liquid\] model must be a string"),
        (_edit('model            = "fe"', 'model = "cfd"'), r"\[liquid\] liquid.model must be one of"),
        (_edit("fill_m            = 0.04", "fill_m = 0.09"),
         r"\[tank\] fill_m must be below the wall height"),
        (_edit("mu                     = 0.01", "mu = -0.01"), r"\[friction\] friction.mu must be >= 0"),
        (_edit("[cart]\nmass_kg = 0.815      # cart mass without liquid, kg\n", ""), r"missing table"),
        ("name = = 1", "invalid TOML"),
        (_edit('name = "thesis-lab"', "name = 3"), "name must be a string"),
        (_edit("frequency_scale  = 1.0", "frequency_scale = 0"),
         r"\[liquid\] liquid.frequency_scale must be > 0"),
        (_edit("frequency_scale  = 1.0", 'frequency_scale = "1"'),
         r"\[liquid\] frequency_scale must be a number"),
    ],
)
def test_bad_files_name_the_key(tmp_path, text, needle):
    p = tmp_path / "rig.toml"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(SloshshaperError, match=needle) as exc:
        load_rig(p)
    assert str(p) in str(exc.value)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize(
    ("old", "new", "unit"),
    [("length", "length_m", "m"), ("width", "width_m", "m"), ("wall_height", "wall_height_m", "m"),
     ("fill", "fill_m", "m"), ("density", "density_kg_per_m3", "kg/m³")],
)
def test_former_tank_keys_name_the_new_one(tmp_path, old, new, unit):
    """A rig file from before the tank keys carried their unit: one line naming the new key."""
    line = next(ln for ln in TOML.splitlines() if ln.startswith(new + " "))
    p = tmp_path / "old.toml"
    p.write_text(TOML.replace(line, line.replace(new, old, 1)), encoding="utf-8")
    with pytest.raises(SloshshaperError) as exc:
        load_rig(p)
    assert str(exc.value) == f"{p}: [tank] key {old!r} was renamed {new!r} ({unit})"


def test_rig_to_dict_keys():
    """The TOML layout carries the new keys; the JSON form (json_safe) the former ones."""
    r = preset("thesis-lab")
    new_keys = {"length_m", "width_m", "wall_height_m", "fill_m", "density_kg_per_m3"}
    assert set(rig_to_dict(r)["tank"]) == new_keys
    assert rig_to_dict(r, json_safe=True)["tank"] == r.to_dict()["tank"] == {
        "length": 0.1, "width": 0.1, "wall_height": 0.08, "fill": 0.04, "density": 1000.0}


def test_missing_file(tmp_path):
    with pytest.raises(SloshshaperError, match="does not exist"):
        load_rig(tmp_path / "nope.toml")


def test_optional_keys_may_be_left_out():
    r = rig_from_toml(TOML)
    assert r.friction.mu_static is None and r.controller.sample_period_s is None
    assert r.liquid.damping_ratio is None and r.liquid.max_modes is None


def test_cli_rig_show_and_config(tmp_path, capsys):
    import json

    from sloshshaper.cli import main

    assert main(["rig", "show", "--preset", "thesis-lab"]) == 0
    text = capsys.readouterr().out
    assert rig_from_toml(text) == preset("thesis-lab")
    p = tmp_path / "r.toml"
    p.write_text(text.replace("fill_m            = 0.04", "fill_m            = 0.03"), encoding="utf-8")
    assert main(["rig", "show", "--config", str(p), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    # the JSON keeps the keys it always had (FORMER_NAMES), the TOML file the unit-suffixed ones
    assert d["tank"]["fill"] == 0.03 and d["derived"]["liquid_mass_kg"] == pytest.approx(0.3)
    assert set(d["tank"]) == {"length", "width", "wall_height", "fill", "density"}
    assert main(["rig", "show", "--fill", "0.02"]) == 0
    assert rig_from_toml(capsys.readouterr().out).tank.fill_m == 0.02
    assert main(["rig", "list", "--json"]) == 0
    assert "thesis-lab" in json.loads(capsys.readouterr().out)["presets"]
    p.write_text(text.replace("t2 ", "t3 "), encoding="utf-8")
    assert main(["rig", "show", "--config", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "t3" in err
    assert main(["rig", "show", "--preset", "nope"]) == 2
    assert main(["rig"]) == 2


def test_frequency_scale_key(tmp_path, capsys):
    """`rig show` → edit [liquid] frequency_scale → load_rig: the rig carries the edited value."""
    from sloshshaper.cli import main

    assert main(["rig", "show", "--preset", "thesis-lab"]) == 0
    text = capsys.readouterr().out
    line = next(ln for ln in text.splitlines() if ln.startswith("frequency_scale"))
    assert line.startswith("frequency_scale  = 1.0 ")  # written like every key that is set
    comment = ("multiplier on the model's slosh frequencies, from `sloshshaper fit` "
               "(1 = the model as computed)")
    assert line.endswith("# " + comment)
    p = tmp_path / "tuned.toml"
    p.write_text(text.replace("frequency_scale  = 1.0", "frequency_scale  = 0.985"), encoding="utf-8")
    r = load_rig(p)
    assert r.liquid.frequency_scale == 0.985
    assert r == preset("thesis-lab").with_liquid(frequency_scale=0.985)
    assert rig_from_toml(rig_to_toml(r)) == r
    assert main(["rig", "show", "--config", str(p), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["liquid"]["frequency_scale"] == 0.985
    # a file from before the key existed still loads, as the model computed (s = 1)
    old = "\n".join(ln for ln in text.splitlines() if not ln.startswith("frequency_scale"))
    assert rig_from_toml(old) == preset("thesis-lab")


@pytest.mark.parametrize("value", ["0", "-0.5", "0.0", '"fast"', "true", "nan", "inf", "[1.0]"])
@pytest.mark.parametrize("command", [["rig", "show"], ["simulate", "--duration", "1"]])
def test_bad_frequency_scale_is_one_line_and_exit_2(tmp_path, capsys, value, command):
    from sloshshaper.cli import main

    p = tmp_path / "bad.toml"
    p.write_text(_edit("frequency_scale  = 1.0", f"frequency_scale  = {value}"), encoding="utf-8")
    assert main([*command, "--config", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "[liquid]" in err and "frequency_scale" in err and str(p) in err
