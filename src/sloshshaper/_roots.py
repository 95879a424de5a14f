"""Brent's bracketing root finder in plain Python, so that building a shaper needs no scipy.optimize.

``import scipy.optimize`` takes about 0.3 s (it loads scipy.linalg, scipy.sparse and
more), longer than the rest of ``sloshshaper shaper zv ...``, which needs one scalar
root (the edges of the insensitive band). :func:`brentq` is the algorithm of
``scipy.optimize.brentq`` — R. P. Brent, *Algorithms for Minimization without
Derivatives* (1973), ch. 4, in the form of scipy's ``Zeros/brentq.c`` by Charles Harris
(BSD licence) — with the same steps and the same floating-point operations in the same
order, so it returns the same double; ``tests/test_roots.py`` checks that bit for bit
against scipy on many brackets.

Example
-------
>>> round(brentq(lambda x: x * x - 2.0, 0.0, 2.0), 12)
1.414213562373
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from sloshshaper._errors import SloshshaperError

__all__ = ["BRENTQ_RTOL", "BRENTQ_XTOL", "brentq"]

#: default absolute tolerance on the root (scipy's ``xtol``)
BRENTQ_XTOL = 2e-12
#: smallest relative tolerance allowed, four machine epsilons (scipy's ``rtol``)
BRENTQ_RTOL = 4 * sys.float_info.epsilon


def brentq(
    f: Callable[[float], float],
    a: float,
    b: float,
    *,
    xtol: float = BRENTQ_XTOL,
    rtol: float = BRENTQ_RTOL,
    maxiter: int = 100,
) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``; called with Python floats.
    a, b : float
        The bracket.
    xtol, rtol : float
        The root is found to within ``xtol + rtol·|x|`` (``xtol > 0``, ``rtol >= 4 eps``).
    maxiter : int
        Iterations before giving up.

    Returns
    -------
    float
        The root, equal to what ``scipy.optimize.brentq(f, a, b, xtol=xtol, rtol=rtol,
        maxiter=maxiter)`` returns.

    Raises
    ------
    SloshshaperError
        Bad tolerances, ``f(a)`` and ``f(b)`` of the same sign, or ``f`` not a number
        at some point.
    RuntimeError
        No convergence within ``maxiter`` iterations.
    """
    if not xtol > 0.0:
        raise SloshshaperError(f"xtol must be > 0, got {xtol!r}")
    if not rtol >= BRENTQ_RTOL:
        raise SloshshaperError(f"rtol must be >= {BRENTQ_RTOL!r} (4 eps), got {rtol!r}")

    def value(x: float) -> float:
        fx = float(f(x))
        if fx != fx:
            raise SloshshaperError(f"the function is not a number at x = {x!r}; no root can be bracketed")
        return fx

    # x_cur is the best estimate, x_prev the one before, x_blk the far end of the bracket
    # (f(x_blk) and f(x_cur) differ in sign); s_cur and s_prev are the last two steps.
    x_prev, x_cur = float(a), float(b)
    f_prev, f_cur = value(x_prev), value(x_cur)
    if f_prev * f_cur > 0.0:
        raise SloshshaperError(
            f"f(a) and f(b) must differ in sign, got f({x_prev!r}) = {f_prev!r}, f({x_cur!r}) = {f_cur!r}"
        )
    if f_prev == 0.0:
        return x_prev
    if f_cur == 0.0:
        return x_cur
    x_blk = f_blk = s_prev = s_cur = 0.0
    for _ in range(maxiter):
        if f_prev != 0.0 and f_cur != 0.0 and (f_prev < 0.0) != (f_cur < 0.0):
            x_blk, f_blk = x_prev, f_prev  # the root moved between x_prev and x_cur
            s_prev = s_cur = x_cur - x_prev
        if abs(f_blk) < abs(f_cur):  # keep the smaller |f| at x_cur
            x_prev, x_cur, x_blk = x_cur, x_blk, x_cur
            f_prev, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = (xtol + rtol * abs(x_cur)) / 2
        s_bis = (x_blk - x_cur) / 2
        if f_cur == 0.0 or abs(s_bis) < delta:
            return x_cur
        s_try = None
        if abs(s_prev) > delta and abs(f_cur) < abs(f_prev):
            if x_prev == x_blk:  # two points: secant
                s_try = -f_cur * (x_cur - x_prev) / (f_cur - f_prev)
            else:  # three points: inverse quadratic
                d_prev = (f_prev - f_cur) / (x_prev - x_cur)
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                s_try = -f_cur * (f_blk * d_blk - f_prev * d_prev) / (d_blk * d_prev * (f_blk - f_prev))
            limit = abs(s_prev) if abs(s_prev) < 3 * abs(s_bis) - delta else 3 * abs(s_bis) - delta
            if not 2 * abs(s_try) < limit:
                s_try = None  # too long a step: bisect
        if s_try is None:
            s_prev = s_cur = s_bis
        else:
            s_prev, s_cur = s_cur, s_try
        x_prev, f_prev = x_cur, f_cur
        if abs(s_cur) > delta:
            x_cur += s_cur
        else:
            x_cur += delta if s_bis > 0 else -delta
        f_cur = value(x_cur)
    raise RuntimeError(f"brentq: no convergence in {maxiter} iterations (last estimate {x_cur!r})")
