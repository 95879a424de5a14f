"""The shared command-line value parsers and rig options (sloshshaper.cli._args)."""

from __future__ import annotations

import argparse
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sloshshaper._errors import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.cli._args import (
    add_rig_arguments,
    parse_float,
    parse_floats,
    parse_int,
    parse_range,
    rig_from_args,
)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_parse_float_round_trips_finite_floats(x):
    y = parse_float("--x", repr(x))
    assert y == x and math.copysign(1.0, y) == math.copysign(1.0, x)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("nan", "--x must be finite, got nan"),
        ("inf", "--x must be finite, got inf"),
        ("-Infinity", "--x must be finite, got -inf"),
        ("abc", "--x must be a number, got 'abc'"),
        ("", "--x must be a number, got ''"),
        ("1,2", "--x must be a number, got '1,2'"),
    ],
)
def test_parse_float_rejects_non_finite_and_garbage(text, match):
    with pytest.raises(SloshshaperError, match=match):
        parse_float("--x", text)


def test_parse_int():
    assert parse_int("--n", "3") == 3
    assert parse_int("--n", "-3") == -3
    assert parse_int("--n", "2", lo=2) == 2
    with pytest.raises(SloshshaperError, match=r"--n must be a whole number >= 2, got 1$"):
        parse_int("--n", "1", lo=2)
    with pytest.raises(SloshshaperError, match=r"--n must be a whole number >= 0, got '1.5'"):
        parse_int("--n", "1.5", lo=0)
    with pytest.raises(SloshshaperError, match=r"--n must be a whole number, got 'x'"):
        parse_int("--n", "x")


def test_parse_floats():
    assert parse_floats("--w", "1, 0.75,0.5") == (1.0, 0.75, 0.5)
    assert parse_floats("--w", "2") == (2.0,)
    with pytest.raises(SloshshaperError, match="numbers separated by commas"):
        parse_floats("--w", "1,,2")
    with pytest.raises(SloshshaperError, match="--w must be finite"):
        parse_floats("--w", "1,nan")


def test_parse_range():
    assert parse_range("--r", "0.03:0.05") == (0.03, 0.05)
    assert parse_range("--r", "-1:1") == (-1.0, 1.0)
    with pytest.raises(SloshshaperError, match="Did you swap the bounds"):
        parse_range("--r", "0.05:0.03")
    with pytest.raises(SloshshaperError, match=r"is empty: low = high = 0\.03"):
        parse_range("--r", "0.03:0.03")
    for bad in ("0.05", "1:2:3", ":1", "1:"):
        with pytest.raises(SloshshaperError, match="must be LO:HI"):
            parse_range("--r", bad)
    with pytest.raises(SloshshaperError, match="--r must be finite"):
        parse_range("--r", "0:inf")


def _parse(argv, **kw):
    p = argparse.ArgumentParser()
    add_rig_arguments(p, **kw)
    return p.parse_args(argv)


def test_rig_arguments_default_preset_and_fill():
    rig = rig_from_args(_parse([]))
    assert rig.name == rig_from_args(_parse(["--preset", "thesis-lab"])).name
    args = _parse(["--fill", "0.04"], fill_help="depth")
    assert rig_from_args(args, apply_fill=True).tank.fill_m == pytest.approx(0.04)
    # a command whose --fill means something else leaves the rig's depth alone
    assert rig_from_args(args).tank.fill_m == pytest.approx(rig.tank.fill_m)
    with pytest.raises(SloshshaperError, match="--fill must be a number"):
        rig_from_args(_parse(["--fill", "x"], fill_help="depth"), apply_fill=True)
    with pytest.raises(SystemExit):
        _parse(["--preset", "thesis-lab", "--config", "r.toml"])


def test_config_round_trip(tmp_path):
    from sloshshaper.io.config import rig_to_toml

    rig = rig_from_args(_parse([]))
    f = tmp_path / "rig.toml"
    f.write_text(rig_to_toml(rig.with_fill(0.045)), encoding="utf-8")
    assert rig_from_args(_parse(["--config", str(f)])).tank.fill_m == pytest.approx(0.045)


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--fill", "abc"],
        ["simulate", "--duration", "inf"],
        ["rig", "show", "--fill", "nan"],
        ["shaper", "zv", "--freq", "nan", "--zeta", "0"],
        ["design", "zv", "--fill-range", "0.05:0.03"],
        ["design", "zv", "--config", "missing.toml"],
        ["report", "--config", "missing.toml", "--out", "r"],
        ["fit", "x.csv", "--config", "missing.toml"],
        ["compare", "x.csv", "--preset", "nope"],
    ],
)
def test_every_command_bad_number_or_rig_is_one_line_exit_2(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"sloshshaper {argv[0]}: error: ")
