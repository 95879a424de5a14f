"""`VelocityField`: the liquid velocity of one slosh mode sampled over the liquid region.

For linear potential flow the dynamic pressure and the velocity are related by Euler's
equation ρ ∂v/∂t = −∇p, so in a mode oscillating at ω the velocity amplitude is
v = ∇p / (ρ ω) up to the phase (a quarter period) and the arbitrary mode sign. Thesis
Fig. 2-5 draws these arrows for the first three modes; tangency at the walls and at the
bottom is the boundary condition ∂p/∂n = 0 of a tank at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive

__all__ = ["VelocityField"]


@dataclass(frozen=True)
class VelocityField:
    """Velocity arrows of one mode on a grid of points in the liquid (SI units).

    Parameters
    ----------
    x_m, z_m : (k,) arrays
        Sample points, m; 0 ≤ x ≤ length_m, −fill_m ≤ z ≤ 0 (z = 0 is the still surface).
    u, w : (k,) arrays
        Horizontal and vertical velocity per unit wall elevation amplitude, m/s per m
        (∇p/(ρω) with the mode's surface pressure scaled so the wall elevation is 1 m).
    mode : int
        Mode number, 1-based, in ascending frequency order.
    frequency_hz : float
        Natural frequency of the mode, Hz.
    length_m, fill_m : float
        Liquid region, m.
    model : str
        Which model computed it (``"fe"`` or ``"analytic"``).

    Raises
    ------
    SloshshaperError
        If ``x_m``, ``z_m``, ``u``, ``w`` are not finite 1-D arrays of equal length, ``mode`` is
        not a whole number >= 1, or ``frequency_hz``, ``length_m``, ``fill_m`` is not finite and > 0.
    """

    x_m: np.ndarray
    z_m: np.ndarray
    u: np.ndarray
    w: np.ndarray
    mode: int
    frequency_hz: float
    length_m: float
    fill_m: float
    model: str

    def __post_init__(self) -> None:
        arrays = {k: as_float_array(k, getattr(self, k)) for k in ("x_m", "z_m", "u", "w")}
        sizes = {a.size for a in arrays.values()}
        if len(sizes) != 1:
            raise SloshshaperError(f"x_m, z_m, u, w must have equal lengths, got {sorted(sizes)}")
        for k, a in arrays.items():
            object.__setattr__(self, k, a)
        if int(self.mode) != self.mode or self.mode < 1:
            raise SloshshaperError(f"mode must be a whole number >= 1, got {self.mode!r}")
        object.__setattr__(self, "mode", int(self.mode))
        object.__setattr__(self, "frequency_hz", check_positive("frequency_hz", self.frequency_hz, "Hz"))
        object.__setattr__(self, "length_m", check_positive("length_m", self.length_m, "m"))
        object.__setattr__(self, "fill_m", check_positive("fill_m", self.fill_m, "m"))

    @property
    def speed(self) -> np.ndarray:
        """|v| at each point, m/s per m of wall elevation."""
        return np.hypot(self.u, self.w)

    def plot(self, ax=None):
        """Draw the arrows (delegates to :func:`sloshshaper.plotting.liquid.velocity_field_plot`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure when None.

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from sloshshaper.plotting.liquid import velocity_field_plot

        return velocity_field_plot(self, ax=ax)
