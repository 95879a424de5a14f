"""sloshshaper.analysis (see DESIGN.md layout)."""

from sloshshaper.analysis.animation import SloshAnimation, free_surface_animation
from sloshshaper.analysis.compare import Comparison, compare
from sloshshaper.analysis.fit import FitResult, FreeDecay, fit, fit_motor, free_decay
from sloshshaper.analysis.robustness import (
    FillFrequencyCurve,
    RobustnessCurve,
    fill_frequency_curve,
    robustness,
)
from sloshshaper.analysis.spectra import Spectrum, amplitude_spectrum, residual_spectrum, response_spectrum
from sloshshaper.analysis.wall_height import HeightComparison, compare_wall_height

__all__ = [
    "Comparison",
    "FillFrequencyCurve",
    "FitResult",
    "FreeDecay",
    "HeightComparison",
    "RobustnessCurve",
    "SloshAnimation",
    "Spectrum",
    "amplitude_spectrum",
    "compare",
    "compare_wall_height",
    "fill_frequency_curve",
    "fit",
    "fit_motor",
    "free_decay",
    "free_surface_animation",
    "residual_spectrum",
    "response_spectrum",
    "robustness",
]
