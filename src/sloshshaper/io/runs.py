"""Recorded runs: read what the encoders of a real rig recorded into a validated `Run`.

A *run* is one move of the cart: the time, the cart position (cart encoder), the water
level at the wall sensor (float + arm + encoder, thesis §3.1.1) and, when recorded, the
commanded position. The reader accepts what a lab PC typically writes:

* comma-, semicolon- or tab-separated columns (auto-detected from the header line; with
  semicolons a decimal comma ``0,5`` is accepted and said so in :attr:`Run.notes`);
* ``#`` comment lines before the header carrying metadata as ``# key: value``:
  ``units`` (``t=s, x=counts, level=counts``), ``distance_m``, ``fill_m``, ``shaper``
  (``0.4@0, 0.6@0.52`` or the JSON of ``sloshshaper shaper --json``),
  ``cart_cm_per_count``, ``level_cm_per_count``; other comment lines are kept verbatim
  (:attr:`Run.comments`), but a key that is a near-miss of a known one is an error;
* units either as column-name suffixes (``t_s``, ``x_m``, ``x_counts``, ``level_cm``,
  ``x [mm]``, ``t (ms)``), in the ``# units:`` line, or passed by the caller
  (``units={"x": "counts"}``, the command line ``--units x=counts``). Two sources that
  disagree are an error; a column with no unit is an error — nothing is guessed;
* raw encoder counts, converted with calibration constants (defaults thesis appendix A:
  cart 0.00454 cm/count, water level 0.0087 cm/count);
* trailing blank lines;
* the CSV that ``sloshshaper simulate --csv`` writes (``t_s, x_m, v_m_per_s, x_cmd_m,
  voltage_V, wall_elevation_m``), so a simulated run can be fed straight back in.

Validation raises :class:`~sloshshaper.SloshshaperError` naming the line and column:
unknown columns, unknown units, missing or non-numeric or non-finite samples, a wrong
field count, a blank line inside the data, time not strictly increasing. A time grid
whose steps vary by more than 0.1 % of the median step is resampled (linear
interpolation) onto a uniform grid with the median step, and :attr:`Run.notes` says so.
A step longer than 100 × the median (``MAX_GAP_RATIO``: a corrupt timestamp or lost
data), a file of more than 2 000 000 rows, or a uniform grid of more than 2 000 000
samples (``MAX_RUN_SAMPLES``, the simulator's step limit) is refused with the line and
the value, before anything is resampled.

Sign conventions: the level is the free-surface elevation at the sensor wall, positive
up, zero at rest; it corresponds to the simulator's ``wall_elevation`` (the wall node at
x = 0, the rear wall when the cart moves towards +x, see :mod:`sloshshaper.liquid.modes`).
A sensor mounted the other way round is handled with a negative calibration constant.

References
----------
.. [1] Thesis, §3.1 (experimental set-up, float sensor) and appendix A, table A-1
   (encoder calibration constants), ``reference/thesis-input-shapers-liquid-slosh.txt``.

This module gathers the public names; the code lives in :mod:`.run_types` (``Run``,
``Calibration``, the writer), :mod:`.run_columns` (column names and units) and
:mod:`.run_reader` (the reader, step by step).

Examples
--------
>>> r = Run(t_s=[0.0, 0.01], x_m=[0.0, 4.54e-4], level_m=[0.0, 8.7e-5])
>>> import pathlib, tempfile
>>> p = write_run(pathlib.Path(tempfile.mkdtemp()) / "run.csv", r, counts=True)
>>> read_run(p).x_m.tolist() == r.x_m.tolist()
True
>>> parse_units("t=ms, x=counts")
{'t': 'ms', 'x': 'counts'}
"""

from sloshshaper.io.run_columns import parse_impulses, parse_units
from sloshshaper.io.run_reader import read_run
from sloshshaper.io.run_types import (
    CART_CM_PER_COUNT,
    LEVEL_CM_PER_COUNT,
    UNIFORM_RTOL,
    Calibration,
    Run,
    format_run,
    write_run,
)

__all__ = [
    "CART_CM_PER_COUNT",
    "LEVEL_CM_PER_COUNT",
    "UNIFORM_RTOL",
    "Calibration",
    "Run",
    "format_run",
    "parse_impulses",
    "parse_units",
    "read_run",
    "write_run",
]
