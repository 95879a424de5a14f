"""``--container SHAPE[:key=value,...]``: the container every command moves, in the terms of a drawing.

The keys are those of a rig file's ``[tank]`` table (:mod:`sloshshaper.liquid.container_spec`),
each length with its unit, ``_mm`` or ``_m``; points (a profile or a section) are written
``a b;a b;...`` (one point per ``;``, its two numbers apart by a space)::

    --container cylinder:radius_mm=49,height_mm=150,fill_mm=80
    --container bottle:body_radius_mm=40,body_height_mm=120,shoulder_height_mm=30,\
                       neck_radius_mm=12,neck_height_mm=40   (one argument, no spaces)
    --container "axisymmetric:profile_mm=0 0;40 0;40 100"
    --container "prismatic:section_mm=0 0;200 0;200 100;0 100,length_mm=500"
    --container rectangular:length_mm=300,width_mm=150,height_mm=200

``beaker``, ``bottle``, ``flask`` and ``cone`` name an axisymmetric shape (``named``).
``fill_mm``/``fill_m`` set the fill (default: the rig's); the liquid's density is the rig's.
The rig becomes :meth:`sloshshaper.rig.Rig.with_container` of the container, the library call,
so the command line and the library give the same answer; a rectangular container replaces the
tank's sizes and keeps its liquid as it is.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from sloshshaper._errors import SloshshaperError

__all__ = ["apply_container", "parse_container_items"]

_NAMED = ("beaker", "bottle", "flask", "cone")
_POINT_KEYS = ("profile", "section")


def _value(where: str, key: str, text: str) -> Any:
    base = key.rsplit("_", 1)[0]
    if base in _POINT_KEYS:
        points = []
        for k, item in enumerate(p for p in text.split(";")):
            nums = item.split()
            try:
                points.append([float(nums[0]), float(nums[1])] if len(nums) == 2 else None)
            except ValueError:
                points.append(None)
            if points[-1] is None:
                raise SloshshaperError(
                    f"{where} {key} point {k} must be two numbers 'a b', got {item.strip()!r}")
        return points
    try:
        return float(text)
    except ValueError:
        raise SloshshaperError(f"{where} {key} must be a number, got {text!r}") from None


def parse_container_items(text: str) -> tuple[str, dict[str, Any], str]:
    """``SHAPE:key=value,...`` as ``(shape, {key: value}, where)`` for the container description.

    Parameters
    ----------
    text : str
        The ``--container`` text.

    Returns
    -------
    shape : str
        ``"rectangular"``, ``"cylinder"``, ``"axisymmetric"`` or ``"prismatic"`` (a named
        shape gives ``"axisymmetric"`` and a ``named`` key).
    table : dict
        Keys and values (numbers, or lists of points).
    where : str
        The prefix of messages, ``"--container SHAPE:"``.

    Raises
    ------
    SloshshaperError
        For an unknown shape, an item that is not key=value, a key given twice or a value that
        is not a number (or a point of two numbers, naming the point).
    """
    shape, _, rest = str(text).partition(":")
    shape = shape.strip().lower()
    where = f"--container {shape}:"
    known = ("rectangular", "cylinder", "axisymmetric", "prismatic", *_NAMED)
    if shape not in known:
        raise SloshshaperError(f"--container: unknown shape {shape!r}; accepted: {', '.join(known)}")
    table: dict[str, Any] = {}
    if shape in _NAMED:
        table["named"], shape = shape, "axisymmetric"
    for item in (s.strip() for s in rest.split(",")):
        if not item:
            continue
        key, eq, val = item.partition("=")
        key = key.strip().lower()
        if not eq or not key:
            raise SloshshaperError(f"{where} expected key=value, got {item!r}")
        if key in table:
            raise SloshshaperError(f"{where} {key} given twice")
        table[key] = _value(where, key, val)
    return shape, table, where


def _rectangular(rig: Any, table: dict[str, Any], where: str, fill: float | None) -> Any:
    from sloshshaper.liquid.container_spec import length_key

    bad = sorted(set(table) - {b + s for b in ("length", "width", "height") for s in ("_m", "_mm")})
    if bad:
        raise SloshshaperError(f"{where} unknown key(s) {bad}; accepted: length_mm, width_mm, height_mm "
                               "(each as _mm or _m), fill_mm")
    sizes = {f: length_key(where, table, b, required=False)
             for f, b in (("length_m", "length"), ("width_m", "width"), ("wall_height_m", "height"))}
    changes = {k: v for k, v in sizes.items() if v is not None}
    if fill is not None:
        changes["fill_m"] = fill
    from sloshshaper.liquid.tank import Tank

    tank = rig.tank
    if tank.container is not None:  # back to a box: every size must be given
        missing = [b for f, b in (("length_m", "length"), ("width_m", "width"), ("wall_height_m", "height"))
                   if f not in changes]
        if missing:
            raise SloshshaperError(f"{where} missing key {missing[0]}_mm (the rig's tank is a {tank.shape})")
        new = Tank(changes["length_m"], changes["width_m"], changes["wall_height_m"],
                   changes.get("fill_m", tank.fill_m), tank.density_kg_per_m3)
    else:
        new = dataclasses.replace(tank, **changes)
    return dataclasses.replace(rig, tank=new)


def apply_container(rig: Any, text: str) -> Any:
    """The rig moving the container of ``--container`` (module docstring).

    Parameters
    ----------
    rig : Rig
        The rig of ``--preset`` / ``--config``.
    text : str
        The ``--container`` text.

    Returns
    -------
    Rig
        ``rig.with_container(container, fill)`` (a rectangular container: the tank's sizes replaced).

    Raises
    ------
    SloshshaperError
        One line naming ``--container`` and the key or point: everything
        :func:`parse_container_items` and :func:`sloshshaper.liquid.container_spec.container_from_table`
        refuse, and a fill outside (0, height) of the container.
    """
    from sloshshaper.liquid.container_spec import container_from_table, length_key

    shape, table, where = parse_container_items(text)
    fill = length_key(where, table, "fill", required=False)
    table = {k: v for k, v in table.items() if k not in ("fill_m", "fill_mm")}
    try:
        if shape == "rectangular":
            return _rectangular(rig, table, where, fill)
        container = container_from_table(shape, table, where)
        if fill is None and rig.tank.fill_m >= container.height_m:
            raise SloshshaperError(
                f"the rig's fill {rig.tank.fill_m:.6g} m does not fit below the top of this {shape} "
                f"container (height {container.height_m:.6g} m); give fill_mm"
            )
        return rig.with_container(container, fill)
    except SloshshaperError as exc:
        msg = str(exc)
        raise SloshshaperError(msg if msg.startswith(where) else f"{where} {msg}") from None
