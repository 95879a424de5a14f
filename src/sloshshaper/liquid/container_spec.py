"""A container described as in a drawing: the keys of a rig file's ``[tank]`` table and of ``--container``.

One description, read by the rig file (:mod:`sloshshaper.io.config`) and the command line
(``--container SHAPE:key=value,...``) alike, so both give the same container:

* ``shape = "cylinder"``: ``radius``, ``height`` (inside radius and wall height);
* ``shape = "axisymmetric"``: ``profile`` = [[r, z], ...] (the inner wall from the bottom
  centre to the rim, :class:`~sloshshaper.liquid.containers.Axisymmetric`), or
  ``named`` = one of :data:`NAMED` with its dimensions (:mod:`sloshshaper.liquid.shapes`:
  ``beaker``: radius, height; ``bottle``: body_radius, body_height, shoulder_height,
  neck_radius, neck_height; ``flask``: base_radius, cone_height, neck_radius, neck_height;
  ``cone``: top_radius, height and optionally bottom_radius);
* ``shape = "prismatic"``: ``section`` = [[y, z], ...] (the inner section of a trough
  moved across it, :class:`~sloshshaper.liquid.prismatic.Prismatic`), ``length`` (the
  trough's length) and optionally ``baffles`` = [[[y, z], [y, z]], ...].

Every length key carries its unit: ``_m`` (SI) or ``_mm`` (millimetres, converted here;
SI inside), e.g. ``radius_mm = 49`` or ``radius_m = 0.049``; giving both is refused.
:func:`container_table` writes a container back in metres.

Examples
--------
>>> c = container_from_table("cylinder", {"radius_mm": 49, "height_mm": 150})
>>> round(c.radius_m, 6), round(c.wall_height_m, 6)
(0.049, 0.15)
>>> container_from_table("axisymmetric", {"named": "beaker", "radius_mm": 40, "height_mm": 100}).name
'beaker'
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid import shapes
from sloshshaper.liquid.containers import Axisymmetric, Cylinder
from sloshshaper.liquid.prismatic import Prismatic

__all__ = ["CONTAINER_SHAPES", "NAMED", "container_from_table", "container_table", "length_key"]

#: The shapes that carry a container (``"rectangular"`` is the plain tank).
CONTAINER_SHAPES = ("cylinder", "axisymmetric", "prismatic")

#: named shape → (builder, its dimensions (base names, unit suffix added), the optional ones)
NAMED: dict[str, tuple[Callable[..., Axisymmetric], tuple[str, ...], tuple[str, ...]]] = {
    "beaker": (shapes.beaker, ("radius", "height"), ()),
    "bottle": (shapes.bottle, ("body_radius", "body_height", "shoulder_height", "neck_radius", "neck_height"),
               ()),
    "flask": (shapes.flask, ("base_radius", "cone_height", "neck_radius", "neck_height"), ()),
    "cone": (shapes.cone, ("top_radius", "height"), ("bottom_radius",)),
}

_SCALE = {"_m": 1.0, "_mm": 1e-3}


def length_key(where: str, table: dict[str, Any], base: str, *, points: bool = False, required: bool = True):
    """``base_m`` or ``base_mm`` of ``table`` in metres.

    Parameters
    ----------
    where : str
        Prefix of the messages.
    table : dict
        The keys.
    base : str
        The key without its unit, e.g. ``"radius"``.
    points : bool
        The value is a list of [a, b] points (returned as an (n, 2) array, m), not a number.
    required : bool
        Raise if neither key is given (else return None).

    Returns
    -------
    float, ndarray or None
        The value in metres.

    Raises
    ------
    SloshshaperError
        If both keys are given, a required one is missing, or the value has the wrong type.
    """
    given = [base + s for s in _SCALE if base + s in table]
    if len(given) > 1:
        raise SloshshaperError(f"{where} give {base}_m or {base}_mm, not both")
    if not given:
        if required:
            raise SloshshaperError(f"{where} missing key {base}_mm (mm) or {base}_m (m)")
        return None
    key = given[0]
    scale = _SCALE[key[len(base):]]
    value = table[key]
    unit = key[len(base) + 1:]
    if points:
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim < 2 or arr.shape[-1] != 2 or isinstance(value, str):
            raise SloshshaperError(f"{where} {key} must be a list of [a, b] points ({unit}), got {value!r}")
        return arr * scale
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SloshshaperError(f"{where} {key} must be a number ({unit}), got {value!r}")
    return float(value) * scale


def _refuse_unknown(where: str, table: dict[str, Any], bases: tuple[str, ...], extra: tuple[str, ...]
                    ) -> None:
    accepted = [b + s for b in bases for s in _SCALE] + list(extra)
    bad = sorted(k for k in table if k not in accepted)
    if bad:
        shown = ", ".join(f"{b}_mm" for b in bases)
        raise SloshshaperError(f"{where} unknown key(s) {bad}; accepted: {', '.join([shown, *extra])} "
                               "(each length as _mm or _m)")


def container_from_table(shape: str, table: dict[str, Any], where: str = "[tank]") -> Any:
    """The container a ``[tank]`` table (or ``--container``) describes (module docstring).

    Parameters
    ----------
    shape : {"cylinder", "axisymmetric", "prismatic"}
        The table's ``shape``.
    table : dict
        The shape's keys (lengths ``_m`` or ``_mm``; ``named`` a string), without ``shape``,
        the fill and the density.
    where : str
        Prefix of every message (``"rig.toml: [tank]"``, ``"--container cylinder:"``).

    Returns
    -------
    Cylinder, Axisymmetric or Prismatic

    Raises
    ------
    SloshshaperError
        For an unknown shape, named shape or key, a missing or doubled key, a value of the
        wrong type, or a container that refuses its values (an open or self-intersecting
        profile, a radius that is negative, a z that does not increase, a polygon with too
        few points: the message names the point).
    """
    try:
        return _build(shape, table, where)
    except SloshshaperError as exc:
        text = _as_given(str(exc), table)
        raise SloshshaperError(text if text.startswith(where) else f"{where} {text}") from None


_FIELDS = {"profile_rz_m": "profile", "section_yz_m": "section"}


def _as_given(text: str, table: dict[str, Any]) -> str:
    """A container's message in the user's words: the key as given and the named point in its unit."""
    import re

    for field, base in _FIELDS.items():
        key = next((base + s for s in _SCALE if base + s in table), None)
        if key is None or field not in text:
            continue
        text = text.replace(field, key if key.endswith("_m") else f"{key} (points shown in m)")
        m = re.search(r"point (\d+)", text)
        pts = table[key]
        if m and key.endswith("_mm") and int(m.group(1)) < len(pts):
            a, b = pts[int(m.group(1))]
            text += f" (point {m.group(1)} as given: ({float(a):g}, {float(b):g}) mm)"
    return text


def _build(shape: str, table: dict[str, Any], where: str) -> Any:
    if shape == "cylinder":
        _refuse_unknown(where, table, ("radius", "height"), ())
        return Cylinder(length_key(where, table, "radius"), length_key(where, table, "height"))
    if shape == "prismatic":
        _refuse_unknown(where, table, ("section", "length", "baffles"), ())
        section = length_key(where, table, "section", points=True)
        baffles = length_key(where, table, "baffles", points=True, required=False)
        return Prismatic(section, length_key(where, table, "length"),
                         baffles_yz_m=() if baffles is None else baffles)
    if shape != "axisymmetric":
        raise SloshshaperError(f"{where} shape must be one of rectangular, {', '.join(CONTAINER_SHAPES)}, "
                               f"got {shape!r}")
    named = table.get("named")
    if named is None:
        _refuse_unknown(where, table, ("profile",), ())
        return Axisymmetric(length_key(where, table, "profile", points=True))
    if not isinstance(named, str) or named not in NAMED:
        raise SloshshaperError(f"{where} named must be one of {', '.join(NAMED)}, got {named!r}")
    build, dims, optional = NAMED[named]
    _refuse_unknown(where, table, dims + optional, ("named",))
    kwargs = {d + "_m": length_key(where, table, d) for d in dims}
    for d in optional:
        v = length_key(where, table, d, required=False)
        if v is not None:
            kwargs[d + "_m"] = v
    return build(**kwargs)


def container_table(container: Any) -> dict[str, Any]:
    """The ``[tank]`` keys of a container, in metres: what :func:`container_from_table` reads back.

    Parameters
    ----------
    container : Cylinder, Axisymmetric or Prismatic

    Returns
    -------
    dict
        ``{"shape": ..., <its keys in m>}``, points as lists of [a, b].

    Raises
    ------
    SloshshaperError
        If ``container`` is of another type.
    """
    if isinstance(container, Cylinder):
        return {"shape": "cylinder", "radius_m": container.radius_m, "height_m": container.wall_height_m}
    if isinstance(container, Axisymmetric):
        return {"shape": "axisymmetric", "profile_m": container.profile_rz_m.tolist()}
    if isinstance(container, Prismatic):
        out = {"shape": "prismatic", "section_m": container.section_yz_m.tolist(),
               "length_m": container.length_m}
        if len(container.baffles_yz_m):
            out["baffles_m"] = np.asarray(container.baffles_yz_m).tolist()
        return out
    raise SloshshaperError(
        f"container must be a Cylinder, Axisymmetric or Prismatic, got {type(container).__name__}"
    )
