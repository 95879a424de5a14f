"""Liquid models: analytic sloshing theory and the Q4 finite element model.

Both produce a :class:`SloshModes`, so the simulator never cares which model made it.
:func:`liquid_modes` is the one call the rest of the package needs.
"""

from sloshshaper.liquid.analytic import (
    laminar_damping_ratios,
    rectangular_frequencies_hz,
    rectangular_modes,
    rectangular_sloshing_masses,
    rectangular_velocity_field,
    rectangular_wall_participation,
    static_wall_rise,
)
from sloshshaper.liquid.api import DEFAULT_MAX_FREQUENCY_HZ, liquid_modes
from sloshshaper.liquid.cylinder import (
    CYLINDER_XI_11,
    cylinder_frequencies_hz,
    cylinder_modes,
    cylinder_sloshing_masses,
    cylinder_wall_participation,
)
from sloshshaper.liquid.fe import FEModel, build_fe_model, cached_fe_model, fe_modes, parse_mesh
from sloshshaper.liquid.field import VelocityField
from sloshshaper.liquid.modes import SloshModes
from sloshshaper.liquid.spring_mass import (
    SpringMassModel,
    rectangular_mass_heights,
    rectangular_spring_constants,
    rectangular_spring_mass,
)
from sloshshaper.liquid.tank import Tank

__all__ = [
    "CYLINDER_XI_11",
    "DEFAULT_MAX_FREQUENCY_HZ",
    "FEModel",
    "SloshModes",
    "SpringMassModel",
    "Tank",
    "VelocityField",
    "build_fe_model",
    "cached_fe_model",
    "cylinder_frequencies_hz",
    "cylinder_modes",
    "cylinder_sloshing_masses",
    "cylinder_wall_participation",
    "fe_modes",
    "laminar_damping_ratios",
    "liquid_modes",
    "parse_mesh",
    "rectangular_frequencies_hz",
    "rectangular_mass_heights",
    "rectangular_modes",
    "rectangular_sloshing_masses",
    "rectangular_spring_constants",
    "rectangular_spring_mass",
    "rectangular_velocity_field",
    "rectangular_wall_participation",
    "static_wall_rise",
]
