"""How many sloshing modes a simulation keeps: by convergence, or a cut-off whose effect is measured.

The liquid models give many excited modes (20 on the 20×20 FE mesh before the
antisymmetry filter, 10 of them excited); every one kept costs engine time, and a
fixed cut-off can drop modes that matter: the 10 Hz cut-off of the lab rig changed the
residual slosh of an optimized ZV by about 7 % (issue 13), against DESIGN.md's "< 1 %".
So the mode set is chosen in one of two ways, by ``rig.liquid``:

- **converged** (``max_frequency_hz`` None and ``max_modes`` None, the default): the
  *design move* (the rig's own move — ``rig.command.profile()`` or its step — shaped by
  the given shaper, on the rig's axis, over the automatic or the rig's horizon) is
  simulated with the lowest ``n = 1, 2, …`` excited modes; the set is the first ``n``
  for which the move with ``n + 1`` modes changes both the residual slosh and the peak
  slosh by less than ``tol`` (1 %) relative to the move with ``n``:

      |R(n+1) − R(n)| ≤ tol·R(n)   and   |P(n+1) − P(n)| ≤ tol·P(n).

  Both runs of a pair use one time step (the one ``n + 1`` modes need), so the
  comparison measures the modes, not the grid. When no ``n`` below the model's count
  passes, an FE model is refined along the tank's length (:data:`MESH_REFINEMENTS`)
  and searched again; when even that runs out, every excited mode of the finest mesh is
  kept and the result says it did not converge.
- **a cut-off** (``max_frequency_hz`` given, e.g. thesis-lab's 10 Hz, or ``max_modes``
  given): the set is the cut-off's, and :func:`cutoff_effect` measures what one more
  mode would change, so outputs can print it ("cut-off 10 Hz, 6 modes: one more mode
  changes the residual by 0.1 %, the peak by 0.6 %").

:func:`with_mode_set` is the hook the entry points call: it returns the rig with its
mode count fixed (``liquid.max_modes`` set) when the set is converged, the rig itself
otherwise. The rig layer cannot import the simulator, so :meth:`Rig.modes` alone keeps
every excited mode when nothing is fixed — correct, only slower.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import SloshshaperError, check_in_range
from sloshshaper.rig.rig import Rig
from sloshshaper.simulate.horizon import horizon_s

if TYPE_CHECKING:
    from sloshshaper.shapers.shaper import Shaper

__all__ = [
    "DEFAULT_TOLERANCE", "MESH_REFINEMENTS", "ModeSet", "apply_mode_set", "converged_mode_count",
    "cutoff_effect", "with_mode_set",
]

#: Relative change of the residual and of the peak slosh below which one more mode is
#: "no change" (DESIGN.md "Liquid": adding a mode changes the residual by < 1 %).
DEFAULT_TOLERANCE = 0.01


@dataclass(frozen=True)
class ModeSet:
    """The mode set of a rig's design move and what one more mode would change.

    Parameters
    ----------
    count : int
        Modes kept.
    available : int
        Excited modes the liquid model has at this fill (no cut-off).
    rule : {"converged", "cut-off", "count"}
        How ``count`` was chosen: by convergence, by ``liquid.max_frequency_hz``, by
        ``liquid.max_modes``.
    cutoff_hz : float or None
        The frequency cut-off, Hz (``rule == "cut-off"``), else None.
    top_frequency_hz : float
        Frequency of the highest kept mode, Hz.
    residual_m, peak_m : float
        Residual and peak slosh of the design move with ``count`` modes, m.
    residual_change, peak_change : float or None
        Relative change of the residual and of the peak when one more mode is kept
        (``|R(n+1) − R(n)| / R(n)``); None when every mode is already kept.
    tol : float
        The convergence tolerance (relative).
    converged : bool
        Both changes within ``tol`` (False too when no further mode exists to check).
    mesh : (int, int) or None, optional
        The FE mesh of the set (refined along the length when the rig's ran out of
        modes, :data:`MESH_REFINEMENTS`); None for the analytic model.

    Examples
    --------
    >>> s = ModeSet(3, 10, "cut-off", 10.0, 6.3, 0.0037, 0.03, 0.071, 0.004, 0.01, False)
    >>> s.describe()
    'cut-off 10 Hz, 3 modes: one more mode changes the residual by 7.1 %, the peak by 0.4 %'
    """

    count: int
    available: int
    rule: str
    cutoff_hz: float | None
    top_frequency_hz: float
    residual_m: float
    peak_m: float
    residual_change: float | None
    peak_change: float | None
    tol: float
    converged: bool
    mesh: tuple[int, int] | None = None

    def describe(self) -> str:
        """The mode set in one line, e.g. ``"converged, 4 modes (to 7.61 Hz): …"``.

        Returns
        -------
        str
            The rule, the count and the measured change one more mode makes.
        """
        if self.rule == "cut-off":
            head = f"cut-off {self.cutoff_hz:g} Hz, {self.count} modes"
        elif self.rule == "count":
            head = f"{self.count} modes (liquid.max_modes)"
        else:
            mesh = "" if self.mesh is None else f", FE mesh {self.mesh[0]}×{self.mesh[1]}"
            head = (f"converged to {self.tol * 100:g} %, {self.count} modes "
                    f"(to {self.top_frequency_hz:.3g} Hz{mesh})")
        if self.residual_change is None:
            return f"{head}: every excited mode of the liquid model is kept"
        def pct(change: float) -> str:
            return "an undefined amount (the move does not settle)" if math.isnan(change) else (
                f"{change * 100:.2g} %")

        tail = f"one more mode changes the residual by {pct(self.residual_change)}, " \
               f"the peak by {pct(self.peak_change)}"
        if self.rule == "converged" and not self.converged:
            tail += " (not converged: the liquid model has no further mode)"
        return f"{head}: {tail}"

    def to_dict(self) -> dict[str, object]:
        """JSON-ready fields (``describe`` included as ``"text"``).

        Returns
        -------
        dict
            Every field (a NaN change, from a move that does not settle, as None), and ``text``.
        """
        fields = {k: (None if isinstance(v, float) and math.isnan(v) else v)  # NaN: the move does not settle
                  for k, v in dataclasses.asdict(self).items()}
        return {**fields, "text": self.describe()}


def _shaper_key(shaper: Shaper | None) -> tuple | None:
    if shaper is None:
        return None
    return (tuple(float(a) for a in shaper.amplitudes), tuple(float(t) for t in shaper.times_s))


def _with_count(rig: Rig, n: int) -> Rig:
    return rig.with_liquid(max_frequency_hz=None, max_modes=int(n))


def _metrics(rig: Rig, shaper: Shaper | None, n: int, dt_rig: Rig, duration_s: float) -> tuple[float, float]:
    """(residual, peak) slosh of the design move with ``n`` modes on the step of ``dt_rig``, m."""
    from sloshshaper.simulate.grid import choose_step
    from sloshshaper.simulate.simulator import simulate

    r = _with_count(rig, n)
    h = choose_step(dt_rig)
    res = simulate(r, shaper, command=rig.command.profile(), duration_s=duration_s, dt_s=h)
    return float(res.residual_slosh_m), float(res.peak_slosh_m)


def _change(a: float, b: float) -> float:
    return abs(b - a) / abs(a) if a != 0.0 else (0.0 if b == 0.0 else math.inf)


def _available(rig: Rig) -> int:
    return int(rig.with_liquid(max_frequency_hz=None, max_modes=None).modes().count)


@functools.lru_cache(maxsize=128)
def _converged(rig: Rig, key: tuple | None, tol: float) -> ModeSet:
    from sloshshaper.shapers.shaper import Shaper

    shaper = None if key is None else Shaper(np.array(key[0]), np.array(key[1]),
                                             allow_negative=bool(min(key[0]) < 0.0))
    profile = rig.command.profile()
    found = None
    for model in _meshes(rig):
        total = _available(model)
        duration = horizon_s(_with_count(model, total), shaper=shaper, profile=profile)
        for n in range(1, total):
            step_rig = _with_count(model, n + 1)  # the pair shares the step n + 1 modes need
            now = _metrics(model, shaper, n, step_rig, duration)
            nxt = _metrics(model, shaper, n + 1, step_rig, duration)
            dr, dp = _change(now[0], nxt[0]), _change(now[1], nxt[1])
            if dr <= tol and dp <= tol:
                return _result(model, n, total, "converged", now, dr, dp, tol, True)
        found = (model, total, _metrics(model, shaper, total, _with_count(model, total), duration))
    model, total, last = found  # type: ignore[misc]
    return _result(model, total, total, "converged", last, None, None, tol, False)


#: Times the FE mesh is refined along the tank's length (elements doubled) when its
#: excited modes run out before the mode set converges: the upper modes of a coarse
#: mesh are polluted by discretisation (on the lab tank's 20×20 mesh each of the last
#: modes still adds 1.5 % to an optimized ZV's residual; on 40×20 the increments fall
#: below 1 % from the 8th mode on, the analytic model's behaviour).
MESH_REFINEMENTS = 2


def _meshes(rig: Rig) -> list[Rig]:
    """The rig, then (FE only) with the elements along L doubled, :data:`MESH_REFINEMENTS` times."""
    out = [rig]
    if rig.liquid.model == "fe" and rig.tank.container is None:  # a container has its own section mesh
        nx, ny = rig.liquid.mesh
        out += [rig.with_liquid(mesh=(nx * 2 ** k, ny)) for k in range(1, MESH_REFINEMENTS + 1)]
    return out


def _result(
    rig: Rig, n: int, total: int, rule: str, metrics: tuple[float, float], dr: float | None,
    dp: float | None, tol: float, converged: bool,
) -> ModeSet:
    modes = _with_count(rig, n).modes()
    cutoff = rig.liquid.max_frequency_hz if rule == "cut-off" else None
    return ModeSet(
        count=int(n), available=int(total), rule=rule, cutoff_hz=None if cutoff is None else float(cutoff),
        top_frequency_hz=float(modes.frequencies_hz[-1]), residual_m=metrics[0], peak_m=metrics[1],
        residual_change=dr, peak_change=dp, tol=float(tol), converged=bool(converged),
        mesh=tuple(rig.liquid.mesh)  # type: ignore[arg-type]
        if rig.liquid.model == "fe" and rig.tank.container is None else None,
    )


def _check_rig(rig: Rig) -> None:
    if not isinstance(rig, Rig):
        raise SloshshaperError(f"the mode set needs a Rig, got {type(rig).__name__}")


def converged_mode_count(rig: Rig, shaper: Shaper | None = None, tol: float = DEFAULT_TOLERANCE) -> ModeSet:
    """The fewest modes for which one more changes the design move's residual and peak by < ``tol``.

    The rule is the module docstring's; the cut-off of ``rig.liquid`` (if any) is ignored:
    every excited mode of the liquid model is a candidate. Cached per (rig, shaper, tol).

    Parameters
    ----------
    rig : Rig
        The set-up; its own move (``rig.command``: step or profile) on its axis is the design move.
    shaper : Shaper, optional
        Shaper applied to the move (None: the unshaped move).
    tol : float, default 0.01
        Relative tolerance on the change of the residual and of the peak slosh, in (0, 1).

    Returns
    -------
    ModeSet
        ``rule == "converged"``; ``converged`` False when even the model's last mode changed
        the move by more than ``tol`` (then every mode is kept).

    Raises
    ------
    SloshshaperError
        If ``rig`` is not a Rig, ``tol`` is outside (0, 1), or the design move cannot be simulated.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> s = converged_mode_count(preset("thesis-lab"))
    >>> s.converged, s.count <= s.available
    (True, True)
    """
    _check_rig(rig)
    tol = check_in_range("tol", tol, 0.0, 1.0, lo_open=True, hi_open=True)
    return _converged(rig, _shaper_key(shaper), float(tol))


def cutoff_effect(rig: Rig, shaper: Shaper | None = None) -> ModeSet:
    """What one more mode than ``rig``'s mode set changes in its design move.

    With a cut-off (``liquid.max_frequency_hz`` or ``liquid.max_modes``) the kept set is
    the cut-off's and the move is simulated again with one more excited mode (on the
    step the larger set needs); a converged rig gives :func:`converged_mode_count`.

    Parameters
    ----------
    rig : Rig
        The set-up and its design move (module docstring).
    shaper : Shaper, optional
        Shaper applied to the move (None: unshaped).

    Returns
    -------
    ModeSet
        ``rule`` ``"cut-off"`` or ``"count"`` with the measured changes (None when the cut-off
        already keeps every excited mode), or the converged set.

    Raises
    ------
    SloshshaperError
        If ``rig`` is not a Rig or the move cannot be simulated.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> e = cutoff_effect(preset("thesis-lab"))
    >>> e.rule, e.cutoff_hz, e.count
    ('cut-off', 10.0, 6)
    """
    _check_rig(rig)
    liquid = rig.liquid
    if liquid.max_frequency_hz is None and liquid.max_modes is None:
        return converged_mode_count(rig, shaper)
    return _cutoff(rig, _shaper_key(shaper))


@functools.lru_cache(maxsize=128)
def _cutoff(rig: Rig, key: tuple | None) -> ModeSet:
    from sloshshaper.shapers.shaper import Shaper

    shaper = None if key is None else Shaper(np.array(key[0]), np.array(key[1]),
                                             allow_negative=bool(min(key[0]) < 0.0))
    rule = "cut-off" if rig.liquid.max_frequency_hz is not None else "count"
    n = int(rig.modes().count)
    total = _available(rig)
    more = min(n + 1, total)
    duration = horizon_s(_with_count(rig, more), shaper=shaper, profile=rig.command.profile())
    now = _metrics(rig, shaper, n, _with_count(rig, more), duration)
    if n >= total:
        return _result(rig, n, total, rule, now, None, None, DEFAULT_TOLERANCE, False)
    nxt = _metrics(rig, shaper, more, _with_count(rig, more), duration)
    dr, dp = _change(now[0], nxt[0]), _change(now[1], nxt[1])
    return _result(rig, n, total, rule, now, dr, dp, DEFAULT_TOLERANCE,
                   dr <= DEFAULT_TOLERANCE and dp <= DEFAULT_TOLERANCE)


def with_mode_set(rig: Rig, shaper: Shaper | None = None, tol: float = DEFAULT_TOLERANCE) -> Rig:
    """``rig`` with its mode count fixed by convergence, or ``rig`` itself when it has a cut-off.

    The hook of the simulate and design entry points (module docstring): a rig whose
    ``liquid.max_frequency_hz`` and ``liquid.max_modes`` are both None gets
    ``liquid.max_modes`` = :func:`converged_mode_count` ``(rig, shaper, tol).count``.

    Parameters
    ----------
    rig : Rig
        The set-up.
    shaper : Shaper, optional
        Shaper of the design move (None: unshaped).
    tol : float, default 0.01
        Relative convergence tolerance.

    Returns
    -------
    Rig
        The rig with a fixed mode set.

    Raises
    ------
    SloshshaperError
        As :func:`converged_mode_count`.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> lab = preset("thesis-lab")
    >>> with_mode_set(lab) is lab
    True
    """
    _check_rig(rig)
    if rig.liquid.max_frequency_hz is not None or rig.liquid.max_modes is not None:
        return rig
    return apply_mode_set(rig, converged_mode_count(rig, shaper, tol))


def apply_mode_set(rig: Rig, mode_set: ModeSet) -> Rig:
    """``rig`` keeping exactly the modes of ``mode_set`` (its count and FE mesh), no cut-off.

    Parameters
    ----------
    rig : Rig
        The set-up.
    mode_set : ModeSet
        A set from :func:`converged_mode_count`.

    Returns
    -------
    Rig
        ``liquid.max_modes`` = ``mode_set.count``, ``liquid.max_frequency_hz`` None, and the
        set's mesh.
    """
    fixed = _with_count(rig, mode_set.count)
    if mode_set.mesh is None or mode_set.mesh == tuple(rig.liquid.mesh):
        return fixed
    return fixed.with_liquid(mesh=mode_set.mesh)
