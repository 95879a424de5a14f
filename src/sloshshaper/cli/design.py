"""``sloshshaper design``: find a shaper by optimizing simulated moves (thesis chapter 4).

::

    sloshshaper design {zv,zvd,dl,custom} [--preset thesis-lab | --config rig.toml] [--fill H]
        [--axis MODEL] [--profile SPEC] [--settle-tolerance M] [--duration S] [--max-duration S]
        [--method grid|ga|de|nsga2] [--impulses N] [--weights k1,k2,k3,k4]
        [--heights 1,0.75,0.5 | --fill-range LO:HI] [--peak-limit M] [--seed N] [--json] [--out DIR]

The impulses are designed for the rig's own move on its axis (``rig.command``: the
thesis step, belt-servo's trapezoid, ...) or for ``--profile``; the time term of the
objective is then the time the shaper adds to the end of the move. ``--max-duration``
bounds the shaper (default for 3+ impulses: on a profile move one period of the first
mode at the design fill, the closed-form ZVD's length, so the design adds at most that
to the move; on a step 3 periods of the lowest design mode), and the horizon, unless
given, follows from it.

Exit codes: 0 designed and every constraint met; 1 designed but a constraint (peak
limit, spill, settling) could not be met — the result says so and is still printed /
written; 2 bad input.
"""

from __future__ import annotations

import argparse
from typing import Any

from sloshshaper._errors import check_in_range, check_positive
from sloshshaper.cli._args import (
    FORCE_WORDS,
    add_axis_argument,
    add_move_arguments,
    add_rig_arguments,
    apply_axis_and_move,
    flag_words,
    in_flags,
    parse_float,
    parse_floats,
    parse_int,
    parse_range,
    rig_from_args,
)
from sloshshaper.design.limits import MAX_FILLS, MAX_GENERATIONS, MAX_POPULATION
from sloshshaper.design.objectives import MIN_BAND_POINTS
from sloshshaper.design.output import check_out_dir, write_outputs

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "design",
        help="design a shaper by optimizing simulated moves (enumeration, GA, DE, NSGA-II)",
        description=(
            "Design an input shaper on the coupled rig model: ZV by enumeration (thesis 4.3), "
            "ZVD and deflection-limiting (DL) by a real-coded GA (4.4, 4.5), any number of impulses "
            "('custom'), differential evolution, or the NSGA-II Pareto front of residual slosh vs "
            "settling-time increase vs worst residual over the fills. Lengths in m, times in s."
        ),
        epilog="exit codes: 0 ok, 1 designed but a constraint could not be met (the result says so), "
        "2 bad input",
    )
    p.add_argument("kind", choices=("zv", "zvd", "dl", "custom"), help="shaper family")
    add_rig_arguments(p)
    add_axis_argument(p)
    add_move_arguments(p)
    p.add_argument(
        "--max-duration", metavar="S",
        help="longest shaper, s (default for zvd, dl, custom: on a profile move (trapezoid, "
        "S-curve) 1 period of the first mode at the design fill, the length of the closed-form ZVD, "
        "so the design adds at most that to the move; on a step 3 periods of the lowest design mode, "
        "room for the thesis's saturated-motor ZVD; zv: the thesis window 0.2 s .. the unshaped "
        "settling time)",
    )
    p.add_argument("--fill", metavar="H", help="design fill height, m (default: the rig's)")
    p.add_argument(
        "--method",
        choices=("grid", "ga", "de", "nsga2"),
        help="optimizer (default: grid for zv, ga otherwise)",
    )
    p.add_argument("--impulses", metavar="N", help="number of impulses (custom, dl)")
    p.add_argument(
        "--weights",
        metavar="K1,K2,..",
        help="objective weights (thesis eq. 4-4): one per height "
        "factor plus one for the settling-time increase; with --fill-range: design fill, worst and "
        "mean residual over the band, time (default 1,2,1,0.5)",
    )
    hg = p.add_mutually_exclusive_group()
    hg.add_argument("--heights", metavar="C1,C2,..", help="fill factors c_i of eq. 4-4 (default 1,0.75,0.5)")
    hg.add_argument("--fill-range", metavar="LO:HI", help="robust over a band of fills LO..HI m")
    p.add_argument(
        "--band-points", metavar="N", default="11",
        help=f"fills sampled in --fill-range, {MIN_BAND_POINTS}..{MAX_FILLS} (default 11)",
    )
    p.add_argument("--peak-limit", metavar="M", help="peak-slosh limit, m (dl default 0.01)")
    p.add_argument(
        "--peak-at",
        choices=("design", "all"),
        default="design",
        help="apply the peak limit at the design fill (default) or at every evaluated fill",
    )
    p.add_argument("--seed", metavar="N", default="0", help="random seed (default 0); same seed, same shaper")
    p.add_argument("--pop", metavar="N", default="60",
                   help=f"population size, 4..{MAX_POPULATION} (default 60, thesis app. B)")
    p.add_argument("--generations", metavar="N",
                   help=f"generations, 1..{MAX_GENERATIONS} (default 20; nsga2 30)")
    p.add_argument("--polish", action="store_true", help="refine the best point by a batched pattern search")
    p.add_argument("--negative", action="store_true", help="allow negative impulse amplitudes")
    p.add_argument("--amp-bounds", metavar="LO:HI", help="bounds on each free amplitude")
    p.add_argument("--time-bounds", metavar="LO:HI", help="bounds on each impulse time, s")
    p.add_argument("--kp-range", metavar="LO:HI", help="also design the controller gain Kp within LO:HI V/m")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write shaper.json, result.json, history.csv and figures "
                   "into DIR (new, empty or an earlier design output: only its own files are replaced)")
    p.add_argument("--force", action="store_true",
                   help="write into a --out DIR that is neither empty nor an earlier "
                   "output (its files are kept, never replaced)")
    p.set_defaults(func=run)
    return p


def _problem_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    kw: dict[str, Any] = {}
    if args.fill is not None:
        kw["fill_m"] = check_positive("--fill", parse_float("--fill", args.fill), "m")
    if args.impulses is not None:
        kw["n_impulses"] = parse_int("--impulses", args.impulses, 2)
    if args.weights is not None:
        kw["weights"] = parse_floats("--weights", args.weights)
    if args.heights is not None:
        kw["heights"] = parse_floats("--heights", args.heights)
    if args.fill_range is not None:
        kw["fill_range_m"] = parse_range("--fill-range", args.fill_range)
        kw["band_points"] = parse_int("--band-points", args.band_points, MIN_BAND_POINTS)
    if args.peak_limit is not None:
        kw["peak_limit_m"] = check_positive("--peak-limit", parse_float("--peak-limit", args.peak_limit), "m")
    kw["peak_scope"] = args.peak_at
    if args.negative:
        kw["allow_negative"] = True
    if args.amp_bounds is not None:
        kw["amplitude_bounds"] = parse_range("--amp-bounds", args.amp_bounds)
    if args.time_bounds is not None:
        kw["time_bounds_s"] = parse_range("--time-bounds", args.time_bounds)
    if args.kp_range is not None:
        kw["kp_bounds_v_per_m"] = parse_range("--kp-range", args.kp_range)
    from sloshshaper.design.problem import MAX_DURATION_S

    if args.duration is not None:  # also the rig's horizon (apply_axis_and_move)
        kw["duration_s"] = check_in_range("--duration", parse_float("--duration", args.duration), 0.0,
                                          MAX_DURATION_S, lo_open=True, unit="s")
    if args.max_duration is not None:
        kw["max_duration_s"] = check_in_range(
            "--max-duration", parse_float("--max-duration", args.max_duration), 0.0, MAX_DURATION_S,
            lo_open=True, unit="s")
    return kw


#: library terms of the design errors and messages, as the flags of this command
FLAG_WORDS = {
    **FORCE_WORDS,
    "the 'ga' or 'de' method": "--method ga or de",
    "allow_negative=True": "--negative",
    "n_impulses=": "--impulses",
    "(heights)": "(--heights)",
    "(weights)": "(--weights)",
    "(fill_range_m)": "(--fill-range)",
    "pop_size=": "--pop",
    "generations=": "--generations",
    "band_points=": "--band-points",
    "(max_duration_s)": "(--max-duration)",
}


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper design``; library errors name the flags (:data:`FLAG_WORDS`)."""
    with flag_words(FLAG_WORDS):
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    from sloshshaper.cli import print_json
    from sloshshaper.design.run import design

    kw = _problem_kwargs(args)
    seed = parse_int("--seed", args.seed, 0)
    pop = parse_int("--pop", args.pop, 4)
    gens = None if args.generations is None else parse_int("--generations", args.generations, 1)
    if args.out is not None:
        check_out_dir(args.out, force=args.force)
    model, profile = apply_axis_and_move(rig_from_args(args), args)
    result = design(
        model,
        args.kind,
        profile=profile,
        method=args.method,
        seed=seed,
        pop_size=pop,
        generations=gens,
        polish=args.polish,
        progress=False if args.json else None,
        **kw,
    )
    if args.out is not None:
        write_outputs(result, args.out, force=args.force)
    if args.json:
        print_json(result.to_dict())
    else:
        print(in_flags(result.summary(), FLAG_WORDS))
        if args.out is not None:
            print(f"  wrote {args.out}/ (shaper.json, result.json, history.csv, figures)")
    if not result.feasible:
        import sys

        print(f"sloshshaper design: warning: {in_flags(result.message, FLAG_WORDS)}", file=sys.stderr)
        return 1
    return 0
