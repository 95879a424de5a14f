"""`liquid_modes`: one call from a tank (or its sizes) to the `SloshModes` the simulator uses.

It picks the model (finite element by default, analytic as the reference), applies the
damping, and keeps the modes lateral motion excites up to a frequency cut-off. The FE
solve is cached on (tank, fill, mesh), so fill sweeps pay for each fill once.

A tank with a ``container`` (cylinder, container of revolution, trough;
:meth:`~sloshshaper.liquid.tank.Tank.of`) takes its modes from
:func:`~sloshshaper.liquid.container_fe.container_modes` on the default section mesh (the
``mesh`` argument is the rectangular Q4 mesh and does not apply), or, for a cylinder with
``model="analytic"``, from the Bessel-root theory (:func:`~sloshshaper.liquid.cylinder.cylinder_modes`).
Damping, first given wins: ``damping_ratio``; ``kinematic_viscosity_m2_s`` (the laminar
boundary-layer estimate: :func:`~sloshshaper.liquid.viscous.stokes_layer_damping_ratios`
for a container, :func:`~sloshshaper.liquid.analytic.laminar_damping_ratios` for a
rectangular tank); ``zeta_k_s``.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.liquid.analytic import GRAVITY, rectangular_modes
from sloshshaper.liquid.fe import fe_modes, parse_mesh
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.liquid.tank import Tank

__all__ = ["CONTAINER_DEFAULT_MODES", "DEFAULT_MAX_FREQUENCY_HZ", "MODELS", "liquid_modes", "tank_dimensions"]

#: Default cut-off: the excited modes up to 10 Hz, 6 of them for the lab tank on the 20×20
#: mesh (DESIGN.md "Liquid": adding more changes the residual slosh by < 1 %).
DEFAULT_MAX_FREQUENCY_HZ = 10.0
MODELS = ("fe", "analytic")
#: Excited modes a shaped container keeps when neither a count nor a cut-off is given: its
#: default mesh has ~95 (one per surface element), whose top ones would set a step of
#: microseconds; the 12th cylinder mode (ξ ≈ 36.9) carries < 0.1 % of the liquid mass.
CONTAINER_DEFAULT_MODES = 12


def tank_dimensions(tank: Tank | Sequence[float]) -> tuple[float, float, float, float]:
    """``(length, width, fill, density)`` from a :class:`Tank` or a ``(length, width, fill)`` triple, m."""
    if isinstance(tank, Tank):
        return tank.length_m, tank.width_m, tank.fill_m, tank.density_kg_per_m3
    try:
        length, width, fill = tank
    except (TypeError, ValueError):
        raise SloshshaperError(f"tank must be a Tank or (length, width, fill) in m, got {tank!r}") from None
    from sloshshaper.liquid.tank import check_tank_size

    return (
        check_tank_size("length", length),
        check_tank_size("width", width),
        check_tank_size("fill", fill),
        1000.0,
    )


def liquid_modes(
    tank: Tank | Sequence[float],
    *,
    model: str = "fe",
    mesh: str | tuple[int, int] = (20, 20),
    count: int | None = None,
    max_frequency_hz: float | None = DEFAULT_MAX_FREQUENCY_HZ,
    zeta_k_s: float | None = 0.0025,
    damping_ratio: float | None = None,
    lumped: bool = False,
    gravity: float = GRAVITY,
    full: bool = False,
    kinematic_viscosity_m2_s: float | None = None,
) -> SloshModes:
    """Sloshing modes of ``tank`` for the simulator.

    Parameters
    ----------
    tank : Tank or (length, width, fill)
        The container and its liquid depth, m (a triple means water, ρ = 1000 kg/m³).
    model : {"fe", "analytic"}
        The Q4 pressure finite element model (thesis §2.3.2) or the potential-flow theory.
    mesh : (nx, ny) or "NXxNY"
        FE elements along the length and the depth (ignored by ``"analytic"``).
    count : int, optional
        Keep at most this many excited modes, lowest first.
    max_frequency_hz : float or None
        Keep the excited modes at or below this frequency (default 10 Hz); None: no cut-off.
    zeta_k_s, damping_ratio :
        Damping: stiffness-proportional ζ_n = ζ_K ω_n/2 (thesis, ζ_K = 0.0025 s) unless a
        modal ratio ``damping_ratio`` is given.
    lumped : bool
        FE only: lumped instead of consistent free-surface matrix.
    full : bool
        Return every mode (excited or not, no cut-off) instead of the simulator's set.
    gravity : float
        Gravitational acceleration, m/s².
    kinematic_viscosity_m2_s : float, optional
        ν, m²/s: damp with the laminar boundary-layer estimate (module docstring) unless
        ``damping_ratio`` is given; None (default): ``zeta_k_s``.

    Returns
    -------
    SloshModes
        Truncated with :meth:`SloshModes.truncated`: masses of dropped modes are rigid, so
        ``impulsive_mass_kg + Σ sloshing_masses_kg == liquid_mass_kg`` still holds.

    Raises
    ------
    SloshshaperError
        If ``model`` is not one of :data:`MODELS`, ``tank`` is neither a `Tank` nor a triple of
        sizes in :data:`~sloshshaper.liquid.tank.TANK_SIZE_RANGE_M`, the mesh is malformed or too
        large, or ``count``/``max_frequency_hz``/damping is invalid.

    Examples
    --------
    >>> m = liquid_modes(Tank.lab())
    >>> m.count, m.frequencies_hz.round(3).tolist()[:3]
    (6, [2.578, 4.863, 6.342])
    >>> liquid_modes((0.1, 0.1, 0.04), model="analytic").count
    6
    """
    if model not in MODELS:
        raise SloshshaperError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    nu = None
    if kinematic_viscosity_m2_s is not None:
        nu = check_positive("kinematic_viscosity_m2_s", kinematic_viscosity_m2_s, "m^2/s")
    if isinstance(tank, Tank) and tank.container is not None:
        modes = _container_modes(tank.container, tank.fill_m, tank.density_kg_per_m3, model, gravity,
                                 nu, damping_ratio, zeta_k_s)
        if full:
            return modes
        if count is None and max_frequency_hz is None:
            count = CONTAINER_DEFAULT_MODES
        return modes.truncated(count, max_frequency_hz=max_frequency_hz, excited_only=True)
    L, B, h, rho = tank_dimensions(tank)
    if nu is not None and damping_ratio is None:
        zeta_k_s, damping_ratio = 0.0, None
    if model == "fe":
        modes = fe_modes(L, B, h, parse_mesh(mesh), lumped=lumped, density=rho, gravity=gravity,
                         zeta_k_s=zeta_k_s, damping_ratio=damping_ratio)
    else:
        n = _analytic_count(L, h, gravity, max_frequency_hz, count, full)
        modes = rectangular_modes(L, B, h, count=n, density=rho, gravity=gravity,
                                  damping_ratio=damping_ratio, zeta_k_s=zeta_k_s)
    if nu is not None and damping_ratio is None:
        from sloshshaper.liquid.analytic import laminar_damping_ratios

        # mode k of the tank (odd and even, lowest first) is the standing wave k_n = nπ/L, n = k
        modes = modes.with_damping(np.minimum(
            laminar_damping_ratios(L, B, h, modes.count, kinematic_viscosity=nu, gravity=gravity), 0.999))
    if full:
        return modes
    return modes.truncated(count, max_frequency_hz=max_frequency_hz, excited_only=True)


@functools.lru_cache(maxsize=128)
def _container_modes(container, fill_m: float, density: float, model: str, gravity: float,
                     nu: float | None, damping_ratio: float | None, zeta_k_s: float | None) -> SloshModes:
    """Every mode of a shaped container at a fill, damped (module docstring); cached."""
    from sloshshaper.liquid.container_fe import container_modes
    from sloshshaper.liquid.containers import Cylinder

    if model == "analytic":
        if not isinstance(container, Cylinder):
            raise SloshshaperError(
                f'liquid model "analytic" exists for rectangular tanks and cylinders only, not a '
                f"{getattr(container, 'name', 'container')}; use the finite element model \"fe\""
            )
        from sloshshaper.liquid.cylinder import cylinder_modes

        modes = cylinder_modes(container.radius_m, fill_m, density=density, gravity=gravity,
                               damping_ratio=damping_ratio, zeta_k_s=zeta_k_s if nu is None else 0.0)
        if nu is not None and damping_ratio is None:
            fe = container_modes(container, fill_m, density_kg_per_m3=density, gravity_m_per_s2=gravity,
                                 kinematic_viscosity_m2_s=nu)
            k = min(fe.count, modes.count)
            modes = modes.truncated(k, excited_only=False).with_damping(fe.damping_ratios[:k])
        return modes
    if damping_ratio is None and nu is None:
        fe = container_modes(container, fill_m, density_kg_per_m3=density, gravity_m_per_s2=gravity,
                             damping_ratio=0.0)
        return fe.with_stiffness_damping(0.0 if zeta_k_s is None else zeta_k_s)
    return container_modes(container, fill_m, density_kg_per_m3=density, gravity_m_per_s2=gravity,
                           kinematic_viscosity_m2_s=nu if nu is not None else 1e-6,
                           damping_ratio=damping_ratio)


def _analytic_count(L: float, h: float, g: float, fmax: float | None, count: int | None, full: bool) -> int:
    """How many analytic modes (odd and even) cover the cut-off (at least 40, for the mass balance)."""
    n = 40
    if count is not None and not full:
        n = max(n, 2 * int(count))
    if fmax is not None and not full:
        # ω_n² ≥ g k_n tanh(k_1 h): the mode number where the frequency passes the cut-off
        k1 = np.pi / L
        n_cut = (2 * np.pi * float(fmax)) ** 2 / (g * np.tanh(k1 * h) * k1)
        n = max(n, int(np.ceil(n_cut)) + 2)
    return n
