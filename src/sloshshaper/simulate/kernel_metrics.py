"""The end-of-run metrics of the compiled engine (numba), the rules of :mod:`~sloshshaper.simulate.metrics`.

:mod:`sloshshaper.simulate.metrics` states the definitions on sampled series (numpy);
these functions are the same rules for the compiled loop of
:mod:`sloshshaper.simulate.engine`, which calls them once per move on its position and
wall histories (tests/test_move_metrics.py checks both agree).

Two settling rules (:class:`~sloshshaper.simulate.metrics.SettleRule`):

* ``RULE_TOLERANCE`` — the axis is settled when its position stays within ``band`` metres
  of the target X after the move ends; the settling time is the last instant at or after
  the move end at which ``|x − X| > band`` (the crossing interpolated linearly);
* ``RULE_FRACTION`` — the thesis's rule (§4.3): the band is a fraction of the distance
  around the *final rest position*, searched over the whole run.

With either rule the residual slosh is the largest |wall elevation| from
``max(move end, settling time)`` to the end of the run, each sampled local maximum
refined by the parabola through its three samples; it is never taken before the move ends.
"""

from __future__ import annotations

from sloshshaper.simulate.backend import njit

__all__ = ["RULE_FRACTION", "RULE_TOLERANCE", "settle_residual", "settled_flag", "vertex", "wall_peak"]

#: settling rules, as the engine's out[12] carries them in
RULE_FRACTION, RULE_TOLERANCE = 0, 1


@njit(cache=True, error_model="numpy")
def vertex(a, b, c):
    """|extremum| of the parabola through (−1, a), (0, b), (1, c) when b is a local max of |w|.

    Refines a sampled maximum of a smooth signal to O(h³) (metrics.sampled_max does the same).

    Parameters
    ----------
    a, b, c : float
        Three consecutive samples.

    Returns
    -------
    float
        The refined |maximum| (``|b|`` when b is not a same-sign local maximum of |w|).
    """
    if not (abs(b) >= abs(a) and abs(b) >= abs(c)):
        return abs(b)
    if a * b <= 0.0 or c * b <= 0.0:
        return abs(b)
    den = a - 2.0 * b + c
    if den * b >= 0.0:
        return abs(b)
    return abs(b - (a - c) ** 2 / (8.0 * den))


@njit(cache=True, error_model="numpy")
def settle_residual(x_hist, wall_hist, exit_k, k_end, h, rule, band, target):
    """Settling time and residual slosh of one move on the grid t_k = k·h, k = 0..exit_k.

    Parameters
    ----------
    x_hist, wall_hist : (N,) arrays
        Cart position and wall elevation, m (valid up to ``exit_k``).
    exit_k : int
        Last valid grid index.
    k_end : int
        Grid index of the move end (the command's last change; clipped to ``exit_k``).
    h : float
        The step, s.
    rule : int
        ``RULE_TOLERANCE`` or ``RULE_FRACTION``.
    band : float
        The settling band, m.
    target : float
        The target X, m (``RULE_TOLERANCE``).

    Returns
    -------
    tuple
        ``(t_settle, resid, k0)``: the settling time, s; the residual slosh, m; the first
        grid index the residual counted (the engine's free-decay continuation starts there).
    """
    ke = k_end if k_end < exit_k else exit_k
    if ke < 0:
        ke = 0
    if rule == RULE_TOLERANCE:
        ref = target
        lo = ke
    else:
        ref = x_hist[exit_k]
        lo = 0
    ks = -1
    for k in range(exit_k, lo - 1, -1):
        if abs(x_hist[k] - ref) > band:
            ks = k
            break
    frac = 0.0
    if ks < 0:
        t_settle = lo * h
    elif ks == exit_k:  # still outside at the end (RULE_TOLERANCE only): not settled
        t_settle = exit_k * h
    else:
        a0 = abs(x_hist[ks] - ref)
        a1 = abs(x_hist[ks + 1] - ref)
        frac = (a0 - band) / (a0 - a1) if a0 > a1 else 1.0
        t_settle = (ks + frac) * h
    if ks < 0 or ks + frac < ke:  # in the band before the move ends: count from the move end
        resid = abs(wall_hist[ke])
        k0 = ke
    elif ks == exit_k:
        resid = abs(wall_hist[exit_k])
        k0 = exit_k
    else:
        resid = abs(wall_hist[ks] + frac * (wall_hist[ks + 1] - wall_hist[ks]))
        k0 = ks + 1
    for k in range(k0, exit_k + 1):
        a = abs(wall_hist[k])
        if a > resid:
            resid = a
        if k0 < k < exit_k:
            a = vertex(wall_hist[k - 1], wall_hist[k], wall_hist[k + 1])
            if a > resid:
                resid = a
    return t_settle, resid, k0


@njit(cache=True, error_model="numpy")
def settled_flag(rule, band, target, x_final, v_final, stuck_end, t_settle, t_final, v_rest):
    """Whether the move ends settled by its rule (the target of RULE_FRACTION is checked outside).

    Parameters
    ----------
    rule : int
        ``RULE_TOLERANCE`` or ``RULE_FRACTION``.
    band, target : float
        The settling band and the target, m.
    x_final, v_final : float
        Cart position, m, and velocity, m/s, at the end of the run.
    stuck_end : bool
        The cart ended stuck by static friction.
    t_settle, t_final : float
        Settling time and run length, s.
    v_rest : float
        Rest speed, m/s (metrics.rest_speed).

    Returns
    -------
    bool
        RULE_TOLERANCE: within ``band`` of the target at the end and at rest (stuck, or slower
        than ``v_rest`` and not fast enough to leave the band within the last 10 % of the
        run). RULE_FRACTION (thesis): stuck, or in the band for the last 10 % and at rest.
    """
    drift_ok = abs(v_final) * 0.1 * t_final <= band
    if rule == RULE_TOLERANCE:
        if not abs(x_final - target) <= band:
            return False
        return stuck_end or (abs(v_final) <= v_rest and drift_ok)
    return stuck_end or (t_settle <= 0.9 * t_final and drift_ok and abs(v_final) <= v_rest)


@njit(cache=True, error_model="numpy")
def wall_peak(wall_hist, exit_k, peak, resid):
    """The peak slosh with the wall node's refined maxima (a surface node too) and never below the residual.

    Parameters
    ----------
    wall_hist : (N,) array
        Wall elevation, m.
    exit_k : int
        Last valid grid index.
    peak, resid : float
        The sampled peak over the nodes and the residual slosh, m.

    Returns
    -------
    float
        The peak slosh, m.
    """
    for k in range(1, exit_k):
        a = vertex(wall_hist[k - 1], wall_hist[k], wall_hist[k + 1])
        if a > peak:
            peak = a
    if resid > peak:
        peak = resid
    return peak

