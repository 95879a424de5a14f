"""The files of ``sloshshaper design --out DIR``, written whole or not at all.

Layout of ``DIR``::

    shaper.json      the design (``Shaper.from_dict``, ``simulate --shaper-file``)
    result.json      :meth:`DesignResult.to_dict` (the ``design --json`` object)
    history.csv      :meth:`DesignResult.history_csv`
    robustness.csv   fill_m, residual_m, unshaped_residual_m, peak_m, unshaped_peak_m (with a sweep)
    pareto.csv       the NSGA-II front (nsga2 only)
    *.png            :meth:`DesignResult.plot` figures

plus ``.sloshshaper-outputs.json``, the list of the files ``design`` wrote there.

Everything is rendered into a staging directory first and then moved into ``DIR``
(:func:`sloshshaper._files.write_directory`): a new ``DIR`` appears whole, an existing
one gets this run's files and loses the ones an earlier ``design`` wrote that this run
did not; nothing else in it is ever replaced or removed. ``DIR`` must be new, empty or
an earlier ``design`` output (``force``: any directory; its files are kept). A failure
or a signal leaves the previous contents untouched.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from sloshshaper._files import check_directory, write_directory
from sloshshaper.design.result import DesignResult

__all__ = ["check_out_dir", "write_outputs"]

_ROBUSTNESS_COLUMNS = ("fills_m", "residual_m", "unshaped_residual_m", "peak_m", "unshaped_peak_m")


_OWNER = "sloshshaper design"
_NAMES = ("shaper.json", "result.json", "history.csv", "robustness.csv", "pareto.csv", "surface.png",
          "slice.png", "convergence.png", "pareto.png", "robustness.png")


def check_out_dir(out_dir: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Fail early (before any design runs) if ``out_dir`` cannot become the output directory.

    Parameters
    ----------
    out_dir : path
        The ``--out`` directory.
    force : bool
        Allow a directory that is neither empty nor an earlier ``design`` output (its
        files are kept, never replaced).

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        The parent directory is missing, ``out_dir`` exists and is not a directory,
        is neither empty nor an earlier ``design`` output (without ``force``),
        or cannot be written.
    """
    return check_directory(out_dir, owner=_OWNER, force=force, names=_NAMES)


def _robustness_csv(cols: dict[str, list[float]]) -> str:
    lines = ["fill_m,residual_m,unshaped_residual_m,peak_m,unshaped_peak_m"]
    rows = zip(*(cols[c] for c in _ROBUSTNESS_COLUMNS), strict=True)
    lines += [",".join("" if v is None else f"{v:.6g}" for v in row) for row in rows]  # None: not settled
    return "\n".join(lines) + "\n"


def _pareto_csv(result: DesignResult) -> str:
    rows = result.pareto.to_rows(result.variable_names) if result.pareto is not None else []
    cols = list(rows[0]) if rows else []
    return ",".join(cols) + "\n" + "".join(",".join(f"{row[c]:.6g}" for c in cols) + "\n" for row in rows)


def write_outputs(result: DesignResult, out_dir: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Write shaper.json, result.json, history.csv (and pareto/robustness CSVs) and figures to ``out_dir``.

    Only files an earlier ``design`` wrote are replaced (module docstring).

    Parameters
    ----------
    result : DesignResult
        What :func:`sloshshaper.design.design` returned.
    out_dir : path
        The output directory (new, empty or an earlier ``design`` output).
    force : bool
        Allow a directory that is neither empty nor an earlier ``design`` output (its
        files are kept, never replaced).

    Returns
    -------
    Path
        ``out_dir``.

    Raises
    ------
    SloshshaperError
        ``out_dir`` cannot be written, or is neither empty nor an earlier ``design``
        output (without ``force``); nothing is changed then.
    """

    def render(tmp: Path) -> None:
        (tmp / "shaper.json").write_text(json.dumps(result.shaper_dict(), indent=2) + "\n", encoding="utf-8")
        d = result.to_dict()
        (tmp / "result.json").write_text(json.dumps(d, indent=2, allow_nan=False) + "\n", encoding="utf-8")
        (tmp / "history.csv").write_text(result.history_csv(), encoding="utf-8")
        if result.robustness is not None:
            (tmp / "robustness.csv").write_text(_robustness_csv(d["robustness"]), encoding="utf-8")
        if result.pareto is not None:
            (tmp / "pareto.csv").write_text(_pareto_csv(result), encoding="utf-8")
        from sloshshaper.plotting.figure import release

        for name, fig in result.plot("all").items():
            fig.savefig(tmp / f"{name}.png", dpi=110)
            release(fig)

    return write_directory(out_dir, render, owner=_OWNER, force=force, last=("result.json",))
