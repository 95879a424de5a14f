"""One colour/style table, kept on the shaper-family registry, read by every figure (issue 12)."""

import pytest
from matplotlib.colors import to_hex

from sloshshaper._errors import SloshshaperError
from sloshshaper.plotting.analysis import shaper_style
from sloshshaper.shapers import SHAPERS, get_family
from sloshshaper.shapers.families import STYLES, LineStyle, ShaperFamily, style_of, zv
from sloshshaper.shapers.shaper import NEGATIVE_FAMILIES


def test_every_family_has_its_own_colour_and_the_other_kinds_are_in_the_table():
    colours = [to_hex(STYLES[k].color) for k in STYLES]
    assert len(set(colours)) == len(colours)
    assert set(SHAPERS) < set(STYLES)
    assert {"unshaped", "dl", "si", "custom"} <= set(STYLES)
    # the project colours (issue 6): unshaped gray, ZV blue, ZVD orange, DL green
    assert [STYLES[k].color for k in ("unshaped", "zv", "zvd", "dl")] == [
        "tab:gray", "tab:blue", "tab:orange", "tab:green"]


@pytest.mark.parametrize("name", sorted(SHAPERS))
def test_plot_labels_take_the_registry_entry(name):
    want = SHAPERS[name].style.color
    assert shaper_style(name)["color"] == want
    assert shaper_style(f"{name.upper()} (GA)")["color"] == want
    assert shaper_style(f"{name} (closed-form)") == {"color": want, "linestyle": "--"}


def test_labels_name_their_family_by_word_not_by_substring():
    # the old if-chain drew MZV and UM-ZV in ZV's blue, and disagreed with the other map on ZVDD and EI
    assert shaper_style("mzv")["color"] == SHAPERS["mzv"].style.color != SHAPERS["zv"].style.color
    assert shaper_style("um_zv")["color"] == SHAPERS["um_zv"].style.color
    assert shaper_style("ZVDD (closed-form)")["color"] == SHAPERS["zvdd"].style.color
    assert shaper_style("EI (closed-form)")["color"] == SHAPERS["ei"].style.color
    assert shaper_style("linear ZV (closed-form)") == {"color": "tab:blue", "linestyle": "--"}
    assert shaper_style("zv-designed")["color"] == "tab:blue"
    assert shaper_style("DL (GA)")["color"] == "tab:green"
    assert shaper_style("ei2hump")["color"] == SHAPERS["2hump_ei"].style.color
    assert shaper_style("zvd4")["color"] == get_family("zvd4").style.color
    assert shaper_style("something else") == shaper_style("something else")  # unknown: stable colour


def test_style_of_names_and_non_kinds():
    assert style_of("ZVD") is SHAPERS["zvd"].style
    assert style_of("unshaped") is STYLES["unshaped"]
    assert style_of("linear") is None
    with pytest.raises(SloshshaperError, match="colour"):
        LineStyle("")


def test_negative_families_agree_with_the_registry():
    assert {n for n, f in SHAPERS.items() if f.negative} == NEGATIVE_FAMILIES
    with pytest.raises(SloshshaperError, match="NEGATIVE_FAMILIES"):
        ShaperFamily("um_zv", zv, "wrong flag")


def test_the_summary_bars_value_labels_stay_inside_their_axes():
    """The longest bar's value label ran past its axes into the gap (or the next axes)."""
    from sloshshaper.plotting.report import figure_png, summary_plot

    rows = [{"name": "unshaped", "residual_mm": 3.7, "peak_mm": 29.8, "settling_time_s": 1.338},
            {"name": "ZV", "residual_mm": 1.26, "peak_mm": None, "settling_time_s": 1.351}]
    fig = summary_plot(rows)
    figure_png(fig)  # drawn: the text extents are final
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        box = ax.get_window_extent(renderer)
        for text in ax.texts:
            assert text.get_window_extent(renderer).x1 <= box.x1, text.get_text()
