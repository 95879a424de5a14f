"""The equivalent spring–mass model of a rectangular tank's sloshing (thesis Fig. 2-3, eq. 2-8, 2-9).

Each excited mode n is a mass m_n (thesis eq. 2-8,
:func:`~sloshshaper.liquid.analytic.rectangular_sloshing_masses`) on a spring
k_n = m_n ω_n² (eq. 2-9) at a height H_n above the bottom; the rest of the liquid is a
rigid (impulsive) mass (Abramson, NASA SP-106, 1966; Dodge, 2000; Ibrahim, *Liquid
Sloshing Dynamics*, 2005). Split from :mod:`sloshshaper.liquid.analytic`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive
from sloshshaper.liquid.analytic import (
    GRAVITY,
    mode_numbers,
    rectangular_frequencies_hz,
    rectangular_sloshing_masses,
)

__all__ = [
    "SpringMassModel",
    "rectangular_mass_heights",
    "rectangular_spring_constants",
    "rectangular_spring_mass",
]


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
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    (count,) ndarray
        k_n, N/m; 0 for the even modes.

    Raises
    ------
    SloshshaperError
        if a size or ``gravity`` is not finite and > 0, or ``count`` is not a whole number >= 1.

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
    n = mode_numbers(count)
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

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of modes, >= 1.
    include_bottom : bool
        Add the moment of the bottom pressure (Housner's overturning convention).

    Returns
    -------
    (count,) ndarray
        H_n above the tank bottom, m.

    Raises
    ------
    SloshshaperError
        if a size or ``gravity`` is not finite and > 0, or ``count`` is not a whole number >= 1.

    Examples
    --------
    Deep liquid: the wall-only height tends to h − L/(nπ).

    >>> H = rectangular_mass_heights(0.1, 1.0, 1)
    >>> round(float(H[0]), 6) == round(1.0 - 0.1 / np.pi, 6)
    True
    """
    L = check_positive("length", length, "m")
    h = check_positive("fill", fill, "m")
    k = mode_numbers(count) * np.pi / L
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

    Parameters
    ----------
    mode_numbers : (k,) array
        Mode numbers n of the kept (odd) modes.
    masses_kg : (k,) array
        Sloshing masses m_n, kg.
    springs_n_per_m : (k,) array
        Spring constants k_n, N/m.
    heights_m : (k,) array
        Heights H_n of the masses above the bottom, m.
    frequencies_hz : (k,) array
        Sloshing frequencies f_n, Hz.
    impulsive_mass_kg : float
        Rigid mass moving with the tank, kg.
    impulsive_height_m : float
        Height of the rigid mass above the bottom, m.
    liquid_mass_kg : float
        Total liquid mass, kg (> 0).

    Raises
    ------
    SloshshaperError
        If the five arrays differ in length, ``liquid_mass_kg`` is not finite and > 0, or
        ``impulsive_mass_kg + sum(masses_kg)`` differs from ``liquid_mass_kg`` by more than 1e-9
        relative.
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
        """Liquid force on the tank along +x, N, for tank acceleration and relative displacements u_n.

        Parameters
        ----------
        accel : float
            Tank acceleration along +x, m/s².
        displacements : (k,) array
            Displacements u_n of the sloshing masses relative to the tank, m.

        Returns
        -------
        float
            ``−impulsive_mass_kg·accel + springs_n_per_m @ displacements``, N.
        """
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

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    count : int
        Number of excited (odd) modes kept, >= 1.
    density : float
        Liquid density, kg/m³.
    gravity : float
        Gravitational acceleration, m/s².
    include_bottom : bool
        Mass heights with the bottom-pressure moment (see :func:`rectangular_mass_heights`).

    Returns
    -------
    SpringMassModel
        Modes n = 1, 3, …, 2·count − 1.

    Raises
    ------
    SloshshaperError
        If ``count`` is not a whole number >= 1, or a size, ``density`` or ``gravity`` is not
        finite and > 0.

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
