"""sloshshaper.report: the one-command, self-contained report (``sloshshaper report``).

- :func:`build_report` computes every section into a frozen :class:`ReportData`;
- :func:`render_html` turns it into one HTML page with every image embedded;
- :func:`write_report` writes ``report.html``, ``report.json``, figures, CSVs and the GIF
  atomically into a directory.

The names are imported on first use (as :mod:`sloshshaper.plotting`'s), so ``sloshshaper report``
can start its render worker (:mod:`sloshshaper.report.render`) before the builder and its numpy,
design and simulation imports load (~0.15 s the worker's imports then overlap).
"""

from __future__ import annotations

from sloshshaper._lazy import lazy_exports

_SOURCES = {
    "ReportSettings": "builder",
    "build_report": "builder",
    "Curve": "data",
    "Figure": "data",
    "ReportData": "data",
    "Section": "data",
    "Table": "data",
    "render_html": "html",
    "check_writable": "output",
    "write_report": "output",
}

__all__ = sorted(_SOURCES)


__getattr__, __dir__ = lazy_exports(__name__, _SOURCES, globals())
