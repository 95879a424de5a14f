"""The mapped (tensor-grid) mesh of containers of revolution: against Triangle, and without it."""

import subprocess
import sys

import numpy as np
import pytest

from sloshshaper import SloshshaperError
from sloshshaper.liquid import Prismatic, bottle, cone, flask
from sloshshaper.liquid.container_fe import container_model, frequencies_against_fill
from sloshshaper.liquid.section_mapped import mapped_section_mesh
from sloshshaper.liquid.section_mesh import _tri_signed

BOTTLE = bottle(0.04, 0.12, 0.03, 0.012, 0.04)


@pytest.mark.parametrize("shape, fill", [(BOTTLE, 0.10), (BOTTLE, 0.14), (BOTTLE, 0.17),
                                         (flask(0.05, 0.10, 0.015, 0.05), 0.06), (cone(0.05, 0.1), 0.07)])
def test_mapped_mesh_agrees_with_triangle(shape, fill):
    # two independent meshes of the same section: the first three frequencies agree to the
    # discretisation error of the default mesh (each within 0.1 % of the cylinder's theory)
    a = container_model(shape, fill, mesher="mapped").frequencies_hz[:3]
    b = container_model(shape, fill, mesher="triangle").frequencies_hz[:3]
    assert a == pytest.approx(b, rel=1e-3)


def test_pointed_bottom_collapses_to_one_node():
    c = cone(0.05, 0.1)
    mesh = mapped_section_mesh(c.liquid_section(0.06), 0.06, 24, grading=0.05)
    assert np.unique(mesh.points, axis=0).shape[0] == mesh.points.shape[0]
    assert np.all(_tri_signed(mesh.points, mesh.triangles) > 0)
    assert np.sum(np.all(mesh.points == [0.0, 0.0], axis=1)) == 1
    # every corner of the section is a node: the wall is exact
    for corner in c.liquid_section(0.06):
        assert np.any(np.all(np.isclose(mesh.points, corner, rtol=0, atol=1e-15), axis=1)), corner


def test_fill_curve_meshers_agree_through_the_neck():
    fills = np.linspace(0.10, 0.18, 5)
    a = frequencies_against_fill(BOTTLE, fills, count=1, mesher="mapped")
    b = frequencies_against_fill(BOTTLE, fills, count=1, mesher="triangle")
    assert a == pytest.approx(b, rel=2e-3)


def test_containers_of_revolution_do_not_import_triangle():
    code = ("import sys; from sloshshaper.liquid import bottle, container_modes; "
            "container_modes(bottle(0.04, 0.12, 0.03, 0.012, 0.04), 0.14); "
            "print('triangle' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_mapped_mesher_refuses_a_trough_and_unknown_names():
    trough = Prismatic([(0, 0), (0.2, 0), (0.2, 0.1), (0, 0.1)], 0.5)
    with pytest.raises(SloshshaperError, match="containers of revolution"):
        container_model(trough, 0.05, mesher="mapped")
    with pytest.raises(SloshshaperError, match="mesher must be one of"):
        container_model(BOTTLE, 0.05, mesher="gmsh")
