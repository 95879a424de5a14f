"""Shaper figures are drawn from computed data, labelled, and written atomically."""

import pytest

from sloshshaper.shapers import ei, mzv, sensitivity_curve, shaped_step, shaper_overview, si, zv, zvd


@pytest.fixture
def plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_sensitivity_plot_has_one_labelled_line_per_shaper(plt):
    from sloshshaper.plotting.shapers import sensitivity_plot
    from sloshshaper.shapers import SHAPERS

    curves = [sensitivity_curve(s, 2.5, 0.02) for s in (zv(2.5, 0.02), zvd(2.5, 0.02), ei(2.5, 0.02))]
    ax = sensitivity_plot(curves, vtol=0.05)
    labels = [line.get_label() for line in ax.get_lines()]
    assert sum(lab.startswith(("zv ", "zvd ", "ei ")) for lab in labels) == 3
    colours = {line.get_label().split()[0]: line.get_color() for line in ax.get_lines()}
    assert colours["zv"] == SHAPERS["zv"].style.color == "tab:blue"
    assert colours["zvd"] == "tab:orange"
    assert "f / f_design" in ax.get_xlabel() and "%" in ax.get_ylabel() and ax.get_title()


def test_impulse_and_step_plots(plt):
    from sloshshaper.plotting.shapers import impulses_plot, step_response_plot

    ax = impulses_plot([zv(2.0, 0.0), mzv(2.0, 0.0)])
    assert "[ms]" in ax.get_xlabel() and ax.get_legend() is not None
    ax = step_response_plot(shaped_step(zvd(2.0, 0.05), 2.0, 0.05))
    labels = {ln.get_label() for ln in ax.get_lines()}
    assert {"unshaped response", "zvd response", "shaped command"} <= labels
    assert "[s]" in ax.get_xlabel()


def test_shaper_figure_saved_atomically(tmp_path, plt):
    from sloshshaper.plotting.shapers import save_figure, shaper_plot

    s = si(2.2, 2.9, 0.02, 0.05)
    fig = shaper_plot(shaper_overview(s, 2.55, 0.02, band_hz=(2.2, 2.9)))
    assert len(fig.axes) == 3
    out = tmp_path / "si.svg"
    save_figure(fig, out)
    assert out.read_text().lstrip().startswith("<?xml")
    assert [p.name for p in tmp_path.iterdir()] == ["si.svg"]  # no temporary file left behind
