"""
Validation against measured planar slosh (UNIBO)
================================================

Three experiments of the University of Bologna (Di Leva, Soprani, Palli, Biagiotti,
Carricato, Nonlinear Dynamics 2025; the data and their licence are in ``data/unibo/``): an
upright cylinder of radius 49 mm with 80 mm of water, carried by a robot along a lissajous
eight (LE), a circle (RD) and three quarters of a circle (TRD), its slosh height measured by
two cameras. The prediction here is the library's, nothing fitted: the axisymmetric FE modes
of the cylinder with boundary-layer damping, driven by the commanded accelerations along both
axes (:func:`sloshshaper.simulate.planar.planar_slosh`), the highest point of the wall taken
around the perimeter. The camera clock is not the trajectory's, so the record is aligned by
the lag of best correlation (:func:`sloshshaper.analysis.compare_wall_height`), then compared
over the motion and 3 s after it.
"""

# %%
from pathlib import Path

import numpy as np

from sloshshaper.analysis import compare_wall_height
from sloshshaper.liquid import Cylinder, container_modes
from sloshshaper.plotting.figure import new_subplots
from sloshshaper.simulate.planar import planar_slosh

# the gallery runs each script in examples/; the data are beside it in the repository
DATA = next(p for p in (Path("../data/unibo"), Path("data/unibo")) if p.is_dir())
modes = container_modes(Cylinder(0.049, 0.2), 0.08).truncated(10)
print(f"first mode {modes.frequencies_hz[0]:.4f} Hz (ω1 = {modes.omegas[0]:.3f} rad/s; the peers "
      f"set 18.961 rad/s), damping ratio {modes.damping_ratios[0]:.4f}, {modes.count} modes kept")

# %%
# Each case: 1 s of rest, the motion of duration Te (in the name), then rest again.
# Peer figures, quoted from the table in data/unibo/README.md: the peak errors of the
# repository's own linear mass-spring ("L") and pendulum ("PL") models.
CASES = {"LE_2D_0m_5s_900deg": (5.0, "+21 %", "+48 %"),
         "RD_2D_0.3m_6.5s_720deg": (6.5, "−8 %", "+1 %"),
         "TRD_2D_0.3m_2.4s_270deg": (2.4, "+26 %", "+44 %")}
dt = 0.01
results = {}
for case, (te, peer_l, peer_pl) in CASES.items():
    traj = np.loadtxt(DATA / f"{case}.traj.csv", delimiter=",", skiprows=1)
    height = np.loadtxt(DATA / f"{case}.height.csv", delimiter=",", skiprows=1)
    n = round((1.0 + te + 5.0) / dt) + 1  # the trajectory, padded with rest
    t = np.arange(n) * dt
    ax, ay = np.zeros(n), np.zeros(n)
    ax[: len(traj)], ay[: len(traj)] = traj[:, 3], traj[:, 4]
    slosh = planar_slosh(modes, t, ax, ay)
    c = compare_wall_height(t, slosh.wall_height_m, height[:, 0], 1e-3 * height[:, 1],
                            window_s=(1.0, 1.0 + te + 3.0))
    results[case] = c
    print(f"{case:25s} measured peak {1e3 * c.measured_peak_m:5.1f} mm, "
          f"predicted {1e3 * c.predicted_peak_m:5.1f} mm: peak error {c.peak_error_pct:+6.1f} % "
          f"(peers: L {peer_l}, PL {peer_pl}), "
          f"RMS {1e3 * c.rms_error_m:4.2f} mm, lag {c.lag_s:.2f} s")
median = np.median([abs(c.peak_error_pct) for c in results.values()])
print(f"median |peak error| of this model: {median:.1f} %")

# %%
# The measured ``|h|`` against the prediction, on the trajectory clock.
fig, axes = new_subplots(3, 1, figsize=(8, 7.5), layout="constrained", sharey=True)
for axis, (case, c) in zip(axes, results.items(), strict=True):
    axis.plot(c.time_s, 1e3 * c.measured_m, lw=1, label="measured |h| (cameras)")
    axis.plot(c.time_s, 1e3 * c.predicted_m, lw=1.2, label="predicted (axisymmetric FE, linear)")
    axis.set_title(f"{case}: peak error {c.peak_error_pct:+.1f} %", fontsize=10)
    axis.set_ylabel("wall height [mm]")
axes[-1].set_xlabel("time on the trajectory clock [s] (the motion starts at 1 s)")
axes[0].legend(loc="upper right", fontsize=8)

# %%
# What the model gets wrong, and why
# ----------------------------------
# - **The gain during the motion.** Where the slosh is large (the lissajous eight and the
#   three-quarter circle, peaks of more than half the radius) the linear prediction runs high,
#   as the peers' linear models do. At that amplitude real sloshing is no longer linear: the
#   wave steepens, its frequency softens and energy goes into breaking and swirl, none of which
#   linear potential flow has.
# - **The ripple after the motion.** Once the robot stops on the eight and the circle, the
#   prediction decays to almost nothing while the record keeps a ripple of a few millimetres:
#   higher modes and swirl that the first azimuthal harmonic leaves out, and the cameras' own
#   noise. Most of the RMS error is this ripple.
# - **The decay after an abrupt stop.** After the three-quarter circle the predicted residual
#   wave is larger and dies out more slowly than the measured one: the damping is only the
#   laminar Stokes layer at the wall and floor (the damping ratio printed above), while in a
#   container this small the contact line and the free surface dissipate more.
# - **The phase is not predicted.** The camera clock is not the trajectory's, so each record is
#   shifted by its lag of best correlation before comparing; a constant phase error of the
#   model would be absorbed into that lag.
