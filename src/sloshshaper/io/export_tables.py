"""JSON and CSV exports of a shaper: the data files (see :mod:`.export` for the formats)."""

from __future__ import annotations

import csv
import io
from typing import Any

from sloshshaper import __version__
from sloshshaper.io.export_common import ShaperFile
from sloshshaper.shapers.profiles import ShapedProfile
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import GridRounding

__all__ = ["export_csv_impulses", "export_csv_profile", "export_json"]


# ----------------------------------------------------------------------------- json / csv
def _f(x: float) -> str:
    return repr(float(x))


def export_json(
    loaded: ShaperFile,
    rounding: GridRounding | None = None,
    shaped: ShapedProfile | None = None,
) -> dict[str, Any]:
    """The export object: the shaper, its grid rounding and shaped-profile figures when given.

    Parameters
    ----------
    loaded : ShaperFile
        The shaper with its name and design point (``freq_hz``, ``zeta``; None when unknown).
    rounding : GridRounding, optional
        The shaper on a controller's sample grid; adds a ``"rounding"`` entry
        (:meth:`GridRounding.to_dict`).
    shaped : ShapedProfile, optional
        A profile shaped at that rate; adds a ``"profile"`` entry
        (:meth:`ShapedProfile.to_dict`).

    Returns
    -------
    dict
        JSON-ready: ``name``, ``freq_hz`` (Hz), ``zeta``, ``amplitudes``, ``times`` (s),
        ``duration_s``, ``allow_negative``, ``generator``, plus ``rounding`` and ``profile``
        when given.
    """
    s = loaded.shaper
    out: dict[str, Any] = {
        "name": loaded.name,
        "freq_hz": loaded.freq_hz,
        "zeta": loaded.zeta,
        "amplitudes": s.amplitudes.tolist(),
        "times": s.times_s.tolist(),
        "duration_s": s.duration,
        "allow_negative": s.has_negative,
        "generator": f"sloshshaper {__version__}",
    }
    if rounding is not None:
        out["rounding"] = rounding.to_dict()
    if shaped is not None:
        out["profile"] = shaped.to_dict()
    return out


def export_csv_impulses(shaper: Shaper, rounding: GridRounding | None = None) -> str:
    """``index,amplitude,time_s`` (+ ``delay_samples,rounded_time_s,time_error_s``), one impulse a row.

    Parameters
    ----------
    shaper : Shaper
        The impulses to list.
    rounding : GridRounding, optional
        The same shaper on a sample grid; adds its delays (samples), rounded times (s) and
        time errors (s) as three more columns.

    Returns
    -------
    str
        CSV text with a header row, ``\\n`` line endings, floats written with ``repr``.
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["index", "amplitude", "time_s"]
    if rounding is not None:
        head += ["delay_samples", "rounded_time_s", "time_error_s"]
    w.writerow(head)
    for i, (a, t) in enumerate(zip(shaper.amplitudes, shaper.times_s, strict=True)):
        row = [str(i), _f(a), _f(t)]
        if rounding is not None:
            row += [str(int(rounding.delays_samples[i])), _f(rounding.rounded_times_s[i]),
                    _f(rounding.time_errors_s[i])]
        w.writerow(row)
    return buf.getvalue()


def export_csv_profile(shaped: ShapedProfile) -> str:
    """``time_s,setpoint_m,unshaped_setpoint_m`` at the sample rate; ``setpoint_m`` is the shaped command.

    Parameters
    ----------
    shaped : ShapedProfile
        The profile and its shaped version on one sample grid.

    Returns
    -------
    str
        CSV text with a header row and one row per sample (time in s, setpoints in m),
        ``\\n`` line endings, floats written with ``repr``.
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["time_s", "setpoint_m", "unshaped_setpoint_m"])
    for t, y, x in zip(shaped.t_s, shaped.shaped_m, shaped.unshaped_m, strict=True):
        w.writerow([_f(t), _f(y), _f(x)])
    return buf.getvalue()
