"""Where the thesis ZV grid's kernel time goes, by engine function and by source line (perf samples).

``bench/anatomy.py`` estimates shares by timing variants of the grid (fewer event levels, no friction);
this script samples the kernel itself. It copies the package to a temporary directory, compiles the
engine ahead of time there with numba's debug line tables (``NUMBA_DEBUGINFO=1``; the optimisation
level is the same), runs the grid on one thread under ``perf record`` and sums the samples that fall in
the compiled module by source line (``perf report --sort srcline``), then by the engine function that
line is in. An inlined helper's lines count for the helper, not for its caller; the vector row sums
(an LLVM intrinsic) count for the line that calls them, in ``_prop``.

The debug build's code is not quite ``make``'s (the debug metadata keeps some values in memory; it ran
1.3-1.4x slower here): both kernel times are printed, and the shares are those of the debug build.
Line 0 is code LLVM attributes to no line (spills, prologues, merged instructions).

Needs Linux ``perf`` with user-space sampling allowed (``kernel.perf_event_paranoid`` ≤ 2) and says
so otherwise. Writes only in a temporary directory, removed at exit. About 2.5 minutes (the build 2).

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
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "sloshshaper"
#: perf report's rows: "  14.09%  engine.py:817"
ROW = re.compile(r"^\s*([0-9.]+)%\s+(\S+?):(\d+)\s*$")


def child(repeat: int) -> None:
    """The workload (in the process perf samples): the grid's kernel, one thread, best of ``repeat``."""
    from simulate import KernelClock, _two_impulse_grid, _zv_axes
    from sloshshaper.rig import preset
    from sloshshaper.simulate import backend, engine, simulate, simulate_batch

    rig = preset("thesis-lab")
    amps, times = _two_impulse_grid(*_zv_axes(0.2, simulate(rig).settling_time_s))
    captured: dict = {}
    with KernelClock(captured):
        simulate_batch(rig, amps, times)
    args, kwargs = captured["call"]
    backend.set_threads(1)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        engine.run_mixed(*args, **kwargs)
        best = min(best, time.perf_counter() - t0)
    print(json.dumps({"best_s": best, "moves": int(amps.shape[0]), "engine": backend.ENGINE,
                      "describe": backend.describe(), "source": engine.__file__}))


def _run_child(env: dict, repeat: int, prefix: tuple = ()) -> dict:
    run = subprocess.run([*prefix, sys.executable, __file__, "--child", "--repeat", str(repeat)],
                         capture_output=True, text=True, env=env)
    if run.returncode != 0:
        raise SystemExit(f"bench/lineprofile.py: the workload failed: {run.stderr.strip()[-400:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def _functions(path: Path) -> list[tuple[int, int, str]]:
    """(first line, last line, name) of every function in ``path``, decorators included."""
    spans = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.FunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            spans.append((first, node.end_lineno, node.name))
    return spans


def _owner(spans: list[tuple[int, int, str]], line: int) -> str:
    """The innermost function holding ``line`` (line 0: none)."""
    inside = [s for s in spans if s[0] <= line <= s[1]]
    return min(inside, key=lambda s: s[1] - s[0])[2] if inside else "(module level)"


def _perf_ready() -> str | None:
    """Why perf cannot sample here, or None."""
    if shutil.which("perf") is None:
        return "perf is not on PATH (Linux perf, e.g. Debian's linux-perf package)"
    try:
        level = int(Path("/proc/sys/kernel/perf_event_paranoid").read_text())
    except (OSError, ValueError):
        return "kernel.perf_event_paranoid cannot be read (not Linux?)"
    if level > 2:
        return f"kernel.perf_event_paranoid is {level}: user-space sampling needs <= 2"
    return None


def main(repeat: int, lines: int) -> None:
    why = _perf_ready()
    if why is not None:
        print(f"bench/lineprofile.py: skipped: {why}")
        return
    ordinary = _run_child(dict(os.environ), repeat)
    with tempfile.TemporaryDirectory(prefix="sloshshaper-profile-") as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(PACKAGE, src / "sloshshaper",
                        ignore=shutil.ignore_patterns("__pycache__", "_engine_aot*"))
        env = {**os.environ, "PYTHONPATH": f"{src}{os.pathsep}{os.environ.get('PYTHONPATH', '')}",
               "NUMBA_DEBUGINFO": "1", "NUMBA_CACHE_DIR": str(Path(tmp) / "numba-cache")}
        env.pop("SLOSHSHAPER_ENGINE", None)
        t0 = time.perf_counter()
        build = subprocess.run([sys.executable, "-m", "sloshshaper._aot", "-q"], capture_output=True,
                               text=True, env={**env, "SLOSHSHAPER_ENGINE": "jit"})
        if build.returncode != 0:
            raise SystemExit(f"bench/lineprofile.py: the debug build failed: {build.stderr.strip()[-400:]}")
        t_build = time.perf_counter() - t0
        data = Path(tmp) / "perf.data"
        debug = _run_child(env, repeat, ("perf", "record", "-q", "-o", str(data), "--"))
        if debug["engine"] != "aot" or not debug["source"].startswith(str(src)):
            raise SystemExit(f"bench/lineprofile.py: the sampled run did not load the debug build "
                             f"({debug['describe']}, {debug['source']})")
        (module,) = (src / "sloshshaper" / "simulate").glob("_engine_aot*.so")
        by_dso = subprocess.run(["perf", "report", "-i", str(data), "--stdio", "--sort", "dso"],
                                capture_output=True, text=True).stdout
        dso_share = next((float(m.group(1)) for m in re.finditer(r"^\s*([0-9.]+)%\s+(\S+)\s*$", by_dso, re.M)
                          if m.group(2) == module.name), float("nan"))
        report = subprocess.run(["perf", "report", "-i", str(data), "--stdio", "--dsos", module.name,
                                 "--sort", "srcline", "--percent-limit", "0"],
                                capture_output=True, text=True).stdout
        rows = [(float(m.group(1)), m.group(2), int(m.group(3)))
                for m in map(ROW.match, report.splitlines()) if m]
        spans = {name: _functions(p) for name, p in
                 ((p.name, p) for p in (src / "sloshshaper" / "simulate").glob("*.py"))}
        text = {name: (src / "sloshshaper" / "simulate" / name).read_text(encoding="utf-8").splitlines()
                for name in spans}
    if not rows:
        print("bench/lineprofile.py: perf attributed no samples to source lines of the compiled engine")
        return
    total = sum(r[0] for r in rows)
    funcs: dict[str, float] = {}
    for share, name, line in rows:
        key = f"{name}: {_owner(spans.get(name, []), line)}" if line else f"{name}: line 0"
        funcs[key] = funcs.get(key, 0.0) + share / total
    nb = ordinary["moves"]
    print(f"thesis-lab ZV grid, {nb} moves, one thread, best of {repeat}: kernel {ordinary['best_s']:.3f} s "
          f"({ordinary['describe']}); debug-info build {debug['best_s']:.3f} s "
          f"({debug['best_s'] / ordinary['best_s']:.2f}x; built in {t_build:.0f} s): the shares below are "
          f"of that build")
    print(f"perf: {dso_share:.1f} % of the process's samples in the compiled engine; by function "
          f"(an inlined helper counts for itself), share of those:")
    for key, share in sorted(funcs.items(), key=lambda kv: -kv[1]):
        if share >= 0.005:
            print(f"  {share:6.1%}  {key}")
    print(f"the {lines} busiest lines:")
    for share, name, line in sorted(rows, reverse=True)[:lines]:
        where = _owner(spans.get(name, []), line) if line else "-"
        code = text[name][line - 1].strip() if name in text and 0 < line <= len(text[name]) else ""
        print(f"  {share / total:6.1%}  {name}:{line:<5d} {where:18s} {code[:70]}")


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
        main(opts.repeat, opts.lines)
