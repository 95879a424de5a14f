"""Issue 16, defects 1, 2 and 6: a command writes only the files it names, never over a user's files.

- 1: a directory output (``design --out``, ``report --out``) never deletes or replaces a
  file it did not write (its manifest lists what it wrote), also for ``--out .``;
- 2: only a regular file is replaced: a named pipe, a device (through a symbolic link
  to /dev/null) or a directory is refused and stays what it was;
- 6: outputs of one command appear together or not at all: every path is checked before
  the first write (C header and source, CSV and plot, tuned TOML and plot).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from sloshshaper._errors import SloshshaperError
from sloshshaper._files import write_text
from sloshshaper.cli import main

MANIFEST = ".sloshshaper-outputs.json"  # sloshshaper._files.MANIFEST (test_files checks the name)


def _one_line_error(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, err
    return err


def _tree(d: Path) -> dict[str, bytes | None]:
    return {p.relative_to(d).as_posix(): (p.read_bytes() if p.is_file() else None) for p in d.rglob("*")}


@pytest.fixture(scope="module")
def small_design():
    from sloshshaper.design import design
    from sloshshaper.design.plants import LinearPlant

    return design(LinearPlant(time_resolution_s=0.01), "zv", time_bounds_s=(0.05, 0.4))


# ----------------------------------------------------------------------------- defect 1
def test_design_out_keeps_an_unrelated_file(tmp_path, capsys):
    results = tmp_path / "results"
    results.mkdir()
    (results / "notes.txt").write_text("my notes")
    _one_line_error(capsys, ["design", "zv", "--out", str(results)], "notes.txt", "--force")
    assert _tree(results) == {"notes.txt": b"my notes"}


@pytest.mark.parametrize("how", [".", "absolute"])
def test_design_out_cwd_does_not_empty_it(tmp_path, monkeypatch, capsys, how):
    (tmp_path / "thesis.tex").write_text("chapter 1")
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "run.csv").write_text("t,x\n")
    before = _tree(tmp_path)
    monkeypatch.chdir(tmp_path)
    out = "." if how == "." else os.getcwd()
    _one_line_error(capsys, ["design", "zv", "--out", out], "did not write", "thesis.tex")
    assert _tree(tmp_path) == before


def test_report_out_dot_keeps_the_users_figures_and_csvs(tmp_path, monkeypatch, capsys):
    for sub, name in (("figures", "mine.png"), ("csv", "mine.csv")):
        (tmp_path / sub).mkdir()
        (tmp_path / sub / name).write_bytes(b"user data")
    before = _tree(tmp_path)
    monkeypatch.chdir(tmp_path)
    _one_line_error(capsys, ["report", "--quick", "--sections", "1", "--out", "."], "did not write")
    assert _tree(tmp_path) == before


def test_design_into_the_current_directory_and_again(tmp_path, monkeypatch, small_design):
    """``--out .`` used to fail after the whole design ("Device or resource busy") and leave ``..old.*``."""
    from sloshshaper.design.output import check_out_dir, write_outputs

    monkeypatch.chdir(tmp_path)
    for _ in range(2):  # the second run replaces the first one's files
        check_out_dir(".")
        write_outputs(small_design, ".")
    names = sorted(p.name for p in tmp_path.iterdir())
    assert {"shaper.json", "result.json", "history.csv", MANIFEST} <= set(names)
    assert not [n for n in names if n.startswith(".") and n != MANIFEST]  # no stage, no ..old.*
    assert not [n for n in os.listdir(tmp_path.parent) if n.startswith(f".{tmp_path.name}")]


def test_rerun_replaces_its_own_files_and_force_keeps_others(tmp_path, small_design):
    from sloshshaper.design.output import write_outputs

    out = tmp_path / "out"
    write_outputs(small_design, out)
    (out / "result.json").write_text("stale")
    write_outputs(small_design, out)  # its own file: replaced
    assert (out / "result.json").read_text().startswith("{")
    (out / "notes.txt").write_text("mine")  # added to an earlier output: kept
    write_outputs(small_design, out)
    assert (out / "notes.txt").read_text() == "mine"
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(SloshshaperError, match=r"notes\.txt"):
        write_outputs(small_design, other)
    write_outputs(small_design, other, force=True)
    assert (other / "notes.txt").read_text() == "mine" and (other / "shaper.json").exists()
    # a report may not take over a design's directory: those files are not the report's
    from sloshshaper.report.output import check_writable

    with pytest.raises(SloshshaperError, match="sloshshaper report did not write"):
        check_writable(out)


def test_a_new_directory_appears_whole(tmp_path):
    from sloshshaper._files import write_directory

    out = tmp_path / "new"

    def render(stage):
        (stage / "a.txt").write_text("1")
        assert not out.exists()  # nothing visible before the end

    write_directory(out, render, owner="t")
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "a.txt"]


# ----------------------------------------------------------------------------- defect 2
def test_named_pipe_is_refused_and_stays_a_pipe(tmp_path, capsys):
    fifo = tmp_path / "F"
    os.mkfifo(fifo)
    _one_line_error(capsys, ["simulate", "--csv", str(fifo)], f"cannot write {fifo}: it is a named pipe")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["F"]


def test_link_to_a_device_is_refused_and_the_link_kept(tmp_path, capsys):
    link = tmp_path / "null"
    link.symlink_to("/dev/null")
    _one_line_error(capsys, ["simulate", "--csv", str(link)], "it is a character device")
    assert link.is_symlink() and os.readlink(link) == "/dev/null"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    with pytest.raises(SloshshaperError, match="character device, not a regular file"):
        write_text(link, "x")


def test_link_to_a_regular_file_writes_the_file_and_keeps_the_link(tmp_path):
    real = tmp_path / "real.csv"
    real.write_text("old")
    real.chmod(0o640)
    link = tmp_path / "link.csv"
    link.symlink_to(real.name)
    write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"
    assert stat.S_IMODE(real.stat().st_mode) == 0o640  # an existing file keeps its permissions


# ----------------------------------------------------------------------------- defect 6
def _shaper_file(tmp_path, capsys) -> Path:
    assert main(["shaper", "zvd", "--freq", "0.8", "--zeta", "0.01", "--json"]) == 0
    p = tmp_path / "zvd.json"
    p.write_text(capsys.readouterr().out)
    return p


def test_c_header_is_not_written_without_its_source(tmp_path, capsys):
    shaper = _shaper_file(tmp_path, capsys)
    (tmp_path / "X.c").mkdir()
    _one_line_error(capsys, ["export", str(shaper), "--format", "c", "--sample-rate", "500",
                             "--out", str(tmp_path / "X")], "X.c: it is a directory")
    assert not (tmp_path / "X.h").exists()


def test_simulate_csv_is_not_written_when_the_plot_cannot_be(tmp_path, capsys):
    (tmp_path / "fig.png").mkdir()
    csv = tmp_path / "a.csv"
    _one_line_error(capsys, ["simulate", "--csv", str(csv), "--plot", str(tmp_path / "fig.png")],
                    "fig.png: it is a directory")
    assert not csv.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.png"]


def test_simulate_same_file_twice_is_refused(tmp_path, capsys):
    p = tmp_path / "x.png"
    _one_line_error(capsys, ["simulate", "--csv", str(p), "--plot", str(p)], "twice")
    assert not p.exists()


def test_fit_toml_is_not_written_when_the_plot_cannot_be(tmp_path, capsys):
    from sloshshaper.analysis.fit import synthetic_run
    from sloshshaper.io.runs import write_run
    from sloshshaper.rig import preset

    run = tmp_path / "run.csv"
    write_run(run, synthetic_run(preset("thesis-lab"), distance_m=0.3, duration_s=3.0, seed=1), counts=True)
    (tmp_path / "cmp.png").mkdir()
    tuned = tmp_path / "tuned.toml"
    _one_line_error(capsys, ["fit", str(run), "--params", "t1", "--max-nfev", "2", "--out", str(tuned),
                             "--plot", str(tmp_path / "cmp.png")], "cmp.png: it is a directory")
    assert not tuned.exists()


def test_a_failing_render_leaves_every_earlier_output_as_it_was(tmp_path):
    from sloshshaper._files import write_files

    a, b = tmp_path / "a.csv", tmp_path / "b.png"
    a.write_text("previous")

    def boom(p):
        p.write_text("half")
        raise RuntimeError("plot failed")

    with pytest.raises(RuntimeError):
        write_files([(a, lambda p: p.write_text("new")), (b, boom)])
    assert a.read_text() == "previous" and not b.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]  # no temporaries
    write_files([(a, lambda p: p.write_text("new")), (b, lambda p: p.write_text("png"))])
    assert a.read_text() == "new" and b.read_text() == "png"


def test_an_output_that_is_the_commands_input_is_refused(tmp_path, capsys, monkeypatch):
    """Review finding (issue 16, "a user's files are never lost"): `fit run.csv --out run.csv`
    replaced the recorded measurement with the tuned TOML, and `export s.json --format json --out
    s.json` its own input; now both refuse before any work and leave the input as it was."""
    from sloshshaper.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["shaper", "zv", "--freq", "2.5", "--zeta", "0.02", "--json"]) == 0
    (tmp_path / "s.json").write_text(capsys.readouterr().out)
    assert main(["simulate", "--csv", "run.csv", "--duration", "3"]) in (0, 1)
    capsys.readouterr()
    before = {p: (tmp_path / p).read_bytes() for p in ("s.json", "run.csv")}
    for argv in (["fit", "run.csv", "--params", "t1", "--out", "run.csv"],
                 ["export", "s.json", "--format", "json", "--out", "./s.json"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "it is an input of this command" in err, err
    assert {p: (tmp_path / p).read_bytes() for p in before} == before
