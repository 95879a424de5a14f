"""Closed-form slosh frequencies of a tank, where one exists: the reference beside the liquid model.

* A rectangular tank (no ``container``): thesis eq. 2-7, ω_n² = g k_n tanh(k_n h), k_n = nπ/L
  (:func:`~sloshshaper.liquid.analytic.rectangular_frequencies_hz`); the modes n = 1, 2, ...
  alternate between excited by lateral motion (odd n) and not (even n).
* An upright circular cylinder: the Bessel-root theory ω_1n² = (g ξ_1n / R) tanh(ξ_1n h / R),
  ξ_1n = 1.8412, 5.3314, ... the roots of J1' (Abramson, NASA SP-106, 1966;
  :func:`~sloshshaper.liquid.cylinder.cylinder_frequencies_hz`); the m = 1 family, every mode
  excited.
* Any other container (of revolution, a trough): no closed form; the functions return None and
  :data:`NO_CLOSED_FORM` is what a table shows instead.

Examples
--------
>>> from sloshshaper.rig import preset
>>> from sloshshaper.liquid import Cylinder
>>> rig = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), 0.08)
>>> closed_form_name(rig.tank)
'Bessel roots'
>>> round(float(closed_form_frequencies_hz(rig.tank, 1)[0]), 4)
3.0482
"""

from __future__ import annotations

import numpy as np

from sloshshaper.liquid.analytic import GRAVITY

__all__ = [
    "NO_CLOSED_FORM",
    "closed_form_excited",
    "closed_form_first_hz",
    "closed_form_frequencies_hz",
    "closed_form_name",
    "deep_water_first_hz",
]

#: What a table shows in the reference column of a container without a closed form.
NO_CLOSED_FORM = "no closed form"


def _cylinder(tank):
    from sloshshaper.liquid.containers import Cylinder

    c = getattr(tank, "container", None)
    return c if isinstance(c, Cylinder) else None


def closed_form_name(tank) -> str | None:
    """The closed form the tank's frequencies have: ``"eq. 2-7"``, ``"Bessel roots"`` or None.

    Parameters
    ----------
    tank : Tank
        The tank (``tank.container`` None for a rectangular one).

    Returns
    -------
    str or None
        None when the container has no closed form.
    """
    if getattr(tank, "container", None) is None:
        return "eq. 2-7"
    return "Bessel roots" if _cylinder(tank) is not None else None


def closed_form_frequencies_hz(tank, count: int, fill_m: float | None = None) -> np.ndarray | None:
    """The first ``count`` closed-form frequencies of the tank at a fill, Hz (module docstring).

    Parameters
    ----------
    tank : Tank
        The tank.
    count : int
        Modes, >= 1 (for a rectangular tank the excited and the unexcited ones, in order).
    fill_m : float, optional
        Liquid depth, m; default the tank's.

    Returns
    -------
    (count,) ndarray or None
        Ascending frequencies, Hz; None when the container has no closed form.
    """
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz
    from sloshshaper.liquid.cylinder import cylinder_frequencies_hz

    h = float(tank.fill_m) if fill_m is None else float(fill_m)
    if getattr(tank, "container", None) is None:
        return rectangular_frequencies_hz(float(tank.length_m), h, count)
    cyl = _cylinder(tank)
    if cyl is None:
        return None
    return cylinder_frequencies_hz(cyl.radius_m, h, count, gravity=GRAVITY)


def closed_form_excited(tank, count: int) -> np.ndarray | None:
    """Which of the first ``count`` closed-form modes lateral motion excites.

    Parameters
    ----------
    tank : Tank
        The tank.
    count : int
        Modes.

    Returns
    -------
    (count,) ndarray of bool or None
        The odd modes of a rectangular tank; every mode of a cylinder; None without a closed form.
    """
    if getattr(tank, "container", None) is None:
        return np.arange(1, count + 1) % 2 == 1
    return np.ones(count, dtype=bool) if _cylinder(tank) is not None else None


def closed_form_first_hz(tank, fills_m, length_m: float | None = None) -> np.ndarray:
    """The closed-form first frequency at each fill, Hz; NaN where the container has none.

    Parameters
    ----------
    tank : Tank or None
        The tank; None (or a tank without a container) is a rectangular tank.
    fills_m : array_like
        Liquid depths, m.
    length_m : float, optional
        A rectangular tank's length along the motion, m; default ``tank.length_m``.

    Returns
    -------
    ndarray
        One frequency per fill (all NaN without a closed form).
    """
    from sloshshaper.liquid.analytic import rectangular_frequencies_hz

    fills = np.asarray(fills_m, dtype=float)
    if getattr(tank, "container", None) is None:
        length = float(tank.length_m) if length_m is None else float(length_m)
        return np.array([rectangular_frequencies_hz(length, h, 1)[0] for h in fills.ravel()])
    if closed_form_name(tank) is None:
        return np.full(fills.size, np.nan)
    return np.array([closed_form_frequencies_hz(tank, 1, float(h))[0] for h in fills.ravel()])


def deep_water_first_hz(tank) -> float | None:
    """The first frequency as the fill grows without bound, Hz, where a closed form gives it.

    Rectangular: √(g π / L) / 2π; cylinder: √(g ξ_11 / R) / 2π (tanh → 1 in the formulas above).

    Parameters
    ----------
    tank : Tank
        The tank.

    Returns
    -------
    float or None
        None without a closed form.
    """
    if getattr(tank, "container", None) is None:
        return float(np.sqrt(GRAVITY * np.pi / float(tank.length_m)) / (2 * np.pi))
    cyl = _cylinder(tank)
    if cyl is None:
        return None
    from sloshshaper.liquid.cylinder import cylinder_xi

    return float(np.sqrt(GRAVITY * float(cylinder_xi(1)[0]) / cyl.radius_m) / (2 * np.pi))
