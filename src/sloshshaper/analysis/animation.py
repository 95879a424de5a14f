"""Free-surface animation data: the tank, its liquid surface and the cart, per shaper.

:func:`free_surface_animation` simulates the move once per shaper with every
free-surface node kept (``simulate(..., keep_nodes=True)``: the elevation
``η_j(t) = Σ_n shapes[n, j] η_n(t)`` of the FE surface nodes, DESIGN.md / the
:class:`~sloshshaper.liquid.SloshModes` convention) and resamples the records onto the
frame times. :meth:`SloshAnimation.to_gif` draws them side by side (unshaped and
shaped) with matplotlib and writes a GIF with pillow.

Examples
--------
>>> from sloshshaper.rig import preset                                 # doctest: +SKIP
>>> anim = free_surface_animation(preset("thesis-lab"), {"unshaped": None}, fps=10)  # doctest: +SKIP
>>> open("slosh.gif", "wb").write(anim.to_gif())                       # doctest: +SKIP
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive
from sloshshaper.shapers import Shaper

if TYPE_CHECKING:
    from sloshshaper.rig import Rig

__all__ = ["SloshAnimation", "free_surface_animation"]


@dataclass(frozen=True, eq=False)
class SloshAnimation:
    """Frames of several simulated moves on one time base (SI units).

    Parameters
    ----------
    names : tuple of str
        One label per move (``"unshaped"``, ``"ZV"``...), the panel titles.
    t_s : (T,) array
        Frame times, s.
    cart_x_m, command_x_m : (S, T) arrays
        Cart position and position command at each frame, m.
    surface_x_m : (m,) array
        Positions of the free-surface nodes in the tank, m (0 = rear wall).
    elevation_m : (S, T, m) array
        Free-surface elevation at each node, m.
    length_m, fill_m, wall_height_m : float
        Tank length, liquid depth and wall height, m.
    distance_m : float
        Commanded move distance, m.
    settling_time_s, peak_slosh_m, residual_slosh_m : (S,) arrays
        Metrics of each move (DESIGN.md "Metrics"): s, m, m.

    Raises
    ------
    SloshshaperError
        If an array is not finite, the cart or command arrays do not reshape to (S, T), or
        ``elevation_m`` is not of shape (S, T, m).
    """

    names: tuple[str, ...]
    t_s: np.ndarray
    cart_x_m: np.ndarray
    command_x_m: np.ndarray
    surface_x_m: np.ndarray
    elevation_m: np.ndarray
    length_m: float
    fill_m: float
    wall_height_m: float
    distance_m: float
    settling_time_s: np.ndarray
    peak_slosh_m: np.ndarray
    residual_slosh_m: np.ndarray

    def __post_init__(self) -> None:
        s = len(self.names)
        t = as_float_array("t_s", self.t_s)
        x = as_float_array("surface_x_m", self.surface_x_m)
        for name in ("cart_x_m", "command_x_m"):
            arr = as_float_array(name, np.reshape(getattr(self, name), (s, t.size)), ndim=2)
            object.__setattr__(self, name, arr)
        el = np.array(self.elevation_m, dtype=float)
        if el.shape != (s, t.size, x.size) or not np.all(np.isfinite(el)):
            raise SloshshaperError(
                f"elevation_m must be finite with shape {(s, t.size, x.size)}, got {el.shape}"
            )
        el.setflags(write=False)
        object.__setattr__(self, "elevation_m", el)
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "surface_x_m", x)
        for name in ("settling_time_s", "peak_slosh_m", "residual_slosh_m"):
            object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=float).reshape(s))

    @property
    def fps(self) -> float:
        """Frames per second."""
        return float(1.0 / np.mean(np.diff(self.t_s))) if self.t_s.size > 1 else 1.0

    def to_gif(self, *, dpi: int = 72) -> bytes:
        """The animation as GIF bytes (:func:`sloshshaper.plotting.animation.animation_gif`).

        Parameters
        ----------
        dpi : int, default 72
            Resolution of the frames, dots per inch.

        Returns
        -------
        bytes
            The GIF file's contents, one frame per entry of ``t_s``.

        Raises
        ------
        SloshshaperError
            If ``dpi`` is not an integer from 10 to 200.
        """
        from sloshshaper.plotting.animation import animation_gif

        return animation_gif(self, dpi=dpi)

    def save_gif(self, path: str | os.PathLike[str], *, dpi: int = 72) -> None:
        """Write :meth:`to_gif` to ``path`` atomically.

        Parameters
        ----------
        path : str or os.PathLike
            The GIF file.
        dpi : int, default 72
            Resolution of the frames, dots per inch.

        Raises
        ------
        SloshshaperError
            If ``dpi`` is not an integer from 10 to 200 (nothing is written).
        """
        from sloshshaper._files import write_bytes

        write_bytes(path, self.to_gif(dpi=dpi))




def free_surface_animation(
    rig: Rig,
    shapers: Mapping[str, Shaper | None],
    *,
    duration_s: float = 5.0,
    fps: float = 15.0,
) -> SloshAnimation:
    """Simulate each move with every surface node kept and sample it at ``fps`` frames per second.

    Parameters
    ----------
    rig : Rig
        The rig (its tank, fill and move).
    shapers : mapping of name -> Shaper or None
        The moves to show side by side; ``None`` is the unshaped move.
    duration_s : float
        Length of the animation (and of each simulation), s.
    fps : float
        Frames per second (1..60).

    Returns
    -------
    SloshAnimation
        The moves resampled onto frames 0, 1/fps, … up to ``duration_s``.

    Raises
    ------
    SloshshaperError
        If ``shapers`` is not a non-empty mapping, ``duration_s`` or ``fps`` is not > 0,
        ``fps`` is outside [1, 60], or a simulation kept no surface nodes.
    """
    from sloshshaper.simulate import simulate

    if not isinstance(shapers, Mapping) or not shapers:
        raise SloshshaperError("shapers must be a non-empty mapping of name -> Shaper or None")
    dur = check_positive("duration_s", duration_s, "s")
    rate = check_positive("fps", fps, "1/s")
    if not 1.0 <= rate <= 60.0:
        raise SloshshaperError(f"fps must be in [1, 60], got {rate:g}")
    frames = np.arange(0.0, dur + 1e-9, 1.0 / rate)
    cart, cmd, elev, ts, pk, rs = [], [], [], [], [], []
    surface_x = None
    for name, shaper in shapers.items():
        res = simulate(rig, shaper, duration_s=dur, keep_nodes=True)
        t = np.asarray(res.t_s, dtype=float)
        if res.node_elevation_m is None:
            raise SloshshaperError(f"the simulation of {name!r} kept no surface nodes (node_elevation_m)")
        nodes = np.asarray(res.node_elevation_m, dtype=float)  # (N, nodes)
        cart.append(np.interp(frames, t, np.asarray(res.x_m, dtype=float)))
        cmd.append(np.interp(frames, t, np.asarray(res.x_cmd_m, dtype=float)))
        elev.append(np.stack([np.interp(frames, t, nodes[:, j]) for j in range(nodes.shape[1])], axis=1))
        ts.append(float(res.settling_time_s))
        pk.append(float(res.peak_slosh_m))
        rs.append(float(res.residual_slosh_m))
        if surface_x is None:
            surface_x = np.asarray(res.surface_x_m, dtype=float)
    tank = rig.tank
    return SloshAnimation(
        names=tuple(str(k) for k in shapers),
        t_s=frames,
        cart_x_m=np.array(cart),
        command_x_m=np.array(cmd),
        surface_x_m=surface_x,
        elevation_m=np.array(elev),
        length_m=float(tank.length_m),
        fill_m=float(tank.fill_m),
        wall_height_m=float(tank.wall_height_m),
        distance_m=float(rig.command.distance_m),
        settling_time_s=np.array(ts),
        peak_slosh_m=np.array(pk),
        residual_slosh_m=np.array(rs),
    )
