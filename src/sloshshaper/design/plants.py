"""What a design problem simulates: the coupled rig, or a linear second-order model.

Every design driver hands whole populations to a *plant* through one call,

    plant.run_batch(amplitudes (B, K), times (B, K), fills_m (B,), kp (B,) | None) -> dict

which returns (B,) arrays under the keys of ``sloshshaper simulate --json``
(``settling_time_s``, ``residual_slosh_m``, ``peak_slosh_m``, ``final_position_m``,
``spill``) plus ``settled`` (False when the cart never settled inside the run).

Two plants exist:

- :class:`RigPlant` wraps a :class:`~sloshshaper.rig.Rig` and calls
  :func:`sloshshaper.simulate.simulate_batch` — the thesis's method (chapter 4): the
  saturated, frictional, coupled cart/tank model is simulated for every candidate.
- :class:`LinearPlant` is the textbook model the thesis starts from (§1.2, §4.1): the
  first sloshing mode as a lightly damped second-order system whose frequency follows
  the fill height (analytic ``ω² = g k tanh(k h)``, ``k = π/L``), driven by a command
  the cart follows perfectly. Its residual vibration is thesis eq. 1-5 in closed form, so
  its optimal shapers are the closed-form ZV/ZVD of Singer & Seering (1990): that is
  how the design drivers are tested independently of the coupled simulator, and it
  is the "linear shaper" baseline of thesis §4.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from sloshshaper._errors import SloshshaperError, check_in_range, check_nonnegative, check_positive
from sloshshaper.liquid.analytic import rectangular_frequencies_hz
from sloshshaper.rig import Rig

if TYPE_CHECKING:
    from sloshshaper.shapers.profiles import Profile
    from sloshshaper.simulate.result import BatchMetrics

__all__ = ["METRIC_KEYS", "LinearPlant", "Plant", "RigPlant", "as_plant"]

#: Keys of one move's metrics, the same as ``sloshshaper simulate --json``.
METRIC_KEYS: tuple[str, ...] = (
    "settling_time_s",
    "residual_slosh_m",
    "peak_slosh_m",
    "final_position_m",
    "spill",
)


@runtime_checkable
class Plant(Protocol):
    """What :class:`~sloshshaper.design.DesignProblem` needs from a model.

    ``frequencies_hz(fills_m)`` returns (model, analytic) first-mode frequencies at each
    fill, Hz: the frequency columns of the design's robustness curve.
    """

    label: str

    @property
    def time_resolution_s(self) -> float: ...

    @property
    def fill_limits_m(self) -> tuple[float, float]: ...

    @property
    def nominal_fill_m(self) -> float: ...

    @property
    def nominal_kp(self) -> float | None: ...

    def frequencies_hz(self, fills_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def run_batch(
        self,
        amplitudes: np.ndarray,
        times: np.ndarray,
        fills_m: np.ndarray,
        kp: np.ndarray | None,
        duration_s: float,
    ) -> dict[str, np.ndarray]: ...


# ----------------------------------------------------------------------------- linear
@dataclass(frozen=True)
class LinearPlant:
    """First sloshing mode as a linear second-order system, commanded through an ideal cart.

    The wall elevation after a shaped step of the cart is the superposition of the
    impulse responses of thesis eq. 1-2, so once the last impulse has been applied
    its amplitude relative to the unshaped move is (thesis eq. 1-5)

        V = e^{−ζ ω t_n} √(C² + S²),  C = Σ A_i e^{ζ ω t_i} cos(ω_d t_i),
                                       S = Σ A_i e^{ζ ω t_i} sin(ω_d t_i),

    with ``ω = 2π f(h)``, ``f(h) = √(g k tanh(k h)) / 2π``, ``k = π / L`` (analytic
    rectangular tank, thesis eq. 2-7) and ``ω_d = ω √(1 − ζ²)``.

    Metrics of one move (the keys of ``simulate --json``): residual slosh
    ``amplitude_m · V``; settling time ``move_time_s + t_n`` (the cart follows the
    command exactly, so the move ends with the last impulse); peak slosh the largest
    ``amplitude_m · |Σ A_i e^{−ζω(t−t_i)} sin(ω_d (t−t_i))|`` over the run, sampled at
    64 points per period; final position 1 (m per m of move); spill when the peak
    exceeds the freeboard ``wall_height_m − h``.

    Parameters
    ----------
    tank_length_m : float, default 0.1
        Tank length along the motion, m (thesis lab tank).
    wall_height_m : float, default 0.08
        Wall height, m; fills must lie in (0, wall_height_m).
    zeta : float, default 0.02
        Modal damping ratio, in [0, 1). 0.02 is the thesis's ζ_K ω_1 / 2 at 4 cm.
    amplitude_m : float, default 0.01
        Residual slosh of the unshaped move, m (the scale of V).
    move_time_s : float, default 1.0
        Settling time of the unshaped move, s.
    time_resolution_s : float, default 0.0
        Impulse-time grid of the controller, s; 0 means continuous times.
    fill_m : float, default 0.04
        Nominal fill, m.
    label : str, default "linear second-order model"
        Name of the plant in reports and results.

    Raises
    ------
    SloshshaperError
        If a length, height, amplitude or move time is not > 0, ``zeta`` is not in [0, 1),
        ``time_resolution_s`` is < 0, or ``fill_m`` is not in (0, wall_height_m).

    Examples
    --------
    >>> p = LinearPlant()
    >>> round(p.frequency_hz(0.04), 4)
    2.5762
    >>> out = p.run_batch(np.array([[1.0]]), np.array([[0.0]]), np.array([0.04]), None, 6.0)
    >>> float(out["residual_slosh_m"][0])
    0.01
    """

    tank_length_m: float = 0.1
    wall_height_m: float = 0.08
    zeta: float = 0.02
    amplitude_m: float = 0.01
    move_time_s: float = 1.0
    time_resolution_s: float = 0.0
    fill_m: float = 0.04
    label: str = "linear second-order model"

    def __post_init__(self) -> None:
        check_positive("tank_length_m", self.tank_length_m, "m")
        check_positive("wall_height_m", self.wall_height_m, "m")
        check_in_range("zeta", self.zeta, 0.0, 1.0, hi_open=True)
        check_positive("amplitude_m", self.amplitude_m, "m")
        check_positive("move_time_s", self.move_time_s, "s")
        check_nonnegative("time_resolution_s", self.time_resolution_s, "s")
        check_in_range("fill_m", self.fill_m, 0.0, self.wall_height_m, lo_open=True, hi_open=True, unit="m")

    @property
    def fill_limits_m(self) -> tuple[float, float]:
        """Open interval of valid fills, m."""
        return (0.0, float(self.wall_height_m))

    @property
    def nominal_fill_m(self) -> float:
        return float(self.fill_m)

    @property
    def nominal_kp(self) -> float | None:
        return None

    def horizon_s(self, longest_shaper_s: float) -> float:
        """The run length for shapers up to ``longest_shaper_s`` long, s (unused by the closed form).

        Parameters
        ----------
        longest_shaper_s : float
            The time bounds' upper end, s.

        Returns
        -------
        float
            ``move_time_s + longest_shaper_s + 2`` s.
        """
        return float(self.move_time_s + longest_shaper_s + 2.0)

    def frequency_hz(self, fill_m: float | np.ndarray) -> np.ndarray | float:
        """First natural frequency at fill ``fill_m`` (analytic, thesis eq. 2-7), Hz.

        Parameters
        ----------
        fill_m : float or ndarray
            Fill height(s), m.

        Returns
        -------
        float or ndarray
            The frequency, Hz: a float for a scalar fill, else an array of the fills' shape.
        """
        h = np.asarray(fill_m, dtype=np.float64)
        f = np.array([rectangular_frequencies_hz(self.tank_length_m, x, 1)[0] for x in h.ravel().tolist()])
        return float(f[0]) if h.ndim == 0 else f.reshape(h.shape)

    def frequencies_hz(self, fills_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(model, analytic) first-mode frequencies at each fill, Hz: both eq. 2-7 here.

        Parameters
        ----------
        fills_m : (H,) array_like
            Fill heights, m.

        Returns
        -------
        model, analytic : (H,) ndarray
            The first-mode frequency at each fill, Hz (equal arrays for this plant).
        """
        f = np.asarray(self.frequency_hz(np.atleast_1d(np.asarray(fills_m, dtype=np.float64))))
        return f, f.copy()

    def run_batch(
        self,
        amplitudes: np.ndarray,
        times: np.ndarray,
        fills_m: np.ndarray,
        kp: np.ndarray | None,
        duration_s: float,
    ) -> dict[str, np.ndarray]:
        """Metrics of B moves at once (see the class docstring); ``kp`` must be None.

        Parameters
        ----------
        amplitudes, times : (B, K) ndarray
            Row b is move b's impulse train (times in s).
        fills_m : (B,) ndarray
            Fill of each move, m.
        kp : (B,) ndarray or None
            Controller gain of each move, V/m — must be None: this plant has no controller.
        duration_s : float
            Simulated time of every move, s (unused: the metrics are closed-form).

        Returns
        -------
        dict of str to (B,) ndarray
            The metrics under :data:`METRIC_KEYS` (m, s; ``spill`` bool) plus ``settled``.

        Raises
        ------
        SloshshaperError
            If ``kp`` is given, or the arrays are not (B, K), (B, K) and (B,).
        """
        if kp is not None:
            raise SloshshaperError("the linear plant has no controller gain; Kp cannot be a design variable")
        a = np.asarray(amplitudes, dtype=np.float64)
        t = np.asarray(times, dtype=np.float64)
        h = np.asarray(fills_m, dtype=np.float64)
        if a.ndim != 2 or a.shape != t.shape or h.shape != (a.shape[0],):
            raise SloshshaperError(
                f"amplitudes/times must be (B, K) and fills (B,), got {a.shape}, {t.shape}, {h.shape}"
            )
        f = np.asarray(self.frequency_hz(h), dtype=np.float64).reshape(h.shape)
        w = 2.0 * math.pi * f
        zeta = float(self.zeta)
        wd = w * math.sqrt(1.0 - zeta * zeta)
        # the move ends with the last impulse that carries amplitude (zero impulses do nothing)
        tn = np.where(np.abs(a) > 1e-12, t, 0.0).max(axis=1)
        decay = np.exp(zeta * w[:, None] * t)
        c = (a * decay * np.cos(wd[:, None] * t)).sum(axis=1)
        s = (a * decay * np.sin(wd[:, None] * t)).sum(axis=1)
        v = np.exp(-zeta * w * tn) * np.hypot(c, s)
        # peak over the run: sample 64 points per period up to t_n + 1.5 periods
        n_s = 64
        period = 1.0 / f
        span = tn + 1.5 * period
        frac = np.linspace(0.0, 1.0, int(n_s * (1.5 + np.max(tn / period))) + 1)
        tt = span[:, None] * frac[None, :]  # (B, S)
        lag = tt[:, :, None] - t[:, None, :]  # (B, S, K)
        resp = np.where(
            lag >= 0.0,
            np.exp(-zeta * w[:, None, None] * np.maximum(lag, 0.0)) * np.sin(wd[:, None, None] * lag),
            0.0,
        )
        y = (resp * a[:, None, :]).sum(axis=2)
        peak = np.abs(y).max(axis=1)
        peak = np.maximum(peak, v)
        peak_m = self.amplitude_m * peak
        return {
            "settling_time_s": self.move_time_s + tn,
            "residual_slosh_m": self.amplitude_m * v,
            "peak_slosh_m": peak_m,
            "final_position_m": np.ones_like(tn),
            "spill": peak_m > (self.wall_height_m - h),
            "settled": np.ones(tn.shape, dtype=bool),
        }


# ----------------------------------------------------------------------------- rig
@dataclass(frozen=True)
class RigPlant:
    """A :class:`~sloshshaper.rig.Rig` simulated by :func:`sloshshaper.simulate.simulate_batch`.

    The coupled, saturated, frictional model of thesis §2.2/§2.4 (DESIGN.md "Rig").
    Every call is one ``simulate_batch`` call over the whole batch (metrics only).
    The impulse-time grid is the rig's ``command.time_resolution_s``, the fills lie
    below ``tank.wall_height_m``, the nominal fill and gain are the rig's.

    The move is the rig's own (``rig.command``: its step, or ``rig.command.profile()``) on
    the rig's axis, unless ``profile`` is given: then every candidate's impulses filter
    that motion profile (:func:`~sloshshaper.simulate.simulate_batch` ``command=``) and
    the metrics gain ``added_time_s``, the time the shaped move adds to the end of the
    unshaped one (the objective's time term for profile moves).

    Parameters
    ----------
    rig : Rig
        The set-up simulated.
    label : str, default "coupled rig model"
        Name of the plant in reports and results.
    profile : Profile, None or "rig", default "rig"
        The motion profile the impulses are applied to; None for the step of
        ``rig.command.distance_m``; ``"rig"`` for the rig's own move (its profile, or the
        step when ``rig.command.move == "step"``).

    Raises
    ------
    SloshshaperError
        If ``rig`` is not a :class:`~sloshshaper.rig.Rig` or ``profile`` is not a Profile,
        None or ``"rig"``, or the rig's move limits cannot make its move.
    """

    rig: Rig
    label: str = "coupled rig model"
    profile: Profile | str | None = "rig"

    def __post_init__(self) -> None:
        if not isinstance(self.rig, Rig):
            raise SloshshaperError(f"RigPlant needs a Rig, got {type(self.rig).__name__}")
        from sloshshaper.shapers.profiles import Profile

        if isinstance(self.profile, str) and self.profile == "rig":
            object.__setattr__(self, "profile", self.rig.command.profile())
        elif self.profile is not None and not isinstance(self.profile, Profile):
            raise SloshshaperError(
                f"the design move must be a motion Profile, None (a step) or 'rig', got {self.profile!r}"
            )

    @property
    def move_label(self) -> str:
        """The design move in words (``"step of 0.6 m"`` or the profile's repr)."""
        if self.profile is None:
            return f"step of {self.rig.command.distance_m:g} m"
        return repr(self.profile)

    def horizon_s(self, longest_shaper_s: float) -> float:
        """The automatic horizon for shapers up to ``longest_shaper_s`` long, s.

        The rig's ``command.duration_s`` when set, else the simulator's automatic horizon
        (the move, the shaper, the settling and a few periods of the lowest mode) for the
        longest shaper the time bounds admit.

        Parameters
        ----------
        longest_shaper_s : float
            The time bounds' upper end, s.

        Returns
        -------
        float
            The horizon, s.
        """
        from sloshshaper.shapers import Shaper
        from sloshshaper.simulate.horizon import horizon_s

        longest = Shaper([0.5, 0.5], [0.0, max(float(longest_shaper_s), 1e-3)])
        return float(horizon_s(self.rig, shaper=longest, profile=self.profile))

    @property
    def time_resolution_s(self) -> float:
        """The controller's impulse-time grid, s (``rig.command.time_resolution_s``)."""
        return float(self.rig.command.time_resolution_s)

    @property
    def fill_limits_m(self) -> tuple[float, float]:
        """Open interval of valid fills, m: (0, wall height)."""
        return (0.0, float(self.rig.tank.wall_height_m))

    @property
    def nominal_fill_m(self) -> float:
        """The rig's fill, m."""
        return float(self.rig.tank.fill_m)

    @property
    def nominal_kp(self) -> float | None:
        """The rig's proportional gain, V/m."""
        return float(self.rig.controller.kp_v_per_m)

    def frequencies_hz(self, fills_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(first excited mode of the rig's liquid model, its closed form) at each fill, Hz.

        Parameters
        ----------
        fills_m : (H,) array_like
            Fill heights, m.

        Returns
        -------
        model, analytic : (H,) ndarray
            First excited mode of the rig's liquid model and the closed-form first mode, Hz
            (thesis eq. 2-7 for a rectangular tank, the Bessel roots for a cylinder, NaN for a
            container without a closed form: :mod:`sloshshaper.analysis.closed_form`).
        """
        from sloshshaper.analysis.robustness import first_excited_hz

        h = np.asarray(fills_m, dtype=np.float64)
        model = np.array([first_excited_hz(self.rig.with_fill(float(x)).modes()) for x in h.tolist()])
        from sloshshaper.analysis.closed_form import closed_form_first_hz

        analytic = closed_form_first_hz(self.rig.tank, h)  # eq. 2-7, Bessel roots, or NaN: no closed form
        return model.reshape(h.shape), analytic.reshape(h.shape)

    def run_batch(
        self,
        amplitudes: np.ndarray,
        times: np.ndarray,
        fills_m: np.ndarray,
        kp: np.ndarray | None,
        duration_s: float,
    ) -> dict[str, np.ndarray]:
        """Metrics of B moves in one :func:`~sloshshaper.simulate.simulate_batch` call.

        Parameters
        ----------
        amplitudes, times : (B, K) ndarray
            Row b is move b's impulse train (times in s).
        fills_m : (B,) ndarray
            Fill of each move, m.
        kp : (B,) ndarray or None
            Controller gain of each move, V/m (None: the rig's).
        duration_s : float
            Simulated time of every move, s.

        Returns
        -------
        dict of str to (B,) ndarray
            The metrics under :data:`METRIC_KEYS` (m, s; ``spill`` bool) plus ``settled``.

        Raises
        ------
        SloshshaperError
            Whatever :func:`~sloshshaper.simulate.simulate_batch` refuses (shapes, gains
            ≤ 0, fills outside the tank, a failed integration).
        """
        from sloshshaper.simulate import simulate_batch

        a = np.ascontiguousarray(amplitudes, dtype=np.float64)
        t = np.ascontiguousarray(times, dtype=np.float64)
        h = np.ascontiguousarray(fills_m, dtype=np.float64)
        k = None if kp is None else np.ascontiguousarray(kp, dtype=np.float64)
        if self.profile is None:
            res = simulate_batch(self.rig, a, t, fills_m=h, kp=k, duration_s=float(duration_s))
            return _batch_to_dict(res)
        res = simulate_batch(self.rig, a, t, command=self.profile, fills_m=h, kp=k,
                             duration_s=float(duration_s))
        out = _batch_to_dict(res)
        out["added_time_s"] = np.asarray(res.added_time_s, dtype=np.float64)
        return out


def _batch_to_dict(res: BatchMetrics) -> dict[str, np.ndarray]:
    """BatchMetrics -> dict of (B,) arrays under :data:`METRIC_KEYS` plus ``settled``."""
    out = {k: np.asarray(getattr(res, k)) for k in METRIC_KEYS}
    out["settled"] = np.asarray(res.settled, dtype=bool)
    out["spill"] = out["spill"].astype(bool)
    return out


def as_plant(model: Rig | Plant) -> Plant:
    """A plant from a Rig (wrapped in :class:`RigPlant`) or an object that already is one."""
    if isinstance(model, Rig):
        return RigPlant(model)
    if isinstance(model, Plant):
        return model
    raise SloshshaperError(
        f"a design needs a Rig (sloshshaper.rig.preset('thesis-lab')) or a LinearPlant, "
        f"got {type(model).__name__}"
    )
