"""Limits on every size a design can be given, checked before any move is simulated.

A design simulates ``population × generations × fills`` moves (plus a polish, the
robustness sweep and the unshaped reference), every generation in one batched call.
Unchecked, ``--pop 1e12`` asked NumPy for 29 TiB, ``--band-points 1e8`` for a list of
10⁸ fills, and ``--generations 1e9`` simply never ended. Each limit below is a resource
bound, stated with the reason for its value; the numbers were measured on the 2-core
machine the project is developed on (``bench/design.py``):

- one move of the thesis rig costs about **440 bytes** while its batch is simulated
  (inputs, outputs, the per-fill tables) and **0.3–0.5 ms** of CPU for a 6 s move
  (≈ 2 000–3 000 moves/s on two cores);
- pymoo spends about **7 ms per generation** on its own bookkeeping.

Every documented and tested use stays far inside them: the thesis GA 60 × 20 at 3
fills (3 600 moves), the report's NSGA-II 60 × 30 at 12 fills (21 600 moves), its ZV
grid 34 × 105 (3 570 moves), ``bench/design.py``.

:class:`SearchPlan` holds the optimizer's sizes, checks them one by one when it is
made, and checks the total (:meth:`SearchPlan.check`) once the number of fills and
design variables is known, before the first move.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sloshshaper._errors import SloshshaperError

__all__ = [
    "MAX_DESIGN_MOVES",
    "MAX_EVALUATION_MOVES",
    "MAX_FILLS",
    "MAX_GENERATIONS",
    "MAX_IMPULSES",
    "MAX_POLISH_ITERATIONS",
    "MAX_POPULATION",
    "REFERENCE_MOVE_S",
    "SearchPlan",
    "check_count",
]

#: Largest population. pymoo's duplicate elimination (GA) builds a pop × 2·pop distance
#: matrix of float64 every generation: 2 000 → 64 MB, 10 000 would be 1.6 GB.
MAX_POPULATION = 2_000
#: Largest number of generations. At ~7 ms of pymoo bookkeeping per generation,
#: 10 000 generations cost over a minute before a single move is simulated; the thesis
#: uses 20 (appendix B), the report 30.
MAX_GENERATIONS = 10_000
#: Most fills one design evaluates (``band_points``, height factors, robustness
#: points). Each distinct fill needs its own liquid modes (~3 ms) and multiplies every
#: generation's moves; 1 000 fills of a band already lie closer than any fill gauge.
MAX_FILLS = 1_000
#: Most impulses of a designed shaper. The polish evaluates 2·n_var + (n−1)(n−2) neighbours
#: per step (all pairwise amplitude exchanges), which grows as n²; the thesis designs
#: 2 and 3 impulses, the report at most 5.
MAX_IMPULSES = 20
#: Most moves simulated in one batched call (population × fills, or one polish step):
#: about 440 bytes each while the batch runs, so 250 000 moves hold ~110 MB.
MAX_EVALUATION_MOVES = 250_000
#: Most moves of a whole design of moves no longer than :data:`REFERENCE_MOVE_S`:
#: 1 000 000 moves of 6 s take 5–10 minutes on two cores. Longer moves cost
#: proportionally more, so the budget shrinks with ``duration_s`` (100 000 moves of 60 s).
MAX_DESIGN_MOVES = 1_000_000
#: The move duration, s, the :data:`MAX_DESIGN_MOVES` budget is stated for (the default).
REFERENCE_MOVE_S = 6.0
#: Most polish iterations (each one batched call of all neighbours); the default is 40.
MAX_POLISH_ITERATIONS = 1_000
#: Iterations of the polish :func:`sloshshaper.design.design` runs (``drivers.polish``'s default).
POLISH_ITERATIONS = 40


def _fmt(n: int) -> str:
    """``1000000`` → ``"1 000 000"``."""
    return f"{n:,}".replace(",", " ")


def check_count(name: str, value: object, lo: int, hi: int, why: str) -> int:
    """``value`` as an int in ``[lo, hi]``, else one line ``name=value`` with the range and ``why``.

    ``name`` is the parameter the caller passed (``pop_size``); each command words it as
    its flag (``--pop``).

    Examples
    --------
    >>> check_count("pop_size", 60, 4, MAX_POPULATION, "memory")
    60
    """
    try:
        ok = int(value) == value  # type: ignore[call-overload]
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or isinstance(value, bool):
        raise SloshshaperError(f"{name}={value!r} must be a whole number in [{lo}, {_fmt(hi)}]")
    v = int(value)  # type: ignore[call-overload]
    shown = repr(value) if isinstance(value, float) else str(v)
    if v < lo:
        raise SloshshaperError(f"{name}={shown} must be a whole number >= {lo}")
    if v > hi:
        raise SloshshaperError(f"{name}={shown} exceeds the limit of {_fmt(hi)} ({why})")
    return v


def design_move_budget(duration_s: float) -> int:
    """Most moves a design of ``duration_s`` moves may simulate (:data:`MAX_DESIGN_MOVES`)."""
    if duration_s <= REFERENCE_MOVE_S:
        return MAX_DESIGN_MOVES
    return max(1, math.floor(MAX_DESIGN_MOVES * REFERENCE_MOVE_S / duration_s))


@dataclass(frozen=True)
class SearchPlan:
    """The sizes of one optimizer run, each within its limit (module docstring).

    Parameters
    ----------
    method : {"grid", "ga", "de", "nsga2"}
        The optimizer (the population and generations mean nothing to ``grid``).
    pop_size : int
        Population, in [4, :data:`MAX_POPULATION`].
    generations : int
        Generations, in [1, :data:`MAX_GENERATIONS`].
    polish : bool
        A compass search of :data:`POLISH_ITERATIONS` steps follows.
    robustness_points : int
        Fills of the robustness sweep, in [0, :data:`MAX_FILLS`].

    Examples
    --------
    >>> SearchPlan("ga", 60, 20).moves(n_heights=3, n_var=4)
    3606
    """

    method: str
    pop_size: int = 60
    generations: int = 20
    polish: bool = False
    robustness_points: int = 0

    def __post_init__(self) -> None:
        pop = check_count(
            "pop_size", self.pop_size, 4, MAX_POPULATION,
            "population size: the GA's duplicate check holds a population × 2·population matrix",
        )
        gens = check_count(
            "generations", self.generations, 1, MAX_GENERATIONS,
            "about 7 ms of optimizer bookkeeping each, before any move",
        )
        pts = check_count(
            "robustness_points", self.robustness_points, 0, MAX_FILLS,
            "fills of the robustness sweep, each with its own liquid modes",
        )
        object.__setattr__(self, "pop_size", pop)
        object.__setattr__(self, "generations", gens)
        object.__setattr__(self, "robustness_points", pts)
        object.__setattr__(self, "polish", bool(self.polish))

    def batch(self, n_var: int, grid_points: int | None = None) -> int:
        """Candidates of the search's largest batched call (before × fills)."""
        if self.method == "grid":
            return 0 if grid_points is None else grid_points
        if self.method == "de":  # scipy: ceil(pop / n_var) individuals per variable
            return max(1, math.ceil(self.pop_size / n_var)) * n_var
        return self.pop_size

    def _search_candidates(self, n_var: int, grid_points: int | None) -> tuple[int, str]:
        """Candidates the optimizer evaluates, and how that number is made (for the message)."""
        if self.method == "grid":
            return (0 if grid_points is None else grid_points), f"{_fmt(grid_points or 0)} grid points"
        p = self.batch(n_var)
        g = max(self.generations, 2) if self.method == "de" else self.generations
        return p * g, f"population {p} × {g} generations"

    def _polish_candidates(self, n_var: int) -> int:
        """Neighbours of one polish step: ±each variable and ± every amplitude exchange."""
        m = n_var // 2  # amplitude entries (n − 1), never more than half the variables
        return 2 * n_var + m * (m - 1)

    def moves(self, n_heights: int, n_var: int, grid_points: int | None = None) -> int:
        """Every move the design simulates: reference, search, polish, final, robustness."""
        cand, _ = self._search_candidates(n_var, grid_points)
        total = cand * n_heights + 2 * n_heights  # + the unshaped reference and the final point
        if self.polish:
            total += (POLISH_ITERATIONS * self._polish_candidates(n_var) + 1) * n_heights
        if self.robustness_points:
            total += 2 * (self.robustness_points + 1)
        return total

    def check(self, n_heights: int, n_var: int, duration_s: float, grid_points: int | None = None) -> None:
        """Refuse a design whose batches or total moves exceed :data:`MAX_EVALUATION_MOVES` /
        :data:`MAX_DESIGN_MOVES` (scaled for moves longer than :data:`REFERENCE_MOVE_S`)."""
        fills = f"{n_heights} fill{'s' if n_heights != 1 else ''}"
        batch = self.batch(n_var, grid_points) * n_heights
        if self.method != "grid" and batch > MAX_EVALUATION_MOVES:
            raise SloshshaperError(
                f"one generation would simulate {_fmt(batch)} moves (population {self.batch(n_var)} × "
                f"{fills}), above the limit of {_fmt(MAX_EVALUATION_MOVES)} per batch (~440 bytes "
                "each); lower the population or the number of fills"
            )
        step = self._polish_candidates(n_var) * n_heights
        if self.polish and step > MAX_EVALUATION_MOVES:
            raise SloshshaperError(
                f"one polish step would simulate {_fmt(step)} moves ({self._polish_candidates(n_var)} "
                f"neighbours × {fills}), above the limit of {_fmt(MAX_EVALUATION_MOVES)} per batch; "
                "drop the polish or use fewer impulses or fills"
            )
        total = self.moves(n_heights, n_var, grid_points)
        budget = design_move_budget(duration_s)
        if total > budget:
            _, how = self._search_candidates(n_var, grid_points)
            scale = (
                "" if budget == MAX_DESIGN_MOVES
                else f" for {duration_s:g} s moves ({_fmt(MAX_DESIGN_MOVES)} of {REFERENCE_MOVE_S:g} s)"
            )
            raise SloshshaperError(
                f"the design would simulate {_fmt(total)} moves ({how} × {fills}"
                f"{', polish' if self.polish else ''}), above the limit of {_fmt(budget)} moves{scale}; "
                "lower the population, the generations or the number of fills"
            )
