"""The one exception family of sloshshaper, and small validators that raise it.

Every error says what was wrong, the value, and the accepted range (DESIGN.md
"Conventions"). It subclasses :class:`ValueError`, so callers that already catch
``ValueError`` keep working; the CLI turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported where an array is checked: `sloshshaper --help` never loads it
    import numpy as np

__all__ = [
    "SloshshaperError",
    "as_float_array",
    "check_finite",
    "check_in_range",
    "check_nonnegative",
    "check_positive",
]


class SloshshaperError(ValueError):
    """Bad input to sloshshaper: the message names the value and the accepted range."""


def _fmt(value: object) -> str:
    if isinstance(value, float):
        short = f"{value:.6g}"
        # 0.999999999 must not print as "1" beside a bound of 0.99 or 1: more digits then
        return short if float(short) == value else f"{value:.12g}"
    return repr(value)


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as float, or raise if it is not a finite real number.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    value : float
        The value to check (anything ``float()`` accepts).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    SloshshaperError
        If ``value`` is not a real number or is NaN or infinite.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SloshshaperError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v):
        raise SloshshaperError(f"{name} must be finite, got {_fmt(v)}")
    return v


def check_positive(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and > 0.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    value : float
        The value to check.
    unit : str
        Its unit, for the message (``"s"``, ``"Hz"``; default none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    SloshshaperError
        If ``value`` is not a finite real number or is <= 0.

    Examples
    --------
    >>> check_positive("dt_s", 0.01, "s")
    0.01
    >>> check_positive("dt_s", 0, "s")
    Traceback (most recent call last):
    ...
    sloshshaper._errors.SloshshaperError: dt_s must be > 0 s, got 0
    """
    v = check_finite(name, value)
    if v <= 0.0:
        raise SloshshaperError(f"{name} must be > 0{(' ' + unit) if unit else ''}, got {_fmt(v)}")
    return v


def check_nonnegative(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and >= 0.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    value : float
        The value to check.
    unit : str
        Its unit, for the message (``"m"``; default none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    SloshshaperError
        If ``value`` is not a finite real number or is < 0.
    """
    v = check_finite(name, value)
    if v < 0.0:
        raise SloshshaperError(f"{name} must be >= 0{(' ' + unit) if unit else ''}, got {_fmt(v)}")
    return v


def check_in_range(
    name: str,
    value: float,
    lo: float,
    hi: float,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """Return ``value`` as float, or raise unless it lies in the interval [lo, hi].

    ``lo_open`` / ``hi_open`` make the bounds strict; the message prints the interval
    in the usual bracket notation, e.g. ``zeta must be in [0, 1), got 1``.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    value : float
        The value to check.
    lo, hi : float
        The bounds of the interval.
    lo_open, hi_open : bool
        Exclude the lower / upper bound (default False: closed).
    unit : str
        The unit of the bounds, for the message (default none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    SloshshaperError
        If ``value`` is not a finite real number or lies outside the interval.
    """
    v = check_finite(name, value)
    bad = (v <= lo if lo_open else v < lo) or (v >= hi if hi_open else v > hi)
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        u = f" {unit}" if unit else ""
        raise SloshshaperError(
            f"{name} must be in {left}{_fmt(float(lo))}, {_fmt(float(hi))}{right}{u}, got {_fmt(v)}"
        )
    return v


def as_float_array(name: str, values: Sequence[float] | np.ndarray, ndim: int = 1) -> np.ndarray:
    """Return a read-only float64 copy of ``values``; raise on wrong rank or non-finite entries.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    values : array_like
        The numbers.
    ndim : int
        The required number of dimensions (default 1).

    Returns
    -------
    ndarray of float64
        A copy with ``writeable=False``.

    Raises
    ------
    SloshshaperError
        If ``values`` is not an array of real numbers, has another number of dimensions,
        or holds NaN or infinity.
    """
    import numpy as np

    try:
        arr = np.array(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise SloshshaperError(f"{name} must be an array of real numbers, got {values!r}") from None
    if arr.ndim != ndim:
        raise SloshshaperError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise SloshshaperError(f"{name} must be finite, got {arr.tolist()}")
    arr.setflags(write=False)
    return arr
