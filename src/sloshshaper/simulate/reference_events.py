"""The stick–slip events of the scipy reference path (:mod:`sloshshaper.simulate.reference`).

``solve_ivp`` finds an event where its function changes sign between two of its steps' ends, and
returns the root. The functions here end a regime of the cart: a stuck cart's breakaway, and a sliding
cart's zero of ẋ and the two halves of its stick condition (thesis §2.2: |ẋ| < v_stick and the held
force |F| < μ_s·N), each guarded so that a piece that starts on its own event's root does not find it
again at its start.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable

    import numpy as np

__all__ = ["sliding_events", "sliding_switch", "stuck_events"]

#: an event function's value within this of its threshold at a piece's start (m/s for ẋ, N for the held
#: force) is taken on the side the crossing that started the piece left it, so that crossing is not found
#: again at the start (an event at t0 is a zero-length piece; a stick found where |F| = μ_s·N and the
#: breakaway found again at its start alternated every 1e-12 s: A1 = 0.565, t2 = 0.68 s at rtol 1e-3)
_ON_THRESHOLD = 1e-12
_TINY = 1e-300


def _started_on(t: float, t0: float, g: float, side: float) -> float:
    """The event value ``g``, or ``side``·tiny at the piece's start ``t0`` if g is on its threshold."""
    return side * _TINY if t == t0 and abs(g) <= _ON_THRESHOLD else g


def stuck_events(t0: float, fs: float,
                 hold: Callable[[float, np.ndarray], float]) -> list[Callable[[float, np.ndarray], float]]:
    """The breakaway of a stuck cart in the piece starting at ``t0``, s: the held force |F| rising past
    μ_s·N (a stick where |F| = μ_s·N starts the piece below it)."""
    def brk(t, y):
        return _started_on(t, t0, abs(hold(t, y)) - fs, -1.0)
    brk.terminal, brk.direction = True, 1
    return [brk]


def sliding_events(t0: float, sigma: int, vst: float, fs: float, hold: Callable[[float, np.ndarray], float],
                   broke: bool) -> list[Callable[[float, np.ndarray], float]]:
    """The terminal events that end a sliding cart's regime in the piece starting at ``t0``, s (``broke``:
    the piece starts at a breakaway, where |F| = μ_s·N has been crossed upwards).

    ``vzero``: ẋ through zero (the friction sign's flip, or a stick); ``slow``: |ẋ| falling to v_stick;
    ``weak``: the held force |F| falling to μ_s·N. The cart sticks at the first of them at which the other
    condition holds (:func:`sliding_switch`). Two events, not one max(|ẋ| − v_stick, |F| − μ_s·N): solve_ivp
    compares signs at its step ends only, and the max's dip below zero can begin and end inside one step
    (thesis-lab, A1 = 0.55, t2 = 0.98 s: a 2.3 ms window in a 9.7 ms DOP853 step, both ends positive; the
    missed stick put the residual at 8.43 mm, the engine's 10.21 mm).
    """
    def vzero(t, y):
        # a piece that starts on ẋ = 0 (the flip that just set it) starts on σ's side, so the root finder
        # looks for the next zero inside the piece instead of returning t0 again: each flip was followed
        # by another 1e-12 s later, forever ("too many switching events"; A1 = 0.415, t2 = 1.17 s)
        return sigma * _TINY if t == t0 and y[1] == 0.0 and sigma else y[1]
    vzero.terminal, vzero.direction = True, -sigma if sigma else 0

    def slow(t, y):
        return _started_on(t, t0, abs(y[1]) - vst, -1.0)

    def weak(t, y):
        return _started_on(t, t0, abs(hold(t, y)) - fs, 1.0 if broke else -1.0)
    slow.terminal = weak.terminal = True
    slow.direction = weak.direction = -1
    return [vzero, slow, weak]


def sliding_switch(
    hits: frozenset, f: float, v: float, sigma: int, vst: float, fs: float
) -> tuple[bool, int]:
    """(stick, σ) of a sliding cart after the events ``hits`` (:func:`sliding_events`), at the held force
    ``f``, N, and velocity ``v``, m/s (0 after ``vzero``): it sticks when |F| ≤ μ_s·N and |ẋ| ≤ v_stick (or ẋ
    went through zero), either at its located event; else a zero of ẋ flips σ."""
    crossed = sigma != 0 and ("vzero" in hits or v * sigma < 0.0)
    if ("weak" in hits or abs(f) <= fs) and ("slow" in hits or abs(v) <= vst or crossed):
        return True, sigma
    if crossed:
        return False, -sigma
    if sigma == 0:
        return False, 1 if f > 0 else -1
    return False, sigma
