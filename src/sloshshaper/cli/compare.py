"""``sloshshaper compare``: model vs measurement for recorded runs (thesis Figs. 3-5 to 3-8).

::

    sloshshaper compare RUN.csv [RUN2.csv ...] [--preset thesis-lab | --config rig.toml]
                        [--units ...] [--distance X] [--fill H] [--impulses ...]
                        [--no-prescribed] [--plot FILE] [--json]

For each run: the closed-loop model (run's command, distance and fill) and the
prescribed-motion model (liquid driven by the measured cart trace), RMS and peak errors,
settling time and residual slosh of measurement and models, and the first spectral
peak of the water level of each beside the model's mode frequencies. ``--plot`` draws
cart position, water level and spectra, one row per run. ``--json`` prints
``{"runs": [...one object per run...]}``.
"""

from __future__ import annotations

import argparse
from typing import Any

from sloshshaper.cli._args import (
    FIT_RIG_HELP,
    RUN_FLAG_WORDS,
    add_rig_arguments,
    add_run_arguments,
    flag_words,
    load_runs,
    rig_from_args,
)

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "compare",
        help="model vs measurement for recorded runs (errors, metrics, spectra, overlay plot)",
        description=(
            "Simulate each recorded run closed loop and with its measured cart motion, and "
            "compare with the measurement: RMS/peak errors, settling time, residual slosh, spectra."
        ),
    )
    add_run_arguments(p)
    add_rig_arguments(p, **FIT_RIG_HELP)
    p.add_argument("--no-prescribed", action="store_true", help="skip the prescribed-motion model")
    p.add_argument("--plot", metavar="FILE", help="overlay and spectra figure (PNG)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)
    return p


def _mm(v: float | None) -> str:
    return "   n/a" if v is None else f"{v * 1e3:7.3f}"


def _human(c: Any) -> str:
    d = c.to_dict()
    lines = [f"{c.run.label}: distance {c.setup.distance_m:g} m, {c.run.t_s.size} samples "
             f"at {c.run.dt_s:g} s"]
    lines.extend(f"  note: {n}" for n in (*c.run.notes, *c.setup.notes))
    lines.append(f"  {'':<28}{'T_s (s)':>9}{'residual (mm)':>15}{'peak (mm)':>11}")
    rows = [("measured", d["measured"]), ("model, closed loop", d["closed_loop"]["metrics"])]
    if d["prescribed"] is not None:
        rows.append(("model, measured cart motion", d["prescribed"]["metrics"]))
    for name, m in rows:
        ts, res = m["settling_time_s"], m["residual_slosh_m"]  # None: the trace did not settle
        lines.append(f"  {name:<28}{'n/a' if ts is None else f'{ts:.3f}':>9}"
                     f"{'n/a' if res is None else f'{res * 1e3:.3f}':>15}{m['peak_slosh_m'] * 1e3:>11.3f}")
    lines.extend(f"  {name}: NOT settled: {m['not_settled_reason']}" for name, m in rows if not m["settled"])
    e = d["closed_loop"]["errors"]
    lines.append(f"  closed-loop error: cart rms {_mm(e['x_rms_m'])} mm, peak {_mm(e['x_peak_m'])} mm; "
                 f"level rms {_mm(e['level_rms_m'])} mm, peak {_mm(e['level_peak_m'])} mm")
    if d["prescribed"] is not None:
        e = d["prescribed"]["errors"]
        lines.append(f"  prescribed-motion error: level rms {_mm(e['level_rms_m'])} mm, "
                     f"peak {_mm(e['level_peak_m'])} mm")
    if d["first_peak_hz"]:
        peaks = ", ".join(f"{k} n/a (the level does not move)" if v is None else f"{k} {v:.3f} Hz"
                          for k, v in d["first_peak_hz"].items())
        modes = ", ".join(f"{f:.3f}" for f in d["mode_frequencies_hz"][:3])
        lines.append(f"  first spectral peak: {peaks} (model modes {modes} Hz)")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper compare``; run-file errors name the flags (:data:`RUN_FLAG_WORDS`)."""
    with flag_words(RUN_FLAG_WORDS):
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    from sloshshaper.analysis.compare import compare
    from sloshshaper.cli import print_json

    if args.plot:
        from sloshshaper._files import check_figure_path

        check_figure_path(args.plot)  # a bad figure name fails before any work or output
    rig = rig_from_args(args)
    runs = load_runs(args)
    cmps = [compare(rig, r, prescribed=not args.no_prescribed) for r in runs]
    written = []
    if args.plot:
        from sloshshaper.plotting.experiments import comparisons_plot

        comparisons_plot(cmps, args.plot)
        written.append(str(args.plot))
    if args.json:
        print_json({"runs": [c.to_dict() for c in cmps], "written": written})
    else:
        print("\n".join(_human(c) for c in cmps))
        for w in written:
            print(f"wrote {w}")
    return 0
