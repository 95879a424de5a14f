"""Frozen, validated parameter objects of the cart rig (thesis §2.2, §2.4, appendix A).

Each object checks its values when built and raises
:class:`~sloshshaper.SloshshaperError` naming the field, the value and the accepted
range. They are plain frozen dataclasses, so ``dataclasses.replace(obj, field=...)``
returns a validated copy.

SI units throughout: Ω, V·s/rad, m, kg, s, V, V/m, kg/m³.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sloshshaper._errors import (
    SloshshaperError,
    check_finite,
    check_in_range,
    check_nonnegative,
    check_positive,
)
from sloshshaper.liquid.tank import Tank

if TYPE_CHECKING:
    from sloshshaper.liquid.modes import SloshModes

__all__ = ["Cart", "Command", "Controller", "Friction", "Liquid", "Motor", "Tank"]

# The tank (sizes, fill, density) is the liquid package's value object, reused here.

GRAVITY = 9.81  # m/s², the thesis value
#: Accepted motor constants C1 (N/V) and C2 (N·s/m) derived from the [motor] table: 1e-12 to
#: 1e12 (the thesis motor: C1 1.55, C2 7.7); beyond, they overflowed (Km 1e160, r 1e308)
#: or divided by zero (r 1e-308) in tracebacks, or made the simulation run for ever.
MOTOR_CONSTANT_RANGE = (1e-12, 1e12)


def _set(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class Motor:
    """DC motor with gearbox and pinion driving the cart (thesis eq. 2-1 to 2-3).

    The force on the cart is ``F_motor = C1·V − C2·ẋ`` with the tuned constants

    .. math:: C_1 = t_1 \\frac{K_m K_g}{R_m r}, \\qquad C_2 = t_2 \\frac{K_m^2 K_g^2}{R_m r^2}

    (thesis §3.2.1: C1 lowered by 10 %, C2 raised by 10 %, appendix A).

    Parameters
    ----------
    rm_ohm : armature resistance R_m, Ω.
    km_v_s_per_rad : back-emf (= torque) constant K_m, V·s/rad.
    kg : gearbox ratio K_g (dimensionless).
    pinion_radius_m : output pinion radius r, m.
    t1, t2 : volt and back-emf tuning factors (dimensionless, > 0).

    Raises
    ------
    SloshshaperError
        If a constant is not finite and > 0 (the message names the field, e.g. ``motor.rm_ohm``).

    Examples
    --------
    >>> m = Motor(2.6, 0.00767, 3.7, 0.00635, 0.9, 1.1)
    >>> round(m.c1_n_per_v, 4), round(m.c2_n_s_per_m, 4)
    (1.547, 8.4502)
    """

    rm_ohm: float
    km_v_s_per_rad: float
    kg: float
    pinion_radius_m: float
    t1: float = 1.0
    t2: float = 1.0

    def __post_init__(self) -> None:
        _set(self, "rm_ohm", check_positive("motor.rm_ohm", self.rm_ohm, "ohm"))
        _set(self, "km_v_s_per_rad", check_positive("motor.km_v_s_per_rad", self.km_v_s_per_rad))
        _set(self, "kg", check_positive("motor.kg", self.kg))
        _set(self, "pinion_radius_m", check_positive("motor.pinion_radius_m", self.pinion_radius_m, "m"))
        _set(self, "t1", check_positive("motor.t1", self.t1))
        _set(self, "t2", check_positive("motor.t2", self.t2))
        try:
            derived = (("C1 = t1·Km·Kg/(Rm·r)", self.c1_n_per_v, "N/V"),
                       ("C2 = t2·Km²·Kg²/(Rm·r²)", self.c2_n_s_per_m, "N·s/m"))
        except (OverflowError, ZeroDivisionError):
            derived = (("C1 or C2", math.inf, "(overflow)"),)
        lo, hi = MOTOR_CONSTANT_RANGE
        for what, v, unit in derived:
            if not lo <= v <= hi:
                raise SloshshaperError(
                    f"the motor constants give {what} = {v:.6g} {unit}, outside [{lo:g}, {hi:g}]; check "
                    "rm_ohm, km_v_s_per_rad, kg, pinion_radius_m, t1, t2 (thesis: C1 1.55 N/V, C2 7.7 N·s/m)"
                )

    @property
    def c1_n_per_v(self) -> float:
        """C1 = t1·Km·Kg/(Rm·r), N/V."""
        return self.t1 * self.km_v_s_per_rad * self.kg / (self.rm_ohm * self.pinion_radius_m)

    @property
    def c2_n_s_per_m(self) -> float:
        """C2 = t2·Km²·Kg²/(Rm·r²), N·s/m (back-emf damping)."""
        return self.t2 * (self.km_v_s_per_rad * self.kg) ** 2 / (self.rm_ohm * self.pinion_radius_m**2)

    # short aliases used in formulas
    @property
    def C1(self) -> float:
        """Alias of :attr:`c1_n_per_v`."""
        return self.c1_n_per_v

    @property
    def C2(self) -> float:
        """Alias of :attr:`c2_n_s_per_m`."""
        return self.c2_n_s_per_m


@dataclass(frozen=True)
class Cart:
    """The cart (without the liquid): its mass, kg (thesis appendix A: 0.815 kg).

    Parameters
    ----------
    mass_kg : float
        Cart mass without the liquid, kg (> 0).

    Raises
    ------
    SloshshaperError
        If ``mass_kg`` is not finite and > 0.
    """

    mass_kg: float

    def __post_init__(self) -> None:
        _set(self, "mass_kg", check_positive("cart.mass_kg", self.mass_kg, "kg"))


@dataclass(frozen=True)
class Friction:
    """Coulomb and static (stick–slip) friction of the cart (thesis eq. 2-6 and §2.2).

    Sliding: ``F_friction = μ·N·sign(ẋ)``. Sticking: when ``|ẋ| < stick_velocity_m_per_s``
    and the applied force ``|F_motor + F_slosh| < μ_s·N`` the cart sticks
    (ẋ = ẍ = 0) until the applied force exceeds ``μ_s·N``. N = (M_cart + m_liquid)·g.

    Parameters
    ----------
    mu : Coulomb coefficient μ (≥ 0; 0 switches friction off).
    mu_static : static limit coefficient μ_s ≥ μ; None (default) means μ_s = μ
        (appendix A gives one coefficient).
    stick_velocity_m_per_s : velocity threshold below which the cart may stick, m/s.

    Raises
    ------
    SloshshaperError
        If ``mu``, ``mu_static`` or ``stick_velocity_m_per_s`` is not finite and >= 0, or
        ``mu_static < mu``.
    """

    mu: float = 0.0
    mu_static: float | None = None
    stick_velocity_m_per_s: float = 0.025

    def __post_init__(self) -> None:
        mu = check_nonnegative("friction.mu", self.mu)
        _set(self, "mu", mu)
        if self.mu_static is not None:
            mus = check_nonnegative("friction.mu_static", self.mu_static)
            if mus < mu:
                raise SloshshaperError(
                    f"friction.mu_static must be >= friction.mu = {mu:.6g}, got {mus:.6g}"
                )
            _set(self, "mu_static", mus)
        _set(
            self,
            "stick_velocity_m_per_s",
            check_nonnegative("friction.stick_velocity_m_per_s", self.stick_velocity_m_per_s, "m/s"),
        )

    @property
    def static_coefficient(self) -> float:
        """μ_s (μ when not given)."""
        return self.mu if self.mu_static is None else float(self.mu_static)

    @property
    def enabled(self) -> bool:
        """False when both coefficients are zero."""
        return self.mu > 0.0 or self.static_coefficient > 0.0


#: Largest controller gain, V/m: at 1e7 V/m a 0.5 µm position error already demands 5 V, and
#: above it the loop is a bang-bang switch the engine cannot resolve (1e9 V/m exhausted its
#: switching events; 1e308 never ended a move).
MAX_KP_V_PER_M = 1e7
#: Longest discrete controller period, s (a controller updating less often than every 10 s
#: does not hold a position; 1e308 overflowed the time grid).
MAX_SAMPLE_PERIOD_S = 10.0


@dataclass(frozen=True)
class Controller:
    """Proportional position controller V = Kp·(x_d − x), saturated at ±V_sat (thesis eq. 2-16).

    Parameters
    ----------
    kp_v_per_m : proportional gain, V/m, in (0, MAX_KP_V_PER_M].
    saturation_v : saturation voltage, V (> 0; ``math.inf`` switches saturation off).
    sample_period_s : None (default, continuous controller as in the thesis's numerical
        model) or the period of a discrete controller whose voltage is held (ZOH), s.

    Raises
    ------
    SloshshaperError
        If ``kp_v_per_m`` is not in (0, 1e7] V/m, ``saturation_v`` is not a real number > 0
        (inf allowed), or ``sample_period_s`` is given and not in (0, 10] s.
    """

    kp_v_per_m: float
    saturation_v: float = 5.0
    sample_period_s: float | None = None

    def __post_init__(self) -> None:
        kp = check_in_range("controller.kp_v_per_m", self.kp_v_per_m, 0.0, MAX_KP_V_PER_M,
                            lo_open=True, unit="V/m")
        _set(self, "kp_v_per_m", kp)
        try:
            sat = float(self.saturation_v)
        except (TypeError, ValueError):
            raise SloshshaperError(
                f"controller.saturation_v must be a real number, got {self.saturation_v!r}"
            ) from None
        if math.isnan(sat) or sat <= 0:
            raise SloshshaperError(f"controller.saturation_v must be > 0 V (or inf), got {sat:.6g}")
        _set(self, "saturation_v", sat)
        if self.sample_period_s is not None:
            _set(
                self,
                "sample_period_s",
                check_in_range("controller.sample_period_s", self.sample_period_s, 0.0,
                               MAX_SAMPLE_PERIOD_S, lo_open=True, unit="s"),
            )

    @property
    def saturates(self) -> bool:
        """True when the saturation voltage is finite."""
        return math.isfinite(self.saturation_v)


_MODELS = ("fe", "analytic")


@dataclass(frozen=True)
class Liquid:
    """The liquid and how its sloshing is modelled.

    Parameters
    ----------
    zeta_k_s : stiffness-proportional damping ζ_K, s (thesis eq. 2-19, §3.2.2: 0.0025 s);
        modal ratios ζ_n = ζ_K·ω_n/2. Ignored when ``damping_ratio`` is given.
    damping_ratio : None or one modal damping ratio ζ for every mode, in [0, 1).
    model : ``"fe"`` (Q4 finite elements, thesis §2.3.2) or ``"analytic"`` (potential theory).
    mesh : (elements along L, elements along the depth) of the FE model.
    max_frequency_hz : keep the excited modes up to this frequency, Hz (a cut-off whose
        effect :func:`sloshshaper.simulate.modeset.cutoff_effect` measures); None (default)
        means *converged*: the simulate and design entry points keep the fewest modes such
        that one more changes the residual and the peak slosh of the design move by < 1 %
        (:func:`sloshshaper.simulate.modeset.with_mode_set`). The rig layer itself, which
        cannot simulate, then keeps every excited mode of the liquid model.
    max_modes : None or keep at most this many excited modes.
    frequency_scale : multiplier s on the model's slosh frequencies (dimensionless, > 0;
        default 1 = the model as computed), as identified by ``sloshshaper fit`` from
        recorded runs (the thesis saw the measured period drift from the model's, §3.2.2).
        It scales the *retained* modes (the selection by ``max_frequency_hz`` and
        ``max_modes`` is made on the unscaled model) and keeps each mode's sloshing mass
        m_n, wall participation Γ_n and shape, so the mass balance holds (a steady
        acceleration still pulls with the whole liquid mass) and the force coefficients
        m_n ω_n²/Γ_n follow the scaled ω_n. Keeping Γ_n is what a gravity s²·g would do
        (ω_n² ∝ g, Γ_n independent of g): the quasi-static wall rise Σ Γ_n/ω_n² becomes
        a·L/(2g·s²).
        Damping is applied to the scaled frequencies: with ζ_K the modal ratios are
        ζ_n = ζ_K·(s·ω_n)/2 (the fit identifies the physical frequency, and C = ζ_K·K
        scales with the stiffness it damps); a ``damping_ratio`` stays as given.
        See :meth:`apply_to`.
    damping_on_cart : the modes' damping force ``Σ d_n η̇_n`` (d_n = 2ζ_n c_n/ω_n) acts on the
        cart as well as on the liquid, so the total momentum is conserved (default True). False
        is the thesis's model (eq. 2-15: the cart feels the free-surface pressure states only;
        the artificial damping C = ζ_K·K of eq. 2-19 stays inside the liquid), which the
        ``thesis-lab`` preset keeps so that its numbers stay the thesis's.
    viscosity_m2_s : None (default: ``zeta_k_s``) or the kinematic viscosity ν, m²/s: damp each mode with the
        laminar boundary-layer (Stokes-layer) estimate for this viscosity instead of ``zeta_k_s``
        (water at 20 °C: 1.0e-6; :func:`sloshshaper.liquid.liquid_modes`), unless
        ``damping_ratio`` is given. The default of a rig whose tank has another shape
        (:meth:`sloshshaper.rig.Rig.with_container`, a rig file's ``[tank] shape``). The ratios
        are those of the model's frequencies (``frequency_scale`` leaves them as they are).

    Raises
    ------
    SloshshaperError
        If ``zeta_k_s`` is not finite and >= 0, ``damping_ratio`` is outside [0, 1), ``model``
        is not ``"fe"``/``"analytic"``, ``mesh`` is not two whole numbers >= 2,
        ``max_frequency_hz`` or ``frequency_scale`` is not a finite real number > 0, or
        ``max_modes`` is not a whole number >= 1.

    Examples
    --------
    >>> Liquid().frequency_scale
    1.0
    >>> Liquid(frequency_scale=0.985).frequency_scale
    0.985
    """

    zeta_k_s: float = 0.0025
    damping_ratio: float | None = None
    model: str = "fe"
    mesh: tuple[int, int] = (20, 20)
    max_frequency_hz: float | None = None
    max_modes: int | None = None
    frequency_scale: float = 1.0
    damping_on_cart: bool = True
    viscosity_m2_s: float | None = None

    def __post_init__(self) -> None:
        # [0, 1e3] s: far past the point where every mode is at the 0.999 damping cap; 1e308 overflowed
        check_nonnegative("liquid.zeta_k_s", self.zeta_k_s, "s")
        _set(self, "zeta_k_s", check_in_range("liquid.zeta_k_s", self.zeta_k_s, 0.0, 1e3, unit="s"))
        if self.damping_ratio is not None:
            _set(
                self,
                "damping_ratio",
                check_in_range("liquid.damping_ratio", self.damping_ratio, 0.0, 1.0, hi_open=True),
            )
        if self.model not in _MODELS:
            raise SloshshaperError(f"liquid.model must be one of {list(_MODELS)}, got {self.model!r}")
        mesh = tuple(self.mesh) if not isinstance(self.mesh, str) else ()
        if len(mesh) != 2 or not all(isinstance(m, int) and not isinstance(m, bool) and m >= 2 for m in mesh):
            raise SloshshaperError(
                f"liquid.mesh must be two whole numbers >= 2 (elements along L, depth), got {self.mesh!r}"
            )
        _set(self, "mesh", mesh)
        if self.max_frequency_hz is not None:
            _set(self, "max_frequency_hz",
                 check_positive("liquid.max_frequency_hz", self.max_frequency_hz, "Hz"))
        if self.max_modes is not None:
            mm = self.max_modes
            if isinstance(mm, bool) or int(mm) != mm or mm < 1:
                raise SloshshaperError(f"liquid.max_modes must be a whole number >= 1, got {mm!r}")
            _set(self, "max_modes", int(mm))
        if isinstance(self.frequency_scale, bool):
            raise SloshshaperError(
                f"liquid.frequency_scale must be a real number > 0, got {self.frequency_scale!r}"
            )
        # (0, 1e3]: a fit moves it by a few % (fit bounds 0.7..1.3); 1e308 overflowed the frequencies
        check_positive("liquid.frequency_scale", self.frequency_scale)
        _set(self, "frequency_scale", check_in_range(
            "liquid.frequency_scale", self.frequency_scale, 0.0, 1e3, lo_open=True))
        if not isinstance(self.damping_on_cart, bool):
            raise SloshshaperError(
                f"liquid.damping_on_cart must be true or false, got {self.damping_on_cart!r}")
        if self.viscosity_m2_s is not None:
            # (0, 1] m²/s: honey is ~1e-2; beyond, the boundary layer is no longer thin
            _set(self, "viscosity_m2_s", check_in_range(
                "liquid.viscosity_m2_s", self.viscosity_m2_s, 0.0, 1.0, lo_open=True,
                unit="m^2/s"))

    def damped(self, modes: SloshModes) -> SloshModes:
        """``modes`` with this liquid's damping: ``damping_ratio`` if set, else ζ_n = ζ_K·ω_n/2.

        With ``viscosity_m2_s`` (and no ``damping_ratio``) the modes keep their ratios:
        the boundary-layer estimate the liquid model computed for them.

        Stiffness-proportional ratios are capped at
        :data:`sloshshaper.liquid.modes.MAX_DAMPING_RATIO`, the one rule every model uses.

        Parameters
        ----------
        modes : SloshModes
            Modes of a liquid model.

        Returns
        -------
        SloshModes
            The same modes with this liquid's damping ratios.
        """
        if self.damping_ratio is not None:
            return modes.with_damping(self.damping_ratio)
        if self.viscosity_m2_s is not None:
            return modes
        return modes.with_stiffness_damping(self.zeta_k_s)

    def apply_to(self, modes: SloshModes) -> SloshModes:
        """The model's ``modes`` tuned as this liquid says: frequencies × s, then damped.

        .. math:: \\omega_n' = s\\,\\omega_n, \\qquad
                  \\zeta_n' = \\zeta_K \\omega_n' / 2 \\;(\\text{or the given } \\zeta),

        with m_n, Γ_n and the mode shapes kept (``dataclasses.replace``, so
        :class:`~sloshshaper.liquid.modes.SloshModes` recomputes the force coefficients
        m_n ω_n'²/Γ_n). This is what :meth:`sloshshaper.rig.Rig.modes` returns for
        ``frequency_scale`` ≠ 1, and what ``sloshshaper fit`` simulates while it fits,
        so a fitted rig file reproduces the fitted model exactly.

        Parameters
        ----------
        modes : SloshModes
            Retained modes of the liquid model as computed (``frequency_scale`` = 1).

        Returns
        -------
        SloshModes
            The scaled and damped modes.

        Examples
        --------
        >>> from sloshshaper.rig import preset
        >>> rig = preset("thesis-lab")
        >>> m = Liquid(frequency_scale=1.1).apply_to(rig.modes())
        >>> round(float(m.frequencies_hz[0] / rig.modes().frequencies_hz[0]), 12)
        1.1
        """
        s = self.frequency_scale
        m = modes
        if s != 1.0:
            m = dataclasses.replace(m, frequencies_hz=np.asarray(m.frequencies_hz, dtype=float) * s)
        return self.damped(m)


#: Largest accepted |move distance|, m (10 km: far beyond any rail; 1e308 overflowed the
#: reported error to -inf mm)
MAX_DISTANCE_M = 1e4
#: Move kinds of a rig's command: the thesis step, or a profile given by its limits.
MOVES = ("step", "trapezoid", "scurve")
#: Largest accepted horizon, s (a day; the time grid refuses more steps anyway).
MAX_DURATION_S = 86400.0


@dataclass(frozen=True)
class Command:
    """The move, how the metrics judge it, and the controller's time resolution.

    Parameters
    ----------
    distance_m : move distance X_ref, m (non-zero; negative moves towards −x).
    time_resolution_s : impulse times of a shaper are rounded to multiples of this
        period (the digital command generator of the thesis rig runs at 0.01 s, §4.3);
        the simulation step divides it exactly.
    move : ``"step"`` (the thesis: x_d jumps by the distance, filtered by the shaper),
        ``"trapezoid"`` (velocity and acceleration limits) or ``"scurve"`` (and a jerk
        limit); see :meth:`profile`.
    velocity_m_per_s, acceleration_m_per_s2, jerk_m_per_s3 : the profile's limits, m/s,
        m/s², m/s³ (None for a step; a trapezoid needs the first two, an S-curve all three).
    settle_tolerance_m : the axis is settled when its position stays within this distance
        of the target after the move ends, m (default 1 mm); None with ``settle_fraction``.
    settle_fraction : the thesis's rule instead: within this fraction of the distance of
        the final rest position (thesis §4.3: 0.02); None (default) uses
        ``settle_tolerance_m``. Exactly one of the two is set.
    duration_s : the simulated horizon, s; None (default) follows from the move, the
        shaper, the settling and the lowest mode (:func:`sloshshaper.simulate.horizon_s`).

    Raises
    ------
    SloshshaperError
        If ``distance_m`` is not finite or is 0, ``time_resolution_s`` is not finite and > 0,
        ``move`` is unknown, a limit the move needs is missing or not > 0 (or one it does not
        use is given), both or neither settle rule is set, or ``duration_s`` is not > 0.

    Examples
    --------
    >>> Command().settle_tolerance_m
    0.001
    >>> Command(1.2, move="trapezoid", velocity_m_per_s=1.0, acceleration_m_per_s2=4.0).profile()
    TrapezoidProfile(distance_m=1.2, v_max_m_s=1, a_max_m_s2=4, duration_s=1.45)
    """

    distance_m: float = 0.6
    time_resolution_s: float = 0.01
    move: str = "step"
    velocity_m_per_s: float | None = None
    acceleration_m_per_s2: float | None = None
    jerk_m_per_s3: float | None = None
    settle_tolerance_m: float | None = 0.001
    settle_fraction: float | None = None
    duration_s: float | None = None

    def __post_init__(self) -> None:
        d = check_finite("command.distance_m", self.distance_m)
        if d == 0.0 or abs(d) > MAX_DISTANCE_M:
            raise SloshshaperError(
                f"command.distance_m must be non-zero with |distance| <= {MAX_DISTANCE_M:g} m, got {d:g}"
            )
        _set(self, "distance_m", d)
        _set(
            self,
            "time_resolution_s",
            check_positive("command.time_resolution_s", self.time_resolution_s, "s"),
        )
        if self.move not in MOVES:
            raise SloshshaperError(f"command.move must be one of {list(MOVES)}, got {self.move!r}")
        needs = {"step": (), "trapezoid": ("velocity_m_per_s", "acceleration_m_per_s2"),
                 "scurve": ("velocity_m_per_s", "acceleration_m_per_s2", "jerk_m_per_s3")}[self.move]
        units = {"velocity_m_per_s": "m/s", "acceleration_m_per_s2": "m/s²", "jerk_m_per_s3": "m/s³"}
        for name, unit in units.items():
            value = getattr(self, name)
            if name in needs:
                if value is None:
                    raise SloshshaperError(f"command.{name} is needed by move = {self.move!r} ({unit})")
                _set(self, name, check_positive(f"command.{name}", value, unit))
            elif value is not None:
                raise SloshshaperError(f"command.{name} is not used by move = {self.move!r}; leave it out")
        tol, frac = self.settle_tolerance_m, self.settle_fraction
        if (tol is None) == (frac is None):
            raise SloshshaperError(
                "give exactly one of command.settle_tolerance_m (m) and command.settle_fraction "
                f"(of the distance), got {tol!r} and {frac!r}"
            )
        if tol is not None:
            _set(self, "settle_tolerance_m", check_in_range(
                "command.settle_tolerance_m", check_positive("command.settle_tolerance_m", tol, "m"),
                0.0, MAX_DISTANCE_M, lo_open=True, unit="m"))
        else:
            _set(self, "settle_fraction", check_in_range("command.settle_fraction", frac, 0.0, 1.0,
                                                         lo_open=True, hi_open=True))
        if self.duration_s is not None:
            _set(self, "duration_s", check_in_range(
                "command.duration_s", check_positive("command.duration_s", self.duration_s, "s"),
                0.0, MAX_DURATION_S, lo_open=True, unit="s"))

    @property
    def settle_band_m(self) -> float:
        """The settling band, m: ``settle_tolerance_m``, or ``settle_fraction``·|distance|."""
        if self.settle_tolerance_m is not None:
            return float(self.settle_tolerance_m)
        return float(self.settle_fraction) * abs(self.distance_m)

    @property
    def settle_rule(self) -> str:
        """The settling rule in words, for outputs that name their definitions."""
        if self.settle_tolerance_m is not None:
            return (f"settled: after the move ends, the position stays within "
                    f"{self.settle_tolerance_m * 1e3:.6g} mm of the target")
        return (f"settled (thesis §4.3): the position stays within {self.settle_fraction * 100:.6g} % "
                "of the distance of the final rest position")

    def profile(self):
        """The move as a motion profile, or None for a step.

        Returns
        -------
        sloshshaper.shapers.Profile or None
            A :class:`~sloshshaper.shapers.TrapezoidProfile` or
            :class:`~sloshshaper.shapers.SCurveProfile` over ``distance_m``.

        Raises
        ------
        SloshshaperError
            If the limits cannot make the move (as the profile classes say).
        """
        if self.move == "step":
            return None
        from sloshshaper.shapers.profile_types import SCurveProfile, TrapezoidProfile

        if self.move == "trapezoid":
            return TrapezoidProfile(self.distance_m, self.velocity_m_per_s, self.acceleration_m_per_s2)
        return SCurveProfile(self.distance_m, self.velocity_m_per_s, self.acceleration_m_per_s2,
                             self.jerk_m_per_s3)
