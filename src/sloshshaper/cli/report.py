"""``sloshshaper report``: run the whole pipeline and write the self-contained report.

::

    sloshshaper report [--preset thesis-lab | --config rig.toml] [--axis MODEL[:key=value,...]]
                       [--profile SPEC] [--settle-tolerance M]
                       [--fill-range LO:HI] [--peak-limit M] [--design-fill F]
                       [--out DIR] [--quick] [--json]

writes ``DIR/report.html`` (one file, images embedded, opens offline), ``DIR/report.json``
(every number shown), ``DIR/csv/*.csv`` (every curve), ``DIR/figures/*.png`` and
``DIR/animation.gif``. The destination is checked before the computation starts and
written atomically (see :mod:`sloshshaper.report.output`). Exit code 0 when every
section was computed or is not available in this build, 1 when a section failed,
2 for bad input (unknown preset, invalid config, unwritable destination).

``--axis``, ``--profile`` (a trapezoid or S-curve: it becomes the rig's move) and
``--settle-tolerance`` change the rig reported on, as in ``simulate``
(:func:`sloshshaper.cli._args.apply_axis_and_move`); the report's rig file and its command
line carry them. ``--fill-range`` and ``--peak-limit`` set the band and the limit of the
executive summary's recommendation, ``--design-fill`` the fill the ZVD section designs at
(default 1.25 × the rig's fill); the recommended shaper's files are written into ``DIR``.
The horizons are the report's settings, so there
is no ``--duration`` (:class:`~sloshshaper.report.settings.ReportSettings`).
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from typing import Any

from sloshshaper._errors import SloshshaperError
from sloshshaper.cli._args import (
    FORCE_WORDS,
    add_axis_argument,
    add_move_arguments,
    add_rig_arguments,
    apply_axis_and_move,
    flag_words,
    rig_from_args,
)

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "report",
        help="run the whole pipeline and write a self-contained HTML report",
        description="Simulate, design and analyse the rig end to end (thesis chapters 2-4) and write "
        "DIR/report.html (self-contained), DIR/report.json, figures, CSVs and the animation.",
    )
    add_rig_arguments(p, preset_help="built-in rig (default: thesis-lab)")
    add_axis_argument(p)
    add_move_arguments(p, duration=False)  # the report's horizons are its settings' (--quick or full)
    p.add_argument("--fill-range", metavar="LO:HI",
                   help="fill band of the recommendation, m (default: half to the rig's fill)")
    p.add_argument("--peak-limit", metavar="M", help="peak-slosh limit of the recommendation, m")
    p.add_argument("--design-fill", metavar="F",
                   help="fill the ZVD section designs at, m (default 1.25 x the rig's fill)")
    p.add_argument("--out", metavar="DIR", default="out", help="output directory (default: out): new, empty "
                   "or an earlier report (only its own files are replaced)")
    p.add_argument("--force", action="store_true",
                   help="write into a --out DIR that is neither empty nor an earlier "
                   "output (its files are kept, never replaced)")
    p.add_argument(
        "--quick",
        action="store_true",
        help="coarse grids, a small GA, the key figures only and no animation; the report says which "
        "settings it used and what it left out",
    )
    p.add_argument("--sections", metavar="LIST", help="compute only these sections, e.g. 1,2,7")
    p.add_argument("--json", action="store_true", help="print one JSON summary object on stdout")
    p.set_defaults(func=run)
    return p


def _load_rig(args: argparse.Namespace) -> tuple[Any, str]:
    """The rig and where it came from (shown in the report)."""
    source = f"config {args.config}" if args.config else f"preset {args.preset or 'thesis-lab'}"
    if args.profile is not None and args.profile.strip().lower().startswith("csv:"):
        raise SloshshaperError(
            f"report --profile takes a trapezoid:... or scurve:... move (it becomes the rig's [command]), "
            f"got {args.profile!r}; run a CSV setpoint table with `sloshshaper simulate --profile`"
        )
    rig, _profile = apply_axis_and_move(rig_from_args(args), args)
    changed = [f"{flag} {value}" for flag, value in _move_flags(args)]
    return rig, source + (f" with {' '.join(changed)}" if changed else "")


def _move_flags(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The axis and move options given, as (flag, value)."""
    given = [("--axis", args.axis), ("--profile", args.profile),
             ("--settle-tolerance", args.settle_tolerance)]
    return [(flag, value) for flag, value in given if value is not None]


def _study_flags(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The recommendation and design-fill options given, as (flag, value)."""
    given = [("--fill-range", args.fill_range), ("--peak-limit", args.peak_limit),
             ("--design-fill", args.design_fill)]
    return [(flag, value) for flag, value in given if value is not None]


def _sections(text: str | None) -> tuple[int, ...] | None:
    if text is None:
        return None
    try:
        nums = tuple(sorted({int(x) for x in text.split(",") if x.strip()}))
    except ValueError:
        raise SloshshaperError(
            f"--sections must be a comma list of section numbers 0-8 (0: the executive summary), got {text!r}"
        ) from None
    if not nums or any(n < 0 or n > 8 for n in nums):
        raise SloshshaperError(
            f"--sections must be a comma list of section numbers 0-8 (0: the executive summary), got {text!r}"
        )
    return nums


def _settings(args: argparse.Namespace, rig: Any) -> Any:
    """The report's settings with the recommendation's band and limit and the design fill."""
    from sloshshaper.cli._args import parse_float, parse_range
    from sloshshaper.report.builder import ReportSettings

    base = ReportSettings.quick() if args.quick else ReportSettings.full()
    band = None if args.fill_range is None else parse_range("--fill-range", args.fill_range)
    wall = float(rig.tank.wall_height_m)
    if band is not None and not (0 < band[0] and band[1] < wall):
        raise SloshshaperError(
            f"--fill-range {args.fill_range} must lie inside the container: "
            f"0 < LO < HI < wall height {wall:g} m"
        )
    limit = None if args.peak_limit is None else parse_float("--peak-limit", args.peak_limit)
    if limit is not None and limit <= 0:
        raise SloshshaperError(f"--peak-limit must be > 0 m, got {args.peak_limit}")
    fill = None if args.design_fill is None else parse_float("--design-fill", args.design_fill)
    if fill is not None and not (0 < fill < 0.95 * wall):
        raise SloshshaperError(
            f"--design-fill must be > 0 m and below 95 % of the wall height ({0.95 * wall:g} m), "
            f"got {args.design_fill}"
        )
    return base.with_recommendation(fill_range_m=band, peak_limit_m=limit, design_fill_m=fill)


def run(args: argparse.Namespace) -> int:
    from sloshshaper.report.output import check_writable
    from sloshshaper.report.render import rendering

    t0 = time.perf_counter()
    sections = _sections(args.sections)
    with flag_words(FORCE_WORDS):
        check_writable(args.out, force=args.force)
    # the render worker starts before this process imports numpy, the rig and the builder
    # (~0.15 s), so its own start (~0.6 s: matplotlib, the first figure) overlaps them; in --quick the
    # worker is what the report waits for at the end (bench/report.py). A rig or option refused
    # below stops it at once (rendering() ends it on the error).
    with rendering():
        return _run(args, sections, t0)


def _run(args: argparse.Namespace, sections: tuple[int, ...] | None, t0: float) -> int:
    from sloshshaper.cli import print_json
    from sloshshaper.report.builder import build_report
    from sloshshaper.report.html import render_html
    from sloshshaper.report.output import write_report

    rig, source = _load_rig(args)
    settings = _settings(args, rig)

    def say(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    cmd = ["sloshshaper", "report"]
    cmd += ["--config", args.config] if args.config else ["--preset", args.preset or "thesis-lab"]
    cmd += ["--container", args.container] if getattr(args, "container", None) else []
    cmd += [word for pair in _move_flags(args) + _study_flags(args) for word in pair]
    cmd += ["--out", str(args.out)] + (["--quick"] if args.quick else [])
    cmd += ["--sections", args.sections] if args.sections else []
    data = build_report(
        rig, settings=settings, source=source, progress=say, sections=sections, command=shlex.join(cmd)
    )
    with flag_words(FORCE_WORDS):
        path = write_report(data, render_html(data), args.out, force=args.force)
    failed = [s for s in data.sections if s.status == "error"]
    missing = [s for s in data.sections if s.status == "unavailable"]
    elapsed = time.perf_counter() - t0
    if args.json:
        print_json(
            {
                "report": str(path),
                "json": str(path.with_name("report.json")),
                "mode": settings.mode,
                "elapsed_s": round(elapsed, 3),
                "sections": {
                    str(s.number): s.status
                    for s in (*((data.executive,) if data.executive else ()), *data.sections)
                },
                "failed": [{"section": s.number, "error": s.notes[0] if s.notes else ""} for s in failed],
                "not_available": [
                    {"section": s.number, "reason": s.notes[0] if s.notes else ""} for s in missing
                ],
            }
        )
    else:
        print(f"wrote {path} ({settings.mode} report, {elapsed:.1f} s)")
        for s in missing:
            print(f"  section {s.number} not computed: {s.notes[0] if s.notes else ''}")
    for s in failed:
        print(
            f"sloshshaper report: section {s.number} failed: {s.notes[0] if s.notes else ''}", file=sys.stderr
        )
    return 1 if failed else 0
