"""Sloshing modes of any container: the one call for cylinders, shapes of revolution and troughs.

:func:`container_model` meshes the liquid section of a :class:`~.containers.Cylinder`,
:class:`~.containers.Axisymmetric` or :class:`~.prismatic.Prismatic` at a fill and solves the
finite element model of :mod:`sloshshaper.liquid.section_fe`; :func:`container_modes` turns
it into the `SloshModes` every downstream command uses, damped by default with the viscous
boundary-layer estimate of :mod:`sloshshaper.liquid.viscous`;
:func:`frequencies_against_fill` gives the first frequencies over a range of fills.

Default mesh (measured, tests/test_axisym_fe.py): 96 elements across the free-surface radius
(or half-width of a trough),
size growing by 5 % of the depth: the first three cylinder frequencies within 0.1 % of the
Bessel-root theory and the sloshing masses within 0.5 %, in well under a second.

Meshers (``mesher``): ``"mapped"`` (:mod:`sloshshaper.liquid.section_mapped`, a tensor grid
mapped onto the half-section of a container of revolution, built with scikit-fem) and
``"triangle"`` (:mod:`sloshshaper.liquid.section_mesh`, Shewchuk's Triangle, for any section:
troughs, baffles). ``"auto"`` (the default) takes the mapped mesh for containers of
revolution — so cylinders, beakers, bottles, flasks and cones never import Triangle, whose
licence restricts commercial distribution — and Triangle for troughs.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array
from sloshshaper.liquid.analytic import GRAVITY
from sloshshaper.liquid.containers import Axisymmetric, Cylinder
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.liquid.prismatic import Prismatic
from sloshshaper.liquid.section_fe import SectionFEModel, solve_section
from sloshshaper.liquid.section_mapped import mapped_section_mesh
from sloshshaper.liquid.section_mesh import mesh_section
from sloshshaper.liquid.viscous import WATER_KINEMATIC_VISCOSITY_M2_S, stokes_layer_damping_ratios

__all__ = [
    "DEFAULT_GRADING",
    "DEFAULT_SURFACE_ELEMENTS",
    "FILL_CURVE_SURFACE_ELEMENTS",
    "MESHERS",
    "container_model",
    "container_modes",
    "frequencies_against_fill",
]

#: Elements across the free surface of the default mesh.
DEFAULT_SURFACE_ELEMENTS = 96
#: Growth of the element size with depth below the surface (fraction of the depth).
DEFAULT_GRADING = 0.05
#: Elements across the surface for fill curves (first frequencies only: within ~0.03 %).
FILL_CURVE_SURFACE_ELEMENTS = 48

#: ``mesher`` values (module docstring).
MESHERS = ("auto", "mapped", "triangle")

Container = Cylinder | Axisymmetric | Prismatic


def _resolve(container) -> tuple[Axisymmetric | Prismatic, bool]:
    if isinstance(container, Cylinder):
        return container.as_axisymmetric(), True
    if isinstance(container, Axisymmetric):
        return container, True
    if isinstance(container, Prismatic):
        return container, False
    raise SloshshaperError(
        f"container must be a Cylinder, Axisymmetric or Prismatic, got {type(container).__name__}"
    )


def container_model(
    container: Container,
    fill_m: float,
    *,
    surface_elements: int = DEFAULT_SURFACE_ELEMENTS,
    grading: float = DEFAULT_GRADING,
    density_kg_per_m3: float = 1000.0,
    gravity_m_per_s2: float = GRAVITY,
    mode_count: int | None = None,
    mesher: str = "auto",
) -> SectionFEModel:
    """Mesh the liquid section at ``fill_m`` and solve its condensed finite element model.

    Parameters
    ----------
    container : Cylinder, Axisymmetric or Prismatic
        The container.
    fill_m : float
        Liquid depth above the container's lowest point, m, in (0, height).
    surface_elements : int
        Elements across the free-surface radius (revolution, in [2, 400]) or half-width (trough,
        in [1, 200]).
    grading : float
        Growth of the element size with depth, >= 0 (0: uniform).
    density_kg_per_m3, gravity_m_per_s2 : float
        Liquid density, kg/m³, and gravity, m/s².
    mode_count : int, optional
        Solve only the lowest this many sloshing modes; default all.
    mesher : {"auto", "mapped", "triangle"}
        The mesher (module docstring); ``"mapped"`` only for a container of revolution.

    Returns
    -------
    SectionFEModel
        The solved model (mesh, condensed matrices, eigenpairs).

    Raises
    ------
    SloshshaperError
        If the container is of another type, the fill is outside (0, height), or the mesh
        parameters are invalid.
    """
    shape, axisym = _resolve(container)
    section = shape.liquid_section(fill_m)
    level = float(section[:, 1].max())
    across = surface_elements if axisym else 2 * surface_elements  # per radius or half-width
    slits = None if axisym else shape.baffles_yz_m
    if mesher not in MESHERS:
        raise SloshshaperError(f"mesher must be one of {', '.join(MESHERS)}, got {mesher!r}")
    if mesher == "mapped" and not axisym:
        raise SloshshaperError(
            "the mapped mesher is for containers of revolution; mesh a trough with Triangle")
    if mesher == "triangle" or not axisym:
        mesh = mesh_section(section, level, across, grading=grading, slits=slits)
    else:
        mesh = mapped_section_mesh(section, level, across, grading=grading)
    width = np.pi if axisym else shape.length_m
    return solve_section(
        mesh,
        axisymmetric=axisym,
        width_m=width,
        liquid_mass_kg=shape.liquid_mass_kg(fill_m, density_kg_per_m3),
        density=density_kg_per_m3,
        gravity=gravity_m_per_s2,
        mode_count=mode_count,
    )


def container_modes(
    container: Container,
    fill_m: float,
    *,
    surface_elements: int = DEFAULT_SURFACE_ELEMENTS,
    grading: float = DEFAULT_GRADING,
    density_kg_per_m3: float = 1000.0,
    gravity_m_per_s2: float = GRAVITY,
    kinematic_viscosity_m2_s: float = WATER_KINEMATIC_VISCOSITY_M2_S,
    damping_ratio=None,
    mesher: str = "auto",
) -> SloshModes:
    """All sloshing modes of a container at a fill, as `SloshModes`.

    The `SloshModes` "surface" is the line of motion across the free surface: the diameter
    x = 0 … 2R_s of a container of revolution (rear wall at x = 0) or the width of a trough.

    Parameters
    ----------
    container : Cylinder, Axisymmetric or Prismatic
        The container.
    fill_m : float
        Liquid depth, m.
    surface_elements, grading : int, float
        Mesh (see :func:`container_model`).
    density_kg_per_m3, gravity_m_per_s2 : float
        Liquid density, kg/m³, and gravity, m/s².
    kinematic_viscosity_m2_s : float
        ν for the default boundary-layer damping, m²/s.
    damping_ratio : float or (n,) array, optional
        Modal damping ratio(s) instead of the boundary-layer estimate.
    mesher : {"auto", "mapped", "triangle"}
        The mesher (module docstring).

    Returns
    -------
    SloshModes
        ``model="fe-axisymmetric"`` or ``"fe-prismatic"``.

    Raises
    ------
    SloshshaperError
        As :func:`container_model`, or a damping ratio outside [0, 1).

    Examples
    --------
    >>> from sloshshaper.liquid.containers import Cylinder
    >>> m = container_modes(Cylinder(0.049, 0.2), 0.08)
    >>> round(float(m.frequencies_hz[0]), 3)       # Bessel-root theory: 3.0476 Hz
    3.048
    """
    model = container_model(
        container,
        fill_m,
        surface_elements=surface_elements,
        grading=grading,
        density_kg_per_m3=density_kg_per_m3,
        gravity_m_per_s2=gravity_m_per_s2,
        mesher=mesher,
    )
    if damping_ratio is None:
        damping_ratio = stokes_layer_damping_ratios(model, kinematic_viscosity_m2_s)
    return model.modes(damping_ratio)


def frequencies_against_fill(
    container: Container,
    fills_m,
    *,
    count: int = 3,
    surface_elements: int = FILL_CURVE_SURFACE_ELEMENTS,
    grading: float = DEFAULT_GRADING,
    gravity_m_per_s2: float = GRAVITY,
    mesher: str = "auto",
) -> np.ndarray:
    """The first ``count`` sloshing frequencies (excited modes) at each fill, Hz.

    Parameters
    ----------
    container : Cylinder, Axisymmetric or Prismatic
        The container.
    fills_m : (k,) array
        Fills, m, each in (0, height).
    count : int
        Frequencies per fill, >= 1.
    surface_elements, grading : int, float
        Mesh (see :func:`container_model`); coarser by default than a single modes call.
    gravity_m_per_s2 : float
        Gravity, m/s².
    mesher : {"auto", "mapped", "triangle"}
        The mesher (module docstring).

    Returns
    -------
    (k, count) ndarray
        Frequencies, Hz; NaN where a fill has fewer excited modes.

    Raises
    ------
    SloshshaperError
        If a fill is outside (0, height) (naming it) or ``count`` is not a whole number >= 1.
    """
    fills = as_float_array("fills_m", fills_m)
    if isinstance(count, bool) or int(count) != count or count < 1:
        raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
    out = np.full((fills.size, int(count)), np.nan)
    for k, fill in enumerate(fills):
        model = container_model(
            container,
            float(fill),
            surface_elements=surface_elements,
            grading=grading,
            gravity_m_per_s2=gravity_m_per_s2,
            mode_count=2 * int(count) + 2,  # enough for the symmetric, unexcited ones of a trough
            mesher=mesher,
        )
        modes = model.modes()
        f = modes.frequencies_hz[modes.excited][: int(count)]
        out[k, : f.size] = f
    return out
