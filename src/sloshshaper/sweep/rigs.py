"""A cell's rig: the base rig with the cell's values set, :func:`rig_with`.

Numeric ``"TABLE.FIELD"`` values replace the field of that rig component (each validates its
own); the categorical axes (:data:`~sloshshaper.sweep.spec.CATEGORICAL`) hold the index of
their choice: ``"tank.container"`` puts the chosen container in at the cell's fill
(:meth:`~sloshshaper.rig.Rig.with_container`, or a rectangular tank), ``"command.move"`` sets
the move and unsets the limits that move does not use.
"""

from __future__ import annotations

import dataclasses
from typing import Any

__all__ = ["rig_with"]


#: the move limits of each move profile (rig.components.Command): a ``command.move`` axis sets the
#: others to None in its cells (a step takes none; the values of other axes are then unused)
_LIMITS = ("velocity_m_per_s", "acceleration_m_per_s2", "jerk_m_per_s3")
_MOVE_LIMITS = {"step": (), "trapezoid": _LIMITS[:2], "scurve": _LIMITS}


def _container_tank(rig: Any, table: dict[str, Any], fill_m: float) -> Any:
    """The rig with the container of a ``"tank.container"`` choice at ``fill_m``."""
    from sloshshaper.liquid.container_spec import container_from_table
    from sloshshaper.liquid.tank import Tank

    density = float(table.get("density_kg_per_m3", rig.tank.density_kg_per_m3))
    rest = {k: v for k, v in table.items() if k not in ("shape", "density_kg_per_m3")}
    if table["shape"] == "rectangular":
        tank = Tank(
            float(rest["length_m"]), float(rest["width_m"]), float(rest["wall_height_m"]), fill_m, density
        )
        return dataclasses.replace(rig, tank=tank)
    container = container_from_table(table["shape"], rest, "axis 'tank.container'")
    rig = dataclasses.replace(rig, tank=dataclasses.replace(rig.tank, density_kg_per_m3=density))
    return rig.with_container(container, fill_m)


def rig_with(rig: Any, values: dict[str, float], choices: dict[str, tuple] | None = None) -> Any:
    """``rig`` with the ``"TABLE.FIELD"`` values set (every component validates its own).

    Parameters
    ----------
    rig : Rig
    values : dict
        ``{"tank.fill_m": 0.035, ...}``; a categorical axis (``"tank.container"``,
        ``"command.move"``) holds the index of its choice. With ``"command.move"`` the move
        limits that move does not use are unset (a step has no velocity limit).
    choices : dict, optional
        ``{parameter: (choice, ...)}`` of the categorical axes (:attr:`SweepSpec.choices`).

    Returns
    -------
    Rig
    """
    by_table: dict[str, dict[str, Any]] = {}
    container = None
    for k, v in values.items():
        if k == "tank.container":
            container = (choices or {})[k][int(v)]
            continue
        t, f = k.split(".")
        by_table.setdefault(t, {})[f] = (choices or {})[k][int(v)] if k == "command.move" else float(v)
    if "move" in by_table.get("command", {}):  # a move axis: the limits its move does not use go
        cmd = by_table["command"]
        for f in set(_LIMITS) - set(_MOVE_LIMITS[cmd["move"]]):
            cmd[f] = None
    if container is not None:
        fill = by_table.get("tank", {}).pop("fill_m", rig.tank.fill_m)
        rig = _container_tank(rig, container, float(fill))
    parts = {t: dataclasses.replace(getattr(rig, t), **fs) for t, fs in by_table.items() if fs}
    return dataclasses.replace(rig, **parts)
