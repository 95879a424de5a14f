"""``sloshshaper shaper``: list, build and inspect input shapers, for one mode or several.

::

    sloshshaper shaper --list
    sloshshaper shaper NAME --freq F1[,F2,...] [--zeta Z1[,Z2,...]] [--vtol V] [--json] [--plot FILE]
    sloshshaper shaper NAME --from-rig (--preset P | --config FILE) (--fill H | --fill-range LO:HI)
                       [--modes auto|1,3] [--vtol V] [--json] [--plot FILE]
    sloshshaper shaper si --band F_LO:F_HI --zeta Z[:Z_HI] --vtol V [--dt S] [--json] [--plot FILE]
    sloshshaper shaper si --from-rig ... --fill-range LO:HI --vtol V [--modes ...] [--dt S]

Several frequencies give one shaper of the family per frequency, convolved
(:func:`sloshshaper.shapers.multimode.multimode_shaper`): its residual vibration is the
product of the factors'. ``--zeta`` gives one ratio for all or one per frequency; left
out with ``--preset/--config``, each is the rig liquid's damping at that frequency.
``--from-rig`` takes the frequencies and damping ratios from the rig's liquid model at
``--fill`` (or over ``--fill-range``: ``si`` covers each mode's band, the other families
are designed at the band's centre); the modes are chosen by ``--modes``
(:mod:`sloshshaper.cli._rigmodes` states the rules). Units: Hz, s; JSON is SI.
"""

from __future__ import annotations

import argparse
from typing import Any

from sloshshaper._errors import SloshshaperError, check_in_range, check_positive
from sloshshaper.cli._args import flag_words, parse_float, parse_floats
from sloshshaper.shapers.families import SHAPERS, get_family
from sloshshaper.shapers.residual import insensitivity, residual_vibration
from sloshshaper.shapers.shaper import Shaper

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "shaper",
        help="list shaper families, build one, or design a specified-insensitivity shaper",
        description=(
            "Build an input shaper for a mode of frequency --freq (undamped natural frequency, Hz) "
            "and damping ratio --zeta, print its impulses, residual vibration at the design point "
            "and insensitivity (band width where V <= 5 %, relative to --freq). Several frequencies "
            "(--freq 1.41,2.8) convolve one shaper per mode; --from-rig takes them from the rig's "
            "liquid model at --fill or over --fill-range. "
            "'si' designs the shortest shaper with V <= --vtol over --band. Times in s, frequencies in Hz."
        ),
    )
    p.add_argument("name", nargs="?", metavar="NAME", help="family (see --list), zvd<n>, or 'si'")
    p.add_argument("--list", action="store_true", help="list the shaper families, one line each")
    p.add_argument("--freq", type=str, metavar="HZ[,HZ...]",
                   help="mode frequency, Hz (> 0); several, comma-separated, convolve one shaper per mode")
    p.add_argument("--zeta", type=str, metavar="Z[,Z...]",
                   help="damping ratio in [0, 1), one for all or one per --freq; for si also Z_LO:Z_HI "
                   "(default with --preset/--config: the rig liquid's damping at each frequency)")
    p.add_argument("--vtol", type=str, metavar="V", help="vibration tolerance, EI [1e-5, 0.5), si [1e-5, 1)")
    p.add_argument("--band", type=str, metavar="F_LO:F_HI", help="frequency band for si, Hz")
    p.add_argument("--dt", type=str, metavar="S", help="si impulse time grid, s (e.g. controller period)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--preset", metavar="NAME",
                   help="built-in rig for --from-rig or the damping (see `rig list`)")
    g.add_argument("--config", metavar="FILE", help="TOML rig file for --from-rig or the damping")
    from sloshshaper.cli._args import CONTAINER_HELP

    p.add_argument("--container", metavar="SHAPE:KEY=VALUE,...", help=CONTAINER_HELP + " (with --from-rig)")
    p.add_argument("--from-rig", action="store_true",
                   help="design at the rig's sloshing modes (needs --fill or --fill-range; "
                   "default rig thesis-lab)")
    p.add_argument("--fill", metavar="H", help="with --from-rig: design fill, m")
    p.add_argument("--fill-range", metavar="LO:HI",
                   help="with --from-rig: fill band, m; si covers each mode's frequency band, the other "
                   "families are designed at its centre ((f(LO) + f(HI))/2)")
    p.add_argument("--modes", metavar="auto|N[,N...]",
                   help="with --from-rig: which modes, numbered as `sloshshaper modes` lists them; default "
                   "auto = every excited mode whose quasi-static wall rise |Gamma|/omega^2 is >= 10 %% "
                   "of the first mode's")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=str, metavar="FILE", help="write a figure (png/pdf/svg)")
    p.set_defaults(func=run)
    return p


def _number(flag: str, text: str | None) -> float:
    if text is None:
        raise SloshshaperError(f"{flag} is required")
    return parse_float(flag, text)


def _pair(flag: str, text: str, what: str) -> tuple[float, float]:
    parts = text.split(":")
    if len(parts) != 2 or not all(p.strip() for p in parts):
        raise SloshshaperError(f"{flag} must be {what}, two numbers separated by ':', got {text!r}")
    names = what.split()[0].split(":")
    lo = parse_float(f"{flag} {names[0]}", parts[0])
    hi = parse_float(f"{flag} {names[-1]}", parts[1])
    return lo, hi


def _zeta(text: str | None) -> float:
    return check_in_range("--zeta", _number("--zeta", text), 0.0, 1.0, hi_open=True)


def _design_mode(
    freq_hz: float, zeta: float, freq_name: str = "--freq", zeta_name: str = "--zeta"
) -> tuple[float, float]:
    """(f, ζ) within the family bounds of :func:`.residual.check_design_mode`, named as flags."""
    from sloshshaper.shapers.residual import check_design_mode

    return check_design_mode(freq_hz, zeta, freq_name=freq_name, zeta_name=zeta_name)


def _rig(args: argparse.Namespace) -> Any:
    from sloshshaper.cli._args import rig_from_args

    return rig_from_args(args)


def _rig_damping(rig: Any, freqs: tuple[float, ...]) -> list[float]:
    """The rig liquid's damping ratio at each frequency: its modal ratio, or ζ_K·ω/2 (capped)."""
    import numpy as np

    from sloshshaper.liquid.modes import stiffness_damping_ratios

    if rig.liquid.damping_ratio is not None:
        return [float(rig.liquid.damping_ratio)] * len(freqs)
    if rig.liquid.viscosity_m2_s is not None:
        raise SloshshaperError(
            "the rig's liquid is damped by its boundary layer, mode by mode, not at any --freq: give --zeta, "
            "or --from-rig to design at the rig's modes"
        )
    return stiffness_damping_ratios(2 * np.pi * np.asarray(freqs), rig.liquid.zeta_k_s).tolist()


def _modes_given(args: argparse.Namespace) -> tuple[list[float], list[float], list[str]]:
    """(frequencies, damping ratios, notes) of ``--freq`` / ``--zeta``, each mode checked."""
    if args.freq is None:
        raise SloshshaperError("--freq is required (or --from-rig with --fill H to take the rig's modes)")
    freqs = parse_floats("--freq", args.freq)
    for f in freqs:
        check_positive("--freq", f, "Hz")
    notes = []
    if args.zeta is not None:
        zetas = parse_floats("--zeta", args.zeta)
        if len(zetas) == 1:
            zetas = zetas * len(freqs)
        if len(zetas) != len(freqs):
            raise SloshshaperError(
                f"--zeta gives {len(zetas)} damping ratios for {len(freqs)} frequencies; give one for all "
                "or one per --freq"
            )
        for z in zetas:
            check_in_range("--zeta", z, 0.0, 1.0, hi_open=True)
    elif args.preset is not None or args.config is not None or args.container is not None:
        rig = _rig(args)
        zetas = tuple(_rig_damping(rig, freqs))
        notes.append(f"damping       from the rig {rig.name}'s liquid at each frequency")
    else:
        raise SloshshaperError("--zeta is required (or --preset/--config to take the rig liquid's damping)")
    modes = [_design_mode(f, z) for f, z in zip(freqs, zetas, strict=True)]
    return [m[0] for m in modes], [m[1] for m in modes], notes


def _modes_from_rig(args: argparse.Namespace) -> tuple[Any, list[Any], tuple[float, float], Any]:
    """(rig, mode bands, fills, --modes spec) of ``--from-rig``."""
    from sloshshaper.cli._rigmodes import design_modes, parse_fills, parse_modes

    if args.freq is not None or args.zeta is not None:
        raise SloshshaperError(
            "--from-rig takes the frequencies and damping from the rig; leave out --freq/--zeta"
        )
    if args.band is not None:
        raise SloshshaperError("--from-rig takes the band from --fill-range; leave out --band")
    need = "--from-rig needs the fill it designs for: --fill H or --fill-range LO:HI (m)"
    fills = parse_fills(args.fill, args.fill_range, required=need)
    spec = parse_modes(args.modes)
    rig = _rig(args)
    bands = design_modes(rig, fills, spec, flag="--fill" if args.fill is not None else "--fill-range")
    for b in bands:
        for f in (b.freq_lo_hz, b.freq_hi_hz):
            _design_mode(f, b.zeta_hi, f"mode {b.number} frequency", f"mode {b.number} zeta")
    return rig, bands, fills, spec


def _summary(shaper: Shaper, name: str, freqs: list[float], zetas: list[float]) -> dict[str, Any]:
    per_mode = [
        {
            "freq_hz": f,
            "zeta": z,
            "residual_at_design": float(residual_vibration(shaper, f, z)),
            "insensitivity_5pct": insensitivity(shaper, f, z, 0.05),
        }
        for f, z in zip(freqs, zetas, strict=True)
    ]
    d = {
        "name": name,
        "freq_hz": freqs[0],
        "zeta": zetas[0],
        "amplitudes": shaper.amplitudes.tolist(),
        "times": shaper.times_s.tolist(),
        "duration_s": shaper.duration,
        "residual_at_design": max(m["residual_at_design"] for m in per_mode),
        "insensitivity_5pct": per_mode[0]["insensitivity_5pct"],
        "design_modes": per_mode,
    }
    if shaper.allow_negative:
        d["allow_negative"] = True
    return d


def _print_text(d: dict[str, Any], extra: list[str]) -> None:
    modes = d["design_modes"]
    if len(modes) == 1:
        print(f"{d['name']} shaper for f = {d['freq_hz']:.6g} Hz, zeta = {d['zeta']:.6g}")
    else:
        fs = ", ".join(f"{m['freq_hz']:.6g}" for m in modes)
        zs = ", ".join(f"{m['zeta']:.4g}" for m in modes)
        print(f"{d['name']} shaper: one per mode, convolved; f = {fs} Hz, zeta = {zs}")
    print(f"   i   time [s]     amplitude   ({len(d['times'])} impulses)")
    for i, (t, a) in enumerate(zip(d["times"], d["amplitudes"], strict=True)):
        print(f"  {i:2d}   {t:9.6f}   {a:+.6f}")
    print(f"duration            {d['duration_s']:.6f} s")
    for m in modes:
        at = "" if len(modes) == 1 else f" {m['freq_hz']:.4g} Hz"
        print(f"residual at design{at}  {m['residual_at_design']:.3e}  "
              "(fraction of unshaped, thesis eq. 1-5)")
        print(f"insensitivity (5%){at}  {m['insensitivity_5pct']:.4f}  (width where V <= 0.05, / f)")
    for line in extra:
        print(line)


def _plot(path: str, shaper: Shaper, freq_hz: float, zeta: float, vtol: float, band: Any = None) -> None:
    from sloshshaper.plotting.shapers import save_figure
    from sloshshaper.shapers.overview import shaper_overview

    save_figure(shaper_overview(shaper, freq_hz, zeta, vtol=vtol, band_hz=band).plot(), path)


def _emit(args: argparse.Namespace, d: dict[str, Any], extra: list[str]) -> int:
    if args.json:
        from sloshshaper.cli import print_json

        print_json(d)
    else:
        _print_text(d, extra + ([f"wrote {args.plot}"] if args.plot else []))
    return 0


def _vtol(args: argparse.Namespace) -> float:
    return check_in_range("--vtol", _number("--vtol", args.vtol), 0.0, 1.0, lo_open=True, hi_open=True)


def _rig_lines(rig: Any, bands: list[Any], fills: tuple[float, float], spec: Any, centred: bool) -> list[str]:
    from sloshshaper.cli._rigmodes import mode_words

    fill = f"fill {fills[0]:g} m" if fills[0] == fills[1] else f"fills {fills[0]:g}..{fills[1]:g} m"
    lines = [f"from rig      {rig.name}, {fill}, {rig.liquid.model} liquid model",
             f"  {mode_words(spec, bands)}"]
    if centred and fills[0] != fills[1]:
        lines.append("  designed at each mode's band centre: f = (f(LO) + f(HI))/2, zeta the mean")
    return lines


def _rig_dict(rig: Any, bands: list[Any], fills: tuple[float, float], spec: Any) -> dict[str, Any]:
    return {
        "rig": rig.name,
        "fills_m": list(fills),
        "modes": "auto" if spec == "auto" else list(spec),
        "mode_numbers": [b.number for b in bands],
        "bands_hz": [[b.freq_lo_hz, b.freq_hi_hz] for b in bands],
        "zeta_ranges": [[b.zeta_lo, b.zeta_hi] for b in bands],
    }


def _si_band(args: argparse.Namespace) -> tuple[tuple[float, float], tuple[float, float]]:
    """(band, zeta range) of ``si --band ... --zeta ...``."""
    if args.freq is not None:
        raise SloshshaperError("si takes --band F_LO:F_HI, not --freq")
    if args.band is None:
        raise SloshshaperError("si needs --band F_LO:F_HI (Hz)")
    lo, hi = _pair("--band", args.band, "F_LO:F_HI in Hz")
    check_positive("--band F_LO", lo, "Hz")
    check_positive("--band F_HI", hi, "Hz")
    if not hi > lo:
        raise SloshshaperError(f"--band must have F_LO < F_HI, got {args.band!r} (swapped?)")
    if args.zeta is not None and ":" in args.zeta:
        z_lo, z_hi = _pair("--zeta", args.zeta, "Z_LO:Z_HI (or one Z)")
        zr = (
            check_in_range("--zeta Z_LO", z_lo, 0.0, 1.0, hi_open=True),
            check_in_range("--zeta Z_HI", z_hi, 0.0, 1.0, hi_open=True),
        )
        if zr[1] < zr[0]:
            raise SloshshaperError(f"--zeta range must have Z_LO <= Z_HI, got {args.zeta!r}")
    else:
        z = _zeta(args.zeta)
        zr = (z, z)
    return (lo, hi), zr


def _run_si(args: argparse.Namespace) -> int:
    from sloshshaper.shapers.specified import si_design

    rig_info: tuple[Any, ...] | None = None
    if args.from_rig:
        rig, bands, fills, spec = _modes_from_rig(args)
        if fills[0] == fills[1]:
            raise SloshshaperError(
                "si --from-rig needs --fill-range LO:HI (a band of fills); for one fill use a family such "
                "as zvd or ei"
            )
        targets = [((b.freq_lo_hz, b.freq_hi_hz), (b.zeta_lo, b.zeta_hi)) for b in bands]
        rig_info = (rig, bands, fills, spec)
    else:
        targets = [_si_band(args)]
    vtol = _vtol(args)
    dt = check_positive("--dt", _number("--dt", args.dt), "s") if args.dt is not None else None
    designs = []
    with flag_words({"f_lo must": "--band F_LO must", "f_hi must": "--band F_HI must"}):
        for (lo, hi), zr in targets:
            designs.append(si_design(lo, hi, zr, vtol, dt=dt))
    shaper = designs[0].shaper
    for des in designs[1:]:
        shaper = shaper.convolved(des.shaper)
    centres = [0.5 * (b[0] + b[1]) for b, _ in targets]
    zcs = [0.5 * (z[0] + z[1]) for _, z in targets]
    d = _summary(shaper, "si" if len(designs) == 1 else "*".join(["si"] * len(designs)), centres, zcs)
    (lo, hi), zr = targets[0]
    d.update({"band_hz": [lo, hi], "zeta_range": list(zr), "vtol": vtol,
              "max_residual_in_band": max(des.max_vibration for des in designs), "dt_s": designs[0].dt_s})
    for m, ((blo, bhi), z), des in zip(d["design_modes"], targets, designs, strict=True):
        m.update({"band_hz": [blo, bhi], "zeta_range": list(z), "max_residual_in_band": des.max_vibration})
    extra = []
    if rig_info is not None:
        d["from_rig"] = _rig_dict(*rig_info)
        extra = _rig_lines(*rig_info, centred=False)
    if args.plot:
        _plot(args.plot, shaper, centres[0], zcs[0], vtol, band=(lo, hi))
    extra += [
        *(f"band          {b[0]:.6g} .. {b[1]:.6g} Hz, zeta {z[0]:.4g} .. {z[1]:.4g}, max V in band "
          f"{des.max_vibration:.4f} <= vtol {vtol:.4g} (dense check)" for (b, z), des in zip(targets, designs,
                                                                                             strict=True)),
        f"time grid     {', '.join(f'{des.dt_s:.6g}' for des in designs)} s "
        f"({sum(des.lp_solves for des in designs)} linear programmes)",
    ]
    return _emit(args, d, extra)


def _list(args: argparse.Namespace) -> int:
    if args.name is not None:
        raise SloshshaperError("--list takes no NAME")
    rows = [(name, fam.summary) for name, fam in SHAPERS.items()]
    rows.append(("si", "specified insensitivity: shortest shaper with V <= vtol over --band (LP)"))
    if args.json:
        from sloshshaper.cli import print_json

        print_json({"families": [{"name": n, "summary": s} for n, s in rows]})
    else:
        width = max(len(n) for n, _ in rows)
        for n, s in rows:
            print(f"{n:<{width}}  {s}")
    return 0


def _check_rig_options(args: argparse.Namespace) -> None:
    if not args.from_rig:
        given = (("--fill", args.fill), ("--fill-range", args.fill_range), ("--modes", args.modes))
        for flag, value in given:
            if value is not None:
                raise SloshshaperError(f"{flag} goes with --from-rig (the rig's modes at that fill)")


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper shaper``; returns 0, raises SloshshaperError on bad input."""
    if args.plot:
        from sloshshaper._files import check_figure_path

        check_figure_path(args.plot)  # a bad figure name fails before any work or output
    if args.list:
        return _list(args)
    if args.name is None:
        raise SloshshaperError("give a shaper NAME (see --list) or --list")
    _check_rig_options(args)
    if args.name.strip().lower() == "si":
        return _run_si(args)
    family = get_family(args.name)
    if args.band is not None or args.dt is not None:
        raise SloshshaperError("--band and --dt apply only to 'si'")
    extra: list[str] = []
    rig_info = None
    if args.from_rig:
        rig_info = _modes_from_rig(args)
        freqs, zetas = [b.freq_hz for b in rig_info[1]], [b.zeta for b in rig_info[1]]
        extra = _rig_lines(*rig_info, centred=True)
    else:
        freqs, zetas, extra = _modes_given(args)
    vtol = _vtol(args) if args.vtol is not None else None
    from sloshshaper.shapers.multimode import multimode_shaper

    with flag_words({"vtol must": "--vtol must"}):
        shaper = multimode_shaper(family.name, freqs, zetas, vtol)
    d = _summary(shaper, family.name if len(freqs) == 1 else shaper.name, freqs, zetas)
    if rig_info is not None:
        d["from_rig"] = _rig_dict(*rig_info)
    if args.plot:
        _plot(args.plot, shaper, freqs[0], zetas[0], vtol if vtol is not None else 0.05)
    return _emit(args, d, extra)
