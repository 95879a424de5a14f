"""Model vs measurement for recorded runs (thesis §3.2.2, Figs. 3-5 to 3-8).

For one :class:`~sloshshaper.io.runs.Run` and a rig, :func:`compare` simulates

* the **closed-loop** model: the rig's motor, friction and P controller follow the run's
  command (the recorded command column when there is one, else the run's shaper and
  distance), so cart motion *and* water level are predicted — what the thesis plots in
  Figs. 3-5 / 3-6;
* the **prescribed-motion** model: the liquid alone, driven by the *measured* cart
  trace, which separates liquid-model errors from motor-model errors;

and reports, on the run's time grid: RMS and peak errors of cart position and water
level, settling time and residual slosh for measurement and both models (DESIGN.md
"Metrics": settled when the cart stays within ±2 % of the distance of its final rest
position; residual = max |η| at the wall after that), and amplitude spectra of the
whole water-level record of all three (Figs. 3-7, 3-8) with the first-mode peak of
each, read from the part after the measured cart settles (during the move the forced
response pulls the peak off the natural frequency), beside the model's mode frequencies.

Spectra: :func:`sloshshaper.analysis.spectra.amplitude_spectrum` — the mean removed,
a Hann window, zero-padded to 8× the record rounded up to a power of two, coherent-gain
scaling so a sinusoid of amplitude A shows a peak ≈ A. The measured cart trace drives
the prescribed-motion model as recorded (linear between samples; the simulator needs no
numerical differentiation, see :mod:`sloshshaper.simulate.prescribed`), so encoder
quantization acts as small broadband forcing that the slosh modes (≤ 10 Hz) filter.

How a run becomes a model input (:func:`run_setup`, nothing guessed silently — each
choice is listed in :attr:`RunSetup.notes`): the command is the run's declared shaper
and distance, else its recorded command column, else an unshaped step of its declared
distance (else an error) — a recorded command that is a staircase from t = 0 is read
back as the impulses of its steps (:func:`staircase_shaper`); the fill is the run's
(0 = no liquid: the liquid density is set to 1e-6 kg/m³ so the cart carries no liquid
mass) or, when the run declares none, the rig's. A run with a voltage column but
neither a command column nor a shaper is an *open-loop* run (e.g. the slow voltage
ramp of a static-friction breakaway test, thesis §3.2.1): the recorded voltage drives
the motor model directly.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper._repr import short_repr
from sloshshaper.io.runs import Run

if TYPE_CHECKING:
    from sloshshaper.analysis.spectra import Spectrum
    from sloshshaper.liquid.modes import SloshModes
    from sloshshaper.rig import Rig
    from sloshshaper.shapers import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = [
    "Comparison",
    "ModelTrace",
    "RunMetrics",
    "RunSetup",
    "TraceErrors",
    "compare",
    "model_on_run",
    "model_step",
    "run_metrics",
    "run_setup",
    "settling_time",
    "staircase_shaper",
]

#: Settling band, fraction of the move distance (DESIGN.md "Metrics").
SETTLING_BAND = 0.02


# ---------------------------------------------------------------------------- run -> model set-up

@dataclass(frozen=True, eq=False)
class RunSetup:
    """How one run is simulated: the rig variant, the command and what was assumed.

    ``shaper`` and ``command_m`` are exclusive: the declared shaper (with
    ``rig.command.distance_m``) or the recorded command (on the run's grid) — the
    position command, or with ``open_loop`` the motor voltage, V.
    """

    rig: Rig
    shaper: Shaper | None
    command_m: np.ndarray | None
    distance_m: float
    has_liquid: bool
    notes: tuple[str, ...]
    open_loop: bool = False


#: liquid density used for runs without liquid (kg/m³): the cart then carries ~1e-9 kg.
NO_LIQUID_DENSITY = 1e-6


def without_liquid(rig: Rig) -> Rig:
    """The rig with a negligible liquid mass (density 1e-6 kg/m³): a motor-and-cart-only run.

    The rig objects cannot express "no liquid" (the fill must be > 0), so this is the
    narrowest stand-in: the liquid then weighs ~4e-10 kg, adds nothing to the cart mass,
    the friction normal force or the sloshing force; its modes are never compared.
    """
    return dataclasses.replace(rig, tank=dataclasses.replace(rig.tank, density_kg_per_m3=NO_LIQUID_DENSITY))


#: A recorded command with at most this many distinct levels is read as a staircase.
MAX_STAIRS = 32


def staircase_shaper(t_s: np.ndarray, x_cmd_m: np.ndarray) -> Shaper | None:
    """The shaper whose steps make ``x_cmd_m``, when the command is a staircase from t = 0.

    A shaped step command is piecewise constant: it holds each level until the next
    impulse. Replaying such a recording sample by sample (linear between samples) would
    turn every step into a one-sample ramp; reading its steps back as impulses
    ``A_i = Δx_i / x_final`` at the sample times where the level changes reproduces the
    command exactly. Returns None unless the command is already non-zero at the first
    sample at or after t = 0 (the first impulse), has at most :data:`MAX_STAIRS` steps
    and ends away from zero.
    """
    from sloshshaper.shapers import Shaper

    t = np.asarray(t_s, dtype=float)
    c = np.asarray(x_cmd_m, dtype=float)
    sel = t >= -1e-12
    t, c = t[sel], c[sel]
    if c.size < 2 or c[-1] == 0.0 or c[0] == 0.0:
        return None
    tol = 1e-9 * max(1.0, float(np.max(np.abs(c))))
    jumps = np.flatnonzero(np.abs(np.diff(c)) > tol) + 1
    if jumps.size > MAX_STAIRS:
        return None
    times = np.concatenate([[0.0], t[jumps] - t[0]])
    levels = np.concatenate([[c[0]], c[jumps]])
    amps = np.diff(np.concatenate([[0.0], levels])) / c[-1]
    try:
        return Shaper(amps / amps.sum(), times, allow_negative=bool(np.any(amps < 0)), name="recorded")
    except SloshshaperError:
        return None


def run_setup(rig: Rig, run: Run) -> RunSetup:
    """The rig variant and command that reproduce ``run`` (see the module docstring)."""
    notes: list[str] = []
    name = run.source or "run"
    if run.t_s[0] > run.dt_s * (1 + 1e-9) or run.t_s[-1] <= 0.0:
        raise SloshshaperError(
            f"{name}: spans {run.t_s[0]:.6g}..{run.t_s[-1]:.6g} s, but the model starts the move at "
            "t = 0 s; shift the time axis to the move start (Run.shifted(move_start_s))"
        )
    open_loop = run.voltage_v is not None and run.x_cmd_m is None and run.shaper is None
    if run.distance_m is not None:
        dist = run.distance_m
    elif open_loop:
        dist = float(run.x_m[-1] - run.x_m[0]) or 1.0
        notes.append(f"open loop: settling band from the travelled {dist:.6g} m")
    elif run.x_cmd_m is not None and run.x_cmd_m[-1] != 0.0:
        dist = float(run.x_cmd_m[-1])
        notes.append(f"distance {dist:.6g} m from the final value of the recorded command")
    else:
        raise SloshshaperError(
            f"{run.source or 'run'}: no move distance: declare '# distance_m: ...' in the file, "
            "record the command column, or pass distance_m to read_run"
        )
    x0 = float(np.interp(0.0, run.t_s, run.x_m))
    if abs(x0) > 0.02 * abs(dist):
        raise SloshshaperError(
            f"{name}: the cart is at {x0:.6g} m when the move starts, the model at 0 m; "
            "zero the encoder trace at the start (Run.zeroed()) or check the units"
        )
    r = rig.with_command(distance_m=dist)
    has_liquid = True
    if run.fill_m is None:
        notes.append(f"fill {r.tank.fill_m:.6g} m from the rig (the run declares none)")
    elif run.fill_m == 0.0:
        has_liquid = False
        r = without_liquid(r)
        notes.append("no liquid (fill 0): motor and cart only")
    else:
        r = r.with_fill(run.fill_m)
    shaper = None
    command = None
    if open_loop:
        command = np.asarray(run.voltage_v, dtype=float)
        notes.append("open loop: the recorded motor voltage drives the model (no controller)")
    elif run.shaper is not None:
        shaper = run.shaper
    elif run.x_cmd_m is not None:
        stairs = staircase_shaper(run.t_s, run.x_cmd_m)
        if stairs is not None:
            shaper = stairs
            notes.append("command: the steps of the recorded command column, read as the shaper "
                         + ", ".join(f"{a:.4g}@{t:.4g}" for a, t in zip(stairs.amplitudes, stairs.times_s,
                                                                        strict=True)))
        else:
            command = np.asarray(run.x_cmd_m, dtype=float)
            notes.append("command: the recorded command column (linear between samples)")
    else:
        notes.append("no shaper declared and no command recorded: unshaped step")
    return RunSetup(r, shaper, command, dist, has_liquid, tuple(notes), open_loop)


#: Finest model step used to match a run's sample period, s (finer loggers are interpolated).
MIN_MODEL_STEP_S = 5e-4


def model_step(rig: Rig, modes: SloshModes, run: Run) -> float:
    """The model's fixed step for ``run``: its sample period when the simulator accepts it.

    Simulating on the run's own grid avoids interpolating the model between its samples
    (a 10 ms model grid read at 2 ms loses ~0.3 % of a 2.6 Hz slosh amplitude). Sample
    periods finer than 0.5 ms, or that do not divide the command resolution, fall back to
    1 ms and then to the simulator's default step.
    """
    from sloshshaper.simulate import choose_step

    for h in (run.dt_s, 1e-3):
        if h >= MIN_MODEL_STEP_S:
            try:
                return choose_step(rig, modes, h)
            except SloshshaperError:
                continue
    return choose_step(rig, modes)


def model_on_run(
    setup: RunSetup,
    run: Run,
    *,
    modes: SloshModes | None = None,
    mode: str = "closed-loop",
    dt_s: float | None = None,
) -> tuple[np.ndarray, np.ndarray, SimResult]:
    """(x_m, level_m, SimResult) of the model on the run's grid (at rest before t = 0).

    ``mode="closed-loop"`` follows the set-up's command; ``"prescribed"`` drives the
    liquid with the measured cart trace.
    """
    from sloshshaper.simulate import choose_step, simulate, simulate_prescribed, simulate_voltage
    from sloshshaper.simulate.grid import MAX_STEPS

    rig = setup.rig
    m = rig.modes() if modes is None else modes
    h = model_step(rig, m, run) if dt_s is None else choose_step(rig, m, dt_s)
    t_end = float(run.t_s[-1])
    if t_end <= 2 * h:
        raise SloshshaperError(f"{run.source or 'run'}: ends at {t_end:.3g} s, before the move has started")
    n = math.ceil(t_end / h - 1e-9)
    if n > MAX_STEPS:  # before the grid below is allocated
        raise SloshshaperError(
            f"{run.source or 'run'}: ends at {t_end:.6g} s, {n} model steps of {h:g} s, above the "
            f"simulator's limit of {MAX_STEPS} steps; shorten the run"
        )
    duration = n * h
    grid = np.arange(n + 1) * h
    if mode == "prescribed":
        x_grid = np.interp(grid, run.t_s, run.x_m)
        x_grid = x_grid - float(np.interp(0.0, run.t_s, run.x_m))
        res = simulate_prescribed(rig, x_grid, duration_s=duration, dt_s=h, modes=m)
    elif setup.shaper is not None:
        res = simulate(rig, setup.shaper, duration_s=duration, dt_s=h, modes=m)
    elif setup.command_m is not None:
        cmd = np.interp(grid, run.t_s, setup.command_m)
        if setup.open_loop:
            res = simulate_voltage(rig, cmd, duration_s=duration, dt_s=h, modes=m)
        else:
            res = simulate(rig, command=cmd, duration_s=duration, dt_s=h, modes=m)
    else:
        res = simulate(rig, duration_s=duration, dt_s=h, modes=m)
    t = np.asarray(res.t_s)
    x = np.interp(run.t_s, t, np.asarray(res.x_m), left=0.0)
    if mode == "prescribed":
        x = np.asarray(run.x_m, dtype=float)
    lvl = np.interp(run.t_s, t, np.asarray(res.wall_elevation_m), left=0.0)
    return x, lvl, res


# ---------------------------------------------------------------------------- metrics and errors

def settling_time(t_s: np.ndarray, x_m: np.ndarray, distance_m: float) -> float:
    """DESIGN.md settling time, s: the cart stays within ±2 % of the distance of its final position."""
    from sloshshaper.simulate import settling_time as _ts

    return float(_ts(np.asarray(t_s), np.asarray(x_m), distance_m))


@dataclass(frozen=True)
class RunMetrics:
    """Settling time (s), residual slosh (m, max |η| after settling) and peak wall slosh (m)."""

    settling_time_s: float
    residual_slosh_m: float
    peak_slosh_m: float
    final_position_m: float
    settled: bool = True  # at the target (±2 %) for the last 10 % of the trace; else T_s, residual NaN
    not_settled_reason: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON: an undefined metric (a trace that did not settle) is None, with the reason."""
        keys = ("settling_time_s", "residual_slosh_m", "peak_slosh_m", "final_position_m")
        d: dict[str, Any] = {k: (v if math.isfinite(v := float(getattr(self, k))) else None) for k in keys}
        d["settled"] = bool(self.settled)
        if not self.settled:
            d["not_settled_reason"] = self.not_settled_reason
        return d


def run_metrics(t_s: np.ndarray, x_m: np.ndarray, level_m: np.ndarray, distance_m: float) -> RunMetrics:
    """Metrics of one trace with the DESIGN.md definitions (wall level only, for measurements)."""
    from sloshshaper.simulate import residual_slosh
    from sloshshaper.simulate.metrics import not_settled_reason

    t = np.asarray(t_s, dtype=float)
    sel = t >= 0.0
    x = np.asarray(x_m, dtype=float)[sel]
    lv = np.asarray(level_m, dtype=float)[sel]
    ts = settling_time(t[sel], x, distance_m)
    why = not_settled_reason(bool(ts <= 0.9 * t[sel][-1]), float(x[-1]), distance_m, float(t[sel][-1]))
    return RunMetrics(
        settling_time_s=ts if why is None else math.nan,
        residual_slosh_m=float(residual_slosh(lv, x, distance_m)) if why is None else math.nan,
        peak_slosh_m=float(np.max(np.abs(lv))),
        final_position_m=float(x[-1]),
        settled=why is None,
        not_settled_reason=why,
    )


@dataclass(frozen=True)
class TraceErrors:
    """Model − measurement on the run's grid: RMS and peak of |error|, m (NaN: not modelled)."""

    x_rms_m: float
    x_peak_m: float
    level_rms_m: float
    level_peak_m: float

    def to_dict(self) -> dict[str, float | None]:
        return {k: (float(v) if math.isfinite(v) else None) for k, v in dataclasses.asdict(self).items()}


def _errors(run: Run, x: np.ndarray | None, lvl: np.ndarray | None) -> TraceErrors:
    nan = float("nan")
    ex = (x - run.x_m) if x is not None else None
    el = (lvl - run.level_m) if lvl is not None else None
    return TraceErrors(
        x_rms_m=float(np.sqrt(np.mean(ex**2))) if ex is not None else nan,
        x_peak_m=float(np.max(np.abs(ex))) if ex is not None else nan,
        level_rms_m=float(np.sqrt(np.mean(el**2))) if el is not None else nan,
        level_peak_m=float(np.max(np.abs(el))) if el is not None else nan,
    )


@dataclass(frozen=True, eq=False)
class ModelTrace:
    """One model prediction on the run's grid (``x_m`` is the measured trace in prescribed mode)."""

    kind: str
    x_m: np.ndarray
    level_m: np.ndarray
    x_cmd_m: np.ndarray | None
    metrics: RunMetrics
    errors: TraceErrors


# ---------------------------------------------------------------------------- spectra

def level_spectrum(t_s: np.ndarray, level_m: np.ndarray, label: str, modes: SloshModes | None = None,
                   *, t_start_s: float = 0.0) -> Spectrum:
    """Amplitude spectrum of the water level from ``t_start_s`` (Hann, 8× zero padding)."""
    from sloshshaper.analysis.spectra import amplitude_spectrum

    f = None if modes is None else np.asarray(modes.frequencies_hz)
    return amplitude_spectrum(
        np.asarray(t_s), np.asarray(level_m), t_start_s=t_start_s, label=label, mode_frequencies_hz=f,
    )


def first_peak_hz(spec: Spectrum, near_hz: float, rel_band: float = 0.3) -> float:
    """Frequency of the largest spectral peak within ±``rel_band`` of ``near_hz``, Hz."""
    return float(spec.peak(near_hz * (1 - rel_band), near_hz * (1 + rel_band))[0])


# ---------------------------------------------------------------------------- comparison

@dataclass(frozen=True, eq=False, repr=False)
class Comparison:
    """Model vs measurement for one run (see the module docstring).

    Built by :func:`compare`; the fields are its constructor.

    Parameters
    ----------
    run : Run
        The recorded run.
    setup : RunSetup
        How the run was simulated: the rig variant, the command and what was assumed.
    measured : RunMetrics
        Settling time (s), residual and peak slosh (m) and final position (m) of the run.
    closed_loop : ModelTrace
        The closed-loop model on the run's grid, its metrics and its errors against the run.
    prescribed : ModelTrace or None
        The liquid model driven by the measured cart trace (None when skipped or without
        liquid).
    spectra : dict of str to Spectrum, optional
        Water-level spectra of the whole record by ``"measured"``, ``"closed-loop"``,
        ``"prescribed"`` (empty without liquid).
    mode_frequencies_hz : (k,) ndarray, optional
        The model's mode frequencies at the run's fill, Hz (empty without liquid).
    first_peak_hz : dict of str to float or None, optional
        The first-mode peak of each spectrum after the measured cart settles, Hz; None for a
        level that does not move there (no peak to read).
    """

    run: Run
    setup: RunSetup
    measured: RunMetrics
    closed_loop: ModelTrace
    prescribed: ModelTrace | None
    spectra: dict = field(default_factory=dict)
    mode_frequencies_hz: np.ndarray = field(default_factory=lambda: np.zeros(0))
    first_peak_hz: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        return short_repr(
            self,
            run=self.run.label,
            samples=self.run.t_s.size,
            distance_m=self.setup.distance_m,
            has_liquid=self.has_liquid,
            prescribed=self.prescribed is not None,
        )

    @property
    def has_liquid(self) -> bool:
        return self.setup.has_liquid

    def to_dict(self) -> dict:
        """Plain-JSON summary (no time series).

        Returns
        -------
        dict
            Run metadata, setup notes, distance (m), has_liquid, the measured metrics, both
            models' metrics and errors (``prescribed`` None when absent), the mode
            frequencies and first-mode peaks, Hz.
        """
        out: dict[str, Any] = {
            "run": self.run.metadata(),
            "setup_notes": list(self.setup.notes),
            "distance_m": self.setup.distance_m,
            "has_liquid": self.has_liquid,
            "measured": self.measured.to_dict(),
            "closed_loop": {"metrics": self.closed_loop.metrics.to_dict(),
                            "errors": self.closed_loop.errors.to_dict()},
            "prescribed": None if self.prescribed is None else {
                "metrics": self.prescribed.metrics.to_dict(), "errors": self.prescribed.errors.to_dict()},
            "mode_frequencies_hz": [float(f) for f in self.mode_frequencies_hz],
            "first_peak_hz": {k: None if v is None else float(v) for k, v in self.first_peak_hz.items()},
        }
        return out

    def plot(self, path: Any = None, **kwargs: Any) -> Any:
        """Overlay and spectra figure (:func:`sloshshaper.plotting.experiments.comparison_plot`).

        Parameters
        ----------
        path : str or os.PathLike, optional
            Also save the figure there (PNG/SVG/PDF by suffix).
        **kwargs
            Passed on to :func:`~sloshshaper.plotting.experiments.comparison_plot`
            (``max_freq_hz``).

        Returns
        -------
        matplotlib.figure.Figure
            Cart position, water level and spectra, model vs measured.
        """
        from sloshshaper.plotting.experiments import comparison_plot

        return comparison_plot(self, path, **kwargs)


def compare(rig: Rig, run: Run, *, prescribed: bool = True, modes: SloshModes | None = None) -> Comparison:
    """Compare ``rig``'s model with one recorded run, closed loop and prescribed motion.

    Parameters
    ----------
    rig : Rig
        The model (a preset, a TOML rig, or a fitted one).
    run : Run
        The measurement (:func:`sloshshaper.io.runs.read_run`).
    prescribed : bool
        Also drive the liquid model with the measured cart trace (default True; skipped
        for runs without liquid).
    modes : SloshModes, optional
        Use these modes instead of the rig's at the run's fill (e.g. frequency-scaled ones
        from a fit).

    Returns
    -------
    Comparison
        Metrics and errors of both models, spectra of the water level (measured,
        closed loop, prescribed) with the first-mode peak of each.

    Examples
    --------
    The preset against its own move as its encoders would record it:

    >>> from sloshshaper.rig import preset
    >>> from sloshshaper.analysis.fit import synthetic_run
    >>> rig = preset("thesis-lab")
    >>> c = compare(rig, synthetic_run(rig, distance_m=0.4, duration_s=4.0, noise_counts=0.0))
    >>> bool(c.closed_loop.errors.x_rms_m < 4.54e-5)     # below one cart encoder count
    True
    >>> sorted(c.first_peak_hz)
    ['closed-loop', 'measured', 'prescribed']
    """
    setup = run_setup(rig, run)
    m = setup.rig.modes() if modes is None else modes
    dist = setup.distance_m
    measured = run_metrics(run.t_s, run.x_m, run.level_m, dist)
    x_cl, l_cl, res = model_on_run(setup, run, modes=m)
    cmd = None
    if res.x_cmd_m is not None:
        cmd = np.interp(run.t_s, np.asarray(res.t_s), np.asarray(res.x_cmd_m), left=0.0)
    closed = ModelTrace(
        "closed-loop", x_cl, l_cl, cmd, run_metrics(run.t_s, x_cl, l_cl, dist),
        _errors(run, x_cl, l_cl if setup.has_liquid else None),
    )
    pres = None
    spectra: dict[str, Spectrum] = {}
    peaks: dict[str, float] = {}
    freqs = np.asarray(m.frequencies_hz) if setup.has_liquid else np.zeros(0)
    if setup.has_liquid:
        if prescribed:
            x_p, l_p, _ = model_on_run(setup, run, modes=m, mode="prescribed")
            pres = ModelTrace("prescribed", x_p, l_p, None, run_metrics(run.t_s, x_p, l_p, dist),
                              _errors(run, None, l_p))
        for key, lvl in (("measured", run.level_m), ("closed-loop", l_cl),
                         ("prescribed", None if pres is None else pres.level_m)):
            if lvl is None:
                continue
            spectra[key] = level_spectrum(run.t_s, lvl, key, m)
            # the peak is read after the cart settles: during the move the forced response
            # pulls the whole-record peak away from the natural frequency
            t_set = measured.settling_time_s if measured.settled else 0.0  # not settled: the whole record
            t_res = min(t_set, float(run.t_s[-1]) - 8 * run.dt_s)
            # a level that does not move has no spectral peak: None (shown as n/a), not the
            # frequency of a bin of zeros
            flat = not np.ptp(np.asarray(lvl)[run.t_s >= t_res]) > 0
            peaks[key] = None if flat else first_peak_hz(
                level_spectrum(run.t_s, lvl, key, m, t_start_s=t_res), float(freqs[0]))
    return Comparison(run, setup, measured, closed, pres, spectra, freqs, peaks)
