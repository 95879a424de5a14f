"""What every shaper export shares: formats and limits, the shaper file, amplitude
quantization, the bit-exact Python model of the generated code, and the comment blocks.

The exports themselves: :mod:`.export_tables` (JSON, CSV), :mod:`.export_c` (C99),
:mod:`.export_st` (IEC 61131-3 Structured Text); :mod:`.export` describes them all.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper._nesting import check_json_nesting
from sloshshaper.io.export_text import check_prefix, comment_text, default_prefix
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import GridRounding, round_to_grid

__all__ = [
    "FORMATS",
    "MAX_BUFFER_SAMPLES",
    "NUMERIC_FORMATS",
    "ExportReference",
    "NumericFormat",
    "ShaperFile",
    "check_buffer",
    "check_prefix",
    "default_prefix",
    "design_line",
    "load_shaper_file",
    "numeric_format",
    "quantize_amplitudes",
    "residual_lines",
    "rounding_for",
    "table_comment",
]

#: Export formats of ``sloshshaper export --format``.
FORMATS = ("json", "csv", "c", "st")

#: Largest ring buffer (samples of setpoint history) the C / ST / reference exporters generate.
MAX_BUFFER_SAMPLES = 1_000_000


def _g(x: float) -> str:
    """``1e9`` rather than ``1e+09``."""
    return re.sub(r"e\+?0*(\d)", r"e\1", f"{x:g}")


def _count(n: float) -> str:
    return f"{n / 1e6:.3g} million" if n >= 1e7 else f"{int(n):,}".replace(",", " ")


def _rate(fs: float) -> str:
    for scale, unit in ((1e6, "MHz"), (1e3, "kHz")):
        if fs >= scale:
            return f"{math.floor(fs / scale * 100) / 100:g} {unit}"
    return f"{math.floor(fs * 100) / 100:g} Hz"


def check_buffer(rounding: GridRounding) -> GridRounding:
    """Refuse a grid rounding whose ring buffer exceeds :data:`MAX_BUFFER_SAMPLES`.

    The buffer holds ``d_max + 1 = round(T fs) + 1`` setpoints for a shaper of duration
    ``T``; the message names the largest sample rate that fits,
    ``fs <= (MAX_BUFFER_SAMPLES - 1) / T`` (rounded down).

    Parameters
    ----------
    rounding : GridRounding
        The shaper on the controller's sample grid.

    Returns
    -------
    GridRounding
        ``rounding`` itself, when its buffer fits.

    Raises
    ------
    SloshshaperError
        If ``rounding.buffer_len`` exceeds :data:`MAX_BUFFER_SAMPLES`.

    Examples
    --------
    >>> from sloshshaper.shapers import Shaper
    >>> try:
    ...     check_buffer(round_to_grid(Shaper([0.5, 0.5], [0.0, 0.2]), 1e9))
    ... except SloshshaperError as exc:
    ...     for part in str(exc).split("; "):
    ...         print(part)
    sample_rate_hz=1e9 Hz needs a 200 million-sample buffer for this 0.2 s shaper
    the exporter's limit is 1e6 samples (use <= 4.99 MHz)
    """
    n = int(rounding.buffer_len)
    if n > MAX_BUFFER_SAMPLES:
        fs = float(rounding.sample_rate_hz)
        dur = float(rounding.delay_s) if float(rounding.delay_s) > 0 else (n - 1) / fs
        raise SloshshaperError(
            f"sample_rate_hz={_g(fs)} Hz needs a {_count(n)}-sample buffer for this {dur:.3g} s shaper; "
            f"the exporter's limit is {_g(MAX_BUFFER_SAMPLES)} samples "
            f"(use <= {_rate((MAX_BUFFER_SAMPLES - 1) / dur)})"
        )
    return rounding


@dataclass(frozen=True)
class NumericFormat:
    """How samples and amplitudes are represented in generated code.

    ``frac_bits`` is None for floating point; ``signed`` False means negative
    amplitudes cannot be represented.

    Parameters
    ----------
    name : str
        ``"double"``, ``"int32-q30"``, ... (its key in :data:`NUMERIC_FORMATS`).
    c_sample, c_coef, c_acc : str
        C types of the samples, the amplitudes and the accumulator.
    frac_bits : int or None
        Fraction bits F of the fixed-point amplitudes (``q = A 2^F``); None for floating point.
    signed : bool
        Whether negative amplitudes can be represented.
    st_type : str or None
        The IEC 61131-3 type (``"LREAL"``, ``"REAL"``); None: no Structured Text export.
    description : str
        One line for help texts.
    """

    name: str
    c_sample: str
    c_coef: str
    c_acc: str
    frac_bits: int | None
    signed: bool
    st_type: str | None
    description: str

    @property
    def is_fixed(self) -> bool:
        return self.frac_bits is not None


#: The numeric formats of the C export (``--numeric``); ST supports those with an ``st_type``.
NUMERIC_FORMATS: dict[str, NumericFormat] = {
    f.name: f
    for f in (
        NumericFormat("double", "double", "double", "double", None, True, "LREAL",
                      "IEEE binary64 samples and amplitudes"),
        NumericFormat("float", "float", "float", "float", None, True, "REAL",
                      "IEEE binary32 samples and amplitudes"),
        NumericFormat("int32-q30", "int32_t", "int32_t", "int64_t", 30, True, None,
                      "int32 samples (caller's integer unit), signed Q2.30 amplitudes, int64 accumulator"),
        NumericFormat("uint16-q16", "uint16_t", "uint32_t", "uint32_t", 16, False, None,
                      "uint16 samples, UQ16 amplitudes, uint32 accumulator (no negative amplitudes)"),
    )
}


def numeric_format(name: str) -> NumericFormat:
    """The :data:`NUMERIC_FORMATS` entry ``name``.

    Parameters
    ----------
    name : str
        ``"double"``, ``"float"``, ``"int32-q30"`` or ``"uint16-q16"``.

    Returns
    -------
    NumericFormat

    Raises
    ------
    SloshshaperError
        For another name (the message lists the accepted ones).
    """
    fmt = NUMERIC_FORMATS.get(name)
    if fmt is None:
        raise SloshshaperError(
            f"unknown numeric format {name!r}; expected one of {', '.join(NUMERIC_FORMATS)}"
        )
    return fmt


# ----------------------------------------------------------------------------- shaper files
@dataclass(frozen=True)
class ShaperFile:
    """A shaper read from JSON, with the design point when the file states it.

    Parameters
    ----------
    shaper : Shaper
        The impulse sequence the file holds.
    name : str
        The shaper's name from the file (``"zvd"``, ...), ``""`` when the file has none.
    freq_hz, zeta : float or None
        Design frequency (Hz) and damping ratio (dimensionless), when the file states them.
    source : str
        The path the shaper was read from, for messages and generated comments.
    """

    shaper: Shaper
    name: str
    freq_hz: float | None
    zeta: float | None
    source: str


def _opt_float(d: Mapping[str, Any], key: str, source: str) -> float | None:
    v = d.get(key)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise SloshshaperError(f"shaper file {source}: {key} must be a finite number, got {v!r}")
    return float(v)


def load_shaper_file(path: str | os.PathLike[str]) -> ShaperFile:
    """Read the shaper JSON that ``sloshshaper shaper NAME --json`` (or ``design``) writes.

    Accepts an object with ``amplitudes`` and ``times`` at the top level or under a
    ``"shaper"`` key; ``name``, ``freq_hz`` and ``zeta`` are kept when present.

    Parameters
    ----------
    path : str or os.PathLike
        The shaper JSON file (UTF-8).

    Returns
    -------
    ShaperFile
        The validated shaper, its name and design point, and ``source=str(path)``.

    Raises
    ------
    SloshshaperError
        One line naming the file: unreadable, not JSON (with line and column), not an
        object, missing keys, amplitudes or times that are not lists of numbers, a
        ``freq_hz`` or ``zeta`` that is not a finite number, or an invalid shaper.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SloshshaperError(f"cannot read shaper file {p}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SloshshaperError(f"shaper file {p} is not UTF-8 text") from None
    try:
        data = json.loads(check_json_nesting(text, f"shaper file {p}"))
    except json.JSONDecodeError as exc:
        raise SloshshaperError(
            f"shaper file {p} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None
    if not isinstance(data, dict):
        raise SloshshaperError(f"shaper file {p} must hold a JSON object, got {type(data).__name__}")
    body = data["shaper"] if isinstance(data.get("shaper"), dict) and "amplitudes" not in data else data
    for key in ("amplitudes", "times"):
        if key not in body:
            raise SloshshaperError(
                f"shaper file {p} has no {key!r}; expected a shaper object (Shaper.to_dict(): "
                "'amplitudes' and 'times' lists)"
            )
        if not isinstance(body[key], list) or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in body[key]
        ):
            raise SloshshaperError(f"shaper file {p}: {key} must be a list of numbers, got {body[key]!r}")
    try:
        shaper = Shaper.from_dict(body)
    except SloshshaperError as exc:
        raise SloshshaperError(f"shaper file {p}: {exc}") from None
    name = body.get("name") if isinstance(body.get("name"), str) else ""
    return ShaperFile(
        shaper=shaper,
        name=name or "",
        freq_hz=_opt_float(body, "freq_hz", str(p)),
        zeta=_opt_float(body, "zeta", str(p)),
        source=str(p),
    )


# ----------------------------------------------------------------------------- quantization
def quantize_amplitudes(amplitudes: np.ndarray, frac_bits: int, *, signed: bool = True) -> np.ndarray:
    """Integer amplitudes ``q_i ≈ A_i 2^F`` with ``Σ q_i = 2^F`` exactly (largest remainder).

    Each ``|q_i − A_i 2^F| < 1``. Raises for a negative amplitude when ``signed`` is
    False.

    Parameters
    ----------
    amplitudes : (n,) array_like
        Impulse amplitudes A_i (sum 1).
    frac_bits : int
        Fraction bits F.
    signed : bool
        Whether negative amplitudes are allowed (default True).

    Returns
    -------
    (n,) ndarray of int64
        The integer amplitudes q_i, summing to ``2^F``.

    Raises
    ------
    SloshshaperError
        If ``signed`` is False and an amplitude is negative (the message names it).

    Examples
    --------
    >>> quantize_amplitudes(np.array([1/3, 1/3, 1/3]), 4).tolist()
    [6, 5, 5]
    """
    a = np.asarray(amplitudes, dtype=np.float64)
    if not signed and np.any(a < 0.0):
        i = int(np.argmax(a < 0.0))
        raise SloshshaperError(
            f"amplitude A[{i}] = {a[i]:.6g} is negative and the unsigned fixed-point format cannot "
            "represent it; use numeric='double', 'float' or 'int32-q30'"
        )
    one = 1 << frac_bits
    scaled = a * one
    q = np.floor(scaled).astype(np.int64)
    short = one - int(q.sum())
    if short:
        order = np.argsort(-(scaled - q), kind="stable")  # largest remainders first
        if short > 0:
            q[order[:short]] += 1
        else:  # pragma: no cover - Σ A ≤ 1 + 1e-9 makes floors sum ≤ 2^F
            q[order[::-1][: -short]] -= 1
    return q


# ----------------------------------------------------------------------------- reference
class ExportReference:
    """Python model of the generated code's arithmetic, bit for bit, for every numeric format.

    ``double`` is :class:`StreamingShaper`'s arithmetic; ``float`` rounds every product
    and sum to binary32 (numpy float32); the fixed-point formats use exact integers with
    the generated code's rounding and saturation. Tests compare the compiled C output
    with it sample by sample; :meth:`quantization_bound` is the documented error bound
    of a fixed-point format against the exact filter.

    Parameters
    ----------
    rounding : GridRounding
        The shaper on the sample grid (:func:`round_to_grid`); the filter starts at rest at 0.
    numeric : str
        A key of :data:`NUMERIC_FORMATS` (default ``"double"``).

    Raises
    ------
    SloshshaperError
        If ``numeric`` is unknown, the buffer exceeds :data:`MAX_BUFFER_SAMPLES`, or an
        amplitude is negative and the format unsigned (``"uint16-q16"``).
    """

    def __init__(self, rounding: GridRounding, numeric: str = "double") -> None:
        self.numeric = numeric_format(numeric)
        self.rounding = check_buffer(rounding)
        self.delays = [int(d) for d in rounding.delays_samples]
        self.n = rounding.buffer_len
        fmt = self.numeric
        if fmt.is_fixed:
            self.coefs: list[Any] = [int(q) for q in quantize_amplitudes(
                rounding.amplitudes, fmt.frac_bits, signed=fmt.signed)]
        elif fmt.name == "float":
            self.coefs = [np.float32(a) for a in rounding.amplitudes]
        else:
            self.coefs = [float(a) for a in rounding.amplitudes]
        self.reset(0)

    def quantization_bound(self, max_abs_input: float) -> float:
        """``1/2 LSB + max|x| Σ|q_i/2^F − A_i|`` for fixed point, 0 for floating point.

        Parameters
        ----------
        max_abs_input : float
            Largest ``|x|`` of the input samples, in their unit.

        Returns
        -------
        float
            Bound on ``|y − y_exact|`` per output sample, in output LSBs; 0.0 for floating point.
        """
        fmt = self.numeric
        if not fmt.is_fixed:
            return 0.0
        err = sum(abs(q / (1 << fmt.frac_bits) - a) for q, a in zip(self.coefs, self.rounding.amplitudes,
                                                                      strict=True))
        return 0.5 + max_abs_input * err

    def reset(self, initial: float | int) -> None:
        """Put the filter at rest at ``initial``: every sample of the history equals it.

        Parameters
        ----------
        initial : float or int
            The held input (fixed point: an integer in the format's sample range).

        Raises
        ------
        SloshshaperError
            For fixed point, if ``initial`` is not an integer in the sample range.
        """
        v = self._convert(initial)
        self.history = [v] * self.n
        self.head = 0

    def _convert(self, x: float | int) -> Any:
        fmt = self.numeric
        if fmt.name == "double":
            return float(x)
        if fmt.name == "float":
            return np.float32(x)
        xi = int(x)
        lo, hi = (-(1 << 31), (1 << 31) - 1) if fmt.name == "int32-q30" else (0, (1 << 16) - 1)
        if xi != x or not lo <= xi <= hi:
            raise SloshshaperError(f"{fmt.name} samples must be integers in [{lo}, {hi}], got {x!r}")
        return xi

    def push(self, x: float | int) -> Any:
        """Feed one input sample and return the shaped output sample, as the generated code does.

        Parameters
        ----------
        x : float or int
            The next input sample (an integer in the format's range for fixed point).

        Returns
        -------
        float, numpy.float32 or int
            ``Σ c_i x[k − d_i]`` in the format's arithmetic: float (double), numpy.float32
            (float), or a rounded integer, saturated for int32-q30 (fixed point).

        Raises
        ------
        SloshshaperError
            For a fixed-point format, if ``x`` is not an integer in the sample range.
        """
        h = self.head + 1
        if h == self.n:
            h = 0
        self.head = h
        self.history[h] = self._convert(x)
        fmt = self.numeric
        acc: Any = np.float32(0.0) if fmt.name == "float" else (0.0 if fmt.name == "double" else 0)
        for c, d in zip(self.coefs, self.delays, strict=True):
            j = h - d
            if j < 0:
                j += self.n
            acc = acc + c * self.history[j]
        if not fmt.is_fixed:
            return acc
        f = fmt.frac_bits
        y = (acc + (1 << (f - 1))) >> f  # Python >> is floor division by 2^F
        if fmt.name == "int32-q30":
            y = min(max(y, -(1 << 31)), (1 << 31) - 1)
        return y


# ----------------------------------------------------------------------------- C / ST comments
def design_line(loaded: ShaperFile | None, shaper: Shaper) -> str:
    """One comment line: shaper name, impulses, duration, design point and source file.

    Parameters
    ----------
    loaded : ShaperFile or None
        Where the shaper came from, when known.
    shaper : Shaper

    Returns
    -------
    str
    """
    name = (loaded.name if loaded else "") or shaper.name or "unnamed"
    parts = [f"shaper \"{name}\", {len(shaper)} impulses, duration {shaper.duration:.9g} s"]
    if loaded is not None and loaded.freq_hz is not None:
        zeta = loaded.zeta if loaded.zeta is not None else 0.0
        parts.append(f"designed for f = {loaded.freq_hz:.9g} Hz, zeta = {zeta:.6g}")
    if loaded is not None and loaded.source:
        parts.append(f"from {Path(loaded.source).name}")
    return comment_text("; ".join(parts))


def table_comment(rounding: GridRounding, coefs: list[str] | None, indent: str) -> list[str]:
    """Comment lines of the impulse table: A_i, t_i, d_i, time error (and q_i when given).

    Parameters
    ----------
    rounding : GridRounding
    coefs : list of str or None
        Fixed-point amplitudes q_i, printed beside each row.
    indent : str
        Prefix of every line (``" * "`` in C, spaces in ST).

    Returns
    -------
    list of str
    """
    lines = [f"{indent}  i  A_i                      t_i [s]            d_i [samples]  d_i/fs - t_i [s]"]
    for i in range(rounding.amplitudes.size):
        lines.append(
            f"{indent}{i:3d}  {rounding.amplitudes[i]:<23.17g}  {rounding.times_s[i]:<17.12g}  "
            f"{int(rounding.delays_samples[i]):<13d}  {rounding.time_errors_s[i]:+.3e}"
            + (f"   q_i = {coefs[i]}" if coefs else "")
        )
    return lines


def residual_lines(rounding: GridRounding, indent: str) -> list[str]:
    """The residual vibration before and after rounding, as comment lines (none if unknown).

    Parameters
    ----------
    rounding : GridRounding
    indent : str

    Returns
    -------
    list of str
    """
    if rounding.residual_rounded is None:
        return []
    return [
        f"{indent}Residual vibration at the design point (thesis eq. 1-5): "
        f"{rounding.residual_exact:.3e} exact, {rounding.residual_rounded:.3e} after rounding."
    ]


def rounding_for(shaper: Shaper, sample_rate_hz: float, loaded: ShaperFile | None) -> GridRounding:
    """The checked grid rounding of ``shaper`` at ``sample_rate_hz``, with the file's design point.

    Parameters
    ----------
    shaper : Shaper
    sample_rate_hz : float
    loaded : ShaperFile or None
        Supplies ``freq_hz`` / ``zeta`` for the residual report when it states them.

    Returns
    -------
    GridRounding

    Raises
    ------
    SloshshaperError
        Sample rate too low for the shaper or a buffer above :data:`MAX_BUFFER_SAMPLES`.
    """
    freq = loaded.freq_hz if loaded is not None else None
    zeta = (loaded.zeta or 0.0) if freq is not None else None
    return check_buffer(round_to_grid(shaper, sample_rate_hz, freq_hz=freq, zeta=zeta))
