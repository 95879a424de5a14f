"""Write a report directory whole or not at all.

Layout of ``DIR``::

    report.html      the self-contained report (open it; nothing else is needed)
    report.json      every number the HTML shows, at the JSON pointer each number cites
    animation.gif    the free-surface animation (also embedded in report.html)
    rig.toml         the rig the report was computed for (``sloshshaper report --config rig.toml``)
    figures/*.png    every figure (also embedded)
    csv/*.csv        the data of every curve, SI units in the headers

Everything is rendered into a staging directory on the same file system first — next
to ``DIR`` when it does not exist yet (then one atomic rename), inside it when it does
(then each entry is renamed over the old one, ``report.html`` last). A failure removes
the staging directory and leaves ``DIR`` as it was. :func:`check_writable` runs before
the (long) computation so an unwritable destination fails in a second, not after a
minute.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from sloshshaper._files import check_directory, write_directory
from sloshshaper.report.data import ReportData

__all__ = ["check_writable", "write_report"]


def check_writable(out_dir: str | os.PathLike[str]) -> Path:
    """Raise :class:`SloshshaperError` (one line) unless a report can be written to ``out_dir``.

    Makes and removes the staging directory :func:`write_report` would make; nothing else
    is written.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The report directory (it may exist: the report's own entries are replaced, other
        files kept).

    Returns
    -------
    pathlib.Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        ``cannot write the report to DIR: REASON``: ``out_dir`` exists and is not a
        directory, its parent is missing or a file, or it cannot be written.
    """
    return check_directory(out_dir, what=f"the report to {Path(out_dir)}", entries=())


def write_report(data: ReportData, html_text: str, out_dir: str | os.PathLike[str]) -> Path:
    """Write ``report.html``, ``report.json``, figures, CSVs and the GIF into ``out_dir``.

    Returns the path of ``report.html``. Atomic as described in the module docstring
    (:func:`sloshshaper._files.write_directory`).

    Parameters
    ----------
    data : ReportData
        The report, from :func:`~sloshshaper.report.build_report`.
    html_text : str
        The page, from :func:`~sloshshaper.report.render_html` of ``data``.
    out_dir : str or os.PathLike
        The report directory; the report's own entries in an existing one are replaced,
        other files kept.

    Returns
    -------
    pathlib.Path
        ``out_dir / "report.html"``.

    Raises
    ------
    SloshshaperError
        If ``out_dir`` exists and is not a directory, its parent is missing or a file, or
        it cannot be written; ``out_dir`` is then left as it was.
    """
    target = Path(out_dir)

    def render(stage: Path) -> None:
        (stage / "figures").mkdir()
        (stage / "csv").mkdir()
        gif = None
        for f in data.summary_figures:
            (stage / "figures" / f"{f.key}.png").write_bytes(f.png)
        for s in data.sections:
            for f in s.figures:
                (stage / "figures" / f"{f.key}.png").write_bytes(f.png)
            for c in s.curves:
                (stage / "csv" / f"{c.key}.csv").write_text(c.to_csv(), encoding="utf-8")
            if s.gif is not None:
                gif = s.gif
        if gif is not None:
            (stage / "animation.gif").write_bytes(gif)
        for name, text in data.attachments.items():
            (stage / name).write_text(text, encoding="utf-8")
        (stage / "report.json").write_text(
            json.dumps(data.to_dict(), indent=1, allow_nan=False) + "\n", encoding="utf-8"
        )
        (stage / "report.html").write_text(html_text, encoding="utf-8")

    entries = ("figures", "csv", *data.attachments, "animation.gif", "report.json", "report.html")
    write_directory(target, render, what=f"the report to {target}", entries=entries)
    return target / "report.html"
