"""Bad container input on the command line (issue 14's list): one line, exit 2, naming the point."""

import pytest

from _clicheck import refused


@pytest.mark.parametrize(
    "spec, words",
    [
        # self-intersecting profile: it comes back to the axis between its ends
        ("axisymmetric:profile_mm=0 0;40 0;0 50;40 100,fill_mm=30",
         ["self-intersecting", "point 2", "(0, 50) mm"]),
        # open profile: it does not start on the axis
        ("axisymmetric:profile_mm=10 0;40 0;40 100,fill_mm=30", ["open", "point 0", "(10, 0) mm"]),
        # non-monotonic profile: z goes down along the wall
        ("axisymmetric:profile_mm=0 0;40 0;40 100;40 90,fill_mm=30",
         ["z must increase", "point 3", "(40, 90) mm"]),
        # negative radius
        ("axisymmetric:profile_mm=0 0;-40 0;40 100,fill_mm=30",
         ["negative radius", "point 1", "(-40, 0) mm"]),
        # fill above the container, and at zero
        ("cylinder:radius_mm=49,height_mm=150,fill_mm=200", ["fill", "0.15 m", "0.2 m"]),
        ("cylinder:radius_mm=49,height_mm=150,fill_mm=0", ["fill", "> 0"]),
        ("bottle:body_radius_mm=40,body_height_mm=120,shoulder_height_mm=30,neck_radius_mm=12,neck_height_mm=40,"
         "fill_mm=190", ["fill", "0.19 m"]),
        # polygon with too few points, and a self-intersecting one
        ("prismatic:section_mm=0 0;100 0,length_mm=100,fill_mm=10", ["at least 3 points", "got 2"]),
        ("prismatic:section_mm=0 0;100 100;100 0;0 100,length_mm=100,fill_mm=10",
         ["self-intersecting", "edge 0-1"]),
        # the syntax of the option
        ("axisymmetric:profile_mm=0 0;40,fill_mm=3", ["point 1", "two numbers"]),
        ("cylinder:radius_mm=abc,height_mm=100", ["radius_mm", "number"]),
        ("cylinder:radius_mm=49", ["missing key height_mm"]),
        ("cylinder:radius_mm=49,radius_m=0.049,height_mm=100", ["not both"]),
        ("sphere:radius_mm=3", ["unknown shape 'sphere'"]),
        ("beaker:radius_mm=40,height_mm=100,colour_mm=3", ["unknown key", "colour_mm"]),
    ],
)
@pytest.mark.parametrize("cmd", [["modes"], ["simulate"]])
def test_bad_container_is_one_line(capsys, cmd, spec, words):
    refused(capsys, [*cmd, "--container", spec], "--container", *words)


def test_bad_fill_range_is_one_line(capsys):
    cup = ["--container", "cylinder:radius_mm=49,height_mm=150"]
    refused(capsys, ["modes", *cup, "--fill-range", "0.05:0.2"], "fill", "0.155 m", "rim")
    refused(capsys, ["modes", *cup, "--fill-range", "0:0.1"], "--fill-range", "0 < LO < HI")
    refused(capsys, ["modes", *cup, "--fill-range", "0.02:0.1:1"], "--fill-range N", ">= 2")
    refused(capsys, ["modes", *cup, "--fill-range", "0.02:0.1", "--fill", "0.05"], "not both")
    refused(capsys, ["modes", "--length", "0.1", "--width", "0.1", "--plot-mesh", "m.png", "--fill", "0.04"],
             "--plot-mesh", "rectangular")


def test_bad_rig_file_tank_is_one_line(capsys, tmp_path):
    from sloshshaper.io.config import rig_to_toml
    from sloshshaper.rig import preset

    text = rig_to_toml(preset("gantry-ideal"))
    head, rest = text.split("[tank]\n", 1)
    _, after = rest.split("\n\n", 1)
    bad = head + '[tank]\nshape = "axisymmetric"\nprofile_mm = [[0, 0], [40, 0], [0, 50], [40, 100]]\n' \
        "fill_mm = 30\n\n" + after
    p = tmp_path / "rig.toml"
    p.write_text(bad, encoding="utf-8")
    refused(capsys, ["simulate", "--config", str(p)], str(p), "[tank]", "point 2", "(0, 50) mm")
