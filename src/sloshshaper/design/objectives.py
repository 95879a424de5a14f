"""Design objectives of thesis chapter 4, computed for whole populations at once.

Notation: ``R(h)`` is the residual slosh of a shaped move at fill ``h`` (max |η| at the
wall after the cart's settling time, DESIGN.md "Metrics"), ``R_u(h)`` the same for the
unshaped move, ``T_s`` the settling time at the design fill ``h_d``.

Three scalar modes (:class:`Objective` ``mode``):

``"residual"`` — thesis eq. 4-1, the ZV performance index of §4.3:

    J = R(h_d)                                    [m]

``"weighted"`` — thesis eq. 4-4 (ZVD §4.4.1, DL §4.5), heights ``c_i h_d``:

    J = Σ_i k_i R(c_i h_d) / R_u(c_i h_d) + k_{m+1} (T_s − T_s,u) / T_s,u

with ``c = (1, 0.75, 0.5)`` and ``k = (3, 2, 2, 1)`` for ZVD, ``(3, 1, 1, 0.5)`` for DL.

``"band"`` — robustness over a fill range ``[h_lo, h_hi]`` sampled at ``band_points``
equally spaced heights ``h_j`` (a production line whose tank empties over the cycle,
thesis §4.3.3), four weights (default :data:`BAND_WEIGHTS`, k = (1, 2, 1, 0.5), for every
shaper family):

    J = k_1 R(h_d)/R_u(h_d) + k_2 max_j R(h_j) / max_j R_u(h_j)
        + k_3 mean_j R(h_j) / mean_j R_u(h_j) + k_4 (T_s − T_s,u) / T_s,u

The band's worst and mean are of the residuals themselves, in metres, each divided by
one constant (the unshaped move's worst and mean over the same fills) only to make the
weights dimensionless: the worst-case term is minimized where the worst residual over
the band, in metres, is least. (Dividing each fill by its own unshaped residual, as
before, weighed the fills unequally: on belt-servo the unshaped trapezoid leaves 143 mm
at 0.08 m and 95 mm at 0.12 m, so a ratio-optimal design left its largest residual, 14 mm
at 0.08 m with one period's length, above the closed-form ZVD's — the absolute worst a
user reads off the band was not what was minimized.)

Time term. For a step (the thesis) it is the settling-time increase above. For a profile
move (:class:`~sloshshaper.design.RigPlant` with a profile) it is ``ΔT / T_s,u`` with
``ΔT`` the time the shaped move adds to the end of the unshaped one (the plant's
``added_time_s``), not the shaper's own length; the term is then named
``added_time_ratio`` (``settling_increase_ratio`` for a step).

Constraints. A peak-slosh (deflection-limiting) limit ``P`` on the largest surface
elevation over the whole move (thesis §4.5) at the design fill — or, with
``peak_scope="all"``, at every evaluated fill —, a spill (peak above the freeboard
of that fill) at any evaluated fill, an unsettled move and a degenerate shaper (a
near-step plus a late nudge, :mod:`sloshshaper.design.degenerate`) are *violations*. The limit
is a design-fill requirement by default because the freeboard, which is what a spill
limit protects, grows as the tank empties: holding a lower fill to the same number is
stricter than the physics asks (and the thesis applied it at the design fill). In
the scalar modes each adds a penalty (thesis §4.5: "a penalty is applied to the
objective function")

    penalty = s · (1 + max(0, peak − P) / P)  for the peak,  s  for a spill,  s  for no settling,
              s  for a degenerate shaper,

with ``s`` = 1 m in mode ``"residual"`` and ``10 Σ k`` otherwise, so every feasible
design beats every infeasible one; in the multi-objective mode they are hard
constraints ``g ≤ 0`` (:meth:`Objective.multi`).
"""

from __future__ import annotations

from collections.abc import Sequence, Sized
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.design.limits import MAX_FILLS, check_count

__all__ = [
    "BAND_WEIGHTS",
    "DL_WEIGHTS",
    "HEIGHT_FACTORS",
    "MAX_WEIGHT",
    "MIN_BAND_POINTS",
    "ZVD_WEIGHTS",
    "Objective",
]

#: Thesis eq. 4-4 height factors c = (1, 0.75, 0.5).
HEIGHT_FACTORS: tuple[float, ...] = (1.0, 0.75, 0.5)
#: Thesis §4.4.2 weights for the ZVD design, k = (3, 2, 2, 1).
ZVD_WEIGHTS: tuple[float, ...] = (3.0, 2.0, 2.0, 1.0)
#: Thesis §4.5 weights for the deflection-limiting design, k = (3, 1, 1, 0.5).
DL_WEIGHTS: tuple[float, ...] = (3.0, 1.0, 1.0, 0.5)
#: Default weights of the fill-band objective (mode ``"band"``), k = (1, 2, 1, 0.5) on the
#: design-fill ratio, the band's worst and mean residual (each over the unshaped one), and
#: the time term. Not a thesis number (the thesis has no band objective): a band is asked for
#: robustness, so its worst case counts most (twice the mean), the design fill — one of the
#: band's fills — counts like the mean, not eq. 4-4's 3 (with k_1 = 3 the belt-servo ZVD over
#: 0.08..0.12 m was a design-fill shaper, 4.6 mm at 0.12 m but 15.5 mm at 0.08 m, above the
#: closed-form ZVD's 14.05 mm), and time gets the thesis's DL weight (k_4 = 0.5, §4.5).
#: Used by :meth:`Objective.band` and by every family's ``build_problem(fill_range_m=...)``.
BAND_WEIGHTS: tuple[float, ...] = (1.0, 2.0, 1.0, 0.5)

#: Fewest fills a band is sampled at. Between two samples a shaper can hide a notch: the
#: three points of eq. 4-4 let a near-step plus a late nudge score well (issue 13), and a
#: band of 7 samples spaced (hi − lo)/6 holds the ends, the middle and two points on each
#: side, enough to see the whole residual curve of a ZV-family shaper over a ±20 % band.
MIN_BAND_POINTS = 7

#: Largest accepted objective weight: weights are ratios between the terms of the objective,
#: so [0, 1e6] holds every useful one; 1e308 overflowed the objective to nan.
MAX_WEIGHT = 1e6

_MODES = ("residual", "weighted", "band")


def _floats(name: str, values: Sequence[float]) -> tuple[float, ...]:
    try:
        out = tuple(check_finite(f"{name}[{i}]", v) for i, v in enumerate(values))
    except TypeError:
        raise SloshshaperError(f"{name} must be a sequence of numbers, got {values!r}") from None
    return out


@dataclass(frozen=True)
class Objective:
    """A batched design objective (see the module docstring for the maths).

    Parameters
    ----------
    mode : {"residual", "weighted", "band"}
        Eq. 4-1, eq. 4-4, or fill-band robustness.
    weights : sequence of float
        ``"weighted"``: ``len(height_factors) + 1`` weights (the last on the settling-time
        increase); ``"band"``: 4 weights; ``"residual"``: ignored. Each in [0, :data:`MAX_WEIGHT`],
        not all 0.
    height_factors : sequence of float
        Factors ``c_i`` of the design fill for ``"weighted"``, each > 0.
    fill_range_m : (float, float), optional
        ``(h_lo, h_hi)`` in m for ``"band"``; ``h_lo < h_hi``.
    band_points : int, default 11
        Heights sampled in the band (≥ :data:`MIN_BAND_POINTS` = 7).
    peak_limit_m : float, optional
        Peak-slosh limit, m (> 0); None for no limit.
    peak_objective : bool, default False
        In the multi-objective mode, add the peak slosh as an objective (the
        peak-vs-move-time trade-off of a deflection-limiting design).
    peak_scope : {"design", "all"}, default "design"
        Where the peak limit (and the peak objective) applies: the design fill only, or
        every evaluated fill. Spill is checked at every evaluated fill either way.

    Raises
    ------
    SloshshaperError
        An unknown mode or peak scope; weights that are not finite, of the wrong count for
        the mode, negative or all 0; height factors that are not > 0 and distinct; a band
        without a fill range (or a fill range outside the band mode), a fill range not
        > 0 m or with low ≥ high; fewer than 7 band points; a peak limit not > 0 m.

    Examples
    --------
    >>> Objective.zvd().weights
    (3.0, 2.0, 2.0, 1.0)
    >>> Objective.zvd().heights(0.05).tolist()
    [0.05, 0.0375, 0.025]
    """

    mode: str = "weighted"
    weights: tuple[float, ...] = ZVD_WEIGHTS
    height_factors: tuple[float, ...] = HEIGHT_FACTORS
    fill_range_m: tuple[float, float] | None = None
    band_points: int = 11
    peak_limit_m: float | None = None
    peak_objective: bool = False
    peak_scope: str = "design"

    def __post_init__(self) -> None:
        if self.peak_scope not in ("design", "all"):
            raise SloshshaperError(f"peak scope must be 'design' or 'all', got {self.peak_scope!r}")
        if self.mode not in _MODES:
            raise SloshshaperError(f"objective mode must be one of {', '.join(_MODES)}, got {self.mode!r}")
        for name, param, values in (
            ("height factors", "heights", self.height_factors), ("weights", "weights", self.weights)
        ):
            if isinstance(values, Sized) and len(values) > MAX_FILLS + 1:
                raise SloshshaperError(
                    f"{len(values)} {name} ({param}) exceed the limit of {MAX_FILLS} fills (+1 weight "
                    "for the settling time): every fill multiplies each generation's moves"
                )
        w = _floats("weights", self.weights)
        c = _floats("height factors", self.height_factors)
        if any(x <= 0.0 for x in c) or not c:
            raise SloshshaperError(
                f"height factors must be > 0 (fractions of the design fill), got {list(c)}"
            )
        if len(set(c)) != len(c):
            raise SloshshaperError(f"height factors must be distinct, got {list(c)}")
        if self.mode == "weighted" and len(w) != len(c) + 1:
            raise SloshshaperError(
                f"weights must have {len(c) + 1} values (k1..k{len(c)} for the heights "
                f"{','.join(f'{x:g}' for x in c)} and k{len(c) + 1} for the settling-time increase), "
                f"got {len(w)}: {','.join(f'{x:g}' for x in w)}"
            )
        if self.mode == "band" and len(w) != 4:
            raise SloshshaperError(
                "weights must have 4 values with a fill range (design height, worst over the band, "
                f"mean over the band, settling-time increase), got {len(w)}: {','.join(f'{x:g}' for x in w)}"
            )
        if self.mode != "residual":
            if any(x < 0.0 for x in w):
                raise SloshshaperError(f"weights must be >= 0, got {','.join(f'{x:g}' for x in w)}")
            if any(x > MAX_WEIGHT for x in w):
                raise SloshshaperError(
                    f"objective weights (weights) must each be in [0, {MAX_WEIGHT:g}], "
                    f"got {','.join(f'{x:g}' for x in w)}"
                )
            if not any(x > 0.0 for x in w):
                raise SloshshaperError("at least one weight must be > 0, got all zeros")
        if self.mode == "band":
            if self.fill_range_m is None:
                raise SloshshaperError("objective mode 'band' needs a fill range (h_lo, h_hi) in m")
            lo, hi = _floats("fill range", self.fill_range_m)
            if lo <= 0.0 or hi <= 0.0:
                raise SloshshaperError(f"fill range must be > 0 m, got {lo:g}:{hi:g}")
            if lo >= hi:
                raise SloshshaperError(
                    f"fill range low {lo:g} m must be below high {hi:g} m. Did you swap the bounds?"
                )
            object.__setattr__(self, "fill_range_m", (lo, hi))
        elif self.fill_range_m is not None:
            raise SloshshaperError("a fill range needs objective mode 'band'")
        band_points = check_count(
            "band_points", self.band_points, MIN_BAND_POINTS, MAX_FILLS,
            "fills of the band: each multiplies every generation's moves and needs its own liquid modes",
        )
        if self.peak_limit_m is not None:
            object.__setattr__(self, "peak_limit_m", check_positive("peak limit", self.peak_limit_m, "m"))
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "height_factors", c)
        object.__setattr__(self, "band_points", band_points)
        object.__setattr__(self, "peak_objective", bool(self.peak_objective))

    # ----------------------------------------------------------- constructors
    @classmethod
    def residual(cls, *, peak_limit_m: float | None = None) -> Objective:
        """Thesis eq. 4-1: residual slosh at the design fill (the ZV index of §4.3).

        Parameters
        ----------
        peak_limit_m : float, optional
            Peak-slosh limit, m (> 0); None for no limit.

        Returns
        -------
        Objective
            Mode ``"residual"``.
        """
        return cls(mode="residual", weights=(1.0,), height_factors=(1.0,), peak_limit_m=peak_limit_m)

    @classmethod
    def zvd(cls, **kw) -> Objective:
        """Thesis eq. 4-4 with k = (3, 2, 2, 1), c = (1, 0.75, 0.5) (§4.4.2).

        Parameters
        ----------
        **kw
            Further :class:`Objective` fields (``peak_limit_m``, ``peak_objective``,
            ``peak_scope``).

        Returns
        -------
        Objective
            Mode ``"weighted"`` with the ZVD weights and height factors.
        """
        return cls(mode="weighted", weights=ZVD_WEIGHTS, height_factors=HEIGHT_FACTORS, **kw)

    @classmethod
    def dl(cls, peak_limit_m: float = 0.01, **kw) -> Objective:
        """Thesis §4.5: eq. 4-4 with k = (3, 1, 1, 0.5) and a peak-slosh limit (default 1 cm).

        Parameters
        ----------
        peak_limit_m : float, default 0.01
            Peak-slosh limit, m (> 0).
        **kw
            Further :class:`Objective` fields (``peak_objective``,
            ``peak_scope``).

        Returns
        -------
        Objective
            Mode ``"weighted"`` with the DL weights, height factors and peak limit.
        """
        return cls(
            mode="weighted",
            weights=DL_WEIGHTS,
            height_factors=HEIGHT_FACTORS,
            peak_limit_m=peak_limit_m,
            **kw,
        )

    @classmethod
    def band(
        cls, lo_m: float, hi_m: float, *, weights: Sequence[float] = BAND_WEIGHTS, band_points: int = 11,
        **kw: Any,
    ) -> Objective:
        """Fill-range robustness: design height, worst and mean over ``[lo_m, hi_m]``, settling.

        Default weights :data:`BAND_WEIGHTS` = (1, 2, 1, 0.5).

        Parameters
        ----------
        lo_m, hi_m : float
            The fill band, m; 0 < ``lo_m`` < ``hi_m``.
        weights : sequence of float, default BAND_WEIGHTS
            4 weights: design height (ratio to unshaped), worst and mean residual over the
            band (each over the unshaped move's), time term (module docstring).
        band_points : int, default 11
            Heights sampled in the band (≥ :data:`MIN_BAND_POINTS`).
        **kw
            Further :class:`Objective` fields (``peak_limit_m``, ``peak_objective``,
            ``peak_scope``).

        Returns
        -------
        Objective
            Mode ``"band"``.
        """
        return cls(
            mode="band", weights=tuple(weights), fill_range_m=(lo_m, hi_m), band_points=band_points, **kw
        )

    # ---------------------------------------------------------------- heights
    def heights(self, fill_m: float) -> np.ndarray:
        """Fills to simulate, m; index 0 is always the design fill.

        Parameters
        ----------
        fill_m : float
            The design fill, m.

        Returns
        -------
        (H,) ndarray
            The design fill, then c_i · fill for each factor ≠ 1 (weighted), or the band's
            sampled fills other than the design fill (band), m; rounded to 1e-12 m.
        """
        h = float(fill_m)
        if self.mode == "residual":
            extra: list[float] = []
        elif self.mode == "weighted":
            extra = [c * h for c in self.height_factors if c != 1.0]
        else:
            lo, hi = self.fill_range_m  # type: ignore[misc]
            extra = [x for x in np.linspace(lo, hi, self.band_points).tolist() if abs(x - h) > 1e-12]
        return np.round(np.array([h, *extra], dtype=np.float64), 12)

    def _weighted_index(self) -> list[int]:
        """Height index of each c_i (weighted mode), following :meth:`heights`' order."""
        idx, nxt = [], 1
        for c in self.height_factors:
            if c == 1.0:
                idx.append(0)
            else:
                idx.append(nxt)
                nxt += 1
        return idx

    def _band_index(self, heights: np.ndarray) -> np.ndarray:
        lo, hi = self.fill_range_m  # type: ignore[misc]
        return np.flatnonzero((heights >= lo - 1e-12) & (heights <= hi + 1e-12))

    def scoped_peak(self, metrics: dict[str, np.ndarray]) -> np.ndarray:
        """Peak slosh (P,) the limit applies to: design fill (column 0) or max over fills, m.

        Parameters
        ----------
        metrics : dict of str to (P, H) ndarray
            Candidate metrics; ``peak_slosh_m`` is read, m.

        Returns
        -------
        (P,) ndarray
            Peak slosh at the design fill (``peak_scope="design"``) or the max over fills, m.
        """
        peaks = np.asarray(metrics["peak_slosh_m"], dtype=np.float64)
        return peaks[:, 0] if self.peak_scope == "design" else np.max(peaks, axis=1)

    def penalty_scale(self) -> float:
        """``s`` of the module docstring.

        Returns
        -------
        float
            1 for the residual mode, else 10 · Σ weights.
        """
        return 1.0 if self.mode == "residual" else 10.0 * float(sum(self.weights))

    # ------------------------------------------------------------- constraints
    def violations(self, metrics: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Per-candidate constraint values from (P, H) metrics; each feasible when ≤ 0.

        ``peak_excess_m`` = peak − limit at the design fill (``peak_scope="design"``) or
        the max over heights (``"all"``), −inf without a limit; ``spill`` and
        ``unsettled`` are 1.0 when any height spills / never settles.

        Parameters
        ----------
        metrics : dict of str to (P, H) ndarray
            Candidate metrics: ``peak_slosh_m`` (m), ``spill`` and ``settled``.

        Returns
        -------
        dict of str to (P,) ndarray
            ``peak_excess_m`` (m), ``spill``, ``unsettled`` and ``degenerate`` (0.0 or 1.0;
            ``metrics["degenerate"]`` (P,), :mod:`sloshshaper.design.degenerate`, when given).
        """
        peak = self.scoped_peak(metrics)
        if self.peak_limit_m is None:
            excess = np.full(peak.shape, -np.inf)
        else:
            excess = peak - self.peak_limit_m
        deg = metrics.get("degenerate")
        return {
            "peak_excess_m": excess,
            "spill": np.any(metrics["spill"], axis=1).astype(float),
            "unsettled": (~np.all(metrics["settled"], axis=1)).astype(float),
            "degenerate": np.zeros(peak.shape) if deg is None else np.asarray(deg, dtype=float).ravel(),
        }

    # ------------------------------------------------------------------ scalar
    def terms(
        self, metrics: dict[str, np.ndarray], unshaped: dict[str, np.ndarray], heights_m: np.ndarray
    ) -> tuple[np.ndarray, dict[str, tuple[float, np.ndarray]], np.ndarray]:
        """Objective of P candidates from their (P, H) metrics and the (H,) unshaped reference.

        Parameters
        ----------
        metrics : dict of str to (P, H) ndarray
            Candidate metrics at every height (``residual_slosh_m`` m, ``settling_time_s``
            s, ``peak_slosh_m`` m, ``spill``, ``settled``).
        unshaped : dict of str to (H,) ndarray
            The unshaped reference at the same heights.
        heights_m : (H,) ndarray
            The heights, m (:meth:`heights`; the band mode selects its band from them).

        Returns
        -------
        J : (P,) ndarray
            The objective, ``J = Σ weight · value`` exactly (penalties included).
        terms : dict of str to (float, (P,) ndarray)
            Each term's name → ``(weight, value)``, ``constraint_penalty`` last.
        feasible : (P,) bool ndarray
            Peak limit met, no spill and settled at every height.
        """
        r = np.asarray(metrics["residual_slosh_m"], dtype=np.float64)
        ts = np.asarray(metrics["settling_time_s"], dtype=np.float64)
        ru = np.asarray(unshaped["residual_slosh_m"], dtype=np.float64)
        tsu = float(unshaped["settling_time_s"][0])
        ratio = r / ru[None, :]
        if "added_time_s" in metrics:  # a profile move: the time the shaper adds to its end
            added = np.asarray(metrics["added_time_s"], dtype=np.float64)
            time_name, dts = "added_time_ratio", added[:, 0] / tsu
        else:
            time_name, dts = "settling_increase_ratio", (ts[:, 0] - tsu) / tsu
        terms: dict[str, tuple[float, np.ndarray]] = {}
        if self.mode == "residual":
            terms["residual_m"] = (1.0, r[:, 0])
        elif self.mode == "weighted":
            for k, c, j in zip(self.weights, self.height_factors, self._weighted_index(), strict=False):
                terms[f"residual_ratio_{c:g}h"] = (k, ratio[:, j])
            terms[time_name] = (self.weights[-1], dts)
        else:
            band = self._band_index(np.asarray(heights_m))
            terms["residual_ratio_design"] = (self.weights[0], ratio[:, 0])
            rb, rub = r[:, band], ru[band]
            terms["worst_residual_band_ratio"] = (self.weights[1], rb.max(axis=1) / rub.max())
            terms["mean_residual_band_ratio"] = (self.weights[2], rb.mean(axis=1) / rub.mean())
            terms[time_name] = (self.weights[3], dts)
        v = self.violations(metrics)
        s = self.penalty_scale()
        pen = s * (v["spill"] + v["unsettled"] + v["degenerate"])
        if self.peak_limit_m is not None:
            over = v["peak_excess_m"] > 0.0
            pen = pen + np.where(
                over, s * (1.0 + np.maximum(v["peak_excess_m"], 0.0) / self.peak_limit_m), 0.0
            )
        terms["constraint_penalty"] = (1.0, pen)
        feasible = (v["peak_excess_m"] <= 0.0) & (v["spill"] == 0.0) & (v["unsettled"] == 0.0) & (
            v["degenerate"] == 0.0)
        total = np.zeros(r.shape[0])
        for w, val in terms.values():
            total = total + w * val
        return total, terms, feasible

    # ------------------------------------------------------------------- multi
    def multi_names(self, n_heights: int) -> tuple[str, ...]:
        """Names (with units) of the multi-objective mode's objectives.

        Parameters
        ----------
        n_heights : int
            Heights evaluated (more than one adds ``worst_residual_m``).

        Returns
        -------
        tuple of str
            The names of the columns of F from :meth:`multi`, in order.
        """
        names = ["residual_slosh_m", "settling_increase_s"]
        if n_heights > 1:
            names.append("worst_residual_m")
        if self.peak_objective:
            names.append("peak_slosh_m")
        return tuple(names)

    def multi(
        self, metrics: dict[str, np.ndarray], unshaped: dict[str, np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray]:
        """Objectives F (P, m) and hard constraints G (P, 3) (feasible when G ≤ 0).

        F: residual slosh at the design fill (m), settling-time increase T_s − T_s,u (s),
        the worst residual over every evaluated fill (m, when more than one), and the
        peak slosh (m, with ``peak_objective``). G: peak − limit (m; −1 without a
        limit), spill, unsettled.

        Parameters
        ----------
        metrics : dict of str to (P, H) ndarray
            Candidate metrics at every height.
        unshaped : dict of str to (H,) ndarray
            The unshaped reference (its settling time at the design fill is read, s).

        Returns
        -------
        F : (P, m) ndarray
            The objectives, named by :meth:`multi_names`.
        G : (P, 3) ndarray
            The constraints (spill, and unsettled or degenerate, as ±0.5).
        """
        r = np.asarray(metrics["residual_slosh_m"], dtype=np.float64)
        ts = np.asarray(metrics["settling_time_s"], dtype=np.float64)
        tsu = float(unshaped["settling_time_s"][0])
        added = metrics.get("added_time_s")
        cols = [r[:, 0], ts[:, 0] - tsu if added is None else np.asarray(added, dtype=np.float64)[:, 0]]
        if r.shape[1] > 1:
            cols.append(r.max(axis=1))
        if self.peak_objective:
            cols.append(self.scoped_peak(metrics))
        v = self.violations(metrics)
        g_peak = np.where(np.isfinite(v["peak_excess_m"]), v["peak_excess_m"], -1.0)
        rejected = np.maximum(v["unsettled"], v["degenerate"])
        return np.column_stack(cols), np.column_stack([g_peak, v["spill"] - 0.5, rejected - 0.5])
