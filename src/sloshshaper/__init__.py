"""sloshshaper: input shapers that move open liquid containers fast without sloshing.

``import sloshshaper as ss`` gives the names a user needs (listed in ``__all__``); each is
imported from its subpackage on first use (PEP 562), so ``import sloshshaper`` itself is cheap
and the command line starts fast.

- the rig: :class:`Rig`, :func:`preset` / :data:`PRESETS`, :func:`load_rig` / :func:`save_rig`
  (TOML), :class:`Tank`;
- the liquid: :func:`liquid_modes`, :func:`liquid_modes_for`, :class:`SloshModes`;
- shapers: :class:`Shaper`, the closed-form families (:func:`zv`, :func:`zvd`, :func:`ei`, …),
  :func:`si`, the :data:`SHAPERS` registry (:func:`make_shaper`, :func:`get_family`);
- simulation: :func:`simulate`, :func:`simulate_batch`, :func:`simulate_prescribed`,
  :func:`simulate_reference`, :func:`simulate_voltage`; results :class:`SimResult`,
  :class:`BatchMetrics`;
- design: :func:`design`, :class:`DesignProblem`, :class:`DesignResult`;
- robustness to the fill level: :func:`robustness`, :class:`RobustnessCurve`;
- the report: :func:`build_report` (with :class:`ReportSettings`), :func:`render_html`,
  :func:`write_report`;
- deployment exports: :func:`export_json`, :func:`export_csv_impulses`, :func:`export_csv_profile`,
  :func:`export_c`, :func:`export_st`, :func:`load_shaper_file`;
- :class:`SloshshaperError` (a ``ValueError``) for every invalid input.

The subpackages (:mod:`sloshshaper.shapers`, :mod:`sloshshaper.liquid`, :mod:`sloshshaper.rig`,
:mod:`sloshshaper.simulate`, :mod:`sloshshaper.design`, :mod:`sloshshaper.analysis`,
:mod:`sloshshaper.io`, :mod:`sloshshaper.report`, :mod:`sloshshaper.plotting`) hold the rest.
Two names are both a function here and a subpackage: ``ss.simulate`` and ``ss.design`` are
always the functions; reach the subpackages with ``from sloshshaper.simulate import ...`` or
``importlib.import_module("sloshshaper.simulate")`` — not with ``import sloshshaper.simulate as
...`` or a dotted ``monkeypatch.setattr("sloshshaper.simulate....")``, which walk attributes.

SI units everywhere (m, s, kg, N, V, Hz where a name says ``_hz``).

Examples
--------
>>> import sloshshaper as ss
>>> ss.zv(2.5, 0.02).times_s.size
2
>>> callable(ss.simulate)
True
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

__version__ = "0.1.0"

_MISSING = object()

# public name -> the module it comes from (a subpackage where it re-exports the name)
_SOURCES: dict[str, str] = {
    # rig, presets, rig files
    "Rig": "sloshshaper.rig",
    "PRESETS": "sloshshaper.rig",
    "preset": "sloshshaper.rig",
    "load_rig": "sloshshaper.io.config",
    "save_rig": "sloshshaper.io.config",
    "Tank": "sloshshaper.liquid",
    # liquid modes
    "SloshModes": "sloshshaper.liquid",
    "liquid_modes": "sloshshaper.liquid",
    "liquid_modes_for": "sloshshaper.rig",
    # shapers, families, registry
    "Shaper": "sloshshaper.shapers",
    "ShaperFamily": "sloshshaper.shapers",
    "SHAPERS": "sloshshaper.shapers",
    "make_shaper": "sloshshaper.shapers",
    "get_family": "sloshshaper.shapers",
    "zv": "sloshshaper.shapers",
    "zvd": "sloshshaper.shapers",
    "zvdd": "sloshshaper.shapers",
    "zvddd": "sloshshaper.shapers",
    "zv_dn": "sloshshaper.shapers",
    "mzv": "sloshshaper.shapers",
    "ei": "sloshshaper.shapers",
    "ei2hump": "sloshshaper.shapers",
    "ei3hump": "sloshshaper.shapers",
    "um_zv": "sloshshaper.shapers",
    "si": "sloshshaper.shapers",
    # simulation
    "simulate": "sloshshaper.simulate",
    "simulate_batch": "sloshshaper.simulate",
    "simulate_prescribed": "sloshshaper.simulate",
    "simulate_reference": "sloshshaper.simulate",
    "simulate_voltage": "sloshshaper.simulate",
    "SimResult": "sloshshaper.simulate",
    "BatchMetrics": "sloshshaper.simulate",
    # design
    "design": "sloshshaper.design",
    "DesignProblem": "sloshshaper.design",
    "DesignResult": "sloshshaper.design",
    # robustness
    "robustness": "sloshshaper.analysis",
    "RobustnessCurve": "sloshshaper.analysis",
    # report
    "build_report": "sloshshaper.report",
    "ReportSettings": "sloshshaper.report",
    "render_html": "sloshshaper.report",
    "write_report": "sloshshaper.report",
    # deployment exports
    "export_json": "sloshshaper.io",
    "export_csv_impulses": "sloshshaper.io",
    "export_csv_profile": "sloshshaper.io",
    "export_c": "sloshshaper.io",
    "export_st": "sloshshaper.io",
    "load_shaper_file": "sloshshaper.io",
    # errors
    "SloshshaperError": "sloshshaper._errors",
}

_SUBPACKAGES = frozenset(
    {"analysis", "design", "io", "liquid", "plotting", "report", "rig", "shapers", "simulate"}
)

__all__ = sorted([*_SOURCES, "__version__"])


def __getattr__(name: str) -> Any:
    """Import a public name (or a subpackage) on first access and keep it (PEP 562)."""
    source = _SOURCES.get(name)
    if source is not None:
        value = getattr(importlib.import_module(source), name, _MISSING)
        if value is _MISSING:
            raise AttributeError(f"module 'sloshshaper' cannot provide {name!r}: {source} does not define it")
        globals()[name] = value
        return value
    if name in _SUBPACKAGES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'sloshshaper' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, *_SUBPACKAGES})


class _Package(types.ModuleType):
    """The package module: a subpackage import does not overwrite a public function of that name.

    Importing ``sloshshaper.simulate`` makes the import system set the attribute ``simulate``
    of this package to the subpackage; ``ss.simulate`` must stay the function, so that binding
    is dropped (the subpackage stays reachable through ``sys.modules``).
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _SOURCES and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
