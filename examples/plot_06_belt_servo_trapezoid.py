"""
A belt-driven servo axis with a trapezoid move
==============================================

The ``belt-servo`` preset is a typical industrial axis (issue 13): a servo drive with a
velocity loop and feedforward behind a position loop, a 0.3 m long tank with 0.12 m of
water, and a 1.2 m trapezoid move at 1 m/s and 4 m/s². The move is fast: left alone, the
liquid sloshes by centimetres after it. Here the unshaped move, the closed-form ZVD shaper
(Singer & Seering 1990) for the first slosh mode, and a ZVD shaper designed by simulation
over the fill band 0.09–0.15 m are compared on the rig model itself, with a two-mode
shaper for what the first-mode shapers leave.
"""

# %%
import sloshshaper as ss

rig = ss.preset("belt-servo")
print(rig.axis)
print(rig.command)
modes = ss.liquid_modes_for(rig.tank, rig.liquid)
f1, zeta1 = float(modes.frequencies_hz[0]), float(modes.damping_ratios[0])
print(f"first slosh mode at {rig.tank.fill_m:g} m: {f1:.4f} Hz, damping ratio {zeta1:.4f}")

# %%
# The unshaped move and the closed-form ZVD shaper on the same trapezoid. The ZVD cancels the
# first mode; what it leaves rings at the second mode's frequency (the figure: a faster wave
# after the move), so a ZV shaper for the second mode convolved onto it takes most of the rest.
f2, zeta2 = float(modes.frequencies_hz[1]), float(modes.damping_ratios[1])
print(f"second slosh mode: {f2:.4f} Hz, damping ratio {zeta2:.4f}")
closed = ss.zvd(f1, zeta1)
two_mode = closed.convolved(ss.zv(f2, zeta2))
moves = {"unshaped": ss.simulate(rig), "closed-form ZVD": ss.simulate(rig, shaper=closed),
         "ZVD * ZV (mode 2)": ss.simulate(rig, shaper=two_mode)}
for name, r in moves.items():
    print(f"{name:18s} residual slosh {1e3 * r.residual_slosh_m:6.2f} mm, "
          f"peak {1e3 * r.peak_slosh_m:6.2f} mm, settling time {r.settling_time_s:.3f} s")
fig_moves = moves["closed-form ZVD"].plot()

# %%
# A ZVD shaper designed by simulating the whole rig (servo loop, saturation, friction, the
# trapezoid) over the fill band 0.09–0.15 m. A small GA (population 16, 6 generations,
# 7 fills of the band) keeps this page quick; the defaults of :func:`sloshshaper.design`
# search longer.
result = ss.design(rig, "zvd", fill_range_m=(0.09, 0.15), band_points=7, seed=0,
                   pop_size=16, generations=6, robustness_points=0)
print(result.summary())
# (the design runs on the mode set it checked converged, so its unshaped reference can differ
# slightly from the plain ``ss.simulate(rig)`` above)

# %%
# The residual slosh of each over the fill band (0.75 to 1.25 times the design fill).
shapers = {"unshaped": None, "closed-form ZVD": closed, "ZVD * ZV (mode 2)": two_mode,
           "designed ZVD (band)": result.shaper}
curve = ss.robustness(rig, shapers,
                      normalized_fills=[0.75, 0.875, 1.0, 1.125, 1.25])
for name, row in zip(curve.names, curve.residual_slosh_m, strict=True):
    print(f"{name:20s} residual [mm] at 75..125 % fill: " + " ".join(f"{1e3 * v:6.2f}" for v in row))
fig_robust = curve.plot()
