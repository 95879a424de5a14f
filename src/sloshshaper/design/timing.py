"""The time window of a design: how long a shaper may be, and how long each move is simulated.

Two lengths must agree (issue 13: "time bounds reach 6.79 s but each move is simulated
for 6 s" stopped a design whose user had set neither):

- **the shaper's length** — the high time bound. ``max_duration_s`` bounds it; by
  default, for designs of 3 or more impulses (:func:`default_max_duration_s`):

  - **a profile move** (trapezoid, S-curve, CSV: the shaper's length is the time it adds
    to the end of the move): :data:`DEFAULT_PROFILE_MAX_DURATION_PERIODS` = 1 period of
    the first mode *at the design fill* (``1 / f_1(h_d)``, the rig's own fill unless
    another is given). That is the length of the closed-form ZVD (Singer & Seering 1990:
    impulses at 0, T_d/2, T_d, with T_d the damped period, longer than 1 / f_1 only by the
    factor 1/√(1 − ζ²), 1 + 7e-5 at belt-servo's ζ 0.012) a user would otherwise put on that
    move, so by default a design never adds more time to the move than one period of
    the mode it is designed for — it must find its robustness (over a fill band, at the
    fills of eq. 4-4) within that length. A longer shaper (more robustness for more time)
    is asked for with ``max_duration_s``. Not the lowest design mode's period: over a
    band that is the lowest fill's (belt-servo 0.08..0.12 m: 0.75 s against 0.67 s at the
    rig's 0.12 m), which would let the design add more than a period of the rig's mode.
  - **a step** (the thesis's saturated DC motor, where the settling time, not the
    shaper's length, is the time term): :data:`DEFAULT_MAX_DURATION_PERIODS` = 3 periods
    of the lowest design mode (``3 / f_1`` with ``f_1`` the lowest first-mode frequency
    over the evaluated fills, the slowest slosh the design must cancel): a ZVD fits with
    two to spare, and so does the thesis's own ZVD for its saturated motor (appendix C:
    1.22 s at 5 cm, 2.8 periods of the 2.5 cm mode its eq. 4-4 also weighs). The "late
    nudge" of the degenerate 5 cm design of issue 13 (an impulse at 1.98 s, 4.5 such
    periods) is outside the box (:mod:`.degenerate`).

  ZV keeps the thesis §4.3 window (0.2 s to T_s,u) unless a maximum is given.
- **the horizon** — each move's simulated time. Automatic (``duration_s`` None): the
  rig's ``command.duration_s`` when it has one, else the simulator's automatic horizon
  for the longest shaper the time bounds admit (:meth:`RigPlant.horizon_s`), so the
  horizon follows from the bounds. A horizon that is given and too short for the
  bounds is refused before any move, naming both lengths.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite
from sloshshaper.design.plants import Plant

__all__ = [
    "DEFAULT_MAX_DURATION_PERIODS",
    "DEFAULT_PROFILE_MAX_DURATION_PERIODS",
    "check_pair",
    "default_max_duration_s",
    "lowest_mode_period_s",
    "resolve_time_bounds",
    "unshaped_reference",
]

#: Lower bound on the ZV second impulse (thesis §4.3: "from 0.2 [s] to the settling time").
ZV_T2_MIN_S = 0.2

#: Default longest shaper of 3+ impulses for a step, in periods of the lowest design mode (module docstring).
DEFAULT_MAX_DURATION_PERIODS = 3.0
#: Default longest shaper of 3+ impulses for a profile move, in periods of the first mode at the
#: design fill: the closed-form ZVD's length, so a design adds at most that to the move (module docstring).
DEFAULT_PROFILE_MAX_DURATION_PERIODS = 1.0


def lowest_mode_period_s(plant: Plant, heights_m: np.ndarray) -> float:
    """The longest first-mode period over ``heights_m``, s (``1 / min f_1``, the plant's model).

    Parameters
    ----------
    plant : Plant
        The design's plant.
    heights_m : (H,) array_like
        The evaluated fills, m.

    Returns
    -------
    float
        The period, s.
    """
    model, _ = plant.frequencies_hz(np.asarray(heights_m, dtype=np.float64))
    return float(1.0 / np.min(model))


def default_max_duration_s(
    plant: Plant, heights_m: np.ndarray, n_impulses: int
) -> tuple[float | None, str]:
    """The default longest shaper, s, and its rule in words (module docstring).

    Parameters
    ----------
    plant : Plant
        The design's plant; a profile move when it has a ``profile`` that is not None.
    heights_m : (H,) array_like
        The evaluated fills, m; index 0 is the design fill.
    n_impulses : int
        Impulses of the shaper (no default bound below 3: ZV keeps the thesis window).

    Returns
    -------
    max_duration_s : float or None
        ``1 / f_1(h_d)`` for a profile move, ``3 / min f_1`` for a step, None for ZV, s.
    rule : str
        The rule, e.g. ``"1 period of the first mode at the design fill 0.12 m"``.
    """
    h = np.asarray(heights_m, dtype=np.float64)
    if n_impulses < 3:
        return None, "the ZV window of thesis §4.3 (0.2 s to the unshaped settling time)"
    if getattr(plant, "profile", None) is not None:
        model, _ = plant.frequencies_hz(h[:1])
        k = DEFAULT_PROFILE_MAX_DURATION_PERIODS
        return float(k / model[0]), f"{k:g} period of the first mode at the design fill {h[0]:g} m"
    k = DEFAULT_MAX_DURATION_PERIODS
    return k * lowest_mode_period_s(plant, h), f"{k:g} periods of the lowest design mode"


def resolve_time_bounds(
    given: tuple[float, float] | None, max_dur: float | None, rule: str, *, given_max: bool,
    n_impulses: int, dt: float, tsu_s: float,
) -> tuple[tuple[float, float], str]:
    """The time bounds of the impulses, s, and the rule that sets the longest shaper.

    Parameters
    ----------
    given : (float, float) or None
        Time bounds given (checked pair), s; None for the defaults: ``(0.2, T_s,u)`` for ZV
        (thesis §4.3), ``(grid, 1.5 T_s,u)`` otherwise, each capped at ``max_dur``.
    max_dur : float or None
        The longest shaper (given or :func:`default_max_duration_s`), s.
    rule : str
        Its rule in words.
    given_max : bool
        Whether ``max_dur`` was given (then given bounds must lie within it).
    n_impulses : int
        Impulses of the shaper.
    dt : float
        The impulse-time grid, s.
    tsu_s : float
        The unshaped settling time at the design fill, s.

    Returns
    -------
    bounds : (float, float)
        The time bounds, s.
    rule : str
        What sets the high bound, in words.

    Raises
    ------
    SloshshaperError
        Given bounds beyond a given longest shaper.
    """
    if given is not None:
        if given_max and given[1] > max_dur:  # type: ignore[operator]
            raise SloshshaperError(
                f"time bounds reach {given[1]:g} s, beyond the longest shaper (max_duration_s) {max_dur:g} s"
            )
        return given, rule if given_max else "the high time bound (time_bounds_s)"
    if n_impulses == 2:
        tb = (ZV_T2_MIN_S, max(tsu_s, ZV_T2_MIN_S + 10 * max(dt, 0.01)))
    else:
        tb = (max(dt, 0.01), 1.5 * tsu_s)
    if max_dur is None:
        return tb, rule
    if tb[1] < max_dur:
        rule = f"1.5 times the unshaped settling time {tsu_s:.4g} s (shorter than {rule})"
    return (min(tb[0], 0.5 * max_dur), min(tb[1], max_dur)), rule


def unshaped_reference(plant: Plant, heights_m: np.ndarray, duration_s: float) -> dict[str, np.ndarray]:
    """The unshaped move at every height (read-only arrays), checked to settle and to slosh.

    Parameters
    ----------
    plant : Plant
        The design's plant.
    heights_m : (H,) ndarray
        The evaluated fills, m.
    duration_s : float
        The horizon, s.

    Returns
    -------
    dict of str to (H,) ndarray
        The plant's metrics of the unshaped move.

    Raises
    ------
    SloshshaperError
        If the unshaped move does not settle within the horizon or leaves no residual slosh.
    """
    H = heights_m.size
    ref = plant.run_batch(np.ones((H, 1)), np.zeros((H, 1)), np.array(heights_m), None, duration_s)
    ref = {k: np.asarray(v) for k, v in ref.items()}
    for v in ref.values():
        v.setflags(write=False)
    if not np.all(ref["settled"]):
        j = int(np.argmin(ref["settled"]))
        raise SloshshaperError(
            f"the unshaped move does not settle in {duration_s:g} s at {heights_m[j]:g} m (it ends at "
            f"{float(ref['final_position_m'][j]):.6g} m); raise the duration, or check that the cart can move"
        )
    if np.any(ref["residual_slosh_m"] <= 0.0):
        h0 = heights_m[np.argmax(ref["residual_slosh_m"] <= 0.0)]
        raise SloshshaperError(f"the unshaped move leaves no residual slosh at {h0:g} m: nothing to shape")
    return ref


def check_pair(name: str, value: Any, unit: str) -> tuple[float, float]:
    """``value`` as finite bounds ``(low, high)`` with low < high, else a one-line error naming ``name``.

    Examples
    --------
    >>> check_pair("time bounds", (0.1, 0.4), "s")
    (0.1, 0.4)
    """
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise SloshshaperError(
            f"{name} must be a pair (low, high){' in ' + unit if unit else ''}, got {value!r}"
        ) from None
    lo = check_finite(f"{name} low", lo)
    hi = check_finite(f"{name} high", hi)
    if lo > hi:
        raise SloshshaperError(
            f"{name} low {lo:g} is above high {hi:g}{' ' + unit if unit else ''}. Did you swap the bounds?"
        )
    if lo == hi:
        raise SloshshaperError(
            f"{name} are empty: low = high = {lo:g}{' ' + unit if unit else ''}; give low < high"
        )
    return (lo, hi)
