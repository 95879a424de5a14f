"""``sloshshaper simulate``: one closed-loop move of a rig, its metrics, CSV and figure.

::

    sloshshaper simulate [--preset thesis-lab | --config rig.toml] [--fill H] [--distance X]
                         [--axis MODEL[:key=value,...]]
                         [--shaper NAME --freq HZ --zeta Z | --impulses "0.4@0,0.6@0.52" |
                          --shaper-file shaper.json] [--profile SPEC] [--settle-tolerance M]
                         [--duration S] [--dt S] [--json] [--csv FILE] [--plot FILE]
    sloshshaper simulate --path PATH.csv [--container ...] [--axis ...] [shaper options] ...

The move is the rig's ``[command]`` (the thesis step of thesis-lab, the trapezoid of
belt-servo); ``--profile`` replaces it by a motion profile, the unshaped setpoint x_d(t):
``trapezoid:distance=0.6,v=0.5,a=2``, ``scurve:distance=0.6,v=0.5,a=2,j=20`` or
``csv:FILE`` (:func:`sloshshaper.shapers.parse_profile_spec`). A shaper option filters
it (impulse times rounded to the rig's command resolution, as for a step); the output
adds the profile's peak velocity and acceleration before and after shaping and the
added move time. ``--axis`` replaces the rig's axis (:func:`sloshshaper.cli._args.parse_axis`).
The output names the axis model and the definitions of its metrics; exit code 1 when
the move did not settle within the horizon. ``--path`` moves the container along a planar
x–y path instead (:mod:`sloshshaper.cli._path`).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper._nesting import check_json_nesting
from sloshshaper.cli._args import flag_words, parse_float

__all__ = ["HORIZON_WORDS", "add_parser", "parse_impulses", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from sloshshaper.cli._args import RIG_HELP, add_axis_argument, add_move_arguments, add_rig_arguments

    p = subparsers.add_parser(
        "simulate",
        help="simulate one move of the rig (coupled cart + liquid) and print its metrics",
        description=(
            "Simulate a point-to-point move of the rig's axis carrying the tank (thesis §2.4): the "
            "thesis DC motor (P control with saturation, Coulomb and static friction), a servo drive's "
            "cascade or an ideal axis (--axis), liquid modes coupled both ways. The move is the rig's "
            "[command] (a step, trapezoid or S-curve) or --profile, filtered by the shaper when one is "
            "given. Metrics: settling time (the rig's rule: within --settle-tolerance of the target after "
            "the move ends, or the thesis's 2 % of the distance), residual slosh, peak slosh (max |η| "
            "over the surface), final position, spill against the freeboard; the output states the "
            "definitions used. Exit code 1 when the move did not settle within the horizon."
        ),
    )
    add_rig_arguments(p, **RIG_HELP)
    add_axis_argument(p)
    p.add_argument("--distance", metavar="X", help="move distance, m (overrides the rig's)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--shaper", metavar="NAME", help="closed-form shaper family (see `shaper --list`)")
    g.add_argument("--impulses", metavar="A@T,...", help='impulses "A1@t1,..." (t in s): "0.4@0,0.6@0.52"')
    g.add_argument("--shaper-file", metavar="FILE", help="shaper JSON (as printed by `shaper --json`)")
    p.add_argument("--freq", metavar="HZ[,HZ...]",
                   help="design frequency for --shaper, Hz; several convolve one shaper per mode "
                   "(default: the rig's first sloshing mode at its fill, see --modes)")
    p.add_argument("--zeta", metavar="Z[,Z...]", help="design damping ratio for --shaper (with --freq)")
    p.add_argument("--modes", metavar="auto|N[,N...]",
                   help="without --freq: the rig's modes to design --shaper for, numbered as `sloshshaper "
                   "modes` lists them (default 1; auto = every excited mode whose quasi-static wall rise "
                   "|Gamma|/omega^2 is >= 10 %% of the first's)")
    add_move_arguments(p)
    p.add_argument("--path", metavar="PATH.csv",
                   help="move along a planar path (CSV columns time_s,x_m,y_m): one run per direction on the "
                   "rig's axis, the largest wall elevation over the perimeter")
    p.add_argument("--dt", metavar="S", help="fixed step, s (default from the highest retained mode)")
    p.add_argument("--json", action="store_true", help="print one JSON object with the metrics")
    p.add_argument("--csv", metavar="FILE", help="write the time series (units in the header)")
    p.add_argument("--plot", metavar="FILE", help="write position, command and wall elevation (png/pdf/svg)")
    p.set_defaults(func=run)
    return p


def parse_impulses(text: str) -> tuple[list[float], list[float]]:
    """``"0.4@0,0.6@0.52"`` → ([0.4, 0.6], [0.0, 0.52])."""
    amps, times = [], []
    for part in str(text).split(","):
        part = part.strip()
        if "@" not in part:
            raise SloshshaperError(f'--impulses must look like "0.4@0,0.6@0.52" (A@t, t in s), got {text!r}')
        a, t = part.split("@", 1)
        amps.append(parse_float("--impulses amplitude", a))
        times.append(parse_float("--impulses time", t))
    return amps, times


def _family_shaper(args: argparse.Namespace, rig: Any) -> tuple[Any, str, list[str]]:
    """``--shaper NAME`` at ``--freq``/``--zeta`` (lists convolve one per mode), else at the rig's modes."""
    from sloshshaper.cli._args import parse_floats
    from sloshshaper.cli._rigmodes import design_modes, mode_words, parse_modes
    from sloshshaper.shapers.multimode import multimode_shaper
    from sloshshaper.shapers.residual import check_design_mode

    if args.shaper.strip().lower() == "si":
        raise SloshshaperError(
            "--shaper takes a closed-form family; design an si shaper with `sloshshaper shaper si ... --json "
            "> si.json` (or `shaper si --from-rig --fill-range LO:HI ...`) and pass --shaper-file si.json"
        )
    if args.freq is None:
        if args.zeta is not None:
            raise SloshshaperError("--zeta goes with --freq; without --freq the rig's modes give both")
        spec = parse_modes(args.modes, default="1")
        bands = design_modes(rig, (rig.tank.fill_m, rig.tank.fill_m), spec)
        freqs, zetas = [b.freq_hz for b in bands], [b.zeta for b in bands]
        note = [f"design          the rig's {mode_words(spec, bands, ' ' * 16)}"]
        design = {"modes": [b.number for b in bands], "rule": "auto" if spec == "auto" else list(spec)}
    else:
        if args.modes is not None:
            raise SloshshaperError("--modes chooses the rig's modes; it does not go with --freq")
        freqs = list(parse_floats("--freq", args.freq))
        for f in freqs:
            check_positive("--freq", f, "Hz")
        if args.zeta is None:
            raise SloshshaperError(
                "--shaper with --freq needs --zeta Z (or leave both out to design at the rig's modes)"
            )
        zetas = list(parse_floats("--zeta", args.zeta))
        zetas = zetas * len(freqs) if len(zetas) == 1 else zetas
        if len(zetas) != len(freqs):
            raise SloshshaperError(f"--zeta gives {len(zetas)} damping ratios for {len(freqs)} frequencies")
        note, design = [], {}
    for i, (f, z) in enumerate(zip(freqs, zetas, strict=True)):
        freqs[i], zetas[i] = check_design_mode(f, z, freq_name="--freq", zeta_name="--zeta")
    shaper = multimode_shaper(args.shaper, freqs, zetas)
    at = ", ".join(f"{f:.4g} Hz" for f in freqs)
    zs = ", ".join(f"{z:.3g}" for z in zetas)
    args.shaper_design = {"family": args.shaper, "freqs_hz": freqs, "zetas": zetas, **design}
    return shaper, f"{args.shaper} at {at}, zeta {zs}" + (" (convolved)" if len(freqs) > 1 else ""), note


def _shaper(args: argparse.Namespace, rig: Any) -> tuple[Any, str, list[str]]:
    from sloshshaper.shapers import Shaper

    if args.shaper is not None:
        return _family_shaper(args, rig)
    if args.freq is not None or args.zeta is not None or args.modes is not None:
        raise SloshshaperError("--freq, --zeta and --modes go with --shaper NAME")
    if args.impulses is not None:  # an empty --impulses "" is an error, not the unshaped step
        a, t = parse_impulses(args.impulses)
        return Shaper(a, t), "impulses " + args.impulses, []
    if args.shaper_file is not None:
        path = Path(args.shaper_file)
        try:
            d = json.loads(check_json_nesting(path.read_text(encoding="utf-8"), "the JSON"))
            return Shaper.from_dict(d), f"shaper file {path}", []
        except FileNotFoundError:
            raise SloshshaperError(f"shaper file {path} does not exist") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise SloshshaperError(f"cannot read shaper file {path}: {exc}") from None
        except SloshshaperError as exc:  # names the option and the file, not only "a shaper mapping"
            raise SloshshaperError(f"--shaper-file {path}: {exc}") from None
    return None, "unshaped step", []


def _profile_dict(spec: str, profile: Any, res: Any) -> dict[str, Any]:
    sp = res.extra["profile"]
    out: dict[str, Any] = {"spec": spec, "kind": type(profile).__name__}
    out["distance_m"] = float(profile.distance_m)
    out["start_m"] = float(sp.unshaped_m[0])
    out.update(sp.to_dict())
    out["executed_impulse_times_s"] = None if res.impulse_times_s is None else res.impulse_times_s.tolist()
    out["impulse_amplitudes"] = None if res.impulse_amplitudes is None else res.impulse_amplitudes.tolist()
    return out


def _profile_lines(profile: Any, res: Any) -> list[str]:
    sp = res.extra["profile"]
    lines = [
        f"profile         peak velocity {sp.peak_velocity_m_s:.4g} -> {sp.shaped_peak_velocity_m_s:.4g} m/s, "
        f"peak acceleration {sp.peak_acceleration_m_s2:.4g} -> {sp.shaped_peak_acceleration_m_s2:.4g} m/s^2 "
        "(unshaped -> shaped)",
        f"move time       {sp.move_time_s:.3f} s -> {sp.shaped_move_time_s:.3f} s "
        f"(+{sp.added_move_time_s:.3f} s added by the shaper)",
    ]
    x0 = float(sp.unshaped_m[0])
    if x0 != 0.0:
        lines.append(f"note            the profile starts at {x0:g} m; simulated relative to its start")
    return lines


def _move_spec(args: argparse.Namespace, rig: Any) -> str:
    """How the move is named in the output: the --profile text, or the rig's own move."""
    if args.profile is not None:
        return args.profile
    c = rig.command
    if c.move == "trapezoid":
        return f"trapezoid:distance={c.distance_m:g},v={c.velocity_m_per_s:g},a={c.acceleration_m_per_s2:g}"
    return (f"scurve:distance={c.distance_m:g},v={c.velocity_m_per_s:g},a={c.acceleration_m_per_s2:g},"
            f"j={c.jerk_m_per_s3:g}")


def _axis_dict(axis: Any) -> dict[str, Any]:
    import dataclasses

    return {"model": axis.model, **{f.name: getattr(axis, f.name) for f in dataclasses.fields(axis)}}


def _axis_line(rig: Any) -> str:
    ax = rig.axis
    if ax.model == "dc-motor":
        return (f"axis            dc-motor (thesis): Kp {rig.controller.kp_v_per_m:g} V/m, "
                f"+/-{rig.controller.saturation_v:g} V, cart {rig.cart.mass_kg:g} kg, mu {rig.friction.mu:g}")
    if ax.model == "ideal":
        return "axis            ideal: the tank follows the command exactly"
    ff = "+".join(n for n, on in (("velocity", ax.velocity_feedforward),
                                  ("acceleration", ax.acceleration_feedforward)) if on) or "no"
    return (f"axis            servo: Kv {ax.kv_per_s:g} 1/s, velocity loop {ax.velocity_bandwidth_hz:g} Hz "
            f"(damping {ax.velocity_damping:g}), {ff} feed-forward, a_max {ax.max_acceleration_m_per_s2:g} "
            f"m/s^2, v_max {ax.max_velocity_m_per_s:g} m/s, moving mass {ax.moving_mass_kg:g} kg")


#: the library's horizon terms, as the flag (given) or the rig key (from the rig file)
HORIZON_WORDS = {
    True: {"leave duration_s unset": "leave --duration out", "command.duration_s = ": "--duration ",
           "duration_s = ": "--duration ", "command.duration_s": "--duration"},
    False: {"leave duration_s unset": "leave command.duration_s out of the rig file",
            "command.duration_s = ": "the rig's command.duration_s = ",
            "duration_s = ": "the rig's command.duration_s = ",
            "lengthen the run": "give a longer --duration S"},
}


def _mode_set(rig: Any, shaper: Any) -> tuple[Any, Any]:
    """The rig with its mode set fixed by convergence (or its cut-off kept), and that set measured.

    The library's ``simulate`` keeps every excited mode unless the rig fixes a count or a cut-off;
    the command simulates the converged set of this move (issue 13), and prints what one more mode
    would change (for a cut-off too).
    """
    from sloshshaper.simulate.modeset import apply_mode_set, converged_mode_count, cutoff_effect

    if rig.liquid.max_frequency_hz is not None or rig.liquid.max_modes is not None:
        return rig, cutoff_effect(rig, shaper)  # a cut-off or a count: kept, its effect measured
    mode_set = converged_mode_count(rig, shaper)
    return apply_mode_set(rig, mode_set), mode_set


def _simulate(
    args: argparse.Namespace, rig: Any, shaper: Any, profile: Any, dt: float | None
) -> tuple[Any, Any, Any]:
    """(rig with its mode set, the mode set, the run): the rig's horizon (``command.duration_s``, set by
    --duration), else the automatic one."""
    from sloshshaper.simulate import simulate

    with flag_words(HORIZON_WORDS[args.duration is not None]):
        rig, mode_set = _mode_set(rig, shaper)
        return rig, mode_set, simulate(rig, shaper, command=profile, dt_s=dt)


def _text_lines(
    args: argparse.Namespace, rig: Any, shaper: Any, profile: Any, label: str, res: Any
) -> list[str]:
    fb = rig.tank.freeboard_m
    imp = ""
    if res.impulse_times_s is not None and shaper is not None:
        imp = "  (executed: " + ", ".join(
            f"{a:.4g}@{t:.4g}" for a, t in zip(res.impulse_amplitudes, res.impulse_times_s, strict=True)
        ) + " s)"
    limit = {"dc-motor": "at the voltage limit", "servo": "at the drive's acceleration or velocity limit"}
    lines = [
        f"rig             {rig.name}: fill {rig.tank.fill_m:g} m, move {rig.command.distance_m:g} m",
        _axis_line(rig),
        f"command         {label}{imp}",
        *(_profile_lines(profile, res) if profile is not None else []),
        f"settling time   {res.settling_time_s:.3f} s" if res.settled else
        f"settling time   NOT settled: {res.not_settled_reason}",
        f"residual slosh  {res.residual_slosh_m * 1e3:.2f} mm" if res.settled
        else "residual slosh  undefined (the move did not settle)",
        f"peak slosh      {res.peak_slosh_m * 1e3:.2f} mm  (freeboard {fb * 1e3:.1f} mm, margin "
        f"{res.freeboard_margin_m * 1e3:.1f} mm{', SPILLS' if res.spill else ''})",
        f"final position  {res.final_position_m:.4f} m  (error {res.final_error_m * 1e3:+.2f} mm)",
        *([f"saturation      {res.saturation_time_s:.2f} s {limit[rig.axis.model]}"]
          if rig.axis.model in limit else []),
        f"step            {res.dt_s:g} s, {res.t_s.size - 1} steps, "
        f"{res.switching_events} switching events",
        "definitions",
        *(f"  {name:<13} {text}" for name, text in res.definitions.items()),
    ]
    if args.csv:
        lines.append(f"wrote           {args.csv}")
    if args.plot:
        lines.append(f"wrote           {args.plot}")
    return lines


def run(args: argparse.Namespace) -> int:
    from sloshshaper._files import check_figure_path, check_files, write_files
    from sloshshaper.cli._args import apply_axis_and_move, rig_from_args

    if args.plot:
        check_figure_path(args.plot)  # a bad figure name fails before any work or output
    check_files([args.csv or None, args.plot or None])
    rig, profile = apply_axis_and_move(rig_from_args(args, apply_fill=True), args)
    shaper, label, notes = _shaper(args, rig)
    dt = check_positive("--dt", parse_float("--dt", args.dt), "s") if args.dt is not None else None
    spec = _move_spec(args, rig) if profile is not None else ""
    if getattr(args, "path", None) is not None:
        from sloshshaper.cli._path import run_path

        return run_path(args, rig, shaper, "unshaped" if shaper is None else f"shaped by {label}", dt)
    if profile is not None:
        label = f"profile {spec}" + ("" if shaper is None else f", shaped by {label}")
    rig, mode_set, res = _simulate(args, rig, shaper, profile, dt)
    title = f"{rig.name}: {label}"
    if profile is not None:  # the full label does not fit a figure title
        how = args.shaper or ("impulses" if args.impulses is not None
                              else "shaper file" if args.shaper_file is not None else "")
        title = f"{rig.name}: {spec}" + (f", {how}-shaped" if how else ", unshaped")
    outputs = [(args.csv, res.to_csv)] if args.csv else []
    outputs += [(args.plot, lambda p: res.plot(p, title=title))] if args.plot else []
    write_files(outputs)  # both or neither
    if args.json:
        from sloshshaper.cli import print_json

        d = res.to_dict()
        d["axis"] = _axis_dict(rig.axis)
        d["definitions"] = dict(res.definitions)
        d["mode_set"] = mode_set.to_dict()
        if profile is not None:
            d["profile"] = _profile_dict(spec, profile, res)
        if getattr(args, "shaper_design", None):
            d["shaper_design"] = args.shaper_design
        print_json(d)
        return 0 if res.settled else 1
    lines = _text_lines(args, rig, shaper, profile, label, res)
    print("\n".join(lines[:3] + notes + lines[3:]))
    print(f"modes           {mode_set.describe()}")
    return 0 if res.settled else 1
