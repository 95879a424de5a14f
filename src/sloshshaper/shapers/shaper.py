"""`Shaper`: a train of impulses ``(A_i, t_i)`` that filters a command.

A shaper is the value object every other part of sloshshaper exchanges: the
simulator convolves commands with it, the design drivers return it, the exporters
write it. The command it produces from a reference ``X_ref`` is (DESIGN.md
"Command and shaper")

    x_d(t) = X_ref · Σ_i A_i · H(t − t_i),   Σ_i A_i = 1,  t_1 = 0,  t_i ascending,

and any sampled command ``u[k]`` is filtered the same way, ``y(t) = Σ_i A_i u(t − t_i)``.

References
----------
.. [1] N. C. Singer and W. P. Seering, "Preshaping command inputs to reduce system
   vibration", J. Dyn. Sys., Meas., Control 112(1), 76-82, 1990.
.. [2] W. Singhose, "Command shaping for flexible systems: a review of the first 50
   years", Int. J. Precision Eng. Manuf. 10(4), 153-168, 2009.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError, as_float_array, check_positive
from sloshshaper._repr import short_repr

__all__ = ["NEGATIVE_FAMILIES", "Shaper"]

#: Registry families (:data:`sloshshaper.shapers.SHAPERS`) whose amplitudes include negatives:
#: :meth:`Shaper.from_dict` accepts a mapping that names one of them. Their registry entries
#: read ``negative`` from here, so the two cannot disagree.
NEGATIVE_FAMILIES: frozenset[str] = frozenset({"um_zv"})

#: Tolerance on Σ A_i = 1 (issue 2).
SUM_TOL = 1e-9
#: |t_1| below this is taken as exactly 0 (s); floating-point noise from closed forms.
_T0_TOL = 1e-12


def _merge(amplitudes: np.ndarray, times: np.ndarray, tol_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Sort impulses by time and add together those closer than ``tol_s``."""
    order = np.argsort(times, kind="stable")
    t = times[order]
    a = amplitudes[order]
    out_t: list[float] = []
    out_a: list[float] = []
    for ti, ai in zip(t.tolist(), a.tolist(), strict=True):
        if out_t and ti - out_t[-1] <= tol_s:
            out_a[-1] += ai
        else:
            out_t.append(ti)
            out_a.append(ai)
    # Impulses that cancelled exactly (possible with negative amplitudes) carry nothing.
    keep = [i for i, ai in enumerate(out_a) if i == 0 or abs(ai) > 1e-15]
    return np.array([out_a[i] for i in keep]), np.array([out_t[i] for i in keep])


#: a Shaper's repr lists its impulses up to this many, else only counts them
_REPR_IMPULSES = 6


@dataclass(frozen=True, eq=False)
class Shaper:
    """An input shaper: impulse amplitudes and times (seconds), validated when built.

    Parameters
    ----------
    amplitudes : (n,) array_like
        Impulse amplitudes ``A_i``; they must sum to 1 within 1e-9 so the shaped
        command reaches the reference. Stored as a read-only float64 array.
    times_s : (n,) array_like
        Impulse times ``t_i`` in seconds: ``t_1 = 0`` (|t_1| ≤ 1e-12 is snapped to 0)
        and strictly ascending. Stored as a read-only float64 array.
    allow_negative : bool, default False
        Negative amplitudes are an error unless this is True. Families that produce
        them (unity-magnitude UM-ZV, negative-impulse shapers) pass True; exporters and
        actuator-limit checks can read it (and :attr:`has_negative`).
    name : str, default ""
        Label for plots and reports (e.g. ``"zvd"``); not part of equality.

    Raises
    ------
    SloshshaperError
        Unequal lengths, empty or non-finite arrays, t_1 ≠ 0, times not strictly
        ascending, Σ A ≠ 1, or a negative amplitude without ``allow_negative``.

    Examples
    --------
    >>> s = Shaper([0.5, 0.5], [0.0, 0.2])
    >>> s.duration
    0.2
    >>> s.shape_step([0.0, 0.1, 0.2]).tolist()
    [0.5, 0.5, 1.0]
    >>> Shaper.from_dict(s.to_dict()) == s
    True
    """

    amplitudes: np.ndarray
    times_s: np.ndarray
    allow_negative: bool = False
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        a = as_float_array("shaper amplitudes", self.amplitudes)
        t = np.array(as_float_array("shaper times", self.times_s))
        if a.size == 0:
            raise SloshshaperError("a shaper needs at least one impulse, got 0 amplitudes")
        if a.shape != t.shape:
            raise SloshshaperError(
                f"shaper amplitudes and times must have equal lengths, got {a.size} and {t.size}"
            )
        if abs(t[0]) > _T0_TOL:
            raise SloshshaperError(f"the first impulse time t_1 must be 0 s, got {t[0]:.6g} s")
        t[0] = 0.0
        t.setflags(write=False)
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0))
            raise SloshshaperError(
                "shaper times must be strictly ascending, got "
                f"t[{i}] = {t[i]:.6g} s >= t[{i + 1}] = {t[i + 1]:.6g} s"
            )
        total = float(a.sum())
        if abs(total - 1.0) > SUM_TOL:
            raise SloshshaperError(
                f"shaper amplitudes must sum to 1 (within {SUM_TOL:g}), got {total:.12g}"
            )
        if not isinstance(self.allow_negative, bool | np.bool_):
            raise SloshshaperError(f"allow_negative must be True or False, got {self.allow_negative!r}")
        if not self.allow_negative and np.any(a < 0.0):
            i = int(np.argmax(a < 0.0))
            raise SloshshaperError(
                f"shaper amplitude A[{i}] = {a[i]:.6g} is negative; amplitudes must be >= 0 "
                "unless the shaper is built with allow_negative=True (UM / negative-impulse families)"
            )
        object.__setattr__(self, "amplitudes", a)
        object.__setattr__(self, "times_s", t)
        object.__setattr__(self, "allow_negative", bool(self.allow_negative))
        object.__setattr__(self, "name", str(self.name))

    # ------------------------------------------------------------------ basics
    def __len__(self) -> int:
        return int(self.amplitudes.size)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Shaper):
            return NotImplemented
        return (
            self.allow_negative == other.allow_negative
            and np.array_equal(self.amplitudes, other.amplitudes)
            and np.array_equal(self.times_s, other.times_s)
        )

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # Rebuild through the constructor so unpickled arrays are validated and read-only.
        return (Shaper, (self.amplitudes, self.times_s, self.allow_negative, self.name))

    def __hash__(self) -> int:
        return hash((self.amplitudes.tobytes(), self.times_s.tobytes(), self.allow_negative))

    def __repr__(self) -> str:
        if self.amplitudes.size > _REPR_IMPULSES:  # a long (digitized, SI) shaper: no array dump
            return short_repr(self, name=self.name, impulses=self.amplitudes.size, duration_s=self.duration)
        label = f"{self.name!r}, " if self.name else ""
        return (
            f"Shaper({label}amplitudes={np.array2string(self.amplitudes, precision=6)}, "
            f"times_s={np.array2string(self.times_s, precision=6)})"
        )

    @property
    def duration(self) -> float:
        """Time of the last impulse, s (the delay the shaper adds to a move)."""
        return float(self.times_s[-1])

    @property
    def has_negative(self) -> bool:
        """True when some amplitude is < 0 (the command overshoots its reference in between)."""
        return bool(np.any(self.amplitudes < 0.0))

    def named(self, name: str) -> Shaper:
        """A copy with another label.

        Parameters
        ----------
        name : str
            The new label.

        Returns
        -------
        Shaper
            Same impulses and ``allow_negative``, labelled ``name``.
        """
        return Shaper(self.amplitudes, self.times_s, allow_negative=self.allow_negative, name=name)

    # ------------------------------------------------------------- operations
    def convolved(self, other: Shaper) -> Shaper:
        """The shaper that applies ``self`` then ``other`` (multi-mode shaping).

        Convolution of impulse trains: every pair gives an impulse ``A_i B_j`` at
        ``t_i + s_j``; impulses closer than ``1e-9·(duration) + 1e-12`` s are merged
        into one. Σ A stays 1, and the residual vibration multiplies,
        ``V_{a*b}(f, ζ) = V_a(f, ζ) · V_b(f, ζ)``, so the result suppresses every
        frequency either factor suppresses (Singer & Seering 1990; Singhose 2009 §4).

        Parameters
        ----------
        other : Shaper
            The shaper applied after ``self``.

        Returns
        -------
        Shaper
            The convolution, labelled ``"self.name*other.name"``; negative amplitudes allowed
            when either factor allows them.

        Raises
        ------
        SloshshaperError
            If ``other`` is not a `Shaper`.

        Examples
        --------
        >>> a = Shaper([0.5, 0.5], [0.0, 0.25])
        >>> a.convolved(a).amplitudes.tolist()
        [0.25, 0.5, 0.25]
        """
        if not isinstance(other, Shaper):
            raise SloshshaperError(f"can only convolve a Shaper with a Shaper, got {type(other).__name__}")
        amps = np.multiply.outer(self.amplitudes, other.amplitudes).ravel()
        times = np.add.outer(self.times_s, other.times_s).ravel()
        tol = 1e-9 * (self.duration + other.duration) + 1e-12
        a, t = _merge(amps, times, tol)
        names = [n for n in (self.name, other.name) if n]
        return Shaper(
            a,
            t,
            allow_negative=self.allow_negative or other.allow_negative,
            name="*".join(names),
        )

    def shape_step(self, t: float | np.ndarray) -> np.ndarray:
        """Shaped unit step ``Σ A_i H(t − t_i)`` at times ``t`` (s), with H(0) = 1.

        Returns an array of the shape of ``t``; it is 0 before 0 and exactly
        Σ A_i = 1 from :attr:`duration` on.

        Parameters
        ----------
        t : float or array_like
            Times, s.

        Returns
        -------
        ndarray
            The shaped step at ``t``, shape of ``t``.
        """
        tt = np.asarray(t, dtype=np.float64)
        steps = tt[..., None] >= self.times_s
        return (steps * self.amplitudes).sum(axis=-1)

    def shape(self, signal: np.ndarray, sample_rate: float) -> np.ndarray:
        """Filter a sampled command: ``y(t_k) = Σ_i A_i u(t_k − t_i)``.

        Parameters
        ----------
        signal : (m,) array_like
            Command samples ``u[k] = u(k / sample_rate)``. It is taken as held at
            ``u[0]`` before the first sample and at ``u[-1]`` after the last, which is
            what a position controller does with a finished move.
        sample_rate : float
            Samples per second, Hz.

        Returns
        -------
        (m + ceil(duration · sample_rate),) ndarray
            The shaped command, long enough to reach its final value.

        Raises
        ------
        SloshshaperError
            If ``sample_rate`` is not finite and > 0, or ``signal`` is not a non-empty finite 1-D array.

        Notes
        -----
        An impulse whose delay ``t_i · fs`` is not a whole number of samples is
        applied by linear interpolation between the neighbouring samples, i.e. it is
        split into two impulses on the grid with the same total amplitude. That keeps
        Σ A = 1 but changes the shaper slightly; for a shaper exactly on the grid use
        ``shaper.digitized(1 / sample_rate).shape(...)``.

        Examples
        --------
        >>> Shaper([0.5, 0.5], [0.0, 0.02]).shape([0.0, 1.0, 1.0], 100.0).tolist()
        [0.0, 0.5, 0.5, 1.0, 1.0]
        """
        fs = check_positive("sample_rate", sample_rate, "Hz")
        u = as_float_array("signal", signal)
        if u.size == 0:
            raise SloshshaperError("signal must have at least one sample, got 0")
        extra = math.ceil(self.duration * fs - 1e-9)
        n_out = u.size + max(extra, 0)
        k = np.arange(n_out, dtype=np.float64)
        y = np.zeros(n_out)
        idx = np.arange(u.size, dtype=np.float64)
        for a_i, t_i in zip(self.amplitudes, self.times_s, strict=True):
            y += a_i * np.interp(k - t_i * fs, idx, u)  # np.interp holds the end values
        return y

    def digitized(self, period: float) -> Shaper:
        """Impulse times moved to the nearest multiple of ``period`` (a controller's sample grid).

        Amplitudes are kept and impulses that land on the same sample are added, so
        Σ A = 1 holds exactly. Each time moves by ``|δ_i| ≤ period/2``.

        Parameters
        ----------
        period : float
            Grid period, s (> 0).

        Returns
        -------
        Shaper
            Impulses at multiples of ``period``, same label and ``allow_negative``.

        Raises
        ------
        SloshshaperError
            If ``period`` is not finite and > 0.

        Notes
        -----
        Cost of the rounding. In the form V = e^{−ζωt_n}|Σ A_i e^{ωt_i(ζ + jβ)}| of
        thesis eq. 1-5 (ω = 2πf, β = √(1 − ζ²)), moving impulse i by δ_i multiplies its
        term by e^{ωδ_i(ζ + jβ)}, which differs from 1 by at most ω|δ_i| e^{ζω|δ_i|}. With
        |δ_i| ≤ p/2 (p = ``period``) the residual vibration of the rounded shaper obeys

            V′ ≤ e^{ζωp/2} (V + e^{ζωp/2} · π f p · Σ_i |A_i|),

        i.e. for light damping it grows by at most ``π f p Σ|A_i|``: a ZV at 2.578 Hz on a
        10 ms controller grid can rise from 0 to at most 0.081 (actually 0.031, ZVD 0.038).
        When that matters, design on the grid instead (:func:`~sloshshaper.shapers.si`
        with ``dt = period``). The bound is tested in ``tests/test_shapers_residual.py``.

        Examples
        --------
        >>> Shaper([0.5, 0.5], [0.0, 0.194]).digitized(0.01).times_s.tolist()
        [0.0, 0.19]
        """
        dt = check_positive("period", period, "s")
        steps = np.round(self.times_s / dt)
        times = steps * dt
        a, t = _merge(self.amplitudes.copy(), times, 0.5 * dt)
        return Shaper(a, t, allow_negative=self.allow_negative, name=self.name)

    # -------------------------------------------------------------- exchange
    def to_dict(self) -> dict[str, list[float]]:
        """``{"amplitudes": [...], "times": [...]}`` (plain floats, seconds), JSON-ready.

        The key stays ``"times"`` (the shaper.json / ``shaper --json`` format) although the
        field is :attr:`times_s`.

        Returns
        -------
        dict
            ``{"amplitudes": [...], "times": [...]}``, times in s.
        """
        return {"amplitudes": self.amplitudes.tolist(), "times": self.times_s.tolist()}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, allow_negative: bool | None = None) -> Shaper:
        """Build a shaper from ``to_dict()`` output or from ``sloshshaper shaper --json``.

        Uses the keys ``"amplitudes"`` and ``"times"``; others are ignored except
        ``"name"`` (kept as the label) and ``"allow_negative"``. When
        ``allow_negative`` is None, negative amplitudes are accepted if the mapping
        says ``"allow_negative": true`` or names a registered family that produces
        them (``"um_zv"``...), so CLI JSON round-trips.

        Parameters
        ----------
        d : Mapping
            With ``"amplitudes"`` and ``"times"`` (s); optional ``"name"`` and ``"allow_negative"``.
        allow_negative : bool, optional
            Accept negative amplitudes; None: decided from ``d`` as described above.

        Returns
        -------
        Shaper
            The validated shaper.

        Raises
        ------
        SloshshaperError
            If ``d`` is not a mapping, lacks a key, or its impulses are not a valid shaper.
        """
        if not isinstance(d, Mapping):
            raise SloshshaperError(f"a shaper mapping must be a dict, got {type(d).__name__}")
        missing = [k for k in ("amplitudes", "times") if k not in d]
        if missing:
            raise SloshshaperError(
                f"a shaper mapping needs keys 'amplitudes' and 'times', missing {', '.join(missing)}"
            )
        name = d.get("name", "")
        name = name if isinstance(name, str) else ""
        if allow_negative is None:
            allow_negative = bool(d.get("allow_negative", False)) or _family_allows_negative(name)
        return cls(d["amplitudes"], d["times"], allow_negative=allow_negative, name=name)


def _family_allows_negative(name: str) -> bool:
    return name in NEGATIVE_FAMILIES
