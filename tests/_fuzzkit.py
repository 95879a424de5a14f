"""Harness of the command-line fuzz suite (tests/test_fuzz_cli.py): run one command, check the contract.

Each run happens in a child forked from the test process (the library is imported and its compiled
code loaded once, so a run costs what the command costs), with its own empty working directory, its
own temporary directory, a memory cap and a time limit. The child's stdout and stderr are real file
descriptors, and an exception that escapes ``main`` is printed as Python prints it, so what is
checked is what a user of ``sloshshaper ...`` would see. :func:`run_cli` returns an :class:`Outcome`;
:func:`violations` lists every way it breaks the contract of issue 16:

* exit code 0, 1 or 2 (130/143 belong to signals, which these runs never send);
* on exit 2 (bad input) exactly one non-empty line on stderr; on exit 1 (a result that misses its
  goal, e.g. a move that does not settle, which the output says) at most one; never a traceback
  or a NumPy RuntimeWarning on stderr;
* no NaN or infinity in stdout or in any file written (JSON parsed strictly, CSV cells, TOML values,
  generated C / Structured Text);
* no file created, changed or removed except the outputs the command line names; nothing left in
  the temporary directory.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import math
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import traceback
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

#: Exit codes a run may end with (130 / 143 only follow a signal, which these runs never send).
EXIT_CODES = frozenset({0, 1, 2})
#: Wall-clock limit of one run, s; the machine running the suite may be loaded.
TIME_LIMIT_S = 60.0
#: Address space a run may add to the test process, bytes.
MEMORY_HEADROOM = 3 * 2**30

#: Options whose value is a path the command writes (a file, or a directory it owns).
OUTPUT_OPTIONS = frozenset({"--out", "--csv", "--plot"})
#: Where a command writes when it is not told (report: its output directory).
DEFAULT_OUTPUTS: Mapping[str, tuple[str, ...]] = {"report": ("out",)}
#: Keys whose value may be infinite by documentation ("saturation_v = inf" means no saturation).
INF_ALLOWED_KEYS = frozenset({"saturation_v"})

_NONFINITE_WORD = re.compile(r"(?<![\w.])[-+]?(?:nan|inf(?:inity)?)(?![\w(])", re.IGNORECASE)


@dataclass(frozen=True)
class Outcome:
    """What one run did: exit code, the two streams and the files it touched."""

    argv: tuple[str, ...]
    code: int
    out: str
    err: str
    created: frozenset[str]  # paths (relative to the cwd) that are new or changed
    removed: frozenset[str]
    tmp_left: tuple[str, ...]
    cwd: Path
    timed_out: bool = False

    def describe(self) -> str:
        """The command line and what it printed, for a failure message."""
        tail = self.err[-600:]
        return f"sloshshaper {' '.join(map(_quote, self.argv))}\n  exit {self.code}\n  stderr: {tail!r}"


def _quote(arg: str) -> str:
    return arg if re.fullmatch(r"[\w@%+=:,./-]+", arg) else repr(arg)


# ---------------------------------------------------------------------------- running one command


def _snapshot(root: Path) -> dict[str, str]:
    """relative path -> content digest ('dir' for directories), for every entry under ``root``."""
    snap: dict[str, str] = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            snap[os.path.relpath(os.path.join(dirpath, d), root)] = "dir"
        for f in filenames:
            p = os.path.join(dirpath, f)
            rel = os.path.relpath(p, root)
            try:
                with open(p, "rb") as fh:
                    snap[rel] = hashlib.sha1(fh.read()).hexdigest()
            except OSError as exc:  # a pipe or an unreadable file: compare by type only
                snap[rel] = f"unreadable {exc.errno}"
    return snap


def _child(
    argv: list[str], cwd: Path, out_path: Path, err_path: Path, tmp: Path, encoding: str | None
) -> None:
    """Body of the forked child: behave as ``python -m sloshshaper ARGV`` would, then ``_exit``."""
    code = 1
    try:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        statm = Path("/proc/self/statm")
        if statm.exists():  # Linux: cap the address space, so an unbounded allocation fails here
            used = int(statm.read_text().split()[0]) * resource.getpagesize()
            resource.setrlimit(resource.RLIMIT_AS, (used + MEMORY_HEADROOM, used + MEMORY_HEADROOM))
        fd_out = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        fd_err = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        os.dup2(fd_out, 1)
        os.dup2(fd_err, 2)
        os.close(fd_out)
        os.close(fd_err)
        sys.stdin = open(os.devnull)
        sys.stdout = open(1, "w", encoding=encoding or "utf-8", closefd=False)
        sys.stderr = open(2, "w", encoding=encoding or "utf-8", errors="backslashreplace", closefd=False)
        os.chdir(cwd)
        os.environ["TMPDIR"] = str(tmp)
        tempfile.tempdir = str(tmp)
        warnings.resetwarnings()  # the filters of a plain `python` process, not pytest's
        warnings.simplefilter("default")
        for cat in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
            warnings.simplefilter("ignore", cat)
        from sloshshaper.cli import main

        try:
            code = main(argv)
        except SystemExit as exc:
            if exc.code is None:
                code = 0
            elif isinstance(exc.code, int):
                code = exc.code
            else:
                print(exc.code, file=sys.stderr)
                code = 1
        except BaseException:  # what the interpreter does with an uncaught exception
            traceback.print_exc()
            code = 1
        if not isinstance(code, int):
            print(f"[fuzz harness] main returned {code!r}, not an int", file=sys.stderr)
            code = 1
        with contextlib.suppress(Exception):
            sys.stdout.flush()
        with contextlib.suppress(Exception):
            sys.stderr.flush()
    except BaseException:
        with contextlib.suppress(Exception):
            os.write(2, traceback.format_exc().encode())
        code = 1
    finally:
        os._exit(code & 0xFF)


def _fork_run(argv: list[str], root: Path, encoding: str | None, time_limit_s: float) -> dict:
    """In the worker: fork a child that runs ARGV in ``root/cwd``; wait, kill it at the time limit."""
    cwd, tmp = root / "cwd", root / "tmp"
    cwd.mkdir(exist_ok=True)
    tmp.mkdir(exist_ok=True)
    out_path, err_path = root / "stdout", root / "stderr"
    before = _snapshot(cwd)
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    pid = os.fork()
    if pid == 0:
        _child(argv, cwd, out_path, err_path, tmp, encoding)
    timed_out = False
    deadline = time.monotonic() + time_limit_s
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            _, status = os.waitpid(pid, 0)
            timed_out = True
            break
        time.sleep(0.005)
    after = _snapshot(cwd)
    return {
        "code": os.waitstatus_to_exitcode(status),
        "out": out_path.read_text(encoding="utf-8", errors="replace"),
        "err": err_path.read_text(encoding="utf-8", errors="replace"),
        "created": sorted(k for k, v in after.items() if before.get(k) != v),
        "removed": sorted(k for k in before if k not in after),
        "tmp_left": sorted(os.listdir(tmp)),
        "timed_out": timed_out,
    }


def _warm_up() -> None:
    """Load the compiled code once in the worker, so that each forked run costs only itself."""
    from sloshshaper.cli import main

    root = Path(tempfile.mkdtemp(prefix="sloshshaper-fuzz-warm-"))
    old = os.getcwd()
    try:
        os.chdir(root)
        with (
            open(os.devnull, "w") as null,
            contextlib.redirect_stdout(null),
            contextlib.redirect_stderr(null),
        ):
            main(["simulate", "--duration", "0.3", "--csv", "run.csv"])
            main(["design", "zvd", "--pop", "4", "--generations", "1", "--duration", "3"])
            main(["compare", "run.csv", "--json"])
            main(["shaper", "zv", "--freq", "1", "--zeta", "0", "--plot", "w.png"])  # loads matplotlib
    finally:
        os.chdir(old)
        shutil.rmtree(root, ignore_errors=True)


def serve() -> None:
    """The worker process: one JSON request per line on stdin, one JSON answer per line on stdout."""
    _warm_up()
    answers = os.fdopen(os.dup(1), "w")
    os.dup2(os.open(os.devnull, os.O_WRONLY), 1)  # stray prints of the warm-up never reach the protocol
    answers.write('"ready"\n')
    answers.flush()
    for line in sys.stdin:
        req = json.loads(line)
        ans = _fork_run(req["argv"], Path(req["root"]), req["encoding"], req["time_limit_s"])
        answers.write(json.dumps(ans) + "\n")
        answers.flush()


class _Worker:
    """The long-lived process that forks the runs (started on first use, one per test session).

    A separate process, not the test process itself: the test process may already have started
    OpenMP threads (GNU OpenMP aborts a forked child), and the worker uses Numba's fork-safe
    ``workqueue`` threading layer.
    """

    proc: subprocess.Popen | None = None

    @classmethod
    def ask(cls, request: dict) -> dict:
        if cls.proc is None or cls.proc.poll() is not None:
            env = {**os.environ, "NUMBA_THREADING_LAYER": "workqueue", "MPLBACKEND": "Agg"}
            cls.proc = subprocess.Popen(
                [sys.executable, __file__], stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env, text=True
            )
            assert json.loads(cls.proc.stdout.readline()) == "ready", "the fuzz worker did not start"
        cls.proc.stdin.write(json.dumps(request) + "\n")
        cls.proc.stdin.flush()
        answer = cls.proc.stdout.readline()
        assert answer, "the fuzz worker died"
        return json.loads(answer)


def run_cli(
    argv: Sequence[str], root: Path, *, encoding: str | None = None, time_limit_s: float = TIME_LIMIT_S
) -> Outcome:
    """Run ``sloshshaper ARGV`` in ``root/cwd`` (which may hold input files) and collect the outcome."""
    root = Path(root)
    ans = _Worker.ask(
        {"argv": list(argv), "root": str(root), "encoding": encoding, "time_limit_s": time_limit_s}
    )
    return Outcome(
        argv=tuple(argv),
        code=ans["code"],
        out=ans["out"],
        err=ans["err"],
        created=frozenset(ans["created"]),
        removed=frozenset(ans["removed"]),
        tmp_left=tuple(ans["tmp_left"]),
        cwd=root / "cwd",
        timed_out=ans["timed_out"],
    )


def run_process(
    argv: Sequence[str],
    root: Path,
    *,
    env: Mapping[str, str] | None = None,
    time_limit_s: float = TIME_LIMIT_S,
) -> Outcome:
    """Run ``python -m sloshshaper ARGV`` as a real process (for what only a process shows)."""
    root = Path(root)
    cwd, tmp = root / "cwd", root / "tmp"
    cwd.mkdir(exist_ok=True)
    tmp.mkdir(exist_ok=True)
    before = _snapshot(cwd)
    full_env = {**os.environ, "TMPDIR": str(tmp), "MPLBACKEND": "Agg", **(env or {})}
    timed_out = False
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "sloshshaper", *argv],
            cwd=cwd,
            env=full_env,
            capture_output=True,
            timeout=time_limit_s,
            check=False,
        )
        code, out, err = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as exc:
        code, out, err, timed_out = -9, exc.stdout or b"", exc.stderr or b"", True
    after = _snapshot(cwd)
    return Outcome(
        argv=tuple(argv),
        code=code,
        out=out.decode("utf-8", "replace"),
        err=err.decode("utf-8", "replace"),
        created=frozenset(k for k, v in after.items() if before.get(k) != v),
        removed=frozenset(k for k in before if k not in after),
        tmp_left=tuple(sorted(os.listdir(tmp))),
        cwd=cwd,
        timed_out=timed_out,
    )


def fresh_root() -> Path:
    """A new empty directory for one example (hypothesis cannot share the function-scoped tmp_path)."""
    return Path(tempfile.mkdtemp(prefix="sloshshaper-fuzz-"))


def discard(root: Path) -> None:
    shutil.rmtree(root, ignore_errors=True)


# ---------------------------------------------------------------------------- the contract


def named_outputs(argv: Sequence[str]) -> tuple[str, ...]:
    """Paths the command line tells the command to write (a directory output covers what is under it)."""
    outs: list[str] = []
    for i, arg in enumerate(argv):
        opt, eq, val = arg.partition("=")
        if opt in OUTPUT_OPTIONS:
            if eq:
                outs.append(val)
            elif i + 1 < len(argv):
                outs.append(argv[i + 1])
    if argv and not any(a.partition("=")[0] == "--out" for a in argv):
        outs += DEFAULT_OUTPUTS.get(argv[0], ())
    if argv and argv[0] == "export":  # --format c writes PATH.h and PATH.c
        for o in list(outs):
            stem = o[:-2] if o.endswith((".c", ".h")) else o
            outs += [stem + ".h", stem + ".c"]
    return tuple(os.path.normpath(o) for o in outs if o)


def _allowed(rel: str, outputs: Iterable[str]) -> bool:
    for o in outputs:
        if o in (".", ""):
            return True  # the cwd itself was named: everything in it is the command's
        if rel == o or rel.startswith(o.rstrip("/") + "/"):
            return True
    return False


def nonfinite_in_value(value: object, key: str = "", where: str = "") -> list[str]:
    """NaN/inf numbers, or strings spelling them, anywhere in a parsed JSON/TOML value."""
    found: list[str] = []
    if isinstance(value, Mapping):
        for k, v in value.items():
            found += nonfinite_in_value(v, str(k), f"{where}/{k}")
    elif isinstance(value, list | tuple):
        for i, v in enumerate(value):
            found += nonfinite_in_value(v, key, f"{where}/{i}")
    elif isinstance(value, float) and not math.isfinite(value):
        if not (math.isinf(value) and key in INF_ALLOWED_KEYS):
            found.append(f"{where} = {value}")
    elif isinstance(value, str) and _NONFINITE_WORD.fullmatch(value.strip()):
        if not (value.strip().lower() == "inf" and key in INF_ALLOWED_KEYS):
            found.append(f"{where} = {value!r}")
    return found


def _strict_json(text: str) -> object:
    def refuse(name: str) -> object:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def _nonfinite_in_text(text: str) -> list[str]:
    """NaN/inf spelled as a number in human text or code ('#' comments and INF_ALLOWED_KEYS lines aside)."""
    found = []
    for n, line in enumerate(text.splitlines(), 1):
        body = line.split("#", 1)[0]
        if any(re.match(rf"\s*{k}\s*=\s*[+]?inf\s*$", body) for k in INF_ALLOWED_KEYS):
            continue
        for m in _NONFINITE_WORD.finditer(body):
            found.append(f"line {n}: {line.strip()[:120]!r} ({m.group(0)})")
    return found


def nonfinite_in_output(text: str, name: str) -> list[str]:
    """Non-finite numbers in one output (stdout or a file), by what it holds (a user may name
    a C file ``o.json``): JSON when it opens like JSON, else by its suffix."""
    kind = Path(name).suffix.lower()
    if text.lstrip().startswith(("{", "[")) and kind not in (".toml", ".csv"):
        try:
            return [f"{name}: {f}" for f in nonfinite_in_value(_strict_json(text))]
        except ValueError as exc:
            if kind == ".json" or name == "stdout":
                return [f"{name}: not strict JSON ({exc})"]
    if kind == ".csv":
        found = []
        for n, row in enumerate(csv.reader(io.StringIO(text)), 1):
            for cell in row:
                c = cell.strip().replace(",", ".")
                try:
                    bad = not math.isfinite(float(c))
                except ValueError:
                    bad = False
                if bad:
                    found.append(f"{name}: row {n}: {cell!r}")
        return found
    if kind == ".toml":
        try:
            return [f"{name}: {f}" for f in nonfinite_in_value(tomllib.loads(text))]
        except tomllib.TOMLDecodeError as exc:
            return [f"{name}: the written TOML does not parse ({exc})"]
    if kind in (".c", ".h", ".st", ".txt", ".json", "") or name == "stdout":
        return [f"{name}: {f}" for f in _nonfinite_in_text(text)]
    return []  # figures, HTML, animations


def violations(o: Outcome, *, extra_outputs: Iterable[str] = ()) -> list[str]:
    """Every way the outcome breaks the command-line contract (empty: it keeps it)."""
    bad: list[str] = []
    if o.timed_out:
        bad.append("did not end within the time limit")
    if o.code not in EXIT_CODES:
        bad.append(f"exit code {o.code} (expected 0, 1 or 2)")
    if "Traceback (most recent call last)" in o.err:
        bad.append("traceback on stderr")
    if "RuntimeWarning" in o.err:
        bad.append("NumPy RuntimeWarning on stderr")
    lines = o.err.splitlines()
    # `sloshshaper` with no command is the one exit 2 that is not an error message: the usage
    # line and the command list, in a few lines on stderr (issue 16, defect 10's convention)
    usage_only = not o.argv and 1 <= len(lines) <= 3 and lines[0].startswith("usage: sloshshaper")
    if o.code == 2 and not usage_only and not (len(lines) == 1 and lines[0].strip()):
        bad.append(f"{len(lines)} lines on stderr for an error (expected exactly one)")
    if o.code == 1 and len(lines) > 1:  # a result that misses its goal (the output says so)
        bad.append(f"{len(lines)} lines on stderr for exit 1 (expected at most one)")
    bad += nonfinite_in_output(o.out, "stdout")
    outputs = (*named_outputs(o.argv), *extra_outputs)
    for rel in sorted(o.created):
        if not _allowed(rel, outputs):
            bad.append(f"wrote {rel!r}, which the command line does not name")
            continue
        p = o.cwd / rel
        if p.is_file():
            try:
                text = p.read_text(encoding="utf-8")
            except (UnicodeDecodeError, OSError):
                continue  # binary output (figures)
            bad += nonfinite_in_output(text, rel)
    for rel in sorted(o.removed):
        if not _allowed(rel, outputs):
            bad.append(f"removed {rel!r}, which the command line does not name")
    if o.tmp_left:
        bad.append(f"left in the temporary directory: {list(o.tmp_left)[:5]}")
    return bad


def check(o: Outcome, **kw: object) -> None:
    """Assert the contract, with the command line to reproduce any failure."""
    bad = violations(o, **kw)  # type: ignore[arg-type]
    assert not bad, o.describe() + "\n  " + "\n  ".join(bad)


if __name__ == "__main__":
    serve()
