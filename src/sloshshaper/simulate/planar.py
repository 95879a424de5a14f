r"""Planar (x–y) motion of an upright container of revolution: the wall slosh around the perimeter.

A container of revolution has, for each first-harmonic mode n, two degenerate modes: one
∝ cos θ excited by the acceleration a_x, one ∝ sin θ excited by a_y (θ from +x). By linear
superposition each family is the `SloshModes` of straight motion (:mod:`sloshshaper.liquid.modes`),
driven by its own axis:

    η̈_xn + 2ζ_nω_nη̇_xn + ω_n²η_xn = Γ_n a_x(t),   η̈_yn + … = Γ_n a_y(t),

with η_xn the elevation at the rear wall of the x motion (θ = π). The wall elevation at
angle θ is −(A cos θ + B sin θ), A = Σ_n η_xn, B = Σ_n η_yn, so the largest wall elevation
over the whole perimeter is

    h_wall(t) = √(A² + B²),   at θ*(t) = atan2(−B, −A).

Each family is integrated exactly for the interpolated drive by
:func:`sloshshaper.simulate.prescribed.modal_response` (acceleration piecewise linear, or
position piecewise linear with its velocity jumps as impulses). Linear potential flow: no
swirl, no wave breaking, no amplitude-dependent frequency; rotation of the container about
its own axis drives no potential flow and is ignored.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array
from sloshshaper._text import read_text
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.simulate.prescribed import modal_response

__all__ = [
    "PathSlosh", "PlanarPath", "PlanarSlosh", "check_path_times", "load_path_csv", "planar_slosh",
    "simulate_path",
]

#: Relative spread of the sample intervals accepted as "uniform" (CSV rounding of the times).
_UNIFORM_RTOL = 1e-3


@dataclass(frozen=True, eq=False)
class PlanarSlosh:
    """Wall slosh of a container of revolution on a planar path (SI units, read-only arrays).

    Parameters
    ----------
    time_s : (N,) ndarray
        Sample times, s, uniform from the first.
    wall_x_m, wall_y_m : (N,) ndarray
        A = Σ η_xn and B = Σ η_yn: the wall elevations at θ = π and θ = −π/2 (the rear walls of
        the x and y motions), m.
    """

    time_s: np.ndarray
    wall_x_m: np.ndarray
    wall_y_m: np.ndarray

    @property
    def wall_height_m(self) -> np.ndarray:
        """Largest wall elevation over the perimeter, √(A² + B²), m."""
        return np.hypot(self.wall_x_m, self.wall_y_m)

    @property
    def wall_angle_rad(self) -> np.ndarray:
        """Angle θ* (from +x) of the highest wall point, rad."""
        return np.arctan2(-self.wall_y_m, -self.wall_x_m)

    def wall_elevation_m(self, theta_rad: float) -> np.ndarray:
        """Elevation at the wall point at angle ``theta_rad`` (from +x), m.

        Parameters
        ----------
        theta_rad : float
            Angle of the wall point, rad.

        Returns
        -------
        (N,) ndarray
            −(A cos θ + B sin θ), m.
        """
        return -(self.wall_x_m * np.cos(theta_rad) + self.wall_y_m * np.sin(theta_rad))


def check_path_times(time_s) -> float:
    """Return the sample period of a path's times, s, or raise naming the first bad row.

    Parameters
    ----------
    time_s : (N,) array
        Times, s, strictly increasing and uniformly spaced (N >= 2).

    Returns
    -------
    float
        The mean sample period, s.

    Raises
    ------
    SloshshaperError
        If a time is not finite, the times do not increase (naming the row), or a step differs
        from the median step by more than 0.1 % (naming the row).
    """
    t = as_float_array("time_s", time_s)
    if t.size < 2:
        raise SloshshaperError(f"a path needs at least 2 samples, got {t.size}")
    d = np.diff(t)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise SloshshaperError(
            f"path time must increase: row {k} has t = {t[k]:.6g} s after {t[k - 1]:.6g} s"
        )
    dt = (t[-1] - t[0]) / (t.size - 1)
    typical = float(np.median(d))
    off = np.flatnonzero(np.abs(d - typical) > _UNIFORM_RTOL * typical)
    if off.size:
        k = int(off[0]) + 1
        raise SloshshaperError(
            f"path samples must be uniform: row {k} is {d[k - 1]:.6g} s after row {k - 1}, "
            f"the usual step is {typical:.6g} s"
        )
    return float(dt)


def planar_slosh(
    modes: SloshModes, time_s, x, y, *, drive: str = "acceleration"
) -> PlanarSlosh:
    """Wall slosh of a container of revolution following a planar path (module docstring).

    Parameters
    ----------
    modes : SloshModes
        The first-harmonic modes of the container (e.g. from
        :func:`sloshshaper.liquid.container_fe.container_modes` or ``cylinder_modes``).
    time_s : (N,) array
        Uniform sample times, s, strictly increasing (the container at rest at the first).
    x, y : (N,) arrays
        Accelerations a_x, a_y, m/s² (``drive="acceleration"``) or positions, m
        (``drive="position"``).
    drive : {"acceleration", "position"}
        What ``x`` and ``y`` are.

    Returns
    -------
    PlanarSlosh
        A(t), B(t) and the perimeter maximum.

    Raises
    ------
    SloshshaperError
        If the times are not strictly increasing and uniform (naming the row), the arrays differ
        in length, or ``drive`` is unknown.

    Examples
    --------
    >>> import numpy as np
    >>> from sloshshaper.liquid import cylinder_modes
    >>> t = np.arange(0, 2, 0.01)
    >>> ax = np.where(t < 0.5, 1.0, 0.0); ay = np.where(t < 0.5, 1.0, 0.0)
    >>> s = planar_slosh(cylinder_modes(0.049, 0.08, damping_ratio=0.0), t, ax, ay)
    >>> bool(np.allclose(s.wall_x_m, s.wall_y_m))    # a diagonal move: both families alike
    True
    """
    dt = check_path_times(time_s)
    ax = as_float_array("x", x)
    ay = as_float_array("y", y)
    n = np.asarray(time_s).size
    if ax.size != n or ay.size != n:
        raise SloshshaperError(f"x and y need {n} samples (one per time), got {ax.size} and {ay.size}")
    ex = modal_response(modes, dt, ax, drive=drive)
    ey = modal_response(modes, dt, ay, drive=drive)
    t = np.asarray(time_s, dtype=float).copy()
    a, b = ex.sum(axis=1), ey.sum(axis=1)
    for arr in (t, a, b):
        arr.setflags(write=False)
    return PlanarSlosh(time_s=t, wall_x_m=a, wall_y_m=b)


# --------------------------------------------------------------------- a rig following an x–y path
@dataclass(frozen=True)
class PlanarPath:
    """A commanded x–y path of the container (SI units, read-only arrays).

    Parameters
    ----------
    time_s : (N,) array
        Times, s, strictly increasing (N >= 2); shifted to start at 0.
    x_m, y_m : (N,) arrays
        Setpoints along x and y, m (linear between rows, held after the last; the move is
        taken relative to the first row).
    source : str
        Where it came from (a file name), for messages.

    Raises
    ------
    SloshshaperError
        If the arrays are not finite, differ in length, or the times do not increase (naming the
        row).
    """

    time_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        t = as_float_array("path time_s", self.time_s)
        x = as_float_array("path x_m", self.x_m)
        y = as_float_array("path y_m", self.y_m)
        where = f"{self.source}: " if self.source else ""
        if not (t.size == x.size == y.size):
            raise SloshshaperError(
                f"{where}path time_s, x_m and y_m differ in length: {t.size}, {x.size}, {y.size}")
        if t.size < 2:
            raise SloshshaperError(f"{where}a path needs at least 2 rows, got {t.size}")
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            k = int(bad[0]) + 1
            raise SloshshaperError(
                f"{where}path time must increase: row {k + 1} has time_s = {t[k]:.6g} s after "
                f"{t[k - 1]:.6g} s in row {k} (rows counted from 1 after the header)"
            )
        for name, arr in (("time_s", t - t[0]), ("x_m", x), ("y_m", y)):
            arr = np.array(arr, dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def axis_profile(self, axis: str):
        """The path along one axis as a :class:`~sloshshaper.shapers.SampledProfile`, or None if it stays put.

        Parameters
        ----------
        axis : {"x", "y"}
            Which coordinate.

        Returns
        -------
        SampledProfile or None
        """
        from sloshshaper.shapers.profile_types import SampledProfile

        v = self.x_m if axis == "x" else self.y_m
        if np.ptp(v) == 0.0:
            return None
        return SampledProfile(self.time_s, v, self.source)


def load_path_csv(path) -> PlanarPath:
    """Read a path CSV with the header ``time_s,x_m,y_m`` (any column order, extra columns ignored).

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    PlanarPath

    Raises
    ------
    SloshshaperError
        If the file cannot be read, a column is missing, a value is not a number (naming the row
        and column), or the times do not increase (naming the row).
    """
    import csv
    from pathlib import Path

    p = Path(path)
    text = read_text(p, "path file")
    rows = [r for r in csv.reader(text.splitlines()) if r and any(c.strip() for c in r)]
    if not rows:
        raise SloshshaperError(f"{p}: empty path file; expected the header time_s,x_m,y_m")
    head = [c.strip() for c in rows[0]]
    cols = {}
    for name in ("time_s", "x_m", "y_m"):
        if name not in head:
            raise SloshshaperError(
                f"{p}: missing column {name} (header {','.join(head)}; expected time_s,x_m,y_m)")
        cols[name] = head.index(name)
    data = np.empty((len(rows) - 1, 3))
    for k, row in enumerate(rows[1:], start=1):
        for j, name in enumerate(("time_s", "x_m", "y_m")):
            cell = row[cols[name]].strip() if cols[name] < len(row) else ""
            try:
                data[k - 1, j] = float(cell)
            except ValueError:
                raise SloshshaperError(f"{p}: row {k} {name} must be a number, got {cell!r}") from None
            if not np.isfinite(data[k - 1, j]):
                raise SloshshaperError(f"{p}: row {k} {name} must be finite, got {cell!r}")
    return PlanarPath(data[:, 0], data[:, 1], data[:, 2], str(p))


@dataclass(frozen=True, eq=False)
class PathSlosh:
    """The wall slosh of a rig whose container follows a planar path (SI units).

    Parameters
    ----------
    time_s : (N,) ndarray
        Times, s.
    wall_height_m : (N,) ndarray
        Largest wall elevation over the whole perimeter at each instant, m (:func:`simulate_path`).
    runs : dict
        ``{"x": SimResult or None, "y": SimResult or None}``: the 1-D run of each direction
        (None: the path does not move along it).
    rule : str
        How the two runs were combined, in words.
    """

    time_s: np.ndarray
    wall_height_m: np.ndarray
    runs: dict
    rule: str

    @property
    def peak_wall_m(self) -> float:
        """max over the run of the perimeter's largest wall elevation, m."""
        return float(self.wall_height_m.max())

    @property
    def settle_time_s(self) -> float:
        """The later settling (or move end) of the two runs, s (nan if one did not settle)."""
        ends = [max(r.settling_time_s, r.move_end_s) for r in self.runs.values() if r is not None]
        return float(max(ends))

    @property
    def residual_wall_m(self) -> float:
        """max of the perimeter's wall elevation after :attr:`settle_time_s`, m (nan if not settled)."""
        t0 = self.settle_time_s
        if not np.isfinite(t0):
            return float("nan")
        return float(self.wall_height_m[self.time_s >= t0 - 1e-12].max())


def _y_rig(rig):
    """The rig as seen by a move along y: a rectangular tank turned (its width along the motion)."""
    import dataclasses

    tank = rig.tank
    if tank.container is not None:
        from sloshshaper.liquid.prismatic import Prismatic

        if isinstance(tank.container, Prismatic):
            raise SloshshaperError(
                "a planar path needs a container of revolution or a rectangular tank: a prismatic trough "
                "has modes across its section only"
            )
        return rig  # a container of revolution: the y family is the x family turned
    turned = dataclasses.replace(tank, length_m=tank.width_m, width_m=tank.length_m)
    return dataclasses.replace(rig, tank=turned)


def _perimeter_max(rx, ry, revolution: bool, n: int) -> np.ndarray:
    """Largest wall elevation over the perimeter from the x and y runs (see :func:`simulate_path`)."""
    zero = np.zeros(n)
    if revolution:
        a = zero if rx is None else rx.wall_elevation_m
        b = zero if ry is None else ry.wall_elevation_m
        return np.hypot(a, b)

    def walls(r):
        if r is None:
            return zero, zero, zero, zero
        e = r.node_elevation_m
        return e[:, 0], e[:, -1], e.max(axis=1), e.min(axis=1)

    x0, x1, xmax, xmin = walls(rx)
    y0, y1, ymax, ymin = walls(ry)
    # on a wall x = 0 or L the elevation is η_x(wall) + η_y(y) for every y of the surface; likewise on y walls
    parts = [np.abs(w + e) for w in (x0, x1) for e in (ymax, ymin)]
    parts += [np.abs(w + e) for w in (y0, y1) for e in (xmax, xmin)]
    return np.max(parts, axis=0)


def simulate_path(rig, path: PlanarPath, shaper=None, *, dt_s: float | None = None) -> PathSlosh:
    """The rig's container following a planar x–y path on the rig's axis: one 1-D run per direction.

    Linear superposition: the x axis carries the container along x(t) and couples with the
    liquid's x family of modes, the y axis along y(t) with the y family (each run is
    :func:`sloshshaper.simulate.simulate` of the rig with the path's coordinate as its sampled
    setpoint, on the same axis model, horizon and step). The largest wall elevation over the
    perimeter is then, at each instant,

    * a container of revolution: √(A² + B²), A and B the rear-wall elevations of the x and y
      runs (the x and y first-harmonic families are decoupled; module docstring);
    * a rectangular tank (length along x, width along y; the y run sees the tank turned):
      max over the wall points of |η_x(wall) + η_y(s)|, η_x the x run's surface at x = 0 or
      L and η_y(s) every point of the y run's surface (and vice versa), which for
      antisymmetric slosh is the corner value |η_x| + |η_y| with the signs combined.

    With a nonlinear axis (friction, saturation, a drive's limits) each direction keeps its own
    nonlinearity, but the liquid forces of the two families are not coupled to the other axis.

    Parameters
    ----------
    rig : Rig
        The set-up: its tank (rectangular or of revolution), liquid, axis and settle rule.
    path : PlanarPath
        The commanded path.
    shaper : Shaper, optional
        Filters each coordinate of the path (the same impulse train on both axes keeps the path's
        geometry: a linear filter commutes with the rotation).
    dt_s : float, optional
        Fixed step, s (default: :func:`sloshshaper.simulate.grid.choose_step` of both runs).

    Returns
    -------
    PathSlosh
        The perimeter maximum and both runs.

    Raises
    ------
    SloshshaperError
        If the container is a prismatic trough, the path does not move, or a run is refused
        (a horizon shorter than the path, a move beyond a servo's limits).
    """
    from sloshshaper.simulate.grid import choose_step
    from sloshshaper.simulate.horizon import horizon_s
    from sloshshaper.simulate.simulator import simulate

    revolution = rig.tank.container is not None
    rigs = {"x": rig, "y": _y_rig(rig)}
    profiles = {a: path.axis_profile(a) for a in ("x", "y")}
    moving = [a for a in ("x", "y") if profiles[a] is not None]
    if not moving:
        raise SloshshaperError("the path does not move: x_m and y_m are constant")
    h = dt_s if dt_s is not None else min(choose_step(rigs[a], rigs[a].modes()) for a in moving)
    duration = rig.command.duration_s
    if duration is None:
        duration = max(max(horizon_s(rigs[a], shaper, profiles[a]) for a in moving), float(path.time_s[-1]))
    runs = {a: None for a in ("x", "y")}
    for a in moving:
        runs[a] = simulate(rigs[a], shaper, command=profiles[a], duration_s=duration, dt_s=h,
                           keep_nodes=not revolution)
    n = runs[moving[0]].t_s.size
    height = _perimeter_max(runs["x"], runs["y"], revolution, n)
    rule = ("container of revolution: sqrt(A^2 + B^2) of the x and y runs' rear-wall elevations"
            if revolution else
            "rectangular tank: max over the wall points of |eta_x(wall) + eta_y(s)| and |eta_y(wall) + "
            "eta_x(s)| (the corners: |eta_x| + |eta_y| combined by sign)")
    t = runs[moving[0]].t_s
    height.setflags(write=False)
    return PathSlosh(time_s=t, wall_height_m=height, runs=runs, rule=rule)
