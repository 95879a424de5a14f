"""Issue 16, defects 7-9: nesting limits, safe generated text, documented ranges that work.

Each test failed on main before the fix (RecursionError, ZeroDivisionError,
UnicodeEncodeError, code injected into C / ST comments, TOML the reader refused, FE checks
refusing documented sizes, messages naming options the user did not give).
"""

import dataclasses
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sloshshaper._errors import SloshshaperError
from sloshshaper._nesting import MAX_NESTING, check_json_nesting, check_toml_nesting
from sloshshaper.cli import main
from sloshshaper.io.config import rig_from_toml, rig_to_toml
from sloshshaper.io.export_c import export_c
from sloshshaper.io.export_common import check_prefix, default_prefix
from sloshshaper.io.export_st import export_st
from sloshshaper.io.run_reader import read_run
from sloshshaper.liquid.analytic import rectangular_frequencies_hz
from sloshshaper.liquid.fe import build_fe_model, fe_modes
from sloshshaper.rig import preset
from sloshshaper.shapers import make_shaper
from sloshshaper.shapers.streaming import round_to_grid

CC = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on this machine")
DEEP = 5000  # far past MAX_NESTING, and past what json / tomllib can recurse through

# Names with every kind of character: control characters, comment delimiters of C, ST and
# TOML, quotes, backslashes, line separators and non-ASCII letters.
hostile = st.lists(
    st.one_of(
        st.characters(codec="utf-8"),  # any scalar value, control characters included
        st.sampled_from(["*/", "/*", "(*", "*)", "??/", "\\", '"', "'", "#", "\n", "\r", "\x00", "\u2028"]),
    ),
    max_size=20,
).map("".join)


def _one_line_error(capsys, argv, code=2):
    assert main(argv) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


# ----------------------------------------------------------------------------- defect 7: nesting
def test_nesting_checks_ignore_brackets_inside_strings_and_comments():
    name = "[" * 100 + "{" * 100 + "." * 100
    assert check_json_nesting(f'{{"name": "{name}", "a": [[1]]}}', "x")
    toml = f'name = "{name}"  # {name}\nlit = \'{name}\'\nml = """\n{name}\n"""\n[a.b]\nc = [[1.5, 2.5]]\n'
    assert check_toml_nesting(toml, "x") == toml


@pytest.mark.parametrize(
    "text",
    ["[" * DEEP + "]" * DEEP, '{"a":' * DEEP + "1" + "}" * DEEP, "[" * (MAX_NESTING + 1) + "]" * DEEP],
)
def test_deep_json_shaper_file_is_one_line(tmp_path, capsys, text):
    f = tmp_path / "deep.json"
    f.write_text(text)
    err = _one_line_error(capsys, ["simulate", "--shaper-file", str(f)])
    assert "--shaper-file" in err and str(f) in err and f"{MAX_NESTING} levels" in err
    err = _one_line_error(capsys, ["export", str(f), "--format", "json"])
    assert str(f) in err and f"{MAX_NESTING} levels" in err


@pytest.mark.parametrize(
    "text",
    ["x = " + "[" * DEEP + "]" * DEEP, "x = " + "{a = " * DEEP + "1" + "}" * DEEP,
     "a" + ".a" * 10**5 + " = 1"],
    ids=["arrays", "inline-tables", "dotted-key"],
)
def test_deep_toml_rig_file_is_one_line(tmp_path, capsys, text):
    f = tmp_path / "rig.toml"
    f.write_text(text)
    err = _one_line_error(capsys, ["rig", "show", "--config", str(f)])
    assert str(f) in err and f"{MAX_NESTING} levels" in err


def test_deep_shaper_line_of_a_run_file(tmp_path):
    f = tmp_path / "run.csv"
    f.write_text("# shaper: " + '{"a": ' * DEEP + "1" + "}" * DEEP + "\nt_s,x_m,level_m\n0,0,0\n0.01,0,0\n")
    with pytest.raises(SloshshaperError, match=f"{MAX_NESTING} levels"):
        read_run(f)


def test_ei_vtol_far_below_the_range_is_a_validation(capsys):
    err = _one_line_error(capsys, ["shaper", "2hump_ei", "--freq", "1", "--zeta", "0", "--vtol", "1e-300"])
    assert "vtol must be in [1e-05, 0.5)" in err and "zvd" in err
    for kind in ("ei", "2hump_ei", "3hump_ei"):  # the lower end of the range works
        s = make_shaper(kind, 1.0, 0.02, 1e-5)
        assert s.amplitudes.sum() == pytest.approx(1.0)


def test_rig_show_on_an_ascii_only_stdout():
    env = dict(os.environ, PYTHONIOENCODING="ascii")
    res = subprocess.run([sys.executable, "-m", "sloshshaper", "rig", "show"], capture_output=True, env=env,
                         check=False)
    assert res.returncode == 0 and res.stderr == b"", res.stderr
    text = res.stdout.decode("ascii")  # raises if anything else got through
    assert "mu" in text and "rho" in text and "V*s/rad" in text
    assert rig_from_toml(text) == preset("thesis-lab")


# ----------------------------------------------------------------------------- defect 8: generated text
def _strip_c_comments(code):
    """C code without its comments (string literals kept, so a comment inside one does not count)."""
    pattern = r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"'
    return re.sub(pattern, lambda m: m.group() if m.group()[0] == '"' else " ", code, flags=re.S)


def _strip_st_comments(code):
    comments = re.findall(r"\(\*.*?\*\)", code, flags=re.S)
    for c in comments:  # a dialect with nested comments must see no opener inside one
        assert "(*" not in c[2:-2], c
    return re.sub(r"\(\*.*?\*\)", " ", code, flags=re.S)


SHAPER = make_shaper("zvd", 2.578, 0.02)
FS = 500.0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hostile)
def test_c_and_st_comments_carry_any_name_and_inject_nothing(name):
    plain_h, plain_c = export_c(SHAPER.named("plain"), FS, prefix="sh")
    h, c = export_c(SHAPER.named(name), FS, prefix="sh")
    assert _strip_c_comments(h) == _strip_c_comments(plain_h)
    assert _strip_c_comments(c) == _strip_c_comments(plain_c)
    for text in (h, c):
        assert all(" " <= ch <= "~" or ch == "\n" for ch in text)  # printable ASCII lines only
        assert "??" not in text  # no trigraph (??/ would splice lines)
    st_plain = export_st(SHAPER.named("plain"), FS, name="sh")
    st_text = export_st(SHAPER.named(name), FS, name="sh")
    assert _strip_st_comments(st_text) == _strip_st_comments(st_plain)
    assert check_prefix(default_prefix(name))  # the default identifier from any name is valid


@pytest.mark.parametrize("bad", ['a"b.h', "a\\b.h", "a\nb.h", "a\x00.h", ""])
def test_c_include_names_that_cannot_be_written_are_refused(bad):
    with pytest.raises(SloshshaperError, match="#include"):
        export_c(SHAPER, FS, prefix="sh", header_name=bad or None, source_name="x\n.c")


MAIN_C = r"""
#include <stdio.h>
#include "sh.h"
int main(void)
{
    unsigned i;
    for (i = 0; i < SH_N_IMPULSES; ++i) printf("%a %u\n", (double)sh_amplitudes[i], (unsigned)sh_delays[i]);
    return 0;
}
"""


@needs_cc
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(hostile)
def test_c_with_any_name_compiles_and_holds_the_shapers_numbers(tmp_path_factory, name):
    d = tmp_path_factory.mktemp("c")
    h, c = export_c(SHAPER.named(name), FS, prefix="sh")
    (d / "sh.h").write_text(h, encoding="ascii")
    (d / "sh.c").write_text(c, encoding="ascii")
    (d / "main.c").write_text(MAIN_C)
    exe = d / "main"
    cmd = [CC, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-o", str(exe), str(d / "main.c"),
           str(d / "sh.c")]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr
    rows = [line.split() for line in subprocess.run([str(exe)], capture_output=True, text=True,
                                                    check=True).stdout.splitlines()]
    ref = round_to_grid(SHAPER, FS)
    assert [float.fromhex(a) for a, _ in rows] == ref.amplitudes.tolist()
    assert [int(k) for _, k in rows] == ref.delays_samples.tolist()


@settings(max_examples=150, deadline=None)
@given(hostile.filter(lambda s: not any(0xD800 <= ord(ch) <= 0xDFFF for ch in s)), st.booleans())
def test_rig_toml_round_trips_any_name(name, ascii_only):
    rig = dataclasses.replace(preset("thesis-lab"), name=name)
    text = rig_to_toml(rig, ascii_only=ascii_only)
    assert rig_from_toml(text) == rig
    if ascii_only:
        assert text.isascii()


def test_rig_show_of_a_file_with_a_control_character_in_its_name(tmp_path, capsys):
    f = tmp_path / "rig.toml"
    f.write_text(rig_to_toml(dataclasses.replace(preset("thesis-lab"), name="two\nlines\x07")))
    assert main(["rig", "show", "--config", str(f)]) == 0
    assert rig_from_toml(capsys.readouterr().out).name == "two\nlines\x07"


# ----------------------------------------------------------------------------- defect 9: documented ranges
def test_fill_at_the_documented_minimum():
    m = fe_modes(0.1, 0.1, 1e-4)  # failed the mass balance on main
    assert m.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(m.liquid_mass_kg, rel=1e-9)
    ref = rectangular_frequencies_hz(0.1, 1e-4)
    assert m.frequencies_hz[0] == pytest.approx(ref[0], rel=5e-3)


@pytest.mark.parametrize("length", [100.0, 1000.0])
def test_long_tanks_keep_their_zero_mode(length):
    fe = build_fe_model(length, 0.1, 0.04, (20, 20))  # "lost its zero (volume) mode" on main
    assert fe.omega2[0] == 0.0
    f1 = rectangular_frequencies_hz(length, 0.04)[0]
    assert fe.frequencies_hz[0] == pytest.approx(f1, rel=3e-3)  # 20 elements along L: O(dx²) error
    m = fe.modes()
    assert m.impulsive_mass_kg + m.sloshing_masses_kg.sum() == pytest.approx(m.liquid_mass_kg, rel=1e-9)


def test_the_flattest_tank_in_the_size_range_is_solved_by_the_separable_condensation(capsys):
    # refused on main ("too flat for double precision"): the block factorization's cancellation
    assert main(["modes", "--length", "1000", "--width", "0.1", "--fill", "1e-4", "--json"]) == 0
    f1 = json.loads(capsys.readouterr().out)["frequencies_hz"][0]
    # the potential-flow frequency, ω² = g (π/L) tanh(π h/L) (about sqrt(g h)/(2 L) here, 1.6e-5 Hz);
    # 20 elements along L: the Q4 model's O(dx²) error, 1.0e-3 here, as on the thesis tank (8.4e-4)
    assert f1 == pytest.approx(rectangular_frequencies_hz(1000.0, 1e-4)[0], rel=2e-3)


def test_a_mesh_too_flat_for_the_block_condensation_is_refused_in_the_users_terms():
    with pytest.raises(SloshshaperError) as info:
        build_fe_model(1000.0, 0.1, 1e-4, (20, 20), condensation="trailing")
    err = str(info.value)
    assert "length 1000 m" in err and "fill 0.0001 m" in err and "analytic model" in err
    assert "condensed" not in err


def test_si_messages_name_only_the_options_given(capsys):
    err = _one_line_error(capsys, ["shaper", "si", "--band", "0.8:1.2", "--zeta", "0", "--vtol", "0.05",
                                   "--dt", "10"])
    assert "max_duration" not in err and "dt = 10 s" in err and "smaller dt" in err
    err = _one_line_error(capsys, ["shaper", "si", "--band", "1:2", "--zeta", "0:0.1", "--vtol", "1e-9"])
    assert "HiGHS" not in err and "vtol must be in [1e-05, 1)" in err


def test_shaper_file_holding_a_list_names_the_option_and_the_file(tmp_path, capsys):
    f = tmp_path / "s.json"
    f.write_text("[]")
    err = _one_line_error(capsys, ["simulate", "--shaper-file", str(f)])
    assert "--shaper-file" in err and str(f) in err


def test_report_on_a_rig_whose_cart_cannot_move(tmp_path, capsys):
    rig = preset("thesis-lab")
    stuck = dataclasses.replace(rig, controller=dataclasses.replace(rig.controller, kp_v_per_m=1e-9))
    cfg = tmp_path / "stuck.toml"
    cfg.write_text(rig_to_toml(stuck))
    out = tmp_path / "rep"
    assert main(["report", "--config", str(cfg), "--quick", "--sections", "2", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "ZeroDivisionError" not in err and "does not move" in err


def test_default_prefix_is_a_valid_identifier_for_odd_names():
    for name in ["", "9x", "*/", "\n", "Ω"]:
        assert check_prefix(default_prefix(name))


@settings(max_examples=60, deadline=None)
@given(st.lists(hostile, max_size=3))
def test_run_file_comments_stay_comments(comments):
    from sloshshaper.io.run_types import Run, format_run

    run = Run(t_s=np.arange(3) * 0.01, x_m=[0, 1e-3, 2e-3], level_m=[0, 0, 1e-4], comments=tuple(comments))
    text = format_run(run)
    lines = text.splitlines()
    assert len(lines) == len(comments) + 4  # the comments, the header and three rows
    assert all(line.startswith("#") for line in lines[: len(comments)])


def test_fit_toml_header_survives_run_names_with_newlines():
    from sloshshaper.analysis.fit_result import FitResult

    rig = preset("thesis-lab")
    res = FitResult(rig=rig, start_rig=rig, estimates={}, cost_before=1.0, cost_after=0.5,
                    correlation=np.eye(0), condition_number=1.0, n_residuals=3, nfev=1, success=True,
                    message="", runs=("a\nname = 'x'.csv", "b\x00.csv"))
    assert rig_from_toml(res.to_toml()) == rig
