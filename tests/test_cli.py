"""The command line: exit codes, no tracebacks, and a start-up that imports only what it runs."""

import json
import os
import subprocess
import sys

import pytest

from sloshshaper.cli import _BLAS_THREAD_ENV, COMMANDS, build_parser, main


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert "sloshshaper" in capsys.readouterr().out


def test_no_command_exits_2():
    assert main([]) == 2


def test_no_command_prints_the_usage_and_the_commands_in_a_few_lines(capsys):
    assert main([]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.splitlines()
    assert lines[0].startswith("usage: sloshshaper") and len(lines) <= 4
    assert lines[1] == "commands: " + ", ".join(cmd.name for cmd in COMMANDS)


def test_static_command_table_says_what_each_module_says():
    """--help lists the commands from COMMANDS: each line must be the module's own help."""
    listed = build_parser().format_help()
    for cmd in COMMANDS:
        assert build_parser(cmd.name).format_help() == listed, cmd.name


def _loaded_after(argv: list[str], also: tuple[str, ...] = ()) -> dict:
    """Run ``main(argv)`` in a fresh interpreter; the exit code and which heavy modules (and ``also``)
    it imported."""
    code = (
        "import json, sys\n"
        "from sloshshaper.cli import main\n"
        "try:\n"
        f"    rc = main({argv!r})\n"
        "except SystemExit as exc:\n"
        "    rc = exc.code\n"
        "heavy = ('scipy.optimize', 'scipy.integrate', 'scipy.signal', 'scipy.linalg', 'numba', 'pymoo',\n"
        f"         'matplotlib', *{also!r})\n"
        "mods = sorted(m for m in sys.modules if m.startswith('sloshshaper.cli.') or m in heavy)\n"
        "sys.stderr.write(json.dumps({'rc': rc, 'modules': mods}))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         check=True)
    return json.loads(res.stderr.splitlines()[-1])


def test_help_imports_no_command_module_and_nothing_heavy():
    got = _loaded_after(["--help"], also=("numpy", "scipy"))
    assert got == {"rc": 0, "modules": []}


def test_a_command_imports_only_its_module():
    got = _loaded_after(["shaper", "zv", "--freq", "2.5", "--zeta", "0.02"])
    assert got == {"rc": 0, "modules": ["sloshshaper.cli._args", "sloshshaper.cli.shaper"]}
    got = _loaded_after(["rig", "list"])
    assert got == {"rc": 0, "modules": ["sloshshaper.cli._args", "sloshshaper.cli.rig"]}


def test_parsing_a_command_with_axis_imports_no_rig():
    # the --axis help (the ServoAxis defaults) is built when shown: parsing `report` imports neither the
    # rig nor numpy, so its render worker starts before them; a bad --sections stops it right after parsing
    got = _loaded_after(["report", "--sections", "99"], also=("numpy", "sloshshaper.rig"))
    assert got == {"rc": 2, "modules": ["sloshshaper.cli._args", "sloshshaper.cli.report"]}


def test_the_axis_help_shows_the_servo_defaults(capsys):
    from sloshshaper.rig.axis import ServoAxis

    with pytest.raises(SystemExit):
        main(["report", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    d = ServoAxis()
    assert f"Kv {d.kv_per_s:g} 1/s" in text and f"{d.moving_mass_kg:g} kg" in text


def test_console_script_exit_codes_and_output():
    """python -m sloshshaper runs console_main (flush, then os._exit): same codes and output as main."""
    def run(*argv: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "sloshshaper", *argv], capture_output=True, text=True,
                              timeout=120, check=False)

    ok = run("shaper", "zv", "--freq", "2.5", "--zeta", "0.02", "--json")
    assert ok.returncode == 0 and json.loads(ok.stdout)["name"] == "zv"
    bad = run("shaper", "zv", "--freq", "-1", "--zeta", "0.02")
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1
    assert run().returncode == 2
    assert run("--help").returncode == 0
    usage = run("--no-such-option")
    assert usage.returncode == 2 and "error" in usage.stderr


#: run in a child as the console script runs: console_main, with main replaced by a probe that prints
#: OPENBLAS_NUM_THREADS, whether numpy was imported before it (then the setting would be too late), and
#: the thread counts numpy's and scipy's OpenBLAS (the wheels' bundled libraries; the engine's linear
#: algebra calls scipy's) report once imported ("?" where a library is not found: another build)
_BLAS_PROBE = """
import ctypes, glob, os, sys
import sloshshaper.cli as cli

def threads(package, pattern, symbol):
    libs = glob.glob(os.path.join(os.path.dirname(package.__path__[0]), package.__name__ + ".libs", pattern))
    get = getattr(ctypes.CDLL(libs[0]), symbol, None) if libs else None
    return get() if get else "?"

def probe():
    early = "numpy" in sys.modules or "scipy" in sys.modules
    import numpy, scipy.linalg
    print(os.environ.get("OPENBLAS_NUM_THREADS"), early,
          threads(numpy, "libscipy_openblas64_*", "scipy_openblas_get_num_threads64_"),
          threads(scipy, "libscipy_openblas-*", "scipy_openblas_get_num_threads"))
    return 0

cli.main = probe
cli.console_main()
"""


@pytest.mark.parametrize(
    ("given", "seen"),
    [({}, "1 False"), ({"OPENBLAS_NUM_THREADS": "2"}, "2 False"), ({"OMP_NUM_THREADS": "2"}, "None False")],
)
def test_console_script_runs_one_blas_thread_unless_the_user_chose(given, seen):
    """The console script sets OPENBLAS_NUM_THREADS=1 before numpy loads (its idle pool threads spin and
    take a CPU from the engine and the render worker), and leaves a count the user chose alone."""
    env = {k: v for k, v in os.environ.items() if k not in _BLAS_THREAD_ENV}
    out = subprocess.run([sys.executable, "-c", _BLAS_PROBE], env={**env, **given}, capture_output=True,
                         text=True, timeout=120, check=True).stdout.split()
    assert " ".join(out[:2]) == seen
    if not given:
        assert set(out[2:]) <= {"1", "?"}  # numpy's and scipy's OpenBLAS themselves run one thread


def test_unknown_command_one_line_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["no-such-command"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_atomic_write_leaves_no_partial_file_and_normal_mode(tmp_path):
    import os

    from sloshshaper._files import atomic_write, write_text

    target = tmp_path / "out.txt"

    def boom(path):
        path.write_text("half")
        raise RuntimeError("renderer failed")

    with pytest.raises(RuntimeError):
        atomic_write(target, boom)
    assert list(tmp_path.iterdir()) == []
    write_text(target, "whole\n")
    umask = os.umask(0)
    os.umask(umask)
    assert target.read_text() == "whole\n"
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask


def test_write_into_missing_directory_is_a_clear_error(tmp_path):
    from sloshshaper import SloshshaperError
    from sloshshaper._files import write_text

    with pytest.raises(SloshshaperError, match="does not exist"):
        write_text(tmp_path / "nope" / "x.txt", "x")


def test_library_errors_speak_in_parameters_and_the_cli_in_flags(tmp_path, capsys):
    from sloshshaper import SloshshaperError
    from sloshshaper.design.run import design
    from sloshshaper.io.export import export_st
    from sloshshaper.rig import preset
    from sloshshaper.shapers import make_shaper

    with pytest.raises(SloshshaperError, match="got n_impulses=3;") as lib:
        design(preset("thesis-lab"), "zv", n_impulses=3)
    assert "--" not in str(lib.value)
    with pytest.raises(SloshshaperError, match="numeric='int32-q30' is not available") as lib:
        export_st(make_shaper("zvd", 2.5, 0.02), 100.0, numeric="int32-q30")
    assert "--" not in str(lib.value)

    def cli_error(argv):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1
        return err

    assert "got --impulses 3; use 'custom' or 'dl'" in cli_error(["design", "zv", "--impulses", "3"])
    assert "pass --negative to design" in cli_error(["design", "zvd", "--amp-bounds=-0.5:1"])
    shaper = tmp_path / "zvd.json"
    assert main(["shaper", "zvd", "--freq", "2.5", "--zeta", "0.02", "--json"]) == 0
    shaper.write_text(capsys.readouterr().out)
    export = ["export", str(shaper), "--format", "st"]
    assert "--numeric int32-q30 is not available" in cli_error([*export, "--sample-rate", "100", "--numeric",
                                                                 "int32-q30"])
    assert "error: --sample-rate 1e9 Hz needs a" in cli_error([*export, "--sample-rate", "1e9"])


def test_in_flags_rewords_terms_only():
    from sloshshaper.cli._args import in_flags

    words = {"allow_negative=True": "--negative", "n_impulses=": "--impulses", "(heights)": "(--heights)"}
    assert in_flags("got n_impulses=3; or n_impulses='5'", words) == "got --impulses 3; or --impulses 5"
    assert in_flags("pass allow_negative=True (heights)", words) == "pass --negative (--heights)"
    assert in_flags("my_n_impulses=3 and the heights", words) == "my_n_impulses=3 and the heights"
