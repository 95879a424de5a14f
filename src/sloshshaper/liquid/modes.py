"""`SloshModes`: what every liquid model hands to the simulator.

Convention (shared by the analytic and the finite element models)
------------------------------------------------------------------
The tank moves along +x with acceleration ``a(t)``. Each retained mode ``n`` has a
*wall modal coordinate* ``eta_n`` (metres): its contribution to the free-surface
elevation at the wall node ``x = 0`` (the rear wall when moving towards +x). It obeys

    eta_n'' + 2 zeta_n omega_n eta_n' + omega_n**2 eta_n = Gamma_n * a(t)

so a steady acceleration raises the rear wall by ``sum(Gamma_n a / omega_n**2) = a L / (2 g)``.
The elevation at surface node ``j`` is ``sum_n shapes[n, j] * eta_n`` with
``shapes[n, 0] == 1`` (the wall node is node 0).

The liquid pushes on the tank (force along +x, newtons)

    F_liquid = -impulsive_mass_kg * a - sum_n force_coefficients[n] * eta_n,

with ``force_coefficients[n] = m_n omega_n**2 / Gamma_n`` for excited modes (0 otherwise),
``m_n`` the equivalent sloshing masses (Abramson, NASA SP-106; thesis eq. 2-8). The
cart therefore obeys ``(M_cart + impulsive_mass_kg) a = F_motor - F_friction - sum c_n eta_n``
(DESIGN.md "Rig"). Under a steady acceleration the liquid force is ``-liquid_mass_kg * a``.

Invariant: ``impulsive_mass_kg + sum(sloshing_masses_kg) == liquid_mass_kg`` (to 1e-9
relative). A truncated set of modes keeps it by moving the masses of the dropped
modes into the impulsive (rigid) mass, which is exact in the quasi-static limit.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite, check_positive
from sloshshaper._repr import short_repr

__all__ = ["MAX_DAMPING_RATIO", "SloshModes", "stiffness_damping_ratios"]

_MASS_RTOL = 1e-9
#: Largest modal damping ratio the stiffness-proportional rule hands out: C = ζ_K·K
#: overdamps very high (mesh-scale) modes, which the modal form (ζ < 1) cannot hold.
MAX_DAMPING_RATIO = 0.999


def stiffness_damping_ratios(omegas: np.ndarray, zeta_k_s: float) -> np.ndarray:
    """Modal damping ratios of C = ζ_K·K (thesis eq. 2-19): ζ_n = ζ_K ω_n / 2, capped at
    :data:`MAX_DAMPING_RATIO`. ``omegas`` in rad/s, ``zeta_k_s`` in s (thesis 0.0025 s).

    >>> stiffness_damping_ratios(np.array([16.0, 1e6]), 0.0025).round(6).tolist()
    [0.02, 0.999]
    """
    zk = check_finite("zeta_k_s", zeta_k_s)
    if zk < 0:
        raise SloshshaperError(f"zeta_k_s must be >= 0 s, got {zk:.6g}")
    return np.minimum(zk * np.asarray(omegas, dtype=float) / 2.0, MAX_DAMPING_RATIO)


@dataclass(frozen=True, repr=False)
class SloshModes:
    """Linear sloshing modes of a liquid in a rigid tank moving along x (SI units).

    Parameters
    ----------
    model : str
        Which model made them (``"fe"``, ``"analytic"``, ``"analytic-cylinder"``...).
    frequencies_hz : (n,) array
        Natural frequencies, ascending, Hz (the zero mode excluded).
    damping_ratios : (n,) array
        Modal damping ratios ζ_n, each in [0, 1).
    wall_participation : (n,) array
        Γ_n (dimensionless), see the module docstring; 0 for modes lateral motion does not excite.
    sloshing_masses_kg : (n,) array
        Equivalent sloshing masses m_n, kg (0 for unexcited modes).
    impulsive_mass_kg : float
        Mass that moves rigidly with the tank, kg.
    liquid_mass_kg : float
        Total liquid mass, kg.
    surface_x_m : (m,) array
        Positions of the free-surface nodes along the motion, m, ascending, ``surface_x_m[0] == 0``.
    shapes : (n, m) array
        Elevation at each surface node per unit wall modal coordinate; ``shapes[:, 0] == 1``.
    length_m, fill_m : float
        Tank length along the motion and liquid depth, m (for reference and plots).
    gravity_m_per_s2 : float
        Gravitational acceleration used, m/s².

    Raises
    ------
    SloshshaperError
        If ``frequencies_hz`` are not positive and ascending, an array has another length than
        ``frequencies_hz``, a damping ratio is outside [0, 1), a mass is negative, ``surface_x_m``
        does not start at 0 and ascend, ``shapes`` is not (n, m) with ``shapes[:, 0] == 1``, a
        size, ``gravity_m_per_s2`` or ``liquid_mass_kg`` is not finite and > 0, or the masses do
        not add up to ``liquid_mass_kg`` (1e-9 relative).
    """

    model: str
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    wall_participation: np.ndarray
    sloshing_masses_kg: np.ndarray
    impulsive_mass_kg: float
    liquid_mass_kg: float
    surface_x_m: np.ndarray
    shapes: np.ndarray
    length_m: float
    fill_m: float
    gravity_m_per_s2: float = 9.81
    force_coefficients: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        f = as_float_array("frequencies_hz", self.frequencies_hz)
        n = f.size
        if n and (np.any(f <= 0) or np.any(np.diff(f) < 0)):
            raise SloshshaperError(f"frequencies_hz must be positive and ascending, got {f.tolist()}")
        z = as_float_array("damping_ratios", self.damping_ratios)
        g_ = as_float_array("wall_participation", self.wall_participation)
        m = as_float_array("sloshing_masses_kg", self.sloshing_masses_kg)
        for name, arr in (("damping_ratios", z), ("wall_participation", g_), ("sloshing_masses_kg", m)):
            if arr.size != n:
                raise SloshshaperError(f"{name} has {arr.size} entries, frequencies_hz has {n}")
        if np.any((z < 0) | (z >= 1)):
            raise SloshshaperError(f"damping_ratios must be in [0, 1), got {z.tolist()}")
        if np.any(m < 0):
            raise SloshshaperError(f"sloshing_masses_kg must be >= 0 kg, got {m.tolist()}")
        x = as_float_array("surface_x_m", self.surface_x_m)
        if x.size < 2 or x[0] != 0.0 or np.any(np.diff(x) <= 0):
            raise SloshshaperError("surface_x_m must start at 0 (the wall node) and ascend")
        s = as_float_array("shapes", np.reshape(self.shapes, (n, x.size)), ndim=2)
        if n and not np.allclose(s[:, 0], 1.0, rtol=0, atol=1e-9):
            raise SloshshaperError("shapes must be normalized to 1 at the wall node (column 0)")
        length = check_positive("length_m", self.length_m, "m")
        fill = check_positive("fill_m", self.fill_m, "m")
        grav = check_positive("gravity_m_per_s2", self.gravity_m_per_s2, "m/s^2")
        liq = check_positive("liquid_mass_kg", self.liquid_mass_kg, "kg")
        imp = float(self.impulsive_mass_kg)
        if not np.isfinite(imp) or imp < -_MASS_RTOL * liq:
            raise SloshshaperError(f"impulsive_mass_kg must be >= 0 kg, got {imp}")
        total = imp + float(m.sum())
        if abs(total - liq) > _MASS_RTOL * liq:
            raise SloshshaperError(
                f"impulsive_mass_kg + sum(sloshing_masses_kg) = {total:.12g} kg must equal "
                f"liquid_mass_kg = {liq:.12g} kg"
            )
        omega2 = (2.0 * np.pi * f) ** 2
        excited = g_ != 0.0
        c = np.zeros(n)
        c[excited] = m[excited] * omega2[excited] / g_[excited]
        c.setflags(write=False)
        for name, val in (
            ("frequencies_hz", f), ("damping_ratios", z), ("wall_participation", g_),
            ("sloshing_masses_kg", m), ("surface_x_m", x), ("shapes", s), ("force_coefficients", c),
        ):
            set_(self, name, val)
        for name, val in (
            ("impulsive_mass_kg", imp), ("liquid_mass_kg", liq), ("length_m", length),
            ("fill_m", fill), ("gravity_m_per_s2", grav),
        ):
            set_(self, name, val)

    def __repr__(self) -> str:
        excited = self.frequencies_hz[self.excited]
        return short_repr(
            self,
            model=self.model,
            modes=self.count,
            excited=int(excited.size),
            first_excited_hz=float(excited[0]) if excited.size else None,
        )

    # ------------------------------------------------------------------ views
    @property
    def count(self) -> int:
        """Number of modes held."""
        return int(self.frequencies_hz.size)

    @property
    def omegas(self) -> np.ndarray:
        """Natural circular frequencies ω_n, rad/s."""
        return 2.0 * np.pi * self.frequencies_hz

    @property
    def excited(self) -> np.ndarray:
        """True for the modes lateral motion excites (Γ_n ≠ 0)."""
        return self.wall_participation != 0.0

    @property
    def static_wall_rise_per_accel(self) -> float:
        """Quasi-static wall elevation per unit acceleration of the held modes, s² (→ L/(2g))."""
        w2 = self.omegas**2
        return float(np.sum(self.wall_participation / w2)) if self.count else 0.0

    def liquid_force(self, accel: float, eta: np.ndarray) -> float:
        """Liquid force on the tank along +x, N: ``-impulsive_mass_kg * accel - force_coefficients @ eta``.

        Parameters
        ----------
        accel : float
            Tank acceleration along +x, m/s².
        eta : (n,) array
            Wall modal coordinates η_n, m.

        Returns
        -------
        float
            Force, N.
        """
        rigid = self.impulsive_mass_kg * float(accel)
        return float(-rigid - self.force_coefficients @ np.asarray(eta, float))

    def surface_elevation(self, eta: np.ndarray) -> np.ndarray:
        """Elevation at every surface node, m, from the wall modal coordinates: ``shapes.T @ eta``.

        Parameters
        ----------
        eta : (n,) array
            Wall modal coordinates η_n, m.

        Returns
        -------
        (m,) ndarray
            Elevation at ``surface_x_m``, m.
        """
        return self.shapes.T @ np.asarray(eta, dtype=float)

    # ------------------------------------------------------------------ copies
    def truncated(
        self,
        count: int | None = None,
        *,
        max_frequency_hz: float | None = None,
        excited_only: bool = True,
    ) -> SloshModes:
        """Return a copy keeping fewer modes; dropped sloshing masses join the impulsive mass.

        Parameters
        ----------
        count : int, optional
            Keep at most this many modes (after ``excited_only`` filtering), lowest first.
        max_frequency_hz : float, optional
            Keep only modes at or below this frequency.
        excited_only : bool
            Drop the modes lateral motion does not excite (Γ_n = 0). Default True.

        Returns
        -------
        SloshModes
            The kept modes, the same ``liquid_mass_kg``.

        Raises
        ------
        SloshshaperError
            If ``max_frequency_hz`` is not finite and > 0 or ``count`` is not a whole number >= 1.
        """
        keep = np.ones(self.count, dtype=bool)
        if excited_only:
            keep &= self.excited
        if max_frequency_hz is not None:
            keep &= self.frequencies_hz <= check_positive("max_frequency_hz", max_frequency_hz, "Hz")
        idx = np.flatnonzero(keep)
        if count is not None:
            if int(count) != count or count < 1:
                raise SloshshaperError(f"count must be a whole number >= 1, got {count!r}")
            idx = idx[: int(count)]
        kept_mass = float(self.sloshing_masses_kg[idx].sum())
        return dataclasses.replace(
            self,
            frequencies_hz=self.frequencies_hz[idx],
            damping_ratios=self.damping_ratios[idx],
            wall_participation=self.wall_participation[idx],
            sloshing_masses_kg=self.sloshing_masses_kg[idx],
            shapes=self.shapes[idx],
            impulsive_mass_kg=self.liquid_mass_kg - kept_mass,
        )

    def with_damping(self, damping_ratios: np.ndarray | float) -> SloshModes:
        """Return a copy with other modal damping ratios (scalar or one per mode).

        Parameters
        ----------
        damping_ratios : float or (n,) array
            Modal damping ratios, each in [0, 1).

        Returns
        -------
        SloshModes
            The same modes with the new damping (validated again).
        """
        z = np.broadcast_to(np.asarray(damping_ratios, dtype=float), (self.count,)).copy()
        return dataclasses.replace(self, damping_ratios=z)

    def with_stiffness_damping(self, zeta_k_s: float) -> SloshModes:
        """Return a copy damped as C = ζ_K·K (thesis eq. 2-19): :func:`stiffness_damping_ratios`.

        ``zeta_k_s`` is in seconds; the thesis value is 0.0025 s.

        Parameters
        ----------
        zeta_k_s : float
            ζ_K, s (>= 0).

        Returns
        -------
        SloshModes
            The same modes with ζ_n = ζ_K ω_n/2, capped at :data:`MAX_DAMPING_RATIO`.
        """
        return self.with_damping(stiffness_damping_ratios(self.omegas, zeta_k_s))

    def to_dict(self) -> dict:
        """Plain-JSON description (lists, floats).

        Returns
        -------
        dict
            Model name, per-mode lists (frequencies, excited, damping, Γ, masses) and the masses,
            length and fill in SI units.
        """
        return {
            "model": self.model,
            "frequencies_hz": self.frequencies_hz.tolist(),
            "excited": self.excited.tolist(),
            "damping_ratios": self.damping_ratios.tolist(),
            "wall_participation": self.wall_participation.tolist(),
            "sloshing_masses_kg": self.sloshing_masses_kg.tolist(),
            "impulsive_mass_kg": self.impulsive_mass_kg,
            "liquid_mass_kg": self.liquid_mass_kg,
            "length_m": self.length_m,
            "fill_height_m": self.fill_m,
        }
