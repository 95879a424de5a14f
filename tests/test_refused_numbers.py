"""Issue 16, defect 10: numbers whose computations overflow are refused in the user's terms.

``simulate --distance 1e308`` printed "error -inf mm"; ``density_kg_per_m3 = 1e308`` in a rig file and
``export --sample-rate 1e308`` leaked NumPy RuntimeWarnings onto stderr before (or instead
of) a one-line error. Each is now one line on stderr, exit 2, naming the accepted range,
and nothing warns on the way.
"""

from __future__ import annotations

import contextlib
import io
import json
import warnings

import pytest

from sloshshaper._errors import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.rig import preset


def _rig_file(tmp_path, key: str, value: str):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["rig", "show", "--preset", "thesis-lab"]) == 0
    text = buf.getvalue().splitlines()
    lines = [f"{key} = {value}" if ln.split("=")[0].strip() == key else ln for ln in text]
    path = tmp_path / f"{key}.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _refused(argv, capsys, *needles):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    assert not caught, [str(w.message) for w in caught]
    assert len(err.strip().splitlines()) == 1, err
    for n in needles:
        assert n in err, err
    return err


def test_an_overflowing_distance_is_refused(capsys):
    _refused(["simulate", "--distance", "1e308"], capsys, "10000 m", "1e+308")
    _refused(["simulate", "--profile", "trapezoid:distance=1e308,v=0.5,a=2"], capsys, "10000 m")
    with pytest.raises(SloshshaperError, match="10000 m"):
        preset("thesis-lab").with_command(distance_m=-2e4)
    assert preset("thesis-lab").with_command(distance_m=1000.0).command.distance_m == 1000.0


def test_an_overflowing_density_is_refused_without_warnings(tmp_path, capsys):
    path = _rig_file(tmp_path, "density_kg_per_m3", "1e308")
    _refused(["simulate", "--config", str(path)], capsys, "density", "(0, 100000] kg/m^3")


def test_an_overflowing_sample_rate_is_refused_without_warnings(tmp_path, capsys):
    path = tmp_path / "zv.json"
    path.write_text(json.dumps({"amplitudes": [0.5, 0.5], "times": [0.0, 0.194]}), encoding="utf-8")
    for fmt in ("json", "c"):
        err = _refused(
            ["export", str(path), "--format", fmt, "--sample-rate", "1e308", "--out", str(tmp_path / "o")],
            capsys, "too high", "use a sample rate <",
        )
        assert "too low" not in err
    assert not list(tmp_path.glob("o*"))


@pytest.mark.parametrize(
    ("key", "value", "needle"),
    [
        ("km_v_s_per_rad", "1e160", "C1"),  # OverflowError traceback on main
        ("pinion_radius_m", "1e-308", "C1 or C2"),  # ZeroDivisionError traceback on main
        ("zeta_k_s", "1e308", "[0, 1000] s"),  # RuntimeWarning (overflow) on main
        ("frequency_scale", "1e308", "(0, 1000]"),  # RuntimeWarning on main
    ],
)
def test_other_overflowing_rig_numbers_are_refused(tmp_path, capsys, key, value, needle):
    _refused(["simulate", "--config", str(_rig_file(tmp_path, key, value))], capsys, needle)
