"""Move metrics exactly as DESIGN.md "Metrics" defines them (numpy; the engine mirrors them).

* settling time T_s: the first time after which the cart stays within ±2 % of the move
  distance of its final rest position (taken as its position at the end of the run);
  the last exit from the band is located by linear interpolation between samples;
* residual slosh: max |η| at the wall node for T_s ≤ t ≤ T_f (the wall elevation at
  T_s interpolated like the position, then every sample after it, each local maximum
  refined by the parabola through its three samples);
* peak slosh: max |η| over all free-surface nodes over the whole run (the wall node's
  maxima refined like the residual's, so peak ≥ residual always);
* final position and final error (final position − commanded distance);
* settled: the cart ends at rest inside the ±2 % band, *and that band holds the target*
  (|final error| ≤ 2 % of the distance): a cart that never reaches the target — it cannot
  move, or stops short — has no settling time and no residual slosh. Those metrics are then
  undefined (NaN in a :class:`~sloshshaper.simulate.SimResult`, null in JSON) and
  :func:`not_settled_reason` says why;
* freeboard margin = (wall height − fill) − peak slosh; spill when the margin is < 0.

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0.0, 2.0, 201)
>>> x = np.minimum(t, 1.0) * 0.6
>>> round(settling_time(t, x, 0.6), 4)
0.98
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "MIN_REST_SPEED",
    "SETTLING_BAND",
    "MoveMetrics",
    "freeboard_margin",
    "is_settled",
    "move_metrics",
    "not_settled_reason",
    "on_target",
    "peak_slosh",
    "residual_slosh",
    "rest_speed",
    "sampled_max",
    "settling_index",
    "settling_time",
]

#: settling band, fraction of the move distance (DESIGN.md "Metrics")
SETTLING_BAND = 0.02

#: floor of the rest speed, m/s, for rigs whose stick threshold is 0
MIN_REST_SPEED = 1e-6


def rest_speed(stick_velocity_m_per_s: float) -> float:
    """Speed below which the cart counts as at rest, m/s: the friction stick threshold (≥ 1e-6).

    Parameters
    ----------
    stick_velocity_m_per_s : float
        The friction model's stick threshold, m/s.

    Returns
    -------
    float
        The rest speed, m/s, at least :data:`MIN_REST_SPEED`.
    """
    return max(float(stick_velocity_m_per_s), MIN_REST_SPEED)


def on_target(final_position_m: float, distance_m: float) -> bool:
    """Whether the move ends within the settling band of its target: |final − X| ≤ 2 % of |X|.

    Parameters
    ----------
    final_position_m : float
        Cart position at the end of the run, m.
    distance_m : float
        The move distance (the target), m.

    Returns
    -------
    bool
    """
    return bool(abs(float(final_position_m) - float(distance_m)) <= SETTLING_BAND * abs(float(distance_m)))


def not_settled_reason(
    settled_at_rest: bool, final_position_m: float, distance_m: float, duration_s: float,
    *, command_done: bool = True,
) -> str | None:
    """Why a run is not settled, in words (None when it is settled).

    Parameters
    ----------
    settled_at_rest : bool
        The rest rule of :func:`is_settled` without the target (stuck, or at rest in the
        band around the final position for the last 10 % of the run).
    final_position_m, distance_m : float
        Cart position at the end of the run and the target, m.
    duration_s : float
        Length of the run, s.
    command_done : bool
        The command was complete before the end of the run.

    Returns
    -------
    str or None
    """
    if not command_done:
        return f"the command is not complete by the end of the {duration_s:.6g} s run; lengthen the run"
    if not on_target(final_position_m, distance_m):
        band = SETTLING_BAND * abs(distance_m)
        return (
            f"the cart ends at {final_position_m:.6g} m, {final_position_m - distance_m:+.6g} m from the "
            f"target {distance_m:.6g} m, outside the ±2 % band (±{band:.6g} m): the move does not reach "
            f"its target within the {duration_s:.6g} s run"
        )
    if not settled_at_rest:
        return (
            f"the cart is not at rest inside the ±2 % band for the last 10 % of the {duration_s:.6g} s "
            "run; lengthen the run"
        )
    return None


def is_settled(
    settling_time_s: float, duration_s: float, final_speed_m_per_s: float, rest_speed_m_per_s: float,
    *, stuck: bool = False, final_position_m: float | None = None, distance_m: float | None = None,
) -> bool:
    """Whether a run ends settled: at rest (stuck, or in the band for the last 10 %) and on target.

    On target (:func:`on_target`) is checked when ``distance_m`` and ``final_position_m`` are given.

    T_s is measured against the *final rest position* (DESIGN.md "Metrics"), so a cart that is
    still moving at the end has no rest position: a move too long for the run (the cart still
    at its voltage limit) would otherwise look "settled at 0 s" whenever 2 % of the distance
    exceeds the way it travelled.

    Parameters
    ----------
    settling_time_s : float
        T_s, s.
    duration_s : float
        Length of the run, s.
    final_speed_m_per_s : float
        Cart speed at the end of the run, m/s.
    rest_speed_m_per_s : float
        Speed below which the cart is at rest (:func:`rest_speed`), m/s.
    stuck : bool
        The cart ended stuck by static friction (then it is at rest).
    final_position_m, distance_m : float, optional
        Cart position at the end of the run and the target, m: a run that does not end within
        the band around the target is not settled, whether stuck or not.

    Returns
    -------
    bool
    """
    if distance_m is not None and final_position_m is not None:
        if not on_target(final_position_m, distance_m):
            return False
    if stuck:
        return True
    return settling_time_s <= 0.9 * duration_s and abs(final_speed_m_per_s) <= rest_speed_m_per_s


def settling_index(x: np.ndarray, distance_m: float) -> tuple[int, float]:
    """(k, frac): the cart last leaves the band between samples k and k+1 at fraction frac.

    Parameters
    ----------
    x : (N,) array
        Cart position, m; its last sample is the final rest position.
    distance_m : float
        The move distance, m (the band is :data:`SETTLING_BAND` of it).

    Returns
    -------
    tuple of (int, float)
        ``k = -1`` when it never leaves the band.
    """
    x = np.asarray(x, dtype=float)
    tol = SETTLING_BAND * abs(distance_m)
    dev = np.abs(x - x[-1])
    out = np.flatnonzero(dev > tol)
    if out.size == 0:
        return -1, 0.0
    k = int(out[-1])
    a0, a1 = dev[k], dev[k + 1]
    frac = (a0 - tol) / (a0 - a1) if a0 > a1 else 1.0
    return k, float(frac)


def settling_time(t: np.ndarray, x: np.ndarray, distance_m: float) -> float:
    """T_s, s, on a uniform grid ``t`` (see the module docstring).

    Parameters
    ----------
    t : (N,) array
        The grid, s.
    x : (N,) array
        Cart position, m.
    distance_m : float
        The move distance, m.

    Returns
    -------
    float
        The settling time, s (``t[0]`` when the cart never leaves the band).
    """
    k, frac = settling_index(x, distance_m)
    if k < 0:
        return float(t[0])
    return float(t[k] + frac * (t[k + 1] - t[k]))


def sampled_max(w: np.ndarray) -> float:
    """max |w| of a sampled smooth signal, local maxima refined by a parabola through 3 samples.

    The vertex of the parabola through the samples around each local maximum of |w|
    (same sign) estimates the maximum between samples to O(h⁴) for a smooth extremum
    (the vertex lies O(h²) from the true maximum, where the slope is zero), against O(h²)
    for the plain sampled maximum (tests/test_simulate_metrics.py fits both rates), so the
    metric hardly depends on the step.

    Parameters
    ----------
    w : (N,) array
        The samples.

    Returns
    -------
    float
        The refined maximum of |w| (0 for no samples).
    """
    w = np.asarray(w, dtype=float)
    best = float(np.max(np.abs(w))) if w.size else 0.0
    if w.size < 3:
        return best
    a, b, c = w[:-2], w[1:-1], w[2:]
    den = a - 2.0 * b + c
    ok = (np.abs(b) >= np.abs(a)) & (np.abs(b) >= np.abs(c)) & (a * b > 0) & (c * b > 0) & (den * b < 0)
    if np.any(ok):
        v = np.abs(b[ok] - (a[ok] - c[ok]) ** 2 / (8.0 * den[ok]))
        best = max(best, float(v.max()))
    return best


def residual_slosh(wall: np.ndarray, x: np.ndarray, distance_m: float) -> float:
    """max |η_wall| for t ≥ T_s, m (the wall elevation at T_s interpolated, maxima refined).

    Parameters
    ----------
    wall : (N,) array
        Wall elevation, m.
    x : (N,) array
        Cart position, m (for T_s).
    distance_m : float
        The move distance, m.

    Returns
    -------
    float
        The residual slosh, m.
    """
    wall = np.asarray(wall, dtype=float)
    k, frac = settling_index(x, distance_m)
    if k < 0:
        return float(max(abs(wall[0]), sampled_max(wall)))
    at_ts = abs(wall[k] + frac * (wall[k + 1] - wall[k]))
    return float(max(at_ts, sampled_max(wall[k + 1:])))


def peak_slosh(nodes: np.ndarray, wall: np.ndarray | None = None, residual_m: float = 0.0) -> float:
    """max |η| over all nodes and samples, m (``nodes`` of shape (samples, nodes)).

    With ``wall`` (the wall node's series, node 0) its maxima are refined as in
    :func:`sampled_max`, and the peak is never below ``residual_m``.

    Parameters
    ----------
    nodes : (N, nodes) array
        Elevation of every surface node, m.
    wall : (N,) array, optional
        The wall node's series, m.
    residual_m : float
        The residual slosh, m (a lower bound of the peak).

    Returns
    -------
    float
        The peak slosh, m.
    """
    p = float(np.max(np.abs(nodes)))
    if wall is not None:
        p = max(p, sampled_max(wall))
    return max(p, float(residual_m))


def freeboard_margin(freeboard_m: float, peak_m: float) -> float:
    """Freeboard − peak slosh, m; negative means the liquid spills.

    Parameters
    ----------
    freeboard_m : float
        Wall height − fill, m.
    peak_m : float
        Peak slosh, m.

    Returns
    -------
    float
        The margin, m.
    """
    return float(freeboard_m - peak_m)


@dataclass(frozen=True)
class MoveMetrics:
    """The metrics a simulator measures on one move (the rest follow from them and the rig).

    Parameters
    ----------
    settling_time_s : float
        T_s, s.
    residual_slosh_m : float
        max |η_wall| for t ≥ T_s, m.
    peak_slosh_m : float
        max |η| over all surface nodes and the whole run, m.
    final_position_m : float
        Cart position at the end of the run, m.
    settled : bool
        Whether the run ends settled (:func:`is_settled`, target included).
    not_settled_reason : str or None
        Why it is not settled (:func:`not_settled_reason`); None when settled.
    """

    settling_time_s: float
    residual_slosh_m: float
    peak_slosh_m: float
    final_position_m: float
    settled: bool
    not_settled_reason: str | None = None


def move_metrics(
    t: np.ndarray, x: np.ndarray, v: np.ndarray, wall: np.ndarray, nodes: np.ndarray, distance_m: float,
    rest_speed_m_per_s: float, *, stuck: bool = False,
) -> MoveMetrics:
    """The metrics of a sampled move (DESIGN.md "Metrics"), as defined in this module.

    Parameters
    ----------
    t : (N,) array
        The uniform grid, s; its last sample is the end of the run.
    x, v : (N,) arrays
        Cart position, m, and velocity, m/s.
    wall : (N,) array
        Wall elevation, m.
    nodes : (N, nodes) array
        Elevation of every surface node, m.
    distance_m : float
        The move distance (the settling band is 2 % of it), m.
    rest_speed_m_per_s : float
        Speed below which the cart is at rest (:func:`rest_speed`).
    stuck : bool
        The cart ended stuck by static friction.

    Returns
    -------
    MoveMetrics
        T_s and the residual as measured against the final position (finite); ``settled``
        False with ``not_settled_reason`` when they do not describe a settled move.
    """
    ts = settling_time(t, x, distance_m)
    resid = residual_slosh(wall, x, distance_m)
    peak = peak_slosh(nodes, wall, resid)
    at_rest = is_settled(ts, float(t[-1]), float(v[-1]), rest_speed_m_per_s, stuck=stuck)
    why = not_settled_reason(at_rest, float(x[-1]), distance_m, float(t[-1]))
    return MoveMetrics(ts, resid, peak, float(x[-1]), why is None, why)
