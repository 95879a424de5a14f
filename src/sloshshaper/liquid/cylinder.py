"""Analytic linear sloshing of an upright circular cylinder moving along x (m = 1 modes).

Abramson, NASA SP-106, 1966; Dodge, 2000; Ibrahim, *Liquid Sloshing Dynamics*, 2005.
The modes are J1(ξ_1n r/R) cos θ with ξ_1n the roots of J1'(ξ) = 0; only the m = 1
family is excited by lateral motion. Split from :mod:`sloshshaper.liquid.analytic`.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.liquid.analytic import GRAVITY, modal_damping
from sloshshaper.liquid.modes import SloshModes

__all__ = [
    "CYLINDER_XI_11",
    "cylinder_frequencies_hz",
    "cylinder_modes",
    "cylinder_sloshing_masses",
    "cylinder_wall_participation",
    "cylinder_xi",
]


#: First root of J1'(ξ) = 0: the fundamental antisymmetric mode of an upright cylinder (Abramson SP-106).
CYLINDER_XI_11 = 1.8411837813406593


def cylinder_xi(count: int = 5) -> np.ndarray:
    """Roots ξ_1n of J1'(ξ) = 0, n = 1..count (1.8412, 5.3314, 8.5363, ...)."""
    if int(count) != count or count < 1:
        raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
    from scipy import special  # here, not at import: scipy.special costs ~0.2 s of start-up

    return special.jnp_zeros(1, int(count))


def cylinder_frequencies_hz(
    radius: float, fill: float, count: int = 5, *, gravity: float = GRAVITY
) -> np.ndarray:
    """Frequencies of the lateral (m = 1) modes of an upright circular cylinder, Hz.

    ω_1n² = (g ξ_1n / R) tanh(ξ_1n h / R) (Abramson NASA SP-106; Ibrahim 2005).
    Only the m = 1 family (∝ cos θ) is excited by lateral motion, so it is the one given.

    Parameters
    ----------
    radius : float
        Inside radius R of the cylinder, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of m = 1 modes, >= 1.
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    (count,) ndarray
        f_1n, Hz, ascending.

    Raises
    ------
    SloshshaperError
        If ``radius``, ``fill`` or ``gravity`` is not finite and > 0, or ``count`` is not a
        whole number >= 1.

    Examples
    --------
    A 50 mm cup of radius 40 mm:

    >>> round(float(cylinder_frequencies_hz(0.04, 0.05, 1)[0]), 4)
    3.3483
    """
    R = check_positive("radius", radius, "m")
    h = check_positive("fill", fill, "m")
    g = check_positive("gravity", gravity, "m/s^2")
    xi = cylinder_xi(count)
    return np.sqrt(g * xi / R * np.tanh(xi * h / R)) / (2.0 * np.pi)


def cylinder_wall_participation(radius: float, fill: float, count: int = 5) -> np.ndarray:
    """Γ_n of the m = 1 cylinder modes for the wall elevation on the motion axis (dimensionless).

    Expanding the static surface tilt r cos θ on the Bessel modes J1(ξ_n r/R) gives
    r/R = Σ 2 J1(ξ_n r/R) / ((ξ_n² − 1) J1(ξ_n)), hence

        Γ_n = 2 ξ_n tanh(ξ_n h/R) / (ξ_n² − 1),   Σ Γ_n/ω_n² = R/g (the static rise a·R/g).

    Parameters
    ----------
    radius : float
        Inside radius R of the cylinder, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of m = 1 modes, >= 1.

    Returns
    -------
    (count,) ndarray
        Γ_n, dimensionless.

    Raises
    ------
    SloshshaperError
        If ``radius`` or ``fill`` is not finite and > 0, or ``count`` is not a whole number >= 1.
    """
    R = check_positive("radius", radius, "m")
    h = check_positive("fill", fill, "m")
    xi = cylinder_xi(count)
    return 2.0 * xi * np.tanh(xi * h / R) / (xi**2 - 1.0)


def cylinder_sloshing_masses(
    radius: float, fill: float, count: int = 5, *, density: float = 1000.0
) -> np.ndarray:
    """Sloshing masses of the m = 1 cylinder modes, kg (Abramson NASA SP-106; Dodge 2000).

        m_n = m_liquid · 2 tanh(ξ_n h/R) / (ξ_n (ξ_n² − 1) h/R),   m_liquid = ρ π R² h.

    The first one, m_1 ≈ 0.4547 (R/h) tanh(1.8412 h/R) m_liquid, carries most of the sloshing.

    Parameters
    ----------
    radius : float
        Inside radius R of the cylinder, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of m = 1 modes, >= 1.
    density : float
        Liquid density, kg/m³.

    Returns
    -------
    (count,) ndarray
        m_n, kg.

    Raises
    ------
    SloshshaperError
        If ``radius``, ``fill`` or ``density`` is not finite and > 0, or ``count`` is not a
        whole number >= 1.
    """
    R = check_positive("radius", radius, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    xi = cylinder_xi(count)
    m_liq = rho * np.pi * R**2 * h
    return m_liq * 2.0 * np.tanh(xi * h / R) / (xi * (xi**2 - 1.0) * h / R)


def cylinder_modes(
    radius: float,
    fill: float,
    *,
    count: int = 8,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    damping_ratio: float | None = None,
    zeta_k_s: float | None = 0.0025,
    surface_nodes: int = 41,
) -> SloshModes:
    """Analytic `SloshModes` of an upright circular cylinder moving along x (m = 1 modes only).

    The "surface" of the `SloshModes` is the diameter along the motion, x = 0 … 2R, the
    rear wall at x = 0; shapes are J1(ξ_n (R − x)/R) / J1(ξ_n). ``length`` is 2R. The
    masses of the modes beyond ``count`` are rigid (impulsive). Damping as in
    :func:`rectangular_modes`.

    Parameters
    ----------
    radius : float
        Inside radius R of the cylinder, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of m = 1 modes kept, >= 1.
    density : float
        Liquid density, kg/m³.
    gravity : float
        Gravitational acceleration, m/s².
    damping_ratio : float, optional
        One modal damping ratio for every mode; overrides ``zeta_k_s``.
    zeta_k_s : float or None
        Stiffness-proportional damping constant ζ_K, s; None with no ``damping_ratio``: undamped.
    surface_nodes : int
        Number of equally spaced nodes on the diameter, >= 2.

    Returns
    -------
    SloshModes
        ``model="analytic-cylinder"``, ``length_m = 2·radius``.

    Raises
    ------
    SloshshaperError
        If ``radius``, ``fill``, ``density`` or ``gravity`` is not finite and > 0, ``count`` is
        not a whole number >= 1, ``surface_nodes`` is not a whole number >= 2, or the damping
        is out of [0, 1).

    Examples
    --------
    >>> m = cylinder_modes(0.04, 0.05)
    >>> round(m.static_wall_rise_per_accel * 9.81 / 0.04, 3)   # -> 1 as count grows (1/n² tail)
    0.975
    """
    R = check_positive("radius", radius, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    if int(surface_nodes) != surface_nodes or surface_nodes < 2:
        raise SloshshaperError(f"surface_nodes must be a whole number >= 2, got {surface_nodes!r}")
    f = cylinder_frequencies_hz(R, h, count, gravity=gravity)
    gam = cylinder_wall_participation(R, h, count)
    m = cylinder_sloshing_masses(R, h, count, density=rho)
    xi = cylinder_xi(count)
    x = np.linspace(0.0, 2.0 * R, int(surface_nodes))
    from scipy import special  # here, not at import (start-up time)

    shapes = special.j1(np.outer(xi, (R - x) / R)) / special.j1(xi)[:, None]
    m_liq = rho * np.pi * R**2 * h
    zeta = modal_damping(f, damping_ratio, zeta_k_s)
    return SloshModes(
        model="analytic-cylinder", frequencies_hz=f, damping_ratios=zeta, wall_participation=gam,
        sloshing_masses_kg=m, impulsive_mass_kg=m_liq - float(m.sum()), liquid_mass_kg=m_liq,
        surface_x_m=x, shapes=shapes, length_m=2.0 * R, fill_m=h, gravity_m_per_s2=float(gravity),
    )
