"""A symmetric block tridiagonal matrix made dense, the oracle of the FE tests' numpy solves."""

from __future__ import annotations

import numpy as np


def dense_blocks(diag: np.ndarray, sub: np.ndarray) -> np.ndarray:
    """The dense matrix of diagonal blocks ``diag[j]`` and below-diagonal blocks ``sub[j]`` (j ≥ 1)."""
    nl, m, _ = diag.shape
    a = np.zeros((nl * m, nl * m))
    for j in range(nl):
        a[j * m:(j + 1) * m, j * m:(j + 1) * m] = diag[j]
        if j:
            a[j * m:(j + 1) * m, (j - 1) * m:j * m] = sub[j]
            a[(j - 1) * m:j * m, j * m:(j + 1) * m] = sub[j].T
    return a
