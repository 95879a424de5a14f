"""Block Cholesky of the FE model's interior matrix K_ii, layer by layer, in numpy.

On the structured ``nx × ny`` mesh of :mod:`sloshshaper.liquid.fe` the interior nodes come layer
by layer (ny layers of m = nx + 1 nodes, bottom first), so K_ii is block tridiagonal with m × m
blocks: A_jj (a layer with itself) and A_{j+1,j} (a layer with the one above). Its Cholesky
factor K_ii = L Lᵀ is block bidiagonal (the block form of LAPACK's banded ``pbtrf``):

    L_jj L_jjᵀ = A_jj − B_j B_jᵀ,   B_j = A_{j,j−1} L_{j−1,j−1}⁻ᵀ   (B_0 = 0),

and K_ii x = r is solved by one forward sweep (z_j = L_jj⁻¹ (r_j − B_j z_{j−1})) and one back
sweep (x_j = L_jj⁻ᵀ (z_j − B_{j+1}ᵀ x_{j+1})). The trailing block L_{ny−1,ny−1} is the Cholesky
factor of the Schur complement of K_ii on its last layer, which the condensation uses.

numpy only (its own LAPACK): no scipy import for an FE model, ~0.17 s of the start of every
command that builds one (issue 18). The work is ny·O(m³): 20 × 20 in about a millisecond,
400 × 100 in about 4 s (the limit of :data:`~sloshshaper.liquid.fe.MAX_MESH_NX`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["block_cholesky", "block_solve"]


def block_cholesky(blocks_diag: np.ndarray, blocks_sub: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The block Cholesky factor of a symmetric positive definite block tridiagonal matrix.

    Parameters
    ----------
    blocks_diag : (nl, m, m) ndarray
        A_jj, the diagonal blocks.
    blocks_sub : (nl, m, m) ndarray
        A_{j,j−1}, the blocks below the diagonal (``blocks_sub[0]`` is not read).

    Returns
    -------
    diag, sub : (nl, m, m) ndarray
        L_jj (lower triangular) and B_j = L_{j,j−1} (``sub[0]`` zero).

    Raises
    ------
    numpy.linalg.LinAlgError
        If the matrix is not positive definite (to rounding).

    Examples
    --------
    >>> a = np.array([[[4.0]], [[5.0]]]); b = np.array([[[0.0]], [[2.0]]])
    >>> d, s = block_cholesky(a, b)
    >>> float(d[0, 0, 0]), float(s[1, 0, 0]), float(d[1, 0, 0])
    (2.0, 1.0, 2.0)
    """
    nl, m, _ = blocks_diag.shape
    diag = np.zeros((nl, m, m))
    sub = np.zeros((nl, m, m))
    for j in range(nl):
        d = blocks_diag[j].copy()
        if j > 0:
            # B_j = A_{j,j-1} L_{j-1}^-T, i.e. L_{j-1} B_jᵀ = A_{j,j-1}ᵀ
            sub[j] = np.linalg.solve(diag[j - 1], blocks_sub[j].T).T
            d -= sub[j] @ sub[j].T
        diag[j] = np.linalg.cholesky(0.5 * (d + d.T))
    return diag, sub


def block_solve(factor: tuple[np.ndarray, np.ndarray], rhs: np.ndarray) -> np.ndarray:
    """x with K_ii x = rhs, from :func:`block_cholesky`'s factor.

    Parameters
    ----------
    factor : (diag, sub)
        The factor.
    rhs : (nl·m,) or (nl·m, k) ndarray
        Right-hand side(s), layer by layer.

    Returns
    -------
    ndarray
        The solution, the shape of ``rhs``.
    """
    diag, sub = factor
    nl, m, _ = diag.shape
    r = np.asarray(rhs, dtype=np.float64).reshape(nl, m, -1)
    z = np.empty_like(r)
    for j in range(nl):
        t = r[j] - sub[j] @ z[j - 1] if j > 0 else r[j]
        z[j] = np.linalg.solve(diag[j], t)
    x = np.empty_like(r)
    for j in range(nl - 1, -1, -1):
        t = z[j] - sub[j + 1].T @ x[j + 1] if j < nl - 1 else z[j]
        x[j] = np.linalg.solve(diag[j].T, t)
    return x.reshape(np.shape(rhs))
