"""sloshshaper._roots.brentq returns exactly what scipy.optimize.brentq returns."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq as scipy_brentq

from sloshshaper._errors import SloshshaperError
from sloshshaper._roots import brentq
from sloshshaper.shapers import SHAPERS, insensitive_band


def _outcome(solver, f, a, b, **kw):
    """The root, or "no convergence" (both solvers raise RuntimeError then)."""
    try:
        return solver(f, a, b, **kw)
    except RuntimeError:
        return "no convergence"


FUNCTIONS = [
    (lambda x: x * x - 2.0, 0.0, 2.0),
    (lambda x: x**3 - 2.0 * x - 5.0, 2.0, 3.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 10.0, -5.0, 5.0),
    (lambda x: math.atan(x - 0.3) * 1e-8, -100.0, 100.0),
    (lambda x: (x - 1.0) ** 5, 0.0, 3.0),  # flat root: no convergence in 100 iterations
    (lambda x: (x - 1.0) ** 3, 0.0, 3.0),
    (lambda x: -1.0 if x < 0.123456789 else 1.0, 0.0, 1.0),  # step: bisection only
    (lambda x: x, -1.0, 0.0),  # root at an end
    (lambda x: math.tan(x) - 1.0, 0.0, 1.5),
]


@pytest.mark.parametrize(("f", "a", "b"), FUNCTIONS)
@pytest.mark.parametrize("xtol", [2e-12, 1e-12, 1e-6, 1e-300])
def test_same_double_as_scipy_on_test_functions(f, a, b, xtol):
    assert _outcome(brentq, f, a, b, xtol=xtol) == _outcome(scipy_brentq, f, a, b, xtol=xtol)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=4),
    st.floats(0.01, 5.0),
    st.floats(0.01, 5.0),
)
def test_same_double_as_scipy_on_random_polynomials(roots, left, right):
    def f(x: float) -> float:
        return float(np.prod([x - r for r in roots]) * math.exp(0.3 * x))

    a, b = min(roots) - left, max(roots) + right
    if f(a) * f(b) > 0:  # an even number of roots inside: nothing to bracket
        return
    assert _outcome(brentq, f, a, b, xtol=1e-12) == _outcome(scipy_brentq, f, a, b, xtol=1e-12)


@pytest.mark.parametrize("name", sorted(SHAPERS))
@pytest.mark.parametrize(("freq", "zeta"), [(1.0, 0.0), (2.5, 0.02), (0.8, 0.15)])
def test_band_edges_of_every_family_are_scipys(name, freq, zeta, monkeypatch):
    import sloshshaper.shapers.residual as residual

    calls = []

    def both(f, a, b, **kw):
        ours = brentq(f, a, b, **kw)
        calls.append((ours, scipy_brentq(f, a, b, **kw)))
        return ours

    monkeypatch.setattr(residual, "brentq", both)
    shaper = SHAPERS[name](freq, zeta, None)
    insensitive_band(shaper, freq, zeta, 0.05)
    assert calls and all(ours == theirs for ours, theirs in calls)


def test_bad_brackets_and_tolerances_are_errors():
    with pytest.raises(SloshshaperError, match="differ in sign"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(SloshshaperError, match="xtol"):
        brentq(lambda x: x, -1.0, 1.0, xtol=0.0)
    with pytest.raises(SloshshaperError, match="rtol"):
        brentq(lambda x: x, -1.0, 1.0, rtol=1e-17)
    with pytest.raises(SloshshaperError, match="not a number"):
        brentq(lambda x: math.nan if x > 0 else -1.0, -1.0, 1.0)
    with pytest.raises(RuntimeError, match="no convergence"):
        brentq(lambda x: x - 0.3, 0.0, 1.0, maxiter=1)
