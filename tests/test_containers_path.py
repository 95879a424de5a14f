"""Planar paths on a rig's axis: simulate_path and ``simulate --path`` (one 1-D run per direction)."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.cli import main
from sloshshaper.liquid import Cylinder, Prismatic
from sloshshaper.rig import preset
from sloshshaper.shapers.profile_types import SampledProfile
from sloshshaper.simulate import simulate
from sloshshaper.simulate.planar import PlanarPath, load_path_csv, simulate_path

T = np.round(np.arange(0.0, 1.51, 0.01), 10)
S = 0.2 * (1 - np.cos(np.pi * np.clip(T / 1.2, 0, 1)))  # a smooth 0.4 m move in 1.2 s, peak a 1.4 m/s²


def _cup(axis: str = "ideal"):
    rig = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), 0.08)
    return rig if axis == "ideal" else rig.with_axis(preset("belt-servo").axis)


def _write(tmp_path, t, x, y, name="path.csv"):
    p = tmp_path / name
    np.savetxt(p, np.column_stack([t, x, y]), delimiter=",", header="time_s,x_m,y_m", comments="",
               fmt="%.12g")
    return p


@pytest.mark.parametrize("rig", [_cup(), _cup("servo"), preset("thesis-lab").with_command(duration_s=None)],
                         ids=["cup-ideal", "cup-servo", "lab-dc-motor"])
def test_path_along_x_is_the_1d_move(rig):
    one = simulate(rig, command=SampledProfile(T, S), keep_nodes=True)
    out = simulate_path(rig, PlanarPath(T, S, 0 * S), dt_s=one.dt_s)
    assert out.runs["y"] is None
    n = min(one.t_s.size, out.time_s.size)
    if rig.tank.container is not None:  # the m = 1 wall elevation is antisymmetric: |rear wall| on both sides
        expect = np.abs(one.wall_elevation_m)
    else:  # a rectangular tank moved along x: the largest |η| of the surface, seen at the y walls
        expect = np.abs(one.node_elevation_m).max(axis=1)
    assert out.wall_height_m[:n] == pytest.approx(expect[:n], abs=1e-15)
    assert out.peak_wall_m == pytest.approx(expect.max(), rel=1e-12)  # sampled (peak_slosh_m is refined)
    assert out.peak_wall_m == pytest.approx(one.peak_slosh_m, rel=1e-3)


@pytest.mark.parametrize("axis", ["ideal", "servo"])
@pytest.mark.parametrize("angle_deg", [45.0, 120.0, -30.0])
def test_cylinder_is_isotropic(axis, angle_deg):
    # a container of revolution on a straight line at any angle: the same peak as the 1-D move of the same
    # distance (linear axes: the servo's limits are not reached by this move)
    rig = _cup(axis)
    one = simulate(rig, command=SampledProfile(T, S))
    a = np.radians(angle_deg)
    out = simulate_path(rig, PlanarPath(T, S * np.cos(a), S * np.sin(a)), dt_s=one.dt_s)
    n = min(one.t_s.size, out.time_s.size)
    assert out.wall_height_m[:n] == pytest.approx(np.abs(one.wall_elevation_m[:n]), rel=1e-9, abs=1e-12)


def test_rectangular_corner_rule_one_mode():
    # Hand-derived: with the first mode only, η_x(x, t) = A(t) cos(πx/L) and η_y(y, t) = B(t) cos(πy/W)
    # (analytic shapes, 1 at the rear walls x = 0, y = 0). On the perimeter the elevation is
    # A cos(πx/L) + B cos(πy/W) with x ∈ {0, L} or y ∈ {0, W}; its largest magnitude is at the corner
    # whose signs match: |A| + |B|.
    rig = preset("gantry-ideal").with_liquid(model="analytic", max_modes=1)
    out = simulate_path(rig, PlanarPath(T, S, 0.3 * S))
    a = out.runs["x"].wall_elevation_m
    b = out.runs["y"].wall_elevation_m
    assert out.runs["x"].node_elevation_m[:, -1] == pytest.approx(-a, abs=1e-15)  # antisymmetric: cos(π) = −1
    assert out.wall_height_m == pytest.approx(np.abs(a) + np.abs(b), rel=1e-12, abs=1e-15)
    # the y run sees the tank turned: its first mode is the width's, 0.1 m (f = √(gk tanh kh)/2π, k = π/W)
    k = np.pi / rig.tank.width_m
    f_w = np.sqrt(9.81 * k * np.tanh(k * rig.tank.fill_m)) / (2 * np.pi)
    from sloshshaper.simulate.planar import _y_rig

    assert _y_rig(rig).modes().frequencies_hz[0] == pytest.approx(f_w, rel=1e-12)


def test_rectangular_perimeter_max_by_brute_force():
    # every mode of the FE model: the vectorized max equals a loop over every perimeter point
    rig = preset("gantry-ideal")
    path = PlanarPath(T, S, -0.5 * S)
    out = simulate_path(rig, path)
    ex, ey = out.runs["x"].node_elevation_m, out.runs["y"].node_elevation_m
    brute = np.zeros(out.time_s.size)
    for k in range(out.time_s.size):
        pts = [ex[k, i] + ey[k, j] for i in (0, -1) for j in range(ey.shape[1])]
        pts += [ex[k, i] + ey[k, j] for j in (0, -1) for i in range(ex.shape[1])]
        brute[k] = np.max(np.abs(pts))
    assert out.wall_height_m == pytest.approx(brute, rel=1e-14, abs=1e-16)


def test_trough_and_still_path_are_refused():
    box = Prismatic([(0, 0), (0.2, 0), (0.2, 0.1), (0, 0.1)], 0.5)
    trough = preset("gantry-ideal").with_container(box, 0.05)
    with pytest.raises(SloshshaperError, match="prismatic trough"):
        simulate_path(trough, PlanarPath(T, S, S))
    with pytest.raises(SloshshaperError, match="does not move"):
        simulate_path(_cup(), PlanarPath(T, 0 * S + 0.1, 0 * S))


def test_path_csv(tmp_path):
    p = _write(tmp_path, T, S, 0.5 * S)
    path = load_path_csv(p)
    assert path.time_s == pytest.approx(T) and path.y_m == pytest.approx(0.5 * S)
    bad = _write(tmp_path, [0.0, 0.1, 0.1, 0.3], [0, 0.1, 0.2, 0.3], [0, 0, 0, 0], "bad.csv")
    with pytest.raises(SloshshaperError, match=r"row 3 has time_s = 0.1 s after 0.1 s in row 2"):
        load_path_csv(bad)
    (tmp_path / "cols.csv").write_text("time_s,x_m\n0,0\n1,1\n", encoding="utf-8")
    with pytest.raises(SloshshaperError, match="missing column y_m"):
        load_path_csv(tmp_path / "cols.csv")
    (tmp_path / "cell.csv").write_text("time_s,x_m,y_m\n0,0,0\n1,abc,1\n", encoding="utf-8")
    with pytest.raises(SloshshaperError, match="row 2 x_m must be a number"):
        load_path_csv(tmp_path / "cell.csv")


def test_simulate_path_cli_equals_library(capsys, tmp_path):
    p = _write(tmp_path, T, S / np.sqrt(2), S / np.sqrt(2))
    csv, fig = tmp_path / "out.csv", tmp_path / "out.png"
    code = main(["simulate", "--preset", "gantry-ideal",
                 "--container", "cylinder:radius_mm=49,height_mm=150,fill_mm=80", "--path", str(p),
                 "--json", "--csv", str(csv), "--plot", str(fig)])
    out, err = capsys.readouterr()
    assert code == 0, err
    d = json.loads(out)
    lib = simulate_path(_cup(), load_path_csv(p))
    assert d["peak_wall_m"] == pytest.approx(lib.peak_wall_m, rel=1e-12)
    assert d["residual_wall_m"] == pytest.approx(lib.residual_wall_m, rel=1e-12)
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table[:, -1] == pytest.approx(lib.wall_height_m, rel=1e-8, abs=1e-12)
    assert fig.stat().st_size > 0


def test_simulate_path_cli_bad_time_is_one_line(capsys, tmp_path):
    bad = _write(tmp_path, [0.0, 0.2, 0.1], [0, 0.1, 0.2], [0, 0, 0], "bad.csv")
    assert main(["simulate", "--preset", "gantry-ideal", "--path", str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1
    assert "row 3" in err and "Traceback" not in err


@settings(max_examples=8, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(0.2, 1.0))
def test_rotating_any_path_leaves_the_cylinders_slosh_unchanged(phi, ratio):
    # an L-shaped path (x then y): rotated about the start by φ, the perimeter maximum √(A² + B²)
    # of a container of revolution is the same at every instant (linear theory, isotropic axes)
    rig = _cup()
    x = np.interp(T, [0, 0.6, 1.5], [0, 0.3, 0.3])
    y = np.interp(T, [0, 0.6, 1.2, 1.5], [0, 0, 0.3 * ratio, 0.3 * ratio])
    base = simulate_path(rig, PlanarPath(T, x, y), dt_s=0.005)
    c, s = np.cos(phi), np.sin(phi)
    turned = simulate_path(rig, PlanarPath(T, c * x - s * y, s * x + c * y), dt_s=0.005)
    assert turned.wall_height_m == pytest.approx(base.wall_height_m, rel=1e-9, abs=1e-12)
