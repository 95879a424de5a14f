"""``sloshshaper shaper``: list, build and inspect input shapers.

::

    sloshshaper shaper --list
    sloshshaper shaper NAME --freq HZ --zeta Z [--vtol V] [--json] [--plot FILE]
    sloshshaper shaper si --band F_LO:F_HI --zeta Z[:Z_HI] --vtol V [--dt S] [--json] [--plot FILE]
"""

from __future__ import annotations

import argparse
from typing import Any

from sloshshaper._errors import SloshshaperError, check_in_range, check_positive
from sloshshaper.cli._args import flag_words, parse_float
from sloshshaper.shapers.families import SHAPERS, get_family
from sloshshaper.shapers.residual import insensitivity, residual_vibration
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.specified import si_design

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "shaper",
        help="list shaper families, build one, or design a specified-insensitivity shaper",
        description=(
            "Build an input shaper for a mode of frequency --freq (undamped natural frequency, Hz) "
            "and damping ratio --zeta, print its impulses, residual vibration at the design point "
            "and insensitivity (band width where V <= 5 %, relative to --freq). "
            "'si' designs the shortest shaper with V <= --vtol over --band."
        ),
    )
    p.add_argument("name", nargs="?", metavar="NAME", help="family (see --list), zvd<n>, or 'si'")
    p.add_argument("--list", action="store_true", help="list the shaper families, one line each")
    p.add_argument("--freq", type=str, metavar="HZ", help="mode frequency, Hz (> 0)")
    p.add_argument("--zeta", type=str, metavar="Z", help="damping ratio in [0, 1); for si also Z_LO:Z_HI")
    p.add_argument("--vtol", type=str, metavar="V", help="vibration tolerance, EI [1e-5, 0.5), si [1e-5, 1)")
    p.add_argument("--band", type=str, metavar="F_LO:F_HI", help="frequency band for si, Hz")
    p.add_argument("--dt", type=str, metavar="S", help="si impulse time grid, s (e.g. controller period)")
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


def _freq(args: argparse.Namespace) -> float:
    return check_positive("--freq", _number("--freq", args.freq), "Hz")


def _zeta(text: str | None) -> float:
    return check_in_range("--zeta", _number("--zeta", text), 0.0, 1.0, hi_open=True)


def _design_mode(freq_hz: float, zeta: float) -> tuple[float, float]:
    """(f, ζ) within the family bounds of :func:`.residual.check_design_mode`, named as flags."""
    from sloshshaper.shapers.residual import check_design_mode

    return check_design_mode(freq_hz, zeta, freq_name="--freq", zeta_name="--zeta")


def _summary(shaper: Shaper, name: str, freq_hz: float, zeta: float) -> dict[str, Any]:
    return {
        "name": name,
        "freq_hz": freq_hz,
        "zeta": zeta,
        "amplitudes": shaper.amplitudes.tolist(),
        "times": shaper.times_s.tolist(),
        "duration_s": shaper.duration,
        "residual_at_design": float(residual_vibration(shaper, freq_hz, zeta)),
        "insensitivity_5pct": insensitivity(shaper, freq_hz, zeta, 0.05),
    }


def _print_text(d: dict[str, Any], extra: list[str]) -> None:
    print(f"{d['name']} shaper for f = {d['freq_hz']:.6g} Hz, zeta = {d['zeta']:.6g}")
    print("   i   time [s]     amplitude")
    for i, (t, a) in enumerate(zip(d["times"], d["amplitudes"], strict=True)):
        print(f"  {i:2d}   {t:9.6f}   {a:+.6f}")
    print(f"duration            {d['duration_s']:.6f} s")
    print(f"residual at design  {d['residual_at_design']:.3e}  (fraction of unshaped, thesis eq. 1-5)")
    print(f"insensitivity (5%)  {d['insensitivity_5pct']:.4f}  (width where V <= 0.05, / f)")
    for line in extra:
        print(line)


def _plot(path: str, shaper: Shaper, freq_hz: float, zeta: float, vtol: float, band: Any = None) -> None:
    from sloshshaper.plotting.shapers import save_figure
    from sloshshaper.shapers.overview import shaper_overview

    save_figure(shaper_overview(shaper, freq_hz, zeta, vtol=vtol, band_hz=band).plot(), path)


def _run_si(args: argparse.Namespace) -> int:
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
    vtol = check_in_range("--vtol", _number("--vtol", args.vtol), 0.0, 1.0, lo_open=True, hi_open=True)
    dt = check_positive("--dt", _number("--dt", args.dt), "s") if args.dt is not None else None
    with flag_words({"f_lo must": "--band F_LO must", "f_hi must": "--band F_HI must"}):
        design = si_design(lo, hi, zr, vtol, dt=dt)
    centre = 0.5 * (lo + hi)
    zc = 0.5 * (zr[0] + zr[1])
    d = _summary(design.shaper, "si", centre, zc)
    d.update(
        {
            "band_hz": [lo, hi],
            "zeta_range": list(zr),
            "vtol": vtol,
            "max_residual_in_band": design.max_vibration,
            "dt_s": design.dt_s,
        }
    )
    if args.plot:
        _plot(args.plot, design.shaper, centre, zc, vtol, band=(lo, hi))
    if args.json:
        from sloshshaper.cli import print_json

        print_json(d)
    else:
        _print_text(
            d,
            [
                f"band               {lo:.6g} .. {hi:.6g} Hz, zeta {zr[0]:.4g} .. {zr[1]:.4g}",
                f"max V in band      {design.max_vibration:.4f} <= vtol {vtol:.4g} (dense check)",
                f"time grid          {design.dt_s:.6g} s ({design.lp_solves} linear programmes)",
            ],
        )
        if args.plot:
            print(f"wrote {args.plot}")
    return 0


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper shaper``; returns 0, raises SloshshaperError on bad input."""
    if args.plot:
        from sloshshaper._files import check_figure_path

        check_figure_path(args.plot)  # a bad figure name fails before any work or output
    if args.list:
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
    if args.name is None:
        raise SloshshaperError("give a shaper NAME (see --list) or --list")
    if args.name.strip().lower() == "si":
        return _run_si(args)
    family = get_family(args.name)
    if args.band is not None or args.dt is not None:
        raise SloshshaperError("--band and --dt apply only to 'si'")
    freq, zeta = _design_mode(_freq(args), _zeta(args.zeta))
    vtol = None
    if args.vtol is not None:
        vtol = check_in_range("--vtol", _number("--vtol", args.vtol), 0.0, 1.0, lo_open=True, hi_open=True)
    with flag_words({"vtol must": "--vtol must"}):
        shaper = family(freq, zeta, vtol)
    d = _summary(shaper, family.name, freq, zeta)
    if args.plot:
        _plot(args.plot, shaper, freq, zeta, vtol if vtol is not None else 0.05)
    if args.json:
        from sloshshaper.cli import print_json

        print_json(d)
    else:
        _print_text(d, [f"wrote {args.plot}"] if args.plot else [])
    return 0
