r"""Q4 finite element model of the liquid: pressure formulation, condensed on the free surface.

The liquid fills the rectangle 0 ≤ x ≤ L (along the motion), −h ≤ z ≤ 0, out-of-plane
width B, density ρ (DESIGN.md "Liquid: pressure formulation"; thesis eq. 2-10 to 2-19 after
Arafa [20]). The dynamic pressure p obeys

    ∇²p = 0,   ∂p/∂n = −ρ a_n on the walls (+ρẍ at x = 0, −ρẍ at x = L),
    ∂p/∂n = 0 on the bottom,   (1/g) p̈ + ∂p/∂z = 0 on the free surface z = 0,

and the free-surface elevation is η = p/(ρg). Galerkin with bilinear four-node (Q4)
elements on an ``nx × ny`` structured mesh gives, per unit width,

    K p + M p̈ = f ẍ,   K = ∫ ∇N·∇Nᵀ dΩ,   M = (1/g) ∫_surface N Nᵀ dx,
    f = ρ (∫_{x=0} N dz − ∫_{x=L} N dz),

with the consistent surface matrix M (or its row-sum lumped diagonal, ``lumped=True``).
Only the free-surface nodes s carry inertia, so the interior nodes i are condensed out
statically with one sparse LU factorization of K_ii (never a dense inverse):

    M p̈_s + K_c p_s = b_c ẍ,   K_c = K_ss − K_si K_ii⁻¹ K_is,   b_c = f_s − K_si K_ii⁻¹ f_i,

and the liquid force on the tank along +x (N) is

    F = −(B/ρ) (b_cᵀ p_s + f_iᵀ K_ii⁻¹ f_i ẍ).

The symmetric generalized eigenproblem K_c φ = ω² M φ (φᵀMφ = 1) has one zero mode (a
uniform pressure: volume conservation, not excited) and ``nx`` sloshing modes. With the
modal load β_n = φ_nᵀ b_c, mode n's wall modal coordinate η_n = φ_n[0] q_n/(ρg) obeys
η_n'' + ω_n² η_n = Γ_n ẍ with Γ_n = φ_n[0] β_n/(ρg), its sloshing mass is
m_n = (B/ρ) β_n²/ω_n² and the impulsive mass is (B/ρ) f_iᵀK_ii⁻¹f_i; the force above is
then exactly the `SloshModes` force ``−m_imp ẍ − Σ c_n η_n``. The linear static field
p = ρa(L/2 − x) lies in the Q4 space, so the quasi-static wall rise a·L/(2g), the force
−m_liquid·a and the mass balance m_imp + Σ m_n = ρLhB hold to rounding on any mesh.

Damping: the thesis's stiffness-proportional C = ζ_K K_c (eq. 2-19, ζ_K = 0.0025 s),
i.e. modal ratios ζ_n = ζ_K ω_n/2, or given modal ratios.

References
----------
M. Arafa, "Finite Element Analysis of Sloshing in Rectangular Liquid-filled Tanks", *Journal of
Vibration and Control* 13(7), 883-903, 2007 (thesis ref. [20]; velocity-potential Q4 elements, whose
eigenproblem is the same Laplace/free-surface problem solved here);
O. C. Zienkiewicz, R. L. Taylor, *The Finite Element Method* (fluid–structure coupling);
R. A. Ibrahim, *Liquid Sloshing Dynamics*, Cambridge University Press, 2005.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from sloshshaper._errors import SloshshaperError, as_float_array, check_finite, check_positive
from sloshshaper.liquid.analytic import GRAVITY
from sloshshaper.liquid.field import VelocityField
from sloshshaper.liquid.modes import MAX_DAMPING_RATIO, SloshModes, stiffness_damping_ratios

__all__ = [
    "MAX_DAMPING_RATIO", "MAX_MESH_ELEMENTS", "MAX_MESH_NX", "FEModel", "build_fe_model", "cached_fe_model",
    "fe_modes", "parse_mesh",
]

#: Mesh size limits (a resource limit, checked before assembly): the banded LU of K_ii keeps
#: ~nx·(nx·ny) factor entries, so memory grows like nx²·ny. 400x100 (the largest allowed
#: shape at the nx limit) measured 0.9 GB and 20 s on the 2-core dev machine; 500x500 took 6 GB,
#: 3000x3000 ended in a MemoryError inside SuperLU. 200x80 already converges the first modes
#: to < 1e-4 (tests/test_liquid_fe.py).
MAX_MESH_ELEMENTS = 40_000
MAX_MESH_NX = 400
#: |Γ_n| below this fraction of the largest is a mode lateral motion does not excite (symmetric).
_EXCITED_RTOL = 1e-8
#: Rounding checks of the condensed system. Its conditioning, and with it the rounding of
#: the zero (volume) mode and of the mass balance, grows as (nx·a)² = (L·ny/h)², a = dx/dz the
#: element aspect ratio (flat elements: a shallow fill or a long tank); measured 1/20 .. 1/30 of
#: eps·(L·ny/h)² (fill 1e-4 m in the 0.1 m tank on 20x20: 4e-9 of the liquid mass; a 100 m tank
#: at 0.04 m: ω0² = 3e-8 ω1²; 10 m at 1e-4 m on 400x2: ω0² = 2.7e-7 ω1²). Each check allows
#: max(base, eps·(L·ny/h)²), at most _ROUNDING_CAP; beyond that the mesh, not rounding, is at
#: fault and the model is refused, naming a mesh that works.
_ZERO_MODE_RTOL = 1e-8  # |ω0²| / ω1² on a well-shaped mesh
_MASS_BALANCE_RTOL = 1e-9  # |m_imp + Σ m_n − m_liquid| / m_liquid, as SloshModes checks it
_ROUNDING_CAP = 1e-4
_GOOD_SPAN = 6.7e4  # L·ny/h of a mesh a refusal suggests: eps·span² ≈ 1e-6, 100x below the cap


def parse_mesh(mesh: str | tuple[int, int] | list[int]) -> tuple[int, int]:
    """Return ``(nx, ny)`` from ``"20x20"`` or a pair; both must be whole numbers >= 2.

    At most :data:`MAX_MESH_NX` elements along the length and :data:`MAX_MESH_ELEMENTS`
    elements in all (memory and time of the sparse LU; see there).

    >>> parse_mesh("200x80")
    (200, 80)
    """
    if isinstance(mesh, str):
        parts = mesh.lower().replace("×", "x").split("x")
        try:
            if len(parts) != 2:
                raise ValueError
            pair = (int(parts[0]), int(parts[1]))
        except ValueError:
            raise SloshshaperError(f"mesh must look like NXxNY, e.g. 20x20, got {mesh!r}") from None
    else:
        try:
            nx_, ny_ = mesh
        except (TypeError, ValueError):
            raise SloshshaperError(f"mesh must be a pair (nx, ny), got {mesh!r}") from None
        if int(nx_) != nx_ or int(ny_) != ny_:
            raise SloshshaperError(f"mesh sizes must be whole numbers, got {mesh!r}")
        pair = (int(nx_), int(ny_))
    if pair[0] < 2 or pair[1] < 2:
        raise SloshshaperError(f"mesh must be at least 2x2 elements, got {pair[0]}x{pair[1]}")
    if pair[0] > MAX_MESH_NX or pair[0] * pair[1] > MAX_MESH_ELEMENTS:
        raise SloshshaperError(
            f"mesh {pair[0]}x{pair[1]} is too large: nx must be in [2, {MAX_MESH_NX}] and nx*ny <= "
            f"{MAX_MESH_ELEMENTS} elements (got {pair[0] * pair[1]}); e.g. 200x80"
        )
    return pair


def _q4_stiffness(dx: float, dz: float) -> np.ndarray:
    """∫∇Nᵢ·∇Nⱼ over a dx × dz rectangle, nodes (0,0), (dx,0), (dx,dz), (0,dz)."""
    kx = np.array([[2, -2, -1, 1], [-2, 2, 1, -1], [-1, 1, 2, -2], [1, -1, -2, 2]], dtype=float)
    kz = np.array([[2, 1, -1, -2], [1, 2, -2, -1], [-1, -2, 2, 1], [-2, -1, 1, 2]], dtype=float)
    return dz / (6.0 * dx) * kx + dx / (6.0 * dz) * kz


def _rounding_rtol(base: float, L: float, h: float, ny: int) -> float:
    """Relative rounding tolerance of a check on an ny-layer mesh of an L × h liquid section."""
    span = L * ny / h
    return min(_ROUNDING_CAP, max(base, float(np.finfo(float).eps) * span * span))


def _ill_conditioned(what: str, L: float, h: float, nx: int, ny: int) -> SloshshaperError:
    """The message for a mesh too flat for double precision, naming the inputs and what works."""
    ny_ok = min(ny, int(_GOOD_SPAN * h / L))
    fix = (f"use a mesh of {nx}x{ny_ok} elements or the analytic model" if ny_ok >= 2
           else 'use the analytic model (--model analytic; model = "analytic" in a rig file)')
    return SloshshaperError(
        f"{what}: length {L:.6g} m with fill {h:.6g} m on a {nx}x{ny} mesh makes elements "
        f"{(L / nx) / (h / ny):.3g} times wider than tall, too flat for double precision; {fix}"
    )


def _assemble(length: float, fill: float, nx: int, ny: int) -> sp.csr_matrix:
    """Sparse K on nodes ``j*(nx+1) + i`` (j = 0 bottom … ny surface), vectorized COO assembly."""
    dx, dz = length / nx, fill / ny
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    base = (j * (nx + 1) + i).ravel()
    conn = np.stack([base, base + 1, base + nx + 2, base + nx + 1], axis=1)  # (ne, 4)
    ke = _q4_stiffness(dx, dz)
    rows = np.repeat(conn, 4, axis=1).ravel()
    cols = np.tile(conn, (1, 4)).ravel()
    vals = np.tile(ke.ravel(), conn.shape[0])
    n = (nx + 1) * (ny + 1)
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def _wall_load(nx: int, ny: int, dz: float, density: float) -> np.ndarray:
    """f = ρ(∫_{x=0} N dz − ∫_{x=L} N dz): the consistent load per unit wall acceleration."""
    w = np.full(ny + 1, dz)
    w[[0, -1]] = dz / 2.0
    f = np.zeros((nx + 1) * (ny + 1))
    rows = np.arange(ny + 1) * (nx + 1)
    f[rows] += density * w
    f[rows + nx] -= density * w
    return f


def _surface_mass(nx: int, dx: float, gravity: float, lumped: bool) -> np.ndarray:
    """(1/g)∫N Nᵀ dx along the surface: consistent tridiagonal or lumped (row sums) diagonal."""
    ns = nx + 1
    if lumped:
        d = np.full(ns, dx)
        d[[0, -1]] = dx / 2.0
        return np.diag(d / gravity)
    m = np.zeros((ns, ns))
    idx = np.arange(nx)
    m[idx, idx] += 2.0
    m[idx + 1, idx + 1] += 2.0
    m[idx, idx + 1] += 1.0
    m[idx + 1, idx] += 1.0
    return m * dx / (6.0 * gravity)


#: Interior node count from which "auto" condensation uses the trailing-block LU.
_TRAILING_MIN_NODES = 2000
CONDENSATIONS = ("auto", "trailing", "solve")


def _condense(
    k_ii: sp.csc_matrix, k_is: sp.csr_matrix, f_i: np.ndarray, m: int, method: str
) -> tuple[spla.SuperLU, np.ndarray, np.ndarray]:
    """Sparse LU of K_ii; return (factor, K_si K_ii⁻¹ K_is, K_ii⁻¹ f_i). No dense inverse is formed.

    "solve": a fill-reducing (COLAMD) LU, then K_ii⁻¹ K_is by m triangular-solve pairs.
    "trailing": only the last m interior nodes (the layer under the surface) couple to the
    surface, so with the natural, layer-by-layer order and diagonal pivots (K_ii is SPD)
    K_ii = L U and the Schur complement of K_ii on that layer is L₂₂ U₂₂, the trailing
    m × m blocks of the factors: K_si K_ii⁻¹ K_is = C_lᵀ (L₂₂ U₂₂)⁻¹ C_l. The band LU costs
    about ni·m² flops and needs no m right-hand sides; it wins for large meshes.
    """
    ni = k_ii.shape[0]
    if method not in CONDENSATIONS:
        raise SloshshaperError(f"condensation must be one of {', '.join(CONDENSATIONS)}, got {method!r}")
    if method == "auto":
        method = "trailing" if ni >= _TRAILING_MIN_NODES and m <= 1000 else "solve"
    if method == "trailing":
        factor = spla.splu(k_ii, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        ident = np.arange(ni)
        natural = np.array_equal(factor.perm_r, ident) and np.array_equal(factor.perm_c, ident)
        if natural and k_is[: ni - m].nnz == 0:
            c_l = k_is[ni - m :].toarray()
            l22 = factor.L[ni - m :, ni - m :].toarray()
            u22 = factor.U[ni - m :, ni - m :].toarray()
            z = sla.solve_triangular(u22, sla.solve_triangular(l22, c_l, lower=True, unit_diagonal=True))
            return factor, c_l.T @ z, factor.solve(f_i)
        method = "solve"  # SuperLU permuted after all: fall back to the plain solves
    factor = spla.splu(k_ii)
    rhs = np.empty((ni, m + 1), order="F")
    rhs[:, :m] = k_is.toarray()
    rhs[:, m] = f_i
    sol = factor.solve(rhs)  # K_ii⁻¹ [K_is | f_i]
    return factor, k_is.T @ sol[:, :m], sol[:, m]


@dataclass(frozen=True, eq=False)
class FEModel:
    """The condensed Q4 pressure model of one tank and fill; build it with :func:`build_fe_model`.

    Attributes
    ----------
    length, width, fill, density, gravity : float
        Tank and liquid (SI).
    nx, ny : int
        Elements along x and along the depth.
    lumped : bool
        Whether the surface matrix is lumped.
    surface_x : (nx+1,) array
        Surface node positions, m (node 0 on the rear wall x = 0).
    mass, stiffness : (nx+1, nx+1) arrays
        M = (1/g)∫NNᵀ dx (s²) and the condensed K_c of ``M p̈_s + K_c p_s = b_c ẍ`` (per unit width).
    load : (nx+1,) array
        b_c, kg/m², per unit tank acceleration.
    impulsive_mass : float
        (B/ρ) f_iᵀ K_ii⁻¹ f_i, kg: the liquid moving rigidly when the surface pressure is held.
    omega2 : (nx+1,) array
        Eigenvalues ω² of (K_c, M), rad²/s², ascending; ``omega2[0]`` is the zero (volume) mode.
    vectors : (nx+1, nx+1) array
        M-orthonormal eigenvectors, one per column.
    """

    length: float
    width: float
    fill: float
    density: float
    gravity: float
    nx: int
    ny: int
    lumped: bool
    surface_x: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    load: np.ndarray
    impulsive_mass: float
    omega2: np.ndarray
    vectors: np.ndarray
    _factor: spla.SuperLU = field(repr=False)
    _k_is: sp.csr_matrix = field(repr=False)
    _f_i: np.ndarray = field(repr=False)

    # ------------------------------------------------------------- basic views
    @property
    def liquid_mass(self) -> float:
        """ρ·L·B·h, kg."""
        return self.density * self.length * self.width * self.fill

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Sloshing frequencies, Hz, ascending, zero mode excluded."""
        return np.sqrt(np.maximum(self.omega2[1:], 0.0)) / (2.0 * np.pi)

    @property
    def modal_loads(self) -> np.ndarray:
        """β_n = φ_nᵀ b_c of the sloshing modes (zero mode excluded)."""
        return self.vectors[:, 1:].T @ self.load

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of every mesh node, m, in node order ``j*(nx+1) + i`` (z = −fill … 0)."""
        xs = np.linspace(0.0, self.length, self.nx + 1)
        X, Z = np.meshgrid(xs, np.linspace(-self.fill, 0.0, self.ny + 1))
        return X.ravel(), Z.ravel()

    def damping_matrix(self, zeta_k_s: float = 0.0025) -> np.ndarray:
        """C = ζ_K·K_c (thesis eq. 2-19), ζ_K in seconds."""
        zk = check_finite("zeta_k_s", zeta_k_s)
        if zk < 0:
            raise SloshshaperError(f"zeta_k_s must be >= 0 s, got {zk:.6g}")
        return zk * self.stiffness

    # ------------------------------------------------------------- fields
    def nodal_pressure(self, surface_pressure: np.ndarray, accel: float = 0.0) -> np.ndarray:
        """Pressure at every node, Pa, from the surface pressures and the tank acceleration.

        p_i = K_ii⁻¹ (f_i ẍ − K_is p_s) (the condensation, undone).
        """
        ps = as_float_array("surface_pressure", surface_pressure)
        if ps.size != self.nx + 1:
            raise SloshshaperError(f"surface_pressure needs {self.nx + 1} entries, got {ps.size}")
        rhs = self._f_i * float(accel) - self._k_is @ ps
        return np.concatenate([self._factor.solve(rhs), ps])

    def surface_elevation(self, surface_pressure: np.ndarray) -> np.ndarray:
        """η = p_s/(ρg) at every surface node, m."""
        return np.asarray(surface_pressure, dtype=float) / (self.density * self.gravity)

    def force(self, surface_pressure: np.ndarray, accel: float) -> float:
        """Liquid force on the tank along +x, N: −(B/ρ) b_cᵀ p_s − impulsive_mass·ẍ."""
        ps = np.asarray(surface_pressure, dtype=float)
        return float(-(self.width / self.density) * (self.load @ ps) - self.impulsive_mass * accel)

    def static_surface_pressure(self, accel: float) -> np.ndarray:
        """Surface pressure under a steady acceleration, Pa: K_c p = b_c a with 1ᵀM p = 0 (volume kept).

        Solved directly (bordered system), independently of the eigen-solution.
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
        """Velocity ∇p/(ρω) of mode ``mode`` (1-based) at the element centres, per m of wall elevation."""
        if int(mode) != mode or not 1 <= mode <= self.nx:
            raise SloshshaperError(f"mode must be a whole number in [1, {self.nx}], got {mode!r}")
        phi = self.vectors[:, int(mode)]
        ps = phi * (self.density * self.gravity / phi[0])  # wall elevation 1 m
        p = self.nodal_pressure(ps).reshape(self.ny + 1, self.nx + 1)
        dx, dz = self.length / self.nx, self.fill / self.ny
        dpdx = ((p[:-1, 1:] - p[:-1, :-1]) + (p[1:, 1:] - p[1:, :-1])) / (2.0 * dx)
        dpdz = ((p[1:, :-1] - p[:-1, :-1]) + (p[1:, 1:] - p[:-1, 1:])) / (2.0 * dz)
        omega = float(np.sqrt(self.omega2[int(mode)]))
        xc = (np.arange(self.nx) + 0.5) * dx
        zc = -self.fill + (np.arange(self.ny) + 0.5) * dz
        X, Z = np.meshgrid(xc, zc)
        scale = 1.0 / (self.density * omega)
        return VelocityField(
            x=X.ravel(), z=Z.ravel(), u=(dpdx * scale).ravel(), w=(dpdz * scale).ravel(), mode=int(mode),
            frequency_hz=omega / (2.0 * np.pi), length=self.length, fill_height=self.fill, model="fe",
        )

    # ------------------------------------------------------------- modes
    def _balanced_impulsive_mass(self, impulsive: float, sloshing: float) -> float:
        """``impulsive``, or on a flat mesh ``m_liquid − sloshing`` when they differ by rounding only.

        The mass balance m_imp + Σ m_n = ρLhB is exact in exact arithmetic. Within
        :data:`_MASS_BALANCE_RTOL` (what :class:`SloshModes` checks) nothing changes; a larger
        residual that is still within the rounding of this mesh's aspect ratio goes to the
        impulsive mass (the complement of the sloshing masses); anything more is refused.
        """
        liq = self.liquid_mass
        residual = abs(impulsive + sloshing - liq)
        if residual <= _MASS_BALANCE_RTOL * liq:
            return impulsive
        tol = _rounding_rtol(_MASS_BALANCE_RTOL, self.length, self.fill, self.ny)
        if residual > tol * liq or sloshing > liq * (1 + _MASS_BALANCE_RTOL):
            raise _ill_conditioned(
                f"the FE mass balance is off by {residual / liq:.2g} of the liquid mass",
                self.length, self.fill, self.nx, self.ny,
            )
        return liq - sloshing

    def modes(self, *, zeta_k_s: float | None = 0.0025, damping_ratio=None) -> SloshModes:
        """All ``nx`` sloshing modes as a `SloshModes` (zero mode excluded, unexcited modes flagged Γ = 0).

        Damping: ``damping_ratio`` (scalar or one per mode) if given, else ζ_n = ζ_K ω_n/2
        from ``zeta_k_s`` (s), capped at ``MAX_DAMPING_RATIO`` for the overdamped mesh-scale
        modes; ``zeta_k_s=None`` and no ratio: undamped.
        """
        rho_g = self.density * self.gravity
        w2 = self.omega2[1:]
        phi = self.vectors[:, 1:]
        wall = phi[0]
        if np.any(np.abs(wall) < 1e-12 * np.abs(phi).max(axis=0)):
            raise SloshshaperError("a mode has no elevation at the wall node; cannot normalize its shape")
        beta = phi.T @ self.load
        gam = wall * beta / rho_g
        masses = (self.width / self.density) * beta**2 / w2
        unexcited = np.abs(gam) <= _EXCITED_RTOL * np.abs(gam).max()
        folded = float(masses[unexcited].sum())  # ~1e-30 kg: symmetric modes, rounding only
        gam[unexcited] = 0.0
        masses[unexcited] = 0.0
        imp = self._balanced_impulsive_mass(self.impulsive_mass + folded, float(masses.sum()))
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
            sloshing_masses=masses,
            impulsive_mass=imp,
            liquid_mass=self.liquid_mass,
            surface_x=self.surface_x,
            shapes=(phi / wall).T,
            length=self.length,
            fill_height=self.fill,
            gravity=self.gravity,
        )


def build_fe_model(
    length: float,
    width: float,
    fill: float,
    mesh: str | tuple[int, int] = (20, 20),
    *,
    lumped: bool = False,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    condensation: str = "auto",
) -> FEModel:
    """Assemble, condense and solve the Q4 pressure model (see the module docstring).

    Parameters
    ----------
    length, width, fill : float
        Tank length along the motion, width across it, liquid depth, m.
    mesh : (nx, ny) or "NXxNY"
        Elements along the length and along the depth (each >= 2). A mesh too flat for double
        precision (L·ny/h above ~6e5: 1 km at 0.1 mm; or 10 m at 0.1 mm on 20x20) is refused,
        naming a mesh that works or, when L/h is above ~3e5, the analytic model.
    lumped : bool
        Lump the free-surface matrix (row sums) instead of the consistent one.
    density, gravity : float
        kg/m³ and m/s².
    condensation : {"auto", "trailing", "solve"}
        How K_si K_ii⁻¹ K_is is formed from the sparse LU of K_ii (both exact, see
        :func:`_condense`); "auto" picks "trailing" for large meshes.

    Examples
    --------
    Thesis table 2-1, "Present" column (20 × 20 mesh, L = 0.1 m, h = 0.04 m):

    >>> fe = build_fe_model(0.1, 0.1, 0.04, (20, 20))
    >>> fe.frequencies_hz[:5].round(4).tolist()
    [2.5783, 3.9355, 4.8631, 5.6415, 6.3415]
    """
    from sloshshaper.liquid.tank import check_tank_size

    L = check_tank_size("length", length)  # sizes in TANK_SIZE_RANGE_M = [1e-4, 1e3] m
    B = check_tank_size("width", width)
    h = check_tank_size("fill", fill)
    rho = check_positive("density", density, "kg/m^3")
    g = check_positive("gravity", gravity, "m/s^2")
    nx, ny = parse_mesh(mesh)
    dx, dz = L / nx, h / ny
    K = _assemble(L, h, nx, ny)
    f = _wall_load(nx, ny, dz, rho)
    ni = ny * (nx + 1)  # interior nodes come first, the nx+1 surface nodes last
    k_ii = K[:ni, :ni].tocsc()
    k_is = K[:ni, ni:].tocsr()
    k_ss = K[ni:, ni:].toarray()
    f_i, f_s = f[:ni], f[ni:]
    try:
        factor, schur, y_i = _condense(k_ii, k_is, f_i, nx + 1, condensation)
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
        raise SloshshaperError(
            f"FE condensation failed for length {L:.6g} m, fill {h:.6g} m, mesh {nx}x{ny} ({exc}); "
            f"the element aspect ratio {max(dx / dz, dz / dx):.3g} is too extreme"
        ) from None
    if not (np.all(np.isfinite(schur)) and np.all(np.isfinite(y_i))):
        raise SloshshaperError(
            f"FE condensation is not finite for length {L:.6g} m, fill {h:.6g} m, mesh {nx}x{ny}; "
            f"the element aspect ratio {max(dx / dz, dz / dx):.3g} is too extreme"
        )
    k_c = k_ss - schur
    k_c = 0.5 * (k_c + k_c.T)
    b_c = f_s - k_is.T @ y_i
    m_imp = (B / rho) * float(f_i @ y_i)
    M = _surface_mass(nx, dx, g, lumped)
    w2, vecs = sla.eigh(k_c, M)
    if abs(w2[0]) > _rounding_rtol(_ZERO_MODE_RTOL, L, h, ny) * abs(w2[1]):
        raise _ill_conditioned(
            f"the FE model's zero (volume) mode is lost to rounding (ω0² = {w2[0]:.3g}, ω1² = {w2[1]:.3g})",
            L, h, nx, ny,
        )
    w2[0] = 0.0
    surface_x = np.linspace(0.0, L, nx + 1)
    for arr in (surface_x, M, k_c, b_c, w2, vecs, f_i):
        arr.setflags(write=False)  # models are shared through the cache
    return FEModel(
        length=L, width=B, fill=h, density=rho, gravity=g, nx=nx, ny=ny, lumped=bool(lumped),
        surface_x=surface_x, mass=M, stiffness=k_c, load=b_c, impulsive_mass=m_imp, omega2=w2,
        vectors=vecs, _factor=factor, _k_is=k_is, _f_i=f_i,
    )


@lru_cache(maxsize=4)
def _cached_model(
    L: float, B: float, h: float, nx: int, ny: int, lumped: bool, rho: float, g: float
) -> FEModel:
    return build_fe_model(L, B, h, (nx, ny), lumped=lumped, density=rho, gravity=g)  # auto condensation


@lru_cache(maxsize=256)
def _cached_modes(
    L: float, B: float, h: float, nx: int, ny: int, lumped: bool, rho: float, g: float
) -> SloshModes:
    return _cached_model(L, B, h, nx, ny, lumped, rho, g).modes(zeta_k_s=None)


def fe_modes(
    length: float,
    width: float,
    fill: float,
    mesh: str | tuple[int, int] = (20, 20),
    *,
    lumped: bool = False,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    zeta_k_s: float | None = 0.0025,
    damping_ratio=None,
) -> SloshModes:
    """All FE sloshing modes as `SloshModes`, cached on (tank, fill, mesh) for fill sweeps.

    Repeated calls with equal arguments reuse the solved model (``functools.lru_cache``);
    damping is applied afterwards, so changing it costs nothing.

    >>> m = fe_modes(0.1, 0.1, 0.04)
    >>> m.count, int(m.excited.sum())
    (20, 10)
    """
    L = check_positive("length", length, "m")
    B = check_positive("width", width, "m")
    h = check_positive("fill", fill, "m")
    rho = check_positive("density", density, "kg/m^3")
    g = check_positive("gravity", gravity, "m/s^2")
    nx, ny = parse_mesh(mesh)
    undamped = _cached_modes(L, B, h, nx, ny, bool(lumped), rho, g)
    if damping_ratio is not None:
        return undamped.with_damping(damping_ratio)
    if zeta_k_s is None:
        return undamped
    return undamped.with_stiffness_damping(zeta_k_s)


def cached_fe_model(
    length: float,
    width: float,
    fill: float,
    mesh: str | tuple[int, int] = (20, 20),
    *,
    lumped: bool = False,
    density: float = 1000.0,
    gravity: float = GRAVITY,
) -> FEModel:
    """:func:`build_fe_model` through a small cache (the last 4 models), e.g. to plot after a query."""
    nx, ny = parse_mesh(mesh)
    return _cached_model(
        check_positive("length", length, "m"), check_positive("width", width, "m"),
        check_positive("fill", fill, "m"), nx, ny, bool(lumped),
        check_positive("density", density, "kg/m^3"), check_positive("gravity", gravity, "m/s^2"),
    )
