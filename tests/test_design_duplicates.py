"""The GA's and NSGA-II's duplicate elimination (design.drivers) decides as pymoo's default does.

pymoo's ``DefaultDuplicateElimination`` (epsilon 1e-16) computes its distances with scipy's
``cdist``; the drivers compute them with numpy (scipy.spatial's import was ~0.12 s of a GA
command's start). Oracle: pymoo's own class, on populations with exact and near duplicates.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from pymoo.core.duplicate import DefaultDuplicateElimination
from pymoo.core.population import Population

from sloshshaper.design.drivers import _duplicates


@given(st.integers(2, 40), st.integers(1, 6), st.integers(0, 2**32 - 1), st.floats(0.0, 1.0))
@settings(max_examples=60, deadline=None)
def test_same_survivors_as_pymoos_default(n, n_var, seed, share):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, size=(n, n_var))
    # some rows copy an earlier one exactly, 1e-17 away (a duplicate for pymoo too) or 1e-9 away (not)
    for i in range(1, n):
        if rng.random() < share:
            X[i] = X[rng.integers(0, i)] + rng.choice([0.0, 1e-17, 1e-9])
    other = Population.new("X", rng.permutation(X)[: max(1, n // 3)])
    ours, theirs = _duplicates(), DefaultDuplicateElimination()
    for args in ((), (other,)):
        a = ours.do(Population.new("X", X), *args, return_indices=True)
        b = theirs.do(Population.new("X", X), *args, return_indices=True)
        assert a[1] == b[1] and a[2] == b[2]
        np.testing.assert_array_equal(a[0].get("X"), b[0].get("X"))
