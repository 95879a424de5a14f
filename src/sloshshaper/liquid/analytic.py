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

Also here: the equivalent spring–mass model (springs, thesis eq. 2-9; mass heights), the
static wall rise, a laminar boundary-layer damping estimate, the upright circular
cylinder, and analytic velocity fields (thesis Fig. 2-5).

References
----------
H. N. Abramson (ed.), *The Dynamic Behavior of Liquids in Moving Containers*, NASA SP-106,
1966; F. T. Dodge, *The New "Dynamic Behavior of Liquids in Moving Containers"*, SwRI, 2000;
R. A. Ibrahim, *Liquid Sloshing Dynamics*, Cambridge University Press, 2005;
O. M. Faltinsen and A. N. Timokha, *Sloshing*, Cambridge University Press, 2009.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite, check_positive
from sloshshaper.liquid.field import VelocityField
from sloshshaper.liquid.modes import SloshModes, stiffness_damping_ratios

__all__ = [
    "CYLINDER_XI_11",
    "GRAVITY",
    "SpringMassModel",
    "cylinder_frequencies_hz",
    "cylinder_modes",
    "cylinder_sloshing_masses",
    "cylinder_wall_participation",
    "cylinder_xi",
    "laminar_damping_ratios",
    "rectangular_frequencies_hz",
    "rectangular_mass_heights",
    "rectangular_modes",
    "rectangular_sloshing_masses",
    "rectangular_spring_constants",
    "rectangular_spring_mass",
    "rectangular_velocity_field",
    "rectangular_wall_participation",
    "static_wall_rise",
]

GRAVITY = 9.81  # m/s², the thesis value


def _mode_numbers(count: int) -> np.ndarray:
    if int(count) != count or count < 1:
        raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
    return np.arange(1, int(count) + 1, dtype=float)


def rectangular_frequencies_hz(
    length: float, fill: float, count: int = 5, *, gravity: float = GRAVITY
) -> np.ndarray:
    """Natural frequencies of the first ``count`` modes (all n), Hz.

    Examples
    --------
    Thesis table 2-1 ("Analytical" column), L = 0.1 m, h = 0.04 m:

    >>> rectangular_frequencies_hz(0.1, 0.04, 2).round(4).tolist()
    [2.5762, 3.9255]
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    g = check_positive("gravity", gravity, "m/s^2")
    k = _mode_numbers(count) * np.pi / L
    return np.sqrt(g * k * np.tanh(k * h)) / (2.0 * np.pi)


def rectangular_wall_participation(length: float, fill: float, count: int = 5) -> np.ndarray:
    """Γ_n for n = 1..count: 4/(nπ)·tanh(nπh/L) for odd n, 0 for even n (dimensionless)."""
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    n = _mode_numbers(count)
    gam = 4.0 / (n * np.pi) * np.tanh(n * np.pi * h / L)
    gam[n % 2 == 0] = 0.0
    return gam


def rectangular_sloshing_masses(
    length: float, width: float, fill: float, count: int = 5, *, density: float = 1000.0
) -> np.ndarray:
    """Sloshing masses m_n (thesis eq. 2-8) for n = 1..count, kg; 0 for even n."""
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    n = _mode_numbers(count)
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
    n = _mode_numbers(count)
    shapes = np.cos(np.outer(n * np.pi / L, x))
    zeta = _damping(f, damping_ratio, zeta_k_s)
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


# ---------------------------------------------------------------- spring–mass model
def rectangular_spring_constants(
    length: float,
    width: float,
    fill: float,
    count: int = 5,
    *,
    density: float = 1000.0,
    gravity: float = GRAVITY,
) -> np.ndarray:
    """Spring constants k_n of the equivalent spring–mass model, N/m (0 for even n).

    Thesis eq. 2-9 (Abramson, NASA SP-106), written for mode n = 2j − 1:

        k_n = m_liquid · 8 (g/h) · tanh²(nπh/L) / (nπ)²,

    which is ``m_n ω_n²`` with the masses of eq. 2-8, so each spring–mass pair oscillates
    at the sloshing frequency ω_n.

    Examples
    --------
    >>> from sloshshaper.liquid.analytic import rectangular_sloshing_masses as m
    >>> k = rectangular_spring_constants(0.1, 0.1, 0.04, 1)
    >>> w = 2 * np.pi * rectangular_frequencies_hz(0.1, 0.04, 1)
    >>> bool(np.isclose(k[0], m(0.1, 0.1, 0.04, 1)[0] * w[0] ** 2))
    True
    """
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    g = check_positive("gravity", gravity, "m/s^2")
    n = _mode_numbers(count)
    k = rho * L * B * h * 8.0 * (g / h) * np.tanh(n * np.pi * h / L) ** 2 / (n * np.pi) ** 2
    k[n % 2 == 0] = 0.0
    return k


def rectangular_mass_heights(
    length: float, fill: float, count: int = 5, *, include_bottom: bool = False
) -> np.ndarray:
    """Heights of the sloshing masses above the tank bottom, m (all n; only odd n matter).

    The height is where the sloshing force of mode n must act to give the same moment as
    the liquid pressure (Abramson NASA SP-106; Dodge 2000; Ibrahim 2005, equivalent mechanical models;
    verified against quadrature of the modal pressure in the tests).
    With the wall pressures only (``include_bottom=False``, the pitching-moment convention)

        H_n = h − tanh(k_n h / 2) / k_n,              k_n = nπ/L;

    adding the moment of the bottom pressure (``include_bottom=True``, the overturning
    moment on the foundation, as in Housner's model) gives

        H_n = h − (cosh(k_n h) − 2) / (k_n sinh(k_n h)),

    which may exceed h for shallow liquid.

    Examples
    --------
    Deep liquid: the wall-only height tends to h − L/(nπ).

    >>> H = rectangular_mass_heights(0.1, 1.0, 1)
    >>> round(float(H[0]), 6) == round(1.0 - 0.1 / np.pi, 6)
    True
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    k = _mode_numbers(count) * np.pi / L
    if include_bottom:
        return h - (np.cosh(k * h) - 2.0) / (k * np.sinh(k * h))
    return h - np.tanh(k * h / 2.0) / k


@dataclass(frozen=True)
class SpringMassModel:
    """Equivalent mechanical model of a rectangular tank's sloshing (thesis Fig. 2-3).

    A rigid (impulsive) mass ``impulsive_mass_kg`` at ``impulsive_height_m`` moves with the tank;
    each excited mode n is a mass ``masses_kg[n]`` on a spring ``springs_n_per_m[n]`` at
    ``heights_m[n]`` above the bottom. With u_n the displacement of mass n relative to the
    tank, ``u_n'' + ω_n² u_n = −a`` and the liquid pushes the tank with
    ``F = −impulsive_mass_kg·a + Σ springs_n_per_m[n]·u_n``. The wall modal coordinate of
    :mod:`sloshshaper.liquid.modes` is ``η_n = −Γ_n u_n``.

    The impulsive height follows from condition 2 of thesis §2.3.1 (the centre of gravity
    is preserved): ``impulsive_mass_kg·impulsive_height_m + Σ m_n H_n = m_liquid·h/2``.
    """

    mode_numbers: np.ndarray
    masses_kg: np.ndarray
    springs_n_per_m: np.ndarray
    heights_m: np.ndarray
    frequencies_hz: np.ndarray
    impulsive_mass_kg: float
    impulsive_height_m: float
    liquid_mass_kg: float

    def __post_init__(self) -> None:
        names = ("mode_numbers", "masses_kg", "springs_n_per_m", "heights_m", "frequencies_hz")
        arrays = [as_float_array(k, getattr(self, k)) for k in names]
        if len({a.size for a in arrays}) != 1:
            raise SloshshaperError(
                "mode_numbers, masses_kg, springs_n_per_m, heights_m, frequencies_hz differ in length"
            )
        for k, a in zip(names, arrays, strict=True):
            object.__setattr__(self, k, a)
        liq = check_positive("liquid_mass_kg", self.liquid_mass_kg, "kg")
        total = float(self.impulsive_mass_kg) + float(self.masses_kg.sum())
        if abs(total - liq) > 1e-9 * liq:
            raise SloshshaperError(
                f"impulsive + sloshing masses = {total:.12g} kg, liquid mass {liq:.12g} kg"
            )

    def force(self, accel: float, displacements: np.ndarray) -> float:
        """Liquid force on the tank along +x, N, for tank acceleration and relative displacements u_n."""
        u = np.asarray(displacements, dtype=float)
        return float(-self.impulsive_mass_kg * accel + np.dot(self.springs_n_per_m, u))


def rectangular_spring_mass(
    length: float,
    width: float,
    fill: float,
    count: int = 3,
    *,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    include_bottom: bool = False,
) -> SpringMassModel:
    """The spring–mass model with the first ``count`` excited (odd) modes.

    Masses from thesis eq. 2-8, springs from eq. 2-9, heights from
    :func:`rectangular_mass_heights`; the impulsive mass is m_liquid − Σ m_n over the
    kept modes (the higher modes are rigid), its height keeps the centre of gravity.

    Examples
    --------
    >>> sm = rectangular_spring_mass(0.1, 0.1, 0.04, 2)
    >>> sm.mode_numbers.tolist(), round(float(sm.impulsive_mass_kg + sm.masses_kg.sum()), 12)
    ([1.0, 3.0], 0.4)
    """
    if int(count) != count or count < 1:
        raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
    n_all = 2 * int(count)
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    odd = slice(0, n_all, 2)
    m = rectangular_sloshing_masses(L, B, h, n_all, density=rho)[odd]
    k = rectangular_spring_constants(L, B, h, n_all, density=rho, gravity=gravity)[odd]
    H = rectangular_mass_heights(L, h, n_all, include_bottom=include_bottom)[odd]
    f = rectangular_frequencies_hz(L, h, n_all, gravity=gravity)[odd]
    m_liq = rho * L * B * h
    m0 = m_liq - float(m.sum())
    h0 = (m_liq * h / 2.0 - float(np.dot(m, H))) / m0
    return SpringMassModel(
        mode_numbers=np.arange(1, n_all + 1, 2, dtype=float), masses_kg=m, springs_n_per_m=k, heights_m=H,
        frequencies_hz=f, impulsive_mass_kg=m0, impulsive_height_m=h0, liquid_mass_kg=m_liq,
    )


def static_wall_rise(length: float, accel: float, *, gravity: float = GRAVITY) -> float:
    """Quasi-static rise of the free surface at the rear wall (x = 0) under a steady acceleration, m.

    The surface tilts to the plane η = a (L/2 − x)/g, so the rear wall rises by a·L/(2g)
    (hydrostatics in the accelerating frame). Positive ``accel`` is along +x.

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
    k = _mode_numbers(count) * np.pi / L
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
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    g = check_positive("gravity", gravity, "m/s^2")
    n = int(_mode_numbers(mode)[-1])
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


# ---------------------------------------------------------------- upright circular cylinder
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
    zeta = _damping(f, damping_ratio, zeta_k_s)
    return SloshModes(
        model="analytic-cylinder", frequencies_hz=f, damping_ratios=zeta, wall_participation=gam,
        sloshing_masses_kg=m, impulsive_mass_kg=m_liq - float(m.sum()), liquid_mass_kg=m_liq,
        surface_x_m=x, shapes=shapes, length_m=2.0 * R, fill_m=h, gravity_m_per_s2=float(gravity),
    )


def _damping(freq_hz: np.ndarray, damping_ratio: float | None, zeta_k_s: float | None) -> np.ndarray:
    if damping_ratio is not None:
        return np.full(freq_hz.size, float(damping_ratio))
    if zeta_k_s is not None:
        return stiffness_damping_ratios(2.0 * np.pi * freq_hz, zeta_k_s)
    return np.zeros(freq_hz.size)
