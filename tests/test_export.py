"""Exports: Python offline = Python streaming = compiled C = Structured Text, and clean failures."""

import csv
import io
import json
import re
import shutil
import subprocess

import numpy as np
import pytest

import sloshshaper.io.export as export_mod
from sloshshaper._errors import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.io.export import (
    ExportReference,
    export_c,
    export_st,
    load_shaper_file,
    quantize_amplitudes,
)
from sloshshaper.shapers import make_shaper
from sloshshaper.shapers.profiles import read_profile_csv
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import StreamingShaper, round_to_grid

CC = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on this machine")

# First slosh mode of the thesis lab tank, thesis table 2-1 ("Present": 2.5783 Hz).
F_HZ, ZETA = 2.578, 0.02


def shapers():
    rng = np.random.default_rng(88)
    a = rng.uniform(0.05, 1.0, 5)
    t = np.r_[0.0, np.cumsum(rng.uniform(0.01, 0.1, 4))]
    return {
        "zvd": make_shaper("zvd", F_HZ, ZETA),
        "ei": make_shaper("ei", F_HZ, ZETA, 0.05),
        "um_zv": make_shaper("um_zv", F_HZ, ZETA),  # negative amplitudes (Singhose 1997)
        "random5": Shaper(a / a.sum(), t),
    }


def float_signals(n=600, seed=5):
    rng = np.random.default_rng(seed)
    return {
        "step": np.r_[np.zeros(10), np.full(n - 10, 0.6)],
        "ramp": np.minimum(np.arange(n) / 250.0, 1.0) * 0.6,
        "random": rng.normal(scale=0.3, size=n),
    }


def int_signals(lo, hi, n=600, seed=6):
    rng = np.random.default_rng(seed)
    return {
        "step": np.r_[np.full(10, lo), np.full(n - 10, hi)].astype(np.int64),
        "ramp": np.linspace(lo, hi, n).round().astype(np.int64),
        "random": rng.integers(lo, hi, size=n, endpoint=True),
    }


# ----------------------------------------------------------------------------- C harness
MAIN_C = r"""
#include <stdio.h>
#include "{header}"

int main(void)
{{
    static {pre}_state_t s;
    long n, k;
    {read_decl}
    if ({read_init} != 1) return 1;
    {pre}_init(&s, ({pre}_sample_t)v);
    if (scanf("%ld", &n) != 1) return 1;
    for (k = 0; k < n; ++k) {{
        if ({read_sample} != 1) return 1;
        {print_out}
    }}
    return 0;
}}
"""


def c_main(pre, header, numeric):
    if numeric in ("double", "float"):
        read_decl = "double v;"
        read = 'scanf("%la", &v)'
        out = f'printf("%a\\n", (double){pre}_step(&s, ({pre}_sample_t)v));'
    else:
        read_decl = "long long v;"
        read = 'scanf("%lld", &v)'
        out = f'printf("%lld\\n", (long long){pre}_step(&s, ({pre}_sample_t)v));'
    return MAIN_C.format(
        pre=pre, header=header, read_decl=read_decl, read_init=read, read_sample=read, print_out=out
    )


def build_c(tmp_path, shaper, fs, numeric, pre="sh"):
    h, c = export_c(shaper, fs, prefix=pre, numeric=numeric, header_name="shaper.h", source_name="shaper.c")
    (tmp_path / "shaper.h").write_text(h)
    (tmp_path / "shaper.c").write_text(c)
    (tmp_path / "main.c").write_text(c_main(pre, "shaper.h", numeric))
    exe = tmp_path / f"run_{numeric}"
    cmd = [CC, "-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror",
           "-o", str(exe), str(tmp_path / "main.c"), str(tmp_path / "shaper.c")]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr
    return exe


def run_c(exe, initial, samples, numeric):
    if numeric in ("double", "float"):
        lines = [float(initial).hex(), str(len(samples))] + [float(v).hex() for v in samples]
    else:
        lines = [str(int(initial)), str(len(samples))] + [str(int(v)) for v in samples]
    res = subprocess.run([str(exe)], input="\n".join(lines) + "\n", capture_output=True, text=True,
                         check=True)
    out = res.stdout.split()
    assert len(out) == len(samples)
    if numeric in ("double", "float"):
        return np.array([float.fromhex(v) for v in out])
    return np.array([int(v) for v in out], dtype=np.int64)


def reference(shaper, fs, numeric, initial, samples):
    ref = ExportReference(round_to_grid(shaper, fs), numeric)
    ref.reset(initial)
    return ref, np.array([ref.push(v) for v in samples], dtype=np.float64 if numeric in (
        "double", "float") else np.int64)


@needs_cc
@pytest.mark.parametrize("name", ["zvd", "ei", "um_zv", "random5"])
def test_c_double_equals_python_streaming_and_offline(tmp_path, name):
    """Python offline (digitized) = Python streaming = compiled C, bit for bit in double."""
    sh, fs = shapers()[name], 500.0
    exe = build_c(tmp_path, sh, fs, "double")
    for sig_name, u in float_signals().items():
        stream = StreamingShaper(sh, fs)
        stream.reset(float(u[0]))
        py = np.array([stream.push(v) for v in u])
        c = run_c(exe, u[0], u, "double")
        np.testing.assert_array_equal(c, py, err_msg=f"{name} {sig_name}")
        offline = sh.digitized(1 / fs).shape(u, fs)[: u.size]
        assert np.max(np.abs(py - offline)) <= 1e-12 * np.max(np.abs(u)), (name, sig_name)
        _, ref = reference(sh, fs, "double", u[0], u)
        np.testing.assert_array_equal(ref, py)


@needs_cc
@pytest.mark.parametrize("name", ["zvd", "um_zv"])
def test_c_float_matches_binary32_reference(tmp_path, name):
    sh, fs = shapers()[name], 1000.0
    exe = build_c(tmp_path, sh, fs, "float")
    for sig_name, u in float_signals().items():
        u32 = u.astype(np.float32).astype(np.float64)
        c = run_c(exe, u32[0], u32, "float")
        _, ref = reference(sh, fs, "float", u32[0], u32)
        np.testing.assert_array_equal(c, ref, err_msg=f"{name} {sig_name}")
        stream = StreamingShaper(sh, fs, initial=u32[0])
        py = np.array([stream.push(v) for v in u32])
        # binary32: every product and sum rounded at 2^-24 relative; Σ|A| ≤ 3 for UM-ZV
        assert np.max(np.abs(c - py)) <= 8 * 2.0**-24 * np.sum(np.abs(sh.amplitudes)) * np.max(np.abs(u32))


@needs_cc
@pytest.mark.parametrize(
    "numeric,lo,hi",
    [("int32-q30", -(2**31), 2**31 - 1), ("int32-q30", -50_000, 600_000), ("uint16-q16", 0, 65535)],
)
@pytest.mark.parametrize("name", ["zvd", "ei", "um_zv", "random5"])
def test_c_fixed_point_exact_model_and_documented_bound(tmp_path, numeric, lo, hi, name):
    sh, fs = shapers()[name], 500.0
    if numeric == "uint16-q16" and sh.has_negative:
        with pytest.raises(SloshshaperError, match="negative and the unsigned fixed-point format"):
            export_c(sh, fs, numeric=numeric)
        return
    exe = build_c(tmp_path, sh, fs, numeric)
    for sig_name, u in int_signals(lo, hi).items():
        c = run_c(exe, u[0], u, numeric)
        ref_model, ref = reference(sh, fs, numeric, int(u[0]), [int(v) for v in u])
        np.testing.assert_array_equal(c, ref, err_msg=f"{name} {sig_name}")
        stream = StreamingShaper(sh, fs, initial=float(u[0]))
        exact = np.array([stream.push(float(v)) for v in u])
        if numeric == "int32-q30":  # saturation is part of the format
            exact = np.clip(exact, -(2.0**31), 2.0**31 - 1)
        bound = ref_model.quantization_bound(float(np.max(np.abs(u))))
        err = np.max(np.abs(c.astype(np.float64) - exact))
        # bound + float64 rounding of the exact reference itself
        assert err <= bound + 1e-12 * max(1.0, float(np.max(np.abs(u)))), (name, sig_name, err, bound)
        # a finished step lands exactly on its target (Σ q_i = 2^F)
        if sig_name == "step":
            assert c[-1] == u[-1]


def test_quantize_sum_exact_and_error_below_one_lsb():
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = rng.uniform(0, 1, rng.integers(1, 8))
        a /= a.sum()
        for f in (8, 16, 30):
            q = quantize_amplitudes(a, f)
            assert q.sum() == 1 << f
            assert np.all(np.abs(q - a * 2**f) < 1.0)
    q = quantize_amplitudes(np.array([1.0, -1.0, 1.0]), 30)
    assert q.tolist() == [2**30, -(2**30), 2**30]
    with pytest.raises(SloshshaperError, match="negative"):
        quantize_amplitudes(np.array([1.0, -1.0, 1.0]), 16, signed=False)


# ----------------------------------------------------------------------------- ST
def st_to_python(st_text):
    """Translate the Structured Text subset export_st emits into (declarations, compiled body)."""
    text = re.sub(r"\(\*.*?\*\)", "", st_text, flags=re.S)
    m = re.search(r"FUNCTION_BLOCK\s+(\w+)(.*)END_FUNCTION_BLOCK", text, flags=re.S)
    assert m, "no FUNCTION_BLOCK ... END_FUNCTION_BLOCK"
    inner = m.group(2)
    sections = re.findall(r"(VAR_INPUT|VAR_OUTPUT|VAR CONSTANT|VAR)\s*(.*?)END_VAR", inner, flags=re.S)
    body = inner[inner.rindex("END_VAR") + len("END_VAR"):]
    decls = {}
    for kind, block in sections:
        for line in filter(None, (ln.strip() for ln in block.split(";"))):
            name, _, rest = line.partition(":")
            typ, _, init = rest.partition(":=")
            typ, init = typ.strip(), init.strip()
            arr = re.match(r"ARRAY\[0\.\.(\d+)\] OF (\w+)", typ)
            if init.startswith("["):
                value = [float(v) if "." in v else int(v) for v in init[1:-1].split(",")]
            elif arr:
                value = [0.0] * (int(arr.group(1)) + 1)
            elif init:
                value = {"TRUE": True, "FALSE": False}.get(init, None)
                value = value if value is not None else (float(init) if "." in init else int(init))
            else:
                value = False if typ == "BOOL" else 0.0
            decls[name.strip()] = (kind, typ, value)
    py, depth = [], 0
    for raw in body.splitlines():
        s = raw.strip()
        if not s:
            continue
        s = s.replace(" OR ", " or ").replace(" AND ", " and ").replace("NOT ", "not ")
        s = re.sub(r"\bTRUE\b", "True", re.sub(r"\bFALSE\b", "False", s))
        if m := re.match(r"IF (.*) THEN$", s):
            py.append("    " * depth + f"if {m.group(1)}:")
            depth += 1
        elif s == "ELSE":
            py.append("    " * (depth - 1) + "else:")
        elif s == "END_IF;" or s == "END_FOR;":
            depth -= 1
        elif m := re.match(r"FOR (\w+) := (.*) TO (.*) DO$", s):
            py.append("    " * depth + f"for {m.group(1)} in range({m.group(2)}, ({m.group(3)}) + 1):")
            depth += 1
        elif m := re.match(r"(.*?) := (.*);$", s):
            py.append("    " * depth + f"{m.group(1)} = {m.group(2)}")
        else:
            raise AssertionError(f"untranslated ST line: {s!r}")
    assert depth == 0
    return m, decls, compile("\n".join(py), "<st>", "exec")


class STBlock:
    def __init__(self, st_text):
        _, decls, self.code = st_to_python(st_text)
        self.decls = decls
        self.ns = {k: (list(v[2]) if isinstance(v[2], list) else v[2]) for k, v in decls.items()}

    def __call__(self, setpoint, reset=False, initial=0.0):
        self.ns.update(rSetpoint=setpoint, bReset=reset, rInitial=initial)
        exec(self.code, {}, self.ns)
        return self.ns["rShaped"]


@pytest.mark.parametrize("name", ["zvd", "um_zv", "random5"])
def test_st_structure_and_impulse_table(name):
    sh, fs = shapers()[name], 250.0
    text = export_st(sh, fs, name="slosh")
    r = round_to_grid(sh, fs)
    assert re.search(r"^FUNCTION_BLOCK FB_slosh$", text, flags=re.M)
    assert text.rstrip().endswith("END_FUNCTION_BLOCK")
    for kw in ("VAR_INPUT", "VAR_OUTPUT", "VAR CONSTANT", "rSetpoint : LREAL", "bReset : BOOL",
               "rShaped : LREAL", f"SAMPLE_RATE_HZ : LREAL := {fs!r};",
               f"BUFFER_LEN : DINT := {r.buffer_len};"):
        assert kw in text, kw
    code = re.sub(r"\(\*.*?\*\)", "", text, flags=re.S)
    assert code.count("END_VAR") == 4
    assert len(re.findall(r"^\s*IF .* THEN$", code, flags=re.M)) == code.count("END_IF;") == 4
    assert len(re.findall(r"^\s*FOR .* DO$", code, flags=re.M)) == code.count("END_FOR;") == 2
    amps = re.search(r"aAmplitude : ARRAY\[0\.\.(\d+)\] OF LREAL := \[(.*?)\];", text)
    delays = re.search(r"aDelay : ARRAY\[0\.\.(\d+)\] OF DINT := \[(.*?)\];", text)
    assert int(amps.group(1)) == len(sh) - 1 and int(delays.group(1)) == len(sh) - 1
    assert [float(v) for v in amps.group(2).split(",")] == sh.amplitudes.tolist()  # exact round trip
    assert [int(v) for v in delays.group(2).split(",")] == r.delays_samples.tolist()
    assert re.search(rf"aHistory : ARRAY\[0\.\.{r.buffer_len - 1}\] OF LREAL", text)
    # every real literal has a decimal point (IEC 61131-3 real_literal)
    for lit in re.findall(r"(?<![\w.])(\d+(?:\.\d*)?(?:E-?\d+)?)(?![\w.])", amps.group(2)):
        assert "." in lit, lit


@pytest.mark.parametrize("name", ["zvd", "um_zv", "random5"])
def test_st_behaves_like_streaming_shaper(name):
    """Executing the ST body (translated statement by statement) gives the streaming output exactly."""
    sh, fs = shapers()[name], 250.0
    fb = STBlock(export_st(sh, fs))
    for sig_name, u in float_signals(300).items():
        stream = StreamingShaper(sh, fs, initial=float(u[0]))
        expected = [stream.push(v) for v in u]
        got = [fb(u[0], reset=True, initial=u[0])] + [fb(v) for v in u[1:]]
        assert got == expected, (name, sig_name)
    # first call without bReset: starts at rest at the current setpoint, no jump
    fb2 = STBlock(export_st(sh, fs))
    assert fb2(0.25) == pytest.approx(0.25, abs=1e-15)


def test_st_float_uses_real_and_refuses_fixed_point():
    sh = shapers()["zvd"]
    text = export_st(sh, 100.0, numeric="float")
    assert "rSetpoint : REAL" in text and "aHistory : ARRAY" in text and "OF LREAL :=" not in text
    amps = re.search(r"aAmplitude : ARRAY\[0\.\.2\] OF REAL := \[(.*?)\];", text).group(1)
    assert [np.float32(float(v)) for v in amps.split(",")] == [np.float32(a) for a in sh.amplitudes]
    with pytest.raises(SloshshaperError, match="not available for Structured Text"):
        export_st(sh, 100.0, numeric="int32-q30")


def test_c_header_contents():
    sh = make_shaper("zvd", F_HZ, ZETA)
    h, c = export_c(sh, 500.0, prefix="zvd_shaper")
    for text in ("#define ZVD_SHAPER_SAMPLE_RATE_HZ 500.0", "#define ZVD_SHAPER_N_IMPULSES 3u",
                 "#define ZVD_SHAPER_BUFFER_LEN 195u", "void zvd_shaper_init(zvd_shaper_state_t *s",
                 "d_i = round(t_i * fs)", "#ifndef ZVD_SHAPER_H", 'extern "C"'):
        assert text in h, text
    assert "malloc" not in c and "#include <" not in c
    table = re.search(r"zvd_shaper_amplitudes\[ZVD_SHAPER_N_IMPULSES\] = \{(.*?)\};", c).group(1)
    assert [float(v) for v in table.split(",")] == sh.amplitudes.tolist()
    assert "{0u, 97u, 194u}" in c
    hq, _ = export_c(sh, 500.0, numeric="int32-q30")
    assert "ZVD_SHAPER_FRAC_BITS 30" in hq and "Quantization: |y - y_exact| <= 0.5 LSB" in hq


def test_export_bad_inputs():
    sh = shapers()["zvd"]
    with pytest.raises(SloshshaperError, match="too low"):
        export_c(sh, 4.0)
    with pytest.raises(SloshshaperError, match="too low"):
        export_st(sh, 4.0)
    with pytest.raises(SloshshaperError, match="not a valid C/ST identifier"):
        export_c(sh, 100.0, prefix="9lives")
    with pytest.raises(SloshshaperError, match="unknown numeric format"):
        export_c(sh, 100.0, numeric="q15")


# ----------------------------------------------------------------------------- CLI
@pytest.fixture()
def zvd_json(tmp_path, capsys):
    assert main(["shaper", "zvd", "--freq", str(F_HZ), "--zeta", str(ZETA), "--json"]) == 0
    path = tmp_path / "zvd.json"
    path.write_text(capsys.readouterr().out)
    return path


@pytest.fixture()
def umzv_json(tmp_path, capsys):
    assert main(["shaper", "um_zv", "--freq", str(F_HZ), "--zeta", str(ZETA), "--json"]) == 0
    path = tmp_path / "umzv.json"
    path.write_text(capsys.readouterr().out)
    return path


def test_cli_json_and_round_trip(zvd_json, capsys, tmp_path):
    assert main(["export", str(zvd_json), "--format", "json", "--sample-rate", "500"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["name"] == "zvd" and obj["rounding"]["delays_samples"] == [0, 97, 194]
    assert obj["rounding"]["residual_rounded"] is not None
    back = tmp_path / "back.json"
    back.write_text(json.dumps(obj))
    assert load_shaper_file(back).shaper == load_shaper_file(zvd_json).shaper


def test_cli_csv_impulses(zvd_json, capsys):
    assert main(["export", str(zvd_json), "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    shaper = load_shaper_file(zvd_json).shaper
    assert [float(r["amplitude"]) for r in rows] == shaper.amplitudes.tolist()
    assert [float(r["time_s"]) for r in rows] == shaper.times_s.tolist()
    assert main(["export", str(zvd_json), "--format", "csv", "--sample-rate", "100"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [int(r["delay_samples"]) for r in rows] == [0, 19, 39]


def test_cli_csv_profile_reads_back(zvd_json, capsys, tmp_path):
    out = tmp_path / "move.csv"
    assert main(["export", str(zvd_json), "--format", "csv", "--sample-rate", "200", "--out", str(out),
                 "--profile", "scurve:distance=0.6,v=0.5,a=2,j=20", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["files"] == [str(out)]
    delay_s = round_to_grid(load_shaper_file(zvd_json).shaper, 200.0).delay_s  # 78 samples
    assert summary["profile"]["added_move_time_s"] == pytest.approx(delay_s)
    assert summary["profile"]["shaped_peak_acceleration_m_s2"] < summary["profile"]["peak_acceleration_m_s2"]
    prof = read_profile_csv(out)
    assert prof.x_m[-1] == pytest.approx(0.6, abs=1e-12)
    assert prof.duration_s == pytest.approx(summary["profile"]["shaped_move_time_s"], abs=0.01)


def test_cli_c_writes_two_files(zvd_json, capsys, tmp_path):
    base = tmp_path / "ctrl" / "zvd"
    base.parent.mkdir()
    assert main(["export", str(zvd_json), "--format", "c", "--sample-rate", "500", "--out", str(base)]) == 0
    out = capsys.readouterr().out
    assert f"wrote {base}.h" in out and f"wrote {base}.c" in out
    assert '#include "zvd.h"' in (tmp_path / "ctrl" / "zvd.c").read_text()
    assert sorted(p.name for p in base.parent.iterdir()) == ["zvd.c", "zvd.h"]
    # a trailing .c is dropped
    assert main(["export", str(zvd_json), "--format", "c", "--sample-rate", "500",
                 "--out", str(base) + ".c", "--numeric", "int32-q30"]) == 0
    assert "int32_t" in (tmp_path / "ctrl" / "zvd.h").read_text()


def test_cli_st_stdout(zvd_json, capsys):
    assert main(["export", str(zvd_json), "--format", "st", "--sample-rate", "100", "--name", "Slosh"]) == 0
    assert "FUNCTION_BLOCK FB_Slosh" in capsys.readouterr().out


def one_line_error(capsys, argv, match):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1, captured.err
    assert "Traceback" not in captured.err
    assert re.search(match, captured.err), captured.err
    return captured.err


def test_cli_bad_input(zvd_json, umzv_json, tmp_path, capsys):
    # sample rate too low for the shaper: ZVD impulses 0.194 s apart need ≥ 5.16 Hz
    one_line_error(capsys, ["export", str(zvd_json), "--format", "c", "--sample-rate", "4",
                            "--out", str(tmp_path / "x")], r"too low.*below one sample period")
    assert not (tmp_path / "x.h").exists() and not (tmp_path / "x.c").exists()
    one_line_error(capsys, ["export", str(zvd_json), "--format", "st", "--sample-rate", "5"], "too low")
    # negative amplitudes where the format cannot represent them
    one_line_error(capsys, ["export", str(umzv_json), "--format", "c", "--sample-rate", "500",
                            "--numeric", "uint16-q16", "--out", str(tmp_path / "u")],
                   "negative and the unsigned fixed-point format cannot represent it")
    assert not (tmp_path / "u.h").exists()
    # ...and formats that can
    assert main(["export", str(umzv_json), "--format", "c", "--sample-rate", "500",
                 "--numeric", "int32-q30", "--out", str(tmp_path / "u")]) == 0
    capsys.readouterr()
    # malformed shaper files
    bad = tmp_path / "bad.json"
    bad.write_text('{"amplitudes": [0.5, 0.5], "times": [0, 0.2]')
    one_line_error(capsys, ["export", str(bad), "--format", "csv"], r"not valid JSON.*line 1 column")
    bad.write_text('{"amplitudes": [0.5, 0.5]}')
    one_line_error(capsys, ["export", str(bad), "--format", "csv"], "has no 'times'")
    bad.write_text('{"amplitudes": [0.5, 0.6], "times": [0, 0.2]}')
    one_line_error(capsys, ["export", str(bad), "--format", "csv"], "must sum to 1")
    bad.write_text('{"amplitudes": ["a", 0.6], "times": [0, 0.2]}')
    one_line_error(capsys, ["export", str(bad), "--format", "csv"], "list of numbers")
    bad.write_text("[1, 2]")
    one_line_error(capsys, ["export", str(bad), "--format", "csv"], "JSON object")
    one_line_error(capsys, ["export", str(tmp_path / "none.json"), "--format", "csv"],
                   "cannot read shaper file")
    # option misuse
    one_line_error(capsys, ["export", str(zvd_json), "--format", "c", "--sample-rate", "100"], "needs --out")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "st"], "--sample-rate HZ is required")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "csv", "--sample-rate", "-3"], "must be > 0")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "csv", "--sample-rate", "fast"], "a number")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "c", "--sample-rate", "100", "--out",
                            str(tmp_path / "x"), "--profile", "trapezoid:distance=1,v=1,a=1"],
                   "--profile applies")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "csv", "--profile",
                            "trapezoid:distance=1,v=1,a=1"], "--sample-rate HZ is required for --profile")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "csv", "--sample-rate", "100",
                            "--profile", "trapezoid:distance=1"], "missing v, a")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "json", "--numeric", "float"],
                   "--numeric applies")
    one_line_error(capsys, ["export", str(zvd_json), "--format", "json", "--out",
                            str(tmp_path / "no" / "dir.json")], "does not exist")
    with pytest.raises(SystemExit) as exc:
        main(["export", str(zvd_json), "--format", "pdf"])
    assert exc.value.code == 2


def test_buffer_above_the_limit_is_refused(zvd_json, tmp_path, capsys):
    """Review finding: --sample-rate 1e9 exported a ~10^8-sample ring buffer with exit 0."""
    shaper = Shaper.from_dict(json.loads(zvd_json.read_text()))
    limit = export_mod.MAX_BUFFER_SAMPLES
    for fmt, extra in (("c", ["--out", str(tmp_path / "zz")]), ("st", [])):
        argv = ["export", str(zvd_json), "--format", fmt, "--sample-rate", "1e9", *extra]
        line = one_line_error(capsys, argv, "-sample buffer")
        n = round(shaper.duration * 1e9) + 1
        assert f"{n / 1e6:.3g} million-sample" in line and "limit is 1e6 samples" in line, line
        fs_max = float(re.search(r"use <= ([0-9.]+) MHz", line).group(1)) * 1e6
        assert round_to_grid(shaper, fs_max).buffer_len <= limit  # the advertised rate fits ...
        assert round_to_grid(shaper, fs_max * 1.01).buffer_len > limit  # ... and is close to the edge
        export_mod.export_st(shaper, fs_max)
    assert [p.name for p in tmp_path.iterdir()] == ["zvd.json"]  # no zz.h / zz.c
    with pytest.raises(SloshshaperError, match="exporter's limit"):
        export_mod.ExportReference(round_to_grid(shaper, 1e9))
