"""Analytic linear sloshing theory for an upright rectangular tank.

Potential flow of an inviscid, incompressible liquid of depth ``h`` in a rigid tank of
length ``L`` (along the motion) and width ``B`` (Abramson, NASA SP-106, 1966, updated by
Dodge, 2000; Ibrahim, *Liquid Sloshing Dynamics*, 2005; thesis eq. 2-7 to 2-9).

Mode ``n = 1, 2, ...`` has wavenumber ``k_n = n π / L`` and

    omega_n**2 = g k_n tanh(k_n h)                   (thesis eq. 2-7 with n -> 2n-1)

with free-surface shape ``cos(k_n x)``. Lateral motion excites the odd modes only; their
wall participation (module :mod:`sloshshaper.liquid.modes` for the convention) is

    Gamma_n = 4 / (n π) * tanh(k_n h)                (n odd; 0 for n even)

and their equivalent sloshing masses (thesis eq. 2-8)

    m_n = m_liquid * 8 (L/h) tanh(k_n h) / (n π)**3  (n odd).

Check: ``sum_n Gamma_n / omega_n**2 = L / (2 g)``, the static wall rise per unit acceleration.

Also here: the static wall rise, a laminar boundary-layer damping estimate and analytic
velocity fields (thesis Fig. 2-5). The equivalent spring–mass model (springs, thesis
eq. 2-9; mass heights) is in :mod:`sloshshaper.liquid.spring_mass`, the upright circular
cylinder in :mod:`sloshshaper.liquid.cylinder`.

References
----------
H. N. Abramson (ed.), *The Dynamic Behavior of Liquids in Moving Containers*, NASA SP-106,
1966; F. T. Dodge, *The New "Dynamic Behavior of Liquids in Moving Containers"*, SwRI, 2000;
R. A. Ibrahim, *Liquid Sloshing Dynamics*, Cambridge University Press, 2005;
O. M. Faltinsen and A. N. Timokha, *Sloshing*, Cambridge University Press, 2009.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.liquid.field import VelocityField
from sloshshaper.liquid.modes import SloshModes, stiffness_damping_ratios

__all__ = [
    "GRAVITY",
    "laminar_damping_ratios",
    "modal_damping",
    "mode_numbers",
    "rectangular_frequencies_hz",
    "rectangular_modes",
    "rectangular_sloshing_masses",
    "rectangular_velocity_field",
    "rectangular_wall_participation",
    "static_wall_rise",
]

GRAVITY = 9.81  # m/s², the thesis value


def mode_numbers(count: int) -> np.ndarray:
    """Mode numbers n = 1..count as floats (shared by the rectangular-tank formulas).

    Parameters
    ----------
    count : int
        Number of modes, >= 1.

    Returns
    -------
    (count,) ndarray
        ``[1.0, 2.0, ..., count]``.

    Raises
    ------
    SloshshaperError
        If ``count`` is not a whole number >= 1.
    """
    if int(count) != count or count < 1:
        raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
    return np.arange(1, int(count) + 1, dtype=float)


def rectangular_frequencies_hz(
    length: float, fill: float, count: int = 5, *, gravity: float = GRAVITY
) -> np.ndarray:
    """Natural frequencies of the first ``count`` modes (all n), Hz.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes (n = 1..count, odd and even), >= 1.
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    (count,) ndarray
        f_n = ω_n/(2π), Hz, ascending.

    Raises
    ------
    SloshshaperError
        if a size or ``gravity`` is not finite and > 0, or ``count`` is not a whole number >= 1.

    Examples
    --------
    Thesis table 2-1 ("Analytical" column), L = 0.1 m, h = 0.04 m:

    >>> rectangular_frequencies_hz(0.1, 0.04, 2).round(4).tolist()
    [2.5762, 3.9255]
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    g = check_positive("gravity", gravity, "m/s^2")
    k = mode_numbers(count) * np.pi / L
    return np.sqrt(g * k * np.tanh(k * h)) / (2.0 * np.pi)


def rectangular_wall_participation(length: float, fill: float, count: int = 5) -> np.ndarray:
    """Γ_n for n = 1..count: 4/(nπ)·tanh(nπh/L) for odd n, 0 for even n (dimensionless).

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes, >= 1.

    Returns
    -------
    (count,) ndarray
        Γ_n, dimensionless; 0 for the even (unexcited) modes.

    Raises
    ------
    SloshshaperError
        if a size or ``gravity`` is not finite and > 0, or ``count`` is not a whole number >= 1.
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    n = mode_numbers(count)
    gam = 4.0 / (n * np.pi) * np.tanh(n * np.pi * h / L)
    gam[n % 2 == 0] = 0.0
    return gam


def rectangular_sloshing_masses(
    length: float, width: float, fill: float, count: int = 5, *, density: float = 1000.0
) -> np.ndarray:
    """Sloshing masses m_n (thesis eq. 2-8) for n = 1..count, kg; 0 for even n.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes, >= 1.
    density : float
        Liquid density, kg/m³.

    Returns
    -------
    (count,) ndarray
        m_n, kg; 0 for the even modes.

    Raises
    ------
    SloshshaperError
        if a size or ``gravity`` is not finite and > 0, or ``count`` is not a whole number >= 1.
    """
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    n = mode_numbers(count)
    m_liq = rho * L * B * h
    m = m_liq * 8.0 * (L / h) * np.tanh(n * np.pi * h / L) / (n * np.pi) ** 3
    m[n % 2 == 0] = 0.0
    return m


def rectangular_modes(
    length: float,
    width: float,
    fill: float,
    *,
    count: int = 12,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    damping_ratio: float | None = None,
    zeta_k_s: float | None = 0.0025,
    surface_nodes: int = 21,
) -> SloshModes:
    """Analytic `SloshModes` of the first ``count`` modes (odd and even) of a rectangular tank.

    Damping: ``damping_ratio`` (one ζ for every mode) or, by default, the thesis's
    stiffness-proportional damping ``ζ_n = ζ_K ω_n / 2`` with ``zeta_k_s = 0.0025`` s.
    The masses of modes above ``count`` are rigid (impulsive), keeping the mass balance.
    ``surface_nodes`` equally spaced surface points carry the shapes ``cos(nπx/L)``.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes kept (odd and even), >= 1.
    density : float
        Liquid density, kg/m³.
    gravity : float
        Gravitational acceleration, m/s².
    damping_ratio : float, optional
        One modal damping ratio for every mode; overrides ``zeta_k_s``.
    zeta_k_s : float or None
        Stiffness-proportional damping constant ζ_K, s; None with no ``damping_ratio``: undamped.
    surface_nodes : int
        Number of equally spaced free-surface nodes, >= 2.

    Returns
    -------
    SloshModes
        ``model="analytic"``, ``count`` modes, the surface from x = 0 to ``length``.

    Raises
    ------
    SloshshaperError
        If a size, ``density`` or ``gravity`` is not finite and > 0, ``count`` is not a whole
        number >= 1, ``surface_nodes`` is not a whole number >= 2, or the damping is out of [0, 1).
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    B = check_positive("width", width, "m")
    rho = check_positive("density", density, "kg/m^3")
    f = rectangular_frequencies_hz(L, h, count, gravity=gravity)
    gam = rectangular_wall_participation(L, h, count)
    m = rectangular_sloshing_masses(L, B, h, count, density=rho)
    m_liq = rho * L * B * h
    if int(surface_nodes) != surface_nodes or surface_nodes < 2:
        raise SloshshaperError(f"surface_nodes must be a whole number >= 2, got {surface_nodes!r}")
    x = np.linspace(0.0, L, int(surface_nodes))
    n = mode_numbers(count)
    shapes = np.cos(np.outer(n * np.pi / L, x))
    zeta = modal_damping(f, damping_ratio, zeta_k_s)
    return SloshModes(
        model="analytic",
        frequencies_hz=f,
        damping_ratios=zeta,
        wall_participation=gam,
        sloshing_masses_kg=m,
        impulsive_mass_kg=m_liq - float(m.sum()),
        liquid_mass_kg=m_liq,
        surface_x_m=x,
        shapes=shapes,
        length_m=L,
        fill_m=h,
        gravity_m_per_s2=float(gravity),
    )


def static_wall_rise(length: float, accel: float, *, gravity: float = GRAVITY) -> float:
    """Quasi-static rise of the free surface at the rear wall (x = 0) under a steady acceleration, m.

    The surface tilts to the plane η = a (L/2 − x)/g, so the rear wall rises by a·L/(2g)
    (hydrostatics in the accelerating frame). Positive ``accel`` is along +x.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    accel : float
        Steady tank acceleration along +x, m/s².
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    float
        a·L/(2g), m (negative for a negative ``accel``).

    Raises
    ------
    SloshshaperError
        If ``length`` or ``gravity`` is not finite and > 0, or ``accel`` is not finite.

    Examples
    --------

    >>> round(static_wall_rise(0.1, 1.0), 9)
    0.00509684
    """
    L = check_positive("length", length, "m")
    a = check_finite("accel", accel)
    return a * L / (2.0 * check_positive("gravity", gravity, "m/s^2"))


# ---------------------------------------------------------------- damping estimate
def laminar_damping_ratios(
    length: float,
    width: float,
    fill: float,
    count: int = 5,
    *,
    kinematic_viscosity: float = 1.0e-6,
    gravity: float = GRAVITY,
) -> np.ndarray:
    """Viscous damping ratios of modes n = 1..count from laminar boundary-layer theory, a lower bound.

    For clean water in a rectangular tank (the estimate of issue 3, after the Stokes
    boundary-layer dissipation at the walls and bottom, Keulegan 1959, Case & Parkinson
    1957; Ibrahim 2005 and Faltinsen & Timokha 2009 discuss it):

        ζ_n = √(ν / (2 ω_n)) · [k_n (1 − 2h/L) / sinh(2 k_n h) + 1/L + 1/B],   k_n = nπ/L.

    Real tanks damp more (free-surface contamination, contact-line friction, surface
    tension), so use it as the floor; the thesis fitted ζ_K = 0.0025 s (ζ_n = ζ_K ω_n/2),
    about five times more for the lab tank's first mode. ``kinematic_viscosity`` in m²/s
    (water at 20 °C: 1.0e-6).

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes, >= 1.
    kinematic_viscosity : float
        ν, m²/s.
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    (count,) ndarray
        ζ_n, dimensionless.

    Raises
    ------
    SloshshaperError
        If a size, ``kinematic_viscosity`` or ``gravity`` is not finite and > 0, or ``count`` is
        not a whole number >= 1.

    Examples
    --------
    >>> z = laminar_damping_ratios(0.1, 0.1, 0.04, 1)
    >>> bool(0.001 < z[0] < 0.01)
    True
    """
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    nu = check_positive("kinematic_viscosity", kinematic_viscosity, "m^2/s")
    g = check_positive("gravity", gravity, "m/s^2")
    k = mode_numbers(count) * np.pi / L
    omega = np.sqrt(g * k * np.tanh(k * h))
    return np.sqrt(nu / (2.0 * omega)) * (k * (1.0 - 2.0 * h / L) / np.sinh(2.0 * k * h) + 1.0 / L + 1.0 / B)


# ---------------------------------------------------------------- velocity field
def rectangular_velocity_field(
    length: float,
    fill: float,
    mode: int = 1,
    *,
    grid: tuple[int, int] = (21, 9),
    gravity: float = GRAVITY,
) -> VelocityField:
    """Analytic velocity field of mode ``mode`` (1-based, odd or even), per metre of wall elevation.

    p_n = ρ g cos(k x) cosh(k(z + h)) / cosh(k h) (wall elevation 1 m), v = ∇p/(ρ ω_n)
    on a ``grid`` = (points along x, points along z) including the boundaries.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    fill : float
        Liquid depth, m.
    mode : int
        Mode number n, 1-based (odd or even).
    grid : (int, int)
        Points along x and along z, boundaries included; each >= 2.
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    VelocityField
        ``nx·nz`` points, ``model="analytic"``.

    Raises
    ------
    SloshshaperError
        If ``length``, ``fill`` or ``gravity`` is not finite and > 0, ``mode`` is not a whole
        number >= 1, or ``grid`` has fewer than 2 × 2 points.
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    g = check_positive("gravity", gravity, "m/s^2")
    n = int(mode_numbers(mode)[-1])
    nxp, nzp = (int(v) for v in grid)
    if nxp < 2 or nzp < 2:
        raise SloshshaperError(f"grid must be at least 2 x 2 points, got {grid!r}")
    k = n * np.pi / L
    omega = np.sqrt(g * k * np.tanh(k * h))
    X, Z = np.meshgrid(np.linspace(0.0, L, nxp), np.linspace(-h, 0.0, nzp))
    c = g * k / (omega * np.cosh(k * h))
    u = -c * np.sin(k * X) * np.cosh(k * (Z + h))
    w = c * np.cos(k * X) * np.sinh(k * (Z + h))
    return VelocityField(
        x_m=X.ravel(), z_m=Z.ravel(), u=u.ravel(), w=w.ravel(), mode=n, frequency_hz=omega / (2 * np.pi),
        length_m=L, fill_m=h, model="analytic",
    )


def modal_damping(freq_hz: np.ndarray, damping_ratio: float | None, zeta_k_s: float | None) -> np.ndarray:
    """Modal damping ratios of the analytic models (rectangular tank and cylinder).

    Parameters
    ----------
    freq_hz : (n,) ndarray
        Mode frequencies, Hz.
    damping_ratio : float or None
        One ratio for every mode; takes precedence.
    zeta_k_s : float or None
        Stiffness-proportional ζ_K, s: ζ_n = ζ_K ω_n/2 (:func:`stiffness_damping_ratios`).

    Returns
    -------
    (n,) ndarray
        ζ_n; zeros when both are None.
    """
    if damping_ratio is not None:
        return np.full(freq_hz.size, float(damping_ratio))
    if zeta_k_s is not None:
        return stiffness_damping_ratios(2.0 * np.pi * freq_hz, zeta_k_s)
    return np.zeros(freq_hz.size)
