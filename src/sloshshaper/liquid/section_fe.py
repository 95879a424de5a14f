r"""P1 finite elements of a liquid section, condensed on the free surface: containers of revolution
(first azimuthal harmonic on the r–z half-section) and prismatic troughs (the y–z section).

Containers of revolution
------------------------
A lateral acceleration a along x excites only the first azimuthal harmonic: the dynamic
pressure is p = P(r, z) cos θ with θ measured from +x. Laplace's equation becomes
P_rr + P_r/r + P_zz − P/r² = 0; the wall condition ∂p/∂n = −ρ a·n gives ∂P/∂n = −ρ a n_r, the
free surface (1/g) p̈ + ∂p/∂z = 0. Galerkin with linear triangles (P1) on the half-section,
after the θ integral (a common factor π), gives

    K P + M P̈ = f a,   K = ∬ (∇N·∇Nᵀ + N Nᵀ/r²) r dr dz,   M = (1/g) ∫_surface N Nᵀ r dr,
    f = −ρ ∮_wall N n_r r ds = −ρ ∬ (N + r ∂N/∂r) dr dz           (divergence theorem).

On the axis P = 0 for the first harmonic (P ~ r): the axis nodes are removed (Dirichlet), so
the 1/r² term stays integrable (N_i N_j / r is bounded on every element for the remaining
nodes) and is integrated by Gauss quadrature. The static field P = −ρ a r lies in the P1
space and vanishes on the axis, so the quasi-static wall rise a R/g, the liquid force −ρVa
and the mass balance m_imp + Σ m_n = ρV are exact on any mesh (V the polygonal volume).
The free-surface elevation at (r, θ) is P(r) cos θ/(ρg); the rear wall (θ = π, node 0 of
the `SloshModes` diameter x = 0 … 2R_s) is where the participations are measured.

Prismatic troughs
-----------------
The trough moves along y, across its section; the liquid is uniform along its length ℓ. The
2D pressure problem of :mod:`sloshshaper.liquid.fe` on the section, with
K = ∬ ∇N·∇Nᵀ, M = (1/g)∫ N Nᵀ dy, f = −ρ∬ ∂N/∂y dy dz, per unit length; the rear wall is
the surface's end at the smallest y. One zero (uniform-pressure) mode, as there.

Condensation and modes (both)
-----------------------------
Interior nodes are condensed statically with one sparse LU of K_ii (the rectangle of
:mod:`sloshshaper.liquid.fe` factors the same block by a banded Cholesky; an unstructured
mesh has no narrow band), as there: K_c = K_ss − K_si K_ii⁻¹ K_is, b_c = f_s − K_si K_ii⁻¹ f_i; the
eigenproblem K_c φ = ω² M φ; β_n = φ_nᵀb_c, Γ_n = w_n β_n/(ρg) with w_n the rear-wall
value, m_n = (B/ρ) β_n²/ω_n², m_imp = (B/ρ) f_iᵀ K_ii⁻¹ f_i, with B = π (revolution) or ℓ.

Mesher: ``triangle`` (Shewchuk's Triangle) was chosen over gmsh's Python package: a 2-D
polygon is all that is meshed here; Triangle meshes a section in about a millisecond with no
interpreter-wide state (gmsh needs initialize/finalize around a global model, about 60 ms a
section and an 89 MB shared library), and it refines by per-element area, which gives the
surface grading. Caveat: Triangle's own licence is free for private, research and institutional
use, but its inclusion in a commercial product needs an arrangement with its author (gmsh is
GPL-2+); the mesher is used only in :mod:`sloshshaper.liquid.section_mesh`, whose docstring
states the consequence for commercial users.

References
----------
R. A. Ibrahim, *Liquid Sloshing Dynamics*, Cambridge University Press, 2005, ch. 2 (the
first-harmonic potential of containers of revolution); H. N. Abramson (ed.), NASA SP-106,
1966; J. R. Shewchuk, "Triangle: Engineering a 2D quality mesh generator and Delaunay
triangulator", *Applied Computational Geometry*, LNCS 1148, 1996; T. Gustafsson,
G. D. McBain, "scikit-fem: A Python package for finite element assembly", *JOSS* 5(52), 2020.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.liquid.analytic import GRAVITY
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.liquid.section_mesh import SectionMesh

__all__ = ["SectionFEModel", "assemble_section", "solve_section"]

#: A sloshing mass below this fraction of the liquid mass is a mode lateral motion does not excite
#: (the symmetric modes of a symmetric section: ~1e-10 on an unstructured, not quite symmetric mesh).
_EXCITED_MASS_RTOL = 1e-8
#: A mode whose rear-wall value is below this fraction of its largest surface value is dropped
#: from the `SloshModes` (the top mesh-scale modes; its mass joins the rigid part).
_WALL_RTOL = 1e-3


@dataclass(frozen=True, eq=False)
class SectionFEModel:
    """The condensed P1 model of one liquid section (built by :func:`solve_section`).

    Parameters
    ----------
    axisymmetric : bool
        True for the first harmonic of a container of revolution, False for a prismatic section.
    mesh : SectionMesh
        The mesh of the liquid section.
    width_m : float
        B in the masses: π for a container of revolution, the trough length ℓ otherwise (m).
    density_kg_per_m3, gravity_m_per_s2 : float
        ρ, kg/m³, and g, m/s².
    liquid_mass_kg : float
        ρ V of the meshed section, kg.
    surface_dofs : (m,) ndarray
        Mesh node of each surface degree of freedom, ascending in the first coordinate.
    mass, stiffness : (m, m) ndarrays
        M and the condensed K_c on the surface degrees of freedom.
    load : (m,) ndarray
        b_c, per unit container acceleration.
    impulsive_mass_kg : float
        (B/ρ) f_iᵀ K_ii⁻¹ f_i, kg.
    omega2 : (m,) ndarray
        Eigenvalues ω², rad²/s², ascending (for a prismatic section ``omega2[0]`` is the zero mode).
    vectors : (m, m) ndarray
        M-orthonormal eigenvectors, one per column.
    interior_nodes : (k,) ndarray
        Mesh nodes condensed out (the axis nodes, where P = 0, are neither these nor surface nodes).
    complete : bool
        Whether every sloshing mode was solved (False: the lowest few only).
    _interior : tuple
        Private: the LU of the reordered K_ii, its order and K_is, to recover interior values.
    """

    axisymmetric: bool
    mesh: SectionMesh
    width_m: float
    density_kg_per_m3: float
    gravity_m_per_s2: float
    liquid_mass_kg: float
    surface_dofs: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    load: np.ndarray
    impulsive_mass_kg: float
    omega2: np.ndarray
    vectors: np.ndarray
    interior_nodes: np.ndarray
    complete: bool
    _interior: tuple = field(repr=False)

    def nodal_shapes(self) -> np.ndarray:
        """P (or p) at every mesh node of each sloshing mode, (N, n) columns, M-normalized on the surface.

        Returns
        -------
        (N, n) ndarray
            Zero on the axis of a container of revolution.
        """
        _, phi = self._sloshing()
        out = np.zeros((self.mesh.points.shape[0], phi.shape[1]))
        out[self.surface_dofs] = phi
        factor, perm, k_is = self._interior
        rhs = np.asfortranarray((k_is @ phi)[perm])
        inner = np.empty_like(rhs)
        inner[perm] = factor.solve(rhs)
        out[self.interior_nodes] = -inner  # p_i = −K_ii⁻¹ K_is p_s for a free field
        return out

    @property
    def surface_coordinate_m(self) -> np.ndarray:
        """r (revolution) or y (prismatic) of each surface degree of freedom, m."""
        return self.mesh.points[self.surface_dofs, 0]

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Sloshing frequencies, Hz, ascending (a prismatic section's zero mode excluded)."""
        w2 = self.omega2 if self.axisymmetric else self.omega2[1:]
        return np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi)

    def _sloshing(self) -> tuple[np.ndarray, np.ndarray]:
        if self.axisymmetric:
            return self.omega2, self.vectors
        return self.omega2[1:], self.vectors[:, 1:]

    def _diameter(self, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x along the motion from the rear wall, shapes normalized there, rear-wall values)."""
        r = self.surface_coordinate_m
        if not self.axisymmetric:
            return r - r[0], (phi / phi[0]).T, phi[0]
        rs = r[-1]
        wall = -phi[-1]  # P cos θ at θ = π
        rear = (phi[::-1] / phi[-1]).T  # r from R_s down (x = R_s − r), value P/P(R_s)
        front = -(phi / phi[-1]).T  # θ = 0: −P/P(R_s)
        x = np.concatenate([rs - r[::-1], [rs], rs + r])
        centre = np.zeros((phi.shape[1], 1))
        return x, np.hstack([rear, centre, front]), wall

    def modes(self, damping_ratios=0.0, *, model: str | None = None) -> SloshModes:
        """The sloshing modes as a `SloshModes` (unexcited modes flagged Γ = 0).

        The top mesh-scale modes whose rear-wall value is below 1e-3 of their largest are left
        out (their sloshing masses join the impulsive mass): the wall-normalized shapes of the
        `SloshModes` cannot hold them.

        Parameters
        ----------
        damping_ratios : float or (n,) array
            Modal damping ratio(s), each in [0, 1): one, or one per mode of :attr:`frequencies_hz`.
        model : str, optional
            Model name; default ``"fe-axisymmetric"`` or ``"fe-prismatic"``.

        Returns
        -------
        SloshModes
            ``length_m`` is the free-surface diameter or width, ``fill_m`` the section's depth.

        Raises
        ------
        SloshshaperError
            If the damping has the wrong length or is out of [0, 1).
        """
        rho_g = self.density_kg_per_m3 * self.gravity_m_per_s2
        w2, phi = self._sloshing()
        try:
            zeta = np.broadcast_to(np.asarray(damping_ratios, dtype=float), w2.shape).copy()
        except ValueError:
            raise SloshshaperError(
                f"damping_ratios must be one number or {w2.size} (one per mode), got {damping_ratios!r}"
            ) from None
        x, shapes, wall = self._diameter(phi)
        beta = phi.T @ self.load
        gam = wall * beta / rho_g
        masses = (self.width_m / self.density_kg_per_m3) * beta**2 / w2
        # mesh-scale modes with (almost) no elevation at the wall cannot be normalized there
        keep = np.abs(wall) >= _WALL_RTOL * np.abs(phi).max(axis=0)
        # every first-harmonic mode is excited; a symmetric section's symmetric modes are not
        unexcited = (masses <= _EXCITED_MASS_RTOL * self.liquid_mass_kg) & (not self.axisymmetric)
        imp = self.impulsive_mass_kg + float(masses[unexcited | ~keep].sum())
        gam[unexcited] = 0.0
        masses[unexcited] = 0.0
        gam, masses, w2, zeta, shapes = gam[keep], masses[keep], w2[keep], zeta[keep], shapes[keep]
        liq = self.liquid_mass_kg
        if not self.complete or abs(imp + masses.sum() - liq) <= 1e-6 * liq:
            imp = liq - float(masses.sum())  # exact in exact arithmetic when complete (module docstring)
        f = np.sqrt(w2) / (2.0 * np.pi)
        pts = self.mesh.points
        return SloshModes(
            model=model or ("fe-axisymmetric" if self.axisymmetric else "fe-prismatic"),
            frequencies_hz=f,
            damping_ratios=zeta,
            wall_participation=gam,
            sloshing_masses_kg=masses,
            impulsive_mass_kg=imp,
            liquid_mass_kg=liq,
            surface_x_m=x,
            shapes=shapes,
            length_m=float(x[-1]),
            fill_m=float(self.mesh.level_m - pts[:, 1].min()),
            gravity_m_per_s2=self.gravity_m_per_s2,
        )


def assemble_section(mesh: SectionMesh, axisymmetric: bool, density: float):
    """Sparse K and the load f (per unit acceleration) on every node, with scikit-fem (P1).

    Parameters
    ----------
    mesh : SectionMesh
        The section mesh (r, z) or (y, z).
    axisymmetric : bool
        First-harmonic weak form with the r weight and the 1/r² term, or the plane Laplacian.
    density : float
        ρ, kg/m³.

    Returns
    -------
    K : scipy.sparse.csr_matrix
        Stiffness on all nodes.
    f : ndarray
        Load on all nodes, kg/m² (plane) or kg/m (revolution, per radian-weighted π).
    """
    from skfem import Basis, BilinearForm, ElementTriP1, LinearForm, MeshTri, asm
    from skfem.helpers import dot, grad

    m = MeshTri(
        np.ascontiguousarray(mesh.points.T),
        np.ascontiguousarray(mesh.triangles.T),
        sort_t=False,
        validate=False,
    )
    basis = Basis(m, ElementTriP1(), intorder=4 if axisymmetric else 2)

    if axisymmetric:

        @BilinearForm
        def stiffness(u, v, w):
            r = w.x[0]
            return dot(grad(u), grad(v)) * r + u * v / r

        @LinearForm
        def load(v, w):
            return -density * (v + w.x[0] * grad(v)[0])
    else:

        @BilinearForm
        def stiffness(u, v, w):
            return dot(grad(u), grad(v))

        @LinearForm
        def load(v, w):
            return -density * grad(v)[0]

    return asm(stiffness, basis).tocsr(), asm(load, basis)


def _surface_mass(r: np.ndarray, gravity: float, axisymmetric: bool) -> np.ndarray:
    """(1/g)∫ N Nᵀ (r) da along the surface nodes ``r`` (ascending), consistent, exact."""
    n = r.size
    m = np.zeros((n, n))
    a, b = r[:-1], r[1:]
    L = b - a
    idx = np.arange(n - 1)
    if axisymmetric:
        m[idx, idx] += L * (3 * a + b) / 12
        m[idx + 1, idx + 1] += L * (a + 3 * b) / 12
        off = L * (a + b) / 12
    else:
        m[idx, idx] += L / 3
        m[idx + 1, idx + 1] += L / 3
        off = L / 6
    m[idx, idx + 1] += off
    m[idx + 1, idx] += off
    return m / gravity


def _condense(k_ii, k_is, f_i: np.ndarray):
    """LU of K_ii; return (factor, order, K_si K_ii⁻¹ K_is, K_ii⁻¹ f_i), with no m right-hand sides.

    Only the interior nodes R next to the surface couple to it (rows of K_is). Ordered last
    (after a reverse Cuthill–McKee order of the others) and factored without pivoting (K_ii is
    SPD), the trailing blocks of the factors give the Schur complement of K_ii on R,
    L₂₂U₂₂ = ((K_ii⁻¹)_RR)⁻¹, so K_si K_ii⁻¹ K_is = C_Rᵀ (L₂₂U₂₂)⁻¹ C_R (as liquid.fe does).
    """
    import scipy.sparse.linalg as spla
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    n = k_ii.shape[0]
    rows = np.unique(k_is.tocoo().row)
    others = np.setdiff1d(np.arange(n), rows)
    sub = k_ii[others][:, others].tocsr()
    perm = np.concatenate([others[reverse_cuthill_mckee(sub, symmetric_mode=True)], rows])
    a = k_ii[perm][:, perm].tocsc()
    lu = spla.splu(a, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    ident = np.arange(n)
    c = k_is[rows].toarray()
    if np.array_equal(lu.perm_r, ident) and np.array_equal(lu.perm_c, ident):
        k = n - rows.size
        l22 = lu.L[k:, k:].toarray()
        u22 = lu.U[k:, k:].toarray()
        schur = c.T @ np.linalg.solve(l22 @ u22, c)  # small and dense (numpy: quicker than trsm here)
    else:  # SuperLU pivoted after all: the plain solves
        full = np.zeros((n, c.shape[1]), order="F")
        full[n - rows.size :] = c
        schur = full.T @ lu.solve(full)
    y = np.empty(n)
    y[perm] = lu.solve(f_i[perm])
    return lu, perm, schur, y


def solve_section(
    mesh: SectionMesh,
    *,
    axisymmetric: bool,
    width_m: float,
    liquid_mass_kg: float,
    density: float = 1000.0,
    gravity: float = GRAVITY,
    mode_count: int | None = None,
) -> SectionFEModel:
    """Assemble, condense on the free surface and solve (module docstring).

    Parameters
    ----------
    mesh : SectionMesh
        The liquid section's mesh.
    axisymmetric : bool
        Container of revolution (first harmonic) or prismatic section.
    width_m : float
        B: π for revolution, the trough length (m) otherwise.
    liquid_mass_kg : float
        ρV of the section, kg (for the mass balance).
    density, gravity : float
        kg/m³ and m/s².
    mode_count : int, optional
        Solve only the lowest this many sloshing modes (e.g. for a fill curve); default all.

    Returns
    -------
    SectionFEModel
        The solved model.

    Raises
    ------
    SloshshaperError
        If the condensation fails (a degenerate mesh).
    """
    import scipy.linalg as sla

    rho = check_positive("density", density, "kg/m^3")
    g = check_positive("gravity", gravity, "m/s^2")
    K, f = assemble_section(mesh, axisymmetric, rho)
    pts = mesh.points
    surf = mesh.surface_nodes
    free = np.ones(pts.shape[0], dtype=bool)
    if axisymmetric:
        free &= pts[:, 0] > 0.0  # P = 0 on the axis
        surf = surf[pts[surf, 0] > 0.0]
    free[surf] = False
    inner = np.flatnonzero(free)
    k_ii = K[inner][:, inner].tocsc()
    k_is = K[inner][:, surf].tocsr()
    try:
        factor, perm, schur, y_i = _condense(k_ii, k_is, f[inner])
    except RuntimeError as exc:
        raise SloshshaperError(f"FE condensation failed on a mesh of {pts.shape[0]} nodes ({exc})") from None
    k_c = K[surf][:, surf].toarray() - schur
    k_c = 0.5 * (k_c + k_c.T)
    b_c = f[surf] - k_is.T @ y_i
    m_imp = (width_m / rho) * float(f[inner] @ y_i)
    M = _surface_mass(pts[surf, 0], g, axisymmetric)
    subset = None
    if mode_count is not None:
        last = min(int(mode_count) + (0 if axisymmetric else 1), surf.size) - 1
        subset = [0, last]
    w2, vecs = sla.eigh(k_c, M, subset_by_index=subset)
    if not axisymmetric:
        w2[0] = 0.0  # the uniform-pressure (volume) mode
    for arr in (surf, M, k_c, b_c, w2, vecs, inner):
        arr.setflags(write=False)
    return SectionFEModel(
        axisymmetric=axisymmetric,
        mesh=mesh,
        width_m=float(width_m),
        density_kg_per_m3=rho,
        gravity_m_per_s2=g,
        liquid_mass_kg=float(liquid_mass_kg),
        surface_dofs=surf,
        mass=M,
        stiffness=k_c,
        load=b_c,
        impulsive_mass_kg=m_imp,
        omega2=w2,
        vectors=vecs,
        interior_nodes=inner,
        complete=mode_count is None,
        _interior=(factor, perm, k_is),
    )
