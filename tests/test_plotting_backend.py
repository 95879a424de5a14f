"""Plotting never switches the user's matplotlib backend (issue 12): no ``matplotlib.use`` in
the library, and a process whose backend is ``svg`` still has it after drawing and saving
a shaper, a simulation and a report figure."""

import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

SCRIPT = r"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("svg")

from sloshshaper.plotting.report import figure_png, summary_plot
from sloshshaper.plotting.shapers import save_figure
from sloshshaper.rig import preset
from sloshshaper.shapers import sensitivity_curve, shaper_overview, zv, zvd
from sloshshaper.simulate import simulate

out = Path(sys.argv[1])
rig = preset("thesis-lab")
shaper = zvd(2.5, 0.02)
curve = sensitivity_curve(shaper, 2.5, 0.02)
save_figure(curve.plot().figure, out / "sensitivity.png")
save_figure(shaper_overview(shaper, 2.5, 0.02).plot(), out / "overview.svg")
res = simulate(rig, zv(2.5, 0.02), duration_s=3.0)
res.plot(out / "move.png")
rows = [{"name": "ZV", "residual_mm": 1.0, "peak_mm": 2.0, "settling_time_s": 3.0}]
assert figure_png(summary_plot(rows)).startswith(b"\x89PNG")
print("pyplot imported:", "matplotlib.pyplot" in sys.modules)
print(matplotlib.get_backend())
"""


def test_no_matplotlib_use_in_the_library():
    hits = [
        f"{p}:{i}"
        for p in (SRC / "sloshshaper").rglob("*.py")
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if "matplotlib.use" in line
    ]
    assert hits == []


def test_plotting_keeps_the_users_backend(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-1] == "svg"
    for name in ("sensitivity.png", "overview.svg", "move.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert "pyplot imported: False" in proc.stdout  # figures are built without pyplot
