"""What :func:`sloshshaper.analysis.fit.fit` returns: the tuned rig, estimates and conditioning."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sloshshaper._repr import short_repr

if TYPE_CHECKING:
    from sloshshaper.liquid.modes import SloshModes
    from sloshshaper.rig import Rig

__all__ = ["Estimate", "FitResult"]


@dataclass(frozen=True)
class Estimate:
    """One fitted parameter: value, standard error, start value and bounds (physical units)."""

    name: str
    value: float
    stderr: float
    start: float
    lo: float
    hi: float
    at_bound: bool

    @property
    def relative_stderr(self) -> float:
        return self.stderr / abs(self.value) if self.value else math.inf

    def to_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "stderr": self.stderr if math.isfinite(self.stderr) else None,
            "start": self.start,
            "bounds": [self.lo, self.hi],
            "at_bound": self.at_bound,
        }


@dataclass(frozen=True, eq=False, repr=False)
class FitResult:
    """Outcome of :func:`fit`: the tuned rig, estimates, costs and conditioning.

    ``rig`` holds every fitted parameter (``freq_scale`` as ``rig.liquid.frequency_scale``):
    simulating it — or the file :meth:`to_toml` writes — reproduces the fitted model.

    Parameters
    ----------
    rig : Rig
        The tuned rig (named ``"<start>-fitted"``).
    start_rig : Rig
        The rig the fit started from.
    estimates : dict of str to Estimate
        Each fitted parameter by name, in physical units.
    cost_before, cost_after : float
        Half the sum of squared weighted residuals at the start and at the solution.
    correlation : (p, p) ndarray
        Correlation matrix of the estimates (NaN rows for a parameter without information).
    condition_number : float
        Condition number of the column-normalised Jacobian (inf when not identifiable).
    n_residuals : int
        Residuals in the least-squares problem.
    nfev : int
        Residual evaluations of the optimiser.
    success : bool
        Whether the optimiser reported convergence.
    message : str
        The optimiser's message.
    runs : tuple of str
        Labels of the runs fitted.
    rms_before, rms_after : dict, optional
        Per run label, ``x_rms_m`` (and ``level_rms_m`` for a run with liquid), m, at the
        start and after the fit.
    notes : tuple of str, optional
        The runs' set-up notes, then the estimates on a bound or not identifiable.
    njev : int, optional
        Jacobian evaluations (each one finite-difference step per parameter).
    """

    rig: Rig
    start_rig: Rig
    estimates: dict[str, Estimate]
    cost_before: float
    cost_after: float
    correlation: np.ndarray
    condition_number: float
    n_residuals: int
    nfev: int
    success: bool
    message: str
    runs: tuple[str, ...]
    rms_before: dict = field(default_factory=dict)
    rms_after: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    njev: int = 0

    def __repr__(self) -> str:
        return short_repr(
            self,
            params=self.params,
            runs=len(self.runs),
            cost_before=self.cost_before,
            cost_after=self.cost_after,
            success=self.success,
            nfev=self.nfev,
        )

    @property
    def model_evaluations(self) -> int:
        """Residual evaluations including those of the finite-difference Jacobians."""
        return self.nfev + self.njev * len(self.estimates)

    @property
    def params(self) -> tuple[str, ...]:
        return tuple(self.estimates)

    @property
    def freq_scale(self) -> float:
        """The tuned rig's ``liquid.frequency_scale`` (1 unless fitted or set in the start rig)."""
        return float(self.rig.liquid.frequency_scale)

    def modes_for(self, rig: Rig | None = None) -> SloshModes:
        """The fitted model's modes for ``rig`` (default the tuned rig): ``rig.modes()``.

        Parameters
        ----------
        rig : Rig, optional
            Whose modes; default :attr:`rig`.

        Returns
        -------
        SloshModes
            Its liquid model's modes at its fill.
        """
        return (self.rig if rig is None else rig).modes()

    def first_frequency_hz(self) -> float:
        """First excited slosh frequency of the fitted model at the tuned rig's fill, Hz.

        Returns
        -------
        float
            The frequency of the first mode lateral motion excites, Hz.
        """
        m = self.modes_for()
        return float(np.asarray(m.frequencies_hz)[np.asarray(m.excited)][0])

    def to_dict(self) -> dict[str, Any]:
        """The ``sloshshaper fit --json`` object.

        Returns
        -------
        dict
            Estimates, costs, RMS errors, first frequency, conditioning and correlation,
            evaluation counts, success, message, runs and notes, as plain JSON (non-finite
            values as None).
        """
        return {
            "estimates": {k: e.to_dict() for k, e in self.estimates.items()},
            "cost_before": self.cost_before,
            "cost_after": self.cost_after,
            "rms_before": self.rms_before,
            "rms_after": self.rms_after,
            "first_frequency_hz": self.first_frequency_hz(),
            "condition_number": self.condition_number if math.isfinite(self.condition_number) else None,
            "correlation": {
                "params": list(self.estimates),
                "matrix": [[float(v) if math.isfinite(v) else None for v in row] for row in self.correlation],
            },
            "n_residuals": self.n_residuals,
            "nfev": self.nfev,
            "njev": self.njev,
            "model_evaluations": self.model_evaluations,
            "success": self.success,
            "message": self.message,
            "runs": list(self.runs),
            "notes": list(self.notes),
        }

    def to_toml(self) -> str:
        """The tuned rig as TOML (:func:`sloshshaper.io.config.rig_to_toml`), estimates in the header.

        Every fitted parameter is a key of the file (``freq_scale`` is ``[liquid]
        frequency_scale``), written at full precision, so ``simulate --config`` and
        ``design --config`` on it use the fitted model.

        Returns
        -------
        str
            The TOML text: comment lines with the runs and estimates, then the rig.
        """
        from sloshshaper.io.config import rig_to_toml, toml_comment

        text = rig_to_toml(self.rig)
        head = ["# " + toml_comment("tuned by `sloshshaper fit` on: " + ", ".join(self.runs))]
        for k, e in self.estimates.items():
            err = f"{e.stderr:.2g}" if math.isfinite(e.stderr) else "n/a (not identifiable)"
            head.append(f"#   {k} = {e.value:.6g} ± {err}")
        return "\n".join(head) + "\n" + text
