"""The design mode a shaper may be built for: frequency and damping ratio ranges.

Kept apart from :mod:`.residual` so that the family registry (:mod:`.families`) needs
nothing but the :class:`~sloshshaper.shapers.shaper.Shaper` value object and these checks.
"""

from __future__ import annotations

from sloshshaper._errors import SloshshaperError, check_in_range, check_positive

__all__ = ["DESIGN_FREQ_RANGE_HZ", "DESIGN_ZETA_MAX", "check_design_mode"]


#: Design frequencies accepted for shaper design, Hz. Liquid slosh and cart modes lie far
#: inside (thesis rig: 0.5-10 Hz); outside, impulse times become absurd (1e-3 Hz: a ZV of
#: 500 s; below, years) or shorter than any command resolution (1e4 Hz: 50 µs), and the
#: vector sum over ω·t overflows to inf/NaN for f near the float limit.
DESIGN_FREQ_RANGE_HZ = (1e-3, 1e4)
#: Largest design damping ratio: as ζ → 1 the damped period 1/(f√(1−ζ²)) diverges
#: (ζ = 0.999999999 put a ZV impulse 11 000 s after the first at 1 Hz); 0.99 keeps it
#: within ~7 undamped periods, far above slosh damping (thesis: ζ ≈ 0.01-0.05).
DESIGN_ZETA_MAX = 0.99


def check_design_mode(
    freq_hz: float, zeta: float, *, freq_name: str = "freq_hz", zeta_name: str = "zeta"
) -> tuple[float, float]:
    """Return (f, ζ) of a shaper design mode, or raise naming the accepted ranges.

    f in :data:`DESIGN_FREQ_RANGE_HZ` (Hz), ζ in [0, :data:`DESIGN_ZETA_MAX`].

    Examples
    --------
    >>> check_design_mode(2.5, 0.02)
    (2.5, 0.02)
    """
    check_positive(freq_name, freq_hz, "Hz")  # physical: f > 0, ζ in [0, 1) ...
    z = check_in_range(zeta_name, zeta, 0.0, 1.0, hi_open=True)
    f = check_in_range(freq_name, freq_hz, *DESIGN_FREQ_RANGE_HZ, unit="Hz")  # ... then the design range
    if z > DESIGN_ZETA_MAX:
        raise SloshshaperError(
            f"{zeta_name} must be in [0, {DESIGN_ZETA_MAX:g}] for shaper design (the damped period diverges "
            f"as zeta -> 1), got {z:.12g}"
        )
    return f, z
