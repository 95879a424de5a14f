"""Exports of a shaper for the machines that run it: JSON, CSV, C99 and IEC 61131-3 ST.

This module gathers them; each lives in its own module: :mod:`.export_tables` (JSON, CSV),
:mod:`.export_c`, :mod:`.export_st`, and :mod:`.export_common` (limits, shaper file,
quantization, the bit-exact reference model).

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

from sloshshaper.io.export_c import export_c
from sloshshaper.io.export_common import (
    FORMATS,
    MAX_BUFFER_SAMPLES,
    NUMERIC_FORMATS,
    ExportReference,
    NumericFormat,
    ShaperFile,
    check_buffer,
    default_prefix,
    load_shaper_file,
    quantize_amplitudes,
)
from sloshshaper.io.export_st import export_st
from sloshshaper.io.export_tables import export_csv_impulses, export_csv_profile, export_json

__all__ = [
    "FORMATS",
    "MAX_BUFFER_SAMPLES",
    "NUMERIC_FORMATS",
    "ExportReference",
    "NumericFormat",
    "ShaperFile",
    "check_buffer",
    "default_prefix",
    "export_c",
    "export_csv_impulses",
    "export_csv_profile",
    "export_json",
    "export_st",
    "load_shaper_file",
    "quantize_amplitudes",
]
