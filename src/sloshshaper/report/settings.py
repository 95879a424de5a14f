"""How much work the report does: :class:`ReportSettings` (``quick()`` for tests, ``full()`` for the demo)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

__all__ = ["ReportSettings"]


@dataclass(frozen=True)
class ReportSettings:
    """How much work the report does; ``quick()`` for tests, ``full()`` for ``make demo``."""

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

    @classmethod
    def full(cls) -> ReportSettings:
        """Thesis settings: ZV grid 0.015 × 0.01 s (§4.3), GA 60 × 20 (appendix B)."""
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
        """Coarse settings for tests and a first look (the report says which were used)."""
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
            pareto_band_points=4,
            animation_fps=6.0,
            animation_duration_s=3.0,
            figure_dpi=70,
        )

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)
