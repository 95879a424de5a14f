"""`Tank`: an upright open container partly filled with liquid (rectangular, or any container shape).

The tank moves along its ``length_m`` (x); ``width_m`` is the out-of-plane size (y) and
``wall_height_m`` the inside height of the walls. The liquid stands ``fill_m`` deep and must
stay below the wall top (``fill_m < wall_height_m``); ``freeboard_m = wall_height_m - fill_m``
is the height the free surface may rise at a wall before it spills (DESIGN.md "Metrics").

A tank of another shape carries its ``container`` (:class:`~sloshshaper.liquid.containers.Cylinder`,
:class:`~sloshshaper.liquid.containers.Axisymmetric` or :class:`~sloshshaper.liquid.prismatic.Prismatic`;
build it with :meth:`Tank.of`): its sizes are then the container's extent (``length_m`` along
the motion: the largest diameter, or the section's width for a trough moved across it;
``width_m`` across: the diameter, or the trough's length; ``wall_height_m``: its inside height),
so the freeboard and every size-based check downstream read the same fields; its liquid mass
is ρ·V(fill) of the container and its modes those of
:func:`sloshshaper.liquid.container_fe.container_modes`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, check_in_range, check_positive
from sloshshaper.liquid.containers import Axisymmetric, Cylinder
from sloshshaper.liquid.prismatic import Prismatic

__all__ = ["SHAPES", "TANK_SIZE_RANGE_M", "Tank", "check_tank_size", "container_extent_m"]

#: The container shapes a tank may have (the rig file's ``[tank] shape``).
SHAPES = ("rectangular", "cylinder", "axisymmetric", "prismatic")

#: Accepted tank sizes (length, width, wall height, fill), m: 0.1 mm to 1 km. Far outside
#: the liquid models' validity (capillarity below mm, no rigid tank of km), and beyond it
#: the FE matrices under/overflow (length 1e-300 gave inf/NaN, fill 1e308 a singular LU).
TANK_SIZE_RANGE_M = (1e-4, 1e3)
#: Accepted liquid density, kg/m³: (0, 1e5] (above mercury's 13 534; a dry run uses a tiny
#: density); beyond it the FE masses overflow (density 1e308 gave inf/NaN participations).
DENSITY_RANGE_KG_M3 = (0.0, 1e5)


def check_tank_size(name: str, value: float) -> float:
    """Return ``value`` (m) or raise unless 0 < value and it lies in :data:`TANK_SIZE_RANGE_M`."""
    check_positive(name, value, "m")
    return check_in_range(name, value, *TANK_SIZE_RANGE_M, unit="m")


def container_extent_m(container: Cylinder | Axisymmetric | Prismatic) -> tuple[float, float, float]:
    """``(length along the motion, width across, inside height)`` of a container, m.

    Parameters
    ----------
    container : Cylinder, Axisymmetric or Prismatic
        The container.

    Returns
    -------
    tuple of float
        Revolution: (2·r_max, 2·r_max, height); trough: (section width, trough length, height).

    Raises
    ------
    SloshshaperError
        If ``container`` is of another type.
    """
    if isinstance(container, Cylinder):
        d = 2.0 * container.radius_m
        return d, d, container.height_m
    if isinstance(container, Axisymmetric):
        d = 2.0 * float(container.profile_rz_m[:, 0].max())
        return d, d, container.height_m
    if isinstance(container, Prismatic):
        return float(np.ptp(container.section_yz_m[:, 0])), container.length_m, container.height_m
    raise SloshshaperError(
        f"tank container must be a Cylinder, Axisymmetric or Prismatic, got {type(container).__name__}"
    )


@dataclass(frozen=True)
class Tank:
    """Rigid upright rectangular tank with liquid (SI units).

    Parameters
    ----------
    length_m : float
        Inside length along the motion, m.
    width_m : float
        Inside width across the motion, m.
    wall_height_m : float
        Inside height of the walls, m.
    fill_m : float
        Liquid depth, m; ``0 < fill_m < wall_height_m``. Every size lies in
        :data:`TANK_SIZE_RANGE_M` = [1e-4, 1e3] m.
    density_kg_per_m3 : float
        Liquid density, kg/m³ (water: 1000).
    container : Cylinder, Axisymmetric or Prismatic, optional
        The container's shape when it is not a rectangular box (build with :meth:`of`); the
        sizes must then be its extent (:func:`container_extent_m`).

    Raises
    ------
    SloshshaperError
        If a size is outside :data:`TANK_SIZE_RANGE_M`, ``density_kg_per_m3`` is not finite and
        > 0, ``fill_m >= wall_height_m``, or, with a container, the sizes are not its extent or
        the container refuses the fill.

    Examples
    --------
    The thesis lab tank (10 × 10 × 8 cm, 4 cm of water; thesis §3.1 and table 2-1):

    >>> tank = Tank.lab()
    >>> round(tank.liquid_mass_kg, 6), round(tank.freeboard_m, 6)
    (0.4, 0.04)
    >>> tank.with_fill(0.03).fill_m
    0.03
    """

    length_m: float
    width_m: float
    wall_height_m: float
    fill_m: float
    density_kg_per_m3: float = 1000.0
    container: Cylinder | Axisymmetric | Prismatic | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "length_m", check_tank_size("length_m", self.length_m))
        set_(self, "width_m", check_tank_size("width_m", self.width_m))
        set_(self, "wall_height_m", check_tank_size("wall_height_m", self.wall_height_m))
        set_(self, "fill_m", check_tank_size("fill_m", self.fill_m))
        set_(self, "density_kg_per_m3", check_in_range(
            "density_kg_per_m3", self.density_kg_per_m3, *DENSITY_RANGE_KG_M3, lo_open=True, unit="kg/m^3"))
        if self.fill_m >= self.wall_height_m:
            raise SloshshaperError(
                f"fill_m must be below the wall height: 0 < fill_m < {self.wall_height_m:.6g} m, "
                f"got {self.fill_m:.6g} m"
            )
        if self.container is not None:
            extent = container_extent_m(self.container)
            given = (self.length_m, self.width_m, self.wall_height_m)
            for name, want, got in zip(("length_m", "width_m", "wall_height_m"), extent, given, strict=True):
                if abs(got - want) > 1e-12 * max(1.0, want):
                    raise SloshshaperError(
                        f"{name} = {got:.6g} m is set by the {self.shape} container ({want:.6g} m); "
                        "change the container instead"
                    )
            self.container.check_fill(self.fill_m)

    @classmethod
    def of(
        cls, container: Cylinder | Axisymmetric | Prismatic, fill_m: float, density_kg_per_m3: float = 1000.0
    ) -> Tank:
        """A tank of this container shape at a fill, its sizes the container's extent.

        Parameters
        ----------
        container : Cylinder, Axisymmetric or Prismatic
            The container.
        fill_m : float
            Liquid depth above its lowest point, m, in (0, height).
        density_kg_per_m3 : float
            Liquid density, kg/m³.

        Returns
        -------
        Tank
            With ``container`` set.

        Raises
        ------
        SloshshaperError
            If the container is of another type or refuses the fill.

        Examples
        --------
        >>> from sloshshaper.liquid.containers import Cylinder
        >>> t = Tank.of(Cylinder(0.049, 0.15), 0.08)
        >>> round(t.length_m, 6), t.shape, round(t.liquid_mass_kg, 4)
        (0.098, 'cylinder', 0.6034)
        """
        length, width, height = container_extent_m(container)
        return cls(length, width, height, fill_m, density_kg_per_m3, container)

    @property
    def shape(self) -> str:
        """One of :data:`SHAPES`: ``"rectangular"`` without a container."""
        if self.container is None:
            return "rectangular"
        if isinstance(self.container, Cylinder):
            return "cylinder"
        return self.container.kind

    @classmethod
    def lab(cls) -> Tank:
        """The thesis lab tank: L = B = 0.1 m, walls 0.08 m, 0.04 m of water (thesis §2.3.2, §3.1).

        Returns
        -------
        Tank
            ``Tank(0.1, 0.1, 0.08, 0.04)`` with water.
        """
        return cls(length_m=0.1, width_m=0.1, wall_height_m=0.08, fill_m=0.04)

    @property
    def liquid_mass_kg(self) -> float:
        """ρ·V(fill), kg: ρ·L·B·h for a rectangular tank, else the container's volume."""
        if self.container is not None:
            return self.container.liquid_mass_kg(self.fill_m, self.density_kg_per_m3)
        return self.density_kg_per_m3 * self.length_m * self.width_m * self.fill_m

    @property
    def freeboard_m(self) -> float:
        """wall_height_m − fill_m, m: how far the surface may rise at a wall before spilling."""
        return self.wall_height_m - self.fill_m

    def with_fill(self, fill_m: float) -> Tank:
        """Return a copy with another liquid depth, m (validated like the original).

        Parameters
        ----------
        fill_m : float
            New liquid depth, m; ``0 < fill_m < wall_height_m``.

        Returns
        -------
        Tank
            The copy.
        """
        return dataclasses.replace(self, fill_m=fill_m)
