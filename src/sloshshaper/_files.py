"""Output files and directories are written whole or not at all.

Each file writer renders into a temporary file in the target's directory and then renames
it over the target (``os.replace`` is atomic on POSIX), so an interrupted run or a
failing renderer never leaves a half-written file behind. :func:`write_directory` does
the same for a directory of outputs (``design --out``, ``report --out``).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import stat
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sloshshaper._errors import SloshshaperError
from sloshshaper._signals import deferred  # light: signal, threading, contextlib

__all__ = [
    "MANIFEST", "atomic_write", "check_directory", "check_figure_path", "check_file", "check_files",
    "missing_directory", "write_bytes", "write_directory", "write_files", "write_json", "write_text",
]


def missing_directory(parent: str | os.PathLike[str]) -> str:
    """Why ``parent`` (not a directory) cannot hold a new file, for an error message.

    ``"/dev/null is not a directory"`` when ``parent`` or one of its ancestors exists as
    something other than a directory, else ``"directory PARENT does not exist"``.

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


_KINDS = (
    (stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a named pipe"), (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"),
)


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def check_file(path: str | os.PathLike[str]) -> Path:
    """Refuse ``path`` as an output file unless it is missing or a regular file in a directory.

    Only a regular file is ever replaced: a directory, named pipe, device or socket at
    ``path`` (or at the end of the symbolic link ``path`` is) is refused, so
    ``--csv /dev/null`` never turns the device into a file.

    Parameters
    ----------
    path : path
        The output file a command was given.

    Returns
    -------
    Path
        Where the file is written: ``path``, or the file a symbolic link ``path``
        points to (the link is kept).

    Raises
    ------
    SloshshaperError
        ``cannot write PATH: it is a named pipe, not a regular file (only a regular file is
        replaced)`` and the like; ``cannot write PATH: directory D does not exist``.

    Examples
    --------
    >>> try:
    ...     check_file("/dev/null")
    ... except SloshshaperError as exc:
    ...     print(str(exc).split(",")[0])
    cannot write /dev/null: it is a character device
    """
    given = Path(path)
    target = Path(os.path.realpath(given)) if given.is_symlink() else given
    shown = str(given) if target == given else f"{given} (-> {target})"
    try:
        mode: int | None = os.stat(target).st_mode
    except (FileNotFoundError, NotADirectoryError):
        mode = None
    except OSError as exc:
        raise SloshshaperError(f"cannot write {shown}: {exc.strerror or exc}") from None
    if mode is not None and not stat.S_ISREG(mode):
        kind = next((k for test, k in _KINDS if test(mode)), "not a regular file")
        if kind == "a directory":
            raise SloshshaperError(f"cannot write {shown}: it is a directory")
        raise SloshshaperError(
            f"cannot write {shown}: it is {kind}, not a regular file (only a regular file is replaced)"
        )
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise SloshshaperError(f"cannot write {shown}: {missing_directory(parent)}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise SloshshaperError(f"cannot write {shown}: permission denied in {parent}")
    return target


def check_files(paths: Sequence[str | os.PathLike[str] | None], inputs: Sequence[str] = ()) -> list[Path]:
    """:func:`check_file` for each output (None: not asked for), each once, none an input of the
    command (a recorded run is never overwritten by its fit); called before any work.

    Raises
    ------
    SloshshaperError
        As :func:`check_file`, ``cannot write PATH twice (as A and as B)``, or ``... it is an input``.
    """
    read = {os.path.realpath(i) for i in inputs}
    seen: dict[str, str] = {}
    out = []
    for p in paths:
        if p is None:
            continue
        target = check_file(p)
        key = os.path.realpath(target)
        if key in read:
            raise SloshshaperError(f"cannot write {target}: it is an input of this command (never replaced)")
        if key in seen:
            raise SloshshaperError(f"cannot write {target} twice (as {seen[key]} and as {p})")
        seen[key] = str(p)
        out.append(target)
    return out


def _temporary(target: Path) -> Path:
    parent = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=parent)
    except OSError as exc:
        raise SloshshaperError(f"cannot write {target}: {exc.strerror or exc}") from None
    os.close(fd)
    return Path(tmp)


def _mode(target: Path, umask: int) -> int:
    """An existing file keeps its permissions; a new one gets the usual ``0o666 & ~umask``."""
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except OSError:
        return 0o666 & ~umask


def _move_all(pairs: list[tuple[Path, Path]]) -> None:
    """Rename each temporary over its target; on a failure put back the targets already moved."""
    if not pairs:
        return
    done: list[tuple[Path, Path | None]] = []
    target = pairs[0][1]
    try:
        for tmp, target in pairs:
            backup = None
            if len(pairs) > 1 and target.exists():
                backup = target.with_name(f".{target.name}.old-{os.getpid()}")
                try:
                    os.link(target, backup)
                except OSError:
                    backup = None
            os.replace(tmp, target)
            done.append((target, backup))
    except OSError as exc:
        for moved, backup in reversed(done):
            if backup is not None:
                os.replace(backup, moved)
            else:
                moved.unlink(missing_ok=True)
        done = []
        raise SloshshaperError(f"cannot write {target}: {exc.strerror or exc}") from None
    finally:
        for _, backup in done:
            if backup is not None:
                backup.unlink(missing_ok=True)


def write_files(outputs: Sequence[tuple[str | os.PathLike[str], Callable[[Path], None]]]) -> list[Path]:
    """Write several files together or none: every check first, then every render, then the renames.

    Each ``render(tmp)`` writes one output into a temporary file beside its target (same
    suffix, so a figure format is still known); only when all rendered does each
    temporary replace its target (``os.replace``, atomic per file; SIGINT/SIGTERM are
    held back for these renames). A failing render, a failing rename or a signal
    removes every temporary and leaves every target as it was.

    Parameters
    ----------
    outputs : sequence of (path, render)
        The files and the callables that write them.

    Returns
    -------
    list of Path
        The files written (a symbolic link's target, see :func:`check_file`).

    Raises
    ------
    SloshshaperError
        As :func:`check_files` (nothing is rendered then), or ``cannot write PATH:
        REASON`` for an :class:`OSError` of the file system; exceptions of a render
        propagate unchanged.
    """
    targets = check_files([p for p, _ in outputs])
    umask = _umask()
    temps: list[Path] = []
    try:
        for target, (_, render) in zip(targets, outputs, strict=True):
            with deferred():
                temps.append(_temporary(target))
            render(temps[-1])
            os.chmod(temps[-1], _mode(target, umask))  # mkstemp makes 0600
        check_files(targets)  # nothing turned into a pipe or directory meanwhile
        with deferred():
            _move_all(list(zip(temps, targets, strict=True)))
            temps = []
    finally:
        for tmp in temps:
            tmp.unlink(missing_ok=True)
    return targets


def atomic_write(path: str | os.PathLike[str], render: Callable[[Path], None]) -> Path:
    """Call ``render(tmp_path)`` and move the result to ``path`` (:func:`write_files` of one file).

    Raises :class:`SloshshaperError` naming the path when it is an existing directory
    (``cannot write DIR: it is a directory``), a pipe, a device or a socket, or its
    directory does not exist or cannot be written.
    """
    return write_files([(path, render)])[0]


def check_figure_path(path: str | os.PathLike[str]) -> str:
    """Return the figure format of ``path`` (its suffix, lower case) or refuse the name.

    The accepted formats are those matplotlib can write
    (``FigureCanvasBase.get_supported_filetypes()``: png, pdf, svg, eps, ps, jpg, ...);
    matplotlib is imported here, lazily, only when a figure was asked for. Commands call
    this before any computation or other output, so a bad ``--plot`` name costs one line
    (exit 2) and leaves nothing written.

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
    """Write ``data`` to ``path`` atomically."""
    return atomic_write(path, lambda p: p.write_bytes(data))


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write(path, lambda p: p.write_text(text, encoding="utf-8"))


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    return write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


# ----------------------------------------------------------------------------- directories
#: The file in a directory output that lists what sloshshaper wrote there (JSON).
MANIFEST = ".sloshshaper-outputs.json"
_STAGE = ".sloshshaper-stage-"


def _stage_parent(target: Path, label: str) -> Path:
    """Where the stage of ``target`` goes: inside it when it exists, else beside it."""
    if target.exists() or target.is_symlink():
        if not target.is_dir():
            raise SloshshaperError(f"cannot write {label}: it exists and is not a directory")
        return target
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        why = missing_directory(parent)
        hint = "" if why.endswith("is not a directory") else " (create it first)"
        raise SloshshaperError(f"cannot write {label}: {why}{hint}")
    return parent


def _make_stage(target: Path, label: str) -> Path:
    parent = _stage_parent(target, label)
    made: list[Path] = []
    try:
        with deferred():  # a signal held back here is raised at its end: the stage is removed below
            made.append(Path(tempfile.mkdtemp(prefix=_STAGE, dir=parent)))
            os.chmod(made[0], 0o777 & ~_umask())  # mkdtemp makes it private; outputs get mkdir's mode
    except OSError as exc:
        _remove(made)
        raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
    except BaseException:
        _remove(made)
        raise
    return made[0]


def _remove(stages: list[Path]) -> None:
    for stage in stages:
        shutil.rmtree(stage, ignore_errors=True)


def _owned(target: Path, owner: str) -> tuple[set[str], set[str]] | None:
    """The files and directories (relative POSIX paths) the manifest of ``target`` says ``owner`` wrote.

    None when ``target`` holds no readable manifest of ``owner``.
    """
    try:
        doc = json.loads((target / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("written_by") != owner:
        return None
    files, dirs = doc.get("files"), doc.get("directories")
    if not (isinstance(files, list) and isinstance(dirs, list)):
        return None
    return {f for f in files if _plain(f)}, {d for d in dirs if _plain(d)}


def _plain(rel: object) -> bool:
    """A manifest entry is a plain relative path: no ``..``, no absolute path (a crafted manifest
    must not make a rerun remove files outside the directory)."""
    if not isinstance(rel, str) or not rel or rel.startswith("/"):
        return False
    return all(part not in ("", ".", "..") for part in rel.split("/"))


def _real_entry(target: Path, rel: str) -> bool:
    """``target/rel`` is reached without passing through a symbolic link (so it is inside ``target``)."""
    parts = rel.split("/")
    return not any((target.joinpath(*parts[:i])).is_symlink() for i in range(1, len(parts)))


def _foreign(target: Path, files: set[str], dirs: set[str], skip: str = "") -> list[str]:
    """Entries of ``target`` that are not in its manifest (owned directories are looked into)."""
    out = []
    todo = [""]
    while todo:
        rel = todo.pop()
        for entry in sorted(os.scandir(target / rel) if rel else os.scandir(target), key=lambda e: e.name):
            name = f"{rel}/{entry.name}" if rel else entry.name
            if name in (MANIFEST, skip):
                continue
            if name in dirs and entry.is_dir(follow_symlinks=False):
                todo.append(name)
            elif name not in files:
                out.append(name + ("/" if entry.is_dir(follow_symlinks=False) else ""))
    return out


def _refuse_foreign(target: Path, label: str, owner: str, foreign: list[str]) -> None:
    shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
    raise SloshshaperError(
        f"cannot write {label}: {'it' if label == str(target) else target} holds files that {owner} "
        f"did not write ({shown}); "
        "give a new or empty directory, or pass force=True to add the outputs beside them (they are kept)"
    )


def _check_existing(
    target: Path, label: str, owner: str, force: bool, names: Sequence[str], skip: str = ""
) -> tuple[set[str], set[str]]:
    """The owned files and directories of an existing ``target``; refuse foreign ones (check_directory)."""
    owned = _owned(target, owner)
    files, dirs = owned if owned is not None else (set(), set())
    try:
        foreign = _foreign(target, files, dirs, skip)
    except OSError as exc:
        raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
    if foreign and owned is None and not force:
        _refuse_foreign(target, label, owner, foreign)
    clash = [f for f in foreign if f.rstrip("/") in names]
    if clash:
        raise SloshshaperError(
            f"cannot write {label}: {target / clash[0].rstrip('/')} exists and {owner} did not write it "
            "(it is never replaced); move it away or give another directory"
        )
    return files, dirs


def check_directory(
    out_dir: str | os.PathLike[str],
    *,
    what: str | None = None,
    owner: str = "sloshshaper",
    force: bool = False,
    names: Sequence[str] = (),
) -> Path:
    """Fail early (before a long computation) unless :func:`write_directory` can write ``out_dir``.

    ``out_dir`` may be missing (its parent must exist), empty, or an earlier output of
    ``owner`` (it holds ``owner``'s manifest, :data:`MANIFEST`, the list of the files
    ``owner`` wrote there; files someone added since are kept). Any other directory is
    refused unless ``force``. An output is never written over a file ``owner`` did not
    write, not even with ``force``. Makes and removes the staging directory the writer
    would make, with a probe file in it.

    Parameters
    ----------
    out_dir : path
        The directory :func:`write_directory` will be given.
    what : str, optional
        What is written, for the message (``"the report to DIR"``); default ``out_dir``.
    owner : str
        Who writes it (``"sloshshaper report"``); a manifest of another owner is not
        this writer's.
    force : bool
        Write into a directory that is neither empty nor an earlier output of ``owner``
        (its files are kept).
    names : sequence of str
        The names (relative paths) the writer may create, checked against foreign files
        now (:func:`write_directory` checks the names it rendered again).

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        ``cannot write WHAT: REASON`` (``WHAT`` defaults to ``out_dir``): ``out_dir``
        exists and is not a directory, is neither empty nor an earlier output of
        ``owner`` (without ``force``), holds a file of an output's name that ``owner``
        did not write, its parent is missing or a file, or it cannot be written.
    """
    target = Path(out_dir)
    label = str(target) if what is None else what
    if target.is_dir():
        _check_existing(target, label, owner, force, names)
    # the whole probe, its removal included, holds signals back: a signal that landed inside
    # the removal (rmtree) would abandon the stage with its probe in the user's directory
    with deferred():
        stage = _make_stage(target, label)
        try:
            (stage / "probe").write_bytes(b"ok")
        except OSError as exc:
            raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
        finally:
            shutil.rmtree(stage, ignore_errors=True)
    return target


def _listing(stage: Path) -> tuple[list[str], list[str]]:
    """Files and directories under ``stage`` as relative POSIX paths (directories parents first)."""
    files, dirs = [], []
    for root, dnames, fnames in os.walk(stage):
        rel = Path(root).relative_to(stage).as_posix()
        pre = "" if rel == "." else rel + "/"
        dirs += [pre + d for d in sorted(dnames)]
        files += [pre + f for f in sorted(fnames)]
    return files, dirs


def _manifest_text(owner: str, files: set[str] | list[str], dirs: set[str] | list[str]) -> str:
    doc = {"written_by": owner, "files": sorted(files), "directories": sorted(dirs)}
    return json.dumps(doc, indent=1) + "\n"


def _write_manifest(stage: Path, target: Path, text: str) -> None:
    tmp = stage / (MANIFEST + ".new")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target / MANIFEST)


def _check_replaceable(target: Path, files: Sequence[str], dirs: Sequence[str]) -> None:
    """Before anything moves: refuse an output name taken by other than a regular file (or, for a
    directory, a real one) — a commit must not stop half-way on a pipe, symlink or directory."""
    for names, want, what in ((files, stat.S_ISREG, "a regular file"), (dirs, stat.S_ISDIR, "a directory")):
        for p in (target / rel for rel in names):
            mode = os.lstat(p).st_mode if os.path.lexists(p) else None
            if mode is not None and (stat.S_ISLNK(mode) or not want(mode)):
                kind = "a symbolic link" if stat.S_ISLNK(mode) else next(
                    (k for test, k in _KINDS if test(mode)), "a regular file")
                raise SloshshaperError(f"cannot write {p}: it is {kind}, not {what} (it is never "
                                       "replaced); move it away or give another directory")


def _commit_into(stage: Path, target: Path, owner: str, old: tuple[set[str], set[str]],
                 last: Sequence[str]) -> None:
    """Move the staged files into the existing ``target``; remove what an earlier run of ``owner`` left."""
    files, dirs = _listing(stage)
    _check_replaceable(target, files, dirs)
    old_files, old_dirs = old
    # first claim the union, so an interrupted commit never leaves an unowned output behind
    _write_manifest(stage, target, _manifest_text(owner, old_files | set(files), old_dirs | set(dirs)))
    for d in dirs:
        (target / d).mkdir(exist_ok=True)
    rank = {name: i for i, name in enumerate(last)}
    for f in sorted(files, key=lambda f: (rank.get(f, -1), f)):
        os.replace(stage / f, target / f)
    for f in sorted(old_files - set(files)):
        if _real_entry(target, f) and ((target / f).is_file() or (target / f).is_symlink()):
            (target / f).unlink()
    for d in sorted(old_dirs - set(dirs), reverse=True):
        if _real_entry(target, d) and not (target / d).is_symlink():
            with contextlib.suppress(OSError):  # kept when someone put a file in it
                (target / d).rmdir()
    _write_manifest(stage, target, _manifest_text(owner, files, dirs))


def write_directory(
    out_dir: str | os.PathLike[str],
    render: Callable[[Path], None],
    *,
    what: str | None = None,
    owner: str = "sloshshaper",
    force: bool = False,
    last: Sequence[str] = (),
) -> Path:
    """Call ``render(stage)`` to fill a new directory, then move its files to ``out_dir``, all or none.

    Only files ``owner`` wrote are ever replaced or removed: ``out_dir`` holds a
    manifest (:data:`MANIFEST`) listing them. When ``out_dir`` does not exist, the stage
    is made beside it and renamed to it (one atomic rename). When it exists it must
    pass :func:`check_directory` (again, with the names rendered); the stage is made
    inside it, each staged file replaces its namesake (``last``, in that order, at the
    end: put the one a reader opens last), and the files of an earlier run that this
    run did not make are removed. Other files are never touched. A failing ``render``
    or a signal removes the stage and leaves ``out_dir`` as it was.

    Parameters
    ----------
    out_dir : path
        The output directory.
    render : callable
        ``render(stage)`` writes every output into the empty directory ``stage``.
    what : str, optional
        What is written, for error messages (``"the report to DIR"``); default ``out_dir``.
    owner : str
        Who writes it (``"sloshshaper design"``), recorded in the manifest.
    force : bool
        As for :func:`check_directory`.
    last : sequence of str
        Relative paths moved into place last, in this order.

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        As :func:`check_directory`, or ``cannot write WHAT: REASON`` for any
        :class:`OSError`; other exceptions of ``render`` propagate unchanged.
    """
    target = Path(out_dir)
    label = str(target) if what is None else what
    exists = target.is_dir()
    if exists:
        _check_existing(target, label, owner, force, ())
    stage = _make_stage(target, label)
    try:
        render(stage)
        with deferred():
            if exists:
                files, dirs = _listing(stage)
                old = _check_existing(target, label, owner, force, files + dirs, skip=stage.name)
                _commit_into(stage, target, owner, old, last)
            else:
                (stage / MANIFEST).write_text(_manifest_text(owner, *_listing(stage)), encoding="utf-8")
                os.rename(stage, target)
    except OSError as exc:
        raise SloshshaperError(f"cannot write {label}: {exc.strerror or exc}") from None
    finally:
        with deferred():  # a signal inside the removal would abandon the stage half-removed
            shutil.rmtree(stage, ignore_errors=True)
    return target
