"""Reading a sweep spec from TOML: :func:`sweep_spec_from_toml`, :func:`load_sweep_spec`.

The layout is described in :mod:`sloshshaper.sweep.spec`; every table and key is checked, and a
message names the offending one.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper._nesting import check_toml_nesting
from sloshshaper.sweep.spec import (
    CATEGORICAL,
    DISTRIBUTIONS,
    Distribution,
    SweepAxis,
    SweepSpec,
    UncertainParameter,
    check_parameter,
)

__all__ = ["load_sweep_spec", "sweep_spec_from_toml"]

_SWEEP_KEYS = (
    "name",
    "rig",
    "task",
    "shapers",
    "chunk_size",
    "spill_limit_m",
    "design",
    "family_members",
    "family_percentile",
)
_UNCERTAIN_KEYS = ("samples", "method", "seed", "parameters")


def _table(data: Any, where: str, name: str, keys: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise SloshshaperError(f"{where}[{name}] must be a table, got {data!r}")
    bad = sorted(set(data) - set(keys))
    if bad:
        raise SloshshaperError(f"{where}[{name}] unknown key(s) {bad}; accepted: {', '.join(keys)}")
    return data


_RECT_KEYS = ("length_m", "width_m", "wall_height_m")


def _container_choice(where: str, i: int, table: Any) -> dict[str, Any]:
    """One entry of a ``"tank.container"`` axis, checked by building it (no fill: the cell's)."""
    at = f"{where}axis 'tank.container' [{i}]"
    if not isinstance(table, dict):
        raise SloshshaperError(
            f'{at} must be a table like {{shape = "cylinder", radius_mm = 49, ...}}, got {table!r}'
        )
    shape = table.get("shape")
    if any(k in table for k in ("fill_m", "fill_mm")):
        raise SloshshaperError(f"{at}: leave the fill out (the cell's tank.fill_m is used)")
    rest = {k: v for k, v in table.items() if k not in ("shape", "density_kg_per_m3")}
    if shape == "rectangular":
        bad = sorted(set(rest) - set(_RECT_KEYS))
        missing = [k for k in _RECT_KEYS if k not in rest]
        if bad or missing:
            raise SloshshaperError(
                f"{at}: a rectangular tank takes {', '.join(_RECT_KEYS)}"
                + (f"; unknown key(s) {bad}" if bad else f"; missing {missing}")
            )
        for k in _RECT_KEYS:
            v = rest[k]
            if isinstance(v, bool) or not isinstance(v, int | float) or not (math.isfinite(v) and v > 0):
                raise SloshshaperError(f"{at}: {k} must be a number > 0 (m), got {v!r}")
        return dict(table)
    from sloshshaper.liquid.container_spec import CONTAINER_SHAPES, container_from_table

    if shape not in CONTAINER_SHAPES:
        raise SloshshaperError(
            f"{at}: shape must be one of rectangular, {', '.join(CONTAINER_SHAPES)}, got {shape!r}"
        )
    container_from_table(shape, rest, at)
    return dict(table)


def _categorical(where: str, param: str, value: Any) -> SweepAxis:
    if not isinstance(value, list):
        raise SloshshaperError(f"{where}axis {param!r} must be a list of choices, got {value!r}")
    if not value:
        raise SloshshaperError(f"{where}axis {param!r} is empty: give at least one value")
    if param == "command.move":
        from sloshshaper.rig.components import MOVES

        for v in value:
            if v not in MOVES:
                raise SloshshaperError(f"{where}axis 'command.move': {v!r} is not one of {', '.join(MOVES)}")
        choices = tuple(value)
    else:
        choices = tuple(_container_choice(where, i, t) for i, t in enumerate(value))
    if len({str(c) for c in choices}) != len(choices):
        raise SloshshaperError(f"{where}axis {param!r} holds a choice twice")
    return SweepAxis(param, tuple(float(i) for i in range(len(choices))), choices)


def _axis(where: str, param: str, value: Any) -> SweepAxis:
    if param in CATEGORICAL:
        return _categorical(where, param, value)
    if isinstance(value, dict):
        _table(value, where, f"axes] [{param!r}", ("start", "stop", "num"))
        try:
            start, stop, num = value["start"], value["stop"], value["num"]
        except KeyError as exc:
            raise SloshshaperError(
                f"{where}axis {param!r} needs start, stop and num; missing {exc}"
            ) from None
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise SloshshaperError(f"{where}axis {param!r}: num must be a whole number >= 1, got {num!r}")
        for k, v in (("start", start), ("stop", stop)):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise SloshshaperError(f"{where}axis {param!r}: {k} must be a finite number, got {v!r}")
        value = np.linspace(float(start), float(stop), num).tolist()
    if not isinstance(value, list):
        raise SloshshaperError(
            f"{where}axis {param!r} must be a list of values or {{start, stop, num}}, got {value!r}"
        )
    try:
        return SweepAxis(param, tuple(value))
    except SloshshaperError as exc:
        raise SloshshaperError(f"{where}{exc}") from None


def _uncertain(where: str, param: str, table: Any) -> UncertainParameter:
    kind = table.get("distribution") if isinstance(table, dict) else None
    if kind not in DISTRIBUTIONS:
        raise SloshshaperError(
            f"{where}uncertain {param!r}: distribution must be one of "
            f"{', '.join(DISTRIBUTIONS)}, got {kind!r}"
        )
    names = DISTRIBUTIONS[kind]
    _table(table, where, f"uncertain.parameters.{param!r}", ("distribution", "apply", *names))
    missing = [n for n in names if n not in table]
    if missing:
        raise SloshshaperError(
            f"{where}uncertain {param!r}: {kind} needs {', '.join(names)}; missing {missing}"
        )
    try:
        return UncertainParameter(
            param, Distribution(kind, tuple(table[n] for n in names)), table.get("apply", "set")
        )
    except SloshshaperError as exc:
        raise SloshshaperError(f"{where}uncertain {param!r}: {exc}") from None


def _rig(where: str, ref: Any, base_dir: Path | None) -> tuple[Any, str]:
    from sloshshaper.io.config import load_rig
    from sloshshaper.rig import PRESETS, preset

    if not isinstance(ref, str):
        raise SloshshaperError(f"{where}[sweep] rig must be a preset name or a rig file, got {ref!r}")
    if ref in PRESETS:
        return preset(ref), ref
    path = Path(ref) if base_dir is None or Path(ref).is_absolute() else base_dir / ref
    if path.suffix.lower() != ".toml":
        raise SloshshaperError(
            f"{where}[sweep] rig {ref!r} is neither a preset ({', '.join(PRESETS)}) nor a .toml rig file"
        )
    return load_rig(path), str(path)


def _shaper_entry(where: str, s: Any) -> Any:
    if isinstance(s, str):
        return s
    if isinstance(s, dict):
        _table(s, where, "sweep] shapers [..", ("name", "amplitudes", "times_s"))
        from sloshshaper.shapers.shaper import Shaper

        try:
            Shaper(s["amplitudes"], s["times_s"])
        except KeyError as exc:
            raise SloshshaperError(
                f"{where}an inline shaper needs amplitudes and times_s; missing {exc}"
            ) from None
        return {
            "name": str(s.get("name", "custom")),
            "amplitudes": list(s["amplitudes"]),
            "times_s": list(s["times_s"]),
        }
    raise SloshshaperError(f"{where}a shaper is a name or {{name, amplitudes, times_s}}, got {s!r}")


def sweep_spec_from_toml(text: str, source: str = "", base_dir: Path | None = None) -> SweepSpec:
    """Parse and validate a sweep spec (see the module docstring).

    Parameters
    ----------
    text : str
        The TOML text.
    source : str
        Where it came from (a file name), prefixed to every message.
    base_dir : pathlib.Path, optional
        Directory a relative rig file is read from (default: the working directory).

    Returns
    -------
    SweepSpec

    Raises
    ------
    SloshshaperError
        Invalid TOML, an unknown table or key, a missing ``[sweep]`` or ``rig``, or anything
        :class:`SweepSpec` and its parts refuse; the message names the key.
    """
    where = f"{source}: " if source else ""
    try:
        data = tomllib.loads(check_toml_nesting(text, f"{where}the TOML"))
    except tomllib.TOMLDecodeError as exc:
        raise SloshshaperError(f"{where}invalid TOML: {exc}") from None
    _table(data, where, "top level", ("sweep", "axes", "uncertain"))
    if "sweep" not in data:
        raise SloshshaperError(f"{where}missing table [sweep] (keys: {', '.join(_SWEEP_KEYS)})")
    sw = _table(data["sweep"], where, "sweep", _SWEEP_KEYS)
    if "rig" not in sw:
        raise SloshshaperError(f"{where}[sweep] missing key rig (a preset name or a rig file)")
    rig, rig_source = _rig(where, sw["rig"], base_dir)
    axes_t = _table(data.get("axes", {}), where, "axes", tuple(data.get("axes", {})))
    unc = _table(data.get("uncertain", {}), where, "uncertain", _UNCERTAIN_KEYS)
    params = _table(
        unc.get("parameters", {}), where, "uncertain.parameters", tuple(unc.get("parameters", {}))
    )
    if unc and not params:
        raise SloshshaperError(
            f'{where}[uncertain] has no parameters: add [uncertain.parameters."TABLE.FIELD"]'
        )
    for p in axes_t:
        check_parameter(p, rig, where, axis=True)
    for p in params:
        check_parameter(p, rig, where)
    shapers = sw.get("shapers", [])
    if not isinstance(shapers, list):
        raise SloshshaperError(f"{where}[sweep] shapers must be a list, got {shapers!r}")
    spill = sw.get("spill_limit_m")
    if spill is not None and (isinstance(spill, bool) or not isinstance(spill, int | float)):
        raise SloshshaperError(f"{where}[sweep] spill_limit_m must be a number (m), got {spill!r}")
    try:
        return SweepSpec(
            name=str(sw.get("name", "sweep")),
            rig=rig,
            task=sw.get("task", "simulate"),
            shapers=tuple(_shaper_entry(where, s) for s in shapers),
            axes=tuple(_axis(where, p, v) for p, v in axes_t.items()),
            uncertain=tuple(_uncertain(where, p, t) for p, t in params.items()),
            samples=unc.get("samples", 1),
            method=unc.get("method", "lhs"),
            seed=unc.get("seed", 0),
            chunk_size=sw.get("chunk_size", 64),
            spill_limit_m=None if spill is None else float(spill),
            rig_source=rig_source,
            design=sw.get("design"),
            family_members=sw.get("family_members", 64),
            family_percentile=sw.get("family_percentile", 100.0),
        )
    except SloshshaperError as exc:
        msg = str(exc)
        raise SloshshaperError(msg if msg.startswith(where) else f"{where}{msg}") from None


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read a sweep spec file; a relative rig file is read beside it.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML spec.

    Returns
    -------
    SweepSpec

    Raises
    ------
    SloshshaperError
        If the file cannot be read, or for anything :func:`sweep_spec_from_toml` refuses.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SloshshaperError(f"sweep spec {p} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SloshshaperError(f"cannot read sweep spec {p}: {exc}") from None
    return sweep_spec_from_toml(text, str(p), p.parent)
