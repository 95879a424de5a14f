"""``sloshshaper sweep``: a product-family or tolerance sweep on Dask, resumable.

::

    sloshshaper sweep SPEC.toml [--scheduler local | serial | tcp://HOST:8786] [--workers N]
        [--out DIR] [--resume] [--yes] [--no-figures] [--json]

The spec (:mod:`sloshshaper.sweep.spec`) names the base rig, the grid axes, the uncertain
parameters and the task. Before any work the command prints the sweep's size and a rough time
on stderr; a sweep of more than :data:`~sloshshaper.sweep.run.LIMIT_MOVES` moves needs
``--yes``. The results go to ``DIR`` (default ``out/<spec name>``), one Parquet file per chunk
with the spec's hash; Ctrl-C keeps the chunks stored so far, ``--resume`` completes them, and
a finished sweep runs nothing. The text gives, per shaper, the spill probability with its 95 %
interval and the residual and peak slosh percentiles (mm); ``--json`` prints the summary (SI).
Exit codes: 0 done, 2 bad input (an unknown key, an empty axis, an invalid distribution, a
store of another spec, an unreachable scheduler, a sweep over the limit without ``--yes``).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from sloshshaper.cli._args import parse_int

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "sweep",
        help="run a product-family or tolerance sweep (many rigs and moves) on Dask, resumable",
        description=(
            "Sweep rigs and moves over grid axes and uncertain parameters: chunks of cells run as Dask "
            "tasks (an embedded local cluster by default, or an existing scheduler), stored per chunk as "
            "Parquet. Slosh in mm in the text, SI in JSON."
        ),
        epilog="exit codes: 0 done, 2 bad input",
    )
    p.add_argument("spec", metavar="SPEC.toml", help="the sweep spec (see sloshshaper.sweep.spec)")
    p.add_argument(
        "--scheduler",
        default="local",
        metavar="local|serial|ADDRESS",
        help="'local' (default: an embedded cluster of --workers processes), 'serial' (this "
        "process), or a scheduler address tcp://HOST:8786",
    )
    p.add_argument(
        "--workers", default=None, metavar="N", help="workers of the local cluster (default: the CPU count)"
    )
    p.add_argument("--out", default=None, metavar="DIR", help="result store (default out/<spec file name>)")
    p.add_argument("--resume", action="store_true", help="complete a store that holds part of this sweep")
    p.add_argument("--yes", action="store_true", help="run a sweep larger than the stated limit")
    p.add_argument("--no-figures", action="store_true", help="do not draw the atlas figures")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object (SI)")
    p.set_defaults(func=run)
    return p


def _workers(text: str | None) -> int:
    if text is None:
        return max(os.cpu_count() or 1, 1)
    return parse_int("--workers", text, lo=1)


def _v(v: Any) -> str:
    return v if isinstance(v, str) else f"{v:.4g}"


def _mm(v: float | None) -> str:
    return "-" if v is None else f"{v * 1e3:.3g}"


def _print_tolerance(summary: dict[str, Any]) -> None:
    tol = summary["tolerance"]
    print(f"{summary['name']}: {summary['cells']} cells, {summary['moves']} moves; {summary['spill_rule']}")
    points = tol["grid"] if len(tol["grid"]) <= 20 else []
    blocks = [("all cells", tol["overall"])] + [
        (", ".join(f"{k} = {_v(v)}" for k, v in g["axes"].items()), g["shapers"])
        for g in points
        if len(tol["grid"]) > 1
    ]
    for title, rows in blocks:
        print(f"{title}:")
        print(
            f"  {'shaper':<50} {'P(spill)':>8} {'95% interval':>15} {'residual p50/p95':>17} "
            f"{'peak p50/p95/max':>18}  (mm)"
        )
        for r in rows:
            lo, hi = r["spill_probability_ci"]
            res, pk = r["residual_slosh"], r["peak_slosh"]
            ns = f"  ({r['not_settled']} not settled)" if r["not_settled"] else ""
            print(
                f"  {r['shaper']:<50} {r['spill_probability']:>8.3f} {f'[{lo:.3f}, {hi:.3f}]':>15} "
                f"{_mm(res['p50_m']) + '/' + _mm(res['p95_m']):>17} "
                f"{'/'.join(_mm(pk[k]) for k in ('p50_m', 'p95_m', 'max_m')):>18}{ns}"
            )
    for row in tol["largest_without_spill"][:60]:
        fmt = ", ".join(f"{k} = {_v(v)}" for k, v in row["format"].items()) or "the rig"
        v = row["largest_without_spill"]
        shown = "none" if v is None else f"{v:.4g}"
        print(f"largest {row['axis']} without a spill, {fmt}, {row['shaper']}: {shown}")
    rob = tol["robust"]
    print(f"one shaper for the whole family: {rob['shaper']} ({rob['rule']})")


def _print_family(summary: dict[str, Any]) -> None:
    _print_tolerance(summary)
    fam = summary["family_design"]
    times = ", ".join(f"{t:.3g}" for t in fam["times_s"])
    amps = ", ".join(f"{a:.3g}" for a in fam["amplitudes"])
    print(
        f"family design ({fam['kind'].upper()}, against {fam['members']} of {fam['cells']} cells, "
        f"{fam['moves']} moves in {fam.get('design_s', float('nan')):.3g} s, in this process): "
        f"amplitudes [{amps}] at [{times}] s"
    )
    if not fam["feasible"]:
        print(
            f"  it is not feasible: {fam['members_spill_fraction']:.0%} of the members spill or some do not "
            f'settle (a longer family, e.g. design = "custom" with 4 impulses, may be)'
        )
    for r in [fam["over_family"], *fam["references"]]:
        lo, hi = r["spill_probability_ci"]
        print(
            f"  {r['shaper']:<50} worst residual over the family {_mm(r['worst_residual_m'])} mm, "
            f"P(spill) {r['spill_probability']:.3f} [{lo:.3f}, {hi:.3f}], "
            f"adds {r['mean_added_time_s']:.3g} s on average"
        )


def _print_design(summary: dict[str, Any]) -> None:
    d = summary["design"]
    print(f"{summary['name']}: {summary['cells']} cells (one {d['design'].upper()} design each)")
    for g in d["grid"][:50]:
        where = ", ".join(f"{k} = {_v(v)}" for k, v in g["axes"].items()) or "all cells"
        print(
            f"  {where}: first mode {g['first_mode_hz']:.3g} Hz, feasible {g['feasible']}/{g['cells']}, "
            f"residual p50 {_mm(g['residual_p50_m'])} mm (unshaped {_mm(g['unshaped_residual_p50_m'])} mm)"
        )


def _print_recommend(summary: dict[str, Any]) -> None:
    print(f"{summary['name']}: {summary['cells']} cells (one recommendation each)")
    for g in summary["recommend"]["grid"][:50]:
        where = ", ".join(f"{k} = {_v(v)}" for k, v in g["axes"].items()) or "all cells"
        best = "; ".join(f"{n} ({c})" for n, c in g["best"].items()) or "none feasible"
        print(
            f"  {where}: first mode {g['first_mode_hz']:.3g} Hz, feasible {g['feasible']}/{g['cells']}, "
            f"best residual p50 {_mm(g['best_residual_p50_m'])} mm: {best}"
        )


def run(args: argparse.Namespace) -> int:
    from sloshshaper.sweep import load_sweep_spec, run_sweep

    spec = load_sweep_spec(args.spec)
    workers = _workers(args.workers)
    out = Path(args.out) if args.out is not None else Path("out") / Path(args.spec).stem

    def announce(cost: Any) -> None:  # before any work
        print(f"sloshshaper sweep: {cost.text()}", file=sys.stderr, flush=True)

    res = run_sweep(
        spec,
        out,
        scheduler=args.scheduler,
        workers=workers,
        resume=args.resume,
        yes=args.yes,
        figures=not args.no_figures,
        on_cost=announce,
    )
    if res.computed_chunks == 0:
        print(
            f"sloshshaper sweep: nothing to do, all {res.plan.n_chunks} chunks are in {out}", file=sys.stderr
        )
    else:
        print(
            f"sloshshaper sweep: {res.computed_chunks} chunk(s) in {res.elapsed_s:.3g} s on {res.workers} "
            f"worker(s), {res.task_s:.3g} s in tasks; results in {out}",
            file=sys.stderr,
        )
    if args.json:
        from sloshshaper.cli import print_json

        print_json(
            {
                **res.summary,
                "out": str(out),
                "computed_chunks": res.computed_chunks,
                "figures": [str(p) for p in res.figures if p.suffix == ".png"],
            }
        )
    else:
        {
            "simulate": _print_tolerance,
            "family": _print_family,
            "design": _print_design,
            "recommend": _print_recommend,
        }[res.summary["task"]](res.summary)
    return 0
