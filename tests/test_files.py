"""sloshshaper._files: the reason given when an output's directory is unusable."""

from __future__ import annotations

import pytest

from sloshshaper._errors import SloshshaperError
from sloshshaper._files import missing_directory, write_text


def test_parent_that_is_a_file_is_named_as_such(tmp_path):
    blocker = tmp_path / "f"
    blocker.write_text("x")
    for target in (blocker / "out.json", blocker / "a" / "b" / "out.json"):
        with pytest.raises(SloshshaperError, match=rf"cannot write {target}: {blocker} is not a directory$"):
            write_text(target, "y")
    assert [p.name for p in tmp_path.iterdir()] == ["f"]


def test_missing_parent_is_named_as_missing(tmp_path):
    target = tmp_path / "no" / "out.json"
    with pytest.raises(SloshshaperError, match=r"directory .*no does not exist$"):
        write_text(target, "y")
    assert missing_directory(tmp_path / "no") == f"directory {tmp_path / 'no'} does not exist"


def test_dev_null():
    assert missing_directory("/dev/null") == "/dev/null is not a directory"


# ----------------------------------------------------------------------------- directories
def _render(files: dict[str, str]):
    def render(stage):
        for name, text in files.items():
            (stage / name).parent.mkdir(parents=True, exist_ok=True)
            (stage / name).write_text(text)

    return render


def _names(d):
    return sorted(p.relative_to(d).as_posix() for p in d.rglob("*"))


def test_rerun_replaces_and_removes_only_its_own_files(tmp_path):
    from sloshshaper._files import MANIFEST, write_directory

    assert MANIFEST == ".sloshshaper-outputs.json"  # tests/test_outputs.py, test_signals.py use the name

    out = tmp_path / "out"
    write_directory(out, _render({"a.txt": "1", "sub/b.txt": "2"}))
    write_directory(out, _render({"c.txt": "3"}))
    assert _names(out) == [MANIFEST, "c.txt"]  # nothing of the first run's files is left
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no stage or old copy left


def test_files_the_writer_did_not_make_are_kept(tmp_path):
    from sloshshaper._files import MANIFEST, write_directory

    out = tmp_path / "out"
    write_directory(out, _render({"sub/x.txt": "1", "gone.txt": "g", "main.txt": "m1"}))
    (out / "user.txt").write_text("mine")
    (out / "sub" / "user2.txt").write_text("mine too")
    write_directory(out, _render({"sub/y.txt": "2", "main.txt": "m2"}))  # an earlier output: its own
    assert _names(out) == [MANIFEST, "main.txt", "sub", "sub/user2.txt", "sub/y.txt", "user.txt"]
    assert (out / "main.txt").read_text() == "m2" and (out / "user.txt").read_text() == "mine"
    # a file of the name of an output that the writer did not make is never replaced, not even forced
    (out / "new.txt").write_text("mine")
    with pytest.raises(SloshshaperError, match=r"new.txt exists and sloshshaper did not write it"):
        write_directory(out, _render({"new.txt": "theirs"}), force=True)
    assert (out / "new.txt").read_text() == "mine" and (out / "main.txt").read_text() == "m2"


def test_a_directory_that_is_not_an_earlier_output_needs_force(tmp_path):
    from sloshshaper._files import MANIFEST, check_directory, write_directory

    out = tmp_path / "out"
    out.mkdir()
    (out / "user.txt").write_text("mine")
    (out / "sub").mkdir()
    (out / "sub" / "user2.txt").write_text("mine too")
    for call in (lambda **k: check_directory(out, **k), lambda **k: write_directory(out, _render({}), **k)):
        with pytest.raises(SloshshaperError, match=r"it holds files that sloshshaper did not write "
                           r"\(sub/, user.txt\); give a new or empty directory, or pass force=True"):
            call()
    write_directory(out, _render({"sub2/y.txt": "2"}), force=True)
    assert _names(out) == [MANIFEST, "sub", "sub/user2.txt", "sub2", "sub2/y.txt", "user.txt"]
    with pytest.raises(SloshshaperError, match=r"sub exists and sloshshaper did not write it"):
        check_directory(out, force=True, names=("sub",))
    # another writer's manifest is not this one's
    with pytest.raises(SloshshaperError, match="sloshshaper report did not write"):
        check_directory(out, owner="sloshshaper report")


def test_failing_render_leaves_the_directory_as_it_was(tmp_path):
    from sloshshaper._files import MANIFEST, write_directory

    out = tmp_path / "out"
    write_directory(out, _render({"a.txt": "1"}))

    def boom(stage):
        (stage / "a.txt").write_text("half")
        raise OSError(28, "No space left on device")

    for _ in range(2):
        with pytest.raises(SloshshaperError, match=rf"cannot write {out}: No space left on device$"):
            write_directory(out, boom)
        assert (out / "a.txt").read_text() == "1"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
        assert _names(out) == [MANIFEST, "a.txt"]
    fresh = tmp_path / "fresh"
    with pytest.raises(SloshshaperError):
        write_directory(fresh, boom)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_check_directory_names_the_reason(tmp_path):
    from sloshshaper._files import check_directory

    blocker = tmp_path / "f"
    blocker.write_text("x")
    with pytest.raises(SloshshaperError, match=rf"cannot write the run to {blocker}: it exists and is not"):
        check_directory(blocker, what=f"the run to {blocker}")
    with pytest.raises(SloshshaperError, match=rf"{blocker} is not a directory$"):
        check_directory(blocker / "out")
    assert check_directory(tmp_path / "new") == tmp_path / "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]  # the probe is gone


def test_a_crafted_manifest_cannot_remove_files_outside_the_directory(tmp_path):
    import json

    from sloshshaper._files import MANIFEST, write_directory

    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "a.txt").write_text("keep me too")
    out = tmp_path / "out"
    out.mkdir()
    (out / "link").symlink_to(elsewhere)
    doc = {"written_by": "sloshshaper", "files": ["../victim.txt", str(victim), "link/a.txt"],
           "directories": ["link", ".."]}
    (out / MANIFEST).write_text(json.dumps(doc))
    write_directory(out, _render({"new.txt": "1"}), force=True)
    assert victim.read_text() == "keep me" and (elsewhere / "a.txt").read_text() == "keep me too"
    assert (out / "link").is_symlink() and (out / "new.txt").read_text() == "1"


@pytest.mark.parametrize("taken_by", ["directory", "fifo", "symlink"])
def test_a_rerun_never_stops_half_way_on_an_output_name_taken_by_a_non_file(tmp_path, taken_by):
    """Review finding (issue 16, defects 1/2/6): a rerun of `design --out` over an earlier output
    where one output name had become a directory replaced the files before it, then failed — a
    directory mixing two runs; a named pipe there was replaced by a regular file. Now every name is
    checked before the first file moves, and nothing of the earlier output changes."""
    import os

    from sloshshaper._files import write_directory

    out = tmp_path / "out"
    write_directory(out, _render({"a.json": "old a", "b.png": "old b", "c.csv": "old c"}))
    (out / "b.png").unlink()
    if taken_by == "directory":
        (out / "b.png").mkdir()
    elif taken_by == "fifo":
        os.mkfifo(out / "b.png")
    else:
        (tmp_path / "elsewhere").write_text("someone's")
        (out / "b.png").symlink_to(tmp_path / "elsewhere")
    kind = {"directory": "a directory", "fifo": "a named pipe", "symlink": "a symbolic link"}[taken_by]
    with pytest.raises(SloshshaperError, match=rf"b.png: it is {kind}, not a regular file"):
        write_directory(out, _render({"a.json": "new a", "b.png": "new b", "c.csv": "new c"}))
    assert (out / "a.json").read_text() == "old a" and (out / "c.csv").read_text() == "old c"
    assert (tmp_path / "elsewhere").read_text() == "someone's" if taken_by == "symlink" else True
    assert not [p for p in out.iterdir() if p.name.startswith(".") and "outputs" not in p.name]
