"""Reading recorded runs (sloshshaper.io.runs): real-world-shaped CSV files in, SI `Run` out."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper._errors import SloshshaperError
from sloshshaper.io.runs import (
    CART_CM_PER_COUNT,
    LEVEL_CM_PER_COUNT,
    Calibration,
    Run,
    parse_impulses,
    parse_units,
    read_run,
)

# Thesis appendix A, table A-1: cart 0.00454 cm/count, water level 0.0087 cm/count.
THESIS_CART_CM = 0.00454
THESIS_LEVEL_CM = 0.0087


def _write(tmp_path, text, name="run.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _samples(n=50, dt=0.01):
    t = np.arange(n) * dt
    x_counts = np.round(0.6 / (THESIS_CART_CM * 1e-2) * (1 - np.exp(-t / 0.2))).astype(int)
    lvl_counts = np.round(0.01 / (THESIS_LEVEL_CM * 1e-2) * np.sin(2 * np.pi * 2.6 * t)).astype(int)
    return t, x_counts, lvl_counts


def test_default_calibration_is_thesis_appendix_a():
    assert CART_CM_PER_COUNT == THESIS_CART_CM
    assert LEVEL_CM_PER_COUNT == THESIS_LEVEL_CM
    assert Calibration().cart_m_per_count == pytest.approx(4.54e-5, rel=1e-12)
    assert Calibration().level_m_per_count == pytest.approx(8.7e-5, rel=1e-12)


def test_counts_and_physical_units_give_the_same_run(tmp_path):
    t, xc, lc = _samples()
    counts = "# units: t=s, x=counts, level=counts\nt,x,level\n" + "".join(
        f"{a:.2f},{b},{c}\n" for a, b, c in zip(t, xc, lc, strict=True)
    )
    phys = "t_s,x_cm,level_mm\n" + "".join(
        f"{a:.2f},{float(b * THESIS_CART_CM)!r},{float(c * THESIS_LEVEL_CM * 10)!r}\n"
        for a, b, c in zip(t, xc, lc, strict=True)
    )
    r1 = read_run(_write(tmp_path, counts, "counts.csv"))
    r2 = read_run(_write(tmp_path, phys, "phys.csv"))
    np.testing.assert_allclose(r1.x_m, xc * THESIS_CART_CM * 1e-2, rtol=1e-12)
    np.testing.assert_allclose(r1.level_m, lc * THESIS_LEVEL_CM * 1e-2, rtol=1e-12)
    np.testing.assert_allclose(r1.x_m, r2.x_m, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r1.level_m, r2.level_m, rtol=1e-12, atol=1e-15)
    assert any("counts" in n for n in r1.notes)  # the conversion is said, not silent
    assert any("cm" in n for n in r2.notes)


def test_counts_with_unit_suffix_and_custom_calibration(tmp_path):
    text = "# cart_cm_per_count: 0.01\nt_ms,x_counts,level_counts\n0,0,0\n10,100,-2\n20,200,4\n"
    r = read_run(_write(tmp_path, text))
    np.testing.assert_allclose(r.t_s, [0, 0.01, 0.02])
    np.testing.assert_allclose(r.x_m, [0, 0.01, 0.02])
    np.testing.assert_allclose(r.level_m, [0, -2 * 8.7e-5, 4 * 8.7e-5])
    # a calibration argument that disagrees with the file is an error, not a silent choice
    with pytest.raises(SloshshaperError, match="calibration disagrees"):
        read_run(tmp_path / "run.csv", calibration=Calibration(cart_cm_per_count=0.02))


def test_comma_and_semicolon_separators_read_alike(tmp_path):
    t, xc, lc = _samples()
    rows = list(zip(t, xc, lc, strict=True))
    comma = "t_s,x_counts,level_counts\n" + "".join(f"{a:.2f},{b},{c}\n" for a, b, c in rows)
    semi = "t_s;x_counts;level_counts\n" + "".join(f"{a:.2f};{b};{c}\n" for a, b, c in rows)
    semi_dec = "t_s;x_counts;level_counts\n" + "".join(
        f"{a:.2f};{b};{c}\n".replace(".", ",") for a, b, c in rows
    )
    tab = "t_s\tx_counts\tlevel_counts\n" + "".join(f"{a:.2f}\t{b}\t{c}\n" for a, b, c in rows)
    runs = [read_run(_write(tmp_path, s, f"{k}.csv")) for k, s in enumerate((comma, semi, semi_dec, tab))]
    for r in runs[1:]:
        np.testing.assert_array_equal(r.t_s, runs[0].t_s)
        np.testing.assert_array_equal(r.x_m, runs[0].x_m)
        np.testing.assert_array_equal(r.level_m, runs[0].level_m)
    assert any("decimal comma" in n for n in runs[2].notes)
    assert not any("decimal comma" in n for n in runs[1].notes)


def test_trailing_blank_lines_are_accepted(tmp_path):
    base = "t_s,x_m,level_m\n0,0,0\n0.01,0.001,0.0001\n0.02,0.002,0.0002\n"
    for tail in ("\n", "\n\n", "\n   \n", "\r\n"):
        r = read_run(_write(tmp_path, base + tail))
        assert r.t_s.size == 3
    r = read_run(_write(tmp_path, base.replace("\n", "\r\n") + "\r\n"))
    assert r.t_s.size == 3


def test_header_metadata_is_stored(tmp_path):
    text = (
        "# recorded on the Quanser cart, ZV run 3\n"
        "# distance_m: 0.6\n# fill_m: 0.04\n# shaper: 0.4@0, 0.6@0.52\n"
        "t_s,x_m,level_m,x_cmd_m\n0,0,0,0.24\n0.01,0.001,0.0001,0.24\n"
    )
    r = read_run(_write(tmp_path, text))
    assert r.distance_m == 0.6
    assert r.fill_m == 0.04
    assert r.shaper.amplitudes.tolist() == [0.4, 0.6]
    assert r.shaper.times_s.tolist() == [0.0, 0.52]
    assert r.comments == ("# recorded on the Quanser cart, ZV run 3",)
    np.testing.assert_allclose(r.x_cmd_m, [0.24, 0.24])
    with pytest.raises(SloshshaperError, match="disagrees"):
        read_run(tmp_path / "run.csv", distance_m=0.4)


def test_json_shaper_in_header(tmp_path):
    text = '# shaper: {"amplitudes": [0.5, 0.5], "times": [0, 0.19]}\nt_s,x_m,level_m\n0,0,0\n0.01,0,0\n'
    assert read_run(_write(tmp_path, text)).shaper.times_s.tolist() == [0.0, 0.19]


def test_units_from_the_caller(tmp_path):
    p = _write(tmp_path, "time,cart,water_level\n0,0,0\n0.01,10,1\n")
    r = read_run(p, units="t=s, x=counts, level=mm")
    np.testing.assert_allclose(r.x_m, [0, 10 * 4.54e-5])
    np.testing.assert_allclose(r.level_m, [0, 1e-3])
    r2 = read_run(p, units={"time": "s", "x": "counts", "level": "mm"})
    np.testing.assert_array_equal(r.x_m, r2.x_m)


def test_non_uniform_time_is_resampled_and_said(tmp_path):
    t = np.array([0, 0.01, 0.02, 0.035, 0.04, 0.05, 0.06])
    text = "t_s,x_m,level_m\n" + "".join(f"{a},{2 * a},{-a}\n" for a in t)
    r = read_run(_write(tmp_path, text))
    np.testing.assert_allclose(np.diff(r.t_s), 0.01, rtol=1e-12)
    np.testing.assert_allclose(r.x_m, 2 * r.t_s, atol=1e-15)  # linear data is interpolated exactly
    assert any("resampled" in n for n in r.notes)
    assert any("resampled" in n for n in r.metadata()["notes"])


def test_printed_times_with_float_noise_are_not_flagged(tmp_path):
    t = np.arange(200) * 0.001
    text = "t_s,x_m,level_m\n" + "".join(f"{a:.6f},0,0\n" for a in t)
    r = read_run(_write(tmp_path, text))
    assert r.notes == ()
    assert r.dt_s == pytest.approx(0.001, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("t_s,x_m,level_m\n0,0,0\n0.02,0,0\n0.01,0,0\n", r"line 4, column 1 't_s': time must increase"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,0,0\n0.01,0,0\n", r"line 4, column 1 't_s': time must increase"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,,0\n", r"line 3, column 2 'x_m': missing sample"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,0,nan\n", r"line 3, column 3 'level_m': non-finite"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,0,inf\n", r"line 3, column 3 'level_m': non-finite"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,abc,0\n", r"line 3, column 2 'x_m': not a number: 'abc'"),
        ("t_s,x_m,level_m\n0,0,0\n0.01,0\n", r"line 3: 2 fields, the header has 3"),
        ("t_s,x_m,level_m,temp_c\n0,0,0,20\n0.01,0,0,20\n", r"column 4 'temp_c': unknown column"),
        ("t_s,x_furlongs,level_m\n0,0,0\n0.01,0,0\n", r"column 2 'x_furlongs': unknown unit 'furlongs'"),
        ("t_s,x,level_m\n0,0,0\n0.01,0,0\n", r"column 2 'x': no unit given"),
        ("t_s,x_m\n0,0\n0.01,0\n", r"missing column\(s\) level"),
        ("t_s,x_m,level_m\n0,0,0\n\n0.01,0,0\n", r"line 3: blank line inside the data"),
        ("# units: x=counts\nt_s,x_m,level_m\n0,0,0\n0.01,0,0\n", r"units disagree for x"),
        ("# units: x=parsecs\nt_s,x,level_m\n0,0,0\n0.01,0,0\n", r"unknown unit 'parsecs' for x"),
        ("# distnace_m: 0.6\nt_s,x_m,level_m\n0,0,0\n0.01,0,0\n", r"did you mean 'distance_m'"),
        ("t_s,x_m,level_m\n0,0,0\n", r"at least 2 data rows"),
        ("# only a comment\n", r"no header line"),
        ("t_s,x_m,level_m,x_cm\n0,0,0,0\n0.01,0,0,0\n", r"columns 2 and 4 both hold x"),
        ("# shaper: 0.5@0, 0.4@0.2\nt_s,x_m,level_m\n0,0,0\n0.01,0,0\n", r"sum to 1"),
    ],
)
def test_malformed_files_name_line_and_column(tmp_path, text, pattern):
    p = _write(tmp_path, text)
    with pytest.raises(SloshshaperError, match=pattern) as info:
        read_run(p)
    assert str(p) in str(info.value)
    assert "\n" not in str(info.value)


def test_binary_file_is_a_clear_error(tmp_path):
    p = tmp_path / "run.csv"
    p.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(SloshshaperError, match="not a UTF-8 text file"):
        read_run(p)


def test_parse_helpers():
    assert parse_units("time=ms; water_level=counts") == {"t": "ms", "level": "counts"}
    with pytest.raises(SloshshaperError, match="quantity=unit"):
        parse_units("x")
    with pytest.raises(SloshshaperError, match="amplitude@time"):
        parse_impulses("0.5 at 0")
    s = parse_impulses("1.2@0,-0.2@0.1")
    assert s.has_negative


def test_run_validates_in_memory_construction():
    with pytest.raises(SloshshaperError, match="strictly increasing"):
        Run(t_s=[0, 0.1, 0.1], x_m=[0, 0, 0], level_m=[0, 0, 0])
    with pytest.raises(SloshshaperError, match="uniformly spaced"):
        Run(t_s=[0, 0.1, 0.3], x_m=[0, 0, 0], level_m=[0, 0, 0])
    with pytest.raises(SloshshaperError, match="samples, t_s has 3"):
        Run(t_s=[0, 0.1, 0.2], x_m=[0, 0], level_m=[0, 0, 0])
    with pytest.raises(SloshshaperError, match=r"level_m\[1\] must be finite"):
        Run(t_s=[0, 0.1, 0.2], x_m=[0, 0, 0], level_m=[0, np.nan, 0])
    r = Run(t_s=[0, 0.1, 0.2], x_m=[0, 1, 2], level_m=[0, 0, 0], fill_m=0.0)
    assert not r.has_liquid
    r2 = r.resampled(0.05)
    np.testing.assert_allclose(r2.x_m, [0, 0.5, 1, 1.5, 2])
    assert r2.fill_m == 0.0 and any("resampled" in n for n in r2.notes)


@settings(max_examples=40, deadline=None)
@given(
    sep=st.sampled_from([",", ";", "\t"]),
    n=st.integers(2, 40),
    dt=st.sampled_from([0.001, 0.002, 0.01]),
    seed=st.integers(0, 2**32 - 1),
    trailing=st.sampled_from(["", "\n", "\n\n"]),
)
def test_counts_round_trip_property(tmp_path_factory, sep, n, dt, seed, trailing):
    """Any integer count table written with any separator reads back exactly × the constants."""
    rng = np.random.default_rng(seed)
    xc = rng.integers(-20000, 20000, n)
    lc = rng.integers(-500, 500, n)
    t = np.round(np.arange(n) * dt, 6)
    text = sep.join(["t_s", "x_counts", "level_counts"]) + "\n" + "".join(
        sep.join([f"{a:.6f}", str(b), str(c)]) + "\n" for a, b, c in zip(t, xc, lc, strict=True)
    ) + trailing
    p = tmp_path_factory.mktemp("prop") / "r.csv"
    p.write_text(text)
    r = read_run(p)
    np.testing.assert_allclose(r.x_m, xc * 4.54e-5, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r.level_m, lc * 8.7e-5, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r.t_s, t, rtol=0, atol=1e-12)


def test_simulator_csv_header_is_understood(tmp_path):
    """The columns `sloshshaper simulate --csv` writes (SimResult.csv_text), units in the names."""
    text = (
        "t_s,x_m,v_m_per_s,x_cmd_m,voltage_V,wall_elevation_m\n"
        "0,0,0,0.6,5,0\n0.005,1e-05,0.004,0.6,5,2e-06\n0.01,4e-05,0.008,0.6,5,8e-06\n"
    )
    r = read_run(_write(tmp_path, text))
    np.testing.assert_allclose(r.x_cmd_m, 0.6)
    np.testing.assert_allclose(r.voltage_v, 5.0)
    np.testing.assert_allclose(r.v_m_per_s, [0, 0.004, 0.008])
    np.testing.assert_allclose(r.level_m, [0, 2e-6, 8e-6])
    assert r.notes == ()  # SI already: nothing converted


@pytest.mark.parametrize("counts", [False, True])
@pytest.mark.parametrize("sep", [",", ";", "\t"])
def test_write_run_round_trip(tmp_path, counts, sep):
    from sloshshaper.io.runs import format_run, write_run
    from sloshshaper.shapers import Shaper

    t = np.arange(20) * 0.002
    cal = Calibration()
    x = np.round(0.3 * t / cal.cart_m_per_count) * cal.cart_m_per_count
    lvl = np.round(0.004 * np.sin(15 * t) / cal.level_m_per_count) * cal.level_m_per_count
    run = Run(t_s=t, x_m=x, level_m=lvl, x_cmd_m=np.full(20, 0.3), distance_m=0.3, fill_m=0.04,
              shaper=Shaper([0.5, 0.5], [0.0, 0.19]), comments=("# rig 2, morning",))
    p = write_run(tmp_path / "r.csv", run, counts=counts, separator=sep)
    back = read_run(p)
    np.testing.assert_allclose(back.x_m, run.x_m, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(back.level_m, run.level_m, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(back.x_cmd_m, 0.3, rtol=1e-3)  # a count is 0.0454 mm
    assert back.shaper == run.shaper and back.distance_m == 0.3 and back.fill_m == 0.04
    assert back.comments == ("# rig 2, morning",)
    assert ("x_counts" in format_run(run, counts=True)) and ("x_m" in format_run(run))


def test_shifted_and_zeroed_runs():
    t = np.arange(-5, 50) * 0.01 + 12.0  # a logger's free-running clock; the move starts at 12 s
    x = 0.25 + np.clip(t - 12.0, 0, None)  # encoder not reset: 0.25 m offset
    lvl = 0.003 + 0.001 * np.sin(np.clip(t - 12.0, 0, None) * 10)
    r = Run(t_s=t, x_m=x, level_m=lvl, x_cmd_m=np.full(t.size, 0.85))
    z = r.shifted(12.0).zeroed()
    assert z.t_s[5] == pytest.approx(0.0, abs=1e-12)
    assert float(np.interp(0.0, z.t_s, z.x_m)) == pytest.approx(0.0, abs=1e-12)
    assert float(np.interp(0.0, z.t_s, z.level_m)) == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(z.x_cmd_m, 0.6)
    assert any("shifted" in n for n in z.notes) and any("zeroed" in n for n in z.notes)
    with pytest.raises(SloshshaperError, match="cannot zero at t = 0"):
        r.zeroed()


def test_quoted_fields_as_spreadsheets_write_them(tmp_path):
    r = read_run(_write(tmp_path, '"t_s","x_m","level_m"\n"0","0","0"\n"0.01","0.001","0.0001"\n'))
    np.testing.assert_allclose(r.x_m, [0, 0.001])
