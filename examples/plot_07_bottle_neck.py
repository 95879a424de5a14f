"""
A bottle whose neck the fill reaches
====================================

A bottle is a container of revolution: a cylindrical body, a conical shoulder and a narrow
neck. While the liquid stays in the body it sloshes like liquid in a cylinder of the body's
radius; once the surface rises through the shoulder into the neck, the free surface shrinks,
the first frequency climbs towards that of a cylinder of the neck's radius, and almost all of
the liquid moves rigidly with the bottle — the sloshing mass collapses. The axisymmetric
finite element model (:func:`sloshshaper.liquid.container_modes`) follows the whole range;
the cylinder formula of Abramson (NASA SP-106), ω² = (g ξ₁₁/R) tanh(ξ₁₁ h/R), checks the two
ends.
"""

# %%
import numpy as np

from sloshshaper.liquid import (
    bottle,
    container_modes,
    cylinder_frequencies_hz,
    cylinder_sloshing_masses,
    frequencies_against_fill,
)
from sloshshaper.plotting.figure import new_subplots

# body radius 40 mm, 100 mm tall; a 30 mm shoulder up to a neck of radius 12 mm, 40 mm long
glass = bottle(0.04, 0.1, 0.03, 0.012, 0.04)
print(glass)
body_top, neck_start = 0.1, 0.13

# %%
# The first frequency at a fill in the body and at one deep in the neck, the FE model beside
# the cylinder formula (the body's radius and fill; the neck's radius, deep liquid).
for fill, radius, depth, where in ((0.05, 0.04, 0.05, "body"), (0.16, 0.012, 1.0, "neck")):
    modes = container_modes(glass, fill)
    formula = float(cylinder_frequencies_hz(radius, depth, 1)[0])
    surface = glass.free_surface_radius_m(fill)
    print(f"fill {1e3 * fill:5.1f} mm ({where}): surface radius {1e3 * surface:4.1f} mm, "
          f"f1 FE {modes.frequencies_hz[0]:.4f} Hz, cylinder formula {formula:.4f} Hz")

# %%
# In the body the first sloshing mass also matches the cylinder's (Abramson; Dodge 2000).
body = container_modes(glass, 0.05)
print(f"first sloshing mass at 50 mm: FE {1e3 * body.sloshing_masses_kg[0]:.2f} g, "
      f"cylinder formula {1e3 * float(cylinder_sloshing_masses(0.04, 0.05, 1)[0]):.2f} g")

# %%
# Frequency and first-mode sloshing mass against the fill.
fills = np.linspace(0.02, 0.165, 30)
freqs = frequencies_against_fill(glass, fills, count=2)
mass_fills = np.linspace(0.03, 0.165, 10)
ratios = []
for h in mass_fills:
    m = container_modes(glass, float(h))
    ratios.append(m.sloshing_masses_kg[0] / m.liquid_mass_kg)
    print(f"fill {1e3 * h:5.1f} mm: liquid {1e3 * m.liquid_mass_kg:6.1f} g, first sloshing mass "
          f"{1e3 * m.sloshing_masses_kg[0]:6.2f} g ({100 * ratios[-1]:5.1f} %), "
          f"f1 {m.frequencies_hz[0]:.3f} Hz")

fig, (ax_f, ax_m) = new_subplots(2, 1, figsize=(7, 6), sharex=True, layout="constrained")
ax_f.plot(1e3 * fills, freqs[:, 0], "o-", ms=3, label="mode 1 (FE)")
ax_f.plot(1e3 * fills, freqs[:, 1], "s-", ms=3, label="mode 2 (FE)")
in_body = fills[fills <= body_top]
ax_f.plot(1e3 * in_body, [cylinder_frequencies_hz(0.04, h, 1)[0] for h in in_body], "k--", lw=1,
          label="cylinder R = 40 mm (formula)")
ax_f.axhline(float(cylinder_frequencies_hz(0.012, 1.0, 1)[0]), color="gray", ls=":",
             label="deep cylinder R = 12 mm (formula)")
ax_f.set_ylabel("frequency [Hz]")
ax_f.legend(fontsize=8)
ax_m.plot(1e3 * mass_fills, 100 * np.array(ratios), "o-", color="tab:red")
ax_m.set_ylabel("first sloshing mass [% of liquid]")
ax_m.set_xlabel("fill [mm]")
for ax in (ax_f, ax_m):
    ax.axvspan(1e3 * body_top, 1e3 * neck_start, color="0.9", zorder=0)
    ax.axvspan(1e3 * neck_start, 1e3 * glass.height_m, color="0.8", zorder=0)
ax_f.set_title("bottle: body | shoulder (light) | neck (dark)")
