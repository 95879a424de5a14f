"""Checks shared by the command-line tests: bad input is refused with one line on stderr and exit 2."""

from sloshshaper.cli import main


def refused(capsys, argv, *words):
    """Exit 2, one line on stderr naming every word, nothing on stdout; returns the stderr text."""
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)
    return err
