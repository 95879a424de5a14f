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
statically, never with a dense inverse: by separation of variables (the structured mesh's K is
a Kronecker sum; :mod:`~sloshshaper.liquid.fe_separable`, the default), or, as a check, by one
Cholesky factorization of the assembled K_ii (SPD and block tridiagonal in the layer-by-layer
node order: :mod:`~sloshshaper.liquid.fe_blocks`):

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

from functools import lru_cache

import numpy as np

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper.liquid.analytic import GRAVITY
from sloshshaper.liquid.fe_model import FEModel
from sloshshaper.liquid.fe_rounding import ZERO_MODE_RTOL, ill_conditioned, rounding_rtol
from sloshshaper.liquid.modes import MAX_DAMPING_RATIO, SloshModes

__all__ = [
    "MAX_DAMPING_RATIO", "MAX_MESH_ELEMENTS", "MAX_MESH_NX", "FEModel", "build_fe_model", "cached_fe_model",
    "fe_modes", "parse_mesh",
]

#: Mesh size limits (a resource limit, checked before assembly): the block Cholesky factor of
#: K_ii keeps 2·(nx + 1)²·ny entries, so memory grows like nx²·ny (400x100, the largest allowed
#: shape at the nx limit: 0.26 GB, ~4 s). 200x80 already converges the first modes to < 1e-4
#: (tests/test_liquid_fe.py).
MAX_MESH_ELEMENTS = 40_000
MAX_MESH_NX = 400


def parse_mesh(mesh: str | tuple[int, int] | list[int]) -> tuple[int, int]:
    """Return ``(nx, ny)`` from ``"20x20"`` or a pair; both must be whole numbers >= 2.

    At most :data:`MAX_MESH_NX` elements along the length and :data:`MAX_MESH_ELEMENTS`
    elements in all (memory and time of the factorization; see there).

    Parameters
    ----------
    mesh : str or (int, int)
        ``"NXxNY"`` (``×`` accepted) or a pair ``(nx, ny)`` of elements along the length and depth.

    Returns
    -------
    (int, int)
        ``(nx, ny)``.

    Raises
    ------
    SloshshaperError
        If ``mesh`` is not of that form, a size is not a whole number >= 2, ``nx`` exceeds
        :data:`MAX_MESH_NX` or ``nx·ny`` exceeds :data:`MAX_MESH_ELEMENTS`.

    Examples
    --------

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


def _assemble(length: float, fill: float, nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """K on nodes ``j*(nx+1) + i`` (j = 0 bottom … ny surface) as its layer blocks.

    Nodes j·m … j·m + m − 1 form layer j (m = nx + 1); a Q4 element couples only two adjacent
    layers, so K is block tridiagonal and these are all of it: ``diag[j]`` = A_jj and
    ``sub[j]`` = A_{j,j−1} (``sub[0]`` zero), j = 0 … ny. Each element's 4 × 4 matrix is summed in
    vectorized (``bincount``); no sparse matrix is built (the FE model imports no scipy: ~0.17 s
    of every command that builds one, issue 18).
    """
    dx, dz = length / nx, fill / ny
    m, nl = nx + 1, ny + 1
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    base = (j * m + i).ravel()
    conn = np.stack([base, base + 1, base + nx + 2, base + nx + 1], axis=1)  # (ne, 4)
    ke = _q4_stiffness(dx, dz)
    rows = np.repeat(conn, 4, axis=1).ravel()
    cols = np.tile(conn, (1, 4)).ravel()
    vals = np.tile(ke.ravel(), conn.shape[0])
    layer_r, layer_c = rows // m, cols // m
    blocks = []
    for keep in (layer_r == layer_c, layer_r == layer_c + 1):  # within a layer; a layer with the one below
        flat = (layer_r[keep] * m + rows[keep] % m) * m + cols[keep] % m
        blocks.append(np.bincount(flat, weights=vals[keep], minlength=nl * m * m).reshape(nl, m, m))
    return blocks[0], blocks[1]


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


CONDENSATIONS = ("auto", "separable", "trailing", "solve")


def _condense(
    diag: np.ndarray, sub: np.ndarray, k_is: np.ndarray, f_i: np.ndarray, method: str
) -> tuple[np.ndarray, np.ndarray]:
    """Block Cholesky K_ii = L Lᵀ; return (K_si K_ii⁻¹ K_is, K_ii⁻¹ f_i).

    ``diag``/``sub`` are K_ii's layer blocks; ``k_is`` is the coupling of the last interior layer
    to the surface (the rest of K_is is zero). No dense inverse is formed.

    "trailing": K_ii⁻¹ K_is = L⁻ᵀ L⁻¹ [0; C] and L⁻¹ [0; C] = [0; L₂₂⁻¹ C] (L block lower
    triangular), so K_si K_ii⁻¹ K_is = Zᵀ Z with Z = L₂₂⁻¹ C, L₂₂ the factor's last diagonal block:
    one m × m triangular solve. "solve": K_ii⁻¹ K_is by the factor's sweeps on all m columns (the
    same matrix to rounding; a check of the first).
    """
    from sloshshaper.liquid.fe_blocks import block_cholesky, block_solve

    ni, m = f_i.size, k_is.shape[0]
    factor = block_cholesky(diag, sub)
    y_i = block_solve(factor, f_i)
    if method == "solve":
        rhs = np.zeros((ni, m))
        rhs[ni - m:] = k_is
        sol = block_solve(factor, rhs)
        return k_is.T @ sol[ni - m:], y_i
    z = np.linalg.solve(factor[0][-1], k_is)
    return z.T @ z, y_i


def _condensed_blocks(L: float, h: float, nx: int, ny: int, rho: float, method: str):
    """(K_c, b_c, f_iᵀ K_ii⁻¹ f_i) by the block Cholesky of the assembled K_ii ("trailing", "solve")."""
    dz = h / ny
    f = _wall_load(nx, ny, dz, rho)
    ni = ny * (nx + 1)  # interior nodes come first, the nx+1 surface nodes last
    diag, sub = _assemble(L, h, nx, ny)
    k_ss, k_is = diag[ny], sub[ny].T  # the surface layer, and the last interior layer's coupling to it
    f_i, f_s = f[:ni], f[ni:]
    try:
        schur, y_i = _condense(diag[:ny], sub[:ny], k_is, f_i, method)
    except np.linalg.LinAlgError:  # LAPACK potrf: "not positive definite" (rounding, extreme mesh)
        return None  # build_fe_model reports it, as it does outputs that are not finite
    return k_ss - schur, f_s - k_is.T @ y_i[ni - nx - 1:], float(f_i @ y_i)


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
        Elements along the length and along the depth (each >= 2). The block condensations
        ("trailing", "solve") lose precision on flat meshes (L·ny/h above ~6e5: 1 km at 0.1 mm; or
        10 m at 0.1 mm on 20x20) and refuse them, naming a mesh that works or, when L/h is above
        ~3e5, the analytic model; the separable one keeps the mass balance to ~1e-11 over the whole
        size range (1 km × 0.1 mm on 400x100, 0.1 mm × 1 km on 20x20).
    lumped : bool
        Lump the free-surface matrix (row sums) instead of the consistent one.
    density, gravity : float
        kg/m³ and m/s².
    condensation : {"auto", "separable", "trailing", "solve"}
        How the interior nodes are condensed out (all exact, the same K_c to rounding): "separable"
        (:mod:`~sloshshaper.liquid.fe_separable`: one tridiagonal sweep per x mode, 5x faster on
        20x20 and 21-47x on 200x80, and more accurate on long tanks) or the block Cholesky factor
        of the assembled K_ii, with K_si K_ii⁻¹ K_is from its trailing block ("trailing", one
        m × m solve) or by its sweeps on all m columns ("solve"), see :func:`_condense`; "auto" is
        "separable".

    Returns
    -------
    FEModel
        The solved model (its arrays read-only).

    Raises
    ------
    SloshshaperError
        If a size is outside :data:`~sloshshaper.liquid.tank.TANK_SIZE_RANGE_M`, ``density`` or
        ``gravity`` is not finite and > 0, the mesh is invalid (:func:`parse_mesh`), or the
        condensation fails or loses the zero mode (an extreme element aspect ratio).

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
    if condensation not in CONDENSATIONS:
        raise SloshshaperError(
            f"condensation must be one of {', '.join(CONDENSATIONS)}, got {condensation!r}"
        )
    dx, dz = L / nx, h / ny
    if condensation in ("auto", "separable"):
        from sloshshaper.liquid.fe_separable import condense

        solved = condense(L, h, nx, ny, rho)
    else:
        solved = _condensed_blocks(L, h, nx, ny, rho, condensation)
    if solved is None or not all(np.all(np.isfinite(a)) for a in solved):
        raise SloshshaperError(
            f"FE condensation failed for length {L:.6g} m, fill {h:.6g} m, mesh {nx}x{ny}; "
            f"the element aspect ratio {max(dx / dz, dz / dx):.3g} is too extreme"
        )
    k_c, b_c, quad = solved
    k_c = 0.5 * (k_c + k_c.T)
    m_imp = (B / rho) * quad
    M = _surface_mass(nx, dx, g, lumped)
    # K_c φ = ω² M φ by M = Lₘ Lₘᵀ: the symmetric Lₘ⁻¹ K_c Lₘ⁻ᵀ = U diag(ω²) Uᵀ, φ = Lₘ⁻ᵀ U (M-orthonormal)
    lm_inv = np.linalg.inv(np.linalg.cholesky(M))
    c = lm_inv @ k_c @ lm_inv.T
    w2, u = np.linalg.eigh(0.5 * (c + c.T))
    vecs = lm_inv.T @ u
    if abs(w2[0]) > rounding_rtol(ZERO_MODE_RTOL, L, h, ny) * abs(w2[1]):
        raise ill_conditioned(
            f"the FE model's zero (volume) mode is lost to rounding (ω0² = {w2[0]:.3g}, ω1² = {w2[1]:.3g})",
            L, h, nx, ny,
        )
    w2[0] = 0.0
    surface_x = np.linspace(0.0, L, nx + 1)
    for arr in (surface_x, M, k_c, b_c, w2, vecs):
        arr.setflags(write=False)  # models are shared through the cache
    return FEModel(
        length_m=L, width_m=B, fill_m=h, density_kg_per_m3=rho, gravity_m_per_s2=g, nx=nx, ny=ny,
        lumped=bool(lumped), surface_x_m=surface_x, mass=M, stiffness=k_c, load=b_c,
        impulsive_mass_kg=m_imp, omega2=w2,
        vectors=vecs,
    )


@lru_cache(maxsize=4)
def _cached_model(
    L: float, B: float, h: float, nx: int, ny: int, lumped: bool, rho: float, g: float
) -> FEModel:
    return build_fe_model(L, B, h, (nx, ny), lumped=lumped, density=rho, gravity=g)  # separable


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

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    mesh : (nx, ny) or "NXxNY"
        Elements along the length and along the depth (see :func:`parse_mesh`).
    lumped : bool
        Lump the free-surface matrix.
    density : float
        Liquid density, kg/m³.
    gravity : float
        Gravitational acceleration, m/s².
    zeta_k_s : float or None
        Stiffness-proportional damping constant ζ_K, s; None with no ``damping_ratio``: undamped.
    damping_ratio : float or (nx,) array, optional
        Modal damping ratio(s); overrides ``zeta_k_s``.

    Returns
    -------
    SloshModes
        All ``nx`` modes, ``model="fe"``.

    Raises
    ------
    SloshshaperError
        If a size, ``density`` or ``gravity`` is not finite and > 0, the mesh is invalid, the
        FE solve fails (see :func:`build_fe_model`), or the damping is out of [0, 1).

    Examples
    --------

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
    """:func:`build_fe_model` through a small cache (the last 4 models), e.g. to plot after a query.

    Parameters
    ----------
    length : float
        Inside tank length along the motion, m.
    width : float
        Inside tank width across the motion, m.
    fill : float
        Liquid depth, m.
    mesh : (nx, ny) or "NXxNY"
        Elements along the length and along the depth (see :func:`parse_mesh`).
    lumped : bool
        Lump the free-surface matrix.
    density : float
        Liquid density, kg/m³.
    gravity : float
        Gravitational acceleration, m/s².

    Returns
    -------
    FEModel
        Shared with other callers: treat it as read-only.

    Raises
    ------
    SloshshaperError
        As :func:`build_fe_model`.
    """
    nx, ny = parse_mesh(mesh)
    return _cached_model(
        check_positive("length", length, "m"), check_positive("width", width, "m"),
        check_positive("fill", fill, "m"), nx, ny, bool(lumped),
        check_positive("density", density, "kg/m^3"), check_positive("gravity", gravity, "m/s^2"),
    )
