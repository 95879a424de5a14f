"""Rounding tolerances of the FE model's exact checks (zero volume mode, mass balance).

Split from :mod:`sloshshaper.liquid.fe` / :mod:`sloshshaper.liquid.fe_model`, which both check.
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError

__all__ = ["MASS_BALANCE_RTOL", "ZERO_MODE_RTOL", "ill_conditioned", "rounding_rtol"]

#: Rounding checks of the condensed system, kept for every condensation; the block ones
#: (:mod:`~sloshshaper.liquid.fe_blocks`) need them, the default separable one
#: (:mod:`~sloshshaper.liquid.fe_separable`, no cancellation) passes them over the whole size
#: range. With the block factorization the conditioning, and with it the rounding of
#: the zero (volume) mode and of the mass balance, grows as (nx·a)² = (L·ny/h)², a = dx/dz the
#: element aspect ratio (flat elements: a shallow fill or a long tank); measured 1/20 .. 1/30 of
#: eps·(L·ny/h)² (fill 1e-4 m in the 0.1 m tank on 20x20: 4e-9 of the liquid mass; a 100 m tank
#: at 0.04 m: ω0² = 3e-8 ω1²; 10 m at 1e-4 m on 400x2: ω0² = 2.7e-7 ω1²). Each check allows
#: max(base, eps·(L·ny/h)²), at most _ROUNDING_CAP; beyond that the mesh, not rounding, is at
#: fault and the model is refused, naming a mesh that works.
ZERO_MODE_RTOL = 1e-8  # |ω0²| / ω1² on a well-shaped mesh
MASS_BALANCE_RTOL = 1e-9  # |m_imp + Σ m_n − m_liquid| / m_liquid, as SloshModes checks it
_ROUNDING_CAP = 1e-4
_GOOD_SPAN = 6.7e4  # L·ny/h of a mesh a refusal suggests: eps·span² ≈ 1e-6, 100x below the cap


def rounding_rtol(base: float, L: float, h: float, ny: int) -> float:
    """Relative rounding tolerance of a check on an ny-layer mesh of an L × h liquid section.

    Parameters
    ----------
    base : float
        The tolerance on a well-shaped mesh (:data:`ZERO_MODE_RTOL`, :data:`MASS_BALANCE_RTOL`).
    L, h : float
        Tank length and fill, m.
    ny : int
        Elements along the depth.

    Returns
    -------
    float
        max(base, eps·(L·ny/h)²), at most 1e-4.
    """
    span = L * ny / h
    return min(_ROUNDING_CAP, max(base, float(np.finfo(float).eps) * span * span))


def ill_conditioned(what: str, L: float, h: float, nx: int, ny: int) -> SloshshaperError:
    """The error for a mesh too flat for double precision, naming the inputs and what works.

    Parameters
    ----------
    what : str
        Which check failed, with its numbers.
    L, h : float
        Tank length and fill, m.
    nx, ny : int
        The mesh.

    Returns
    -------
    SloshshaperError
        To be raised: names length, fill and mesh, and a mesh that works or the analytic model.
    """
    ny_ok = min(ny, int(_GOOD_SPAN * h / L))
    fix = (f"use a mesh of {nx}x{ny_ok} elements or the analytic model" if ny_ok >= 2
           else 'use the analytic model (liquid model "analytic")')
    return SloshshaperError(
        f"{what}: length {L:.6g} m with fill {h:.6g} m on a {nx}x{ny} mesh makes elements "
        f"{(L / nx) / (h / ny):.3g} times wider than tall, too flat for double precision; {fix}"
    )
