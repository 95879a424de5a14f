"""The executive summary: which shaper to run on this rig, how fast to move, and the files to load.

Computed first, from the rig actually modelled (its axis, move, tank and settle rule):

- the recommendation over the fill band (:func:`sloshshaper.report.recommendation.get_recommendation`),
  with the rule it ranks by and its reason;
- its residual and peak slosh at every fill of the band beside the unshaped move's (a figure
  and a table), each elevation checked by
  :func:`~sloshshaper.simulate.validity.linear_validity`: a value outside the linear model's
  range is shown as such, with the number only as context;
- the speed guidance (largest acceleration within the peak limit, and the move time);
- the files written: ``shaper.json`` (``sloshshaper export`` reads it), its C99 header and
  source and its IEC 61131-3 Structured Text block (:mod:`sloshshaper.io.export_c`,
  :mod:`sloshshaper.io.export_st`), and for a profile move the shaped setpoint table
  (``time_s, setpoint_m``: ``simulate --profile csv:FILE`` reads it back).

Units, as everywhere in the report's text and figures: slosh in mm, fills and positions in m,
times in s (``report.json`` and the CSV files stay SI with unit suffixes).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper.report.render import Plot
from sloshshaper.report.sections.common import Prose, ProseWriter

if TYPE_CHECKING:
    from sloshshaper.report.settings import ReportSettings
    from sloshshaper.rig import Rig

__all__ = ["UNITS", "executive_summary"]

#: The report's unit convention, stated once at the top.
UNITS = (
    "Units throughout the text and figures: slosh elevations, fills and tank dimensions in mm, "
    "cart positions and distances in m, times in s, accelerations in m/s²; report.json and the CSV "
    "files are SI with unit suffixes."
)
_STEM = "recommended_shaper"
FILES = (f"{_STEM}.json", f"{_STEM}.h", f"{_STEM}.c", f"{_STEM}.st", f"{_STEM}_profile.csv")


def _validity(values_m: np.ndarray, fills: np.ndarray, wall_m: float) -> list[Any]:
    from sloshshaper.simulate.validity import linear_validity

    return [
        linear_validity(float(v), float(h), float(wall_m - h)) for v, h in zip(values_m, fills, strict=True)
    ]


def _files(rig: Rig, rec: Any, band: str) -> dict[str, str]:
    """The recommended shaper's files, name to text (none when nothing is recommended)."""
    from sloshshaper.io.export_c import export_c
    from sloshshaper.io.export_st import export_st

    best = rec.best
    if best is None:
        return {}
    shaper = best.shaper.named(_STEM)
    fs = 1.0 / float(rig.command.time_resolution_s)
    doc = {
        "name": best.name,
        **shaper.to_dict(),
        "family": best.family,
        "rig": rig.name,
        "fill_band_m": [float(rec.fills_m.min()), float(rec.fills_m.max())],
        "peak_limit_m": float(rec.peak_limit_m),
        "worst_residual_m": float(best.worst_residual_m),
        "worst_peak_m": float(best.worst_peak_m),
        "added_time_s": float(best.added_time_s),
        "rule": rec.rule,
        "note": f"recommended by sloshshaper report over {band}",
    }
    h_text, c_text = export_c(shaper, fs, prefix=_STEM, header_name=f"{_STEM}.h", source_name=f"{_STEM}.c")
    out = {
        FILES[0]: json.dumps(doc, indent=1) + "\n",
        FILES[1]: h_text,
        FILES[2]: c_text,
        FILES[3]: export_st(shaper, fs, name=_STEM),
    }
    prof = rig.command.profile()
    if prof is not None:
        from sloshshaper.shapers.profiles import shape_profile

        sp = shape_profile(prof, best.shaper, fs)
        rows = "".join(f"{t:.9g},{x:.9g}\n" for t, x in zip(sp.t_s, sp.shaped_m, strict=True))
        out[FILES[4]] = "time_s,setpoint_m\n" + rows
    return out


def _cell(v: float, ok: bool) -> Any:
    """A slosh value in mm, or the words when the linear model cannot back it."""
    from sloshshaper.simulate.validity import OUT_OF_RANGE

    return 1e3 * v if ok else OUT_OF_RANGE


def _candidate_rows(rec: Any, fills: np.ndarray, wall: float) -> list[tuple[Any, ...]]:
    rows = []
    for c in (*rec.candidates, rec.unshaped):
        vr = _validity(np.asarray(c.residual_by_fill_m), fills, wall)
        vp = _validity(np.asarray(c.peak_by_fill_m), fills, wall)
        bad = [v.reason for v in vr + vp if not v.valid]
        rows.append(
            (
                c.name,
                len(c.shaper.amplitudes),
                float(c.duration_s),
                _cell(c.worst_residual_m, all(v.valid for v in vr)),
                _cell(c.worst_peak_m, all(v.valid for v in vp)),
                float(c.added_time_s),
                "yes" if c.feasible else "no",
                (
                    bad[0] + f"; computed {1e3 * max(c.worst_residual_m, c.worst_peak_m):.4g} mm"
                    if bad
                    else "within range"
                ),
            )
        )
    return rows


def _words(w: ProseWriter, rec: Any, source: str, rig: Rig, fills: np.ndarray) -> None:
    wall = float(rig.tank.wall_height_m)
    un = rec.unshaped
    w.v(
        rig=rig.name,
        fill_lo_mm=1e3 * float(fills.min()),
        fill_hi_mm=1e3 * float(fills.max()),
        n_fills=len(fills),
        peak_limit_mm=1e3 * float(rec.peak_limit_m),
        rule=rec.rule,
        reason=rec.reason,
        source=source,
        un_worst_res_mm=1e3 * float(un.worst_residual_m),
        un_worst_peak_mm=1e3 * float(un.worst_peak_m),
    )
    band = (
        "for rig {rig}, fills {fill_lo_mm:.3g} mm to {fill_hi_mm:.3g} mm ({n_fills} fills), "
        "peak limit {peak_limit_mm:.3g} mm"
    )
    best = rec.best
    if best is None:
        w.p(
            "No shaper recommended " + band + ": no candidate keeps the peak within the limit at every "
            "fill ({reason}). No shaper files were written."
        )
    else:
        vr = _validity(np.asarray(best.residual_by_fill_m), fills, wall)
        vp = _validity(np.asarray(best.peak_by_fill_m), fills, wall)
        ok = all(v.valid for v in vr + vp)
        pct = 100 * best.worst_residual_m / un.worst_residual_m if un.worst_residual_m > 0 else None
        w.v(
            best_name=best.name,
            best_impulses=len(best.shaper.amplitudes),
            best_duration_s=float(best.duration_s),
            best_worst_res_mm=1e3 * float(best.worst_residual_m),
            best_worst_peak_mm=1e3 * float(best.worst_peak_m),
            best_added_s=float(best.added_time_s),
            best_pct=pct,
            best_valid=ok,
        )
        w.p(
            "Recommendation " + band + ": run {best_name} ({best_impulses} impulses, {best_duration_s:.3g} s "
            "long). Over the band its worst residual slosh is {best_worst_res_mm:.3g} mm "
            "({best_pct:.0f} % of the unshaped move's worst), its worst peak {best_worst_peak_mm:.3g} mm, "
            "and it adds {best_added_s:.3g} s to the move. Why: {reason}."
        )
        if not ok:
            w.p(
                "Warning: part of these figures is out of the linear model's range (see the table); "
                "treat them as an indication only."
            )
    w.p("Ranking rule: {rule}. Candidates from {source}.")
    un_bad = [v.reason for v in _validity(np.asarray(un.peak_by_fill_m), fills, wall) if not v.valid]
    if un_bad:
        w.v(un_validity=un_bad[0])
        w.p(
            "Unshaped, the peak slosh is out of the linear model's range ({un_validity}); the computed "
            "worst peak of {un_worst_peak_mm:.4g} mm is context, not a prediction."
        )


#: what ended each speed search, in the table's words (sloshshaper.design.speed.SpeedGuidance.limited_by)
_LIMITED_BY = {
    "peak limit": "the peak limit",
    "axis limit": "the axis's acceleration or velocity limit",
    "search range": "the top of the search (the peak limit is not reached: the axis, not the profile, "
                    "sets the move)",
    "unreachable": "no acceleration searched meets the peak limit",
}


def _speed_table(w: ProseWriter, rec: Any, rig_is_step: bool) -> None:
    if not rec.speed:
        w.p(
            "Speed guidance: none — no acceleration the search tried kept the peak within the limit at "
            "every fill."
        )
        return

    def num(x: float | None, scale: float = 1.0, none: str = "not found") -> float | str:
        return none if x is None else scale * float(x)

    rows = [
        (
            s.name,
            num(s.max_acceleration_m_per_s2),
            num(s.max_velocity_m_per_s, none="no limit"),
            num(s.move_time_s),
            num(s.peak_m, 1e3),
            _LIMITED_BY[s.limited_by],
        )
        for s in rec.speed
    ]
    if rig_is_step:
        w.p(
            "The rig's move is a step: the guidance is for an acceleration-limited profile over the same "
            "distance with no velocity limit (a triangle), as sloshshaper.design.speed defines it."
        )
    w.table(
        "speed",
        "Speed guidance: the largest profile acceleration that keeps the peak slosh within "
        "the limit at every fill of the band, and the resulting move",
        ("move", "max acceleration, m/s²", "velocity, m/s", "move time, s", "peak slosh, mm", "limited by"),
        rows,
        ("v", ".3g", ".3g", ".3g", ".3g", "v"),
    )


def executive_summary(
    rig: Rig, settings: ReportSettings, *, progress: Callable[[str], None] | None = None
) -> tuple[Prose, dict[str, str]]:
    """The executive summary's prose and the files it writes beside the report.

    Parameters
    ----------
    rig : Rig
        The rig reported on.
    settings : ReportSettings
        Gives the fill band, the peak limit, the number of fills and the figure resolution.
    progress : callable, optional
        Told what is being computed.

    Returns
    -------
    (Prose, dict of str to str)
        The section's prose (the builder makes it section 0, key ``"executive"``) and the files, name to text
        (``recommended_shaper.json``, ``.h``, ``.c``, ``.st`` and, for a profile move,
        ``recommended_shaper_profile.csv``; none when nothing is recommended).
    """
    import time

    from sloshshaper.report.recommendation import get_recommendation
    from sloshshaper.simulate.validity import DEPTH_FRACTION, FREEBOARD_FRACTION

    t0 = time.perf_counter()
    rec, source = get_recommendation(
        rig,
        fill_range_m=settings.fill_range_m,
        peak_limit_m=settings.peak_limit_m,
        n_fills=settings.n_fills,
        designed=settings.recommend_designed,
    )
    if progress is not None:
        progress(f"  recommendation ({source}): {time.perf_counter() - t0:.1f} s")
    fills = np.asarray(rec.fills_m, dtype=float)
    wall = float(rig.tank.wall_height_m)
    w = ProseWriter(settings.figure_dpi, settings.figures)
    _words(w, rec, source, rig, fills)
    files = _files(rig, rec, f"fills {fills.min():.6g}-{fills.max():.6g} m")
    w.table(
        "candidates",
        "Candidates, best first (residual and peak: worst over the band)",
        (
            "shaper",
            "impulses",
            "duration, s",
            "worst residual, mm",
            "worst peak, mm",
            "added time, s",
            "within the limit",
            "linear model",
        ),
        _candidate_rows(rec, fills, wall),
        ("v", "d", ".3g", ".3g", ".3g", ".3g", "", "v"),
    )
    _speed_table(w, rec, rig.command.move == "step")
    series = {rec.unshaped.name: (rec.unshaped.residual_by_fill_m, rec.unshaped.peak_by_fill_m)}
    if rec.best is not None:
        series = {rec.best.name: (rec.best.residual_by_fill_m, rec.best.peak_by_fill_m), **series}
    valid_max = np.minimum(DEPTH_FRACTION * fills, FREEBOARD_FRACTION * (wall - fills))
    w.fig(
        "executive-band",
        Plot(
            "summary:band_plot",
            fills,
            series,
            peak_limit_m=float(rec.peak_limit_m),
            valid_max_m=valid_max,
            title="The recommendation over the fill band",
        ),
        "Residual and peak slosh over the fill band, the peak limit dashed; dotted: where the linear "
        "model's range ends (elevation above {depth_pct:.0f} % of the fill depth or {fb_pct:.0f} % of "
        "the freeboard).",
        wide=True,
        depth_pct=100 * DEPTH_FRACTION,
        fb_pct=100 * FREEBOARD_FRACTION,
    )
    slugs = (["recommended"] if rec.best is not None else []) + ["unshaped"]
    w.curve(
        "executive-band",
        ("fill_m", *[f"{k}_{q}_slosh_m" for k in slugs for q in ("residual", "peak")]),
        np.column_stack([fills, *[np.asarray(a) for pair in series.values() for a in pair]]),
    )
    w.v(files=sorted(files))
    w.p(
        "The recommended shaper and its C and Structured Text exports"
        + (" and its shaped profile (time_s, setpoint_m)" if FILES[4] in files else "")
        + " are written beside this report (listed below)."
        if files
        else "No shaper files were written."
    )
    w.p(
        "Validity: linear sloshing theory holds for small waves (Ibrahim, [[Liquid Sloshing Dynamics]], "
        "[[2005]], [[ch. 1–2]]); this report calls an elevation above {depth_pct:.0f} % of the fill depth or "
        "{fb_pct:.0f} % of the freeboard, or at the rim, out of the linear model's range (a stated "
        "engineering threshold, not a number from that book)."
    )
    return w.done(), files
