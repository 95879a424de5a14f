"""A sweep's cells, their parameter values and their chunks: a pure function of the spec.

Cell ``i`` is grid point ``i // n_samples`` (the axes' Cartesian product in C order, the first
axis slowest) with draw ``i % n_samples``. The draws come from one :mod:`scipy.stats.qmc`
sampler (Latin hypercube or scrambled Sobol) seeded by the spec and are shared by every grid
point (common random numbers: the grid points are compared on the same scatter). Chunk ``k``
holds cells ``k·chunk_size`` to ``(k+1)·chunk_size − 1``. Nothing here depends on the
workers, their number or the order in which chunks finish, so a sweep gives the same numbers
on a laptop and on a cluster.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.sweep.rigs import rig_with
from sloshshaper.sweep.spec import SweepSpec

__all__ = ["Chunk", "SweepPlan", "plan_sweep", "resolve_shapers", "rig_with"]


def _draws(spec: SweepSpec) -> np.ndarray:
    """(n_samples, n_uncertain) uniform draws in [0, 1)."""
    from scipy.stats import qmc

    d = len(spec.uncertain)
    if d == 0:
        return np.zeros((1, 0))
    rng = np.random.default_rng(spec.seed)
    sampler = qmc.LatinHypercube(d, rng=rng) if spec.method == "lhs" else qmc.Sobol(d, scramble=True, rng=rng)
    return sampler.random(spec.samples)


@dataclass(frozen=True)
class Chunk:
    """One task: a run of consecutive cells and their parameter values.

    Parameters
    ----------
    index : int
        Chunk number (0-based).
    cells : (n,) int64 ndarray
        The cell indices.
    values : dict
        ``{"TABLE.FIELD": (n,) ndarray}``: every varied parameter of each cell, in its unit.
    """

    index: int
    cells: np.ndarray
    values: dict[str, np.ndarray]


@dataclass(frozen=True)
class SweepPlan:
    """Every cell's parameter values, the shapers, the chunks.

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        ``{"TABLE.FIELD": (n_cells,) ndarray}`` (grid axes and uncertain parameters).
    grid_index, sample_index : (n_cells,) int64 ndarray
        Each cell's grid point and draw.
    shapers : tuple of (str, Shaper)
        The shapers every cell simulates (``simulate``; ``family``: the designed one first), named.
    family : dict, optional
        ``family``: the design's record (:meth:`~sloshshaper.sweep.family.FamilyDesign.to_dict`).
    """

    spec: SweepSpec
    values: dict[str, np.ndarray]
    grid_index: np.ndarray
    sample_index: np.ndarray
    shapers: tuple
    family: dict | None = None

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return -(-self.spec.n_cells // self.spec.chunk_size)

    @property
    def n_moves(self) -> int:
        """Simulated moves in the whole sweep."""
        return self.spec.n_cells * self.spec.moves_per_cell

    def chunk(self, k: int) -> Chunk:
        """Chunk ``k`` (its cells and their values).

        Parameters
        ----------
        k : int

        Returns
        -------
        Chunk
        """
        lo = k * self.spec.chunk_size
        hi = min(lo + self.spec.chunk_size, self.spec.n_cells)
        return Chunk(
            k, np.arange(lo, hi, dtype=np.int64), {p: v[lo:hi].copy() for p, v in self.values.items()}
        )

    def n_rigs(self) -> int:
        """Distinct rigs (each needs its own liquid modes; the costly part of a small batch).

        Returns
        -------
        int
        """
        keys = [p for p in self.values if not _vectorized(self.spec.rig, p)]
        if not keys:
            return 1
        return int(np.unique(np.column_stack([self.values[p] for p in keys]), axis=0).shape[0])


def _vectorized(rig: Any, parameter: str) -> bool:
    """Whether the engine varies ``parameter`` inside one batched call (the DC motor's gain)."""
    return parameter == "controller.kp_v_per_m" and rig.axis.model == "dc-motor"


def _cell_values(spec: SweepSpec) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    grid = list(itertools.product(*[a.values for a in spec.axes])) if spec.axes else [()]
    g = np.repeat(np.arange(len(grid), dtype=np.int64), spec.n_samples)
    s = np.tile(np.arange(spec.n_samples, dtype=np.int64), len(grid))
    values: dict[str, np.ndarray] = {}
    gv = np.array(grid, dtype=float).reshape(len(grid), len(spec.axes))
    for j, a in enumerate(spec.axes):
        values[a.parameter] = gv[g, j]
    u = _draws(spec)
    for j, p in enumerate(spec.uncertain):
        base = values.get(p.parameter)
        if base is None:
            table, field = p.parameter.split(".")
            base = np.full(g.size, float(getattr(getattr(spec.rig, table), field)))
        values[p.parameter] = p.applied(base, p.distribution.ppf(u[s, j]))
    return values, g, s


def _check_rigs(spec: SweepSpec, values: dict[str, np.ndarray]) -> None:
    """Build the rig of every distinct combination once: a bad value is refused before any work."""
    if not values:
        return
    names = list(values)
    rows = np.unique(np.column_stack([values[p] for p in names]), axis=0)
    for row in rows:
        try:
            rig_with(spec.rig, dict(zip(names, row, strict=True)), spec.choices)
        except SloshshaperError as exc:
            shown = ", ".join(f"{n} = {_shown(spec, n, v)}" for n, v in zip(names, row, strict=True))
            raise SloshshaperError(f"a cell of the sweep is not a valid rig ({shown}): {exc}") from None


def _shown(spec: SweepSpec, name: str, v: float) -> str:
    c = spec.choices.get(name)
    return f"{v:.6g}" if c is None else repr(c[int(v)])


def resolve_shapers(spec: SweepSpec) -> tuple:
    """The named shapers of ``spec`` on its base rig (see :mod:`sloshshaper.sweep.spec`).

    Parameters
    ----------
    spec : SweepSpec

    Returns
    -------
    tuple of (str, Shaper)

    Raises
    ------
    SloshshaperError
        For an unknown family, or ``"recommended"`` when no candidate is feasible on the base rig.
    """
    from sloshshaper.shapers import make_shaper
    from sloshshaper.shapers.shaper import Shaper

    out = []
    modes = spec.rig.modes()
    f1, z1 = float(modes.frequencies_hz[0]), float(modes.damping_ratios[0])
    for s in spec.shapers:
        if isinstance(s, dict):
            out.append((s["name"], Shaper(s["amplitudes"], s["times_s"])))
        elif s == "unshaped":
            out.append(("unshaped", Shaper([1.0], [0.0])))
        elif s == "recommended":
            from sloshshaper.design.recommend import recommend

            rec = recommend(spec.rig, designed=False, progress=False)
            if rec.best is None:
                raise SloshshaperError(
                    f"no candidate is feasible on the base rig {spec.rig.name!r}: {rec.reason}"
                )
            out.append((f"recommended: {rec.best.name}", rec.best.shaper))
        else:
            out.append((f"{s.upper()} @ {f1:.3g} Hz", make_shaper(s, f1, z1)))
    names = [n for n, _ in out]
    if len(set(names)) != len(names):
        raise SloshshaperError(f"two shapers of the sweep have one name: {names}")
    return tuple(out)


def plan_sweep(
    spec: SweepSpec,
    shapers: tuple | None = None,
    family: dict | None = None,
    *,
    progress: bool | None = False,
) -> SweepPlan:
    """Every cell of ``spec``, checked, with the shapers resolved.

    Parameters
    ----------
    spec : SweepSpec
    shapers : tuple of (str, Shaper), optional
        Already resolved shapers (a resumed sweep reuses those of its store, the ``family``
        design among them); default :func:`resolve_shapers` (``family``: after the one shaper
        :func:`~sloshshaper.sweep.family.design_family` designs, in this process).
    family : dict, optional
        The ``family`` design's record that goes with ``shapers`` (from the store).
    progress : bool, optional
        The family design's progress bars (default off).

    Returns
    -------
    SweepPlan

    Raises
    ------
    SloshshaperError
        If a cell is not a valid rig (e.g. a fill at the wall height), or as :func:`resolve_shapers`.
    """
    values, g, s = _cell_values(spec)
    _check_rigs(spec, values)
    if shapers is None and spec.task == "family":
        from sloshshaper.sweep.family import design_family

        refs = resolve_shapers(spec)
        fam = design_family(SweepPlan(spec, values, g, s, refs), progress=progress)
        name = f"family design: {spec.design.upper()} over {fam.members} of {fam.cells} cells"
        if name in [n for n, _ in refs]:
            raise SloshshaperError(f"a shaper of the sweep is named {name!r}: rename it")
        shapers, family = ((name, fam.shaper), *refs), fam.to_dict()
    elif shapers is None:
        shapers = resolve_shapers(spec) if spec.task == "simulate" else ()
    return SweepPlan(spec, values, g, s, tuple(shapers), family)
