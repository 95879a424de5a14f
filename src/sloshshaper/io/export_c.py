"""C99 export of the streaming shaper: a self-contained header and source (see :mod:`.export`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper import __version__
from sloshshaper._errors import SloshshaperError
from sloshshaper.io.export_common import (
    ExportReference,
    NumericFormat,
    ShaperFile,
    check_prefix,
    default_prefix,
    design_line,
    numeric_format,
    residual_lines,
    rounding_for,
    table_comment,
)
from sloshshaper.io.export_text import comment_text
from sloshshaper.shapers.shaper import Shaper
from sloshshaper.shapers.streaming import GridRounding

__all__ = ["export_c"]


def _c_real(x: float, single: bool) -> str:
    if single:
        s = repr(float(np.float32(x)))  # shortest double repr of the float32 value: parses back to it
        s = s if ("." in s or "e" in s or "inf" in s) else s + ".0"
        return s + "f"
    s = repr(float(x))
    return s if ("." in s or "e" in s) else s + ".0"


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
    fmt = numeric_format(numeric)
    pre = check_prefix(prefix or default_prefix((loaded.name if loaded else "") or shaper.name))
    rounding = rounding_for(shaper, sample_rate_hz, loaded)
    header_name = _check_file_name("header", header_name or f"{pre}.h")
    source_name = _check_file_name("source", source_name or f"{pre}.c")
    ref = ExportReference(rounding, fmt.name)  # validates the quantization
    coef_txt = _coefficients(fmt, rounding, ref)
    names = _Names(pre, header_name, source_name)
    design = design_line(loaded, shaper)
    return _header(fmt, names, rounding, ref, design), _source(fmt, names, rounding, coef_txt, design)


def _check_file_name(kind: str, name: str) -> str:
    """``name`` if the source can ``#include "name"`` (no quote, backslash or control character)."""
    if not name or any(ch in '"\\' or not ch.isprintable() for ch in name):
        raise SloshshaperError(
            f"C {kind} file name {name!r} cannot be written in #include \"...\": "
            "use a name without quotes, backslashes or control characters"
        )
    return name


@dataclass(frozen=True)
class _Names:
    """Symbol prefix and file names of one C export."""

    pre: str
    header_name: str
    source_name: str

    @property
    def up(self) -> str:
        return self.pre.upper()


def _coefficients(fmt: NumericFormat, rounding: GridRounding, ref: ExportReference) -> list[str]:
    """C literals of the amplitudes; refuses what the int32-q30 accumulator cannot hold."""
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
    return coef_txt


def _quantization_comment(fmt: NumericFormat, ref: ExportReference) -> list[str]:
    """Header comment lines on the numeric format and its quantization bound."""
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

    return quant


def _header(
    fmt: NumericFormat, names: _Names, rounding: GridRounding, ref: ExportReference, design: str
) -> str:
    """The C99 header: comment block, macros, types, state struct and prototypes."""
    pre, up, header_name = names.pre, names.up, names.header_name
    fs = rounding.sample_rate_hz
    n_imp = rounding.amplitudes.size
    n_buf = rounding.buffer_len
    ctype, coef_t = fmt.c_sample, fmt.c_coef
    lines_rounding = table_comment(rounding, [str(q) for q in ref.coefs] if fmt.is_fixed else None, " * ")
    resid = residual_lines(rounding, " * ")
    quant = _quantization_comment(fmt, ref)
    header = "\n".join([
        f"/* {comment_text(header_name)} -- input shaper for a motion controller, "
        f"generated by sloshshaper {__version__}.",
        " *",
        f" * {design}.",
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
    return header


def _step_lines(fmt: NumericFormat, up: str) -> tuple[list[str], str, list[str]]:
    """Declarations, the accumulate line (``{pre}`` placeholder) and the return of ``PREFIX_step``."""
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
        decl = [f"    {fmt.c_acc} acc = {zero};"]
        term = "        acc += {pre}_amplitudes[i] * s->history[j];"
    return decl, term, finish


def _source(
    fmt: NumericFormat, names: _Names, rounding: GridRounding, coef_txt: list[str], design: str
) -> str:
    """The C99 source: the impulse tables and ``PREFIX_init`` / ``PREFIX_step`` / ``PREFIX_process``."""
    pre, up, header_name, source_name = names.pre, names.up, names.header_name, names.source_name
    fs = rounding.sample_rate_hz
    decl, term, finish = _step_lines(fmt, up)
    source = "\n".join([
        f"/* {comment_text(source_name)} -- streaming input shaper by sloshshaper {__version__}; "
        f"see {comment_text(header_name)}.",
        f" * {design}; fs = {fs:.17g} Hz; format {fmt.name}.",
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
    return source
