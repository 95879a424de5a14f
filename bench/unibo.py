"""Validation on measured slosh: the three planar UNIBO experiments (data/unibo/, README there).

An upright cylinder (R = 49 mm, 80 mm of water) carried by a robot along a lissajous eight
(LE), a circle (RD) and a three-quarter circle (TRD). For each case: the first-harmonic modes
of the cylinder by the axisymmetric FE (boundary-layer damping), the wall height around the
perimeter under the commanded accelerations (sloshshaper.simulate.planar), the lag of best
correlation against the camera record, then over the motion and 3 s after it the peak error
(predicted − measured maximum of |h|, in % of the measured) and the RMS error (mm), beside
the peers' peak errors quoted in the README.

    .venv/bin/python bench/unibo.py [--figure unibo.png] [--modes N]

Prints, never asserts.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sloshshaper.analysis import compare_wall_height
from sloshshaper.liquid import Cylinder, container_modes
from sloshshaper.simulate.planar import planar_slosh

DATA = Path(__file__).resolve().parent.parent / "data" / "unibo"
RADIUS_M, FILL_M = 0.049, 0.08  # HeightComparisons.m (README)
AFTER_S = 3.0  # the README's window: the motion and 3 s after it
# case: (motion duration Te s, measured peak mm, peer "L" peak error %, peer "PL" %) -- README table
CASES = {
    "LE_2D_0m_5s_900deg": (5.0, 28.9, +21, +48),
    "RD_2D_0.3m_6.5s_720deg": (6.5, 25.3, -8, +1),
    "TRD_2D_0.3m_2.4s_270deg": (2.4, 22.5, +26, +44),
}


def load(case: str) -> tuple[np.ndarray, np.ndarray]:
    """(trajectory columns t, x, y, ax, ay, theta) and (height columns t, h_mm) of a case."""
    traj = np.loadtxt(DATA / f"{case}.traj.csv", delimiter=",", skiprows=1)
    height = np.loadtxt(DATA / f"{case}.height.csv", delimiter=",", skiprows=1)
    return traj, height


def predict(modes, traj: np.ndarray, te: float) -> tuple[np.ndarray, np.ndarray]:
    """Predicted perimeter-maximum wall height, mm, on the trajectory clock padded with rest."""
    dt = 0.01
    t_end = 1.0 + te + AFTER_S + 2.0
    n = round(t_end / dt) + 1
    t = np.arange(n) * dt
    ax = np.zeros(n)
    ay = np.zeros(n)
    k = traj.shape[0]
    ax[:k], ay[:k] = traj[:, 3], traj[:, 4]
    slosh = planar_slosh(modes, t, ax, ay)
    return t, slosh.wall_height_m * 1e3


def errors(t_pred, h_pred, t_meas, h_meas, te: float) -> dict:
    """Peak error (%), RMS error (mm), lag, peaks, and the compared curves (mm), by the library."""
    c = compare_wall_height(t_pred, h_pred * 1e-3, t_meas, h_meas * 1e-3,
                            window_s=(1.0, 1.0 + te + AFTER_S), lag_step_s=1.0 / 120.0)
    return {
        "measured_peak_mm": 1e3 * c.measured_peak_m,
        "predicted_peak_mm": 1e3 * c.predicted_peak_m,
        "peak_error_pct": c.peak_error_pct,
        "rms_error_mm": 1e3 * c.rms_error_m,
        "lag_s": c.lag_s,
        "t": c.time_s,
        "meas": 1e3 * c.measured_m,
        "pred": 1e3 * c.predicted_m,
    }


def main(argv=None) -> None:
    """Print the table; optionally save the figure of measured against predicted."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", type=Path, help="save measured vs predicted to this PNG")
    ap.add_argument("--modes", type=int, default=10, help="first-harmonic modes kept (default 10)")
    args = ap.parse_args(argv)
    modes = container_modes(Cylinder(RADIUS_M, 0.2), FILL_M).truncated(args.modes)
    print(f"cylinder R {RADIUS_M * 1e3:.0f} mm, fill {FILL_M * 1e3:.0f} mm: "
          f"f1 = {modes.frequencies_hz[0]:.4f} Hz "
          f"(ω1 = {modes.omegas[0]:.3f} rad/s; the peers set 18.961), ζ1 = {modes.damping_ratios[0]:.4f} "
          f"(boundary layer), {modes.count} modes")
    cols = ("meas pk", "pred pk", "peak err", "RMS", "lag", "peer L", "peer PL")
    widths = (8, 8, 9, 7, 7, 7, 7)
    print(f"{'case':26s} " + " ".join(f"{c:>{w}s}" for c, w in zip(cols, widths, strict=True)))
    rows = {}
    for case, (te, readme_peak, peer_l, peer_pl) in CASES.items():
        traj, height = load(case)
        t_pred, h_pred = predict(modes, traj, te)
        e = errors(t_pred, h_pred, height[:, 0], height[:, 1], te)
        lag = e["lag_s"]
        rows[case] = e
        print(f"{case:26s} {e['measured_peak_mm']:6.1f}mm {e['predicted_peak_mm']:6.1f}mm "
              f"{e['peak_error_pct']:+8.1f}% {e['rms_error_mm']:5.2f}mm {lag:6.2f}s "
              f"{peer_l:+6d}% {peer_pl:+6d}%   (README measured peak {readme_peak} mm)")
    med = np.median([abs(e["peak_error_pct"]) for e in rows.values()])
    print(f"median |peak error|: this model {med:.1f} %, peer L {np.median([21, 8, 26]):.0f} %, "
          f"peer PL {np.median([48, 1, 44]):.0f} %")
    if args.figure:
        _figure(rows, args.figure)
        print(f"figure: {args.figure}")


def _figure(rows: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")  # a bench script, not library code
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(rows), 1, figsize=(8, 2.6 * len(rows)), constrained_layout=True)
    for ax, (case, e) in zip(axes, rows.items(), strict=True):
        ax.plot(e["t"], e["meas"], lw=1, label="measured |h| (camera)")
        ax.plot(e["t"], e["pred"], lw=1.2, label="predicted, axisymmetric FE, linear")
        ax.set_title(f"{case}: peak error {e['peak_error_pct']:+.1f} %, RMS {e['rms_error_mm']:.2f} mm")
        ax.set_ylabel("wall slosh height [mm]")
    axes[-1].set_xlabel("time on the trajectory clock [s] (motion starts at 1 s)")
    axes[0].legend(loc="upper right")
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
