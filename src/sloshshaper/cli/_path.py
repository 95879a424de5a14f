"""``simulate --path PATH.csv``: the rig's container following a planar x–y path.

The path file has the columns ``time_s, x_m, y_m`` (header row; rows counted from 1 after
it). Each coordinate is run as a sampled setpoint on the rig's own axis model, one 1-D run per
direction, and the wall slosh is combined over the perimeter
(:func:`sloshshaper.simulate.planar.simulate_path`: √(A² + B²) for a container of revolution,
the wall-point maximum of a rectangular tank). A shaper option filters both coordinates.
``--csv`` writes ``t_s, x_m, y_m, wall_x_m, wall_y_m, wall_height_m``; ``--plot`` draws the
path and the perimeter's wall elevation against time.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError

__all__ = ["run_path"]


def _series(res: Any, n: int, what: str) -> np.ndarray:
    if res is None:
        return np.zeros(n)
    return getattr(res, what)


def _csv_writer(out: Any):
    def write(p: Any) -> None:
        rx, ry = out.runs["x"], out.runs["y"]
        n = out.time_s.size
        cols = [out.time_s, _series(rx, n, "x_m"), _series(ry, n, "x_m"), _series(rx, n, "wall_elevation_m"),
                _series(ry, n, "wall_elevation_m"), out.wall_height_m]
        head = "t_s,x_m,y_m,wall_x_m,wall_y_m,wall_height_m"
        np.savetxt(p, np.column_stack(cols), delimiter=",", header=head, comments="", fmt="%.9g")
    return write


def _mm(v: float | None) -> str:
    return "undefined (a run did not settle)" if v is None or not np.isfinite(v) else f"{v * 1e3:.2f} mm"


def run_path(args: argparse.Namespace, rig: Any, shaper: Any, label: str, dt: float | None) -> int:
    """Run ``simulate --path`` (module docstring) and print its result; exit 1 if a run did not settle.

    Parameters
    ----------
    args : argparse.Namespace
        The simulate options (``path``, ``json``, ``csv``, ``plot``).
    rig : Rig
        The rig with its container, axis and settle rule.
    shaper : Shaper or None
        Filters both coordinates.
    label : str
        The shaper's words.
    dt : float or None
        ``--dt``.

    Returns
    -------
    int
        0 if both runs settled, else 1.

    Raises
    ------
    SloshshaperError
        For a bad path file (naming the row), a prismatic trough, or a refused run.
    """
    from sloshshaper._files import write_files
    from sloshshaper.simulate.planar import load_path_csv, simulate_path

    if args.profile is not None or args.distance is not None:
        raise SloshshaperError("--path is the move: leave out --profile and --distance")
    path = load_path_csv(args.path)
    out = simulate_path(rig, path, shaper, dt_s=dt)
    runs = {a: r for a, r in out.runs.items() if r is not None}
    settled = all(r.settled for r in runs.values())
    fb = rig.tank.freeboard_m
    peak = out.peak_wall_m
    outputs = [(args.csv, _csv_writer(out))] if args.csv else []
    if args.plot:
        from sloshshaper.plotting.container import save_path_plot

        outputs.append((args.plot, lambda p: save_path_plot(p, path, out, title=f"{rig.name}: {args.path}")))
    write_files(outputs)
    modes = rig.modes()
    if args.json:
        from sloshshaper.cli import print_json

        print_json({
            "path": str(args.path), "rows": int(path.time_s.size), "shape": rig.tank.shape,
            "peak_wall_m": peak, "residual_wall_m": None if not settled else out.residual_wall_m,
            "settle_time_s": None if not settled else out.settle_time_s,
            "freeboard_m": fb, "spill": bool(peak >= fb), "rule": out.rule, "shaper": label,
            "axis": rig.axis.model, "modes": int(modes.count),
            "runs": {a: r.to_dict() for a, r in runs.items()},
        })
        return 0 if settled else 1
    t, x, y = path.time_s, path.x_m, path.y_m
    tank = rig.tank
    lines = [
        f"rig             {rig.name}: {tank.shape} tank, fill {tank.fill_m:g} m, axis {rig.axis.model} "
        "(one run per direction)",
        f"path            {args.path}: {t.size} rows over {t[-1]:.4g} s, x {x.min():.4g}..{x.max():.4g} m, "
        f"y {y.min():.4g}..{y.max():.4g} m",
        f"command         {label}",
        f"peak wall       {peak * 1e3:.2f} mm  (freeboard {fb * 1e3:.1f} mm, margin "
        f"{(fb - peak) * 1e3:.1f} mm{', SPILLS' if peak >= fb else ''})",
        f"residual wall   {_mm(out.residual_wall_m if settled else None)}"
        + (f" (after {out.settle_time_s:.3f} s)" if settled else ""),
    ]
    for a, r in runs.items():
        state = f"settled {r.settling_time_s:.3f} s" if r.settled else f"NOT settled: {r.not_settled_reason}"
        lines.append(f"{a} run           peak {r.peak_slosh_m * 1e3:.2f} mm, {state}, "
                     f"final error {r.final_error_m * 1e3:+.2f} mm")
    lines += [
        f"combined        {out.rule}",
        f"modes           {modes.count} retained (x direction: to {modes.frequencies_hz[-1]:.4g} Hz), "
        f"step {runs[next(iter(runs))].dt_s:g} s",
    ]
    lines += [f"wrote           {f}" for f in (args.csv, args.plot) if f]
    print("\n".join(lines))
    return 0 if settled else 1
