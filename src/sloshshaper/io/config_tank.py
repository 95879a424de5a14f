"""The ``[tank]`` table of a rig file when the container is not a rectangular box.

Read and written by :mod:`sloshshaper.io.config` (see its docstring for the file layout). A
table without ``shape`` (or with ``shape = "rectangular"``) is the rectangular tank of
:data:`~sloshshaper.io.config.SECTIONS`, so rig files from before the key existed load
unchanged. Any other shape (:data:`~sloshshaper.liquid.container_spec.CONTAINER_SHAPES`)
takes the keys of :mod:`sloshshaper.liquid.container_spec` (lengths ``_m`` or ``_mm``), the
fill (``fill_m`` or ``fill_mm``, above the container's lowest point) and optionally
``density_kg_per_m3`` (default water, 1000)::

    [tank]
    shape = "axisymmetric"
    named = "bottle"
    body_radius_mm = 40.0
    body_height_mm = 120.0
    shoulder_height_mm = 30.0
    neck_radius_mm = 12.0
    neck_height_mm = 40.0
    fill_mm = 140.0

The writer gives the container in metres (:func:`~sloshshaper.liquid.container_spec.container_table`:
a named shape is written as its profile), which reads back to an equal rig.

Examples
--------
>>> t = tank_from_table({"shape": "cylinder", "radius_mm": 49, "height_mm": 150, "fill_mm": 80})
>>> t.shape, round(t.liquid_mass_kg, 4)
('cylinder', 0.6034)
"""

from __future__ import annotations

from typing import Any

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid.container_spec import CONTAINER_SHAPES, container_from_table, container_table
from sloshshaper.liquid.tank import Tank

__all__ = ["SHAPE_KEY_COMMENTS", "is_shaped", "tank_from_table", "tank_table"]

#: comments the writer puts beside the keys of a shaped tank
SHAPE_KEY_COMMENTS: dict[str, str] = {
    "shape": '"rectangular" (length_m, width_m, wall_height_m), "cylinder", "axisymmetric" or "prismatic"',
    "radius_m": "inside radius, m",
    "height_m": "inside wall height, m",
    "profile_m": "inner wall (r, z) points from the bottom centre to the rim, m",
    "section_m": "inner section (y, z) corners of the trough, moved across it (along y), m",
    "length_m": "trough length out of the section's plane, m",
    "baffles_m": "thin walls [[y, z], [y, z]] inside the section, m",
    "fill_m": "liquid depth above the lowest point, m",
    "density_kg_per_m3": "liquid density ρ, kg/m³",
}


def _where(source: str) -> str:
    return f"{source}: [tank]" if source else "[tank]"


def is_shaped(table: Any) -> bool:
    """True if a parsed ``[tank]`` table names a shape other than ``"rectangular"``.

    Parameters
    ----------
    table : object
        The parsed table.

    Returns
    -------
    bool
    """
    return isinstance(table, dict) and table.get("shape", "rectangular") != "rectangular"


def _number(where: str, key: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SloshshaperError(f"{where} {key} must be a number ({unit}), got {value!r}")
    return float(value)


def tank_from_table(table: dict[str, Any], source: str = "") -> Tank:
    """A tank of another shape from its ``[tank]`` table (module docstring).

    Parameters
    ----------
    table : dict
        The parsed table: ``shape``, the container's keys, ``fill_m`` or ``fill_mm``, and
        optionally ``density_kg_per_m3``.
    source : str
        Where the table came from (a file name), prefixed to every message.

    Returns
    -------
    Tank
        With its ``container`` set.

    Raises
    ------
    SloshshaperError
        For an unknown shape or key, a missing or doubled key, a wrong type, a container that
        refuses its values (naming the point) or a fill outside (0, height) (naming it).
    """
    where = _where(source)
    shape = table.get("shape")
    if not isinstance(shape, str) or shape not in CONTAINER_SHAPES:
        raise SloshshaperError(
            f"{where} shape must be one of rectangular, {', '.join(CONTAINER_SHAPES)}, got {shape!r}"
        )
    keys = {k: v for k, v in table.items() if k not in ("shape", "fill_m", "fill_mm", "density_kg_per_m3")}
    container = container_from_table(shape, keys, where)
    if ("fill_m" in table) == ("fill_mm" in table):
        what = ("give fill_m or fill_mm, not both" if "fill_m" in table
                else "missing key fill_mm (mm) or fill_m (m)")
        raise SloshshaperError(f"{where} {what}")
    if "fill_m" in table:
        fill = _number(where, "fill_m", table["fill_m"], "m")
    else:
        fill = _number(where, "fill_mm", table["fill_mm"], "mm") * 1e-3
    density = _number(where, "density_kg_per_m3", table.get("density_kg_per_m3", 1000.0), "kg/m³")
    try:
        return Tank.of(container, fill, density)
    except SloshshaperError as exc:
        raise SloshshaperError(f"{where} {exc}") from None


def tank_table(tank: Tank) -> dict[str, Any]:
    """The ``[tank]`` table of a shaped tank, in metres (what :func:`tank_from_table` reads back).

    Parameters
    ----------
    tank : Tank
        A tank with a container.

    Returns
    -------
    dict
        ``shape``, the container's keys, ``fill_m`` and ``density_kg_per_m3``.

    Raises
    ------
    SloshshaperError
        If the tank has no container.
    """
    if tank.container is None:
        raise SloshshaperError("tank_table is for a tank with a container; a box has its own keys")
    return {**container_table(tank.container), "fill_m": tank.fill_m,
            "density_kg_per_m3": tank.density_kg_per_m3}
