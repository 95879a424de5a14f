"""Which shaper should this rig run, and how fast may it move: :func:`recommend`.

One call answers the commissioning engineer's two questions for the rig as modelled (its
axis, its move, its liquid), over a band of fills:

1. **candidates** (:mod:`sloshshaper.design.candidates`): the closed-form families at the
   first mode (ZV, MZV, ZVD, ZVDD, EI, two- and three-hump EI), SI over the first mode's
   frequency band, the convolutions with a ZV at every higher mode that matters (chosen by
   simulation: :func:`~sloshshaper.design.candidates.covered_modes`), and a ZVD-family
   shaper designed by a small GA on the rig's own axis and move over the band
   (:func:`~sloshshaper.design.design`; ``designed=False`` skips it);
2. every candidate and the unshaped move simulated at every fill in one batched call;
3. ranked by :data:`RANKING_RULE`; infeasible candidates stay in the table with their reason;
4. **speed guidance** (:mod:`sloshshaper.design.speed`) for the recommendation and for the
   unshaped move.

Defaults: the fill band is the rig's fill ± :data:`DEFAULT_FILL_BAND` (10 %), kept inside
the tank; the peak limit is the freeboard at the highest fill (wall height − highest fill:
the wave must not reach the rim). A peak above the fill depth or above the freeboard is
outside the linear sloshing model's range (:data:`LINEAR_RANGE_RULE`): such a candidate's
numbers only say "large", and outputs print them so.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.design._recorder import progress_bar
from sloshshaper.design.candidates import (
    COVER_SHARE,
    ModeBand,
    candidate_label,
    convolved_with,
    covered_modes,
    first_mode_shapers,
    mode_bands,
    simulate_band,
)
from sloshshaper.design.speed import SpeedGuidance, speed_guidance
from sloshshaper.shapers.design_mode import check_design_mode
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.simulate.validity import DEPTH_FRACTION, FREEBOARD_FRACTION, linear_validity

if TYPE_CHECKING:
    from sloshshaper.rig import Rig
    from sloshshaper.shapers.profiles import Profile

__all__ = [
    "DEFAULT_FILL_BAND",
    "DESIGN_GENERATIONS",
    "DESIGN_POPULATION",
    "LINEAR_RANGE_RULE",
    "RANKING_RULE",
    "Candidate",
    "Recommendation",
    "SpeedGuidance",
    "recommend",
]

#: Default fill band: the rig's fill ± this fraction of it.
DEFAULT_FILL_BAND = 0.10
#: Size of the GA of the designed candidate (bounded in time; the GA starts from closed forms).
DESIGN_POPULATION, DESIGN_GENERATIONS = 12, 5
RANKING_RULE = (
    "feasible first: peak slosh within the limit (no spill, within the linear model's range) at every fill "
    "of the band, settled at "
    "every fill, added time within the maximum; feasible candidates by the worst residual slosh over the "
    "band, then by the time added to the move; infeasible ones after them by their worst peak"
)
LINEAR_RANGE_RULE = (
    f"linear sloshing model's range (sloshshaper.simulate.validity, the rule the report uses too): peak "
    f"surface elevation at most {DEPTH_FRACTION * 100:g} % of the fill depth and at most "
    f"{FREEBOARD_FRACTION * 100:g} % of the freeboard at every fill"
)
_MAX_FILLS = 41


@dataclass(frozen=True, eq=False)
class Candidate:
    """One shaper of the table, simulated at every fill of the band.

    Parameters
    ----------
    name : str
        ``"ZVD @ 1.41 Hz"``, ``"ZVD @ 1.41 Hz * ZV @ 2.80 Hz"``, ``"ZVD (designed)"``, ``"unshaped"``.
    family : str
        Registry family of the first factor (``"zvd"``, ``"si"``, ``"unshaped"``...).
    shaper : Shaper
        The impulses.
    duration_s : float
        Last impulse time, s.
    worst_residual_m, worst_peak_m : float
        Largest residual and peak slosh over the band, m.
    added_time_s : float
        Time the shaper adds to the end of the move, s.
    feasible : bool
        Meets every constraint of :data:`RANKING_RULE`.
    reason : str
        Why not (empty when feasible).
    residual_by_fill_m, peak_by_fill_m : (F,) ndarray
        Per fill of ``Recommendation.fills_m``, m.
    settled_by_fill : (F,) bool ndarray
        Whether the axis settled at each fill.
    in_linear_range : bool
        Whether the peak is within :data:`LINEAR_RANGE_RULE` at every fill.
    source : str
        ``"closed form"``, ``"specified insensitivity"``, ``"convolution"``, ``"designed"``, ``"unshaped"``.
    """

    name: str
    family: str
    shaper: Shaper
    duration_s: float
    worst_residual_m: float
    worst_peak_m: float
    added_time_s: float
    feasible: bool
    reason: str
    residual_by_fill_m: np.ndarray
    peak_by_fill_m: np.ndarray
    settled_by_fill: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    in_linear_range: bool = True
    source: str = "closed form"

    def to_dict(self) -> dict[str, object]:
        """JSON-ready, SI with unit suffixes.

        Returns
        -------
        dict
        """
        return {
            "name": self.name, "family": self.family, "source": self.source,
            "shaper": {**self.shaper.to_dict(), "name": self.name}, "impulses": len(self.shaper),
            "duration_s": self.duration_s, "worst_residual_m": self.worst_residual_m,
            "worst_peak_m": self.worst_peak_m, "added_time_s": self.added_time_s, "feasible": self.feasible,
            "reason": self.reason, "in_linear_range": self.in_linear_range,
            "residual_by_fill_m": self.residual_by_fill_m.tolist(),
            "peak_by_fill_m": self.peak_by_fill_m.tolist(),
            "settled_by_fill": [bool(x) for x in self.settled_by_fill],
        }


@dataclass(frozen=True, eq=False)
class Recommendation:
    """The ranked table, the recommendation with its reason, and the speed guidance.

    Parameters
    ----------
    rig : str
        The rig's name.
    profile : dict or None
        The move (``move``, ``distance_m``, limits in m/s, m/s², m/s³; None for a step).
    fills_m : (F,) ndarray
        The fills of the band, m.
    peak_limit_m : float
        Peak slosh limit, m.
    rule : str
        :data:`RANKING_RULE`.
    candidates : tuple of Candidate
        Ranked, best first (the unshaped move is not among them).
    best : Candidate or None
        The first feasible candidate, None when none is.
    reason : str
        Why ``best`` (or why nothing).
    unshaped : Candidate
        The bare move over the band.
    speed : tuple of SpeedGuidance
        For ``best`` (or, when none is feasible, the top-ranked candidate) and the unshaped move.
    modes : tuple of ModeBand
        The excited modes over the band.
    covered_hz : tuple of float
        Centres of the higher modes the convolutions cover, Hz.
    skipped : tuple of str
        Candidates that could not be built, ``"NAME: why"``.
    fill_rule, linear_range_rule, cover_rule : str
        How the band was chosen, :data:`LINEAR_RANGE_RULE`, how the higher modes were chosen.
    cover_evidence : tuple of dict
        Per round of the higher-mode choice: the worst residual before (m) and with a ZV at each
        mode not yet covered (m, keyed by its centre frequency).
    max_added_time_s : float or None
        The limit on the added time, s.
    elapsed_s : float
        Wall time of :func:`recommend`, s.
    """

    rig: str
    profile: dict | None
    fills_m: np.ndarray
    peak_limit_m: float
    rule: str
    candidates: tuple[Candidate, ...]
    best: Candidate | None
    reason: str
    unshaped: Candidate
    speed: tuple[SpeedGuidance, ...]
    modes: tuple[ModeBand, ...] = ()
    covered_hz: tuple[float, ...] = ()
    skipped: tuple[str, ...] = ()
    fill_rule: str = ""
    linear_range_rule: str = LINEAR_RANGE_RULE
    cover_rule: str = ""
    cover_evidence: tuple[dict, ...] = ()
    max_added_time_s: float | None = None
    elapsed_s: float = 0.0

    @property
    def feasible(self) -> bool:
        """Whether some candidate meets every constraint."""
        return self.best is not None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready, SI with unit suffixes (strict JSON: no NaN).

        Returns
        -------
        dict
        """
        return {
            "rig": self.rig, "profile": self.profile, "fills_m": self.fills_m.tolist(),
            "fill_rule": self.fill_rule, "peak_limit_m": self.peak_limit_m,
            "max_added_time_s": self.max_added_time_s, "rule": self.rule,
            "linear_range_rule": self.linear_range_rule, "cover_rule": self.cover_rule,
            "cover_evidence": list(self.cover_evidence),
            "modes": [m.to_dict() for m in self.modes], "covered_hz": list(self.covered_hz),
            "best": None if self.best is None else self.best.name, "reason": self.reason,
            "feasible": self.feasible, "candidates": [c.to_dict() for c in self.candidates],
            "unshaped": self.unshaped.to_dict(), "speed": [g.to_dict() for g in self.speed],
            "skipped": list(self.skipped), "elapsed_s": self.elapsed_s,
        }


def _fills(rig: Rig, fill_range_m: Sequence[float] | None, n_fills: int) -> tuple[np.ndarray, str]:
    wall = rig.tank.wall_height_m
    integer = isinstance(n_fills, int | np.integer) and not isinstance(n_fills, bool)
    if not integer or not 1 <= n_fills <= _MAX_FILLS:
        raise SloshshaperError(f"n_fills must be an integer in [1, {_MAX_FILLS}], got {n_fills!r}")
    if fill_range_m is None:
        h = rig.tank.fill_m
        lo, hi = h * (1 - DEFAULT_FILL_BAND), min(h * (1 + DEFAULT_FILL_BAND), 0.5 * (h + wall))
        rule = (f"the rig's fill {h:.4g} m ± {DEFAULT_FILL_BAND:.0%} (no fill range given), "
                f"{n_fills} fills")
    else:
        if len(fill_range_m) != 2:
            raise SloshshaperError(f"fill range must be (lo, hi) in m, got {fill_range_m!r}")
        lo, hi = (check_finite("fill range", v) for v in fill_range_m)
        if lo > hi:
            raise SloshshaperError(f"fill range low {lo:g} m is above high {hi:g} m; swapped bounds?")
        if lo <= 0.0 or hi >= wall:
            raise SloshshaperError(
                f"fill range {lo:g}:{hi:g} m is outside the container: fills must be > 0 m and below "
                f"the wall height {wall:g} m")
        rule = f"the given fill range {lo:.4g}..{hi:.4g} m, {n_fills} fills"
    fills = np.linspace(lo, hi, n_fills) if hi > lo and n_fills > 1 else np.array([lo])
    return fills, rule


def _peak_limit(rig: Rig, fills: np.ndarray, peak_limit_m: float | None) -> float:
    freeboard = rig.tank.wall_height_m - float(fills.max())
    if peak_limit_m is None:
        return freeboard
    limit = check_positive("peak limit", peak_limit_m, "m")
    if limit > freeboard * (1 + 1e-12):
        raise SloshshaperError(
            f"peak limit {limit:g} m is above the freeboard {freeboard:g} m at the highest fill "
            f"{fills.max():g} m: the wave would reach the rim first; give at most {freeboard:g} m")
    return limit


def _profile_dict(rig: Rig, profile: Profile | None) -> dict | None:
    from sloshshaper.shapers.profile_types import SampledProfile, SCurveProfile, TrapezoidProfile

    prof = rig.command.profile() if profile is None else profile
    if prof is None:
        return None
    d: dict[str, object] = {"distance_m": float(prof.distance_m), "duration_s": float(prof.duration_s)}
    if isinstance(prof, TrapezoidProfile | SCurveProfile):
        d.update(move="scurve" if isinstance(prof, SCurveProfile) else "trapezoid",
                 velocity_m_per_s=prof.v_max_m_s, acceleration_m_per_s2=prof.a_max_m_s2)
        if isinstance(prof, SCurveProfile):
            d["jerk_m_per_s3"] = prof.j_max_m_s3
    elif isinstance(prof, SampledProfile):
        d.update(move="table", source=prof.source)
    return d


@dataclass(frozen=True)
class _Setup:
    rig: Rig
    profile: Profile | None
    fills: np.ndarray
    limit: float
    max_added: float | None
    fill_rule: str


def _check_inputs(rig, profile, fill_range_m, peak_limit_m, max_added_time_s, n_fills) -> _Setup:
    from sloshshaper.rig import check_move
    from sloshshaper.simulate.modeset import with_mode_set

    fills, fill_rule = _fills(rig, fill_range_m, n_fills)
    limit = _peak_limit(rig, fills, peak_limit_m)
    max_added = None if max_added_time_s is None else check_positive("max added time", max_added_time_s, "s")
    check_move(rig, rig.command.profile() if profile is None else profile)
    for f in fills:
        rig.with_fill(float(f))  # each fill valid for the tank, before any work
    first = mode_bands(rig, fills)[0]  # the liquid model only; before the mode-set simulations
    check_design_mode(first.centre_hz, first.zeta, freq_name="the rig's first slosh mode",
                      zeta_name="its damping ratio")
    return _Setup(with_mode_set(rig), profile, fills, limit, max_added, fill_rule)


def _designed(s: _Setup, covered: tuple[ModeBand, ...], progress: bool | None) -> tuple[Shaper | None, str]:
    """The GA-designed ZVD-family first-mode factor (designed for the move the ZV factors of the
    covered modes already shape), or (None, why)."""
    from sloshshaper.design.run import design
    from sloshshaper.shapers.profile_types import SampledProfile
    from sloshshaper.shapers.profiles import shape_profile

    pre = convolved_with(Shaper([1.0], [0.0], name="unit"), covered) if covered else None
    prof = s.profile
    if pre is not None:  # design the first-mode shaper for the move the higher-mode factors already shape
        res = s.rig.command.time_resolution_s
        base = prof if prof is not None else s.rig.command.profile()
        if base is None:
            base = SampledProfile([0.0, res], [0.0, s.rig.command.distance_m], source="step")
        sp = shape_profile(base, pre, 1.0 / res)
        prof = SampledProfile(sp.t_s, sp.shaped_m, source="pre-shaped move")
    try:
        r = design(s.rig, "zvd", method="ga", profile=prof if prof is not None else "rig",
                   fill_range_m=(float(s.fills.min()), float(s.fills.max())),
                   band_points=max(7, s.fills.size),
                   peak_limit_m=s.limit, peak_scope="all", pop_size=DESIGN_POPULATION,
                   generations=DESIGN_GENERATIONS, robustness_points=0, progress=progress)
    except SloshshaperError as exc:
        return None, f"ZVD (designed): {exc}"
    return r.shaper.named("ZVD (designed)"), ""


def _out_of_range(rig: Rig, fills: np.ndarray, peak: np.ndarray) -> list[tuple[int, str]]:
    """(fill index, reason) of every fill whose peak is outside the linear model's range (validity.py)."""
    out = []
    for j, (h, p) in enumerate(zip(fills, peak, strict=True)):
        v = linear_validity(float(p), float(h), float(rig.tank.wall_height_m - h))
        if not v.valid:
            out.append((j, v.reason))
    return out


def _candidate(s: _Setup, name, family, source, shaper, m, i) -> Candidate:
    res, peak, settled, spill = m.residual_m[i], m.peak_m[i], m.settled[i], m.spill[i]
    added = float(m.added_time_s[i])
    why = []
    worst = int(np.argmax(peak))
    outside = _out_of_range(s.rig, s.fills, peak)
    if np.any(spill):
        j = int(np.argmax(spill))
        board = (s.rig.tank.wall_height_m - s.fills[j]) * 1e3
        why.append(f"spills: the wave reaches the rim (freeboard {board:.3g} mm) at fill {s.fills[j]:.4g} m")
    elif peak[worst] > s.limit:
        why.append(f"peak {peak[worst] * 1e3:.4g} mm above the {s.limit * 1e3:.4g} mm limit at fill "
                   f"{s.fills[worst]:.4g} m")
    elif outside:
        j, reason = outside[0]
        why.append(f"outside the linear model's range at fill {s.fills[j]:.4g} m ({reason}): not trusted")
    if not np.all(settled):
        why.append(f"does not settle at fill {s.fills[int(np.argmin(settled))]:.4g} m")
    if s.max_added is not None and added > s.max_added:
        why.append(f"adds {added:.3g} s, above the {s.max_added:.3g} s maximum")
    return Candidate(
        name=name, family=family, shaper=shaper, duration_s=float(shaper.duration),
        worst_residual_m=float(res.max()), worst_peak_m=float(peak.max()), added_time_s=added,
        feasible=not why, reason="; ".join(why), residual_by_fill_m=res.copy(), peak_by_fill_m=peak.copy(),
        settled_by_fill=settled.copy(), in_linear_range=not outside, source=source,
    )


def _ranked(cands: list[Candidate]) -> tuple[Candidate, ...]:
    def key(c: Candidate) -> tuple:
        if c.feasible:
            return (0, c.worst_residual_m, c.added_time_s)
        return (1, c.worst_peak_m, c.worst_residual_m)

    return tuple(sorted(cands, key=key))


def _reason(s: _Setup, best: Candidate | None, top: Candidate, un: Candidate) -> str:
    band = f"{s.fills.min():.4g}..{s.fills.max():.4g} m"
    if best is None:
        return (f"no candidate meets every constraint over {band} (peak limit {s.limit * 1e3:.3g} mm"
                + (f", added time at most {s.max_added:.3g} s" if s.max_added is not None else "")
                + f"); the best reached is {top.name}: worst peak {top.worst_peak_m * 1e3:.3g} mm, "
                f"{top.reason}")
    share = best.worst_residual_m / un.worst_residual_m if un.worst_residual_m > 0 else math.nan
    of_un = f" ({share:.1%} of the unshaped move's)" if math.isfinite(share) else ""
    return (f"{best.name}: peak within {s.limit * 1e3:.3g} mm at every fill of {band} (worst "
            f"{best.worst_peak_m * 1e3:.3g} mm), the lowest worst residual over the band among those, "
            f"{best.worst_residual_m * 1e3:.3g} mm{of_un}, adding {best.added_time_s:.3g} s to the move")


def _stage(bar, text: str) -> None:
    bar.set_postfix_str(text)
    bar.update(1)


def recommend(
    rig: Rig,
    *,
    profile: Profile | None = None,
    fill_range_m: Sequence[float] | None = None,
    peak_limit_m: float | None = None,
    max_added_time_s: float | None = None,
    n_fills: int = 7,
    designed: bool = True,
    progress: bool | None = None,
) -> Recommendation:
    """Rank the candidate shapers of ``rig`` over a fill band and recommend one, with speed guidance.

    Parameters
    ----------
    rig : Rig
        The set-up (axis, liquid, move).
    profile : Profile, optional
        The move (default the rig's own: its profile, or its step).
    fill_range_m : (float, float), optional
        Fill band (lo, hi), m, inside the tank (default the rig's fill ± 10 %).
    peak_limit_m : float, optional
        Peak slosh limit, m (default the freeboard at the highest fill); at most that freeboard.
    max_added_time_s : float, optional
        Longest time a shaper may add to the move, s.
    n_fills : int, default 7
        Fills of the band, evenly spaced.
    designed : bool, default True
        Also design a ZVD-family shaper by a small GA (:data:`DESIGN_POPULATION` ×
        :data:`DESIGN_GENERATIONS`) on the rig's axis and move.
    progress : bool, optional
        Progress bar on stderr (default only when stderr is a terminal).

    Returns
    -------
    Recommendation

    Raises
    ------
    SloshshaperError
        A fill range outside the container or reversed, a peak limit not > 0 or above the
        freeboard, a bad ``n_fills`` or ``max_added_time_s``, a move the axis cannot make, or a
        first mode outside the shaper design range — all before any simulation.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> rec = recommend(preset("gantry-ideal"), designed=False, n_fills=3)
    >>> rec.best is not None, rec.best.worst_residual_m < rec.unshaped.worst_residual_m
    (True, True)
    """
    t0 = time.perf_counter()
    s = _check_inputs(rig, profile, fill_range_m, peak_limit_m, max_added_time_s, n_fills)
    with progress_bar(5 + 2 * bool(designed), "recommend", progress, unit="stage") as bar:
        return _recommend(s, designed, progress, bar, t0)


def _with(first: Shaper, fixed: Shaper | None) -> Shaper:
    """``first * fixed`` named by its factors."""
    return first if fixed is None else first.convolved(fixed).named(f"{first.name} * {fixed.name}")


def _rows(s: _Setup, modes: tuple[ModeBand, ...], designed: bool, progress: bool | None, bar, skipped: list):
    """[(family, source, first-mode factor, fixed higher-mode factor or None)], the covered modes and
    the evidence of their choice."""
    built, skip = first_mode_shapers(modes[0], s.rig.command.time_resolution_s)
    skipped += skip
    rows = [(fam, "specified insensitivity" if fam == "si" else "closed form", sh, None)
            for fam, _, sh in built]
    zvd = next(sh for fam, _, sh in built if fam == "zvd")
    _stage(bar, "higher modes")
    covered, rounds = covered_modes(s.rig, zvd, modes, s.fills, s.profile)
    fixed = None
    if covered:
        fixed = convolved_with(Shaper([1.0], [0.0], name="unit"), covered)
        fixed = fixed.named(" * ".join(candidate_label("zv", m) for m in covered))
        rows += [(fam, "convolution", sh, fixed) for fam, _, sh in built]
        zvds = convolved_with(Shaper([1.0], [0.0], name="unit"), covered, "zvd")
        zvds = zvds.named(" * ".join(candidate_label("zvd", m) for m in covered))
        rows.append(("zvd", "convolution", zvd, zvds))
    if designed:
        _stage(bar, "design (GA)")
        sh, why = _designed(s, covered, progress)
        if sh is not None:
            rows.append(("zvd", "designed", sh, fixed))
        else:
            skipped.append(why)
    return rows, covered, rounds


def _refined(s: _Setup, top: Candidate, row: tuple) -> Candidate | None:
    """The top candidate's first-mode factor refined for the ranking criterion (:mod:`.refine`);
    None when the refinement does not rank above ``top``."""
    from sloshshaper.design.refine import Limits, refine

    fam, _, first, fixed = row
    if first.has_negative:
        return None
    base = first.named(f"{first.name} (refined)")
    sh, _, _ = refine(s.rig, base, fixed, s.fills, Limits(s.limit, s.max_added), profile=s.profile,
                      name=_with(base, fixed).name)
    m = simulate_band(s.rig, [sh], s.fills, s.profile)
    ref = _candidate(s, sh.name, fam, "refined", sh, m, 0)
    if _ranked([top, ref])[0] is top:  # the grid-rounded start can be worse than the original: no gain
        return None
    return ref


def _recommend(s: _Setup, designed: bool, progress: bool | None, bar, t0: float) -> Recommendation:
    modes = mode_bands(s.rig, s.fills)
    _stage(bar, "closed forms")
    skipped: list[str] = []
    rows, covered, rounds = _rows(s, modes, designed, progress, bar, skipped)
    _stage(bar, "band simulation")
    unshaped = Shaper([1.0], [0.0], name="unshaped")
    shapers = [unshaped] + [_with(first, fixed) for _, _, first, fixed in rows]
    m = simulate_band(s.rig, shapers, s.fills, s.profile)
    un = _candidate(s, "unshaped", "unshaped", "unshaped", unshaped, m, 0)
    cands = [_candidate(s, sh.name, row[0], row[1], sh, m, i + 1)
             for i, (sh, row) in enumerate(zip(shapers[1:], rows, strict=True))]
    ranked = _ranked(cands)
    if designed:
        _stage(bar, "refine")
        top = ranked[0]
        ref = _refined(s, top, rows[cands.index(top)])
        if ref is not None:
            ranked = _ranked([*cands, ref])
    best = ranked[0] if ranked[0].feasible else None
    _stage(bar, "speed guidance")
    top = best if best is not None else ranked[0]
    speed = (speed_guidance(s.rig, top.shaper, s.fills, s.limit, profile=s.profile, name=top.name),
             speed_guidance(s.rig, None, s.fills, s.limit, profile=s.profile, name="unshaped"))
    _stage(bar, "done")
    return Recommendation(
        rig=s.rig.name, profile=_profile_dict(s.rig, s.profile), fills_m=s.fills, peak_limit_m=s.limit,
        rule=RANKING_RULE, candidates=ranked, best=best, reason=_reason(s, best, ranked[0], un), unshaped=un,
        speed=speed, modes=modes, covered_hz=tuple(c.centre_hz for c in covered), skipped=tuple(skipped),
        fill_rule=s.fill_rule, cover_rule=_cover_rule(), cover_evidence=tuple(rounds),
        max_added_time_s=s.max_added,
        elapsed_s=time.perf_counter() - t0,
    )


def _cover_rule() -> str:
    return (f"a higher mode gets a ZV factor at its band centre when that factor lowers the first-mode ZVD's "
            f"worst residual over the band by more than {COVER_SHARE:.0%} of what it leaves (greedy, "
            f"re-measured after each mode added)")
