"""Figures of sloshshaper's results, with matplotlib only: never pyplot, never a backend switch.

Every figure is drawn by a ``<thing>_plot`` function that takes a result object (and an optional
``ax``) and returns the axes or figure it drew; results' ``.plot()`` methods delegate here, as
python-control's ``TimeResponseData.plot`` delegates to ``time_response_plot``. Figures are built
with :class:`matplotlib.figure.Figure`, so plotting never changes the backend a notebook or script
chose. Each name is imported from its module on first use (PEP 562), so importing one plotting
module does not import the others.

Modules: :mod:`.shapers` (impulses, sensitivity, step response), :mod:`.liquid` (mode shapes,
velocity field), :mod:`.simulate` (one or several moves), :mod:`.design` (residual surface and
slice, convergence, Pareto front), :mod:`.analysis` (robustness and frequency against fill,
spectra), :mod:`.experiments` (recorded run against the model), :mod:`.animation` (free-surface
GIF), :mod:`.report` (the report's composite figures), :mod:`.figure` (figure helpers).
"""

from __future__ import annotations

from sloshshaper._lazy import lazy_exports

# public name -> module of this package that defines it
_SOURCES: dict[str, str] = {
    "impulses_plot": "shapers",
    "sensitivity_plot": "shapers",
    "step_response_plot": "shapers",
    "shaper_plot": "shapers",
    "save_figure": "figure",
    "modes_plot": "liquid",
    "mode_shapes_plot": "liquid",
    "velocity_field_plot": "liquid",
    "save_modes_plot": "liquid",
    "simulation_plot": "simulate",
    "simulations_plot": "simulate",
    "residual_surface_plot": "design",
    "residual_slice_plot": "design",
    "convergence_plot": "design",
    "pareto_plot": "design",
    "design_plot": "design",
    "robustness_plot": "analysis",
    "fill_frequency_plot": "analysis",
    "spectra_plot": "analysis",
    "shaper_style": "analysis",
    "comparison_plot": "experiments",
    "comparisons_plot": "experiments",
    "animation_gif": "animation",
    "figure_png": "report",
    "history_plot": "report",
    "moves_plot": "report",
    "sensitivity_beside_robustness_plot": "report",
    "summary_plot": "report",
    "band_plot": "summary",
    "new_figure": "figure",
    "new_subplots": "figure",
    "new_axes": "figure",
}

__all__ = sorted(_SOURCES)


__getattr__, __dir__ = lazy_exports(__name__, _SOURCES, globals())
