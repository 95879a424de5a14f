"""Exports of a shaper for the machines that run it: JSON, CSV, C99 and IEC 61131-3 ST.

Every export implements the same filter as
:class:`~sloshshaper.shapers.streaming.StreamingShaper`: impulse times rounded to the
controller's sample grid, ``d_i = round(t_i fs)``, and

    y[n] = Σ_i A_i · x[n − d_i]          (products added in impulse order),

from a ring buffer of ``d_max + 1`` past setpoints that an init/reset call fills with
the axis's current position. The filter is linear, so x and y share the caller's unit
(m, mm, encoder counts...).

Formats
-------
``json``
    The shaper (``name, freq_hz, zeta, amplitudes, times, duration_s`` — readable by
    ``Shaper.from_dict`` and ``sloshshaper simulate --shaper-file``), plus, with a
    sample rate, the grid rounding (delays, time errors, residual vibration before and
    after rounding) and, with a profile, the shaped move's peaks and added time.
``csv``
    The impulse table ``index,amplitude,time_s`` (+ ``delay_samples,rounded_time_s,
    time_error_s`` with a sample rate); or, with a profile, the shaped setpoint table
    ``time_s,setpoint_m,unshaped_setpoint_m`` at the sample rate (``setpoint_m`` is the
    shaped command to send; the file reads back with
    :func:`~sloshshaper.shapers.profiles.read_profile_csv`).
``c``
    A self-contained C99 header + source (:func:`export_c`): no heap, no library beyond
    ``<stdint.h>``/``<stddef.h>``, the impulse table baked in as ``static const``,
    a state struct the caller owns, ``PREFIX_init(state, initial)`` and
    ``PREFIX_step(state, setpoint)``. Numeric formats (:data:`NUMERIC_FORMATS`):

    - ``double`` — bit-identical to :class:`StreamingShaper` when compiled without
      floating-point contraction (``-ffp-contract=off``; GCC's ``-std=c99`` implies it);
    - ``float`` — single precision for FPUs without double (Cortex-M4F), bit-identical
      to :class:`ExportReference` (IEEE binary32, ``FLT_EVAL_METHOD == 0``);
    - ``int32-q30`` — ``int32_t`` setpoints in any integer unit (counts, µm), signed
      Q2.30 amplitudes ``q_i ≈ A_i 2^30`` (|A_i| < 2) with ``Σ q_i = 2^30`` exactly so a
      finished move lands exactly on its target, ``int64_t`` accumulator (needs
      ``Σ|A_i| < 4``), output ``floor((Σ q_i x + 2^29) / 2^30)`` saturated to int32;
    - ``uint16-q16`` — ``uint16_t`` setpoints (DAC codes, unsigned 16-bit registers) for
      8/16-bit targets without 64-bit arithmetic: UQ16 amplitudes (Σ = 2^16), ``uint32_t``
      accumulator, ``(Σ q_i x + 2^15) >> 16``. It **cannot represent negative
      amplitudes** (UM-ZV and other negative-impulse shapers) and refuses them; every
      other format can.

    Quantization of the fixed-point formats (documented in the generated header): each
    amplitude is off by ``|q_i/2^F − A_i| < 2^−F`` (largest-remainder rounding keeps the
    sum exact), so against the exact filter on the same integer input

        |y_fixed − y| ≤ 1/2 LSB + max|x| · Σ_i |q_i/2^F − A_i|.
``st``
    An IEC 61131-3 Structured Text ``FUNCTION_BLOCK`` (:func:`export_st`) with the same
    behaviour (LREAL for ``double``, REAL for ``float``): inputs ``rSetpoint``,
    ``bReset``, ``rInitial``; output ``rShaped``; call it once per task cycle at the
    sample rate. On its first call without ``bReset`` it starts at rest at the current
    setpoint, so it never jumps. Fixed-point formats are not offered in ST.

A sample rate at which two impulses fall closer than one sample is refused
(:func:`~sloshshaper.shapers.streaming.round_to_grid`), and so is one whose ring buffer
(``d_max + 1`` samples, i.e. shaper duration × fs + 1) would exceed
:data:`MAX_BUFFER_SAMPLES` = 1 000 000 samples (8 MB of ``double`` history, more than the
RAM of the microcontrollers and PLC tasks these exports target; a 0.388 s ZVD shaper
allows up to about 2.57 MHz).

Examples
--------
>>> from sloshshaper.shapers import Shaper
>>> h, c = export_c(Shaper([0.5, 0.5], [0.0, 0.2]), 100.0, prefix="zv")
>>> "#define ZV_SAMPLE_RATE_HZ 100.0" in h, "zv_step(zv_state_t *s, zv_sample_t setpoint)" in c
(True, True)
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper import __version__
from sloshshaper._errors import SloshshaperError
from sloshshaper.shapers.profiles import ShapedProfile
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
    "export_c",
    "export_csv_impulses",
    "export_csv_profile",
    "export_json",
    "export_st",
    "load_shaper_file",
    "quantize_amplitudes",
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


def _numeric(name: str) -> NumericFormat:
    fmt = NUMERIC_FORMATS.get(name)
    if fmt is None:
        raise SloshshaperError(
            f"unknown numeric format {name!r}; expected one of {', '.join(NUMERIC_FORMATS)}"
        )
    return fmt


# ----------------------------------------------------------------------------- shaper files
@dataclass(frozen=True)
class ShaperFile:
    """A shaper read from JSON, with the design point when the file states it."""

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

    Raises
    ------
    SloshshaperError
        One line naming the file: unreadable, not JSON (with line and column), not an
        object, missing keys, or an invalid shaper.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SloshshaperError(f"cannot read shaper file {p}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SloshshaperError(f"shaper file {p} is not UTF-8 text") from None
    try:
        data = json.loads(text)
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
                f"shaper file {p} has no {key!r}; expected the JSON of `sloshshaper shaper NAME --json`"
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
    """

    def __init__(self, rounding: GridRounding, numeric: str = "double") -> None:
        self.numeric = _numeric(numeric)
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
        """``1/2 LSB + max|x| Σ|q_i/2^F − A_i|`` for fixed point, 0 for floating point."""
        fmt = self.numeric
        if not fmt.is_fixed:
            return 0.0
        err = sum(abs(q / (1 << fmt.frac_bits) - a) for q, a in zip(self.coefs, self.rounding.amplitudes,
                                                                      strict=True))
        return 0.5 + max_abs_input * err

    def reset(self, initial: float | int) -> None:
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


# ----------------------------------------------------------------------------- json / csv
def _f(x: float) -> str:
    return repr(float(x))


def export_json(
    loaded: ShaperFile,
    rounding: GridRounding | None = None,
    shaped: ShapedProfile | None = None,
) -> dict[str, Any]:
    """The export object: the shaper, its grid rounding and shaped-profile figures when given."""
    s = loaded.shaper
    out: dict[str, Any] = {
        "name": loaded.name,
        "freq_hz": loaded.freq_hz,
        "zeta": loaded.zeta,
        "amplitudes": s.amplitudes.tolist(),
        "times": s.times.tolist(),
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
    """``index,amplitude,time_s`` (+ ``delay_samples,rounded_time_s,time_error_s``), one impulse a row."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["index", "amplitude", "time_s"]
    if rounding is not None:
        head += ["delay_samples", "rounded_time_s", "time_error_s"]
    w.writerow(head)
    for i, (a, t) in enumerate(zip(shaper.amplitudes, shaper.times, strict=True)):
        row = [str(i), _f(a), _f(t)]
        if rounding is not None:
            row += [str(int(rounding.delays_samples[i])), _f(rounding.rounded_times_s[i]),
                    _f(rounding.time_errors_s[i])]
        w.writerow(row)
    return buf.getvalue()


def export_csv_profile(shaped: ShapedProfile) -> str:
    """``time_s,setpoint_m,unshaped_setpoint_m`` at the sample rate; ``setpoint_m`` is the shaped command."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["time_s", "setpoint_m", "unshaped_setpoint_m"])
    for t, y, x in zip(shaped.t_s, shaped.shaped_m, shaped.unshaped_m, strict=True):
        w.writerow([_f(t), _f(y), _f(x)])
    return buf.getvalue()


# ----------------------------------------------------------------------------- C
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def default_prefix(name: str) -> str:
    """A C identifier from a shaper name: ``"zvd"`` → ``"zvd_shaper"``."""
    base = re.sub(r"[^A-Za-z0-9_]", "_", name or "").strip("_").lower()
    if not base or base[0].isdigit():
        base = "slosh" + (f"_{base}" if base else "")
    return f"{base}_shaper"


def _check_prefix(prefix: str) -> str:
    if not isinstance(prefix, str) or not _IDENT.match(prefix):
        raise SloshshaperError(
            f"name {prefix!r} is not a valid C/ST identifier (letters, digits, _; not starting with a digit)"
        )
    return prefix


def _c_real(x: float, single: bool) -> str:
    if single:
        s = repr(float(np.float32(x)))  # shortest double repr of the float32 value: parses back to it
        s = s if ("." in s or "e" in s or "inf" in s) else s + ".0"
        return s + "f"
    s = repr(float(x))
    return s if ("." in s or "e" in s) else s + ".0"


def _design_line(loaded: ShaperFile | None, shaper: Shaper) -> str:
    name = (loaded.name if loaded else "") or shaper.name or "unnamed"
    parts = [f"shaper \"{name}\", {len(shaper)} impulses, duration {shaper.duration:.9g} s"]
    if loaded is not None and loaded.freq_hz is not None:
        zeta = loaded.zeta if loaded.zeta is not None else 0.0
        parts.append(f"designed for f = {loaded.freq_hz:.9g} Hz, zeta = {zeta:.6g}")
    if loaded is not None and loaded.source:
        parts.append(f"from {Path(loaded.source).name}")
    return "; ".join(parts)


def _table_comment(rounding: GridRounding, coefs: list[str] | None, indent: str) -> list[str]:
    lines = [f"{indent}  i  A_i                      t_i [s]            d_i [samples]  d_i/fs - t_i [s]"]
    for i in range(rounding.amplitudes.size):
        lines.append(
            f"{indent}{i:3d}  {rounding.amplitudes[i]:<23.17g}  {rounding.times_s[i]:<17.12g}  "
            f"{int(rounding.delays_samples[i]):<13d}  {rounding.time_errors_s[i]:+.3e}"
            + (f"   q_i = {coefs[i]}" if coefs else "")
        )
    return lines


def _residual_lines(rounding: GridRounding, indent: str) -> list[str]:
    if rounding.residual_rounded is None:
        return []
    return [
        f"{indent}Residual vibration at the design point (thesis eq. 1-5): "
        f"{rounding.residual_exact:.3e} exact, {rounding.residual_rounded:.3e} after rounding."
    ]


def _rounding_for(shaper: Shaper, sample_rate_hz: float, loaded: ShaperFile | None) -> GridRounding:
    freq = loaded.freq_hz if loaded is not None else None
    zeta = (loaded.zeta or 0.0) if freq is not None else None
    return check_buffer(round_to_grid(shaper, sample_rate_hz, freq_hz=freq, zeta=zeta))


def export_c(
    shaper: Shaper,
    sample_rate_hz: float,
    *,
    prefix: str | None = None,
    numeric: str = "double",
    header_name: str | None = None,
    source_name: str | None = None,
    loaded: ShaperFile | None = None,
) -> tuple[str, str]:
    """Render the C99 header and source of the streaming shaper.

    Parameters
    ----------
    shaper : Shaper
    sample_rate_hz : float
        The rate at which the controller calls ``PREFIX_step``, Hz.
    prefix : str, optional
        C identifier prefixing every symbol (default from the shaper name, e.g.
        ``zvd_shaper``); macros use it upper-cased.
    numeric : str, default "double"
        One of :data:`NUMERIC_FORMATS`.
    header_name, source_name : str, optional
        File names of the two files (default ``PREFIX.h``, ``PREFIX.c``); the source
        ``#include``\\s the header by that name.
    loaded : ShaperFile, optional
        Where the shaper came from, for the comments and the residual report.

    Returns
    -------
    (header_text, source_text) : tuple of str

    Raises
    ------
    SloshshaperError
        Sample rate too low for the shaper, a negative amplitude in ``uint16-q16``,
        amplitudes out of the Q2.30 range or ``Σ|A| ≥ 4`` in ``int32-q30``, a bad prefix.
    """
    fmt = _numeric(numeric)
    pre = _check_prefix(prefix or default_prefix((loaded.name if loaded else "") or shaper.name))
    up = pre.upper()
    rounding = _rounding_for(shaper, sample_rate_hz, loaded)
    fs = rounding.sample_rate_hz
    n_imp = rounding.amplitudes.size
    n_buf = rounding.buffer_len
    header_name = header_name or f"{pre}.h"
    source_name = source_name or f"{pre}.c"
    ref = ExportReference(rounding, fmt.name)  # validates the quantization
    if fmt.name == "int32-q30":
        if np.any(np.abs(rounding.amplitudes) >= 2.0):
            raise SloshshaperError("int32-q30 holds amplitudes in [-2, 2); this shaper has |A_i| >= 2")
        if sum(abs(q) for q in ref.coefs) >= (1 << 32):
            raise SloshshaperError(
                "int32-q30 needs sum |A_i| < 4 to keep the int64 accumulator from overflowing"
            )
    if fmt.is_fixed:
        coef_txt = [f"{q}" for q in ref.coefs]
        if fmt.name == "uint16-q16":
            coef_txt = [f"{q}u" for q in ref.coefs]
    else:
        coef_txt = [_c_real(a, fmt.name == "float") for a in rounding.amplitudes]
    ctype, coef_t, acc_t = fmt.c_sample, fmt.c_coef, fmt.c_acc

    lines_rounding = _table_comment(rounding, [str(q) for q in ref.coefs] if fmt.is_fixed else None, " * ")
    resid = _residual_lines(rounding, " * ")
    quant: list[str] = []
    if fmt.name == "int32-q30":
        bound = ref.quantization_bound(1.0) - 0.5
        quant = [
            " * Fixed point int32-q30: x and y are int32_t in the caller's integer unit (e.g. encoder counts",
            " *   or micrometres); q_i = A_i * 2^30 rounded (largest remainder), sum q_i = 2^30 exactly:",
            " *   a finished move lands exactly on its target. y = floor((sum q_i x + 2^29) / 2^30),",
            " *   saturated to [INT32_MIN, INT32_MAX]. Accumulator int64_t.",
            f" *   Quantization: |y - y_exact| <= 0.5 LSB + max|x| * {bound:.3e}.",
        ]
    elif fmt.name == "uint16-q16":
        bound = ref.quantization_bound(1.0) - 0.5
        quant = [
            " * Fixed point uint16-q16: x and y are uint16_t (e.g. DAC codes, unsigned 16-bit positions);",
            " *   q_i = A_i * 2^16 rounded (largest remainder), sum q_i = 2^16 exactly; accumulator uint32_t",
            " *   (max 65535 * 65536 < 2^32), y = (sum q_i x + 2^15) >> 16 <= 65535. No negative amplitudes.",
            f" *   Quantization: |y - y_exact| <= 0.5 LSB + max|x| * {bound:.3e}.",
        ]
    elif fmt.name == "double":
        quant = [
            " * Numeric format double. Bit-identical to sloshshaper.shapers.StreamingShaper when compiled",
            " *   without floating-point contraction (-ffp-contract=off; GCC -std=c99 implies it).",
        ]
    else:
        quant = [
            " * Numeric format float (IEEE binary32, FLT_EVAL_METHOD 0); amplitudes rounded to float.",
        ]

    header = "\n".join([
        f"/* {header_name} -- input shaper for a motion controller, generated by sloshshaper {__version__}.",
        " *",
        f" * {_design_line(loaded, shaper)}.",
        " * Filter: y[n] = sum_i A_i * x[n - d_i] (FIR, unity gain: sum A_i = 1), added in order i.",
        f" * Sample rate: {fs:.17g} Hz -- call {pre}_step() exactly once per sample period.",
        " * Rounding: impulse times moved to the sample grid, d_i = round(t_i * fs) (half to even):",
        *lines_rounding,
        f" *   max |time error| = {rounding.max_abs_time_error_s:.3e} s (<= 1/(2 fs));"
        f" the shaper delays a move by {n_buf - 1} samples = {rounding.delay_s:.9g} s.",
        *resid,
        " * Units: the filter is linear and unit-free; x and y share the caller's unit (m, mm, counts).",
        *quant,
        f" * Memory: {n_buf} samples of history in {pre}_state_t, owned by the caller. No heap, no libc.",
        " * Usage:",
        f" *   static {pre}_state_t sh;",
        f" *   {pre}_init(&sh, current_position);          at start-up, re-homing, re-enable",
        f" *   every period: cmd = {pre}_step(&sh, planned_setpoint);",
        " */",
        f"#ifndef {up}_H",
        f"#define {up}_H",
        "",
        "#include <stddef.h>",
        "#include <stdint.h>",
        "",
        "#ifdef __cplusplus",
        'extern "C" {',
        "#endif",
        "",
        f"#define {up}_SAMPLE_RATE_HZ {_c_real(fs, False)}",
        f"#define {up}_SAMPLE_PERIOD_S (1.0 / {up}_SAMPLE_RATE_HZ)",
        f"#define {up}_N_IMPULSES {n_imp}u",
        f"#define {up}_BUFFER_LEN {n_buf}u /* largest delay + 1, samples */",
        f"#define {up}_DELAY_SAMPLES {n_buf - 1}u /* time the shaper adds to a move, samples */",
        *([f"#define {up}_FRAC_BITS {fmt.frac_bits}"] if fmt.is_fixed else []),
        "",
        f"typedef {ctype} {pre}_sample_t; /* setpoint sample, caller's unit */",
        f"typedef {coef_t} {pre}_coef_t; /* impulse amplitude"
        + (f", Q{fmt.frac_bits}" if fmt.is_fixed else "") + " */",
        "",
        "typedef struct {",
        f"    {pre}_sample_t history[{up}_BUFFER_LEN]; /* ring buffer of past setpoints */",
        "    uint32_t head; /* index of the newest sample */",
        f"}} {pre}_state_t;",
        "",
        f"extern const {pre}_coef_t {pre}_amplitudes[{up}_N_IMPULSES];",
        f"extern const uint32_t {pre}_delays[{up}_N_IMPULSES]; /* samples */",
        "",
        "/* Reset: the axis has rested at `initial` forever (fills the history). */",
        f"void {pre}_init({pre}_state_t *s, {pre}_sample_t initial);",
        "",
        "/* Push one setpoint sample, return the shaped setpoint for this period. */",
        f"{pre}_sample_t {pre}_step({pre}_state_t *s, {pre}_sample_t setpoint);",
        "",
        "/* Shape a block: out[k] = step(in[k]); in and out may be the same array. */",
        f"void {pre}_process({pre}_state_t *s, const {pre}_sample_t *in, {pre}_sample_t *out, size_t n);",
        "",
        "#ifdef __cplusplus",
        "}",
        "#endif",
        "",
        f"#endif /* {up}_H */",
        "",
    ])

    if fmt.name == "int32-q30":
        finish = [
            f"    acc += (int64_t)1 << ({up}_FRAC_BITS - 1); /* round half up */",
            "    /* floor division by 2^FRAC_BITS without right-shifting a negative number */",
            f"    if (acc >= 0) q = acc / ((int64_t)1 << {up}_FRAC_BITS);",
            f"    else q = -((-acc + ((int64_t)1 << {up}_FRAC_BITS) - 1) / ((int64_t)1 << {up}_FRAC_BITS));",
            "    if (q > INT32_MAX) q = INT32_MAX; /* saturate: negative amplitudes can overshoot */",
            "    if (q < INT32_MIN) q = INT32_MIN;",
            "    return (int32_t)q;",
        ]
        decl = ["    int64_t acc = 0;", "    int64_t q;"]
        term = "        acc += (int64_t){pre}_amplitudes[i] * (int64_t)s->history[j];"
    elif fmt.name == "uint16-q16":
        finish = [f"    return (uint16_t)((acc + (1u << ({up}_FRAC_BITS - 1))) >> {up}_FRAC_BITS);"]
        decl = ["    uint32_t acc = 0u;"]
        term = "        acc += {pre}_amplitudes[i] * (uint32_t)s->history[j];"
    else:
        zero = "0.0f" if fmt.name == "float" else "0.0"
        finish = ["    return acc;"]
        decl = [f"    {acc_t} acc = {zero};"]
        term = "        acc += {pre}_amplitudes[i] * s->history[j];"

    source = "\n".join([
        f"/* {source_name} -- streaming input shaper by sloshshaper {__version__}; see {header_name}.",
        f" * {_design_line(loaded, shaper)}; fs = {fs:.17g} Hz; format {fmt.name}.",
        " */",
        f'#include "{header_name}"',
        "",
        f"const {pre}_coef_t {pre}_amplitudes[{up}_N_IMPULSES] = {{{', '.join(coef_txt)}}};",
        f"const uint32_t {pre}_delays[{up}_N_IMPULSES] = "
        f"{{{', '.join(f'{int(d)}u' for d in rounding.delays_samples)}}};",
        "",
        f"void {pre}_init({pre}_state_t *s, {pre}_sample_t initial)",
        "{",
        "    uint32_t k;",
        f"    for (k = 0u; k < {up}_BUFFER_LEN; ++k) {{",
        "        s->history[k] = initial;",
        "    }",
        "    s->head = 0u;",
        "}",
        "",
        f"{pre}_sample_t {pre}_step({pre}_state_t *s, {pre}_sample_t setpoint)",
        "{",
        "    uint32_t i;",
        "    uint32_t head = s->head + 1u;",
        *decl,
        f"    if (head == {up}_BUFFER_LEN) {{",
        "        head = 0u;",
        "    }",
        "    s->history[head] = setpoint;",
        "    s->head = head;",
        f"    for (i = 0u; i < {up}_N_IMPULSES; ++i) {{",
        f"        uint32_t j = (head >= {pre}_delays[i]) ? head - {pre}_delays[i]",
        f"                                             : head + {up}_BUFFER_LEN - {pre}_delays[i];",
        term.format(pre=pre),
        "    }",
        *finish,
        "}",
        "",
        f"void {pre}_process({pre}_state_t *s, const {pre}_sample_t *in, {pre}_sample_t *out, size_t n)",
        "{",
        "    size_t k;",
        "    for (k = 0u; k < n; ++k) {",
        f"        out[k] = {pre}_step(s, in[k]);",
        "    }",
        "}",
        "",
    ])
    return header, source


# ----------------------------------------------------------------------------- ST
def _st_real(x: float, single: bool) -> str:
    """An IEC 61131-3 real literal (always with a decimal point) that reads back as ``x``."""
    v = float(np.float32(x)) if single else float(x)
    s = repr(v)
    if "e" in s or "E" in s:
        mant, exp = s.lower().split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}E{int(exp)}"
    return s if "." in s else s + ".0"


def export_st(
    shaper: Shaper,
    sample_rate_hz: float,
    *,
    name: str | None = None,
    numeric: str = "double",
    loaded: ShaperFile | None = None,
) -> str:
    """Render an IEC 61131-3 Structured Text FUNCTION_BLOCK of the streaming shaper.

    ``numeric`` is ``"double"`` (LREAL) or ``"float"`` (REAL). The block is called once
    per task cycle at ``sample_rate_hz``; see the module docstring for its interface.

    Raises
    ------
    SloshshaperError
        Sample rate too low for the shaper, a fixed-point format, a bad name.
    """
    fmt = _numeric(numeric)
    if fmt.st_type is None:
        raise SloshshaperError(
            f"numeric={fmt.name!r} is not available for Structured Text; use double (LREAL) or float (REAL)"
        )
    pre = _check_prefix(name or default_prefix((loaded.name if loaded else "") or shaper.name))
    fb = f"FB_{pre}"
    rounding = _rounding_for(shaper, sample_rate_hz, loaded)
    fs = rounding.sample_rate_hz
    n_imp, n_buf = rounding.amplitudes.size, rounding.buffer_len
    real = fmt.st_type
    single = fmt.name == "float"
    amps = ", ".join(_st_real(a, single) for a in rounding.amplitudes)
    delays = ", ".join(str(int(d)) for d in rounding.delays_samples)
    table = _table_comment(rounding, None, "    ")
    lines = [
        f"(* {fb} -- streaming input shaper, generated by sloshshaper {__version__}.",
        f"   {_design_line(loaded, shaper)}.",
        "   Filter: rShaped[n] = sum_i aAmplitude[i] * rSetpoint[n - aDelay[i]] (sum of amplitudes = 1).",
        f"   Call once per task cycle; the cycle time must be 1/{fs:.17g} s ({1.0 / fs:.9g} s).",
        "   Rounding: impulse times moved to the sample grid, d_i = round(t_i * fs) (half to even):",
        *table,
        f"   max |time error| = {rounding.max_abs_time_error_s:.3e} s; the shaper delays a move by "
        f"{n_buf - 1} cycles = {rounding.delay_s:.9g} s.",
        *_residual_lines(rounding, "   "),
        "   Units: linear and unit-free; rSetpoint, rInitial and rShaped share the caller's unit (e.g. m).",
        "   bReset = TRUE fills the history with rInitial (start-up, homing, re-enable) before this",
        "   cycle's sample; the first call without bReset starts at rest at rSetpoint, so it never jumps.",
        f"   Numeric format {fmt.name} ({real}). *)",
        f"FUNCTION_BLOCK {fb}",
        "VAR_INPUT",
        f"    rSetpoint : {real};  (* planned setpoint this cycle *)",
        "    bReset : BOOL;  (* TRUE: the axis has rested at rInitial *)",
        f"    rInitial : {real};  (* position used by bReset *)",
        "END_VAR",
        "VAR_OUTPUT",
        f"    rShaped : {real};  (* shaped setpoint to send to the position controller *)",
        "END_VAR",
        "VAR CONSTANT",
        f"    SAMPLE_RATE_HZ : LREAL := {_st_real(fs, False)};",
        f"    N_IMPULSES : DINT := {n_imp};",
        f"    BUFFER_LEN : DINT := {n_buf};",
        f"    aAmplitude : ARRAY[0..{n_imp - 1}] OF {real} := [{amps}];",
        f"    aDelay : ARRAY[0..{n_imp - 1}] OF DINT := [{delays}];  (* samples *)",
        "END_VAR",
        "VAR",
        f"    aHistory : ARRAY[0..{n_buf - 1}] OF {real};  (* ring buffer of past setpoints *)",
        "    iHead : DINT := 0;  (* index of the newest sample *)",
        "    bInitialised : BOOL := FALSE;",
        f"    rFill : {real};",
        f"    rAcc : {real};",
        "    i : DINT;",
        "    j : DINT;",
        "END_VAR",
        "",
        "IF bReset OR NOT bInitialised THEN",
        "    IF bReset THEN",
        "        rFill := rInitial;",
        "    ELSE",
        "        rFill := rSetpoint;",
        "    END_IF;",
        "    FOR i := 0 TO BUFFER_LEN - 1 DO",
        "        aHistory[i] := rFill;",
        "    END_FOR;",
        "    iHead := 0;",
        "    bInitialised := TRUE;",
        "END_IF;",
        "",
        "iHead := iHead + 1;",
        "IF iHead >= BUFFER_LEN THEN",
        "    iHead := 0;",
        "END_IF;",
        "aHistory[iHead] := rSetpoint;",
        "rAcc := 0.0;",
        "FOR i := 0 TO N_IMPULSES - 1 DO",
        "    j := iHead - aDelay[i];",
        "    IF j < 0 THEN",
        "        j := j + BUFFER_LEN;",
        "    END_IF;",
        "    rAcc := rAcc + aAmplitude[i] * aHistory[j];",
        "END_FOR;",
        "rShaped := rAcc;",
        "",
        "END_FUNCTION_BLOCK",
        "",
    ]
    return "\n".join(lines)
