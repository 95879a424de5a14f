"""`FEModel`: the solved, condensed Q4 pressure model of one tank and fill.

Built by :func:`sloshshaper.liquid.fe.build_fe_model` (the assembly, the condensation and
the theory are described there); this module holds the value object and what is computed
from it: nodal pressures, surface elevation, the liquid force, velocity fields and the
`SloshModes`. Split from :mod:`sloshshaper.liquid.fe`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite
from sloshshaper.liquid.fe_rounding import MASS_BALANCE_RTOL, ill_conditioned, rounding_rtol
from sloshshaper.liquid.field import VelocityField
from sloshshaper.liquid.modes import SloshModes, stiffness_damping_ratios

__all__ = ["FEModel"]

#: |Γ_n| below this fraction of the largest is a mode lateral motion does not excite (symmetric).
_EXCITED_RTOL = 1e-8



@dataclass(frozen=True, eq=False)
class FEModel:
    """The condensed Q4 pressure model of one tank and fill; built by :func:`.fe.build_fe_model`.

    Parameters
    ----------
    length_m, width_m, fill_m : float
        Tank length, width and liquid depth, m.
    density_kg_per_m3, gravity_m_per_s2 : float
        Liquid density, kg/m³, and gravitational acceleration, m/s².
    nx, ny : int
        Elements along x and along the depth.
    lumped : bool
        Whether the surface matrix is lumped.
    surface_x_m : (nx+1,) array
        Surface node positions, m (node 0 on the rear wall x = 0).
    mass, stiffness : (nx+1, nx+1) arrays
        M = (1/g)∫NNᵀ dx (s²) and the condensed K_c of ``M p̈_s + K_c p_s = b_c ẍ`` (per unit width).
    load : (nx+1,) array
        b_c, kg/m², per unit tank acceleration.
    impulsive_mass_kg : float
        (B/ρ) f_iᵀ K_ii⁻¹ f_i, kg: the liquid moving rigidly when the surface pressure is held.
    omega2 : (nx+1,) array
        Eigenvalues ω² of (K_c, M), rad²/s², ascending; ``omega2[0]`` is the zero (volume) mode.
    vectors : (nx+1, nx+1) array
        M-orthonormal eigenvectors, one per column.
    """

    length_m: float
    width_m: float
    fill_m: float
    density_kg_per_m3: float
    gravity_m_per_s2: float
    nx: int
    ny: int
    lumped: bool
    surface_x_m: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    load: np.ndarray
    impulsive_mass_kg: float
    omega2: np.ndarray
    vectors: np.ndarray

    # ------------------------------------------------------------- basic views
    @property
    def liquid_mass_kg(self) -> float:
        """ρ·L·B·h, kg."""
        return self.density_kg_per_m3 * self.length_m * self.width_m * self.fill_m

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Sloshing frequencies, Hz, ascending, zero mode excluded."""
        return np.sqrt(np.maximum(self.omega2[1:], 0.0)) / (2.0 * np.pi)

    @property
    def modal_loads(self) -> np.ndarray:
        """β_n = φ_nᵀ b_c of the sloshing modes (zero mode excluded)."""
        return self.vectors[:, 1:].T @ self.load

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of every mesh node, m, in node order ``j*(nx+1) + i`` (z = −fill … 0).

        Returns
        -------
        x, z : ((nx+1)·(ny+1),) ndarray
            Node positions, m.
        """
        xs = np.linspace(0.0, self.length_m, self.nx + 1)
        X, Z = np.meshgrid(xs, np.linspace(-self.fill_m, 0.0, self.ny + 1))
        return X.ravel(), Z.ravel()

    def damping_matrix(self, zeta_k_s: float = 0.0025) -> np.ndarray:
        """C = ζ_K·K_c (thesis eq. 2-19), ζ_K in seconds.

        Parameters
        ----------
        zeta_k_s : float
            ζ_K, s (>= 0; thesis 0.0025 s).

        Returns
        -------
        (nx+1, nx+1) ndarray
            C, in the units of ``stiffness`` times s.

        Raises
        ------
        SloshshaperError
            If ``zeta_k_s`` is not finite or is negative.
        """
        zk = check_finite("zeta_k_s", zeta_k_s)
        if zk < 0:
            raise SloshshaperError(f"zeta_k_s must be >= 0 s, got {zk:.6g}")
        return zk * self.stiffness

    # ------------------------------------------------------------- fields
    def nodal_pressure(self, surface_pressure: np.ndarray, accel: float = 0.0) -> np.ndarray:
        """Pressure at every node, Pa, from the surface pressures and the tank acceleration.

        p_i = K_ii⁻¹ (f_i ẍ − K_is p_s) (the condensation, undone, by the separation of variables
        of :func:`~sloshshaper.liquid.fe_separable.interior_pressure`).

        Parameters
        ----------
        surface_pressure : (nx+1,) array
            Pressure p_s at the surface nodes, Pa.
        accel : float
            Tank acceleration along +x, m/s².

        Returns
        -------
        ((nx+1)·(ny+1),) ndarray
            Pressure at every node, Pa, interior nodes first, the surface nodes last.

        Raises
        ------
        SloshshaperError
            If ``surface_pressure`` is not a finite 1-D array of ``nx + 1`` entries.
        """
        ps = as_float_array("surface_pressure", surface_pressure)
        if ps.size != self.nx + 1:
            raise SloshshaperError(f"surface_pressure needs {self.nx + 1} entries, got {ps.size}")
        from sloshshaper.liquid.fe_separable import interior_pressure

        inner = interior_pressure(self.length_m, self.fill_m, self.nx, self.ny, self.density_kg_per_m3, ps,
                                  float(accel))
        return np.concatenate([inner, ps])

    def surface_elevation(self, surface_pressure: np.ndarray) -> np.ndarray:
        """η = p_s/(ρg) at every surface node, m.

        Parameters
        ----------
        surface_pressure : (nx+1,) array
            Pressure p_s at the surface nodes, Pa.

        Returns
        -------
        (nx+1,) ndarray
            Elevation η, m.
        """
        return np.asarray(surface_pressure, dtype=float) / (self.density_kg_per_m3 * self.gravity_m_per_s2)

    def force(self, surface_pressure: np.ndarray, accel: float) -> float:
        """Liquid force on the tank along +x, N: −(B/ρ) b_cᵀ p_s − impulsive_mass_kg·ẍ.

        Parameters
        ----------
        surface_pressure : (nx+1,) array
            Pressure p_s at the surface nodes, Pa.
        accel : float
            Tank acceleration ẍ along +x, m/s².

        Returns
        -------
        float
            Force, N.
        """
        ps = np.asarray(surface_pressure, dtype=float)
        per_width = self.width_m / self.density_kg_per_m3
        return float(-per_width * (self.load @ ps) - self.impulsive_mass_kg * accel)

    def static_surface_pressure(self, accel: float) -> np.ndarray:
        """Surface pressure under a steady acceleration, Pa: K_c p = b_c a with 1ᵀM p = 0 (volume kept).

        Solved directly (bordered system), independently of the eigen-solution.

        Parameters
        ----------
        accel : float
            Steady tank acceleration along +x, m/s².

        Returns
        -------
        (nx+1,) ndarray
            Surface pressure, Pa.

        Raises
        ------
        SloshshaperError
            If ``accel`` is not finite.
        """
        a = check_finite("accel", accel)
        ns = self.nx + 1
        c = self.mass @ np.ones(ns)
        A = np.zeros((ns + 1, ns + 1))
        A[:ns, :ns] = self.stiffness
        A[:ns, ns] = c
        A[ns, :ns] = c
        rhs = np.concatenate([self.load * a, [0.0]])
        return np.linalg.solve(A, rhs)[:ns]

    def velocity_field(self, mode: int = 1) -> VelocityField:
        """Velocity ∇p/(ρω) of mode ``mode`` (1-based) at the element centres, per m of wall elevation.

        Parameters
        ----------
        mode : int
            Sloshing mode, 1-based in ascending frequency, in [1, nx].

        Returns
        -------
        VelocityField
            ``nx·ny`` element centres, ``model="fe"``.

        Raises
        ------
        SloshshaperError
            If ``mode`` is not a whole number in [1, nx].
        """
        if int(mode) != mode or not 1 <= mode <= self.nx:
            raise SloshshaperError(f"mode must be a whole number in [1, {self.nx}], got {mode!r}")
        phi = self.vectors[:, int(mode)]
        ps = phi * (self.density_kg_per_m3 * self.gravity_m_per_s2 / phi[0])  # wall elevation 1 m
        p = self.nodal_pressure(ps).reshape(self.ny + 1, self.nx + 1)
        dx, dz = self.length_m / self.nx, self.fill_m / self.ny
        dpdx = ((p[:-1, 1:] - p[:-1, :-1]) + (p[1:, 1:] - p[1:, :-1])) / (2.0 * dx)
        dpdz = ((p[1:, :-1] - p[:-1, :-1]) + (p[1:, 1:] - p[:-1, 1:])) / (2.0 * dz)
        omega = float(np.sqrt(self.omega2[int(mode)]))
        xc = (np.arange(self.nx) + 0.5) * dx
        zc = -self.fill_m + (np.arange(self.ny) + 0.5) * dz
        X, Z = np.meshgrid(xc, zc)
        scale = 1.0 / (self.density_kg_per_m3 * omega)
        return VelocityField(
            x_m=X.ravel(), z_m=Z.ravel(), u=(dpdx * scale).ravel(), w=(dpdz * scale).ravel(), mode=int(mode),
            frequency_hz=omega / (2.0 * np.pi), length_m=self.length_m, fill_m=self.fill_m, model="fe",
        )

    # ------------------------------------------------------------- modes
    def _balanced_impulsive_mass(self, impulsive: float, sloshing: float) -> float:
        """``impulsive``, or on a flat mesh ``m_liquid − sloshing`` when they differ by rounding only.

        The mass balance m_imp + Σ m_n = ρLhB is exact in exact arithmetic. Within
        :data:`MASS_BALANCE_RTOL` (what :class:`SloshModes` checks) nothing changes; a larger
        residual that is still within the rounding of this mesh's aspect ratio goes to the
        impulsive mass (the complement of the sloshing masses); anything more is refused.
        """
        liq = self.liquid_mass_kg
        residual = abs(impulsive + sloshing - liq)
        if residual <= MASS_BALANCE_RTOL * liq:
            return impulsive
        tol = rounding_rtol(MASS_BALANCE_RTOL, self.length_m, self.fill_m, self.ny)
        if residual > tol * liq or sloshing > liq * (1 + MASS_BALANCE_RTOL):
            raise ill_conditioned(
                f"the FE mass balance is off by {residual / liq:.2g} of the liquid mass",
                self.length_m, self.fill_m, self.nx, self.ny,
            )
        return liq - sloshing

    def modes(self, *, zeta_k_s: float | None = 0.0025, damping_ratio=None) -> SloshModes:
        """All ``nx`` sloshing modes as a `SloshModes` (zero mode excluded, unexcited modes flagged Γ = 0).

        Damping: ``damping_ratio`` (scalar or one per mode) if given, else ζ_n = ζ_K ω_n/2
        from ``zeta_k_s`` (s), capped at ``MAX_DAMPING_RATIO`` for the overdamped mesh-scale
        modes; ``zeta_k_s=None`` and no ratio: undamped.

        Parameters
        ----------
        zeta_k_s : float or None
            Stiffness-proportional damping constant ζ_K, s.
        damping_ratio : float or (nx,) array, optional
            Modal damping ratio(s); overrides ``zeta_k_s``.

        Returns
        -------
        SloshModes
            ``model="fe"``, ``nx`` modes.

        Raises
        ------
        SloshshaperError
            If a mode has no elevation at the wall node, ``damping_ratio`` has neither one nor
            ``nx`` entries, or the damping is out of [0, 1).
        """
        rho_g = self.density_kg_per_m3 * self.gravity_m_per_s2
        w2 = self.omega2[1:]
        phi = self.vectors[:, 1:]
        wall = phi[0]
        if np.any(np.abs(wall) < 1e-12 * np.abs(phi).max(axis=0)):
            raise SloshshaperError("a mode has no elevation at the wall node; cannot normalize its shape")
        beta = phi.T @ self.load
        gam = wall * beta / rho_g
        masses = (self.width_m / self.density_kg_per_m3) * beta**2 / w2
        unexcited = np.abs(gam) <= _EXCITED_RTOL * np.abs(gam).max()
        folded = float(masses[unexcited].sum())  # ~1e-30 kg: symmetric modes, rounding only
        gam[unexcited] = 0.0
        masses[unexcited] = 0.0
        imp = self._balanced_impulsive_mass(self.impulsive_mass_kg + folded, float(masses.sum()))
        f = np.sqrt(w2) / (2.0 * np.pi)
        if damping_ratio is not None:
            try:
                zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), f.shape).copy()
            except ValueError:
                raise SloshshaperError(
                    f"damping_ratio must be one number or {f.size} (one per mode), got {damping_ratio!r}"
                ) from None
        elif zeta_k_s is not None:
            zeta = stiffness_damping_ratios(np.sqrt(w2), zeta_k_s)
        else:
            zeta = np.zeros(f.size)
        return SloshModes(
            model="fe",
            frequencies_hz=f,
            damping_ratios=zeta,
            wall_participation=gam,
            sloshing_masses_kg=masses,
            impulsive_mass_kg=imp,
            liquid_mass_kg=self.liquid_mass_kg,
            surface_x_m=self.surface_x_m,
            shapes=(phi / wall).T,
            length_m=self.length_m,
            fill_m=self.fill_m,
            gravity_m_per_s2=self.gravity_m_per_s2,
        )
