"""Closed-form and constraint-defined shaper families, and the :data:`SHAPERS` registry.

Every family is a small pure function ``(freq_hz, zeta, ...) -> Shaper``; ``freq_hz`` is
the *undamped* natural frequency f of the mode and ``zeta`` its damping ratio, so the
damped period is ``T_d = 1 / (f √(1 − ζ²))`` and ``K = exp(−ζπ/√(1 − ζ²))``.

=============  ===========================================================  ==========
name           definition                                                    duration
=============  ===========================================================  ==========
``zv``         V = 0 at (f, ζ)                                               T_d/2
``zvd``        V = 0 and ∂V/∂ω = 0                                           T_d
``zvdd``       V = 0, first and second derivatives 0                         1.5 T_d
``zvd<n>``     ZV-Dⁿ: binomial amplitudes C(n+1, i) Kⁱ, times i T_d/2        (n+1) T_d/2
``mzv``        three impulses at 0, 0.375, 0.75 T_d (printer firmware)       0.75 T_d
``ei``         V = V_tol and ∂V/∂ω = 0 at f, V = 0 at one f either side        ≈ T_d
``2hump_ei``   V = 0 at f and one f either side, two humps of height V_tol   ≈ 1.5 T_d
``3hump_ei``   hump V_tol at f, two more humps V_tol, four zeros between     ≈ 2 T_d
``um_zv``      amplitudes [1, −1, 1] (unity magnitude), V = 0 at (f, ζ)        ≈ T/3
=============  ===========================================================  ==========

ZV, ZVD, ZV-Dⁿ and MZV are closed forms. The extra-insensitive (EI) families have
closed forms only for ζ = 0 (Singhose et al. 1994, 1997); for ζ > 0 Singhose et al.
fitted polynomials to numerical solutions (the fits Klipper's ``shaper_defs.py``
ships). Here the defining equations themselves are solved with
:func:`scipy.optimize.root` (MINPACK hybrd), by continuation in ζ from the undamped
closed form, in units where ω = 1 (so one solve serves every frequency and is cached).
The residuals of every equation are checked to 1e-10 before a shaper is returned.
Against the published fits (tests pin them): two-hump EI agrees to ~1e-3 in amplitudes
and times; EI amplitudes agree to ~5e-4, the fits' times correspond to the variant
``ei(..., fixed_duration=True)`` (see :func:`ei`); the three-hump fit is the roughest
(its own zeros only reach V ≈ 0.3-1 %), amplitudes agree to ~1e-3. The families exist
up to a damping that falls as V_tol grows (V_tol = 5 %: EI ζ ≈ 0.6, two-hump ≈ 0.4,
three-hump ≈ 0.26); beyond it an outer zero leaves the band and a clear error is raised.
UM-ZV is solved the same way (amplitudes fixed at [1, −1, 1], times from V = 0).

References
----------
.. [1] N. C. Singer and W. P. Seering, "Preshaping command inputs to reduce system
   vibration", J. Dyn. Sys., Meas., Control 112(1), 76-82, 1990.  (ZV, ZVD, ZVDD)
.. [2] W. Singhose, W. Seering and N. Singer, "Residual vibration reduction using vector
   diagrams to generate shaped inputs", J. Mech. Design 116(2), 654-659, 1994.  (EI)
.. [3] W. Singhose, L. Porter, T. Tuttle and N. Singer, "Vibration reduction using
   multi-hump input shapers", J. Dyn. Sys., Meas., Control 119(2), 320-326, 1997.
   (two- and three-hump EI)
.. [4] W. Singhose, N. Singer and W. Seering, "Time-optimal negative input shapers",
   J. Dyn. Sys., Meas., Control 119(2), 198-205, 1997.  (UM-ZV)
.. [5] D. Butyugin, Klipper ``klippy/extras/shaper_defs.py`` (GPLv3), 2020-2024. (MZV form)
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.shapers.design_mode import check_design_mode
from sloshshaper.shapers.shaper import NEGATIVE_FAMILIES, Shaper
from sloshshaper.shapers.solved import (
    DEFAULT_VTOL,
    ei,
    ei2hump,
    ei3hump,
    ei_critical_frequencies,
    um_zv,
)

__all__ = [
    "SHAPERS",
    "STYLES",
    "LineStyle",
    "ShaperFamily",
    "ei",
    "ei2hump",
    "ei3hump",
    "ei_critical_frequencies",
    "get_family",
    "make_shaper",
    "mzv",
    "style_of",
    "um_zv",
    "zv",
    "zv_dn",
    "zvd",
    "zvdd",
    "zvddd",
]

def _check(freq_hz: float, zeta: float) -> tuple[float, float]:
    """f in DESIGN_FREQ_RANGE_HZ = [1e-3, 1e4] Hz, ζ in [0, 0.99] (see :mod:`.design_mode`)."""
    return check_design_mode(freq_hz, zeta)


def _damped(freq_hz: float, zeta: float) -> tuple[float, float]:
    """(T_d, K): damped period, s, and the per-half-period decay K = exp(−ζπ/√(1−ζ²))."""
    beta = math.sqrt(1.0 - zeta * zeta)
    return 1.0 / (freq_hz * beta), math.exp(-zeta * math.pi / beta)


def _normalized(amps: np.ndarray | list[float]) -> np.ndarray:
    a = np.asarray(amps, dtype=np.float64)
    return a / a.sum()


# --------------------------------------------------------------------------- ZV-Dⁿ
def zv_dn(freq_hz: float, zeta: float, n: int) -> Shaper:
    """ZV-Dⁿ shaper: V and its first ``n`` frequency derivatives vanish at (f, ζ).

    ``A_i ∝ C(n+1, i) Kⁱ``, ``t_i = i T_d / 2``, i = 0 … n+1 (Singer & Seering 1990;
    Singhose 2009 eq. 9): the (n+1)-fold convolution of ZV with itself, so ``V = V_ZV^{n+1}``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    n : int
        Number of vanishing derivatives, 0 … 20 (0 is ZV, 1 ZVD).

    Returns
    -------
    Shaper
        n + 2 impulses over (n + 1)·T_d/2, named ``zv``, ``zvd``, ``zvdd``, ``zvddd`` or ``zvd<n>``.

    Raises
    ------
    SloshshaperError
        If ``freq_hz`` or ``zeta`` is outside its range, or ``n`` is not an integer in [0, 20].

    Examples
    --------
    >>> s = zv_dn(1.0, 0.0, 2)
    >>> s.amplitudes.tolist(), s.times_s.tolist()
    ([0.125, 0.375, 0.375, 0.125], [0.0, 0.5, 1.0, 1.5])
    """
    f, z = _check(freq_hz, zeta)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 0 <= n <= 20:
        raise SloshshaperError(f"ZV-Dⁿ derivative order n must be an integer in [0, 20], got {n!r}")
    td, k = _damped(f, z)
    i = np.arange(n + 2)
    amps = np.array([math.comb(n + 1, int(j)) for j in i], dtype=np.float64) * k**i
    name = "zv" + "d" * n if n <= 3 else f"zvd{n}"
    return Shaper(_normalized(amps), i * td / 2.0, name=name)


def zv(freq_hz: float, zeta: float) -> Shaper:
    """Zero-vibration shaper (thesis eq. 1-9, 1-10; Singer & Seering 1990).

    ``A = [1, K] / (1 + K)``, ``t = [0, T_d/2]``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        Amplitudes summing to 1, first impulse at t = 0.

    Examples
    --------
    >>> zv(1.0, 0.0).amplitudes.tolist()
    [0.5, 0.5]
    """
    return zv_dn(freq_hz, zeta, 0)


def zvd(freq_hz: float, zeta: float) -> Shaper:
    """Zero-vibration-derivative shaper (Singer & Seering 1990): ``A ∝ [1, 2K, K²]``, ``t = [0, T_d/2, T_d]``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        Amplitudes summing to 1, first impulse at t = 0.

    Examples
    --------
    >>> zvd(1.0, 0.0).amplitudes.tolist()
    [0.25, 0.5, 0.25]
    """
    return zv_dn(freq_hz, zeta, 1)


def zvdd(freq_hz: float, zeta: float) -> Shaper:
    """ZVDD (Singer & Seering 1990): ``A ∝ [1, 3K, 3K², K³]``, ``t = [0, ½, 1, 3/2]·T_d``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        Amplitudes summing to 1, first impulse at t = 0.

    Examples
    --------
    >>> zvdd(2.0, 0.0).times_s.tolist()
    [0.0, 0.25, 0.5, 0.75]
    """
    return zv_dn(freq_hz, zeta, 2)


def zvddd(freq_hz: float, zeta: float) -> Shaper:
    """ZVDDD = ZV-D³: ``A ∝ [1, 4K, 6K², 4K³, K⁴]``, ``t = i·T_d/2``.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        Amplitudes summing to 1, first impulse at t = 0.

    Examples
    --------
    >>> (zvddd(1.0, 0.0).amplitudes * 16).tolist()
    [1.0, 4.0, 6.0, 4.0, 1.0]
    """
    return zv_dn(freq_hz, zeta, 3)


# --------------------------------------------------------------------------- MZV
def mzv(freq_hz: float, zeta: float) -> Shaper:
    """Modified-ZV shaper in the three-impulse form common in printer firmware (Klipper).

    ``t = [0, 0.375, 0.75]·T_d``, ``A ∝ [1 − 1/√2, (√2 − 1)K′, (1 − 1/√2)K′²]`` with
    ``K′ = exp(−0.75ζπ/√(1 − ζ²))``. V(f, ζ) = 0 exactly at the design point (tested) and
    has a second near-zero at ≈ 5/3 f (3e-4 undamped): at 0.75 T_d it is shorter than ZVD
    (T_d) with a wider notch than ZV.

    Parameters
    ----------
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].

    Returns
    -------
    Shaper
        Amplitudes summing to 1, first impulse at t = 0.

    Examples
    --------
    >>> mzv(1.0, 0.0).amplitudes.round(6).tolist()
    [0.292893, 0.414214, 0.292893]
    """
    f, z = _check(freq_hz, zeta)
    td, _ = _damped(f, z)
    kp = math.exp(-0.75 * z * math.pi / math.sqrt(1.0 - z * z))
    r = 1.0 - 1.0 / math.sqrt(2.0)
    amps = [r, (math.sqrt(2.0) - 1.0) * kp, r * kp * kp]
    return Shaper(_normalized(amps), np.array([0.0, 0.375, 0.75]) * td, name="mzv")


# --------------------------------------------------------------------------- registry
@dataclass(frozen=True)
class LineStyle:
    """How every figure of the project draws one shaper kind.

    Parameters
    ----------
    color : str
        Matplotlib colour.
    linestyle : str
        Matplotlib line style of the kind's own curves (closed-form variants of a
        designed kind are drawn dashed by the plotting package).
    """

    color: str
    linestyle: str = "-"

    def __post_init__(self) -> None:
        if not self.color or not isinstance(self.color, str):
            raise SloshshaperError(f"a line style needs a colour name, got {self.color!r}")


@dataclass(frozen=True)
class ShaperFamily:
    """One registry entry: how to build a family, what to say about it, how to draw it.

    Parameters
    ----------
    name : str
        Registry key (``"zv"``, ``"2hump_ei"``...).
    build : callable
        ``build(freq_hz, zeta)`` -> `Shaper`, or ``build(freq_hz, zeta, vtol)`` when ``uses_vtol``.
    summary : str
        One line for listings (``sloshshaper shaper --list``).
    uses_vtol : bool
        Whether the family takes a vibration tolerance (the EI families).
    negative : bool
        Whether its amplitudes may be negative; must agree with ``shaper.NEGATIVE_FAMILIES``.
    style : LineStyle
        How figures draw the family (the project's one colour table, :data:`STYLES`).

    Raises
    ------
    SloshshaperError
        If ``negative`` disagrees with ``NEGATIVE_FAMILIES``; calling the entry with a ``vtol``
        for a family that takes none also raises it.
    """

    name: str
    build: Callable[..., Shaper]
    summary: str
    uses_vtol: bool = False
    negative: bool = False
    style: LineStyle = LineStyle("tab:brown")

    def __post_init__(self) -> None:
        if self.negative != (self.name in NEGATIVE_FAMILIES):
            raise SloshshaperError(
                f"family {self.name!r}: negative={self.negative} disagrees with "
                f"shaper.NEGATIVE_FAMILIES {sorted(NEGATIVE_FAMILIES)}"
            )

    def __call__(self, freq_hz: float, zeta: float, vtol: float | None = None) -> Shaper:
        if self.uses_vtol:
            return self.build(freq_hz, zeta, DEFAULT_VTOL if vtol is None else vtol)
        if vtol is not None:
            raise SloshshaperError(
                f"vtol applies only to the EI families "
                f"({', '.join(n for n, f in SHAPERS.items() if f.uses_vtol)}), not to {self.name!r}"
            )
        return self.build(freq_hz, zeta)


SHAPERS: Mapping[str, ShaperFamily] = MappingProxyType({
    f.name: f
    for f in (
        ShaperFamily(
            "zv", zv, "zero vibration, 2 impulses, T_d/2 (Singer & Seering 1990)", style=LineStyle("tab:blue")
        ),
        ShaperFamily(
            "zvd",
            zvd,
            "zero vibration + zero slope, 3 impulses, T_d (Singer & Seering 1990)",
            style=LineStyle("tab:orange"),
        ),
        ShaperFamily(
            "zvdd",
            zvdd,
            "ZV + two zero derivatives, 4 impulses, 1.5 T_d (Singer & Seering 1990)",
            style=LineStyle("tab:purple"),
        ),
        ShaperFamily(
            "zvddd",
            zvddd,
            "ZV-D^3, 5 impulses, 2 T_d; any order as zvd<n>, e.g. zvd4",
            style=LineStyle("tab:brown"),
        ),
        ShaperFamily(
            "mzv",
            mzv,
            "modified ZV, 3 impulses at 0, 0.375, 0.75 T_d (Klipper firmware form)",
            style=LineStyle("tab:olive"),
        ),
        ShaperFamily(
            "ei",
            ei,
            "extra-insensitive, V = vtol at f, zeros either side, ~T_d (Singhose et al. 1994)",
            True,
            style=LineStyle("tab:red"),
        ),
        ShaperFamily(
            "2hump_ei",
            ei2hump,
            "two-hump EI, 4 impulses, ~1.5 T_d (Singhose et al. 1997)",
            True,
            style=LineStyle("tab:pink"),
        ),
        ShaperFamily(
            "3hump_ei",
            ei3hump,
            "three-hump EI, 5 impulses, ~2 T_d (Singhose et al. 1997)",
            True,
            style=LineStyle("tab:cyan"),
        ),
        ShaperFamily(
            "um_zv",
            um_zv,
            "unity-magnitude negative ZV [1, -1, 1], ~T/3 (Singhose et al. 1997); overshoots",
            negative=True,
            style=LineStyle("black"),
        ),
    )
})

#: The project's one colour table: every registry family's style, plus the kinds a figure
#: shows that are not closed-form families (the unshaped move, specified insensitivity, the
#: designed deflection-limiting and custom shapers of :mod:`sloshshaper.design`).
STYLES: Mapping[str, LineStyle] = MappingProxyType({
    "unshaped": LineStyle("tab:gray"),
    **{name: fam.style for name, fam in SHAPERS.items()},
    "si": LineStyle("darkred"),
    "dl": LineStyle("tab:green"),
    "custom": LineStyle("teal"),
})


_ALIASES = {
    "ei2": "2hump_ei",
    "ei3": "3hump_ei",
    "ei2hump": "2hump_ei",
    "ei3hump": "3hump_ei",
    "umzv": "um_zv",
}


def get_family(name: str) -> ShaperFamily:
    """Registry look-up, case-insensitive, ``-`` = ``_``; ``zvd<n>`` gives ZV-Dⁿ for any n ≥ 1.

    Parameters
    ----------
    name : str
        Family name or alias (``"ZVD"``, ``"ei2"``, ``"zvd4"``...).

    Returns
    -------
    ShaperFamily
        The registry entry (a new one for ``zvd<n>`` outside the registry).

    Raises
    ------
    SloshshaperError
        If ``name`` is no family; the message lists the accepted names.
    """
    key = str(name).strip().lower().replace("-", "_")
    key = _ALIASES.get(key, key)
    if key in SHAPERS:
        return SHAPERS[key]
    m = re.fullmatch(r"zvd(\d{1,2})", key.replace("_", ""))
    if m and 1 <= int(m.group(1)) <= 20:
        n = int(m.group(1))
        style = SHAPERS[{1: "zvd", 2: "zvdd"}.get(n, "zvddd")].style
        return ShaperFamily(f"zvd{n}", functools.partial(zv_dn, n=n), f"ZV-D^{n}", style=style)
    raise SloshshaperError(
        f"unknown shaper family {name!r}; accepted: {', '.join(SHAPERS)}, zvd<n> (n = 1..20), si"
    )


def make_shaper(name: str, freq_hz: float, zeta: float, vtol: float | None = None) -> Shaper:
    """Build the family ``name`` (see :data:`SHAPERS`) at (freq_hz, zeta).

    Parameters
    ----------
    name : str
        Family name or alias (see :func:`get_family`).
    freq_hz : float
        Undamped natural frequency of the mode, Hz, in
        :data:`~sloshshaper.shapers.design_mode.DESIGN_FREQ_RANGE_HZ` = [1e-3, 1e4].
    zeta : float
        Damping ratio of the mode, in [0, 0.99].
    vtol : float, optional
        Vibration tolerance of the EI families (default :data:`DEFAULT_VTOL`); refused by the others.

    Returns
    -------
    Shaper
        The family's shaper at (freq_hz, zeta).

    Raises
    ------
    SloshshaperError
        If ``name`` is unknown, the design mode is out of range, or ``vtol`` is given to a
        family that takes none.

    Examples
    --------
    >>> make_shaper("ZVD", 2.0, 0.0).times_s.tolist()
    [0.0, 0.25, 0.5]
    """
    return get_family(name)(freq_hz, zeta, vtol)


def style_of(name: str) -> LineStyle | None:
    """The :data:`STYLES` entry of a kind name (registry spellings and aliases accepted), or None.

    Parameters
    ----------
    name : str
        A family name (``"ZVD"``, ``"ei2"``, ``"zvd4"``...) or one of the other kinds of
        :data:`STYLES` (``"unshaped"``, ``"si"``, ``"dl"``, ``"custom"``).

    Returns
    -------
    LineStyle or None
        None for a name that is no kind.

    Examples
    --------
    >>> style_of("ZVD").color
    'tab:orange'
    >>> style_of("unshaped").color
    'tab:gray'
    """
    key = str(name).strip().lower().replace("-", "_")
    if key in STYLES:
        return STYLES[key]
    try:
        return get_family(key).style
    except SloshshaperError:
        return None
