"""What every section is handed: the rig, the settings and the designs several sections share.

The shared designs — the first mode, the unshaped move, the ZV shaper by enumeration and the
deflection-limited design — are computed once, before any section, into a frozen
:class:`SharedDesigns`. Only those the requested sections need are computed, and a section reads
the same object whichever other sections run, so running a subset of the sections gives the same
numbers for them as the full report. A section never writes into it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.report.sections.common import NAME_DL, NAME_ZV

if TYPE_CHECKING:
    from sloshshaper.design.result import DesignResult
    from sloshshaper.report.settings import ReportSettings
    from sloshshaper.rig import Rig
    from sloshshaper.shapers.shaper import Shaper
    from sloshshaper.simulate.result import SimResult

__all__ = [
    "SHARED_NAMES",
    "DeflectionLimitedDesign",
    "SectionInput",
    "SharedDesigns",
    "compute_shared",
    "run_design",
    "simulate_move",
]

#: The shared designs a section may name in its ``needs``.
SHARED_NAMES = ("first_mode", "unshaped", "zv", "dl")


def simulate_move(
    rig: Rig, settings: ReportSettings, shaper: Shaper | None, *, keep_nodes: bool = False
) -> SimResult:
    """One closed-loop move of ``rig`` over the report's duration.

    Parameters
    ----------
    rig : Rig
        The rig.
    settings : ReportSettings
        Gives the duration.
    shaper : Shaper or None
        The shaper (None: the unshaped step).
    keep_nodes : bool
        Keep the elevation of every surface node.

    Returns
    -------
    SimResult
        The move.
    """
    from sloshshaper.simulate import simulate

    return simulate(rig, shaper, duration_s=settings.duration_s, keep_nodes=keep_nodes)


def run_design(
    rig: Rig, settings: ReportSettings, progress: Callable[[str], None], key: str, kind: str, **kw: Any
) -> DesignResult:
    """:func:`sloshshaper.design.design` with the report's seed and duration; says how long it took.

    Parameters
    ----------
    rig : Rig
        What every candidate is simulated on.
    settings : ReportSettings
        Gives the seed and the duration.
    progress : callable
        Told the time the design took.
    key : str
        The design's name in the progress line.
    kind : str
        Shaper family (``"zv"``, ``"zvd"``, ``"dl"``).
    **kw
        Passed to :func:`~sloshshaper.design.design` (method, population, fill, …).

    Returns
    -------
    DesignResult
        The design.
    """
    from sloshshaper.design import design

    t0 = time.perf_counter()
    r = design(
        rig,
        kind,
        seed=settings.seed,
        progress=False,
        robustness_points=0,
        duration_s=settings.duration_s,
        **kw,
    )
    progress(f"  design {key}: {time.perf_counter() - t0:.1f} s")
    return r


def zv_grid_design(
    rig: Rig, settings: ReportSettings, progress: Callable[[str], None], fill_m: float | None = None
) -> DesignResult:
    """The ZV shaper by enumeration (thesis §4.3) at the rig's fill or at ``fill_m``.

    Parameters
    ----------
    rig : Rig
        The rig.
    settings : ReportSettings
        Gives the grid steps.
    progress : callable
        Told the time the design took.
    fill_m : float, optional
        Design fill, m; default the rig's.

    Returns
    -------
    DesignResult
        With the residual surface.
    """
    key = "zv" if fill_m is None else f"zv@{fill_m:.6g}"
    extra = {} if fill_m is None else {"fill_m": fill_m}
    steps = (settings.zv_amplitude_step, settings.zv_time_step_s)
    return run_design(rig, settings, progress, key, "zv", method="grid", grid_steps=steps, **extra)


@dataclass(frozen=True)
class DeflectionLimitedDesign:
    """The DL design shown (thesis §4.5) and, when three impulses missed the limit, both tries.

    Parameters
    ----------
    result : DesignResult
        The design shown.
    retry : tuple of DesignResult or None
        ``(three-impulse, five-impulse)`` when the five-impulse design was run.
    designed_impulses : int
        The impulse count of the design shown.
    """

    result: DesignResult
    retry: tuple[DesignResult, DesignResult] | None
    designed_impulses: int

    @property
    def shaper(self) -> Shaper:
        """The DL shaper, named as the report names it."""
        return self.result.shaper.named(NAME_DL)


def _dl_design(
    rig: Rig, settings: ReportSettings, progress: Callable[[str], None]
) -> DeflectionLimitedDesign:
    lim = settings.dl_peak_limit_m
    ga = {
        "method": "ga",
        "peak_limit_m": lim,
        "pop_size": settings.ga_population,
        "generations": settings.ga_generations,
    }
    r = run_design(rig, settings, progress, "dl", "dl", **ga)
    retry = None
    if not r.feasible:  # the designer's own advice: more impulses; keep the design with the lower peak
        r5 = run_design(rig, settings, progress, "dl5", "dl", n_impulses=5, **ga)
        retry = (r, r5)
        if r5.feasible or r5.metrics["peak_slosh_m"] < r.metrics["peak_slosh_m"]:
            r = r5
    designed = 5 if retry is not None and r is retry[1] else 3
    return DeflectionLimitedDesign(result=r, retry=retry, designed_impulses=designed)


def _first_mode(rig: Rig) -> tuple[float, float]:
    modes = rig.modes()
    exc = np.asarray(modes.excited, dtype=bool)
    return float(np.asarray(modes.frequencies_hz)[exc][0]), float(np.asarray(modes.damping_ratios)[exc][0])


@dataclass(frozen=True)
class SharedDesigns:
    """The designs several sections read, computed once before any section.

    A field is None when no requested section needs it or when computing it failed
    (``failures`` then holds the message under its name in :data:`SHARED_NAMES`); the
    properties return the value or raise :class:`~sloshshaper.SloshshaperError` saying why not.

    Parameters
    ----------
    first_mode : tuple of float or None
        Frequency (Hz) and damping ratio of the first excited mode at the rig's fill.
    unshaped : SimResult or None
        The unshaped move at the rig's fill.
    zv : DesignResult or None
        The ZV shaper by enumeration at the rig's fill (sections 3, 7, 8).
    dl : DeflectionLimitedDesign or None
        The deflection-limited design (sections 5, 7, 8).
    failures : mapping of str to str
        Message of every shared design that raised.
    """

    first_mode: tuple[float, float] | None = None
    unshaped: SimResult | None = None
    zv: DesignResult | None = None
    dl: DeflectionLimitedDesign | None = None
    failures: Mapping[str, str] = field(default_factory=dict)

    def _present(self, name: str, value: Any) -> Any:
        if value is None:
            why = self.failures.get(name, "no requested section needed it")
            raise SloshshaperError(f"the shared design {name!r} was not computed: {why}")
        return value

    @property
    def first_mode_hz(self) -> float:
        """Frequency of the first excited slosh mode at the rig's fill, Hz."""
        return float(self._present("first_mode", self.first_mode)[0])

    @property
    def first_mode_damping(self) -> float:
        """Damping ratio of the first excited slosh mode."""
        return float(self._present("first_mode", self.first_mode)[1])

    @property
    def unshaped_run(self) -> SimResult:
        """The unshaped move at the rig's fill."""
        run: SimResult = self._present("unshaped", self.unshaped)
        return run

    @property
    def zv_design(self) -> DesignResult:
        """The ZV shaper by enumeration at the rig's fill (thesis §4.3)."""
        r: DesignResult = self._present("zv", self.zv)
        return r

    @property
    def zv_shaper(self) -> Shaper:
        """The enumerated ZV shaper, named as the report names it."""
        return self.zv_design.shaper.named(NAME_ZV)

    @property
    def dl_design(self) -> DeflectionLimitedDesign:
        """The deflection-limited design (thesis §4.5)."""
        d: DeflectionLimitedDesign = self._present("dl", self.dl)
        return d


def compute_shared(
    rig: Rig,
    settings: ReportSettings,
    needs: Collection[str],
    *,
    progress: Callable[[str], None],
    debug: bool = False,
) -> SharedDesigns:
    """Compute the shared designs named in ``needs``, once, before any section.

    Parameters
    ----------
    rig : Rig
        The rig of the report.
    settings : ReportSettings
        The report's settings.
    needs : collection of str
        A subset of :data:`SHARED_NAMES`.
    progress : callable
        Told the time each design took.
    debug : bool
        Let a design that raises raise; by default it is recorded in ``failures``
        (the sections that need it are then marked failed).

    Returns
    -------
    SharedDesigns
        Frozen.

    Raises
    ------
    SloshshaperError
        A name in ``needs`` that is not a shared design.
    """
    unknown = sorted(set(needs) - set(SHARED_NAMES))
    if unknown:
        raise SloshshaperError(f"unknown shared designs {unknown}; known: {list(SHARED_NAMES)}")
    makers: dict[str, Callable[[], Any]] = {
        "first_mode": lambda: _first_mode(rig),
        "unshaped": lambda: simulate_move(rig, settings, None),
        "zv": lambda: zv_grid_design(rig, settings, progress),
        "dl": lambda: _dl_design(rig, settings, progress),
    }
    done: dict[str, Any] = {}
    failures: dict[str, str] = {}
    for name in SHARED_NAMES:
        if name not in needs:
            continue
        try:
            done[name] = makers[name]()
        except Exception as exc:  # one failing design must not take the other sections down with it
            if debug:
                raise
            failures[name] = f"{type(exc).__name__}: {exc}"
    return SharedDesigns(failures=failures, **done)


@dataclass(frozen=True)
class SectionInput:
    """Everything a section reads: the rig, the settings and the shared designs.

    Parameters
    ----------
    rig : Rig
        The rig of the report.
    settings : ReportSettings
        The report's settings.
    is_thesis_lab : bool
        Show the thesis's numbers beside the report's.
    shared : SharedDesigns
        The designs several sections read.
    progress : callable
        Told what a section's own designs took.
    """

    rig: Rig
    settings: ReportSettings
    is_thesis_lab: bool
    shared: SharedDesigns
    progress: Callable[[str], None] = field(default=lambda _msg: None, compare=False, repr=False)

    @property
    def fill_m(self) -> float:
        """The rig's fill, m."""
        return float(self.rig.tank.fill_m)

    @property
    def max_fill_m(self) -> float:
        """Largest fill the sweeps use: 95 % of the wall height (the rig refuses a full tank)."""
        return 0.95 * float(self.rig.tank.wall_height_m)

    def normalized_fills(self, design_fill_m: float, lo: float = 0.5) -> np.ndarray:
        """Fills of a robustness sweep as multiples of ``design_fill_m`` (always with 1.0).

        Parameters
        ----------
        design_fill_m : float
            The fill the shaper was designed at, m.
        lo : float
            Smallest multiple (default 0.5).

        Returns
        -------
        (k,) ndarray
            Sorted, unique multiples from ``lo`` in steps of ``settings.fill_step`` up to
            ``settings.robust_fill_max`` or :attr:`max_fill_m` / ``design_fill_m``,
            whichever is smaller, rounded to 6 decimals, 1.0 included.
        """
        hi = min(self.settings.robust_fill_max, self.max_fill_m / design_fill_m)
        c = np.arange(lo, hi + 1e-9, self.settings.fill_step)
        return np.unique(np.round(np.r_[c, 1.0], 6))

    def simulate(
        self, shaper: Shaper | None, *, rig: Rig | None = None, keep_nodes: bool = False
    ) -> SimResult:
        """One move of the rig (or of ``rig``) with ``shaper`` (None: unshaped).

        Parameters
        ----------
        shaper : Shaper or None
            The shaper (None: the unshaped step).
        rig : Rig, optional
            Simulate this rig instead of the report's (e.g. at another fill).
        keep_nodes : bool
            Keep the elevation of every surface node (default False).

        Returns
        -------
        SimResult
            The closed-loop move over ``settings.duration_s`` (:func:`simulate_move`).
        """
        return simulate_move(self.rig if rig is None else rig, self.settings, shaper, keep_nodes=keep_nodes)

    def design(self, key: str, kind: str, **kw: Any) -> DesignResult:
        """A design only this section uses (see :func:`run_design`).

        Parameters
        ----------
        key : str
            The design's name in the progress line.
        kind : str
            Shaper family (``"zv"``, ``"zvd"``, ``"dl"``).
        **kw
            Passed to :func:`~sloshshaper.design.design` (method, population, fill, …).

        Returns
        -------
        DesignResult
            The design, with the report's seed and duration.
        """
        return run_design(self.rig, self.settings, self.progress, key, kind, **kw)

    def zv_design(self, fill_m: float | None = None) -> DesignResult:
        """The ZV shaper by enumeration at ``fill_m`` (a design only this section uses).

        Parameters
        ----------
        fill_m : float, optional
            Design fill, m; default the rig's.

        Returns
        -------
        DesignResult
            The grid design (:func:`zv_grid_design`), with its residual surface.
        """
        return zv_grid_design(self.rig, self.settings, self.progress, fill_m)
