r"""The rectangular tank's Q4 model condensed by separation of variables: exact, and faster.

On the structured ``nx × ny`` mesh of :mod:`sloshshaper.liquid.fe` the bilinear shape functions
are products N(x, z) = X_i(x) Z_j(z) of linear ones, so the Q4 stiffness is a Kronecker sum of
one-dimensional matrices (node order ``j*(nx+1) + i``, z outer):

    K = K_z ⊗ M_x + M_z ⊗ K_x,   K_x = ∫X'X'ᵀ dx, M_x = ∫X Xᵀ dx (likewise in z),

and the wall load is f = ρ w_z ⊗ (e_0 − e_nx), w_z = ∫Z dz (the trapezoid weights). The
generalized eigenvectors of the x problem, K_x V = M_x V Λ with Vᵀ M_x V = I, turn K into
independent tridiagonal z problems, one per x mode k:

    (I ⊗ V)ᵀ K (I ⊗ V) = ⊕_k T_k,   T_k = λ_k M_z + K_z   ((ny+1) × (ny+1), tridiagonal).

The interior nodes are the z nodes below the surface in every T_k, so the condensation is a
scalar per mode: with T_k's interior block factored as L D Lᵀ (one forward sweep over the
``ny`` layers, vectorized over the modes),

    s_k = T_k[ny, ny] − T_k[ny, ny−1]² / D_k[ny−1],
    K_c = W diag(s) Wᵀ,   b_c = W b,   b_k = ρ d_k (w_ny − T_k[ny−1, ny] (T_k,ii⁻¹ w_i)[ny−1]),
    f_iᵀ K_ii⁻¹ f_i = ρ² Σ_k d_k² w_iᵀ T_k,ii⁻¹ w_i,   W = M_x V = V⁻ᵀ,   d = Vᵀ(e_0 − e_nx).

These are the same K_c, b_c and impulsive mass as the block Cholesky condensation of
:mod:`~sloshshaper.liquid.fe_blocks` (``tests/test_liquid_fe.py`` checks them against each
other to 1e-11; they differ by ~1e-14), from one (nx+1)-point eigenproblem per tank length (in
closed form, cached: every fill of a robustness sweep shares it) and O(nx·ny) work per fill: 22
fresh fills of the thesis tank on 20 × 20 in 6-9 ms instead of 34-45 ms, 200 × 80 21-47x faster
(``bench/fe.py``; issue 18: the robustness sweep of every ``design`` and report). It is
also more accurate on long tanks: the null vector of K_c (a uniform pressure) is kept to ~3e-15
of ‖K_c‖ where the block factorization keeps ~6e-8 (1 km tank, 4 cm fill, 20 × 20).
"""

from functools import lru_cache

import numpy as np

__all__ = ["condense", "interior_pressure", "x_modes"]


def _line_mass(n: int, d: float) -> tuple[np.ndarray, np.ndarray]:
    """∫NNᵀ of ``n`` linear elements of size ``d``: its diagonal (n + 1) and off-diagonal (n)."""
    diag = np.full(n + 1, 4.0 * d / 6.0)
    diag[[0, -1]] = 2.0 * d / 6.0
    return diag, np.full(n, d / 6.0)


@lru_cache(maxsize=16)
def x_modes(length: float, nx: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The x problem's generalized eigen-solution in closed form, shared by every fill (cached).

    K_x v = λ M_x v on ``nx`` linear elements with free ends is solved exactly by
    v_i = cos(kπ i/nx): λ_k = (12/dx²) sin²(θ/2)/(2 + cos θ), θ = kπ/nx (the interior rows and
    both end rows give the same λ). So λ_0 = 0 and the uniform v_0 are exact, and with them the
    zero (volume) mode of the condensed model.

    Parameters
    ----------
    length : float
        Tank length, m.
    nx : int
        Elements along it.

    Returns
    -------
    lam, V, W : ndarray
        λ (nx+1,) ascending, 1/m²; V (columns Mₓ-orthonormal); W = Mₓ V = V⁻ᵀ. Read-only.
    """
    dx = length / nx
    k = np.arange(nx + 1)
    theta = np.pi * k / nx
    lam = (12.0 / dx**2) * np.sin(theta / 2.0) ** 2 / (2.0 + np.cos(theta))
    v = np.cos(np.pi * (np.outer(k, k) % (2 * nx)) / nx)  # rows: nodes i, columns: modes k
    md, mo = _line_mass(nx, dx)
    mv = md[:, None] * v  # M_x v, tridiagonal
    mv[:-1] += mo[:, None] * v[1:]
    mv[1:] += mo[:, None] * v[:-1]
    norm = np.sqrt(np.einsum("ik,ik->k", v, mv))
    v, w = v / norm, mv / norm
    for arr in (lam, v, w):
        arr.setflags(write=False)
    return lam, v, w


def _z_problems(length: float, fill: float, nx: int, ny: int):
    """V, W; T_k,ii = L D Lᵀ's pivots (ny, nk) and multipliers (ny, nk), T_k's off-diagonals
    (ny, nk), its Schur complement s (nk,) on the surface node, and the z load weights (ny+1,).

    T_k = K_z + λ_k M_z. K_z alone (a free bottom) has every pivot 1/dz and a zero Schur
    complement, so for a mode long beside the depth (λ dz² small: a long tank, a shallow fill)
    the pivots d_j = 1/dz + e_j and s are small corrections, which ``a − b²/d`` would lose to
    cancellation (relative error ~eps·(L·ny/h)², as in the block factorization). They are carried
    as the excess e instead, where each term is positive while λ dz² < 12:

        e_0 = λ μ_0,   e_j = λ μ_j + (e_{j−1} + λν(2 − λν dz))/(1 + e_{j−1} dz),   s likewise,

    μ_j the M_z diagonal (dz/3 at the ends, 2dz/3 inside), ν = dz/6 its off-diagonal.
    """
    lam, v, w = x_modes(length, nx)
    dz = fill / ny
    mu, off_m = _line_mass(ny, dz)
    nu = off_m[0]
    cross = lam * nu * (2.0 - lam * nu * dz)
    excess = np.empty((ny, lam.size))
    excess[0] = lam * mu[0]
    for j in range(1, ny):
        excess[j] = lam * mu[j] + (excess[j - 1] + cross) / (1.0 + excess[j - 1] * dz)
    schur = lam * mu[ny] + (excess[ny - 1] + cross) / (1.0 + excess[ny - 1] * dz)
    off = lam * nu - 1.0 / dz  # T_k[j, j+1], the same for every j
    piv = 1.0 / dz + excess
    mult = np.zeros((ny, lam.size))
    mult[1:] = off / piv[:-1]
    weights = np.full(ny + 1, dz)
    weights[[0, -1]] = dz / 2.0
    return v, w, piv, mult, off, schur, weights


def condense(length: float, fill: float, nx: int, ny: int, density: float):
    """K_c, b_c and f_iᵀ K_ii⁻¹ f_i of the Q4 model (module docstring), or None if a pivot is not > 0.

    Parameters
    ----------
    length, fill : float
        Tank length and liquid depth, m.
    nx, ny : int
        The mesh.
    density : float
        ρ, kg/m³.

    Returns
    -------
    (k_c, b_c, quad) or None
        The condensed stiffness (nx+1, nx+1), load (nx+1,) and the impulsive quadratic form; None
        when a pivot or the Schur complement is not finite and positive (an extreme element aspect
        ratio), which the caller reports.
    """
    v, w, piv, mult, off, s, weights = _z_problems(length, fill, nx, ny)
    if not (np.all(np.isfinite(piv)) and np.all(piv > 0.0) and np.all(np.isfinite(s)) and np.all(s >= 0.0)):
        return None
    z = np.empty_like(piv)  # L⁻¹ w_i per mode
    z[0] = weights[0]
    for j in range(1, ny):
        z[j] = weights[j] - mult[j] * z[j - 1]
    quad = (z * z / piv).sum(axis=0)  # w_iᵀ T_k,ii⁻¹ w_i
    last = z[ny - 1] / piv[ny - 1]  # (T_k,ii⁻¹ w_i)[ny-1]: the back sweep's first value
    d = v[0] - v[nx]
    k_c = (w * s) @ w.T
    b_c = w @ (density * d * (weights[ny] - off * last))
    return k_c, b_c, float(density * density * (d * d * quad).sum())


def interior_pressure(length: float, fill: float, nx: int, ny: int, density: float,
                      surface_pressure: np.ndarray, accel: float) -> np.ndarray:
    """p_i = K_ii⁻¹ (f_i ẍ − K_is p_s), layer by layer (bottom first), by the same separation.

    Parameters
    ----------
    length, fill, nx, ny, density
        As :func:`condense`.
    surface_pressure : (nx+1,) ndarray
        p_s, Pa.
    accel : float
        ẍ, m/s².

    Returns
    -------
    (ny·(nx+1),) ndarray
        The interior nodal pressures, Pa, in node order.
    """
    v, w, piv, mult, off, _, weights = _z_problems(length, fill, nx, ny)
    rhs = np.outer(weights[:ny], density * accel * (v[0] - v[nx]))  # (I ⊗ V)ᵀ f_i ẍ
    rhs[ny - 1] -= off * (w.T @ surface_pressure)  # − T_is q_s, q_s = V⁻¹ p_s = Wᵀ p_s
    for j in range(1, ny):
        rhs[j] -= mult[j] * rhs[j - 1]
    y = np.empty_like(rhs)
    y[ny - 1] = rhs[ny - 1] / piv[ny - 1]
    for j in range(ny - 2, -1, -1):
        y[j] = (rhs[j] - off * y[j + 1]) / piv[j]
    return (y @ v.T).ravel()  # back to nodes: p(layer j) = V y_j
