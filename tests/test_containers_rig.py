"""Containers on every command: the rig file's [tank] shape, --container, CLI and library alike."""

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.io.config import rig_from_toml, rig_to_toml
from sloshshaper.liquid import Axisymmetric, Cylinder, Prismatic, bottle, container_modes
from sloshshaper.liquid.container_fe import frequencies_against_fill
from sloshshaper.liquid.tank import Tank
from sloshshaper.rig import preset
from sloshshaper.simulate import simulate

BOTTLE_MM = "body_radius_mm=40,body_height_mm=120,shoulder_height_mm=30,neck_radius_mm=12,neck_height_mm=40"
CYL = "cylinder:radius_mm=49,height_mm=150,fill_mm=80"


def _json(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 1), err
    return json.loads(out)


def _toml_with_tank(rig, tank_lines: str, drop_zeta: bool = False) -> str:
    """The rig's file with its [tank] table replaced by ``tank_lines``."""
    text = rig_to_toml(rig)
    head, rest = text.split("[tank]\n", 1)
    _, after = rest.split("\n\n", 1)
    text = head + "[tank]\n" + tank_lines.strip() + "\n\n" + after
    if drop_zeta:
        text = "\n".join(line for line in text.splitlines() if not line.startswith("zeta_k_s")) + "\n"
    return text


# ----------------------------------------------------------------------------- Tank and the rig file
def test_old_rig_file_loads_unchanged_as_rectangular():
    lab = preset("thesis-lab")
    text = rig_to_toml(lab)
    assert "shape =" not in text and "container" not in text  # the file format of a box is unchanged
    assert rig_from_toml(text) == lab
    explicit = text.replace("[tank]\n", '[tank]\nshape = "rectangular"\n')
    assert rig_from_toml(explicit) == lab
    assert lab.tank.shape == "rectangular" and lab.liquid.viscosity_m2_s is None  # thesis ζ_K kept


def test_liquid_mass_is_the_containers_volume():
    # a cylinder holds π R² h of liquid (exact); the tank's extent is its diameter and height
    t = Tank.of(Cylinder(0.049, 0.15), 0.08, 998.0)
    assert t.liquid_mass_kg == pytest.approx(998.0 * np.pi * 0.049**2 * 0.08, rel=1e-14)
    assert (t.length_m, t.width_m, t.wall_height_m) == pytest.approx((0.098, 0.098, 0.15))
    assert t.freeboard_m == pytest.approx(0.07)
    # a V trough of 45° walls: area h² (half-width h at depth h), times its length
    v = Tank.of(Prismatic([(-0.1, 0.1), (0.0, 0.0), (0.1, 0.1)], 0.5), 0.05)
    assert v.liquid_mass_kg == pytest.approx(1000 * 0.05**2 * 0.5, rel=1e-12)
    with pytest.raises(SloshshaperError, match=r"length_m .* is set by the cylinder container"):
        dataclasses.replace(t, length_m=0.2)
    with pytest.raises(SloshshaperError, match="fill_m"):
        t.with_fill(0.2)


@pytest.mark.parametrize(
    "lines, expected",
    [
        ('shape = "cylinder"\nradius_mm = 49\nheight_mm = 150\nfill_mm = 80', Cylinder(0.049, 0.15)),
        ('shape = "cylinder"\nradius_m = 0.049\nheight_m = 0.15\nfill_m = 0.08', Cylinder(0.049, 0.15)),
        ('shape = "axisymmetric"\nnamed = "bottle"\nbody_radius_mm = 40\nbody_height_mm = 120\n'
         "shoulder_height_mm = 30\nneck_radius_mm = 12\nneck_height_mm = 40\nfill_mm = 80",
         bottle(0.04, 0.12, 0.03, 0.012, 0.04)),
        ('shape = "axisymmetric"\nprofile_mm = [[0, 0], [40, 0], [40, 100]]\nfill_mm = 80',
         Axisymmetric([(0, 0), (0.04, 0), (0.04, 0.1)])),
    ],
)
def test_shaped_tank_table_reads_and_round_trips(lines, expected):
    rig = rig_from_toml(_toml_with_tank(preset("gantry-ideal"), lines, drop_zeta=True))
    assert rig.tank.container == expected
    assert rig.tank.fill_m == pytest.approx(0.08)
    assert rig.liquid.viscosity_m2_s == 1.0e-6  # no damping given: the Stokes-layer estimate for water
    assert rig_from_toml(rig_to_toml(rig)) == rig


def test_prismatic_tank_round_trips_with_baffle():
    lines = ('shape = "prismatic"\nsection_mm = [[0, 0], [300, 0], [300, 150], [0, 150]]\nlength_mm = 600\n'
             "baffles_mm = [[[150, 0], [150, 40]]]\nfill_mm = 80")
    rig = rig_from_toml(_toml_with_tank(preset("gantry-ideal"), lines))
    assert rig.tank.shape == "prismatic" and rig.tank.container.baffles_yz_m.shape == (1, 2, 2)
    assert rig.liquid.viscosity_m2_s is None and rig.liquid.zeta_k_s == 0.0025  # the file's ζ_K is kept
    back = rig_from_toml(rig_to_toml(rig))
    assert np.array_equal(back.tank.container.section_yz_m, rig.tank.container.section_yz_m)
    assert np.array_equal(back.tank.container.baffles_yz_m, rig.tank.container.baffles_yz_m)


@pytest.mark.parametrize(
    "lines, words",
    [
        ('shape = "sphere"\nradius_mm = 3\nfill_mm = 1', ["shape must be one of"]),
        ('shape = "cylinder"\nradius_mm = 49\nradius_m = 0.049\nheight_mm = 150\nfill_mm = 80', ["not both"]),
        ('shape = "cylinder"\nradius_mm = 49\nheight_mm = 150', ["fill_mm"]),
        ('shape = "cylinder"\nradius_mm = 49\nheight_mm = 150\nfill_mm = 150', ["fill_m", "0.15"]),
        ('shape = "axisymmetric"\nprofile_mm = [[0, 0], [40, 0], [40, 100], [40, 90]]\nfill_mm = 50',
         ["point 3", "(40, 90) mm"]),
        ('shape = "cylinder"\nradius_mm = 49\nheight_mm = 150\nlength_m = 0.3\nfill_mm = 80', ["length_m"]),
    ],
)
def test_bad_tank_table_names_the_key(lines, words):
    with pytest.raises(SloshshaperError) as exc:
        rig_from_toml(_toml_with_tank(preset("gantry-ideal"), lines), "rig.toml")
    msg = str(exc.value)
    assert msg.startswith("rig.toml: [tank]") and "\n" not in msg
    for w in words:
        assert w in msg, msg


# ----------------------------------------------------------------------------- CLI = library
def test_modes_container_cli_equals_library(capsys):
    d = _json(capsys, ["modes", "--container", CYL, "--json"])
    lib = container_modes(Cylinder(0.049, 0.15), 0.08)
    assert d["frequencies_hz"] == pytest.approx(lib.frequencies_hz.tolist(), rel=1e-12)
    assert d["damping_ratios"] == pytest.approx(lib.damping_ratios.tolist(), rel=1e-12)
    assert d["liquid_mass_kg"] == pytest.approx(1000 * np.pi * 0.049**2 * 0.08, rel=1e-12)
    assert d["container"] == {"shape": "cylinder", "radius_m": 0.049, "height_m": 0.15}


def test_simulate_container_cli_equals_library_and_rig_file(capsys, tmp_path):
    argv = ["simulate", "--preset", "gantry-ideal", "--container", CYL, "--json"]
    cli = _json(capsys, argv)
    rig = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), 0.08)
    # the CLI simulates the converged mode set; the library call with the same set
    from sloshshaper.simulate.modeset import apply_mode_set, converged_mode_count

    lib = simulate(apply_mode_set(rig, converged_mode_count(rig)))
    assert cli["peak_slosh_m"] == pytest.approx(lib.peak_slosh_m, rel=1e-12)
    assert cli["residual_slosh_m"] == pytest.approx(lib.residual_slosh_m, rel=1e-12)
    path = tmp_path / "cup.toml"
    path.write_text(rig_to_toml(rig), encoding="utf-8")
    from_file = _json(capsys, ["simulate", "--config", str(path), "--json"])
    assert from_file["peak_slosh_m"] == pytest.approx(cli["peak_slosh_m"], rel=1e-12)


BEAKER = ["--preset", "gantry-ideal", "--container", "beaker:radius_mm=40,height_mm=100,fill_mm=50"]


@pytest.mark.parametrize("argv", [
    ["design", "zv", *BEAKER, "--method", "grid"],
    ["report", *BEAKER, "--sections", "1"],
    ["recommend", *BEAKER],
    ["shaper", "zv", "--from-rig", "--fill", "0.05", *BEAKER],
    ["modes", *BEAKER],
])
def test_every_command_takes_a_container(capsys, argv, tmp_path):
    if argv[0] in ("report", "design"):
        argv = [*argv, "--out", str(tmp_path / "out")]
    code = main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 1), err
    assert "Traceback" not in err and out


def test_rig_show_writes_the_container(capsys):
    assert main(["rig", "show", "--preset", "gantry-ideal", "--container", CYL]) == 0, capsys.readouterr().err
    text = capsys.readouterr().out
    assert 'shape' in text and "radius_m" in text
    assert rig_from_toml(text).tank.container == Cylinder(0.049, 0.15)


# ----------------------------------------------------------------------------- fill range
def test_fill_range_cli_equals_library_and_sees_the_neck(capsys, tmp_path):
    fig = tmp_path / "fill.png"
    d = _json(capsys, ["modes", "--container", f"bottle:{BOTTLE_MM}", "--fill-range", "0.10:0.18:9",
                       "--json", "--plot", str(fig)])
    fills = np.linspace(0.10, 0.18, 9)
    lib = frequencies_against_fill(bottle(0.04, 0.12, 0.03, 0.012, 0.04), fills)
    assert np.array(d["frequencies_hz"]) == pytest.approx(lib, rel=1e-12)
    f1 = np.array(d["frequencies_hz"])[:, 0]
    # in the body the surface radius is 40 mm and f1 hardly moves; in the neck (r = 12 mm, deep
    # liquid) it is the Bessel-root value √(g ξ/R)/(2π), ξ = 1.8412 (the body below is deep)
    assert abs(f1[1] - f1[0]) < 1e-3 * f1[0]
    assert f1[-1] == pytest.approx(np.sqrt(9.81 * 1.8412 / 0.012) / (2 * np.pi), rel=0.01)
    assert fig.stat().st_size > 0


def test_fill_range_of_a_rectangular_tank(capsys):
    d = _json(capsys, ["modes", "--length", "0.1", "--width", "0.1", "--fill-range", "0.02:0.06:3",
                       "--model", "analytic", "--count", "1", "--json"])
    # potential-flow theory: ω² = g k tanh(k h), k = π/L
    k = np.pi / 0.1
    expect = [np.sqrt(9.81 * k * np.tanh(k * h)) / (2 * np.pi) for h in (0.02, 0.04, 0.06)]
    assert np.array(d["frequencies_hz"])[:, 0] == pytest.approx(expect, rel=1e-9)


def test_plot_mesh_writes_a_figure(capsys, tmp_path):
    fig = tmp_path / "mesh.png"
    assert main(["modes", "--container", f"bottle:{BOTTLE_MM}", "--fill", "0.14", "--plot-mesh", str(fig),
                 "--count", "2"]) == 0
    assert f"wrote {fig}" in capsys.readouterr().out
    assert fig.stat().st_size > 10_000


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(1.0, 200.0), st.floats(0.5, 100.0)), min_size=1, max_size=6),
       st.floats(1.0, 100.0))
def test_profile_in_mm_reads_back_equal(steps, bottom_mm):
    # a monotonic profile drawn in mm: read as a [tank] table it equals the metre profile, and the
    # writer's table (in m) reads back to the same container
    from sloshshaper.liquid.container_spec import container_from_table, container_table

    pts, z = [[0.0, 0.0], [bottom_mm, 0.0]], 0.0
    for r, dz in steps:
        z += dz
        pts.append([r, z])
    c = container_from_table("axisymmetric", {"profile_mm": pts})
    assert c == Axisymmetric(np.array(pts) * 1e-3)
    table = container_table(c)
    assert container_from_table(table.pop("shape"), table) == c
