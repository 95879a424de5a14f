"""`Tank`, `liquid_modes` (the simulator's entry point) and the `modes` command."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.liquid import DEFAULT_MAX_FREQUENCY_HZ, Tank, liquid_modes

L, B, H = 0.1, 0.1, 0.04  # thesis lab tank (table 2-1), walls 0.08 m (thesis §3.1: 10 x 10 x 8 cm)
G = 9.81


# ------------------------------------------------------------------ Tank
def test_tank_validates_and_copies():
    tank = Tank.lab()
    assert (tank.length_m, tank.width_m, tank.wall_height_m, tank.fill_m) == (0.1, 0.1, 0.08, 0.04)
    assert tank.liquid_mass_kg == pytest.approx(0.4)
    other = tank.with_fill(0.03)
    assert other.fill_m == 0.03 and tank.fill_m == 0.04
    with pytest.raises(SloshshaperError, match="below the wall height"):
        tank.with_fill(0.08)
    with pytest.raises(SloshshaperError, match="width_m must be > 0"):
        Tank(0.1, -0.1, 0.08, 0.04)


# ------------------------------------------------------------------ liquid_modes
@pytest.mark.parametrize("model", ["fe", "analytic"])
def test_default_keeps_six_excited_modes_up_to_10_hz(model):
    # DESIGN.md "Liquid": 6 excited modes, up to ~10 Hz, for the lab tank
    m = liquid_modes(Tank.lab(), model=model)
    assert m.count == 6 and m.excited.all()
    assert m.frequencies_hz.max() <= DEFAULT_MAX_FREQUENCY_HZ
    assert m.frequencies_hz[0] == pytest.approx(2.5783 if model == "fe" else 2.5762, abs=5e-5)  # table 2-1
    assert m.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(m.liquid_mass_kg, rel=1e-9)
    np.testing.assert_allclose(m.damping_ratios, 0.0025 * m.omegas / 2)  # thesis ζ_K = 0.0025 s


@pytest.mark.parametrize("model", ["fe", "analytic"])
def test_one_stiffness_damping_rule_for_every_path(model):
    # thesis eq. 2-19, C = ζ_K·K: ζ_n = ζ_K ω_n / 2, capped below critical (MAX_DAMPING_RATIO)
    # whether the liquid model, the modes object or the rig applies it
    from sloshshaper.liquid.modes import MAX_DAMPING_RATIO
    from sloshshaper.rig import preset

    zk = 0.03  # s: overdamps the modes above 2/ζ_K = 66.7 rad/s (10.6 Hz)
    direct = liquid_modes(Tank.lab(), model=model, zeta_k_s=zk, max_frequency_hz=None, count=12)
    expected = np.minimum(zk * direct.omegas / 2, MAX_DAMPING_RATIO)
    assert expected.max() == MAX_DAMPING_RATIO and expected.min() < MAX_DAMPING_RATIO  # both branches
    np.testing.assert_allclose(direct.damping_ratios, expected, rtol=1e-12)
    undamped = liquid_modes(Tank.lab(), model=model, zeta_k_s=None, max_frequency_hz=None, count=12)
    np.testing.assert_allclose(undamped.with_stiffness_damping(zk).damping_ratios, expected, rtol=1e-12)
    liquid = dataclasses.replace(preset("thesis-lab").liquid, zeta_k_s=zk)
    np.testing.assert_allclose(liquid.damped(undamped).damping_ratios, expected, rtol=1e-12)
    with pytest.raises(SloshshaperError, match="zeta_k_s must be >= 0 s"):
        undamped.with_stiffness_damping(-1.0)


def test_truncated_set_keeps_the_static_force():
    m = liquid_modes(Tank.lab())
    a = 1.3
    eta = m.wall_participation * a / m.omegas**2  # quasi-static modal coordinates
    assert m.liquid_force(a, eta) == pytest.approx(-m.liquid_mass_kg * a, rel=1e-9)
    assert eta.sum() > 0  # rear wall (x = 0) rises under +x acceleration
    assert eta.sum() == pytest.approx(a * L / (2 * G), rel=0.03)  # 6 modes carry ~97 % of a L/(2g)


def test_full_count_and_frequency_options():
    full = liquid_modes((L, B, H), full=True)
    assert full.count == 20 and full.excited.sum() == 10
    assert liquid_modes((L, B, H), count=2).count == 2
    assert liquid_modes((L, B, H), max_frequency_hz=5.0).count == 2
    assert liquid_modes((L, B, H), mesh="40x20", max_frequency_hz=None).count == 20
    assert liquid_modes((L, B, H), damping_ratio=0.01).damping_ratios.tolist() == [0.01] * 6
    lumped = liquid_modes((L, B, H), lumped=True)
    assert lumped.frequencies_hz[0] < 2.5762 < liquid_modes((L, B, H)).frequencies_hz[0]


def test_fill_sweep_is_cached_and_physical():
    from sloshshaper.liquid.fe import _cached_modes

    tank = Tank(0.1, 0.1, 0.3, 0.04)
    fills = np.linspace(0.01, 0.2, 12)
    first = [liquid_modes(tank.with_fill(h)).frequencies_hz[0] for h in fills]
    hits = _cached_modes.cache_info().hits
    again = [liquid_modes(tank.with_fill(h), zeta_k_s=0.001).frequencies_hz[0] for h in fills]
    assert _cached_modes.cache_info().hits == hits + len(fills)
    assert first == again
    assert np.all(np.diff(first) > 0)  # ω² = gk tanh(kh) grows with depth ...
    # ... to deep water √(gπ/L)/2π = 2.794 Hz (thesis Fig. 4-9: "saturates at a value of 2.8")
    assert first[-1] == pytest.approx(np.sqrt(G * np.pi / L) / (2 * np.pi), rel=5e-3)


def test_liquid_modes_rejects_bad_input():
    with pytest.raises(SloshshaperError, match="model must be one of"):
        liquid_modes(Tank.lab(), model="cfd")
    with pytest.raises(SloshshaperError, match="tank must be"):
        liquid_modes((0.1, 0.1))
    with pytest.raises(SloshshaperError, match="fill must be > 0"):
        liquid_modes((0.1, 0.1, 0.0))
    with pytest.raises(SloshshaperError, match="mesh"):
        liquid_modes(Tank.lab(), mesh=(1, 20))


# ------------------------------------------------------------------ CLI
LAB = ["modes", "--length", "0.1", "--width", "0.1", "--fill", "0.04"]


def test_cli_table(capsys):
    assert main([*LAB, "--wall-height", "0.08"]) == 0
    out = capsys.readouterr().out
    for f in ("2.5783", "3.9355", "4.8631", "5.6415", "6.3415"):  # thesis table 2-1 "Present"
        assert f in out
    assert "liquid mass 0.400000 kg" in out


def test_cli_json_keys_and_content(capsys):
    assert main([*LAB, "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) == {"model", "frequencies_hz", "excited", "sloshing_masses_kg", "impulsive_mass_kg",
                        "liquid_mass_kg"}
    assert obj["model"] == "fe" and len(obj["frequencies_hz"]) == 20
    assert obj["frequencies_hz"] == sorted(obj["frequencies_hz"])
    assert obj["excited"][:4] == [True, False, True, False]
    assert obj["impulsive_mass_kg"] + sum(obj["sloshing_masses_kg"]) == pytest.approx(0.4, rel=1e-9)


def test_cli_analytic_and_count(capsys):
    assert main([*LAB, "--model", "analytic", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["model"] == "analytic" and len(obj["frequencies_hz"]) == 12
    assert main([*LAB, "--mesh", "40x10", "--count", "3", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert len(obj["excited"]) == 3 and obj["impulsive_mass_kg"] + sum(obj["sloshing_masses_kg"]) == \
        pytest.approx(0.4, rel=1e-9)


def test_cli_plot(tmp_path, capsys):
    out = tmp_path / "modes.png"
    assert main([*LAB, "--plot", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main([*LAB, "--model", "analytic", "--plot", str(tmp_path / "a.png"), "--json"]) == 0
    assert (tmp_path / "a.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "extra",
    [
        ["--wall-height", "0.04"],  # fill at the wall height
        ["--wall-height", "0.03"],
        ["--mesh", "1x20"],
        ["--mesh", "20by20"],
        ["--count", "0"],
        ["--count", "21"],
        ["--length", "-0.1"],
        ["--fill", "0"],
        ["--plot", "/nonexistent-dir/x.png"],
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(extra, capsys):
    assert main([*LAB, *extra]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    assert len(cap.err.strip().splitlines()) == 1 and cap.err.startswith("sloshshaper modes: error:")


def test_cli_unknown_model_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main([*LAB, "--model", "cfd"])
    assert exc.value.code == 2
