"""The report of a rig that carries a container describes and models that container, not a box.

Section 1's frequencies are the container's own finite element modes (the same as ``rig.modes()``:
the same answer from the CLI and the library), beside the closed form only where one exists;
the design's and the fill curve's reference column follows the same rule.

Reference for the cylinder: the potential-flow theory of the upright circular cylinder,
ω_1n² = (g ξ_1n / R) tanh(ξ_1n h / R), ξ_1n the roots of J1' (H. N. Abramson, *The Dynamic Behavior
of Liquids in Moving Containers*, NASA SP-106, 1966, ch. 2; R. A. Ibrahim, *Liquid Sloshing
Dynamics*, 2005, §2.4), with ξ from SciPy's ``jnp_zeros`` here, not from the project's code.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import special

from sloshshaper.analysis import fill_frequency_curve
from sloshshaper.analysis.closed_form import (
    NO_CLOSED_FORM,
    closed_form_first_hz,
    closed_form_frequencies_hz,
    deep_water_first_hz,
)
from sloshshaper.cli import main
from sloshshaper.design.plants import RigPlant
from sloshshaper.liquid import Cylinder
from sloshshaper.liquid.container_spec import container_from_table
from sloshshaper.rig import preset

G = 9.81  # m/s², the rig's gravity
R_M, WALL_M, FILL_M = 0.049, 0.150, 0.080  # the unibo cylinder of issue 14
CYLINDER = "cylinder:radius_mm=49,height_mm=150,fill_mm=80"
CONE = "cone:top_radius_mm=50,bottom_radius_mm=30,height_mm=100,fill_mm=60"


def _bessel_hz(radius_m: float, fill_m: float, count: int) -> np.ndarray:
    xi = special.jnp_zeros(1, count)
    return np.sqrt(G * xi / radius_m * np.tanh(xi * fill_m / radius_m)) / (2 * np.pi)


def _report(tmp_path: Path, container: str, sections: str = "1") -> tuple[dict, str, Path]:
    out = tmp_path / "r"
    args = ["report", "--quick", "--container", container, "--sections", sections, "--out", str(out)]
    assert main(args) == 0
    doc = json.loads((out / "report.json").read_text())
    page = re.sub(r"</?span[^>]*>", "", (out / "report.html").read_text())  # numbers are inline spans
    text = html.unescape(re.sub(r"<[^>]+>", " ", page))
    return doc, text, out


@pytest.fixture(scope="module")
def cylinder_report(tmp_path_factory):
    return _report(tmp_path_factory.mktemp("cyl"), CYLINDER)


def test_cylinder_section_1_frequencies_are_the_rigs_modes_and_the_bessel_theory(cylinder_report):
    doc, _, _ = cylinder_report
    (sec,) = [s for s in doc["sections"] if s["number"] == 1]
    assert sec["status"] == "ok"
    table = sec["tables"][0]
    assert "Bessel" in " ".join(table["columns"])
    rows = np.array([[r[2], r[3]] for r in table["rows"]], dtype=float)
    fe, closed = rows[:, 0], rows[:, 1]
    rig = preset("thesis-lab").with_container(Cylinder.from_mm(49, 150), FILL_M)  # the library's answer
    kept = np.asarray(rig.modes().frequencies_hz, dtype=float)
    n = min(fe.size, kept.size)
    assert n >= 3
    np.testing.assert_allclose(fe[:n], kept[:n], rtol=1e-12)
    theory = _bessel_hz(R_M, FILL_M, fe.size)
    np.testing.assert_allclose(closed, theory, rtol=1e-12)  # the column is the theory itself
    np.testing.assert_allclose(fe[:3], theory[:3], rtol=1e-3)  # issue 14: 0.1 % on the default mesh
    kept_table = sec["tables"][1]
    np.testing.assert_allclose([r[1] for r in kept_table["rows"]], kept, rtol=1e-12)


def test_cylinder_report_describes_the_container_not_a_rectangle(cylinder_report):
    doc, text, _ = cylinder_report
    (sec,) = [s for s in doc["sections"] if s["number"] == 1]
    shown = text[text.index("The cart carries"):]
    assert "rectangular" not in shown.lower()
    assert "eq. 2-7" not in shown
    assert "cylinder of 49 mm inside radius and 150 mm wall height" in shown
    assert sec["values"]["radius_mm"] == pytest.approx(49.0)
    assert sec["values"]["fill_mm"] == pytest.approx(80.0)
    assert sec["values"]["liquid_kg"] == pytest.approx(1000 * np.pi * R_M**2 * FILL_M, rel=1e-9)


def test_cylinder_report_has_the_container_figure(cylinder_report):
    doc, _, out = cylinder_report
    (sec,) = [s for s in doc["sections"] if s["number"] == 1]
    keys = [f["key"] for f in sec["figures"]]
    assert keys == ["fig-container-modes"]
    with Image.open(out / "figures" / "fig-container-modes.png") as im:
        assert im.size[0] > im.size[1] > 100  # the mesh and three mode panels side by side


def test_a_container_without_closed_form_says_so(tmp_path):
    doc, text, out = _report(tmp_path, CONE, "1,3")
    (sec, zv) = [s for s in doc["sections"] if s["number"] in (1, 3)]
    (fig_4_9,) = [f for f in zv["figures"] if f["key"] == "fig-4-9-frequency-vs-fill"]
    assert zv["status"] == "ok" and "no closed form" in fig_4_9["caption"]
    (curve,) = [c for c in zv["curves"] if c["key"] == "frequency_vs_fill"]
    i = curve["columns"].index("analytic_hz")
    assert {line.split(",")[i] for line in (out / curve["file"]).read_text().splitlines()[1:]} == {""}
    table = sec["tables"][0]
    assert {r[3] for r in table["rows"]} == {NO_CLOSED_FORM}
    assert all(isinstance(r[2], float) and r[2] > 0 for r in table["rows"])
    assert "rectangular" not in text[text.index("The cart carries"):].lower()
    assert "cone" in text[text.index("The cart carries"):]


def test_closed_form_per_container():
    cyl = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), FILL_M)
    theory = _bessel_hz(R_M, FILL_M, 4)
    np.testing.assert_allclose(closed_form_frequencies_hz(cyl.tank, 4), theory, rtol=1e-12)
    assert deep_water_first_hz(cyl.tank) == pytest.approx(np.sqrt(G * 1.8411837813 / R_M) / (2 * np.pi))
    box = preset("thesis-lab")  # thesis eq. 2-7, k_n = nπ/L
    L, h = float(box.tank.length_m), float(box.tank.fill_m)
    k = np.arange(1, 4) * np.pi / L
    eq_2_7 = np.sqrt(G * k * np.tanh(k * h)) / (2 * np.pi)
    np.testing.assert_allclose(closed_form_frequencies_hz(box.tank, 3), eq_2_7, rtol=1e-12)
    cone = preset("gantry-ideal").with_container(
        container_from_table("axisymmetric", {"named": "cone", "top_radius_mm": 50, "bottom_radius_mm": 30,
                                              "height_mm": 100}), 0.06)
    assert closed_form_frequencies_hz(cone.tank, 3) is None and deep_water_first_hz(cone.tank) is None
    assert np.all(np.isnan(closed_form_first_hz(cone.tank, [0.03, 0.06])))


def test_design_and_fill_curve_reference_is_the_containers_closed_form():
    rig = preset("gantry-ideal").with_container(Cylinder.from_mm(49, 150), FILL_M)
    fills = np.array([0.04, 0.08])
    model, reference = RigPlant(rig).frequencies_hz(fills)
    np.testing.assert_allclose(reference, [_bessel_hz(R_M, f, 1)[0] for f in fills], rtol=1e-12)
    np.testing.assert_allclose(model, reference, rtol=1e-3)
    curve = fill_frequency_curve(rig, [0.5, 1.0])
    np.testing.assert_allclose(curve.analytic_hz, [_bessel_hz(R_M, f, 1)[0] for f in fills], rtol=1e-12)


def test_cylinder_spectrum_marks_and_fill_curve_use_the_bessel_theory(tmp_path):
    out = tmp_path / "r"
    assert main(["report", "--quick", "--container", CYLINDER, "--sections", "2,3", "--out", str(out)]) == 0
    doc = json.loads((out / "report.json").read_text())
    by_number = {s["number"]: s for s in doc["sections"]}
    assert by_number[2]["status"] == by_number[3]["status"] == "ok"
    captions = " ".join(f["caption"] for n in (2, 3) for f in by_number[n]["figures"])
    assert "odd modes" not in captions and "eq. 2-7" not in captions and "Bessel roots" in captions
    assert by_number[3]["values"]["deep_hz"] == pytest.approx(np.sqrt(G * 1.8411837813 / R_M) / (2 * np.pi))
    (curve,) = [c for c in by_number[3]["curves"] if c["key"] == "frequency_vs_fill"]
    col = {name: i for i, name in enumerate(curve["columns"])}
    rows = np.genfromtxt(out / curve["file"], delimiter=",", skip_header=1, ndmin=2)
    theory = [_bessel_hz(R_M, h, 1)[0] for h in rows[:, col["fill_m"]]]
    np.testing.assert_allclose(rows[:, col["analytic_hz"]], theory, rtol=1e-8)  # the CSV keeps 9 digits


def test_a_rig_file_with_a_tank_shape_gives_the_same_section_1(cylinder_report, tmp_path):
    from sloshshaper.io.config import save_rig

    doc, _, _ = cylinder_report
    rig = preset("thesis-lab").with_container(Cylinder.from_mm(49, 150), FILL_M)
    cfg = save_rig(tmp_path / "rig.toml", rig)
    assert re.search(r'^shape\s*= "cylinder"', cfg.read_text(), re.M)  # a rig file's [tank] table
    out = tmp_path / "r"
    assert main(["report", "--quick", "--config", str(cfg), "--sections", "1", "--out", str(out)]) == 0
    from_file = json.loads((out / "report.json").read_text())["sections"][0]
    from_flag = doc["sections"][0]
    assert from_file["tables"][0] == from_flag["tables"][0]
    assert from_file["values"]["radius_mm"] == from_flag["values"]["radius_mm"]
