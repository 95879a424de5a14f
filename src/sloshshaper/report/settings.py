"""How much work the report does: :class:`ReportSettings` (``quick()`` for tests, ``full()`` for the demo)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from sloshshaper._errors import SloshshaperError

__all__ = ["ReportSettings"]


@dataclass(frozen=True)
class ReportSettings:
    """How much work the report does; ``quick()`` for tests, ``full()`` for ``make demo``.

    Parameters
    ----------
    mode : str
        Name of the preset shown in the report header (``"full"``, ``"quick"``).
    duration_s : float
        Simulated time of every move, s.
    zv_amplitude_step : float
        Amplitude step of the ZV grid search (dimensionless; thesis §4.3: 0.015).
    zv_time_step_s : float
        Time step of the ZV grid search, s (thesis §4.3: 0.01 s).
    ga_population, ga_generations : int
        Population size and generation count of the genetic-algorithm designs (ZVD,
        deflection-limited; thesis appendix B: 60 × 20).
    nsga2_population, nsga2_generations : int
        Population size and generation count of the NSGA-II Pareto design.
    fill_step : float
        Step of the robustness sweeps, as a multiple of the design fill (dimensionless).
    frequency_curve_max, frequency_curve_step : float
        Largest fill and step of the first-frequency-versus-fill curve, as multiples of
        the design fill (the curve starts at 0.5; dimensionless).
    pareto_band_points : int
        Fills sampled in the band ``[0.5 h, h]`` of the Pareto design (≥ 2).
    animation_fps : float
        Frame rate of the free-surface animation, frames/s.
    animation_duration_s : float
        Simulated time the animation shows, s.
    seed : int
        Random seed of the stochastic designs (default 0), so a report is reproducible.
    dl_peak_limit_m : float
        Peak-slosh limit of the deflection-limited and Pareto designs, m (default 0.015).
    zvd_design_factor : float
        The ZVD section designs at this multiple of the rig's fill (default 1.25; the
        rig's fill when that would reach 95 % of the wall height).
    robust_fill_max : float
        Largest fill of the robustness sweeps, as a multiple of the design fill (default
        3.0; capped at 95 % of the wall height).
    figure_dpi : int
        Resolution of the PNG figures, dots per inch (default 90).
    design_fill_m : float or None
        The fill the ZVD section designs at, m (``report --design-fill``); None (default):
        ``zvd_design_factor`` × the rig's fill.
    fill_range_m : (float, float) or None
        The fill band of the executive summary's recommendation, m (``report --fill-range
        LO:HI``); None (default): the recommendation's own default band.
    peak_limit_m : float or None
        The peak-slosh limit of the recommendation, m (``report --peak-limit``); None
        (default): the recommendation's own default.
    n_fills : int
        Fills sampled over the band of the recommendation (default 7).
    recommend_designed : bool
        The recommendation also designs a shaper by a small GA on the rig (default True;
        ``quick()``: False).
    figures : str
        ``"all"`` (default) or ``"key"``: only the figures of
        :data:`~sloshshaper.report.sections.common.KEY_FIGURES` (``quick()``; each section says
        how many it left out).
    animation : bool
        Draw the free-surface animation, section 8 (default True; ``quick()``: False, the section
        is listed as left out).

    Raises
    ------
    SloshshaperError
        If ``design_fill_m`` or ``peak_limit_m`` is not a finite number > 0, ``fill_range_m``
        is not ``0 < LO <= HI``, ``n_fills`` < 2 or ``figures`` is neither ``"all"`` nor ``"key"``.
    """

    mode: str
    duration_s: float
    zv_amplitude_step: float
    zv_time_step_s: float
    ga_population: int
    ga_generations: int
    nsga2_population: int
    nsga2_generations: int
    fill_step: float
    frequency_curve_max: float
    frequency_curve_step: float
    pareto_band_points: int
    animation_fps: float
    animation_duration_s: float
    seed: int = 0
    dl_peak_limit_m: float = 0.015
    zvd_design_factor: float = 1.25
    robust_fill_max: float = 3.0
    figure_dpi: int = 90
    design_fill_m: float | None = None
    fill_range_m: tuple[float, float] | None = None
    peak_limit_m: float | None = None
    n_fills: int = 7
    recommend_designed: bool = True
    figures: str = "all"
    animation: bool = True

    def __post_init__(self) -> None:
        for name in ("design_fill_m", "peak_limit_m"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise SloshshaperError(f"{name} must be a finite number > 0 m, got {v!r}")
        fr = self.fill_range_m
        if fr is not None:
            lo, hi = (float(x) for x in fr)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
                raise SloshshaperError(f"fill_range_m must be LO:HI with 0 < LO <= HI m, got {fr!r}")
            object.__setattr__(self, "fill_range_m", (lo, hi))
        if int(self.n_fills) != self.n_fills or self.n_fills < 2:
            raise SloshshaperError(f"n_fills must be an integer >= 2, got {self.n_fills!r}")
        if self.figures not in ("all", "key"):
            raise SloshshaperError(f"figures must be 'all' or 'key', got {self.figures!r}")

    def design_fill(self, rig_fill_m: float, max_fill_m: float) -> float:
        """The fill the ZVD section designs at, m.

        Parameters
        ----------
        rig_fill_m : float
            The rig's fill, m.
        max_fill_m : float
            The largest fill the report simulates, m.

        Returns
        -------
        float
            ``design_fill_m`` when set; else ``zvd_design_factor`` × ``rig_fill_m`` (the rig's
            fill when that would reach ``max_fill_m``).

        Raises
        ------
        SloshshaperError
            If ``design_fill_m`` is at or above ``max_fill_m``.
        """
        if self.design_fill_m is not None:
            if self.design_fill_m >= max_fill_m:
                raise SloshshaperError(
                    f"design fill {self.design_fill_m:.6g} m must be below {max_fill_m:.6g} m "
                    "(95 % of the wall height)"
                )
            return float(self.design_fill_m)
        h = round(self.zvd_design_factor * rig_fill_m, 6)
        return rig_fill_m if h >= max_fill_m else h

    def with_recommendation(self, **kw: Any) -> ReportSettings:
        """A copy with the given fields replaced (``design_fill_m``, ``fill_range_m``, ...).

        Parameters
        ----------
        **kw
            Field names and values; None leaves a field as it is.

        Returns
        -------
        ReportSettings
            The validated copy.
        """
        return dataclasses.replace(self, **{k: v for k, v in kw.items() if v is not None})

    @classmethod
    def full(cls) -> ReportSettings:
        """Thesis settings: ZV grid 0.015 × 0.01 s (§4.3), GA 60 × 20 (appendix B).

        Returns
        -------
        ReportSettings
            ``mode="full"``: the settings of ``sloshshaper report`` and ``make demo``.
        """
        return cls(
            mode="full",
            duration_s=6.0,
            zv_amplitude_step=0.015,
            zv_time_step_s=0.01,
            ga_population=60,
            ga_generations=20,
            nsga2_population=60,
            nsga2_generations=30,
            fill_step=0.05,
            frequency_curve_max=5.0,
            frequency_curve_step=0.1,
            pareto_band_points=11,
            animation_fps=15.0,
            animation_duration_s=5.0,
        )

    @classmethod
    def quick(cls) -> ReportSettings:
        """Coarse settings for tests and a first look (the report says which were used): the key
        figures only and no animation (each section says what it left out).

        Returns
        -------
        ReportSettings
            ``mode="quick"``: the settings of ``sloshshaper report --quick``.
        """
        return cls(
            mode="quick",
            duration_s=5.0,
            zv_amplitude_step=0.05,
            zv_time_step_s=0.02,
            ga_population=16,
            ga_generations=5,
            nsga2_population=16,
            nsga2_generations=5,
            fill_step=0.25,
            frequency_curve_max=5.0,
            frequency_curve_step=0.25,
            pareto_band_points=7,  # design.objectives.MIN_BAND_POINTS
            animation_fps=6.0,
            animation_duration_s=3.0,
            figure_dpi=70,
            recommend_designed=False,
            # issue 18: --quick in <= 2 s whole process; drawing every figure and the GIF is ~3 s
            # of CPU on its own, so quick draws the key figures only and no animation (it says so)
            figures="key",
            animation=False,
        )

    def to_dict(self) -> dict[str, Any]:
        """The settings as a plain dict, as ``report.json`` stores them under ``/settings``.

        Returns
        -------
        dict
            Field name to value, for every field.
        """
        return dataclasses.asdict(self)
