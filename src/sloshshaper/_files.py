"""Output files and directories are written whole or not at all.

Each file writer renders into a temporary file in the target's directory and then renames
it over the target (``os.replace`` is atomic on POSIX), so an interrupted run or a
failing renderer never leaves a half-written file behind. :func:`write_directory` does
the same for a directory of outputs (``design --out``, ``report --out``).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sloshshaper._errors import SloshshaperError

__all__ = [
    "atomic_write", "check_directory", "check_figure_path", "missing_directory", "write_bytes",
    "write_directory", "write_json", "write_text",
]


def missing_directory(parent: str | os.PathLike[str]) -> str:
    """Why ``parent`` (not a directory) cannot hold a new file, for an error message.

    ``"/dev/null is not a directory"`` when ``parent`` or one of its ancestors exists as
    something other than a directory, else ``"directory PARENT does not exist"``.

    Parameters
    ----------
    parent : str or os.PathLike
        The directory a file was to be written into.

    Returns
    -------
    str
        The reason, to put after ``"cannot write PATH: "``.

    Examples
    --------
    >>> missing_directory("/dev/null")
    '/dev/null is not a directory'
    """
    p = Path(parent)
    for q in (p, *p.parents):
        if q.exists() or q.is_symlink():
            if not q.is_dir():
                return f"{q} is not a directory"
            break
    return f"directory {p} does not exist"


def atomic_write(path: str | os.PathLike[str], render: Callable[[Path], None]) -> Path:
    """Call ``render(tmp_path)`` and move the result to ``path``.

    Raises :class:`SloshshaperError` naming the path when it is an existing directory
    (``cannot write DIR: it is a directory``), or its directory does not exist or cannot
    be written.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced if it exists).
    render : callable
        ``render(tmp_path)`` writes the whole file to ``tmp_path``, a new file in the same
        directory with the same suffix; whatever it raises propagates, and the temporary
        file is removed.

    Returns
    -------
    pathlib.Path
        ``path``, now holding what ``render`` wrote (mode ``0o666 & ~umask``).

    Raises
    ------
    SloshshaperError
        If ``path`` is a directory, or its directory does not exist or cannot be written.
    """
    target = Path(path)
    if target.is_dir():
        raise SloshshaperError(f"cannot write {target}: it is a directory")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise SloshshaperError(f"cannot write {target}: {missing_directory(parent)}")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=parent)
    except OSError as exc:
        raise SloshshaperError(f"cannot write {target}: {exc.strerror}") from None
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    try:
        render(tmp_path)
        os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes 0600; outputs get the usual mode
        os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return target


def check_figure_path(path: str | os.PathLike[str]) -> str:
    """Return the figure format of ``path`` (its suffix, lower case) or refuse the name.

    The accepted formats are those matplotlib can write
    (``FigureCanvasBase.get_supported_filetypes()``: png, pdf, svg, eps, ps, jpg, ...);
    matplotlib is imported here, lazily, only when a figure was asked for. Commands call
    this before any computation or other output, so a bad ``--plot`` name costs one line
    (exit 2) and leaves nothing written.

    Parameters
    ----------
    path : str or os.PathLike
        The figure file that will be written.

    Returns
    -------
    str
        The format, e.g. ``"png"``, to pass to ``savefig(format=...)``.

    Raises
    ------
    SloshshaperError
        If ``path`` has no suffix or one matplotlib cannot write (the message lists the
        accepted ones).

    Examples
    --------
    >>> check_figure_path("out/fig.PDF")
    'pdf'
    """
    from matplotlib.backend_bases import FigureCanvasBase

    supported = FigureCanvasBase.get_supported_filetypes()
    hint = "use .png, .pdf, .svg (or " + ", ".join(f".{e}" for e in sorted(supported)
                                                   if e not in ("png", "pdf", "svg")) + ")"
    target = Path(path)
    suffix = target.suffix
    if not suffix or suffix == ".":
        raise SloshshaperError(f"cannot write {target}: no file suffix to choose the figure format; {hint}")
    fmt = suffix[1:].lower()
    if fmt not in supported:
        raise SloshshaperError(f"cannot write {target}: unknown figure format {suffix!r}; {hint}")
    return fmt


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced if it exists).
    data : bytes
        The file's content.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SloshshaperError
        As :func:`atomic_write`.
    """
    return atomic_write(path, lambda p: p.write_bytes(data))


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced if it exists).
    text : str
        The file's content.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SloshshaperError
        As :func:`atomic_write`.
    """
    return atomic_write(path, lambda p: p.write_text(text, encoding="utf-8"))


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as indented JSON to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced if it exists).
    obj : object
        JSON-serializable data (no NaN or infinity), written with a 2-space indent and a
        final newline.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SloshshaperError
        As :func:`atomic_write`.
    ValueError
        If ``obj`` holds NaN or infinity (``json.dumps(allow_nan=False)``).
    TypeError
        If ``obj`` holds something JSON cannot represent.
    """
    return write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


# ----------------------------------------------------------------------------- directories
def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def _stage_parent(target: Path, what: str, inside: bool) -> Path:
    """Where the stage of ``target`` goes: inside it (``inside`` and it exists) or beside it."""
    if target.exists() or target.is_symlink():
        if not target.is_dir():
            raise SloshshaperError(f"cannot write {what}: it exists and is not a directory")
        if inside:
            return target
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        why = missing_directory(parent)
        hint = "" if why.endswith("is not a directory") else " (create it first)"
        raise SloshshaperError(f"cannot write {what}: {why}{hint}")
    return parent


def _make_stage(target: Path, what: str, inside: bool) -> Path:
    parent = _stage_parent(target, what, inside)
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{target.name or 'out'}.tmp-", dir=parent))
    except OSError as exc:
        raise SloshshaperError(f"cannot write {what}: {exc.strerror or exc}") from None
    os.chmod(stage, 0o777 & ~_umask())  # mkdtemp makes it private; outputs get mkdir's mode
    return stage


def check_directory(
    out_dir: str | os.PathLike[str], *, what: str | None = None, entries: Sequence[str] | None = None
) -> Path:
    """Fail early (before a long computation) unless :func:`write_directory` can write ``out_dir``.

    Makes and removes the staging directory the writer would make, with a probe file in it.

    Parameters
    ----------
    out_dir : path
        The directory :func:`write_directory` will be given.
    what : str, optional
        What is written, for the message (``"the report to DIR"``); default ``out_dir``.
    entries : sequence of str, optional
        As for :func:`write_directory` (given: an existing ``out_dir`` is written into).

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        ``cannot write WHAT: REASON`` (``WHAT`` defaults to ``out_dir``): ``out_dir``
        exists and is not a directory, its parent is missing or a file, or it cannot be
        written.
    """
    target = Path(out_dir)
    label = str(target) if what is None else what
    stage = _make_stage(target, label, inside=entries is not None)
    try:
        (stage / "probe").write_bytes(b"ok")
    except OSError as exc:
        raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return target


def _replace_entries(stage: Path, target: Path, entries: Sequence[str]) -> None:
    """Move each of ``entries`` from ``stage`` over ``target``'s, in order; the old ones go aside."""
    old = stage / ".old"
    old.mkdir()
    for name in entries:
        new, cur = stage / name, target / name
        if new.exists() and not new.is_dir():
            if cur.is_dir():
                os.rename(cur, old / name)
            os.replace(new, cur)  # a file: atomic, never missing
            continue
        if cur.exists() or cur.is_symlink():
            os.rename(cur, old / name)
        if new.exists():
            os.rename(new, cur)


def _replace_whole(stage: Path, target: Path) -> None:
    """Rename ``stage`` to ``target``; an existing ``target`` is set aside first and then removed."""
    old = None
    if target.is_dir():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=stage.parent))
        os.rename(target, old / target.name)  # aside (same file system: atomic)
    try:
        os.rename(stage, target)
    except BaseException:
        if old is not None:
            os.rename(old / target.name, target)
            shutil.rmtree(old, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_directory(
    out_dir: str | os.PathLike[str],
    render: Callable[[Path], None],
    *,
    what: str | None = None,
    entries: Sequence[str] | None = None,
) -> Path:
    """Call ``render(stage)`` to fill a new directory, then make it ``out_dir``, whole or not at all.

    The stage is made on the same file system (mode ``0o777 & ~umask``, like ``mkdir``).
    When ``out_dir`` does not exist the stage is made beside it and renamed to it (one
    atomic rename). When it exists:

    - ``entries=None``: ``out_dir`` is replaced as a whole (the old one renamed aside,
      the stage renamed in, the old one removed), so it holds exactly the files of this
      run;
    - ``entries`` names the outputs the writer owns: the stage is made inside
      ``out_dir`` and each entry, in the order given (put the one a reader opens last),
      replaces the old entry of that name, or removes it when ``render`` did not make
      it; other files in ``out_dir`` are kept.

    A failing ``render`` removes the stage and leaves ``out_dir`` as it was.

    Parameters
    ----------
    out_dir : path
        The output directory.
    render : callable
        ``render(stage)`` writes every output into the empty directory ``stage``.
    what : str, optional
        What is written, for error messages (``"the report to DIR"``); default ``out_dir``.
    entries : sequence of str, optional
        The names in ``out_dir`` the writer owns (see above); None: the whole directory.

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        ``cannot write WHAT: REASON`` (``WHAT`` defaults to ``out_dir``) for any
        :class:`OSError`; other exceptions of ``render`` propagate unchanged.
    """
    target = Path(out_dir)
    label = str(target) if what is None else what
    inside = entries is not None and target.is_dir()
    stage = _make_stage(target, label, inside=inside)
    try:
        render(stage)
        if inside:
            _replace_entries(stage, target, entries or ())
        else:
            _replace_whole(stage, target)
    except OSError as exc:
        shutil.rmtree(stage, ignore_errors=True)
        raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    shutil.rmtree(stage, ignore_errors=True)  # inside out_dir: what is left of it (.old)
    return target
