"""The one-command report: structure, traceable numbers, embedded images, real browser, bad input."""

from __future__ import annotations

import base64
import csv
import dataclasses
import html
import io
import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_hex
from PIL import Image

from _textboxes import text_problems
from sloshshaper import SloshshaperError
from sloshshaper._files import MANIFEST
from sloshshaper.cli import main
from sloshshaper.report import (
    Curve,
    Figure,
    ReportData,
    ReportSettings,
    Section,
    Table,
    build_report,
    render_html,
    write_report,
)
from sloshshaper.report.html import format_value
from sloshshaper.report.render import WORKERS_ENV
from sloshshaper.rig import preset

DATA_URI = re.compile(r'src="data:image/(png|gif);base64,([A-Za-z0-9+/=]+)"')


FIGURES: list[dict] = []  # what every figure of the quick report looked like, recorded as it was made
SPECTRA: list = []  # every residual spectrum the quick report computed, recorded as it was made


def _categorical_y(ax) -> bool:
    """A bar chart whose y ticks name the moves (or its neighbours sharing them, ticks blanked) needs no
    y label."""
    labels = [t.get_text() for t in ax.get_yticklabels()]
    if labels and all(lbl == "" for lbl in labels) and len(ax.get_yticks()) == len(ax.patches):
        return True
    return any(lbl and not re.fullmatch(r"[−\-+0-9.e]+", lbl) for lbl in labels)


def _describe(fig) -> dict:
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    sup = fig._suptitle.get_text() if fig._suptitle is not None else ""
    return {
        "titled": bool(sup) or any(ax.get_title() for ax in axes),
        "xlabels": [ax.get_xlabel() for ax in axes],
        "ylabels": [ax.get_ylabel() for ax in axes if not _categorical_y(ax)],
        "zlabels": [ax.get_zlabel() for ax in axes if hasattr(ax, "get_zlabel")],
        "legend": any(ax.get_legend() is not None for ax in axes) or bool(fig.legends),
        "lines": [
            (ln.get_label(), to_hex(ln.get_color()))
            for ax in axes
            for ln in ax.get_lines()
            if not ln.get_label().startswith("_")
        ],
    }


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    import sloshshaper.plotting.report as plotting_report

    out = tmp_path_factory.mktemp("report") / "out"
    real = plotting_report.figure_png

    def recording(fig, **kw):
        FIGURES.append({**_describe(fig), "text_problems": text_problems(fig, kw.get("dpi", 90))})
        return real(fig, **kw)

    import sloshshaper.analysis.spectra as spectra_mod

    real_spectrum = spectra_mod.residual_spectrum

    def recording_spectrum(*a, **kw):
        spec = real_spectrum(*a, **kw)
        SPECTRA.append(spec)
        return spec

    mp = pytest.MonkeyPatch()
    mp.setenv(WORKERS_ENV, "0")  # drawn in this process, so the recorder sees every figure made
    mp.setattr(plotting_report, "figure_png", recording)
    mp.setattr(spectra_mod, "residual_spectrum", recording_spectrum)
    # the quick settings with every figure and the animation (--quick draws the key figures only)
    st = dataclasses.replace(ReportSettings.quick(), figures="all", animation=True)
    try:
        data = build_report(preset("thesis-lab"), settings=st,
                            command="sloshshaper report --preset thesis-lab --quick (with every figure)")
        write_report(data, render_html(data), out)
    finally:
        mp.undo()
    return out


def test_no_text_of_any_figure_is_clipped_or_overlaps_another(quick_report):
    """The simple figures have fixed margins (no layout solver): the margins must hold every label."""
    assert len(FIGURES) >= 15
    bad = {i: f["text_problems"] for i, f in enumerate(FIGURES) if f["text_problems"]}
    assert not bad, bad


@pytest.mark.slow
@pytest.mark.parametrize("name", ["belt-servo", "gantry-ideal"])
def test_no_text_is_clipped_or_overlaps_in_the_other_presets_reports(monkeypatch, name):
    """As above for the servo and ideal presets (their closely spaced modes once overlapped the
    spectrum figures' mode labels)."""
    import sloshshaper.plotting.report as plotting_report

    real = plotting_report.figure_png
    problems = []

    def recording(fig, **kw):
        problems.extend(text_problems(fig, kw.get("dpi", 90)))
        return real(fig, **kw)

    monkeypatch.setenv(WORKERS_ENV, "0")
    monkeypatch.setattr(plotting_report, "figure_png", recording)
    st = dataclasses.replace(ReportSettings.quick(), figures="all", animation=False)
    data = build_report(preset(name), settings=st)
    assert not [s.number for s in data.sections if s.status == "error"]
    assert not problems, problems


def test_spectrum_caption_names_the_padding_actually_applied(quick_report):
    """Review finding: the Fig. 4-8 caption said ×8 whatever n_fft / n_samples was."""
    doc = _json(quick_report)
    key = "fig-4-8-residual-spectrum"
    (sec,) = [s for s in doc["sections"] if any(f["key"] == key for f in s["figures"])]
    i = next(i for i, sp in enumerate(SPECTRA) if sp.label == "ZV (enumeration)")
    un, zv = SPECTRA[i - 1], SPECTRA[i]  # the section computes unshaped, then ZV
    assert un.label == "unshaped"
    assert sec["values"]["pad"] == pytest.approx(un.n_fft / un.n_samples)
    assert sec["values"]["pad_zv"] == pytest.approx(zv.n_fft / zv.n_samples)
    caption = next(f["caption"] for f in sec["figures"] if f["key"] == key)
    assert "×{pad:.3g}" in caption


def test_every_figure_has_a_title_labelled_axes_with_units_and_a_legend(quick_report):
    doc = _json(quick_report)
    shown = [*doc["sections"], doc["executive_summary"]]
    n = sum(len(s["figures"]) for s in shown) + len(doc["summary_figures"])
    assert len(FIGURES) == n
    unit = re.compile(r"\[[^\]]+\]")
    for i, f in enumerate(FIGURES):
        assert f["titled"], f"figure {i} has no title"
        assert any(unit.search(x) for x in f["xlabels"]), f"figure {i}: no x label with a unit {f['xlabels']}"
        assert all(unit.search(y) for y in f["ylabels"]), f"figure {i}: y labels {f['ylabels']}"
        assert all(unit.search(z) for z in f["zlabels"]), f"figure {i}: {f['zlabels']}"
    # the summary bars name each move on its axis; every other figure has a legend
    assert sum(not f["legend"] for f in FIGURES) <= 1


def _json(out: Path) -> dict:
    return json.loads((out / "report.json").read_text(encoding="utf-8"))


def _resolve(doc: dict, pointer: str):
    node = doc
    for part in pointer.strip("/").split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


class _Text(HTMLParser):
    """Visible text outside value/reference spans, and the value spans with their pointers."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[tuple[str, str | None]] = []
        self.free: list[str] = []
        self.values: list[tuple[str, str]] = []
        self._cur: list[str] | None = None
        self._ptr: str | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        cls = a.get("class", "") or ""
        kind = None
        if tag == "span" and "v" in cls.split():
            kind = "v"
            self._cur, self._ptr = [], a.get("data-k")
        elif tag == "span" and "ref" in cls.split():
            kind = "ref"
        elif tag in ("style", "script", "title"):
            kind = "skip"
        self.stack.append((tag, kind))

    def handle_endtag(self, tag):
        while self.stack:
            t, kind = self.stack.pop()
            if kind == "v" and self._cur is not None:
                self.values.append((self._ptr or "", "".join(self._cur)))
                self._cur = None
            if t == tag:
                break

    def handle_data(self, data):
        kinds = [k for _, k in self.stack]
        if "skip" in kinds or "ref" in kinds:
            return
        if "v" in kinds and self._cur is not None:
            self._cur.append(data)
        else:
            self.free.append(data)


def _matches(text: str, value) -> bool:
    """Is ``text`` what the report shows for the stored ``value``?"""
    if value is None:
        return text == "n/a"
    if isinstance(value, bool):
        return text == ("yes" if value else "no")
    if isinstance(value, int | float):
        t = text.strip().replace("−", "-")
        try:
            shown = float(t)
        except ValueError:
            return False
        m = re.fullmatch(r"[+-]?(\d*)(?:\.(\d+))?(?:e([+-]?\d+))?", t)
        if m is None:
            return False
        dec = len(m.group(2) or "")
        exp = int(m.group(3) or 0)
        tol = 0.5 * 10.0 ** (exp - dec) * (1 + 1e-9) + 1e-12
        return abs(shown - float(value)) <= tol
    return text == str(value)


def test_every_section_is_present_and_computed(quick_report):
    doc = _json(quick_report)
    page = (quick_report / "report.html").read_text(encoding="utf-8")
    assert [s["number"] for s in doc["sections"]] == list(range(1, 9))
    for s in doc["sections"]:
        assert f'id="s{s["number"]}"' in page
        assert s["status"] == "ok", f"section {s['number']}: {s['notes']}"
    assert doc["settings"]["mode"] == "quick"  # the report says which settings it used
    assert "ga_population" in doc["settings"] and "zv_time_step_s" in doc["settings"]


def test_every_embedded_image_decodes(quick_report):
    doc = _json(quick_report)
    page = (quick_report / "report.html").read_text(encoding="utf-8")
    found = DATA_URI.findall(page)
    pngs = [b for kind, b in found if kind == "png"]
    gifs = [b for kind, b in found if kind == "gif"]
    ex = doc["executive_summary"]
    n_figures = sum(len(s["figures"]) for s in [*doc["sections"], ex]) + len(doc["summary_figures"])
    assert len(pngs) == n_figures >= 15
    for b64 in pngs:
        raw = base64.b64decode(b64, validate=True)
        with Image.open(io.BytesIO(raw)) as im:
            assert im.format == "PNG"
            im.verify()
        with Image.open(io.BytesIO(raw)) as im:
            a = np.asarray(im.convert("L"))
            assert a.shape[0] > 100 and a.shape[1] > 100 and a.std() > 5  # not a blank image
    assert len(gifs) == 1
    with Image.open(io.BytesIO(base64.b64decode(gifs[0]))) as im:
        assert im.format == "GIF" and im.n_frames > 10


def test_every_number_shown_is_in_report_json(quick_report):
    doc = _json(quick_report)
    parser = _Text()
    parser.feed((quick_report / "report.html").read_text(encoding="utf-8"))
    assert len(parser.values) > 200
    for pointer, text in parser.values:
        value = _resolve(doc, pointer)
        assert _matches(html.unescape(text), value), (
            f"{pointer}: HTML shows {text!r}, report.json has {value!r}"
        )
    free = " ".join(parser.free)
    stray = re.findall(r"[^\s]*\d[^\s]*", free)
    assert not stray, f"numbers in the HTML that are not traced to report.json: {stray[:20]}"


def test_self_contained_no_external_resources(quick_report):
    page = (quick_report / "report.html").read_text(encoding="utf-8")
    assert "<script" not in page and "<link" not in page and "@import" not in page
    assert "http://" not in page and "https://" not in page
    for src in re.findall(r'src="([^"]*)"', page):
        assert src.startswith("data:image/"), src
    files = set(_json(quick_report)["attachments"])  # the shaper files written beside the report
    for href in re.findall(r'href="([^"]*)"', page):  # only in-page anchors and the files next to it
        assert href.startswith("#") or href.startswith("csv/") or href in files, href


def test_csv_and_figure_files_match_the_json(quick_report):
    doc = _json(quick_report)
    for s in [*doc["sections"], doc["executive_summary"]]:
        for c in s["curves"]:
            with (quick_report / c["file"]).open(encoding="utf-8") as fh:
                rows = list(csv.reader(fh))
            assert rows[0] == c["columns"] and len(rows) > 1
            assert all(len(r) == len(rows[0]) for r in rows)
        for f in s["figures"]:
            assert (quick_report / f["file"]).read_bytes().startswith(b"\x89PNG")
    assert (quick_report / "animation.gif").read_bytes().startswith(b"GIF8")
    from sloshshaper.io.config import load_rig
    from sloshshaper.rig import preset

    assert load_rig(quick_report / "rig.toml") == preset("thesis-lab")  # the run can be reproduced
    assert doc["meta"]["command"].startswith("sloshshaper report --preset thesis-lab")
    assert oct((quick_report).stat().st_mode)[-3:] != "700"  # not left private like a temp dir


FAMILY_COLOURS = (  # issue 6 / common brief: unshaped gray, ZV blue, ZVD orange, DL green
    (re.compile(r"^unshaped", re.I), "tab:gray"),
    (re.compile(r"\bZVDD\b", re.I), None),  # other families: free colours
    (re.compile(r"\bZVD\b", re.I), "tab:orange"),
    (re.compile(r"\bZV\b", re.I), "tab:blue"),
    (re.compile(r"^DL\b"), "tab:green"),
    (re.compile(r"\b(EI|SI|MZV)\b"), None),  # free colours too
)


def test_every_labelled_curve_has_its_family_colour(quick_report):
    checked = 0
    for f in FIGURES:
        for label, colour in f["lines"]:
            # the family the label names first picks the colour ("EI @ 2.6 Hz * ZV @ 7.6 Hz" is an EI)
            hits = [(m.start(), i) for i, (p, _) in enumerate(FAMILY_COLOURS) if (m := p.search(label))]
            if hits:
                want = FAMILY_COLOURS[min(hits)[1]][1]
                if want is not None:
                    assert colour == to_hex(want), f"{label!r} drawn in {colour}, expected {want}"
                    checked += 1
    assert checked > 40


def test_plots_use_the_project_colours(quick_report):
    # unshaped gray, ZV blue, ZVD orange, DL green (issue 6); checked on the summary bars
    rgb = {
        "tab:gray": (127, 127, 127),
        "tab:blue": (31, 119, 180),
        "tab:orange": (255, 127, 14),
        "tab:green": (44, 160, 44),
    }
    with Image.open(quick_report / "figures" / "summary.png") as im:
        a = np.asarray(im.convert("RGB")).reshape(-1, 3).astype(int)
    for name, c in rgb.items():
        near = np.all(np.abs(a - np.array(c)) <= 3, axis=1).sum()
        assert near > 200, f"{name} bars missing from the summary figure"


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _screenshot(browser: str, page: Path, png: Path, profile: Path) -> np.ndarray:
    cmd = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        f"--screenshot={png}",
        "--window-size=1400,8000",
        page.resolve().as_uri(),
    ]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    with Image.open(png) as im:
        return np.asarray(im.convert("RGB")).astype(int)


def test_headless_browser_renders_the_figures(quick_report, tmp_path):
    browser = _chromium()
    if browser is None:
        pytest.skip("chromium is not installed (apt-get install -y chromium; .ci/run installs it)")
    shot = _screenshot(browser, quick_report / "report.html", tmp_path / "shot.png", tmp_path / "profile")
    assert shot.shape[:2] == (8000, 1400)  # tall: the executive summary comes before the sections
    # the same page with every image removed: what is left is text, tables and CSS
    page = (quick_report / "report.html").read_text(encoding="utf-8")
    bare = tmp_path / "bare.html"
    bare.write_text(DATA_URI.sub('src=""', page), encoding="utf-8")
    plain = _screenshot(browser, bare, tmp_path / "bare.png", tmp_path / "profile2")

    def colourful(a: np.ndarray) -> np.ndarray:
        return (a.max(axis=2) - a.min(axis=2)) > 60

    c_full, c_bare = colourful(shot), colourful(plain)
    assert c_full.mean() > 0.01, "the screenshot shows no coloured plot regions"
    assert c_full.sum() > 5 * max(c_bare.sum(), 1), "the colour comes from the page, not the figures"
    # the coloured pixels form image regions: many rows of the page carry them
    rows = np.flatnonzero(c_full.sum(axis=1) > 20)
    assert rows.size > 200


# ----------------------------------------------------------------------------- bad input
def _one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


def test_unwritable_output_directory_is_one_line_exit_2(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    for out in (blocker / "report", tmp_path / "missing-parent" / "report", blocker):
        assert main(["report", "--quick", "--out", str(out)]) == 2
        line = _one_line_error(capsys)
        assert "cannot write the report" in line and str(out) in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]  # nothing half-written


def test_output_under_a_file_says_not_a_directory(tmp_path, capsys):
    """Review finding: ``--out /dev/null/x`` said "directory /dev/null does not exist"."""
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    for out, why in ((blocker / "report", f"{blocker} is not a directory"),
                     (blocker / "sub" / "report", f"{blocker} is not a directory"),
                     (tmp_path / "missing" / "report", f"directory {tmp_path / 'missing'} does not exist")):
        assert main(["report", "--quick", "--out", str(out)]) == 2
        line = _one_line_error(capsys)
        assert line.endswith(why) or line.endswith(why + " (create it first)"), line
        assert ("does not exist" in line) == ("missing" in str(out)), line


def _lab_toml() -> str:
    from sloshshaper.io.config import rig_to_toml
    from sloshshaper.rig import preset

    return rig_to_toml(preset("thesis-lab"))


def test_invalid_config_is_one_line_exit_2(tmp_path, capsys):
    text = _lab_toml()
    assert "mass_kg = 0.815" in text.replace("  ", " ").replace("  ", " ")
    bad = tmp_path / "rig.toml"
    bad.write_text(re.sub(r"mass_kg\s*=\s*0\.815", "mass_kg = -1.0", text, count=1))
    out = tmp_path / "out"
    assert main(["report", "--quick", "--config", str(bad), "--out", str(out)]) == 2
    line = _one_line_error(capsys)
    assert line.startswith("sloshshaper report: error:") and "mass_kg" in line
    assert not out.exists()
    (tmp_path / "junk.toml").write_text("[tank\n")
    assert main(["report", "--config", str(tmp_path / "junk.toml"), "--out", str(out)]) == 2
    assert "junk.toml" in _one_line_error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["junk.toml", "rig.toml"]


def test_a_config_file_runs_and_a_changed_rig_shows_no_thesis_columns(tmp_path):
    text = re.sub(r"(\[tank\][^\[]*?\nfill_m\s*=\s*)0\.04", r"\g<1>0.035", _lab_toml(), count=1, flags=re.S)
    assert "0.035" in text
    cfg = tmp_path / "rig.toml"
    cfg.write_text(text)
    out = tmp_path / "out"
    assert main(["report", "--quick", "--config", str(cfg), "--sections", "1,2", "--out", str(out)]) == 0
    doc = _json(out)
    assert doc["meta"]["source"] == f"config {cfg}"
    assert [s["status"] for s in doc["sections"][:2]] == ["ok", "ok"]
    assert doc["sections"][2]["status"] == "unavailable" and "skipped" in doc["sections"][2]["notes"][0]
    t21 = doc["sections"][0]["tables"][0]
    assert len(t21["columns"]) == 5 and all(len(r) == 5 for r in t21["rows"])  # no thesis columns here
    assert doc["sections"][0]["values"]["fill_mm"] == pytest.approx(35.0)


def test_unknown_preset_and_bad_sections(tmp_path, capsys):
    assert main(["report", "--preset", "no-such-rig", "--out", str(tmp_path / "o")]) == 2
    assert "no-such-rig" in _one_line_error(capsys)
    assert main(["report", "--sections", "0,9", "--out", str(tmp_path / "o")]) == 2
    assert "--sections" in _one_line_error(capsys)
    assert not (tmp_path / "o").exists()


# ----------------------------------------------------------------------------- machinery
def _tiny_png() -> bytes:
    buf = io.BytesIO()
    Image.new("RGB", (4, 4), (200, 10, 10)).save(buf, format="PNG")
    return buf.getvalue()


def _tiny_report(value: float = 1.2345) -> ReportData:
    sec = Section(
        number=1,
        key="one",
        title="One",
        paragraphs=("x = {x:.2f} m, see [[Fig. 4-9]]",),
        values={"x": value},
        figures=(Figure("f-one", "caption {x:.1f}", _tiny_png()),),
        tables=(Table("t", "table", ("a", "b"), (("row", 2.5),), ("", ".1f")),),
        curves=(Curve("c", ("t_s", "y_m"), ((0.0, 1.0), (1.0, 2.0))),),
    )
    return ReportData(
        title="t", meta={"rig": "r"}, settings={"mode": "quick"}, summary=None, sections=(sec,), elapsed_s=0.5
    )


def test_render_marks_every_number():
    data = _tiny_report()
    page = render_html(data)
    doc = data.to_dict()
    parser = _Text()
    parser.feed(page)
    shown = {p: t for p, t in parser.values}
    assert shown["/sections/0/values/x"] in ("1.23", "1.2")
    assert _matches(shown["/sections/0/tables/0/rows/0/1"], _resolve(doc, "/sections/0/tables/0/rows/0/1"))
    assert not re.findall(r"\d", " ".join(parser.free))
    assert format_value(None) == "n/a" and format_value(True) == "yes" and format_value(float("nan")) == "n/a"


def test_unknown_placeholder_is_refused():
    with pytest.raises(SloshshaperError, match="missing"):
        Section(number=1, key="k", title="T", paragraphs=("{missing:.2f}",))


def test_failed_write_leaves_the_old_report_in_place(tmp_path, monkeypatch):
    out = tmp_path / "out"
    write_report(_tiny_report(1.0), render_html(_tiny_report(1.0)), out)
    before = (out / "report.html").read_text()
    import sloshshaper.report.output as output

    def boom(*_a, **_k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output.json, "dumps", boom)
    with pytest.raises(SloshshaperError, match="No space left"):
        write_report(_tiny_report(2.0), render_html(_tiny_report(2.0)), out)
    assert (out / "report.html").read_text() == before
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "csv", "figures", "report.html", "report.json"]
    new = tmp_path / "new"
    with pytest.raises(SloshshaperError):
        write_report(_tiny_report(2.0), render_html(_tiny_report(2.0)), new)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no half-written directory


def test_rewrite_replaces_the_whole_report(tmp_path):
    out = tmp_path / "out"
    write_report(_tiny_report(1.0), render_html(_tiny_report(1.0)), out)
    (out / "keep.txt").write_text("user file")
    write_report(_tiny_report(7.0), render_html(_tiny_report(7.0)), out)
    assert json.loads((out / "report.json").read_text())["sections"][0]["values"]["x"] == 7.0
    assert (out / "keep.txt").read_text() == "user file"
    assert not [p for p in out.iterdir() if p.name.startswith(".") and p.name != MANIFEST]


# ----------------------------------------------------------------------------- animation
def test_free_surface_animation_follows_the_simulation(tmp_path):
    from sloshshaper.analysis import free_surface_animation
    from sloshshaper.rig import preset
    from sloshshaper.shapers import Shaper
    from sloshshaper.simulate import simulate

    rig = preset("thesis-lab")
    zv = Shaper([0.4, 0.6], [0.0, 0.52])  # thesis appendix C
    anim = free_surface_animation(rig, {"unshaped": None, "ZV": zv}, duration_s=2.0, fps=10)
    assert anim.names == ("unshaped", "ZV")
    assert anim.t_s.size == 21 and anim.elevation_m.shape == (2, 21, anim.surface_x_m.size)
    np.testing.assert_allclose(anim.surface_x_m, rig.modes().surface_x_m)
    one = simulate(rig, zv, duration_s=2.0, keep_nodes=True)
    # the wall node of the frames is the simulated wall elevation at the frame times
    np.testing.assert_allclose(
        anim.elevation_m[1, :, 0], np.interp(anim.t_s, one.t_s, one.wall_elevation_m), atol=1e-12
    )
    np.testing.assert_allclose(anim.cart_x_m[1], np.interp(anim.t_s, one.t_s, one.x_m), atol=1e-12)
    assert np.all(anim.elevation_m[:, 0] == 0.0)  # the liquid starts at rest
    assert anim.peak_slosh_m[1] == pytest.approx(one.peak_slosh_m)
    gif = anim.to_gif()
    with Image.open(io.BytesIO(gif)) as im:
        assert im.format == "GIF" and im.n_frames == anim.t_s.size
        assert im.size == (518, 302)  # the documented 72 dpi: 2 columns of 3.6 in by 4.2 in
    with Image.open(io.BytesIO(anim.to_gif(dpi=np.int64(40)))) as im:
        assert im.size == (288, 168)
    for dpi in (9, 201, 72.5, True, "72", np.ones(2, dtype=int)):
        with pytest.raises(SloshshaperError, match="dpi must be an integer from 10 to 200"):
            anim.to_gif(dpi=dpi)
    with pytest.raises(SloshshaperError, match="dpi"):
        anim.save_gif(tmp_path / "a.gif", dpi=300)
    assert list(tmp_path.iterdir()) == []  # nothing written
    anim.save_gif(tmp_path / "a.gif", dpi=30)
    with Image.open(tmp_path / "a.gif") as im:
        assert im.size == (216, 126)
    for kwargs, match in (({"fps": 0.5}, "fps"), ({"duration_s": -1.0}, "duration_s")):
        with pytest.raises(SloshshaperError, match=match):
            free_surface_animation(rig, {"unshaped": None}, **kwargs)
    with pytest.raises(SloshshaperError, match="non-empty"):
        free_surface_animation(rig, {})


def test_json_flag_prints_one_object(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["report", "--quick", "--sections", "1", "--json", "--out", str(out)]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["report"] == str(out / "report.html") and obj["mode"] == "quick"
    assert obj["sections"]["1"] == "ok" and obj["sections"]["2"] == "unavailable"
    assert {d["section"] for d in obj["not_available"]} == set(range(2, 9)) and obj["failed"] == []


def test_a_failing_shared_design_fails_its_sections_plainly_and_shows_no_numbers(monkeypatch, tmp_path):
    """A shared design that raises marks the sections that need it failed (message, no numbers);
    a section that does not need it is computed, and a design nobody requested is not run."""
    import importlib

    from sloshshaper.report import ReportSettings, build_report
    from sloshshaper.rig import preset

    design_mod = importlib.import_module("sloshshaper.design")
    calls = []

    def broken_design(*_a, **_k):
        calls.append(_a)
        raise SloshshaperError("the designer is broken in this test")

    monkeypatch.setattr(design_mod, "design", broken_design)
    data = build_report(preset("thesis-lab"), settings=ReportSettings.quick(), sections=(1, 3))
    s1, s3 = data.section(1), data.section(3)
    assert s1.status == "ok"
    assert s3.status == "error" and s3.notes == ("SloshshaperError: the designer is broken in this test",)
    assert not s3.values and not s3.figures and not s3.tables and not s3.paragraphs
    assert all(data.section(n).status == "unavailable" for n in (2, 4, 5, 6, 7, 8))
    assert len(calls) == 1  # the ZV enumeration, tried once for every section that needs it
    page = render_html(data)
    assert "failed" in page and "the designer is broken in this test" in page
    out = write_report(data, page, tmp_path / "out")
    parser = _Text()
    parser.feed(out.read_text(encoding="utf-8"))
    doc = data.to_dict()
    for pointer, text in parser.values:
        assert _matches(html.unescape(text), _resolve(doc, pointer))
    # only section 1 requested: no design is needed, so the designer is never called
    calls.clear()
    only_1 = build_report(preset("thesis-lab"), settings=ReportSettings.quick(), sections=(1,))
    assert only_1.section(1).status == "ok" and calls == []


def test_quick_draws_the_key_figures_and_says_what_it_left_out(quick_report, tmp_path):
    from sloshshaper.report.sections.common import KEY_FIGURES

    out = tmp_path / "q"
    assert main(["report", "--quick", "--out", str(out)]) == 0
    doc = json.loads((out / "report.json").read_text(encoding="utf-8"))
    every = json.loads((quick_report / "report.json").read_text(encoding="utf-8"))  # every figure drawn
    shown = [*doc["sections"], doc["executive_summary"]]
    keys = {f["key"] for s in shown for f in s["figures"]}
    assert keys and keys <= KEY_FIGURES
    left_out = sum(s["values"].get("quick_figures_left_out", 0) for s in shown)
    every_figure = sum(len(s["figures"]) for s in [*every["sections"], every["executive_summary"]])
    assert left_out > 0 and len(keys) + left_out == every_figure
    page = (out / "report.html").read_text(encoding="utf-8")  # each section that left figures out says so
    said = sum(1 for s in shown if s["values"].get("quick_figures_left_out"))
    assert page.count("This quick report (--quick) leaves out") == said > 0
    s8 = doc["sections"][7]
    assert s8["status"] == "unavailable" and "--quick" in s8["notes"][0]
    assert not (out / "animation.gif").exists()
    assert sorted(p.stem for p in (out / "figures").iterdir()) == sorted(keys | {"summary"})


@pytest.mark.parametrize(
    ("where", "props"),
    [
        ((0.1, 0.2), {"ha": "left", "va": "bottom", "fontsize": 8}),
        ((0.5, 0.9), {"ha": "center", "va": "top", "fontsize": 11}),
        ((0.3, 0.5), {"ha": "left", "va": "bottom", "fontsize": 8, "fontweight": "bold", "color": "tab:red"}),
    ],
)
def test_an_animation_text_is_stamped_where_matplotlib_draws_it(where, props):
    """The GIF's changing texts are drawn by pillow (plotting/animation._Stamp): the oracle is matplotlib
    drawing the same Text. The ink's top and bottom and its anchored edge (left, or the centre) must agree
    within 2 px, its width within 3 % (pillow's strings are ~2 % narrower), a stroke's colour within 10
    levels of 255."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import ImageDraw

    from sloshshaper.plotting.animation import _Stamp

    words = "wall η = -12.3 mm, t = 4.56 s"

    def ink(a):  # the box of the inked pixels, and the colour of the most inked one (a stroke's core)
        depth = np.abs(a.astype(int) - 255).sum(axis=2)
        rows, cols = np.nonzero(depth > 150)
        core = np.unravel_index(np.argmax(depth), depth.shape)
        return np.array([rows.min(), rows.max(), cols.min(), cols.max()]), a[core].astype(int)

    fig = Figure(figsize=(6, 3), dpi=100)
    canvas = FigureCanvasAgg(fig)
    text = fig.text(*where, words, **props)
    canvas.draw()
    box_mpl, colour_mpl = ink(np.asarray(canvas.buffer_rgba())[..., :3])
    stamp = _Stamp(text, canvas)
    text.set_visible(False)
    canvas.draw()
    image = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
    image = image.convert("RGB")
    stamp.draw(ImageDraw.Draw(image), words)
    box_pil, colour_pil = ink(np.asarray(image))
    assert np.abs(box_pil[:2] - box_mpl[:2]).max() <= 2, (box_mpl, box_pil)  # rows: top, bottom
    edge = 0.5 * (box_mpl[2] + box_mpl[3]) if props["ha"] == "center" else box_mpl[2]
    edge_pil = 0.5 * (box_pil[2] + box_pil[3]) if props["ha"] == "center" else box_pil[2]
    assert abs(edge_pil - edge) <= 2, (box_mpl, box_pil)
    assert box_pil[3] - box_pil[2] == pytest.approx(box_mpl[3] - box_mpl[2], rel=0.03)
    assert np.abs(colour_pil - colour_mpl).max() <= 10, (colour_mpl, colour_pil)


def test_every_animation_frame_is_stamped_with_its_own_texts(monkeypatch):
    """Each GIF frame gets the title with its time and each column's wall elevation at that frame (the
    SloshAnimation's own numbers), then the spill line once the column spilled (plotting/animation.py)."""
    from sloshshaper.analysis import free_surface_animation
    from sloshshaper.plotting import animation
    from sloshshaper.rig import preset

    drawn: list[list[str]] = []
    frame = animation._frame

    def recording(canvas, texts):
        drawn.append([text for _, text in texts])
        return frame(canvas, texts)

    monkeypatch.setattr(animation, "_frame", recording)
    rig = preset("belt-servo")  # unshaped, this move spills over the 80 mm freeboard (test_report_summary)
    anim = free_surface_animation(rig, {"unshaped": None}, duration_s=1.5, fps=8)
    anim.to_gif()
    assert len(drawn) == anim.t_s.size
    spilled = None
    for k, (t, texts) in enumerate(zip(anim.t_s, drawn, strict=True)):
        eta_mm = anim.elevation_m[0, k, 0] * 1e3
        assert texts[0] == f"Free surface to true scale, t = {t:4.2f} s"
        assert texts[1] == f"wall η = {eta_mm + 0.0:+.1f} mm".replace("-0.0 ", "+0.0 ")
        if spilled is None and np.max(anim.elevation_m[0, k]) >= rig.tank.freeboard_m:
            spilled = t
        assert len(texts) == (2 if spilled is None else 3)
        if spilled is not None:
            assert texts[2].endswith(f"spilled at t = {spilled:.2f} s")
    assert spilled is not None
