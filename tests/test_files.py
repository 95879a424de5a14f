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


def test_directory_is_replaced_whole_without_entries(tmp_path):
    from sloshshaper._files import write_directory

    out = tmp_path / "out"
    write_directory(out, _render({"a.txt": "1", "sub/b.txt": "2"}))
    write_directory(out, _render({"c.txt": "3"}))
    assert sorted(p.name for p in out.iterdir()) == ["c.txt"]  # nothing left from the first run
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no stage or old copy left


def test_directory_entries_replace_only_what_the_writer_owns(tmp_path):
    from sloshshaper._files import write_directory

    out = tmp_path / "out"
    owned = ("sub", "gone.txt", "main.txt")
    write_directory(out, _render({"sub/x.txt": "1", "gone.txt": "g", "main.txt": "m1"}), entries=owned)
    (out / "user.txt").write_text("mine")
    write_directory(out, _render({"sub/y.txt": "2", "main.txt": "m2"}), entries=owned)
    assert sorted(p.name for p in out.iterdir()) == ["main.txt", "sub", "user.txt"]
    assert [p.name for p in (out / "sub").iterdir()] == ["y.txt"]
    assert (out / "main.txt").read_text() == "m2" and (out / "user.txt").read_text() == "mine"


def test_failing_render_leaves_the_directory_as_it_was(tmp_path):
    from sloshshaper._files import write_directory

    out = tmp_path / "out"
    write_directory(out, _render({"a.txt": "1"}))

    def boom(stage):
        (stage / "a.txt").write_text("half")
        raise OSError(28, "No space left on device")

    for entries in (None, ("a.txt",)):
        with pytest.raises(SloshshaperError, match=rf"cannot write {out}: No space left on device$"):
            write_directory(out, boom, entries=entries)
        assert (out / "a.txt").read_text() == "1"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
        assert [p.name for p in out.iterdir()] == ["a.txt"]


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
