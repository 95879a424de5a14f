"""The sweep spec: what varies, what is uncertain, and what each cell computes (TOML, validated).

A spec file has a ``[sweep]`` table, an optional ``[axes]`` table (the grid) and an optional
``[uncertain]`` table (the scatter), e.g. ``sweeps/thesis_tolerance.toml``::

    [sweep]
    name = "thesis-lab tolerance"
    rig = "thesis-lab"                  # a preset, or a rig TOML file (relative to the spec)
    task = "simulate"                   # "simulate", "recommend", "design" (one per cell) or
                                        # "family" (one shaper designed against every cell)
    shapers = ["unshaped", "recommended", "zvd"]
    chunk_size = 32                     # cells per chunk: one task, one batched engine call per rig
    spill_limit_m = 0.015               # leave out: the freeboard (wall height - fill) of each cell

    [axes]                              # the grid; a list, or {start, stop, num}
    "command.distance_m" = [0.3, 0.6]
    "command.move" = ["trapezoid", "scurve"]           # a choice axis: move profiles
    "tank.container" = [{shape = "cylinder", radius_mm = 49, height_mm = 150},
                        {shape = "rectangular", length_m = 0.1, width_m = 0.1, wall_height_m = 0.08}]

    [uncertain]
    samples = 256
    method = "lhs"                      # "lhs" (Latin hypercube) or "sobol" (a power of 2 samples)
    seed = 0

    [uncertain.parameters."tank.fill_m"]
    distribution = "uniform"            # "uniform" (low, high), "normal" (mean, std),
    low = -0.005                        # "truncnorm" (mean, std, low, high)
    high = 0.005
    apply = "add"                       # "set" (the value itself), "add" (to the cell's), "scale" (factor)

A parameter is ``"TABLE.FIELD"`` of the rig file (``tank.fill_m``, ``liquid.zeta_k_s``,
``command.acceleration_m_per_s2``, ``controller.kp_v_per_m``, ``axis.kv_per_s``, ...): any
numeric field of the rig's components (:data:`TABLES`). Shapers are ``"unshaped"``,
``"recommended"`` (the first feasible candidate of :func:`~sloshshaper.design.recommend` on the
base rig, without the GA-designed candidate), a family of the registry (designed once at the
base rig's first mode, e.g. ``"zvd"``) or an inline table ``{name, amplitudes, times_s}``. The
shapers are fixed over the sweep: a tolerance study asks how one shaper fares on the scattered
plants. Unknown tables or keys, an empty axis, a distribution with invalid parameters and a
parameter that is not a numeric rig field are refused with a message naming them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError

__all__ = [
    "CATEGORICAL",
    "DESIGN_KINDS",
    "DISTRIBUTIONS",
    "FAMILY_KINDS",
    "METHODS",
    "TABLES",
    "TASKS",
    "Distribution",
    "SweepAxis",
    "SweepSpec",
    "UncertainParameter",
]

#: the rig tables a parameter may name (``"TABLE.FIELD"``)
TABLES = ("tank", "liquid", "command", "controller", "friction", "cart", "motor", "axis")
#: what each cell computes
TASKS = ("simulate", "recommend", "design", "family")
#: the families the ``design`` task may design per cell (:func:`sloshshaper.design`)
DESIGN_KINDS = ("zv", "zvd", "dl")
#: the families the ``family`` task may design its one shaper in (``"custom"``: 4 impulses)
FAMILY_KINDS = ("zv", "zvd", "dl", "custom")
#: the quasi-Monte-Carlo samplers of :mod:`scipy.stats.qmc`
METHODS = ("lhs", "sobol")
#: distribution → its parameters
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "truncnorm": ("mean", "std", "low", "high"),
}
_APPLY = ("set", "add", "scale")
#: most cells of a spec (grid points × samples) before the plan is refused outright
MAX_CELLS = 50_000_000


#: axes whose values are choices, not numbers (grid axes only): the container (a ``[tank]``
#: table: ``shape`` "rectangular" with ``length_m``, ``width_m``, ``wall_height_m``, or a shape of
#: :mod:`sloshshaper.liquid.container_spec` with its keys, no fill: the cell's fill is used) and
#: the move profile (:data:`~sloshshaper.rig.components.MOVES`)
CATEGORICAL = ("tank.container", "command.move")


def _numeric_fields(obj: Any) -> tuple[str, ...]:
    """Fields holding a float, or declared ``float | None`` and unset (a step's velocity)."""
    out = []
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if (isinstance(v, float) and not isinstance(v, bool)) or (v is None and "float" in str(f.type)):
            out.append(f.name)
    return tuple(out)


def check_parameter(name: str, rig: Any, where: str, *, axis: bool = False) -> str:
    """Refuse ``name`` unless it is ``"TABLE.FIELD"`` naming a numeric field of ``rig``
    (or, for a grid axis, one of :data:`CATEGORICAL`)."""
    if name in CATEGORICAL:
        if not axis:
            raise SloshshaperError(f"{where}parameter {name!r} is a grid axis ([axes]), not an uncertain one")
        return name
    if not isinstance(name, str) or name.count(".") != 1:
        raise SloshshaperError(f'{where}parameter {name!r} must be "TABLE.FIELD", e.g. "tank.fill_m"')
    table, field = name.split(".")
    if table not in TABLES:
        raise SloshshaperError(
            f"{where}parameter {name!r}: unknown table {table!r}; accepted: {', '.join(TABLES)}"
        )
    fields = _numeric_fields(getattr(rig, table))
    if field not in fields:
        raise SloshshaperError(
            f"{where}parameter {name!r}: [{table}] of this rig has no numeric field {field!r}; "
            f"accepted: {', '.join(fields)}"
        )
    return name


def _plain(choice: Any) -> Any:
    """A choice as JSON data (a container table's lists of points stay lists)."""
    return dict(choice) if isinstance(choice, dict) else choice


@dataclass(frozen=True)
class SweepAxis:
    """One axis of the grid: a rig parameter and its values (in its own unit).

    Parameters
    ----------
    parameter : str
        ``"TABLE.FIELD"`` (e.g. ``"tank.fill_m"``, m), or one of :data:`CATEGORICAL`.
    values : tuple of float
        At least one finite value, in the field's unit; a categorical axis: the indices
        0, 1, ... of ``choices`` (what the plan and the store hold).
    choices : tuple, optional
        A categorical axis's choices (move names, or container tables), already validated.

    Raises
    ------
    SloshshaperError
        If ``values`` is empty or holds a value that is not a finite number.
    """

    parameter: str
    values: tuple[float, ...]
    choices: tuple | None = None

    def __post_init__(self) -> None:
        if len(self.values) == 0:
            raise SloshshaperError(f"axis {self.parameter!r} is empty: give at least one value")
        for v in self.values:
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise SloshshaperError(f"axis {self.parameter!r}: {v!r} is not a finite number")
        object.__setattr__(self, "values", tuple(float(v) for v in self.values))


@dataclass(frozen=True)
class Distribution:
    """A distribution of :data:`DISTRIBUTIONS` with its parameters (in the parameter's unit).

    Parameters
    ----------
    kind : str
        ``"uniform"`` (low, high), ``"normal"`` (mean, std) or ``"truncnorm"`` (mean, std, low, high).
    params : tuple of float
        The values of ``DISTRIBUTIONS[kind]``, in that order.

    Raises
    ------
    SloshshaperError
        For an unknown kind, a value that is not finite, ``low >= high``, ``std <= 0``.
    """

    kind: str
    params: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.kind not in DISTRIBUTIONS:
            raise SloshshaperError(
                f"unknown distribution {self.kind!r}; accepted: {', '.join(DISTRIBUTIONS)}"
            )
        names = DISTRIBUTIONS[self.kind]
        if len(self.params) != len(names):
            raise SloshshaperError(f"{self.kind} takes {', '.join(names)}, got {len(self.params)} value(s)")
        p = dict(zip(names, self.params, strict=True))
        for k, v in p.items():
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise SloshshaperError(f"{self.kind} {k} must be a finite number, got {v!r}")
        if "low" in p and not p["low"] < p["high"]:
            raise SloshshaperError(f"{self.kind}: low {p['low']:g} must be below high {p['high']:g}")
        if "std" in p and not p["std"] > 0:
            raise SloshshaperError(f"{self.kind}: std must be > 0, got {p['std']:g}")
        object.__setattr__(self, "params", tuple(float(v) for v in self.params))

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The quantiles of ``u`` in (0, 1) (inverse CDF).

        Parameters
        ----------
        u : ndarray
            Uniform samples in [0, 1) (clipped to (1e-12, 1 - 1e-12) for the unbounded ones).

        Returns
        -------
        ndarray
            Samples of the distribution, same shape.
        """
        p = dict(zip(DISTRIBUTIONS[self.kind], self.params, strict=True))
        if self.kind == "uniform":
            return p["low"] + u * (p["high"] - p["low"])
        from scipy import stats

        uc = np.clip(u, 1e-12, 1.0 - 1e-12)
        if self.kind == "normal":
            return stats.norm.ppf(uc, loc=p["mean"], scale=p["std"])
        a, b = (p["low"] - p["mean"]) / p["std"], (p["high"] - p["mean"]) / p["std"]
        return stats.truncnorm.ppf(uc, a, b, loc=p["mean"], scale=p["std"])


@dataclass(frozen=True)
class UncertainParameter:
    """A rig parameter that scatters: its distribution and how a sample meets the cell's value.

    Parameters
    ----------
    parameter : str
        ``"TABLE.FIELD"``.
    distribution : Distribution
        In the parameter's unit (``apply`` "set" or "add") or dimensionless (``apply`` "scale").
    apply : str
        ``"set"`` (the sample is the value), ``"add"`` (added to the cell's value) or ``"scale"``
        (multiplies it).

    Raises
    ------
    SloshshaperError
        For an unknown ``apply``.
    """

    parameter: str
    distribution: Distribution
    apply: str = "set"

    def __post_init__(self) -> None:
        if self.apply not in _APPLY:
            raise SloshshaperError(
                f"uncertain {self.parameter!r}: apply must be one of {_APPLY}, got {self.apply!r}"
            )

    def applied(self, base: np.ndarray, sample: np.ndarray) -> np.ndarray:
        """The parameter's values where the cells' values are ``base`` and the draws ``sample``.

        Parameters
        ----------
        base, sample : ndarray
            Same shape.

        Returns
        -------
        ndarray
        """
        if self.apply == "set":
            return np.array(sample, dtype=float)
        return base + sample if self.apply == "add" else base * sample


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: base rig, grid axes, uncertain parameters, the task per cell.

    Parameters
    ----------
    name : str
        Title of the study.
    rig : Rig
        The base rig every cell starts from.
    task : str
        One of :data:`TASKS`.
    shapers : tuple
        ``"unshaped"``, ``"recommended"``, a registry family name, or a dict ``{name, amplitudes,
        times_s}`` (the ``simulate`` task; the ``recommend`` task takes none).
    axes : tuple of SweepAxis
        The grid (its points are the Cartesian product, the first axis slowest).
    uncertain : tuple of UncertainParameter
        The scattered parameters (sampled jointly, ``samples`` draws per grid point).
    samples : int
        Draws per grid point (1 when nothing is uncertain).
    method : str
        ``"lhs"`` or ``"sobol"`` (:mod:`scipy.stats.qmc`).
    seed : int
        Seed of the sampler: the same seed, the same draws, on any number of workers.
    chunk_size : int
        Cells per task.
    spill_limit_m : float or None
        A move spills when its peak slosh is at or above this, m; None: the cell's freeboard
        (wall height − fill: the wave reaches the rim).
    rig_source : str
        Where the rig came from (a preset name or a file), for messages.
    design : str, optional
        The family the ``design`` task designs per cell (:data:`DESIGN_KINDS`; default ``"zv"``,
        the thesis's enumeration), with :func:`~sloshshaper.design` at the spec's seed; the
        family of the ``family`` task's one shaper (:data:`FAMILY_KINDS`, default ``"zvd"``;
        ``"custom"``: 4 impulses).
    family_members : int
        ``family``: most cells the design evaluates each candidate on (default 64; a larger
        family is subsampled evenly, :func:`~sloshshaper.sweep.family.family_members`).
    family_percentile : float
        ``family``: the percentile of the residual over the members the design minimizes, in
        (0, 100] (default 100: the worst).

    Raises
    ------
    SloshshaperError
        For an unknown task or method, a task without shapers (or ``recommend`` with some),
        a parameter that is not a numeric rig field or given twice, ``samples`` or
        ``chunk_size`` < 1, Sobol without a power of 2 samples, a spill limit not > 0, or more
        than :data:`MAX_CELLS` cells.
    """

    name: str
    rig: Any
    task: str
    shapers: tuple
    axes: tuple[SweepAxis, ...] = ()
    uncertain: tuple[UncertainParameter, ...] = ()
    samples: int = 1
    method: str = "lhs"
    seed: int = 0
    chunk_size: int = 64
    spill_limit_m: float | None = None
    rig_source: str = ""
    design: str | None = None
    family_members: int = 64
    family_percentile: float = 100.0

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise SloshshaperError(f"unknown task {self.task!r}; accepted: {', '.join(TASKS)}")
        if self.task == "simulate" and not self.shapers:
            raise SloshshaperError('task "simulate" needs at least one shaper (e.g. shapers = ["unshaped"])')
        if self.task in ("recommend", "design") and self.shapers:
            raise SloshshaperError(f'task "{self.task}" chooses its own shapers: leave shapers out')
        if self.task == "family" and not self.shapers:
            object.__setattr__(self, "shapers", ("unshaped", "zvd"))
        if self.design is None:
            object.__setattr__(self, "design", "zvd" if self.task == "family" else "zv")
        m = self.family_members
        if isinstance(m, bool) or not isinstance(m, int) or m < 1:
            raise SloshshaperError(f"family_members must be a whole number >= 1, got {m!r}")
        q = self.family_percentile
        if isinstance(q, bool) or not isinstance(q, int | float) or not 0 < q <= 100:
            raise SloshshaperError(f"family_percentile must be a number in (0, 100], got {q!r}")
        kinds = FAMILY_KINDS if self.task == "family" else DESIGN_KINDS
        if self.design not in kinds:
            raise SloshshaperError(f"design must be one of {', '.join(kinds)}, got {self.design!r}")
        if self.method not in METHODS:
            raise SloshshaperError(f"unknown sampling method {self.method!r}; accepted: {', '.join(METHODS)}")
        for key in ("samples", "chunk_size", "seed"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, int) or v < (0 if key == "seed" else 1):
                raise SloshshaperError(
                    f"{key} must be a whole number >= {0 if key == 'seed' else 1}, got {v!r}"
                )
        if self.method == "sobol" and self.uncertain and self.samples & (self.samples - 1):
            p = 1 << (self.samples - 1).bit_length()
            raise SloshshaperError(
                f"sobol needs a power of 2 samples, got {self.samples}; use {p // 2} or {p}"
            )
        for a in self.axes:
            check_parameter(a.parameter, self.rig, "", axis=True)
            if (a.parameter in CATEGORICAL) != (a.choices is not None):
                raise SloshshaperError(f"axis {a.parameter!r}: choices are given exactly for {CATEGORICAL}")
        for u in self.uncertain:
            check_parameter(u.parameter, self.rig, "")
        for group in ([a.parameter for a in self.axes], [u.parameter for u in self.uncertain]):
            if len(set(group)) != len(group):
                raise SloshshaperError(f"a parameter is given twice: {sorted(group)}")
        if self.spill_limit_m is not None and not (
            math.isfinite(self.spill_limit_m) and self.spill_limit_m > 0
        ):
            raise SloshshaperError(f"spill_limit_m must be a finite number > 0 m, got {self.spill_limit_m!r}")
        if self.n_cells > MAX_CELLS:
            raise SloshshaperError(
                f"{self.n_cells} cells is more than one spec may hold ({MAX_CELLS}); split it"
            )

    @property
    def choices(self) -> dict[str, tuple]:
        """The categorical axes' choices, ``{parameter: (choice, ...)}`` (index = stored value)."""
        return {a.parameter: a.choices for a in self.axes if a.choices is not None}

    def axis_value(self, parameter: str, value: float) -> float | str:
        """A grid axis's value as the summary shows it: the number, or the choice's label.

        Parameters
        ----------
        parameter : str
        value : float
            As the plan holds it (a categorical axis: the choice's index).

        Returns
        -------
        float or str
            A container choice reads ``"cylinder radius_mm=49 height_mm=150"``.
        """
        c = self.choices.get(parameter)
        if c is None:
            return float(value)
        choice = c[int(value)]
        if isinstance(choice, str):
            return choice
        rest = " ".join(f"{k}={v}" for k, v in choice.items() if k != "shape")
        return f"{choice['shape']} {rest}".strip()

    @property
    def n_grid(self) -> int:
        """Grid points (product of the axis lengths; 1 without axes)."""
        return int(np.prod([len(a.values) for a in self.axes])) if self.axes else 1

    @property
    def n_samples(self) -> int:
        """Draws per grid point (1 without uncertain parameters)."""
        return self.samples if self.uncertain else 1

    @property
    def n_cells(self) -> int:
        """Grid points × draws."""
        return self.n_grid * self.n_samples

    @property
    def moves_per_cell(self) -> int:
        """Simulated moves per cell: one per shaper (``simulate``; ``family``: and the design)."""
        if self.task == "family":
            return len(self.shapers) + 1
        return len(self.shapers) if self.task == "simulate" else 1

    def to_dict(self) -> dict[str, Any]:
        """The spec as JSON-ready data (the resolved rig as its TOML tables).

        Returns
        -------
        dict
        """
        from sloshshaper.io.config import rig_to_dict

        return {
            "name": self.name,
            "rig": rig_to_dict(self.rig, json_safe=True),
            "task": self.task,
            "shapers": [s if isinstance(s, str) else dict(s) for s in self.shapers],
            "axes": {
                a.parameter: list(a.values) if a.choices is None else [_plain(c) for c in a.choices]
                for a in self.axes
            },
            "uncertain": [
                {
                    "parameter": u.parameter,
                    "distribution": u.distribution.kind,
                    "params": list(u.distribution.params),
                    "apply": u.apply,
                }
                for u in self.uncertain
            ],
            "samples": self.n_samples,
            "method": self.method,
            "seed": self.seed,
            "chunk_size": self.chunk_size,
            "spill_limit_m": self.spill_limit_m,
            **({"design": self.design} if self.task in ("design", "family") else {}),
            **(
                {"family_members": self.family_members, "family_percentile": float(self.family_percentile)}
                if self.task == "family"
                else {}
            ),
        }

    def sha256(self) -> str:
        """The hash of :meth:`to_dict` (canonical JSON): what a result store is tied to.

        Returns
        -------
        str
            64 hex digits.
        """
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode()).hexdigest()
