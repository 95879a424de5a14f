"""`Rig`: the whole motor/cart/tank set-up in one frozen value object (DESIGN.md "Rig").

The cart obeys (thesis eq. 2-12 to 2-16, with the liquid in modal form)

.. math::

    (M_{cart} + m_{imp})\\,\\ddot x = C_1 V - C_2 \\dot x - F_{friction}
        - \\sum_n (c_n \\eta_n + d_n \\dot\\eta_n),
    \\qquad V = \\mathrm{sat}_{\\pm V_{sat}}\\big(K_p (x_d - x)\\big),

    \\ddot\\eta_n + 2\\zeta_n\\omega_n\\dot\\eta_n + \\omega_n^2\\eta_n = \\Gamma_n \\ddot x,

with N = (M_cart + m_liquid)·g for the friction and d_n = 2ζ_n c_n/ω_n the modes' damping force on
the cart (momentum-conserving; 0 with ``Liquid.damping_on_cart = False``, the thesis's eq. 2-15).
The liquid's modes come from :meth:`Rig.modes` (cached per tank, fill and liquid model), with the
liquid's ``frequency_scale`` s on their frequencies: ω_n = s·ω_n^model (1 = the model as computed).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.rig.axis import AXIS_MODELS, Axis, DcMotorAxis
from sloshshaper.rig.components import (
    GRAVITY,
    Cart,
    Command,
    Controller,
    Friction,
    Liquid,
    Motor,
    Tank,
)

__all__ = ["FORMER_NAMES", "Rig", "liquid_modes_for"]

#: Fields renamed to carry their unit: section → {field: the name it had before}. Rig files
#: must use the new names (:mod:`sloshshaper.io.config` refuses an old key with a message
#: naming the new one); JSON outputs (:meth:`Rig.to_dict`, the report's rig table,
#: ``rig show --json``) keep the former names, so their readers see no change.
FORMER_NAMES: dict[str, dict[str, str]] = {
    "tank": {
        "length_m": "length",
        "width_m": "width",
        "wall_height_m": "wall_height",
        "fill_m": "fill",
        "density_kg_per_m3": "density",
    },
}


@functools.lru_cache(maxsize=256)
def liquid_modes_for(tank: Tank, liquid: Liquid) -> SloshModes:
    """Retained (excited, truncated) `SloshModes` of ``liquid`` in ``tank``; cached.

    The excited modes up to ``liquid.max_frequency_hz`` (at most ``liquid.max_modes``)
    are kept; the masses of the dropped ones ride rigidly with the tank. With
    ``liquid.frequency_scale`` = s ≠ 1 these retained modes of the model (s = 1, cached
    once) get their frequencies multiplied by s and are damped at the scaled frequencies
    (:meth:`~sloshshaper.rig.components.Liquid.apply_to`): ζ_n = ζ_K·s·ω_n/2.

    Parameters
    ----------
    tank : Tank
        The container and its fill.
    liquid : Liquid
        The liquid model, damping, cut-off and frequency scale.

    Returns
    -------
    SloshModes
        The retained modes (shared through the cache: do not mutate their arrays).

    Raises
    ------
    SloshshaperError
        If the cut-off keeps no excited mode, or the liquid model refuses the tank (see
        :func:`sloshshaper.liquid.liquid_modes`).
    """
    if liquid.frequency_scale != 1.0:
        return liquid.apply_to(liquid_modes_for(tank, dataclasses.replace(liquid, frequency_scale=1.0)))
    from sloshshaper.liquid import liquid_modes

    kept = liquid_modes(
        tank,
        model=liquid.model,
        mesh=tuple(liquid.mesh),
        count=liquid.max_modes,
        max_frequency_hz=liquid.max_frequency_hz,
        zeta_k_s=liquid.zeta_k_s,
        damping_ratio=liquid.damping_ratio,
        gravity=GRAVITY,
        kinematic_viscosity_m2_s=liquid.viscosity_m2_s,
    )
    if kept.count == 0:
        raise SloshshaperError(
            f"liquid.max_frequency_hz = {liquid.max_frequency_hz:.6g} Hz keeps no excited mode of this tank"
        )
    return kept


@dataclass(frozen=True)
class Rig:
    """The complete rig: motor, cart, friction, controller, tank, liquid and command.

    Build one from a preset (:func:`sloshshaper.rig.preset`), a TOML file
    (:func:`sloshshaper.io.config.load_rig`) or by hand; derive variants with
    :meth:`with_fill`, :meth:`with_controller`, or ``dataclasses.replace``.

    Parameters
    ----------
    motor : Motor
        DC motor, gearbox and pinion.
    cart : Cart
        The cart's mass.
    friction : Friction
        Coulomb and static friction.
    controller : Controller
        Position controller and saturation.
    tank : Tank
        Container and fill.
    liquid : Liquid
        Liquid model and damping.
    command : Command
        The move (step or profile), the settling rule, the horizon and the time resolution.
    name : str
        Label (a preset's name or ``"custom"``).
    axis : DcMotorAxis, ServoAxis or IdealAxis
        The plant that moves the container (:mod:`sloshshaper.rig.axis`); the default
        ``DcMotorAxis()`` is the thesis motor given by ``motor``, ``cart``, ``friction`` and
        ``controller`` (which the other models do not use).

    Raises
    ------
    SloshshaperError
        If a component is not an instance of its class or ``name`` is not a string.

    Examples
    --------
    >>> from sloshshaper.rig import preset
    >>> rig = preset("thesis-lab")
    >>> round(rig.normal_force_n, 3)      # (0.815 kg + 0.4 kg) · 9.81 m/s²
    11.919
    >>> rig.with_fill(0.03).tank.fill_m
    0.03
    """

    motor: Motor
    cart: Cart
    friction: Friction
    controller: Controller
    tank: Tank
    liquid: Liquid
    command: Command
    name: str = "custom"
    axis: Axis = dataclasses.field(default_factory=DcMotorAxis)

    def __post_init__(self) -> None:
        for field_, cls in (
            ("motor", Motor), ("cart", Cart), ("friction", Friction), ("controller", Controller),
            ("tank", Tank), ("liquid", Liquid), ("command", Command),
        ):
            if not isinstance(getattr(self, field_), cls):
                got = getattr(self, field_)
                raise SloshshaperError(f"rig.{field_} must be a {cls.__name__}, got {got!r}")
        if not isinstance(self.axis, tuple(AXIS_MODELS.values())):
            raise SloshshaperError(
                f"rig.axis must be one of {', '.join(c.__name__ for c in AXIS_MODELS.values())}, "
                f"got {self.axis!r}"
            )
        if not isinstance(self.name, str):
            raise SloshshaperError(f"rig.name must be a string, got {self.name!r}")

    # --------------------------------------------------------------- derived
    @property
    def liquid_mass_kg(self) -> float:
        """ρ·V(fill), kg (ρ·L·B·h for a rectangular tank)."""
        return self.tank.liquid_mass_kg

    @property
    def normal_force_n(self) -> float:
        """N = (M_cart + m_liquid)·g, N (the friction normal force)."""
        return (self.cart.mass_kg + self.liquid_mass_kg) * GRAVITY

    @property
    def coulomb_force_n(self) -> float:
        """μ·N, N."""
        return self.friction.mu * self.normal_force_n

    @property
    def static_force_n(self) -> float:
        """μ_s·N, N."""
        return self.friction.static_coefficient * self.normal_force_n

    def modes(self) -> SloshModes:
        """The retained sloshing modes at this rig's fill (cached).

        ``liquid.frequency_scale`` = s is applied here: the frequencies are s × those of
        :meth:`model_modes` (same sloshing masses, so the mass balance holds), damped at
        the scaled frequencies (ζ_n = ζ_K·s·ω_n/2, or ``liquid.damping_ratio``).

        Returns
        -------
        SloshModes
            See :func:`liquid_modes_for`.

        Examples
        --------
        >>> from sloshshaper.rig import preset
        >>> rig = preset("thesis-lab")
        >>> tuned = rig.with_liquid(frequency_scale=0.985)
        >>> round(float(tuned.modes().frequencies_hz[0] / rig.modes().frequencies_hz[0]), 12)
        0.985
        """
        return liquid_modes_for(self.tank, self.liquid)

    def model_modes(self) -> SloshModes:
        """The liquid model's retained modes as computed (``frequency_scale`` not applied; cached).

        Returns
        -------
        SloshModes
            The retained modes with ``frequency_scale`` = 1.
        """
        return liquid_modes_for(self.tank, dataclasses.replace(self.liquid, frequency_scale=1.0))

    # ----------------------------------------------------------------- copies
    def with_axis(self, axis: Axis) -> Rig:
        """Return a copy moved by another axis model.

        Parameters
        ----------
        axis : DcMotorAxis, ServoAxis or IdealAxis
            The new plant.

        Returns
        -------
        Rig
            The copy.
        """
        return dataclasses.replace(self, axis=axis)

    def with_container(self, container, fill_m: float | None = None) -> Rig:
        """Return a copy carrying another container (a cylinder, a shape of revolution, a trough).

        The tank becomes ``Tank.of(container, fill, density)`` (its sizes the container's
        extent: :class:`~sloshshaper.liquid.tank.Tank`); the liquid is damped by the laminar
        boundary-layer estimate for water (``viscosity_m2_s = 1.0e-6``) unless it
        already has a viscosity or a ``damping_ratio``. Back to a box: replace the tank,
        ``dataclasses.replace(rig, tank=Tank(...))``.

        Parameters
        ----------
        container : Cylinder, Axisymmetric or Prismatic
            The new container.
        fill_m : float, optional
            Liquid depth above its lowest point, m; default the rig's fill.

        Returns
        -------
        Rig
            The copy.

        Raises
        ------
        SloshshaperError
            If the container is of another type or the fill does not fit it (naming the fill).

        Examples
        --------
        >>> from sloshshaper.rig import preset
        >>> from sloshshaper.liquid import Cylinder
        >>> rig = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), 0.08)
        >>> rig.tank.shape, round(rig.liquid_mass_kg, 4), rig.liquid.viscosity_m2_s
        ('cylinder', 0.6034, 1e-06)
        """
        from sloshshaper.liquid.viscous import WATER_KINEMATIC_VISCOSITY_M2_S

        fill = self.tank.fill_m if fill_m is None else fill_m
        tank = Tank.of(container, fill, self.tank.density_kg_per_m3)
        liquid = self.liquid
        if liquid.damping_ratio is None and liquid.viscosity_m2_s is None:
            liquid = dataclasses.replace(liquid, viscosity_m2_s=WATER_KINEMATIC_VISCOSITY_M2_S)
        return dataclasses.replace(self, tank=tank, liquid=liquid)

    def with_fill(self, fill_m: float) -> Rig:
        """Return a copy with another fill height, m.

        Parameters
        ----------
        fill_m : float
            New liquid depth, m; ``0 < fill_m < tank.wall_height_m``.

        Returns
        -------
        Rig
            The copy (its tank validated again).
        """
        return dataclasses.replace(self, tank=self.tank.with_fill(fill_m))

    def with_controller(self, **changes: float | None) -> Rig:
        """Return a copy whose controller has the given fields replaced (e.g. ``kp_v_per_m=30``).

        Parameters
        ----------
        **changes : float or None
            :class:`Controller` fields and their new values.

        Returns
        -------
        Rig
            The copy (unknown field names raise `SloshshaperError`).
        """
        return dataclasses.replace(self, controller=_replace("controller", self.controller, changes))

    def with_friction(self, **changes: float | None) -> Rig:
        """Return a copy whose friction has the given fields replaced (``mu=0`` switches it off).

        Parameters
        ----------
        **changes : float or None
            :class:`Friction` fields and their new values.

        Returns
        -------
        Rig
            The copy (unknown field names raise `SloshshaperError`).
        """
        return dataclasses.replace(self, friction=_replace("friction", self.friction, changes))

    def with_liquid(self, **changes: object) -> Rig:
        """Return a copy whose liquid has the given fields replaced (e.g. ``model="analytic"``).

        Parameters
        ----------
        **changes : object
            :class:`Liquid` fields and their new values.

        Returns
        -------
        Rig
            The copy (unknown field names raise `SloshshaperError`).
        """
        return dataclasses.replace(self, liquid=_replace("liquid", self.liquid, changes))

    def with_command(self, **changes: float) -> Rig:
        """Return a copy whose command has the given fields replaced (e.g. ``distance_m=0.4``).

        Parameters
        ----------
        **changes : float
            :class:`Command` fields and their new values.

        Returns
        -------
        Rig
            The copy (unknown field names raise `SloshshaperError`).
        """
        return dataclasses.replace(self, command=_replace("command", self.command, changes))

    def linear(self) -> Rig:
        """Return a copy with friction and saturation switched off (a linear system).

        Returns
        -------
        Rig
            ``mu = 0``, ``mu_static = None`` and ``saturation_v = inf``.
        """
        return self.with_friction(mu=0.0, mu_static=None).with_controller(saturation_v=float("inf"))

    def to_dict(self) -> dict:
        """Plain nested dict, one section per component, every field (None included).

        Keys are the field names, except that fields renamed to carry their unit keep
        their former name (:data:`FORMER_NAMES`, e.g. ``tank.fill`` for ``Tank.fill_m``), as
        the JSON outputs have always written them.

        Returns
        -------
        dict
            ``{"name": ..., "motor": {...}, ..., "command": {...}}``; tuples become lists.
        """
        out: dict = {"name": self.name}
        for f in dataclasses.fields(self):
            if f.name == "name":
                continue
            if f.name == "axis":
                ax = self.axis
                fields_ = {g.name: getattr(ax, g.name) for g in dataclasses.fields(ax)}
                out["axis"] = {"model": ax.model, **fields_}
                continue
            obj = getattr(self, f.name)
            former = FORMER_NAMES.get(f.name, {})
            out[f.name] = {
                former.get(g.name, g.name): (list(v) if isinstance(v := getattr(obj, g.name), tuple) else v)
                for g in dataclasses.fields(obj)
            }
            if f.name == "tank":  # a rectangular tank's table is as it always was
                container = out["tank"].pop("container")
                if container is not None:
                    from sloshshaper.liquid.container_spec import container_table

                    out["tank"]["container"] = container_table(container)
        return out


def _replace(section: str, obj: object, changes: dict) -> object:
    names = {f.name for f in dataclasses.fields(obj)}
    unknown = sorted(set(changes) - names)
    if unknown:
        raise SloshshaperError(f"unknown {section} field(s) {unknown}; accepted: {sorted(names)}")
    return dataclasses.replace(obj, **changes)
