"""Built-in rigs. ``thesis-lab`` is the tuned lab rig of the thesis, appendix A.

Values (thesis appendix A, table A-1, and §3.1–§3.2): M_cart 0.815 kg; Rm 2.6 Ω;
Km 0.00767 V·s/rad; Kg 3.7; r 0.00635 m; tuning factors t1 0.9 (volt), t2 1.1
(back emf); stick velocity threshold 0.025 m/s; μ 0.01 (one coefficient, so μ_s = μ);
±5 V saturation; Kp 25 V/m (§3.2.1); tank 0.1 × 0.1 × 0.08 m with 4 cm of water
(§3.1, §3.2.2); 0.6 m move; FE mesh 20 × 20; ζ_K 0.0025 s (§3.2.2); command
resolution 0.01 s (§4.3).
"""

from __future__ import annotations

from types import MappingProxyType

from sloshshaper._errors import SloshshaperError
from sloshshaper.rig.components import Cart, Command, Controller, Friction, Liquid, Motor, Tank
from sloshshaper.rig.rig import Rig

__all__ = ["PRESETS", "preset"]


def _thesis_lab() -> Rig:
    return Rig(
        motor=Motor(rm_ohm=2.6, km_v_s_per_rad=0.00767, kg=3.7, pinion_radius_m=0.00635, t1=0.9, t2=1.1),
        cart=Cart(mass_kg=0.815),
        friction=Friction(mu=0.01, mu_static=None, stick_velocity_m_per_s=0.025),
        controller=Controller(kp_v_per_m=25.0, saturation_v=5.0, sample_period_s=None),
        tank=Tank(length_m=0.1, width_m=0.1, wall_height_m=0.08, fill_m=0.04, density_kg_per_m3=1000.0),
        liquid=Liquid(
            zeta_k_s=0.0025,
            damping_ratio=None,
            model="fe",
            mesh=(20, 20),
            max_frequency_hz=10.0,
            max_modes=None,
        ),
        command=Command(distance_m=0.6, time_resolution_s=0.01),
        name="thesis-lab",
    )


#: name → Rig (read-only mapping).
PRESETS: MappingProxyType[str, Rig] = MappingProxyType({"thesis-lab": _thesis_lab()})


def preset(name: str) -> Rig:
    """Return the built-in rig called ``name`` (see :data:`PRESETS`).

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS` (``"thesis-lab"``).

    Returns
    -------
    Rig
        The preset (immutable, shared).

    Raises
    ------
    SloshshaperError
        If ``name`` is not a preset.

    Examples
    --------
    >>> preset("thesis-lab").controller.kp_v_per_m
    25.0
    """
    try:
        return PRESETS[name]
    except (KeyError, TypeError):
        raise SloshshaperError(f"unknown rig preset {name!r}; available: {sorted(PRESETS)}") from None
