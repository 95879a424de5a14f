"""Model vs measurement (sloshshaper.analysis.compare) and its figure and command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sloshshaper._errors import SloshshaperError
from sloshshaper.analysis.compare import compare, run_setup
from sloshshaper.analysis.fit import _apply, synthetic_run
from sloshshaper.cli import main
from sloshshaper.io.runs import Run, read_run, write_run
from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper
from sloshshaper.simulate import simulate

ZV = Shaper([0.4, 0.6], [0.0, 0.52], name="ZV")  # thesis appendix C
CART_M_PER_COUNT = 4.54e-5  # thesis appendix A: 0.00454 cm/count
LEVEL_M_PER_COUNT = 8.7e-5  # thesis appendix A: 0.0087 cm/count


@pytest.fixture(scope="module")
def rig():
    return preset("thesis-lab")


@pytest.fixture(scope="module")
def own_run(rig):
    """The preset's own ZV move as its encoders would record it (quantized, no noise)."""
    return synthetic_run(rig, shaper=ZV, distance_m=0.6, noise_counts=0.0, source="zv.csv")


def test_model_matches_its_own_quantized_run(rig, own_run):
    c = compare(rig, own_run)
    # closed loop: only quantization (±½ count) and 2 ms → 5 ms grid interpolation remain
    assert c.closed_loop.errors.x_rms_m < CART_M_PER_COUNT
    assert c.closed_loop.errors.level_rms_m < LEVEL_M_PER_COUNT
    assert c.prescribed is not None
    # prescribed motion is driven by the quantized cart trace: a little more noise
    assert c.prescribed.errors.level_rms_m < 3 * LEVEL_M_PER_COUNT
    assert np.isnan(c.prescribed.errors.x_rms_m)
    assert abs(c.measured.settling_time_s - c.closed_loop.metrics.settling_time_s) < 0.02
    assert abs(c.measured.residual_slosh_m - c.closed_loop.metrics.residual_slosh_m) < 2 * LEVEL_M_PER_COUNT
    f1 = float(c.mode_frequencies_hz[0])
    for key in ("measured", "closed-loop", "prescribed"):
        assert abs(c.first_peak_hz[key] / f1 - 1) < 0.02, key
        assert c.spectra[key].window == "hann"
    json.dumps(c.to_dict(), allow_nan=False)


def test_a_wrong_model_shows_in_the_errors(rig, own_run):
    wrong, _ = _apply(rig, {"t1": 0.8, "damping": 0.006})
    good = compare(rig, own_run)
    bad = compare(wrong, own_run)
    assert bad.closed_loop.errors.x_rms_m > 20 * good.closed_loop.errors.x_rms_m
    assert bad.closed_loop.errors.level_rms_m > 5 * good.closed_loop.errors.level_rms_m
    # prescribed motion isolates the liquid: only the damping error remains there
    assert bad.prescribed.errors.level_rms_m < bad.closed_loop.errors.level_rms_m


def test_run_without_liquid(rig):
    dry = synthetic_run(rig, fill_m=0.0, distance_m=0.3, duration_s=2.0, noise_counts=0.0)
    c = compare(rig, dry)
    assert not c.has_liquid and c.prescribed is None and c.spectra == {}
    assert c.closed_loop.errors.x_rms_m < CART_M_PER_COUNT
    d = c.to_dict()
    assert d["closed_loop"]["errors"]["level_rms_m"] is None
    json.dumps(d, allow_nan=False)
    # no liquid means no liquid mass: the cart alone is faster than with 0.4 kg of water
    wet = simulate(rig.with_command(distance_m=0.3), duration_s=2.0)
    assert c.closed_loop.metrics.settling_time_s < wet.settling_time_s


def test_simulate_csv_is_a_valid_run(rig, tmp_path):
    """What `simulate --csv` writes (SimResult.to_csv) reads back and reproduces itself."""
    res = simulate(rig, ZV, duration_s=4.0)
    p = tmp_path / "sim.csv"
    res.to_csv(p)
    assert open(p).readline().strip() == "t_s,x_m,v_m_per_s,x_cmd_m,voltage_V,wall_elevation_m"
    run = read_run(p)
    np.testing.assert_allclose(run.x_m, res.x_m, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(run.level_m, res.wall_elevation_m, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(run.voltage_v, res.voltage_v, rtol=1e-8, atol=1e-12)
    assert run.v_m_per_s is not None and run.x_cmd_m is not None
    setup = run_setup(rig, run)
    assert setup.distance_m == pytest.approx(0.6)
    # the staircase command is read back as the shaper that made it
    assert setup.shaper is not None and setup.command_m is None
    np.testing.assert_allclose(setup.shaper.amplitudes, ZV.amplitudes, atol=1e-9)
    np.testing.assert_allclose(setup.shaper.times_s, ZV.times_s, atol=1e-9)
    c = compare(rig, run)
    assert c.closed_loop.errors.x_rms_m < 1e-6
    assert c.closed_loop.errors.level_rms_m < 1e-6


def test_simulate_cli_csv_is_a_valid_run(rig, tmp_path, capsys):
    p = tmp_path / "cli.csv"
    assert main(["simulate", "--preset", "thesis-lab", "--duration", "4", "--csv", str(p)]) == 0
    capsys.readouterr()
    c = compare(rig, read_run(p))
    assert c.closed_loop.errors.x_rms_m < 1e-6 and c.closed_loop.errors.level_rms_m < 1e-6


def test_run_needs_a_distance(rig):
    r = Run(t_s=np.arange(10) * 0.01, x_m=np.zeros(10), level_m=np.zeros(10))
    with pytest.raises(SloshshaperError, match="no move distance"):
        compare(rig, r)


def test_comparison_figure(rig, own_run, tmp_path):
    c = compare(rig, own_run)
    fig = c.plot()
    axes = fig.axes
    assert len(axes) == 3
    for ax in axes:
        assert ax.get_xlabel() and ax.get_ylabel() and ax.get_title()
        assert ax.get_legend() is not None
    assert "(m)" in axes[0].get_ylabel() and "(cm)" in axes[1].get_ylabel() and "Hz" in axes[2].get_xlabel()
    p = tmp_path / "cmp.png"
    c.plot(p)
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_compare_cli(rig, own_run, tmp_path, capsys):
    p = tmp_path / "zv.csv"
    write_run(p, own_run, counts=True, separator=";")
    png = tmp_path / "c.png"
    assert main(["compare", str(p), "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    (r,) = out["runs"]
    assert r["closed_loop"]["errors"]["x_rms_m"] < CART_M_PER_COUNT
    assert set(r["first_peak_hz"]) == {"measured", "closed-loop", "prescribed"}
    assert png.exists()
    assert main(["compare", str(p)]) == 0
    text = capsys.readouterr().out
    assert "model, closed loop" in text and "first spectral peak" in text


def test_compare_cli_bad_file(tmp_path, capsys):
    p = tmp_path / "bad.csv"
    p.write_text("t_s;x_counts;level_counts\n0;0;0\n0,01;;0\n\n")
    assert main(["compare", str(p)]) == 2
    err = capsys.readouterr().err
    assert "line 3, column 2 'x_counts': missing sample" in err and err.count("\n") == 1


def test_offsets_are_refused_with_the_fix(rig, own_run, tmp_path, capsys):
    late = own_run.shifted(-3.0)  # times 3..9 s: the move start is not in the record
    with pytest.raises(SloshshaperError, match=r"Run\.shifted"):  # library terms; the CLI says --move-start
        compare(rig, late)
    import dataclasses

    offset = dataclasses.replace(own_run, x_m=own_run.x_m + 0.2)
    with pytest.raises(SloshshaperError, match=r"Run\.zeroed"):  # the CLI says --zero-start
        compare(rig, offset)
    # the command line repairs both, and says so
    p = tmp_path / "late.csv"
    write_run(p, dataclasses.replace(late, x_m=late.x_m + 0.2, x_cmd_m=late.x_cmd_m + 0.2), counts=True)
    assert main(["compare", str(p)]) == 2
    assert "--move-start" in capsys.readouterr().err
    assert main(["compare", str(p), "--move-start", "3"]) == 2
    assert "--zero-start" in capsys.readouterr().err
    assert main(["compare", str(p), "--move-start", "3", "--zero-start", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)["runs"][0]
    assert out["closed_loop"]["errors"]["x_rms_m"] < 2 * CART_M_PER_COUNT
    assert any("zeroed" in n for n in out["run"]["notes"])


def test_a_level_that_never_moves_has_no_spectral_peak(tmp_path, capsys):
    """Review finding (issue 16, "metrics that cannot be defined are absent or null"): a run whose
    level is zero throughout got a 'measured first spectral peak' of 1.816 Hz (a bin of zeros)."""
    t = np.arange(3000) * 0.001
    write_run(tmp_path / "still.csv", Run(t_s=t, x_m=np.zeros_like(t), level_m=np.zeros_like(t),
                                          distance_m=0.6))
    assert main(["compare", str(tmp_path / "still.csv"), "--json"]) in (0, 1)
    doc = json.loads(capsys.readouterr().out)
    peaks = doc["first_peak_hz"] if "first_peak_hz" in doc else doc["runs"][0]["first_peak_hz"]
    assert peaks["measured"] is None
