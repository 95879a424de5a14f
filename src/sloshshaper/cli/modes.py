"""``sloshshaper modes``: sloshing frequencies and masses of a tank or any container.

    sloshshaper modes --length L --width B --fill H [--wall-height W] [--model fe|analytic]
                      [--mesh NXxNY] [--count N] [--json] [--plot FILE]
    sloshshaper modes (--preset NAME | --config RIG.toml) [--fill H ...]
    sloshshaper modes --container cylinder:radius_mm=49,height_mm=150 --fill 0.08 [--plot-mesh FILE]
    sloshshaper modes ... --fill-range LO:HI[:N] [--count N] [--json] [--plot FILE]

With a rig the tank, fill, liquid model, mesh, damping and frequency scale are the rig's;
the flags given override them. ``--container`` (:mod:`sloshshaper.cli._container`) moves
another container (on the rig's liquid; the default rig is thesis-lab); its modes come from
the section finite element model (:func:`sloshshaper.liquid.container_fe.container_modes`).

Lists every mode (the zero mode excluded), flags the ones lateral motion excites, and
gives the equivalent sloshing masses, the impulsive mass and the liquid mass.
``--fill-range LO:HI[:N]`` instead lists the first ``--count`` (default 3) excited
frequencies at N fills (default 21) from LO to HI, m
(:func:`~sloshshaper.liquid.container_fe.frequencies_against_fill` for a container), and
``--plot`` then draws them against the fill. ``--plot-mesh FILE`` draws the mesh of a
container's liquid section and its first three modes.
"""

from __future__ import annotations

import argparse

from sloshshaper._errors import SloshshaperError
from sloshshaper.cli._args import flag_words, parse_float, parse_int
from sloshshaper.liquid.analytic import rectangular_velocity_field
from sloshshaper.liquid.api import liquid_modes
from sloshshaper.liquid.fe import cached_fe_model, parse_mesh
from sloshshaper.liquid.tank import Tank

__all__ = ["add_parser", "run"]

_ANALYTIC_COUNT = 12
#: fills of ``--fill-range LO:HI`` without N, and the most accepted
_FILL_POINTS, _MAX_FILL_POINTS = 21, 500


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "modes",
        help="sloshing modes of a tank or container (FE or analytic), or frequencies against fill",
        description="Sloshing frequencies, excitation flags and equivalent masses of a liquid in an "
        "upright rectangular tank moving along its length, or in a cylinder, container of revolution "
        "or trough (--container); --fill-range gives the first frequencies against the fill.",
    )
    g = p.add_mutually_exclusive_group()
    g.add_argument("--preset", metavar="NAME",
                   help="take the tank, fill and liquid model of a built-in rig (see `rig list`)")
    g.add_argument("--config", metavar="FILE", help="take the tank, fill and liquid model of a TOML rig file")
    from sloshshaper.cli._args import CONTAINER_HELP

    p.add_argument("--container", metavar="SHAPE:KEY=VALUE,...", help=CONTAINER_HELP)
    p.add_argument("--length", type=float, default=None,
                   help="tank length along the motion, m (required without --preset/--config)")
    p.add_argument("--width", type=float, default=None,
                   help="tank width across the motion, m (required without --preset/--config)")
    p.add_argument("--fill", type=float, default=None,
                   help="liquid depth, m (required without --preset/--config)")
    p.add_argument("--wall-height", type=float, default=None, help="wall height, m (checks fill < wall)")
    p.add_argument("--model", choices=("fe", "analytic"), default=None,
                   help="model (default fe, or the rig's)")
    p.add_argument("--mesh", default=None, metavar="NXxNY",
                   help="FE mesh: elements along the length x along the depth (default 20x20, or the rig's)")
    p.add_argument("--count", type=int, default=None,
                   help=f"list only the first N modes (default: all FE modes, {_ANALYTIC_COUNT} analytic)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write a PNG: surface mode shapes and the velocity field of the first 3 modes "
                   "(with --fill-range: the frequencies against the fill)")
    p.add_argument("--fill-range", metavar="LO:HI[:N]", default=None,
                   help=f"first --count (default 3) excited frequencies at N fills from LO to HI, m "
                   f"(default N {_FILL_POINTS})")
    p.add_argument("--plot-mesh", metavar="FILE", default=None,
                   help="write a figure of the container's section mesh and its first 3 modes (mm)")
    p.set_defaults(func=run)
    return p


def _velocity_fields(args: argparse.Namespace, mesh: tuple[int, int], count: int) -> list:
    if args.model == "fe":
        fe = cached_fe_model(args.length, args.width, args.fill, mesh)
        return [fe.velocity_field(n) for n in range(1, count + 1)]
    return [rectangular_velocity_field(args.length, args.fill, n) for n in range(1, count + 1)]


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper modes``; the library's model advice is worded as the flag."""
    with flag_words({'liquid model "analytic"': "--model analytic"}):
        return _run(args)


def _rig_tank(args: argparse.Namespace) -> tuple[Tank, object]:
    """The rig's tank with the size flags applied, and its liquid; fills in ``--model``/``--mesh``."""
    import dataclasses

    from sloshshaper.cli._args import rig_from_args

    rig = rig_from_args(args)
    if args.fill_range is not None:
        args.fill = None  # the fills are the range's
    changes = {k: v for k, v in (("length_m", args.length), ("width_m", args.width),
                                 ("wall_height_m", args.wall_height), ("fill_m", args.fill)) if v is not None}
    with flag_words({"length_m": "--length", "width_m": "--width", "wall_height_m": "--wall-height",
                     "fill_m": "--fill"}):
        tank = dataclasses.replace(rig.tank, **changes)
    args.length, args.width, args.fill = tank.length_m, tank.width_m, tank.fill_m
    args.rig_name = rig.name if args.config is None else f"{rig.name} ({args.config})"
    if tank.container is not None:
        args.rig_name += f", {_container_words(tank)}"
    if args.model is None:
        args.model = rig.liquid.model
    if args.mesh is None:
        args.mesh = "x".join(str(n) for n in rig.liquid.mesh)
    return tank, rig.liquid


def _container_table(container) -> dict:
    from sloshshaper.liquid.container_spec import container_table

    return container_table(container)


def _container_words(tank: Tank) -> str:
    c = tank.container
    name = getattr(c, "name", tank.shape)
    kind = "" if name == tank.shape else f"{tank.shape}, "
    return f"{name} ({kind}{tank.length_m * 1e3:.4g} mm wide, {tank.wall_height_m * 1e3:.4g} mm high)"


def parse_fill_range(text: str) -> tuple:
    """``LO:HI[:N]`` as (fills, m, as an array of N from LO to HI)."""
    import numpy as np

    parts = str(text).split(":")
    if len(parts) not in (2, 3) or not all(s.strip() for s in parts):
        raise SloshshaperError(f"--fill-range must be LO:HI or LO:HI:N (fills in m), got {text!r}")
    lo, hi = parse_float("--fill-range", parts[0]), parse_float("--fill-range", parts[1])
    if not 0 < lo < hi:
        raise SloshshaperError(f"--fill-range needs 0 < LO < HI (m), got LO {lo:g}, HI {hi:g}")
    n = parse_int("--fill-range N", parts[2], lo=2) if len(parts) == 3 else _FILL_POINTS
    if n > _MAX_FILL_POINTS:
        raise SloshshaperError(f"--fill-range N must be at most {_MAX_FILL_POINTS}, got {n}")
    return np.linspace(lo, hi, n)


def _fill_curve(args: argparse.Namespace, tank, liquid) -> int:
    """``--fill-range``: the first excited frequencies at each fill; printed, as JSON, or plotted."""
    import numpy as np

    from sloshshaper.cli import print_json

    fills = parse_fill_range(args.fill_range)
    count = 3 if args.count is None else args.count
    if count < 1:
        raise SloshshaperError(f"count must be >= 1, got {count}")
    container = getattr(tank, "container", None)
    if container is not None:
        from sloshshaper.liquid.container_fe import frequencies_against_fill

        with flag_words({"fill_m": "--fill-range fill", "fills_m": "--fill-range"}):
            freqs = frequencies_against_fill(container, fills, count=count)
        how = "section FE (first harmonic)" if tank.shape != "prismatic" else "section FE"
    else:
        freqs = np.full((fills.size, count), np.nan)
        mesh = parse_mesh(args.mesh or "20x20")
        for k, h in enumerate(fills):
            with flag_words({"fill_m": "--fill-range fill", "fill": "--fill-range fill"}):
                t = tank.with_fill(float(h)) if isinstance(tank, Tank) else (tank[0], tank[1], float(h))
                m = liquid_modes(t, model=args.model, mesh=mesh, full=True)
            f = m.frequencies_hz[m.excited][:count]
            freqs[k, : f.size] = f
        how = f"{args.model} model" + (f", {mesh[0]}x{mesh[1]} Q4 mesh" if args.model == "fe" else "")
    if args.plot:
        from sloshshaper.plotting.container import save_fill_curve_plot

        save_fill_curve_plot(args.plot, fills, freqs, title=f"first sloshing frequencies: {how}")
    if args.json:
        table = [[None if np.isnan(v) else float(v) for v in row] for row in freqs]
        print_json({"fills_m": np.round(fills, 12).tolist(), "frequencies_hz": table, "count": count,
                    "model": how})
        return 0
    rig = f"rig {args.rig_name}, " if liquid is not None else ""
    print(f"{rig}first {count} excited frequencies against fill ({how})")
    print(f"{'fill_m':>9}  " + "  ".join(f"{'f' + str(j + 1) + '_hz':>9}" for j in range(count)))
    for h, row in zip(fills, freqs, strict=True):
        print(f"{h:>9.5f}  " + "  ".join(f"{v:>9.4f}" for v in row))
    for fig in (args.plot, args.plot_mesh):
        if fig:
            print(f"wrote {fig}")
    return 0


def _plot_mesh(path: str, tank) -> None:
    from sloshshaper.liquid.container_fe import container_model

    container = getattr(tank, "container", None)
    if container is None:
        raise SloshshaperError(
            "--plot-mesh draws the section mesh of a container (--container or a rig file's [tank] shape); "
            "a rectangular tank's Q4 mesh is a regular grid (see --plot for its modes)"
        )
    from sloshshaper.plotting.container import save_section_plot

    model = container_model(container, tank.fill_m, density_kg_per_m3=tank.density_kg_per_m3, mode_count=6)
    save_section_plot(path, model, container, title=f"{getattr(container, 'name', tank.shape)}, "
                      f"fill {tank.fill_m * 1e3:.4g} mm")


def _run(args: argparse.Namespace) -> int:
    from sloshshaper._files import check_figure_path
    from sloshshaper.cli import print_json

    for fig in (args.plot, args.plot_mesh):
        if fig:
            check_figure_path(fig)  # a bad figure name fails before any work or output
    if args.fill_range is not None and args.fill is not None:
        raise SloshshaperError("give --fill H or --fill-range LO:HI[:N], not both")
    liquid = None
    if args.preset is not None or args.config is not None or args.container is not None:
        tank, liquid = _rig_tank(args)
    else:
        need = (("--length", args.length), ("--width", args.width))
        need += (("--fill", args.fill),) if args.fill_range is None else ()
        missing = [f for f, v in need if v is None]
        if missing:
            raise SloshshaperError(
                f"give {', '.join(missing)} (m), or --preset/--config to take the rig's tank"
            )
        fill = args.fill if args.fill is not None else float(parse_fill_range(args.fill_range)[0])
        if args.wall_height is not None:
            tank = Tank(args.length, args.width, args.wall_height, fill)
        else:
            tank = (args.length, args.width, fill)  # type: ignore[assignment]
    args.model = args.model or "fe"
    if args.fill_range is not None:
        if args.plot_mesh:
            raise SloshshaperError("--plot-mesh draws one fill; leave out --fill-range")
        return _fill_curve(args, tank, liquid)
    if args.plot_mesh:
        _plot_mesh(args.plot_mesh, tank)
    mesh = parse_mesh(args.mesh or "20x20")
    if args.count is not None and args.count < 1:
        raise SloshshaperError(f"count must be >= 1, got {args.count}")
    nu = getattr(liquid, "viscosity_m2_s", None)
    modes = liquid_modes(tank, model=args.model, mesh=mesh, full=True, kinematic_viscosity_m2_s=nu)
    if liquid is not None:
        modes = liquid.apply_to(modes)  # type: ignore[attr-defined]
    count = args.count if args.count is not None else (modes.count if args.model == "fe" else _ANALYTIC_COUNT)
    if count > modes.count:
        raise SloshshaperError(f"count must be in [1, {modes.count}] for this model and mesh, got {count}")
    shown = modes.truncated(count, excited_only=False)
    container = getattr(tank, "container", None)
    if args.plot:
        from sloshshaper.plotting.liquid import save_modes_plot

        fields = [] if container is not None else _velocity_fields(args, mesh, min(3, modes.count))
        save_modes_plot(args.plot, shown, fields)
    if args.json:
        print_json({
            "model": shown.model,
            "frequencies_hz": shown.frequencies_hz.tolist(),
            "excited": shown.excited.tolist(),
            "sloshing_masses_kg": shown.sloshing_masses_kg.tolist(),
            "impulsive_mass_kg": shown.impulsive_mass_kg,
            "liquid_mass_kg": shown.liquid_mass_kg,
            **({"damping_ratios": shown.damping_ratios.tolist(), "container": _container_table(container)}
               if container is not None else {}),
        })
        return 0
    rig = f"rig {args.rig_name}, " if liquid is not None else ""
    if container is not None:
        from sloshshaper.liquid.container_fe import DEFAULT_SURFACE_ELEMENTS

        across = "half-width" if tank.shape == "prismatic" else "radius"
        where = (f"section mesh, {DEFAULT_SURFACE_ELEMENTS} elements across the surface {across}"
                 if args.model == "fe" else "Bessel-root theory")
        damping = "laminar boundary-layer damping" if nu is not None and liquid.damping_ratio is None else ""
        print(f"{rig}{shown.model} model ({where}): fill = {args.fill:g} m"
              + (f", {damping} (nu {nu:g} m^2/s)" if damping else ""))
    else:
        where = f"{mesh[0]}x{mesh[1]} Q4 mesh" if args.model == "fe" else "potential-flow theory"
        print(f"{rig}{args.model} model ({where}): L = {args.length:g} m, B = {args.width:g} m, "
              f"fill = {args.fill:g} m")
    print(f"{'mode':>4}  {'freq_hz':>9}  {'excited':>7}  {'gamma':>8}  {'mass_kg':>10}  {'zeta':>7}")
    for n in range(shown.count):
        ex = bool(shown.excited[n])
        print(
            f"{n + 1:>4}  {shown.frequencies_hz[n]:>9.4f}  {'yes' if ex else 'no':>7}  "
            f"{shown.wall_participation[n]:>8.4f}  {shown.sloshing_masses_kg[n]:>10.6f}  "
            f"{shown.damping_ratios[n]:>7.4f}"
        )
    print(f"impulsive mass {shown.impulsive_mass_kg:.6f} kg, liquid mass {shown.liquid_mass_kg:.6f} kg "
          f"(modes not listed count as impulsive)")
    for fig in (args.plot, args.plot_mesh):
        if fig:
            print(f"wrote {fig}")
    return 0
