"""`DesignProblem`: what is designed, within which bounds, judged by which objective.

A candidate shaper of ``n`` impulses is the design vector (thesis §4.3/§4.4)

    x = (x_1, …, x_{n−1}, t_2, …, t_n [, Kp])

with ``t_1 = 0`` and Σ A = 1 always: ZV is ``(A_1, t_2)``, ZVD/DL ``(A_1, f_2, t_2, t_3)``.
The amplitude entries ``x_1 … x_{n−1}`` of the vector decode to the ``n`` amplitudes as

- ZV (``n = 2``): ``A_1 = x_1``, ``A_2 = 1 − x_1`` (the thesis §4.3 enumeration variable);
- ``n ≥ 3`` without ``allow_negative``: *stick-breaking*, ``x ∈ [0, 1]^{n−1}``,

      A_1 = x_1,   A_i = x_i (1 − Σ_{j<i} A_j)  (1 < i < n),   A_n = 1 − Σ_{j<n} A_j,

  so ``x_i`` (named ``f_i`` for i > 1) is the fraction of the still unassigned weight given
  to impulse ``i``. This maps the box onto the whole simplex {A ≥ 0, Σ A = 1} and
  ``A_n = Π_{i<n} (1 − x_i)`` is 0 only on the faces ``x_i = 1`` (measure zero). (Scaling
  ``x`` back onto the simplex when
  ``Σ x > 1``, as before, gave ``A_n = 0`` on half of the box, a flat face of degenerate
  2-impulse shapers the GA settled on.) :meth:`DesignProblem.encode` is the inverse;
- with ``allow_negative``: ``A_i = x_i`` for ``i < n`` (``x_i ∈ [−1, 1]``) and
  ``A_n = 1 − Σ_{i<n} x_i``: signed amplitudes have no simplex to break, every point of
  the box already is a distinct valid shaper, so no repair is needed.

Decoding a population (:meth:`DesignProblem.decode`) then rounds every time to the
controller's grid (0.01 s on the lab rig, thesis §4.3) and sorts the impulses by time
(a permutation of impulses is the same shaper), so the optimizers search a box and every
point of it is a valid shaper.

:meth:`DesignProblem.evaluate` takes a whole population ``X (P, n_var)``, builds every
candidate at every height the objective needs (P·H moves) and runs them through the
plant in ONE batched call; the unshaped reference at those heights is simulated once,
when the problem is built.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_in_range
from sloshshaper.design.degenerate import degenerate_mask
from sloshshaper.design.evaluation import Evaluation
from sloshshaper.design.limits import MAX_FILLS, MAX_IMPULSES, check_count
from sloshshaper.design.objectives import Objective
from sloshshaper.design.plants import METRIC_KEYS, Plant, as_plant
from sloshshaper.design.timing import (
    check_pair,
    default_max_duration_s,
    lowest_mode_period_s,
    resolve_time_bounds,
    unshaped_reference,
)

if TYPE_CHECKING:
    from sloshshaper.rig import Rig

__all__ = ["MAX_DURATION_S", "DesignProblem", "Evaluation"]

#: Default amplitude bounds of the ZV design (thesis §4.3: "unlikely outside 0.25 to 0.75").
ZV_AMPLITUDE_BOUNDS = (0.25, 0.75)
#: Longest simulated move, s: a whole population is simulated at once, so the batch
#: memory grows with the duration (1e9 s ran out of memory); 600 s is 100× the default.
MAX_DURATION_S = 600.0


def _amplitudes(x_free: np.ndarray, stick_breaking: bool) -> np.ndarray:
    """Free amplitude entries ``(P, n−1)`` → amplitudes ``(P, n)``, Σ = 1 (module docstring).

    ``stick_breaking``: ``A_1 = x_1``, ``A_i = x_i (1 − Σ_{j<i} A_j)``, ``A_n = 1 − Σ_{j<n} A_j``
    with ``x`` clipped to [0, 1]; otherwise ``A_i = x_i``, ``A_n = 1 − Σ x_i``.
    """
    if not stick_breaking:
        return np.column_stack([x_free, 1.0 - x_free.sum(axis=1)])
    frac = np.clip(x_free, 0.0, 1.0)
    # what is left before impulse i: Π_{j<i} (1 − x_j); A_i = x_i · left_i, A_n = left_n
    left = np.cumprod(np.column_stack([np.ones(frac.shape[0]), 1.0 - frac]), axis=1)
    amps = np.column_stack([frac * left[:, :-1], left[:, -1]])
    return amps / amps.sum(axis=1, keepdims=True)


@dataclass(frozen=True, eq=False)
class DesignProblem:
    """A shaper design problem: plant, design fill, parameterization, bounds, objective.

    Parameters
    ----------
    rig : Rig or LinearPlant
        The model every candidate is simulated on: a :class:`~sloshshaper.rig.Rig`
        (coupled simulator, :func:`~sloshshaper.simulate.simulate_batch`) or a
        :class:`~sloshshaper.design.LinearPlant` (closed-form eq. 1-5).
    fill_m : float, optional
        Design fill height, m; default the rig's fill. Must lie inside the tank.
    n_impulses : int, default 2
        2 is ZV (A_1, t_2), 3 is ZVD/DL (A_1, f_2, t_2, t_3; f_2 is the share of the rest that
        A_2 takes), more for custom shapers.
    objective : Objective, optional
        Default eq. 4-1 (:meth:`Objective.residual`) for 2 impulses, eq. 4-4 with the
        ZVD weights otherwise.
    allow_negative : bool, default False
        Let amplitudes be negative (and the last one, 1 − Σ, too).
    amplitude_bounds : (float, float), optional
        Bounds on each amplitude entry ``x_i`` of the design vector. Default (0.25, 0.75)
        for ZV (thesis §4.3, bounds on A_1), (0, 1) otherwise, (−1, 1) with ``allow_negative``
        (bounds on A_1 … A_{n−1}). With ``n ≥ 3`` and no negatives the entries are the
        stick-breaking fractions (module docstring), so the bounds must lie in [0, 1] and
        bound A_1 and the fraction of the remaining weight each later impulse takes.
    time_bounds_s : (float, float), optional
        Bounds on each free impulse time, s. Default ``(0.2, T_s,u)`` for ZV (thesis §4.3,
        ``T_s,u`` the unshaped settling time), ``(grid, 1.5 T_s,u)`` otherwise (the thesis's
        ZVD and DL of appendix C end before 1.3 s, about 1.2 T_s,u of its model).
    kp_bounds_v_per_m : (float, float), optional
        Make the controller gain Kp (V/m) a design variable within these bounds
        (thesis chapter 5, future work). The unshaped reference keeps the rig's Kp.
    duration_s : float, optional
        Simulated time of every move, s, in (0, 600] (:data:`MAX_DURATION_S`); None
        (default) is automatic: the rig's ``command.duration_s``, else a horizon that
        follows from the time bounds (:mod:`sloshshaper.design.timing`).
    time_resolution_s : float, optional
        Impulse-time grid, s; default the plant's (0.01 s on the lab rig); 0 = none.
    max_duration_s : float, optional
        Longest shaper, s (the high time bound at most this). Default for 3 or more
        impulses (:func:`~sloshshaper.design.timing.default_max_duration_s`): on a profile
        move, 1 period of the first mode at the design fill (the closed-form ZVD's length,
        the most time the design then adds to the move); on a step, 3 periods of the lowest
        design mode; none for ZV (thesis §4.3 window). The rule used is
        ``max_duration_rule``.

    Raises
    ------
    SloshshaperError
        Swapped or empty bounds, a fill or any evaluated height outside the tank, a
        duration outside (0, 600] s, a time window that cannot hold the impulses, an
        unshaped move with no residual.

    Examples
    --------
    >>> from sloshshaper.design import LinearPlant
    >>> p = DesignProblem(LinearPlant(), fill_m=0.04, time_bounds_s=(0.05, 0.4))
    >>> p.variable_names
    ('A1', 't2')
    >>> ev = p.evaluate(np.array([[0.5, 0.19], [0.5, 0.3]]))
    >>> bool(ev.objective[0] < ev.objective[1])
    True
    """

    rig: Rig | Plant
    fill_m: float | None = None
    n_impulses: int = 2
    objective: Objective | None = None
    allow_negative: bool = False
    amplitude_bounds: tuple[float, float] | None = None
    time_bounds_s: tuple[float, float] | None = None
    kp_bounds_v_per_m: tuple[float, float] | None = None
    duration_s: float | None = None
    time_resolution_s: float | None = None
    max_duration_s: float | None = None
    plant: Plant = field(init=False, repr=False)
    lowest_period_s: float = field(init=False, repr=False)
    max_duration_rule: str = field(init=False, repr=False)
    heights_m: np.ndarray = field(init=False, repr=False)
    unshaped: dict = field(init=False, repr=False)

    def __post_init__(self) -> None:
        plant = as_plant(self.rig)
        object.__setattr__(self, "plant", plant)
        n = check_count("n_impulses", self.n_impulses, 2, MAX_IMPULSES,
                        "impulses of a shaper: the polish's pairwise amplitude exchanges grow as n²")
        object.__setattr__(self, "n_impulses", n)
        object.__setattr__(self, "allow_negative", bool(self.allow_negative))
        fill = plant.nominal_fill_m if self.fill_m is None else self.fill_m
        lo_tank, hi_tank = plant.fill_limits_m
        fill = check_finite("design fill", fill)
        if not lo_tank < fill < hi_tank:
            raise SloshshaperError(
                f"design fill must be inside the tank, in ({lo_tank:g}, {hi_tank:g}) m, got {fill:g} m"
            )
        object.__setattr__(self, "fill_m", fill)
        obj = self.objective
        if obj is None:
            obj = Objective.residual() if self.n_impulses == 2 else Objective.zvd()
        if not isinstance(obj, Objective):
            raise SloshshaperError(f"objective must be an Objective, got {type(obj).__name__}")
        object.__setattr__(self, "objective", obj)
        heights = obj.heights(fill)
        bad = heights[(heights <= lo_tank) | (heights >= hi_tank)]
        if bad.size:
            raise SloshshaperError(
                f"evaluated fill heights must be inside the tank, in ({lo_tank:g}, {hi_tank:g}) m; "
                f"got {', '.join(f'{x:g}' for x in bad)} m"
            )
        heights.setflags(write=False)
        object.__setattr__(self, "heights_m", heights)
        if self.duration_s is not None:
            check_in_range("duration", self.duration_s, 0.0, MAX_DURATION_S, lo_open=True, unit="s")
        dt = plant.time_resolution_s if self.time_resolution_s is None else self.time_resolution_s
        dt = check_finite("time resolution", dt)
        if dt < 0.0:
            raise SloshshaperError(f"time resolution must be >= 0 s, got {dt:g}")
        object.__setattr__(self, "time_resolution_s", dt)
        if self.amplitude_bounds is not None:
            object.__setattr__(
                self, "amplitude_bounds", check_pair("amplitude bounds", self.amplitude_bounds, "")
            )
        if self.time_bounds_s is not None:
            tb = check_pair("time bounds", self.time_bounds_s, "s")
            if tb[0] < 0.0:
                raise SloshshaperError(f"time bounds must be >= 0 s, got low {tb[0]:g} s")
            object.__setattr__(self, "time_bounds_s", tb)
        if self.kp_bounds_v_per_m is not None:
            kb = check_pair("Kp bounds", self.kp_bounds_v_per_m, "V/m")
            if kb[0] <= 0.0:
                raise SloshshaperError(f"Kp bounds must be > 0 V/m, got low {kb[0]:g}")
            if plant.nominal_kp is None:
                raise SloshshaperError(
                    f"the {plant.label} has no controller gain, so Kp cannot be a design variable"
                )
            object.__setattr__(self, "kp_bounds_v_per_m", kb)
        # unshaped reference at every height (again below if the automatic horizon grows)
        auto = self.duration_s is None
        period = lowest_mode_period_s(plant, heights)
        object.__setattr__(self, "lowest_period_s", period)
        max_dur = self._max_duration(plant, heights)
        known = self.time_bounds_s[1] if self.time_bounds_s is not None else (max_dur or 0.0)
        first = plant.horizon_s(known) if auto else float(self.duration_s)  # type: ignore[arg-type]
        ref = unshaped_reference(plant, heights, first)
        object.__setattr__(self, "unshaped", ref)
        # resolve default bounds now that T_s,u is known
        tsu = float(ref["settling_time_s"][0])
        if self.amplitude_bounds is None:
            if self.allow_negative:
                ab = (-1.0, 1.0)
            elif self.n_impulses == 2:
                ab = ZV_AMPLITUDE_BOUNDS
            else:
                ab = (0.0, 1.0)
            object.__setattr__(self, "amplitude_bounds", ab)
        elif not self.allow_negative and self.amplitude_bounds[0] < 0.0:
            raise SloshshaperError(
                f"amplitude bounds reach {self.amplitude_bounds[0]:g} < 0; pass allow_negative=True "
                "to design shapers with negative impulses"
            )
        elif self._stick_breaking and self.amplitude_bounds[1] > 1.0:
            raise SloshshaperError(
                f"amplitude bounds reach {self.amplitude_bounds[1]:g} > 1; with {self.n_impulses} "
                "non-negative impulses they bound fractions of the remaining weight, in [0, 1]"
            )
        tb, rule = resolve_time_bounds(self.time_bounds_s, max_dur, self.max_duration_rule,
                                       given_max=self.max_duration_s is not None,
                                       n_impulses=self.n_impulses, dt=dt, tsu_s=tsu)
        object.__setattr__(self, "time_bounds_s", tb)
        object.__setattr__(self, "max_duration_rule", rule)
        tlo, thi = self.time_bounds_s  # type: ignore[misc]
        if dt > 0.0 and math.floor(thi / dt + 1e-9) < math.ceil(tlo / dt - 1e-9):
            raise SloshshaperError(
                f"time bounds {tlo:g}..{thi:g} s hold no point of the {dt:g} s controller grid"
            )
        duration = plant.horizon_s(thi) if auto else first
        duration = check_in_range("duration", duration, 0.0, MAX_DURATION_S, lo_open=True, unit="s")
        if thi >= duration:
            raise SloshshaperError(
                f"time bounds reach {thi:g} s but each move is simulated for {duration:g} s; "
                "lower the high bound or raise the duration (or leave it out: automatic)"
            )
        object.__setattr__(self, "duration_s", duration)
        if duration != first:
            object.__setattr__(self, "unshaped", unshaped_reference(plant, heights, duration))

    def _max_duration(self, plant: Plant, heights: np.ndarray) -> float | None:
        """The longest shaper, s: ``max_duration_s``, else the default rule (:mod:`.timing`)."""
        if self.max_duration_s is not None:
            object.__setattr__(self, "max_duration_rule", "given (max_duration_s)")
            return check_in_range("max_duration_s", self.max_duration_s, 0.0, MAX_DURATION_S,
                                  lo_open=True, unit="s")
        value, rule = default_max_duration_s(plant, heights, self.n_impulses)
        object.__setattr__(self, "max_duration_rule", rule)
        return value

    # ------------------------------------------------------------ variables
    @property
    def n_var(self) -> int:
        """Number of design variables."""
        return 2 * (self.n_impulses - 1) + (self.kp_bounds_v_per_m is not None)

    @property
    def variable_names(self) -> tuple[str, ...]:
        """Names of the design variables: ``A1`` (and ``A2..`` with signed amplitudes) or, for
        the stick-breaking entries of ``n ≥ 3`` non-negative impulses, ``f2..f{n−1}`` (the
        fraction of the still unassigned weight, module docstring), then ``t2..tn`` [, ``Kp``]."""
        n = self.n_impulses
        amp = [f"f{i}" if (self._stick_breaking and i > 1) else f"A{i}" for i in range(1, n)]
        names = amp + [f"t{i}" for i in range(2, n + 1)]
        if self.kp_bounds_v_per_m is not None:
            names.append("Kp")
        return tuple(names)

    @property
    def variable_kinds(self) -> tuple[str, ...]:
        """``"amplitude"``, ``"time"`` or ``"gain"`` for each design variable."""
        m = self.n_impulses - 1
        return ("amplitude",) * m + ("time",) * m + (("gain",) if self.kp_bounds_v_per_m is not None else ())

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds of x."""
        return self._bound(0)

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds of x."""
        return self._bound(1)

    def _bound(self, i: int) -> np.ndarray:
        n = self.n_impulses - 1
        b = [self.amplitude_bounds[i]] * n + [self.time_bounds_s[i]] * n  # type: ignore[index]
        if self.kp_bounds_v_per_m is not None:
            b.append(self.kp_bounds_v_per_m[i])
        return np.array(b, dtype=np.float64)

    @property
    def n_heights(self) -> int:
        return int(self.heights_m.size)

    @property
    def unshaped_settling_time_s(self) -> float:
        return float(self.unshaped["settling_time_s"][0])

    # --------------------------------------------------------------- decode
    @property
    def _stick_breaking(self) -> bool:
        return self.n_impulses >= 3 and not self.allow_negative

    def decode(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Population ``X (P, n_var)`` → amplitudes (P, n), times (P, n) (grid, ascending), kp (P,).

        Amplitudes by the module docstring's rule (stick-breaking for ``n ≥ 3`` without
        negatives), times rounded to the controller grid (never above the high time
        bound: a time that would round past it takes the last grid point below it),
        impulses sorted by time.

        Parameters
        ----------
        X : (P, n_var) or (n_var,) array_like
            Design vectors (one vector is a population of one); entries outside the bounds
            are clipped onto them.

        Returns
        -------
        amplitudes : (P, n) ndarray
            Impulse amplitudes, each row Σ = 1.
        times : (P, n) ndarray
            Impulse times, s, on the controller grid, ascending, the first 0.
        kp : (P,) ndarray or None
            Controller gains, V/m, when Kp is designed.

        Raises
        ------
        SloshshaperError
            If the vectors do not have ``n_var`` entries.
        """
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        if X.shape[1] != self.n_var:
            raise SloshshaperError(
                f"design vectors must have {self.n_var} entries {self.variable_names}, got {X.shape[1]}"
            )
        X = np.clip(X, self.lower, self.upper)
        m = self.n_impulses - 1
        amps = _amplitudes(X[:, :m], self._stick_breaking)
        times = np.column_stack([np.zeros(X.shape[0]), X[:, m : 2 * m]])
        dt = self.time_resolution_s
        if dt:
            # to the nearest grid point inside the time bounds: a high bound off the grid
            # (one period, 0.6718 s) must not round up past itself (to 0.68 s)
            top = math.floor(self.time_bounds_s[1] / dt + 1e-9) * dt  # type: ignore[index]
            times = np.minimum(np.round(times / dt) * dt, top)
            times = np.round(times, 9)
        order = np.argsort(times, axis=1, kind="stable")
        # t_1 = 0 must stay first: the zero column sorts first (times >= 0, stable sort)
        times = np.take_along_axis(times, order, axis=1)
        amps = np.take_along_axis(amps, order, axis=1)
        kp = X[:, -1].copy() if self.kp_bounds_v_per_m is not None else None
        return amps, times, kp

    def encode(
        self, amplitudes: Sequence[float] | np.ndarray, times_s: Sequence[float] | np.ndarray,
        kp_v_per_m: float | None = None,
    ) -> np.ndarray:
        """Design vector ``x`` of one shaper: the inverse of :meth:`decode` (up to sorting/grid).

        Parameters
        ----------
        amplitudes : (n,) array_like
            Amplitudes, Σ = 1 (≥ 0 unless ``allow_negative``), in the order of ``times_s``.
        times_s : (n,) array_like
            Impulse times, s, the first 0.
        kp_v_per_m : float, optional
            Controller gain, V/m, when Kp is designed.

        Returns
        -------
        (n_var,) ndarray
            ``(x_1 … x_{n−1}, t_2 … t_n [, Kp])``; for stick-breaking
            ``x_i = A_i / (1 − Σ_{j<i} A_j)`` (0 when nothing is left to assign).

        Raises
        ------
        SloshshaperError
            Wrong number of impulses, Σ A ≠ 1, a negative amplitude without
            ``allow_negative``, t_1 ≠ 0, a missing or extra Kp, or a point outside the bounds.

        Examples
        --------
        >>> from sloshshaper.design import LinearPlant
        >>> p = DesignProblem(LinearPlant(), n_impulses=3)
        >>> x = p.encode([0.2, 0.2, 0.6], [0.0, 0.3, 0.6])
        >>> x.round(3).tolist()
        [0.2, 0.25, 0.3, 0.6]
        >>> p.decode(x)[0].round(3).tolist()
        [[0.2, 0.2, 0.6]]
        """
        n = self.n_impulses
        a = np.asarray(amplitudes, dtype=np.float64).ravel()
        t = np.asarray(times_s, dtype=np.float64).ravel()
        if a.size != n or t.size != n:
            raise SloshshaperError(
                f"encode needs {n} amplitudes and {n} times, got {a.size} and {t.size}"
            )
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(t))):
            raise SloshshaperError("amplitudes and times must be finite numbers")
        if abs(a.sum() - 1.0) > 1e-9:
            raise SloshshaperError(f"amplitudes must sum to 1, got {a.sum():.12g}")
        if not self.allow_negative and np.any(a < 0.0):
            raise SloshshaperError(
                f"amplitudes must be >= 0 without allow_negative, got {', '.join(f'{v:g}' for v in a)}"
            )
        if t[0] != 0.0:
            raise SloshshaperError(f"the first impulse time must be 0 s, got {t[0]:g} s")
        if (kp_v_per_m is None) != (self.kp_bounds_v_per_m is None):
            raise SloshshaperError(
                "give kp_v_per_m exactly when Kp is a design variable (kp_bounds_v_per_m set)"
            )
        if self._stick_breaking:
            left = 1.0 - np.concatenate([[0.0], np.cumsum(a[: n - 2])])
            x_a = np.where(left > 1e-15, a[: n - 1] / np.where(left > 1e-15, left, 1.0), 0.0)
            x_a = np.clip(x_a, 0.0, 1.0)
        else:
            x_a = a[: n - 1]
        x = np.concatenate([x_a, t[1:], [] if kp_v_per_m is None else [float(kp_v_per_m)]])
        tol = 1e-9
        out = (x < self.lower - tol) | (x > self.upper + tol)
        if np.any(out):
            names = [nm for nm, o in zip(self.variable_names, out, strict=True) if o]
            raise SloshshaperError(
                f"the shaper lies outside the design bounds in {', '.join(names)} "
                f"(x = {', '.join(f'{v:g}' for v in x)}, "
                f"low {self.lower.tolist()}, high {self.upper.tolist()})"
            )
        return np.clip(x, self.lower, self.upper)

    def shaper(self, x: np.ndarray):
        """The :class:`~sloshshaper.shapers.Shaper` of one design vector (coincident impulses merged).

        Parameters
        ----------
        x : (n_var,) array_like
            The design vector (decoded by :meth:`decode`).

        Returns
        -------
        Shaper
            Impulses closer than half the time resolution merged, zero amplitudes dropped,
            the last amplitude set so Σ A = 1; ``allow_negative`` when an amplitude is < 0.
        """
        from sloshshaper.shapers import Shaper

        a, t, _ = self.decode(np.asarray(x, dtype=np.float64)[None, :])
        a, t = a[0], t[0]
        out_a: list[float] = []
        out_t: list[float] = []
        tol = max(self.time_resolution_s, 1e-9) * 0.5
        for ai, ti in zip(a.tolist(), t.tolist(), strict=True):
            if out_t and ti - out_t[-1] < tol:
                out_a[-1] += ai
            else:
                out_t.append(ti)
                out_a.append(ai)
        keep = [i for i in range(len(out_a)) if i == 0 or abs(out_a[i]) > 1e-12]
        amps = np.array([out_a[i] for i in keep])
        amps[-1] = 1.0 - amps[:-1].sum() if amps.size > 1 else 1.0
        return Shaper(amps, [out_t[i] for i in keep], allow_negative=bool(np.any(amps < 0.0)))

    # ------------------------------------------------------------- evaluate
    def simulate(
        self, amplitudes: np.ndarray, times: np.ndarray, kp: np.ndarray | None, heights_m: np.ndarray
    ) -> dict[str, np.ndarray]:
        """Every shaper (P, n) at every height (H,) in one plant call → (P, H) metric arrays.

        Parameters
        ----------
        amplitudes, times : (P, n) ndarray
            The decoded shapers (times in s).
        kp : (P,) ndarray or None
            Controller gain of each shaper, V/m (None: the plant's).
        heights_m : (H,) ndarray
            Fill heights to simulate every shaper at, m.

        Returns
        -------
        dict of str to (P, H) ndarray
            Every metric of :data:`~sloshshaper.design.plants.METRIC_KEYS` and ``settled``.
        """
        P = amplitudes.shape[0]
        H = heights_m.size
        A = np.repeat(amplitudes, H, axis=0)
        T = np.repeat(times, H, axis=0)
        fills = np.tile(heights_m, P)
        K = None if kp is None else np.repeat(kp, H)
        out = self.plant.run_batch(A, T, fills, K, self.duration_s)
        keys = (*METRIC_KEYS, "settled", *(("added_time_s",) if "added_time_s" in out else ()))
        return {k: np.asarray(out[k]).reshape(P, H) for k in keys}

    def evaluate(self, X: np.ndarray) -> Evaluation:
        """Objective, terms, constraints and metrics of a whole population ``X (P, n_var)``.

        One plant call simulates all P candidates at all H heights (P·H moves).

        Parameters
        ----------
        X : (P, n_var) array_like
            The population of design vectors.

        Returns
        -------
        Evaluation
            Objective, terms, feasibility, multi-objective values and constraints, metrics
            and decoded shapers of the P candidates.
        """
        amps, times, kp = self.decode(X)
        metrics = self.simulate(amps, times, kp, np.asarray(self.heights_m))
        metrics["degenerate"] = degenerate_mask(amps, times, self.lowest_period_s)
        J, terms, feasible = self.objective.terms(metrics, self.unshaped, self.heights_m)  # type: ignore[union-attr]
        F, G = self.objective.multi(metrics, self.unshaped)  # type: ignore[union-attr]
        return Evaluation(
            objective=J,
            terms=terms,
            feasible=feasible,
            F=F,
            G=G,
            metrics=metrics,
            amplitudes=amps,
            times_s=times,
            kp_v_per_m=kp,
            moves=int(amps.shape[0] * self.heights_m.size),
        )

    def sweep(self, x: np.ndarray, heights_m: np.ndarray) -> tuple[dict, dict]:
        """Metrics of the design ``x`` and of the unshaped move at each of ``heights_m`` (one call).

        Parameters
        ----------
        x : (n_var,) array_like
            The design vector.
        heights_m : (H,) array_like
            Fill heights, m, each strictly inside the plant's fill limits.

        Returns
        -------
        shaped, unshaped : dict of str to (H,) ndarray
            The metrics of the design and of the unshaped move at each height — the
            robustness curve of thesis Fig. 4-10/4-12.

        Raises
        ------
        SloshshaperError
            If a height is not inside the tank (``plant.fill_limits_m``), or ``x`` does not
            have ``n_var`` entries.
        """
        h = np.asarray(heights_m, dtype=np.float64)
        if h.size > MAX_FILLS + 1:  # each fill needs its own liquid modes; + 1 for the design fill
            raise SloshshaperError(
                f"sweep over {h.size} fills exceeds the limit of {MAX_FILLS + 1} (heights_m)"
            )
        lo, hi = self.plant.fill_limits_m
        if np.any((h <= lo) | (h >= hi)):
            raise SloshshaperError(f"sweep heights must be inside the tank, in ({lo:g}, {hi:g}) m")
        a, t, kp = self.decode(np.asarray(x, dtype=np.float64)[None, :])
        n = a.shape[1]
        A = np.vstack([a, np.eye(1, n)])  # shaped, then unshaped (1 @ 0 padded with zeros)
        T = np.vstack([t, np.zeros((1, n))])
        T[1, 1:] = t[0, 1:]
        K = None if kp is None else np.array([kp[0], self.plant.nominal_kp or kp[0]])
        m = self.simulate(A, T, K, h)
        return ({k: v[0] for k, v in m.items()}, {k: v[1] for k, v in m.items()})
