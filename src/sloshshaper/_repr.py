"""Short ``repr`` of result objects: the few numbers that say what the result is, no array dumps.

``short_repr(obj, ...)`` writes ``ClassName(key=value, ...)``: floats with four significant
digits, arrays as their shape, nested objects by their own ``repr`` when it is short and lists no
array (else by their class name), long sequences by their length. Result classes set
``repr=False`` on their dataclass and delegate ``__repr__`` here, naming what to show.

Examples
--------
>>> import numpy as np
>>> print(short_repr(object(), mode="closed-loop", steps=600, residual_slosh_m=0.0036789, t=np.zeros(600)))
object(mode='closed-loop', steps=600, residual_slosh_m=0.003679, t=<array (600,)>)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

__all__ = ["format_value", "short_repr"]

_NESTED_LIMIT = 80  # a nested object's own repr is kept when at most this long
_SEQUENCE_LIMIT = 4  # a tuple/list of scalars is written out when at most this long


def _is_array(value: object) -> bool:
    return hasattr(value, "shape") and hasattr(value, "dtype")


def _scalar(value: object) -> str | None:
    if value is None or isinstance(value, bool | str):
        return repr(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        return f"{v:.4g}" if math.isfinite(v) else repr(v)
    return None


def format_value(value: object) -> str:
    """One value as :func:`short_repr` shows it (never more than a line, never an array dump).

    Parameters
    ----------
    value : object
        A scalar, array, sequence, mapping or any object.

    Returns
    -------
    str
        Scalars with four significant digits, arrays as ``<array (shape)>``, short tuples of
        scalars written out, longer ones and mappings by their length, other objects by their
        ``repr`` when it is short and lists no array, else ``<ClassName>``.
    """
    text = _scalar(value)
    if text is not None:
        return text
    if _is_array(value):
        shape = tuple(int(n) for n in value.shape)  # type: ignore[attr-defined]
        return _scalar(value.item()) if shape == () else f"<array {shape}>"  # type: ignore[attr-defined]
    if isinstance(value, tuple | list):
        items = [_scalar(v) for v in value]
        if len(items) <= _SEQUENCE_LIMIT and all(s is not None for s in items):
            inner = ", ".join(items)  # type: ignore[arg-type]
            return f"({inner},)" if len(items) == 1 else f"({inner})"
        return f"<{len(value)} items>"
    if isinstance(value, Mapping):
        return f"<{len(value)} entries>"
    text = repr(value)
    if len(text) <= _NESTED_LIMIT and "\n" not in text and "[" not in text:
        return text
    return f"<{type(value).__name__}>"


def short_repr(obj: object, **items: object) -> str:
    """``ClassName(key=value, ...)`` of ``obj`` with the given items, each through :func:`format_value`.

    Parameters
    ----------
    obj : object
        The object described; only its class name is used.
    **items : object
        What to show, in order: label -> value (an attribute, or a count such as ``steps``).

    Returns
    -------
    str
        The one-line representation.
    """
    body = ", ".join(f"{key}={format_value(value)}" for key, value in items.items())
    return f"{type(obj).__name__}({body})"
