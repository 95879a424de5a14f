"""The recorded-run value objects: :class:`Calibration` and :class:`Run`, and the CSV writer.

Reading is :mod:`.run_reader` (columns and units: :mod:`.run_columns`); :mod:`.runs`
describes the file format and gathers the public names.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_nonnegative, check_positive
from sloshshaper._repr import short_repr
from sloshshaper.shapers.shaper import Shaper

__all__ = [
    "CART_CM_PER_COUNT",
    "LEVEL_CM_PER_COUNT",
    "MAX_GAP_RATIO",
    "MAX_RUN_SAMPLES",
    "MIN_RUN_DISTANCE_M",
    "UNIFORM_RTOL",
    "Calibration",
    "Run",
    "format_run",
    "resample_run",
    "write_run",
]

#: Cart encoder calibration constant, cm/count (thesis appendix A, table A-1).
CART_CM_PER_COUNT = 0.00454
#: Water-level encoder calibration constant, cm/count (thesis appendix A, table A-1).
LEVEL_CM_PER_COUNT = 0.0087

#: Relative spread of the time steps (vs the median step) above which a run is resampled.
UNIFORM_RTOL = 1e-3
#: Most samples of a run, as read or resampled (a resource limit, checked before the grid
#: is allocated). It is the simulator's step limit (``sloshshaper.simulate.grid.MAX_STEPS``),
#: so that ``compare`` and ``fit`` can simulate any run on its own grid: 2 000 000 samples
#: are 33 minutes at 1 kHz, ~16 MB per channel. One corrupt timestamp (1e6 s at the end of
#: a 6 s run at 1 kHz) asked for 10⁹ samples, 7.45 GiB, before this limit.
MAX_RUN_SAMPLES = 2_000_000

#: Smallest accepted |move distance| of a run, m (0.1 mm, below the cart encoder's resolution
#: of a useful move; 1e-300 m overflowed the fit's residuals, normalised by the distance).
MIN_RUN_DISTANCE_M = 1e-4
#: Largest time step, as a multiple of the median step, that resampling bridges. A longer
#: step is a corrupt timestamp or lost data: linear interpolation across more than 100
#: samples would invent a straight line where the slosh was never recorded.
MAX_GAP_RATIO = 100.0


@dataclass(frozen=True)
class Calibration:
    """Encoder calibration constants, cm per count (the unit thesis appendix A uses).

    Parameters
    ----------
    cart_cm_per_count : float
        Cart position encoder, default 0.00454 cm/count (thesis table A-1).
    level_cm_per_count : float
        Water-level encoder, default 0.0087 cm/count (thesis table A-1). Negative
        flips the sign (a sensor arm mounted the other way round).

    Raises
    ------
    SloshshaperError
        If a constant is not a finite real number or is zero.

    Examples
    --------
    >>> Calibration().cart_m_per_count
    4.54e-05
    """

    cart_cm_per_count: float = CART_CM_PER_COUNT
    level_cm_per_count: float = LEVEL_CM_PER_COUNT

    def __post_init__(self) -> None:
        for name in ("cart_cm_per_count", "level_cm_per_count"):
            v = check_finite(name, getattr(self, name))
            if v == 0.0:
                raise SloshshaperError(f"{name} must be non-zero cm/count, got 0")
            object.__setattr__(self, name, v)

    @property
    def cart_m_per_count(self) -> float:
        """Cart encoder constant in m/count."""
        return self.cart_cm_per_count * 1e-2

    @property
    def level_m_per_count(self) -> float:
        """Water-level encoder constant in m/count."""
        return self.level_cm_per_count * 1e-2


def _frozen(name: str, values: object, n: int | None = None) -> np.ndarray:
    arr = np.array(values, dtype=np.float64)
    if arr.ndim != 1:
        raise SloshshaperError(f"{name} must be 1-dimensional, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise SloshshaperError(f"{name} has {arr.size} samples, t_s has {n}")
    bad = ~np.isfinite(arr)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise SloshshaperError(f"{name}[{i}] must be finite, got {arr[i]}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False, repr=False)
class Run:
    """One recorded (or simulated) move, in SI units on a uniform time grid.

    Parameters
    ----------
    t_s : (n,) array
        Sample times, s, strictly increasing and uniformly spaced (``read_run`` resamples
        otherwise). The move command starts at t = 0; earlier samples are pre-trigger.
    x_m : (n,) array
        Cart position, m (zero where the encoder was zeroed, the start of the move).
    level_m : (n,) array
        Free-surface elevation at the wall sensor, m, positive up, zero at rest.
    x_cmd_m : (n,) array or None
        Commanded (shaped) cart position, m, when it was recorded.
    v_m_per_s, voltage_v : (n,) array or None
        Cart velocity (m/s) and motor voltage (V), when present (simulator CSVs).
    shaper : Shaper or None
        The shaper the run used, when declared (``# shaper: ...``).
    distance_m, fill_m : float or None
        Move distance and fill height, m, when declared. ``fill_m == 0`` marks a run
        without liquid (a motor-only run, thesis §3.2.1).
    source : str
        File the run came from ("" when built in memory).
    notes : tuple of str
        What the reader did beyond parsing (unit conversions, resampling, decimal comma).
    comments : tuple of str
        Free-text comment lines of the file, verbatim.

    Raises
    ------
    SloshshaperError
        If ``t_s`` has fewer than 2 samples, is not strictly increasing or not uniformly
        spaced (steps within 0.1 % of the median); a channel is not 1-dimensional, has a
        length other than ``t_s``'s or a non-finite sample; ``shaper`` is not a
        :class:`Shaper`; ``distance_m`` is not finite or below :data:`MIN_RUN_DISTANCE_M`
        in magnitude; ``fill_m`` is negative or
        not finite.

    Examples
    --------
    >>> import numpy as np
    >>> r = Run(t_s=np.arange(3) * 0.01, x_m=[0, 0.001, 0.002], level_m=[0, 0, 0.0001])
    >>> r.dt_s, r.duration_s
    (0.01, 0.02)
    """

    t_s: np.ndarray
    x_m: np.ndarray
    level_m: np.ndarray
    x_cmd_m: np.ndarray | None = None
    v_m_per_s: np.ndarray | None = None
    voltage_v: np.ndarray | None = None
    shaper: Shaper | None = None
    distance_m: float | None = None
    fill_m: float | None = None
    source: str = ""
    notes: tuple[str, ...] = field(default=())
    comments: tuple[str, ...] = field(default=())

    def __repr__(self) -> str:
        return short_repr(
            self,
            label=self.label,
            samples=self.t_s.size,
            dt_s=self.dt_s,
            distance_m=self.distance_m,
            fill_m=self.fill_m,
            shaper=None if self.shaper is None else self.shaper.name,
        )

    def __post_init__(self) -> None:
        t = _frozen("t_s", self.t_s)
        if t.size < 2:
            raise SloshshaperError(f"a run needs at least 2 samples, got {t.size}")
        steps = np.diff(t)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0))
            raise SloshshaperError(
                f"t_s must be strictly increasing, got t[{i}] = {t[i]:.6g} s >= t[{i + 1}] = {t[i + 1]:.6g} s"
            )
        med = float(np.median(steps))
        if np.max(np.abs(steps - med)) > UNIFORM_RTOL * med:
            raise SloshshaperError(
                "t_s must be uniformly spaced (steps within 0.1 % of the median); "
                "read_run resamples, or use Run.resampled()"
            )
        set_ = object.__setattr__
        set_(self, "t_s", t)
        n = t.size
        set_(self, "x_m", _frozen("x_m", self.x_m, n))
        set_(self, "level_m", _frozen("level_m", self.level_m, n))
        for name in ("x_cmd_m", "v_m_per_s", "voltage_v"):
            val = getattr(self, name)
            if val is not None:
                set_(self, name, _frozen(name, val, n))
        if self.shaper is not None and not isinstance(self.shaper, Shaper):
            raise SloshshaperError(f"shaper must be a Shaper or None, got {type(self.shaper).__name__}")
        if self.distance_m is not None:
            d = check_finite("distance_m", self.distance_m)
            if abs(d) < MIN_RUN_DISTANCE_M:
                raise SloshshaperError(
                    f"distance_m must have |distance| >= {MIN_RUN_DISTANCE_M:g} m, got {d:g}"
                )
            set_(self, "distance_m", d)
        if self.fill_m is not None:
            set_(self, "fill_m", check_nonnegative("fill_m", self.fill_m, "m"))
        set_(self, "notes", tuple(str(s) for s in self.notes))
        set_(self, "comments", tuple(str(s) for s in self.comments))
        set_(self, "source", str(self.source))

    # ------------------------------------------------------------------ views
    @property
    def dt_s(self) -> float:
        """Sample period, s."""
        return float(np.median(np.diff(self.t_s)))

    @property
    def duration_s(self) -> float:
        """Last sample time minus the first, s."""
        return float(self.t_s[-1] - self.t_s[0])

    @property
    def has_liquid(self) -> bool:
        """False only for runs declared without liquid (``fill_m == 0``)."""
        return self.fill_m is None or self.fill_m > 0.0

    @property
    def label(self) -> str:
        """Short name for plots and reports (file stem, or "run")."""
        return Path(self.source).stem if self.source else "run"

    def metadata(self) -> dict:
        """Plain-JSON description of everything but the samples.

        Returns
        -------
        dict
            ``source``, ``samples`` (count), ``dt_s``, ``duration_s`` (s), ``distance_m``,
            ``fill_m`` (m or None), ``shaper`` (:meth:`Shaper.to_dict` or None),
            ``has_command`` (bool) and ``notes`` (list of str).
        """
        return {
            "source": self.source,
            "samples": int(self.t_s.size),
            "dt_s": self.dt_s,
            "duration_s": self.duration_s,
            "distance_m": self.distance_m,
            "fill_m": self.fill_m,
            "shaper": None if self.shaper is None else self.shaper.to_dict(),
            "has_command": self.x_cmd_m is not None,
            "notes": list(self.notes),
        }

    # ------------------------------------------------------------------ copies
    def resampled(self, dt_s: float) -> Run:
        """Return a copy linearly interpolated onto a uniform grid of step ``dt_s``.

        Parameters
        ----------
        dt_s : float
            The new sample period, s; the grid is ``t_s[0] + k dt_s`` up to the last sample.

        Returns
        -------
        Run
            Every channel interpolated, the metadata kept, a note saying how it was resampled.

        Raises
        ------
        SloshshaperError
            If ``dt_s`` is not finite and > 0, or so long that the grid has fewer than 2 samples.
        """
        return resample_run(self.t_s, self._channels(), check_positive("dt_s", dt_s, "s"), self)

    def shifted(self, move_start_s: float) -> Run:
        """Return a copy whose time axis starts the move at t = 0 (``t − move_start_s``).

        For loggers that stamp absolute or free-running times: the simulator starts the
        command at t = 0, so give the time of the command step in the file's time base.

        Parameters
        ----------
        move_start_s : float
            Time of the move's start in the run's current time base, s.

        Returns
        -------
        Run
            The same samples with ``t_s − move_start_s``, and a note saying so.

        Raises
        ------
        SloshshaperError
            If ``move_start_s`` is not a finite real number.
        """
        t0 = check_finite("move_start_s", move_start_s)
        return _copy(self, t_s=self.t_s - t0,
                     notes=(*self.notes, f"time shifted by −{t0:.6g} s (move start at t = 0)"))

    def zeroed(self) -> Run:
        """Return a copy with the cart position and water level taken relative to t = 0.

        Encoders count from where they were reset; the model starts at x = 0 with a
        level surface. The values at t = 0 (interpolated) are subtracted from the cart
        position, the command and the level, and the note says by how much.

        Returns
        -------
        Run
            The copy, with a note giving the cart (m) and level (m) offsets subtracted.

        Raises
        ------
        SloshshaperError
            If t = 0 is outside the run's time span.
        """
        if not self.t_s[0] <= 0.0 <= self.t_s[-1]:
            raise SloshshaperError(
                f"cannot zero at t = 0: the run spans {self.t_s[0]:.6g}..{self.t_s[-1]:.6g} s"
            )
        x0 = float(np.interp(0.0, self.t_s, self.x_m))
        l0 = float(np.interp(0.0, self.t_s, self.level_m))
        kw: dict[str, object] = {"x_m": self.x_m - x0, "level_m": self.level_m - l0}
        if self.x_cmd_m is not None:
            kw["x_cmd_m"] = self.x_cmd_m - x0
        note = f"zeroed at t = 0: cart −{x0:.6g} m, level −{l0:.6g} m"
        return _copy(self, notes=(*self.notes, note), **kw)

    def _channels(self) -> dict[str, np.ndarray]:
        out = {"x_m": self.x_m, "level_m": self.level_m}
        for name in ("x_cmd_m", "v_m_per_s", "voltage_v"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        return out


def _copy(run: Run, **changes: object) -> Run:
    import dataclasses

    return dataclasses.replace(run, **changes)  # type: ignore[arg-type]


def resample_run(t: np.ndarray, channels: dict[str, np.ndarray], dt: float, base: Run | None,
                 **kw: object) -> Run:
    """A :class:`Run` on the uniform grid ``t[0] + k dt``, channels linearly interpolated.

    Parameters
    ----------
    t : (n,) ndarray
        Increasing sample times, s.
    channels : dict of str to (n,) ndarray
        :class:`Run` field name -> samples (``x_m``, ``level_m``...).
    dt : float
        The new step, s.
    base : Run or None
        Run whose metadata the result keeps (its notes first).
    **kw
        Further :class:`Run` fields (``notes`` are prepended to the resampling note).

    Returns
    -------
    Run
        With a note saying how it was resampled.

    Raises
    ------
    SloshshaperError
        When the grid would hold more than :data:`MAX_RUN_SAMPLES` samples (checked
        before it is allocated).
    """
    span = float(t[-1] - t[0])
    count = span / dt * (1 + 1e-12)
    if not count < MAX_RUN_SAMPLES:  # also inf / nan
        raise SloshshaperError(
            f"resampling {span:.6g} s of run onto a {dt:.6g} s grid needs {count:.6g} samples, above the "
            f"limit of {MAX_RUN_SAMPLES} (a corrupt timestamp, or a step too fine for the run's length?)"
        )
    n = math.floor(count) + 1
    grid = t[0] + dt * np.arange(n)
    data = {k: np.interp(grid, t, v) for k, v in channels.items()}
    note = (
        f"resampled from {t.size} non-uniform samples (steps {np.min(np.diff(t)):.6g} to "
        f"{np.max(np.diff(t)):.6g} s) onto a uniform {dt:.6g} s grid by linear interpolation"
    )
    if base is not None:
        kw = {
            "shaper": base.shaper, "distance_m": base.distance_m, "fill_m": base.fill_m,
            "source": base.source, "notes": base.notes, "comments": base.comments, **kw,
        }
    notes = (*tuple(kw.pop("notes", ())), note)  # type: ignore[arg-type]
    return Run(t_s=grid, notes=notes, **data, **kw)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------- writer

def _one_line(text: str) -> str:
    """``text`` as one comment line: characters that ``str.splitlines`` breaks on, and other
    control characters, written as ``\\uXXXX``, so that one comment stays one line."""
    return "".join(
        f"\\u{ord(ch):04x}" if (ord(ch) < 0x20 and ch != "\t") or 0x7F <= ord(ch) <= 0x9F
        or ch in "\u2028\u2029" else ch
        for ch in text
    )


def format_run(run: Run, *, counts: bool = False, separator: str = ",",
               calibration: Calibration | None = None) -> str:
    """The CSV text :func:`read_run` reads back into ``run``: metadata lines, header, rows.

    ``counts=True`` writes the cart, command and level channels as whole encoder counts
    (rounded) with the calibration lines, as a lab PC records them; otherwise SI values
    with unit suffixes (``t_s, x_m, level_m, x_cmd_m``).

    Parameters
    ----------
    run : Run
        The run to write.
    counts : bool
        Write cart, command and level as encoder counts with ``calibration``'s
        constants (default False: SI values, m).
    separator : str
        Column separator: ``","`` (default), ``";"`` or a tab.
    calibration : Calibration, optional
        Encoder constants for ``counts=True`` (default the thesis values, table A-1).

    Returns
    -------
    str
        The CSV text: ``# key: value`` metadata and comment lines, a header row, one row
        per sample, newline-terminated.

    Raises
    ------
    SloshshaperError
        If ``separator`` is not ``","``, ``";"`` or a tab.

    Examples
    --------
    >>> r = Run(t_s=[0.0, 0.01], x_m=[0.0, 4.54e-4], level_m=[0.0, 8.7e-5], distance_m=0.6)
    >>> print(format_run(r, counts=True, separator=";"))
    # distance_m: 0.6
    # cart_cm_per_count: 0.00454
    # level_cm_per_count: 0.0087
    t_s;x_counts;level_counts
    0;0;0
    0.01;10;1
    <BLANKLINE>
    """
    if separator not in (",", ";", "\t"):
        raise SloshshaperError(f"separator must be ',', ';' or a tab, got {separator!r}")
    cal = Calibration() if calibration is None else calibration
    lines = [f"# {_one_line(c.lstrip('#').strip())}" for c in run.comments]
    if run.distance_m is not None:
        lines.append(f"# distance_m: {run.distance_m:.12g}")
    if run.fill_m is not None:
        lines.append(f"# fill_m: {run.fill_m:.12g}")
    if run.shaper is not None:
        lines.append("# shaper: " + ", ".join(
            f"{a:.12g}@{t:.12g}" for a, t in zip(run.shaper.amplitudes, run.shaper.times_s, strict=True)))
    cols: list[tuple[str, np.ndarray, str]] = [("t_s", run.t_s, "%.9g")]
    if counts:
        lines.append(f"# cart_cm_per_count: {cal.cart_cm_per_count:.12g}")
        lines.append(f"# level_cm_per_count: {cal.level_cm_per_count:.12g}")
        cols.append(("x_counts", np.rint(run.x_m / cal.cart_m_per_count), "%d"))
        cols.append(("level_counts", np.rint(run.level_m / cal.level_m_per_count), "%d"))
        if run.x_cmd_m is not None:
            cols.append(("x_cmd_counts", np.rint(run.x_cmd_m / cal.cart_m_per_count), "%d"))
    else:
        cols.append(("x_m", run.x_m, "%.12g"))
        cols.append(("level_m", run.level_m, "%.12g"))
        if run.x_cmd_m is not None:
            cols.append(("x_cmd_m", run.x_cmd_m, "%.12g"))
    if run.v_m_per_s is not None:
        cols.append(("v_m_per_s", run.v_m_per_s, "%.12g"))
    if run.voltage_v is not None:
        cols.append(("voltage_V", run.voltage_v, "%.12g"))
    lines.append(separator.join(c[0] for c in cols))
    for k in range(run.t_s.size):
        lines.append(separator.join(fmt % (int(v[k]) if fmt == "%d" else v[k]) for _, v, fmt in cols))
    return "\n".join(lines) + "\n"


def write_run(path: str | os.PathLike[str], run: Run, **kwargs: object) -> Path:
    """Write :func:`format_run` of ``run`` to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file to write (replaced if it exists; its directory must exist).
    run : Run
        The run to write.
    **kwargs
        ``counts``, ``separator`` and ``calibration``, passed to :func:`format_run`.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    SloshshaperError
        If ``separator`` is not accepted, or ``path`` is a directory or its directory does
        not exist or cannot be written.
    """
    from sloshshaper._files import write_text

    return write_text(path, format_run(run, **kwargs))  # type: ignore[arg-type]
