"""Where the thesis ZV grid's kernel time goes, by engine function and by source line (perf samples).

``bench/anatomy.py`` estimates shares by timing variants of the grid (fewer event levels, no friction);
this script samples the kernel itself. It copies the package to a temporary directory, compiles the
engine ahead of time there with numba's debug information (``NUMBA_DEBUGINFO=1``), runs the grid on one
thread under ``perf record`` and counts the samples that fall in the compiled module by source line
(``perf report --sort srcline``), then by the engine function that line is in. An inlined helper's lines
count for the helper, not for its caller; the vector row sums (an LLVM intrinsic) count for the line
that calls them, in ``_prop``.

The debug build's code is not quite ``make``'s: the optimisation level is the same, but numba also keeps
variables alive to the end of their scope (its ``extend_lifetimes`` with debug information), and that
build ran 1.3-1.5x slower here. Both kernel times are printed (the debug one taken under perf), and the
shares are those of the debug build. Line 0 is code LLVM attributes to no line (spills, prologues,
merged instructions); samples with no source line at all (numba's reference counting) and in other code
linked into the module are counted apart.

Needs Linux ``perf`` that can sample user space (``kernel.perf_event_paranoid`` <= 2, not blocked by a
container); says so in one line and exits 0 otherwise, before building. Writes only in a temporary
directory, removed at exit (perf's build-id cache in ~/.debug is not used: ``perf record -N``). About
2.5 minutes (the build 2).

    .venv/bin/python bench/lineprofile.py [--repeat N] [--lines K]

Prints, never asserts.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sloshshaper._aot import _terminated

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "sloshshaper"
#: perf report's rows with -F sample,srcline --full-source-path: "   4187  /tmp/.../engine.py:822"
ROW = re.compile(r"^\s*(\d+)\s+(\S+?):(\d+)\b.*$")
#: ... and with -F sample,dso: "  22481  _engine_aot.cpython-311-x86_64-linux-gnu.so"
DSO_ROW = re.compile(r"^\s*(\d+)\s+(\S+)\s*$")


def child(repeat: int) -> None:
    """The workload (in the process perf samples): the grid's kernel, one thread, best of ``repeat``."""
    from simulate import captured_grid, one_thread_kernel_s
    from sloshshaper.rig import preset
    from sloshshaper.simulate import backend, engine

    backend.set_threads(1)  # the grid's capture too: the sampled process runs one thread throughout
    amps, args, kwargs = captured_grid(preset("thesis-lab"), 0.2)
    best = one_thread_kernel_s(args, kwargs, repeat)
    print(json.dumps({"best_s": best, "moves": int(amps.shape[0]), "engine": backend.ENGINE,
                      "describe": backend.describe(), "source": engine.__file__}))


def _run(cmd: list, env: dict, cwd: str, what: str) -> subprocess.CompletedProcess:
    run = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd)
    if run.returncode != 0:
        tail = " ".join(run.stderr.split()[-40:])
        raise SystemExit(f"bench/lineprofile.py: {what} failed (exit {run.returncode}): {tail}")
    return run


def _run_child(env: dict, cwd: str, repeat: int, prefix: tuple = ()) -> dict:
    cmd = [*prefix, sys.executable, __file__, "--child", "--repeat", str(repeat)]
    run = _run(cmd, env, cwd, "the workload")
    return json.loads(run.stdout.strip().splitlines()[-1])


def _functions(source: str) -> list[tuple[int, int, str]]:
    """(first line, last line, name) of every function in ``source``, decorators included."""
    spans = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            spans.append((first, node.end_lineno, node.name))
    return spans


def _owner(spans: list[tuple[int, int, str]], line: int) -> str:
    """The innermost function holding ``line`` (line 0: none)."""
    inside = [s for s in spans if s[0] <= line <= s[1]]
    return min(inside, key=lambda s: s[1] - s[0])[2] if inside else "(module level)"


def _perf_unusable(tmp: str) -> str | None:
    """Why perf cannot sample this user's processes here, or None (a trial ``perf record`` of ``true``)."""
    if shutil.which("perf") is None:
        return "perf is not on PATH (Linux perf, e.g. Debian's linux-perf package)"
    cmd = ["perf", "record", "-N", "-q", "-o", os.path.join(tmp, "probe.data"), "--", "true"]
    probe = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp)
    if probe.returncode != 0:
        why = " ".join(probe.stderr.split()[:30]) or f"exit {probe.returncode}"
        return f"perf cannot sample here ({why})"
    return None


def _report(data: Path, *fields: str) -> list[str]:
    """``perf report`` of ``data`` as plain rows (its comment lines dropped)."""
    out = subprocess.run(["perf", "report", "-i", str(data), "--stdio", *fields], capture_output=True,
                         text=True).stdout
    return [row for row in out.splitlines() if row.strip() and not row.lstrip().startswith("#")]


def main(repeat: int, lines: int) -> None:
    with tempfile.TemporaryDirectory(prefix="sloshshaper-profile-") as tmp:
        why = _perf_unusable(tmp)
        if why is not None:
            print(f"bench/lineprofile.py: skipped: {why}")
            return
        base = {k: v for k, v in os.environ.items() if k != "SLOSHSHAPER_ENGINE"}
        base["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba-cache")  # nothing written beside the sources
        ordinary = _run_child(base, tmp, repeat)  # this checkout's module (`make`'s), for the time beside
        src = Path(tmp) / "src"
        here = src / "sloshshaper" / "simulate"
        shutil.copytree(PACKAGE, src / "sloshshaper",
                        ignore=shutil.ignore_patterns("__pycache__", "_engine_aot*"))
        path = os.pathsep.join([str(src), *([base["PYTHONPATH"]] if base.get("PYTHONPATH") else [])])
        env = {**base, "PYTHONPATH": path, "NUMBA_DEBUGINFO": "1"}
        t0 = time.perf_counter()
        # -P and cwd: `python -m` would put the caller's directory first on the path (from src/, the build
        # would replace that checkout's own module)
        _run([sys.executable, "-P", "-m", "sloshshaper._aot", "-q"], {**env, "SLOSHSHAPER_ENGINE": "jit"},
             tmp, "the debug build")
        t_build = time.perf_counter() - t0
        built = list(here.glob("_engine_aot*.so"))
        if len(built) != 1:
            raise SystemExit(f"bench/lineprofile.py: the debug build left {len(built)} modules in {here}")
        module = built[0]
        data = Path(tmp) / "perf.data"
        debug = _run_child(env, tmp, repeat, ("perf", "record", "-N", "-q", "-o", str(data), "--"))
        if debug["engine"] != "aot" or not debug["source"].startswith(str(here)):
            raise SystemExit(f"bench/lineprofile.py: the sampled run did not load the debug build "
                             f"({debug['describe']}, {debug['source']})")
        dsos = {m.group(2): int(m.group(1)) for m in map(DSO_ROW.match, _report(data, "--sort", "dso",
                                                                                "-F", "sample,dso")) if m}
        rows = _report(data, "--dsos", module.name, "--sort", "srcline", "-F", "sample,srcline",
                       "--full-source-path", "--percent-limit", "0")
        counts: dict[tuple[str, int], int] = {}
        other = 0
        unread = 0
        for row in rows:
            m = ROW.match(row)
            if m is None:
                unread += int(row.split()[0]) if row.split()[0].isdigit() else 0
                continue
            file = Path(m.group(2))
            if file.parent == here:
                counts[(file.name, int(m.group(3)))] = int(m.group(1))
            else:
                other += int(m.group(1))
        sources = {f.name: f.read_text(encoding="utf-8") for f in here.glob("*.py")}
    spans = {name: _functions(source) for name, source in sources.items()}
    text = {name: source.splitlines() for name, source in sources.items()}
    in_module = dsos.get(module.name, 0)
    if not counts or in_module == 0:
        print("bench/lineprofile.py: perf attributed no samples to source lines of the compiled engine")
        return
    mine = sum(counts.values())
    funcs: dict[str, int] = {}
    for (name, line), n in counts.items():
        key = f"{name}: {_owner(spans.get(name, []), line)}" if line else f"{name}: line 0"
        funcs[key] = funcs.get(key, 0) + n
    nb = ordinary["moves"]
    ratio = (f"{debug['best_s'] / ordinary['best_s']:.2f}x of " if ordinary["engine"] == "aot" else
             "not compared: this checkout's module is not built or not current, so ")
    print(f"thesis-lab ZV grid, {nb} moves, one thread, best of {repeat}: kernel {ordinary['best_s']:.3f} s "
          f"({ordinary['describe']}); the debug build {debug['best_s']:.3f} s under perf ({ratio}that, "
          f"built in {t_build:.0f} s): the shares below are of the debug build")
    print(f"perf: {in_module} of {sum(dsos.values())} samples in the compiled engine: {mine} on its source "
          f"lines (the shares below are of these), {other} on other code linked in (numba's, CPython's), "
          f"{in_module - mine - other} with no source line (reference counting)"
          + (f", {unread} in rows not read" if unread else ""))
    print("by function (an inlined helper counts for itself):")
    for key, n in sorted(funcs.items(), key=lambda kv: -kv[1]):
        if n >= 0.005 * mine:
            print(f"  {n / mine:6.1%}  {key}")
    if lines:
        print(f"the {lines} busiest lines:")
    for (name, line), n in sorted(counts.items(), key=lambda kv: -kv[1])[:lines]:
        where = _owner(spans.get(name, []), line) if line else "-"
        code = text[name][line - 1].strip() if 0 < line <= len(text.get(name, [])) else ""
        print(f"  {n / mine:6.1%}  {name}:{line:<5d} {where:18s} {code[:70]}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=30,
                        help="kernel calls sampled (and timed: the best of them)")
    parser.add_argument("--lines", type=int, default=25, help="busiest source lines listed")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    opts = parser.parse_args()
    if opts.repeat < 1 or opts.lines < 0:
        parser.error("--repeat must be >= 1 and --lines >= 0")
    if opts.child:
        child(opts.repeat)
    else:
        # SIGTERM as an exit (the build's own handler): the subprocess is killed, the temporary tree removed
        signal.signal(signal.SIGTERM, _terminated)
        main(opts.repeat, opts.lines)
