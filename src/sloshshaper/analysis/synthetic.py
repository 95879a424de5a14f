"""Synthetic runs: a rig's move as its encoders would record it (tests, benchmarks, examples)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import check_positive
from sloshshaper.io.runs import Calibration, Run

if TYPE_CHECKING:
    from sloshshaper.rig import Rig
    from sloshshaper.shapers import Shaper

__all__ = ["synthetic_run"]


def synthetic_run(
    rig: Rig,
    *,
    shaper: Shaper | None = None,
    distance_m: float | None = None,
    fill_m: float | None = None,
    freq_scale: float = 1.0,
    duration_s: float = 6.0,
    sample_period_s: float = 0.002,
    noise_counts: float = 0.5,
    calibration: Calibration | None = None,
    seed: int = 0,
    source: str = "",
    voltage_v: np.ndarray | None = None,
) -> Run:
    """A run as the rig's encoders would record it: simulated, noisy, quantized to counts.

    The closed-loop model of ``rig`` (with ``freq_scale`` on its slosh frequencies, on
    top of ``rig.liquid.frequency_scale``) is simulated on the grid ``sample_period_s``,
    Gaussian noise of ``noise_counts`` counts (standard deviation) is added, and both
    channels are rounded to whole encoder counts with ``calibration`` (default thesis
    appendix A: cart 0.00454 cm/count, water level 0.0087 cm/count). ``fill_m = 0``
    gives a motor-only run (the level reads 0).
    ``voltage_v`` (samples on the ``sample_period_s`` grid) makes it an open-loop run: the
    voltage is applied with no controller, as in a breakaway test, and recorded.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> r = synthetic_run(preset("thesis-lab"), duration_s=3.0, seed=1)
    >>> bool(abs(r.x_m[-1] - 0.6) < 0.01)
    True
    """
    from sloshshaper.analysis.compare import without_liquid
    from sloshshaper.simulate import simulate, simulate_voltage

    cal = Calibration() if calibration is None else calibration
    if shaper is None and voltage_v is None:
        from sloshshaper.shapers import Shaper

        shaper = Shaper([1.0], [0.0], name="unshaped")
    r = rig if distance_m is None else rig.with_command(distance_m=distance_m)
    dry = fill_m is not None and fill_m == 0.0
    if dry:
        r = without_liquid(r)
    elif fill_m is not None:
        r = r.with_fill(fill_m)
    if freq_scale != 1.0:
        fs = check_positive("freq_scale", freq_scale)
        r = r.with_liquid(frequency_scale=r.liquid.frequency_scale * fs)
    if voltage_v is not None:
        res = simulate_voltage(r, np.asarray(voltage_v, dtype=float), duration_s=duration_s,
                               dt_s=sample_period_s)
    else:
        res = simulate(r, shaper, duration_s=duration_s, dt_s=sample_period_s)
    rng = np.random.default_rng(seed)
    xc = np.rint(np.asarray(res.x_m) / cal.cart_m_per_count + rng.normal(0, noise_counts, res.t_s.size))
    lv = np.zeros(res.t_s.size) if dry else np.asarray(res.wall_elevation_m)
    lc = np.rint(lv / cal.level_m_per_count + rng.normal(0, noise_counts, res.t_s.size))
    return Run(
        t_s=np.asarray(res.t_s), x_m=xc * cal.cart_m_per_count, level_m=lc * cal.level_m_per_count,
        x_cmd_m=None if res.x_cmd_m is None else np.asarray(res.x_cmd_m), shaper=shaper,
        voltage_v=None if voltage_v is None else np.asarray(res.voltage_v),
        distance_m=None if voltage_v is not None else r.command.distance_m,
        fill_m=0.0 if dry else r.tank.fill_m, source=source,
        notes=(f"synthetic: simulated, noise {noise_counts:g} counts rms, quantized to counts",),
    )
