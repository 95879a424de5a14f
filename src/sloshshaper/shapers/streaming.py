"""The shaper as a controller runs it: one setpoint sample in, one shaped sample out.

A controller running at ``fs`` samples per second cannot delay by a fraction of a
sample, so each impulse time is first moved to the sample grid,

    d_i = round(t_i · fs)   (round half to even, the rounding of :meth:`Shaper.digitized`),

and the filter is the finite impulse response

    y[n] = Σ_i A_i · x[n − d_i],

evaluated from a ring buffer of the last ``d_max + 1`` setpoints (``d_max`` = the
largest delay). Samples before the first push are the value the buffer was reset to
— the axis's current position — which is how :meth:`Shaper.shape` holds ``u[0]``.

Equivalence with the offline filter
-----------------------------------
:meth:`Shaper.shape` applies an off-grid impulse by *linear interpolation* between
the two neighbouring samples; a controller cannot, so the streaming shaper rounds.
The precise statement, tested in ``tests/test_streaming.py``::

    s = StreamingShaper(shaper, fs); s.reset(u[0])
    [s.push(v) for v in u ⧺ (u[-1] held)]  ==  shaper.digitized(1/fs).shape(u, fs)

to ≤ 1e-12 relative (bit-identical whenever ``d_i / fs · fs`` is exactly ``d_i`` in
floating point, since both add the same products in the same order). For a shaper
already on the grid the digitized shaper is the shaper itself.

The rounding is reported (:class:`GridRounding`): the per-impulse time error
``d_i/fs − t_i`` (s, |·| ≤ 1/(2 fs)) and, when the design frequency and damping are
known and :func:`sloshshaper.shapers.residual_vibration` is available, the residual
vibration of the rounded shaper at the design point (thesis eq. 1-5; the bound
``ΔV ≲ π f_d Σ|A_i| / fs`` of :meth:`Shaper.digitized`).

A sample rate too low for the shaper — two impulses closer than one sample period,
or rounding to the same sample — is refused: merging them would silently turn the
shaper into another one. Pass ``shaper.digitized(1/fs)`` explicitly to accept that.

References
----------
.. [1] N. C. Singer and W. P. Seering, "Preshaping command inputs to reduce system
   vibration", J. Dyn. Sys., Meas., Control 112(1), 76-82, 1990.
.. [2] T. Murphy and W. Singhose, "Command shaping for discrete-time systems",
   ASME DSCC 2009 (digital implementation of input shapers on a sample grid).
"""

from __future__ import annotations

import array
from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError, check_finite, check_positive
from sloshshaper.shapers.residual import residual_vibration
from sloshshaper.shapers.shaper import Shaper

__all__ = ["GridRounding", "StreamingShaper", "round_to_grid"]


@dataclass(frozen=True, eq=False)
class GridRounding:
    """Impulse times of a shaper moved to a controller's sample grid, and what that costs.

    Parameters
    ----------
    sample_rate_hz : float
        Controller sample rate fs, Hz.
    amplitudes : (n,) ndarray
        Impulse amplitudes A_i (unchanged by the rounding).
    times_s : (n,) ndarray
        Exact impulse times t_i, s.
    delays_samples : (n,) ndarray of int64
        d_i = round(t_i · fs) (round half to even, as :meth:`Shaper.digitized`).
    rounded_times_s : (n,) ndarray
        d_i / fs, s.
    time_errors_s : (n,) ndarray
        d_i / fs − t_i, s; each |·| ≤ 1/(2 fs).
    freq_hz, zeta : float or None
        Design frequency and damping ratio when known (from the shaper JSON).
    residual_exact, residual_rounded : float or None
        Residual vibration V(f, ζ) (thesis eq. 1-5) of the exact and of the rounded
        shaper at the design point, when the design point is known and
        ``sloshshaper.shapers.residual_vibration`` exists; else None.
    """

    sample_rate_hz: float
    amplitudes: np.ndarray
    times_s: np.ndarray
    delays_samples: np.ndarray
    rounded_times_s: np.ndarray
    time_errors_s: np.ndarray
    freq_hz: float | None = None
    zeta: float | None = None
    residual_exact: float | None = None
    residual_rounded: float | None = None

    @property
    def buffer_len(self) -> int:
        """Ring-buffer length, samples: the largest delay + 1."""
        return int(self.delays_samples[-1]) + 1

    @property
    def max_abs_time_error_s(self) -> float:
        """Largest |d_i/fs − t_i|, s."""
        return float(np.max(np.abs(self.time_errors_s)))

    @property
    def delay_s(self) -> float:
        """The time the rounded shaper adds to a move, s (= d_max / fs)."""
        return float(self.rounded_times_s[-1])

    @property
    def shaper(self) -> Shaper:
        """The rounded shaper (impulses at d_i / fs): what the controller really applies."""
        return Shaper(
            self.amplitudes,
            self.rounded_times_s,
            allow_negative=bool(np.any(self.amplitudes < 0.0)),
        )

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary (plain floats and ints; units in the keys).

        Returns
        -------
        dict
            Sample rate (Hz), delays (samples), rounded times and errors (s), and the design point
            and residuals when known.
        """
        return {
            "sample_rate_hz": self.sample_rate_hz,
            "delays_samples": [int(d) for d in self.delays_samples],
            "rounded_times_s": self.rounded_times_s.tolist(),
            "time_errors_s": self.time_errors_s.tolist(),
            "max_abs_time_error_s": self.max_abs_time_error_s,
            "buffer_len": self.buffer_len,
            "freq_hz": self.freq_hz,
            "zeta": self.zeta,
            "residual_exact": self.residual_exact,
            "residual_rounded": self.residual_rounded,
        }


def round_to_grid(
    shaper: Shaper,
    sample_rate_hz: float,
    *,
    freq_hz: float | None = None,
    zeta: float | None = None,
) -> GridRounding:
    """Round a shaper's impulse times to the sample grid of a controller at ``sample_rate_hz``.

    Parameters
    ----------
    shaper : Shaper
        The designed shaper.
    sample_rate_hz : float
        Controller sample rate fs, Hz (> 0).
    freq_hz, zeta : float, optional
        Design point; when both are given (and the residual-vibration function of
        :mod:`sloshshaper.shapers` exists) the residual vibration before and after
        rounding is reported.

    Returns
    -------
    GridRounding

    Raises
    ------
    SloshshaperError
        If two impulses are closer than one sample period ``1/fs``, or round to the
        same sample: the sample rate is too low for this shaper.

    Examples
    --------
    >>> r = round_to_grid(Shaper([0.5, 0.5], [0.0, 0.194]), 100.0)
    >>> r.delays_samples.tolist(), round(float(r.time_errors_s[1]), 6)
    ([0, 19], -0.004)
    """
    if not isinstance(shaper, Shaper):
        raise SloshshaperError(f"shaper must be a Shaper, got {type(shaper).__name__}")
    fs = check_positive("sample_rate_hz", sample_rate_hz, "Hz")
    period = 1.0 / fs
    t = shaper.times_s
    spacing = np.diff(t)
    # A spacing that is exactly one period may come out of float arithmetic a hair short.
    if spacing.size and float(spacing.min()) * fs < 1.0 - 1e-9:
        i = int(np.argmin(spacing))
        raise SloshshaperError(
            f"sample rate {fs:.6g} Hz is too low for this shaper: impulses {i} and {i + 1} are "
            f"{spacing[i]:.6g} s apart, below one sample period ({period:.6g} s); "
            f"use a sample rate >= {1.0 / float(spacing[i]):.6g} Hz"
        )
    t_max = float(t.max()) if t.size else 0.0
    if t_max * fs >= 2.0**53:  # delays are exact integers in float64 (and fit an int64) below 2^53
        raise SloshshaperError(
            f"sample_rate_hz={fs:.6g} Hz is too high for this shaper: its last impulse ({t_max:.6g} s) would "
            f"be {t_max * fs:.4g} samples late; use a sample rate < {2.0**53 / t_max:.6g} Hz"
        )
    delays = np.round(t / period).astype(np.int64)  # same expression as Shaper.digitized
    same = np.flatnonzero(np.diff(delays) <= 0)
    if same.size:
        i = int(same[0])
        raise SloshshaperError(
            f"sample rate {fs:.6g} Hz is too low for this shaper: impulses {i} and {i + 1} "
            f"(t = {t[i]:.6g} s and {t[i + 1]:.6g} s) round to the same sample {int(delays[i])}; "
            "raise the sample rate"
        )
    rounded = delays * period
    errors = rounded - t
    for arr in (delays, rounded, errors):
        arr.setflags(write=False)
    r_exact = r_rounded = None
    if freq_hz is not None and zeta is not None:
        freq_hz = check_positive("freq_hz", freq_hz, "Hz")
        zeta = check_finite("zeta", zeta)
        rounded_shaper = Shaper(shaper.amplitudes, rounded, allow_negative=shaper.has_negative)
        r_exact = float(np.asarray(residual_vibration(shaper, freq_hz, zeta)))
        r_rounded = float(np.asarray(residual_vibration(rounded_shaper, freq_hz, zeta)))
    return GridRounding(
        sample_rate_hz=fs,
        amplitudes=shaper.amplitudes,
        times_s=shaper.times_s,
        delays_samples=delays,
        rounded_times_s=rounded,
        time_errors_s=errors,
        freq_hz=freq_hz,
        zeta=zeta,
        residual_exact=r_exact,
        residual_rounded=r_rounded,
    )


def _stream_block(buf, head, amps, delays, x, out):
    """Push ``x`` through the ring buffer ``buf`` (newest sample at ``head``); returns the new head.

    The same sums as :meth:`StreamingShaper.push` sample by sample (impulse by impulse, in order,
    from 0.0: the same roundings), vectorized over the block: the buffer's history in time order
    followed by the block, each impulse a shifted slice. Plain numpy, so shaping a profile needs
    no compiler (the engine's compiled module imports no numba: issue 18)."""
    n = buf.size
    k = x.size
    hist = buf[(head + 1 + np.arange(n)) % n]  # oldest first; hist[-1] = buf[head], the newest
    ext = np.concatenate([hist, x])
    out[:] = 0.0
    for a, d in zip(amps.tolist(), delays.tolist(), strict=True):  # d < n: the ring holds d samples back
        out += a * ext[n - d:n - d + k]
    new_head = (head + k) % n
    buf[(new_head - (n - 1) + np.arange(n)) % n] = ext[-n:]
    return new_head


class StreamingShaper:
    """Real-time input shaper: :meth:`push` one setpoint sample, get the shaped one.

    Fixed memory: a ring buffer of ``d_max + 1`` samples (``d_max = round(duration·fs)``)
    allocated once in the constructor; :meth:`push` and :meth:`push_many` allocate no
    buffers (``push_many`` is compiled and writes into ``out`` when given one). The
    output is ``y[n] = Σ_i A_i x[n − d_i]`` with ``d_i = round(t_i fs)``, products
    added in impulse order — the same arithmetic as the exported C and Structured Text
    code, so all three agree bit for bit in double precision.

    Parameters
    ----------
    shaper : Shaper
        The shaper; its times are rounded to the sample grid (see :func:`round_to_grid`,
        which refuses a sample rate with an impulse spacing below one sample).
    sample_rate_hz : float
        Rate at which :meth:`push` is called, Hz.
    initial : float, default 0.0
        Setpoint the history starts at (the axis's current position, in the command's
        unit, e.g. m). See :meth:`reset`.
    freq_hz, zeta : float, optional
        Design point, only to report the rounding cost in :attr:`rounding`.

    Attributes
    ----------
    rounding : GridRounding
        Delays in samples, per-impulse time errors (s), residual cost.

    Examples
    --------
    >>> s = StreamingShaper(Shaper([0.5, 0.5], [0.0, 0.02]), 100.0)
    >>> [s.push(1.0) for _ in range(4)]
    [0.5, 0.5, 1.0, 1.0]
    """

    def __init__(
        self,
        shaper: Shaper,
        sample_rate_hz: float,
        *,
        initial: float = 0.0,
        freq_hz: float | None = None,
        zeta: float | None = None,
    ) -> None:
        self.rounding = round_to_grid(shaper, sample_rate_hz, freq_hz=freq_hz, zeta=zeta)
        self.sample_rate_hz = self.rounding.sample_rate_hz
        n = self.rounding.buffer_len
        # One block of memory, viewed two ways: array.array for the fast scalar path in
        # Python, a numpy view of the same bytes for the vectorized block path.
        self._buf = array.array("d", bytes(8 * n))
        self._np_buf = np.frombuffer(self._buf, dtype=np.float64)
        self._n = n
        self._head = 0
        self._amps = np.ascontiguousarray(self.rounding.amplitudes, dtype=np.float64)
        self._delays = np.ascontiguousarray(self.rounding.delays_samples, dtype=np.int64)
        self._taps = tuple(
            (float(a), int(d)) for a, d in zip(self._amps, self._delays, strict=True)
        )
        self.reset(initial)

    @property
    def buffer_len(self) -> int:
        """Number of samples of history kept (largest delay + 1)."""
        return self._n

    @property
    def delay_samples(self) -> int:
        """Samples after the last input change until the output stops changing (d_max)."""
        return self._n - 1

    def reset(self, initial: float = 0.0) -> None:
        """Forget the history: the axis has stood at ``initial`` forever.

        Call it at start-up and whenever the axis is re-homed or re-enabled, with the
        current position, so the first shaped sample does not jump.

        Parameters
        ----------
        initial : float
            Position the history is filled with, m (the units of the setpoint).

        Raises
        ------
        SloshshaperError
            If ``initial`` is not finite.
        """
        v = check_finite("initial", initial)
        self._np_buf[:] = v
        self._head = 0

    def push(self, x: float) -> float:
        """Feed one setpoint sample; return the shaped setpoint for this sample period.

        Parameters
        ----------
        x : float
            Setpoint sample (any unit; the output has the same).

        Returns
        -------
        float
            ``Σ A_i x[k − d_i]``.
        """
        buf = self._buf
        n = self._n
        h = self._head + 1
        if h == n:
            h = 0
        buf[h] = x
        self._head = h
        acc = 0.0
        for a, d in self._taps:
            j = h - d
            if j < 0:
                j += n
            acc += a * buf[j]
        return acc

    def push_many(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Feed a block of samples (vectorized); the same result as calling :meth:`push` on each.

        ``out``, when given, must be a float64 array of the same length; it is filled
        and returned. The ring buffer is never reallocated; the block's arithmetic uses numpy
        temporaries of about the block's length plus the buffer's (the C export,
        :func:`~sloshshaper.io.export_c`, is the allocation-free real-time path).

        Parameters
        ----------
        x : (k,) array_like
            Setpoint samples.
        out : (k,) float64 ndarray, optional
            Output buffer, filled in place.

        Returns
        -------
        (k,) ndarray
            The shaped samples (``out`` when given).

        Raises
        ------
        SloshshaperError
            If ``x`` is not a finite 1-D array, or ``out`` is not float64 of its shape.
        """
        xs = np.ascontiguousarray(x, dtype=np.float64)
        if xs.ndim != 1:
            raise SloshshaperError(f"push_many expects a 1-D block of samples, got shape {xs.shape}")
        if not np.all(np.isfinite(xs)):
            raise SloshshaperError("push_many samples must be finite")
        if out is None:
            out = np.empty_like(xs)
        elif out.shape != xs.shape or out.dtype != np.float64:
            raise SloshshaperError(
                f"out must be a float64 array of shape {xs.shape}, got {out.dtype} {out.shape}"
            )
        self._head = int(_stream_block(self._np_buf, self._head, self._amps, self._delays, xs, out))
        return out

    def run(self, signal: np.ndarray, *, initial: float | None = None) -> np.ndarray:
        """Reset to ``initial`` (default ``signal[0]``), then shape ``signal`` and its held tail.

        Returns ``len(signal) + d_max`` samples, the length :meth:`Shaper.shape` returns
        for the digitized shaper, so the output reaches its final value.

        Parameters
        ----------
        signal : (k,) array_like
            Setpoint samples.
        initial : float, optional
            Position before the first sample; default ``signal[0]``.

        Returns
        -------
        (k + delay_samples,) ndarray
            The shaped signal.

        Raises
        ------
        SloshshaperError
            If ``signal`` is not a non-empty finite 1-D array or ``initial`` is not finite.
        """
        u = np.ascontiguousarray(signal, dtype=np.float64)
        if u.ndim != 1 or u.size == 0:
            raise SloshshaperError(f"signal must be a non-empty 1-D array, got shape {u.shape}")
        self.reset(float(u[0]) if initial is None else initial)
        padded = np.concatenate([u, np.full(self.delay_samples, u[-1])])
        return self.push_many(padded)

    def __repr__(self) -> str:
        return (
            f"StreamingShaper({len(self._taps)} impulses, fs={self.sample_rate_hz:.6g} Hz, "
            f"delays={self._delays.tolist()} samples, max time error "
            f"{self.rounding.max_abs_time_error_s:.3g} s)"
        )

