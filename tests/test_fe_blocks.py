"""The FE model's block Cholesky (liquid/fe_blocks.py) against numpy's dense factorization and solve.

Oracle: the same block tridiagonal matrix assembled dense, ``np.linalg.cholesky`` and
``np.linalg.solve``; random SPD matrices (diagonally dominant blocks) of random layer counts and sizes.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from _dense import dense_blocks as _dense
from sloshshaper.liquid.fe_blocks import block_cholesky, block_solve


@given(st.integers(1, 7), st.integers(1, 9), st.integers(1, 4), st.integers(0, 2**32 - 1))
@settings(max_examples=60, deadline=None)
def test_factor_and_solve_match_the_dense_ones(nl, m, k, seed):
    rng = np.random.default_rng(seed)
    sub = rng.normal(size=(nl, m, m))
    diag = rng.normal(size=(nl, m, m))
    diag = diag @ np.transpose(diag, (0, 2, 1)) + 4.0 * m * np.eye(m)  # SPD and dominant: the whole is SPD
    a = _dense(diag, sub)
    d, s = block_cholesky(diag, sub)
    low = _dense(d, np.zeros_like(s))
    for j in range(1, nl):
        low[j * m:(j + 1) * m, (j - 1) * m:j * m] = s[j]
    low = np.tril(low)  # the factor is block lower bidiagonal; its diagonal blocks lower triangular
    np.testing.assert_allclose(low, np.linalg.cholesky(a), rtol=1e-10, atol=1e-10)
    rhs = rng.normal(size=(nl * m, k))
    np.testing.assert_allclose(block_solve((d, s), rhs), np.linalg.solve(a, rhs), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(block_solve((d, s), rhs[:, 0]), np.linalg.solve(a, rhs[:, 0]), rtol=1e-9,
                               atol=1e-12)


def test_a_matrix_that_is_not_positive_definite_is_refused():
    diag = np.array([[[1.0]], [[1.0]]])
    sub = np.array([[[0.0]], [[2.0]]])  # [[1, 2], [2, 1]]: eigenvalues 3 and -1
    with pytest.raises(np.linalg.LinAlgError):
        block_cholesky(diag, sub)
