"""Robustness of shapers to the fill level (thesis §4.3.3 and §4.4.2, Figs. 4-9 to 4-12).

A shaper is designed for one fill height ``h_d``; on a production line the liquid is
poured out and the height falls, so the first slosh frequency

    ω_1² = (π g / L) tanh(π h / L)                         (thesis eq. 2-7, Fig. 4-9)

falls with it and a shaper tuned to ``ω_1(h_d)`` loses its grip. :func:`robustness`
simulates the same move with every shaper at every fill (normalized fill ``h / h_d``)
and returns a :class:`RobustnessCurve`: the residual slosh (max |η| at the wall after
the cart settles, DESIGN.md "Metrics"), absolute (Figs. 4-10, 4-12) and as a
percentage of the unshaped move at the same fill (Fig. 4-11), with the first natural
frequency at each fill (Fig. 4-9).

All moves go to the batched simulator in one call per impulse count, ordered so the
moves at one fill are contiguous (the simulator groups them by their modes).

Examples
--------
>>> from sloshshaper.rig import preset                       # doctest: +SKIP
>>> from sloshshaper.shapers import Shaper                   # doctest: +SKIP
>>> zv = Shaper([0.4, 0.6], [0.0, 0.52], name="ZV")          # doctest: +SKIP
>>> curve = robustness(preset("thesis-lab"), {"unshaped": None, "ZV": zv},
...                    normalized_fills=[0.5, 0.75, 1.0])    # doctest: +SKIP
>>> curve.percent_of_unshaped("ZV").round(0)                 # doctest: +SKIP
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive
from sloshshaper._repr import short_repr
from sloshshaper.analysis.closed_form import closed_form_first_hz
from sloshshaper.shapers import Shaper

if TYPE_CHECKING:
    from sloshshaper.liquid.modes import SloshModes
    from sloshshaper.rig import Rig

__all__ = ["FillFrequencyCurve", "RobustnessCurve", "fill_frequency_curve", "first_excited_hz", "robustness"]

UNSHAPED = "unshaped"


def first_excited_hz(modes: SloshModes) -> float:
    """Frequency of the first mode that lateral motion excites, Hz (Fig. 4-9's model curve).

    Parameters
    ----------
    modes : SloshModes
        The liquid's modes at one fill.

    Returns
    -------
    float

    Raises
    ------
    SloshshaperError
        No mode is excited.
    """
    f = np.asarray(modes.frequencies_hz, dtype=float)
    exc = np.asarray(modes.excited, dtype=bool)
    if not np.any(exc):
        raise SloshshaperError("the liquid model returned no mode that lateral motion excites")
    return float(f[exc][0])


def _design_fill(rig: Rig) -> tuple[float, float]:
    """(fill height, tank length) of the rig, m, read from its modes."""
    modes = rig.modes()
    return float(modes.fill_m), float(modes.length_m)


@dataclass(frozen=True, eq=False)
class FillFrequencyCurve:
    """First slosh frequency against fill height (thesis Fig. 4-9).

    Parameters
    ----------
    design_fill_m : float
        The fill the curve is normalized by, m.
    normalized_fill : (F,) array
        ``h / h_d``.
    fills_m : (F,) array
        ``h``, m.
    analytic_hz : (F,) array
        First-mode frequency from eq. 2-7 (rigid tank, potential flow), Hz.
    model_hz : (F,) array
        First excited mode of the rig's liquid model (FE by default), Hz; NaN where the
        fill does not fit in the tank (the analytic law has no wall height).
    model : str
        Which liquid model gave ``model_hz``.
    """

    design_fill_m: float
    normalized_fill: np.ndarray
    fills_m: np.ndarray
    analytic_hz: np.ndarray
    model_hz: np.ndarray
    model: str = ""

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw it (:func:`sloshshaper.plotting.analysis.fill_frequency_plot`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Draw into it; default a new figure.
        **kwargs
            To :func:`~sloshshaper.plotting.analysis.fill_frequency_plot` (``title``).

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on.
        """
        from sloshshaper.plotting.analysis import fill_frequency_plot

        return fill_frequency_plot(self, ax=ax, **kwargs)

    def to_rows(self) -> tuple[list[str], list[list[float]]]:
        """CSV header and rows (SI units).

        Returns
        -------
        header, rows : list of str, list of list of float
            ``normalized_fill, fill_m, analytic_hz, model_hz``, and one row per fill.
        """
        header = ["normalized_fill", "fill_m", "analytic_hz", "model_hz"]
        rows = [
            [float(a), float(b), float(c), float(d)]
            for a, b, c, d in zip(
                self.normalized_fill, self.fills_m, self.analytic_hz, self.model_hz, strict=True
            )
        ]
        return header, rows


def fill_frequency_curve(
    rig: Rig, normalized_fills: Sequence[float] | np.ndarray, *, max_fill_m: float | None = None
) -> FillFrequencyCurve:
    """First slosh frequency at each ``h = c · h_d`` from eq. 2-7 and from the rig's liquid model.

    The model is evaluated only where ``h ≤ max_fill_m`` (default: where
    ``rig.with_fill(h)`` accepts the fill); elsewhere ``model_hz`` is NaN.

    Parameters
    ----------
    rig : Rig
        Its fill is the design fill h_d, its tank length and liquid model give the curves.
    normalized_fills : (F,) array_like
        The factors c = h / h_d, each > 0.
    max_fill_m : float, optional
        Highest fill the liquid model is evaluated at, m (a refused fill below it raises).

    Returns
    -------
    FillFrequencyCurve
        Analytic and model first-mode frequencies at each fill, Hz.

    Raises
    ------
    SloshshaperError
        If ``normalized_fills`` is empty, ≤ 0 or not finite; with ``max_fill_m``, if the rig
        refuses a fill up to it; if the liquid model excites no mode at a fill.
    """
    c = as_float_array("normalized_fills", normalized_fills)
    if c.size == 0 or np.any(c <= 0):
        raise SloshshaperError(f"normalized_fills must be > 0, got {c.tolist()}")
    h_d, length = _design_fill(rig)
    fills = c * h_d
    analytic = closed_form_first_hz(getattr(rig, "tank", None), fills, length)  # eq. 2-7, Bessel or NaN
    model = np.full(c.size, np.nan)
    name = ""
    for i, h in enumerate(fills):
        if max_fill_m is not None and h > max_fill_m:
            continue
        try:
            modes = rig.with_fill(float(h)).modes()
        except SloshshaperError:
            if max_fill_m is not None:
                raise
            continue
        model[i] = first_excited_hz(modes)
        name = str(modes.model)
    return FillFrequencyCurve(h_d, c, fills, analytic, model, name)


@dataclass(frozen=True, eq=False, repr=False)
class RobustnessCurve:
    """Simulated metrics of several shapers over a range of fill heights.

    Parameters
    ----------
    names : tuple of str
        Shaper labels, in the order given (``"unshaped"`` for ``None``).
    shapers : tuple of (Shaper or None)
        The shapers; ``None`` is the unshaped (step) move.
    design_fill_m : float
        Fill the shapers were designed at, m (normalizes the fills).
    fills_m : (F,) array
        Fill heights simulated, m, ascending.
    natural_frequency_hz : (F,) array
        First excited mode of the rig's liquid model at each fill, Hz (Fig. 4-9).
    analytic_frequency_hz : (F,) array
        Closed-form first mode at each fill, Hz (eq. 2-7, Bessel roots; NaN for a container without).
    residual_slosh_m, settling_time_s, peak_slosh_m : (S, F) arrays
        Metrics (DESIGN.md) of shaper ``s`` at fill ``f``: m, s, m.
    unshaped_residual_slosh_m, unshaped_settling_time_s, unshaped_peak_slosh_m : (F,) arrays
        The unshaped move at each fill (the reference of the percentages).
    duration_s : float
        Simulated duration of each move, s.
    settled : (S, F) bool array, optional
        False where the cart had not settled within ``duration_s`` (its metrics then refer
        to the end of the run); default all True.

    Raises
    ------
    SloshshaperError
        If the names are not unique or do not match the shapers, an array does not have
        one entry per fill (or (S, F)), a value is not finite, or design_fill_m is ≤ 0.
    """

    names: tuple[str, ...]
    shapers: tuple[Shaper | None, ...]
    design_fill_m: float
    fills_m: np.ndarray
    natural_frequency_hz: np.ndarray
    analytic_frequency_hz: np.ndarray
    residual_slosh_m: np.ndarray
    settling_time_s: np.ndarray
    peak_slosh_m: np.ndarray
    unshaped_residual_slosh_m: np.ndarray
    unshaped_settling_time_s: np.ndarray
    unshaped_peak_slosh_m: np.ndarray
    duration_s: float
    settled: np.ndarray | None = None

    def __post_init__(self) -> None:
        s, f = len(self.names), np.asarray(self.fills_m).size
        if len(self.shapers) != s or len(set(self.names)) != s:
            raise SloshshaperError("names must be unique and match the shapers one to one")
        fills = as_float_array("fills_m", self.fills_m)
        object.__setattr__(self, "fills_m", fills)
        for name in ("natural_frequency_hz", "analytic_frequency_hz", "unshaped_residual_slosh_m",
                     "unshaped_settling_time_s", "unshaped_peak_slosh_m"):
            raw = np.asarray(getattr(self, name), dtype=float)
            nan = np.isnan(raw) if name == "analytic_frequency_hz" else np.zeros(raw.shape, dtype=bool)
            arr = as_float_array(name, np.where(nan, 0.0, raw))  # NaN only where there is no closed form
            arr = np.where(nan, np.nan, arr) if np.any(nan) else arr
            arr.setflags(write=False)
            if arr.size != f:
                raise SloshshaperError(f"{name} has {arr.size} entries, fills_m has {f}")
            object.__setattr__(self, name, arr)
        for name in ("residual_slosh_m", "settling_time_s", "peak_slosh_m"):
            arr = as_float_array(name, np.reshape(getattr(self, name), (s, f)), ndim=2)
            object.__setattr__(self, name, arr)
        check_positive("design_fill_m", self.design_fill_m, "m")
        ok = np.ones((s, f), dtype=bool) if self.settled is None else np.array(self.settled, dtype=bool)
        ok = ok.reshape(s, f)
        ok.setflags(write=False)
        object.__setattr__(self, "settled", ok)

    def __repr__(self) -> str:
        return short_repr(
            self,
            names=self.names,
            design_fill_m=self.design_fill_m,
            fills=self.fills_m.size,
            fills_m=(float(self.fills_m[0]), float(self.fills_m[-1])) if self.fills_m.size else (),
            duration_s=self.duration_s,
        )

    # ------------------------------------------------------------------ views
    @property
    def normalized_fill(self) -> np.ndarray:
        """``h / h_d`` at each simulated fill."""
        return self.fills_m / self.design_fill_m

    def index(self, name: str) -> int:
        """Row of shaper ``name``.

        Parameters
        ----------
        name : str
            One of :attr:`names`.

        Returns
        -------
        int
            Its row in the (S, F) metric arrays.

        Raises
        ------
        SloshshaperError
            If no shaper has that name.
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise SloshshaperError(f"no shaper named {name!r}; have {', '.join(self.names)}") from None

    def residual(self, name: str) -> np.ndarray:
        """Residual slosh of shaper ``name`` at each fill, m.

        Parameters
        ----------
        name : str
            One of :attr:`names`.

        Returns
        -------
        (F,) ndarray of m
        """
        return self.residual_slosh_m[self.index(name)]

    def percent_of_unshaped(self, name: str) -> np.ndarray:
        """Residual slosh of ``name`` as % of the unshaped residual at the same fill (Fig. 4-11).

        Parameters
        ----------
        name : str
            One of :attr:`names`.

        Returns
        -------
        (F,) ndarray of %
        """
        return 100.0 * self.residual(name) / self.unshaped_residual_slosh_m

    def worst_residual_m(self, name: str, lo: float = 0.5, hi: float = 1.0) -> float:
        """Largest residual of ``name`` over the normalized fills in ``[lo, hi]``, m.

        Parameters
        ----------
        name : str
            One of :attr:`names`.
        lo, hi : float, default 0.5, 1.0
            The band of normalized fills h / h_d (inclusive).

        Returns
        -------
        float, m

        Raises
        ------
        SloshshaperError
            If no simulated fill lies in the band, or no shaper has that name.
        """
        c = self.normalized_fill
        sel = (c >= lo - 1e-9) & (c <= hi + 1e-9)
        if not np.any(sel):
            raise SloshshaperError(
                f"no simulated fill in [{lo:g}, {hi:g}] of the design fill; have {c.min():.3g}..{c.max():.3g}"
            )
        return float(np.max(self.residual(name)[sel]))

    # --------------------------------------------------------------- exchange
    def to_rows(self) -> tuple[list[str], list[list[float]]]:
        """CSV header and rows: one row per fill, columns per shaper (SI units).

        Returns
        -------
        header, rows : list of str, list of list of float
            Fill and frequency columns, the unshaped residual, then per shaper ``<name>_``
            ``residual_slosh_m``, ``percent_of_unshaped``, ``settling_time_s``,
            ``peak_slosh_m``, ``settled`` (1.0/0.0); one row per fill.
        """
        header = [
            "normalized_fill",
            "fill_m",
            "natural_frequency_hz",
            "analytic_frequency_hz",
            "unshaped_residual_slosh_m",
        ]
        for n in self.names:
            header += [
                f"{n}_residual_slosh_m",
                f"{n}_percent_of_unshaped",
                f"{n}_settling_time_s",
                f"{n}_peak_slosh_m",
                f"{n}_settled",
            ]
        rows = []
        for j in range(self.fills_m.size):
            row = [
                float(self.normalized_fill[j]),
                float(self.fills_m[j]),
                float(self.natural_frequency_hz[j]),
                float(self.analytic_frequency_hz[j]),
                float(self.unshaped_residual_slosh_m[j]),
            ]
            for i, n in enumerate(self.names):
                row += [
                    float(self.residual_slosh_m[i, j]),
                    float(self.percent_of_unshaped(n)[j]),
                    float(self.settling_time_s[i, j]),
                    float(self.peak_slosh_m[i, j]),
                    float(self.settled[i, j]),
                ]
            rows.append(row)
        return header, rows

    def to_csv(self) -> str:
        """The :meth:`to_rows` as CSV text.

        Returns
        -------
        str
            The header line and one line per fill, values to 9 significant digits.
        """
        header, rows = self.to_rows()
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(header)
        w.writerows([[f"{v:.9g}" for v in r] for r in rows])
        return buf.getvalue()

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON description.

        Returns
        -------
        dict
            Fills, frequencies, duration, the unshaped metrics and each shaper's metrics.
        """
        return {
            "design_fill_m": self.design_fill_m,
            "fills_m": self.fills_m.tolist(),
            "normalized_fill": self.normalized_fill.tolist(),
            "natural_frequency_hz": self.natural_frequency_hz.tolist(),
            "analytic_frequency_hz": [None if np.isnan(x) else x  # NaN: no closed form
                                      for x in self.analytic_frequency_hz.tolist()],
            "duration_s": self.duration_s,
            "unshaped": {
                "residual_slosh_m": self.unshaped_residual_slosh_m.tolist(),
                "settling_time_s": self.unshaped_settling_time_s.tolist(),
                "peak_slosh_m": self.unshaped_peak_slosh_m.tolist(),
            },
            "shapers": {
                n: {
                    "shaper": None if s is None else s.to_dict(),
                    "residual_slosh_m": self.residual_slosh_m[i].tolist(),
                    "percent_of_unshaped": self.percent_of_unshaped(n).tolist(),
                    "settling_time_s": self.settling_time_s[i].tolist(),
                    "peak_slosh_m": self.peak_slosh_m[i].tolist(),
                    "settled": self.settled[i].tolist(),
                }
                for i, (n, s) in enumerate(zip(self.names, self.shapers, strict=True))
            },
        }

    def plot(self, kind: str = "absolute", ax: Any = None, **kwargs: Any) -> Any:
        """Draw ``kind`` = ``"absolute"`` (Figs. 4-10, 4-12), ``"percent"`` (Fig. 4-11) or
        ``"frequency"`` (Fig. 4-9) with :mod:`sloshshaper.plotting.analysis`.

        Parameters
        ----------
        kind : {"absolute", "percent", "frequency"}, default "absolute"
            Which figure.
        ax : matplotlib.axes.Axes, optional
            Draw into it; default a new figure.
        **kwargs
            To :func:`~sloshshaper.plotting.analysis.robustness_plot` (names, title, band).

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on.
        """
        from sloshshaper.plotting.analysis import robustness_plot

        return robustness_plot(self, kind=kind, ax=ax, **kwargs)


def robustness(
    rig: Rig,
    shapers: Mapping[str, Shaper | None],
    fills_m: Sequence[float] | np.ndarray | None = None,
    *,
    normalized_fills: Sequence[float] | np.ndarray | None = None,
    design_fill_m: float | None = None,
    duration_s: float = 6.0,
) -> RobustnessCurve:
    """Simulate every shaper at every fill height and collect the metrics.

    Parameters
    ----------
    rig : Rig
        The rig (``rig.with_fill(h)``, ``rig.modes()``) whose move is simulated.
    shapers : mapping of name -> Shaper or None
        The shapers to compare; ``None`` is the unshaped move. The unshaped move is
        always simulated as the reference of the percentages, whether listed or not.
    fills_m : sequence of float, optional
        Absolute fill heights, m. Give this or ``normalized_fills``.
    normalized_fills : sequence of float, optional
        Fills as multiples of ``design_fill_m``.
    design_fill_m : float, optional
        The fill the shapers were designed at, m (default: the rig's fill).
    duration_s : float
        Simulated duration of each move, s (long enough for the cart to settle).

    Returns
    -------
    RobustnessCurve

    Raises
    ------
    SloshshaperError
        No shapers, both or neither of ``fills_m`` / ``normalized_fills``, a fill the
        rig rejects (e.g. at or above the wall height), or a move that never settles.
    """
    from sloshshaper.simulate import simulate_batch

    if not isinstance(shapers, Mapping) or not shapers:
        raise SloshshaperError("shapers must be a non-empty mapping of name -> Shaper or None")
    for k, v in shapers.items():
        if v is not None and not isinstance(v, Shaper):
            raise SloshshaperError(f"shaper {k!r} must be a Shaper or None, got {type(v).__name__}")
    if (fills_m is None) == (normalized_fills is None):
        raise SloshshaperError("give exactly one of fills_m and normalized_fills")
    rig_fill, length = _design_fill(rig)
    h_d = rig_fill if design_fill_m is None else check_positive("design_fill_m", design_fill_m, "m")
    if fills_m is not None:
        fills = as_float_array("fills_m", fills_m)
    else:
        fills = as_float_array("normalized_fills", normalized_fills) * h_d
    if fills.size == 0 or np.any(fills <= 0):
        raise SloshshaperError(f"fill heights must be > 0 m, got {fills.tolist()}")
    fills = np.unique(fills)
    duration = check_positive("duration_s", duration_s, "s")

    names = tuple(str(k) for k in shapers)
    entries: tuple[Shaper | None, ...] = tuple(shapers.values())
    # Distinct shapers to simulate: the unshaped step first, then every listed shaper.
    unshaped = Shaper([1.0], [0.0], name=UNSHAPED)
    runs: list[Shaper] = [unshaped]
    row_of: list[int] = []
    for s in entries:
        if s is None:
            row_of.append(0)
        else:
            row_of.append(len(runs))
            runs.append(s)

    freq = np.empty(fills.size)
    for j, h in enumerate(fills):
        freq[j] = first_excited_hz(rig.with_fill(float(h)).modes())
    analytic = closed_form_first_hz(getattr(rig, "tank", None), fills, length)  # eq. 2-7, Bessel or NaN

    n_runs, n_fill = len(runs), fills.size
    res = np.empty((n_runs, n_fill))
    ts = np.empty((n_runs, n_fill))
    pk = np.empty((n_runs, n_fill))
    ok = np.ones((n_runs, n_fill), dtype=bool)
    by_k: dict[int, list[int]] = {}
    for r, s in enumerate(runs):
        by_k.setdefault(len(s), []).append(r)
    for k, idx in by_k.items():
        # fill-major order: all moves at one fill are contiguous (one modal model each)
        amps = np.array([runs[r].amplitudes for _ in fills for r in idx], dtype=float).reshape(-1, k)
        times = np.array([runs[r].times_s for _ in fills for r in idx], dtype=float).reshape(-1, k)
        fill_col = np.repeat(fills, len(idx))
        batch = simulate_batch(rig, amps, times, fills_m=fill_col, duration_s=duration)
        shape = (n_fill, len(idx))
        res[idx] = np.asarray(batch.residual_slosh_m, dtype=float).reshape(shape).T
        ts[idx] = np.asarray(batch.settling_time_s, dtype=float).reshape(shape).T
        pk[idx] = np.asarray(batch.peak_slosh_m, dtype=float).reshape(shape).T
        ok[idx] = np.asarray(batch.settled, dtype=bool).reshape(shape).T
    if not np.all(np.isfinite(ts)):
        bad = np.argwhere(~np.isfinite(ts))[0]
        raise SloshshaperError(
            f"the move with shaper {runs[bad[0]].name or bad[0]!r} at fill {fills[bad[1]]:.4g} m "
            f"did not settle within duration_s = {duration:g} s; simulate longer"
        )
    rows = np.array(row_of, dtype=int)
    return RobustnessCurve(
        names=names,
        shapers=entries,
        design_fill_m=h_d,
        fills_m=fills,
        natural_frequency_hz=freq,
        analytic_frequency_hz=analytic,
        residual_slosh_m=res[rows],
        settling_time_s=ts[rows],
        peak_slosh_m=pk[rows],
        unshaped_residual_slosh_m=res[0],
        unshaped_settling_time_s=ts[0],
        unshaped_peak_slosh_m=pk[0],
        duration_s=duration,
        settled=ok[rows],
    )
