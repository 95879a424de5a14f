"""The documentation (issue 19): the API reference covers ``__all__``, the built site has no broken
internal link, and a real headless browser renders its navigation, code blocks and figures.

Two kinds of test. The first kind needs only the sources and runs in ``make test``: the reference
pages ``docs/_ext/apipages.py`` writes list every public name, the README points only inside the
repository, CI builds the docs. The second kind checks the built site and runs from ``make docs``,
which builds ``site/`` and then runs this file with ``SLOSHSHAPER_DOCS_SITE`` set to it. Without
that variable the site tests skip (the default ``make test`` does not build the site; CI runs
``make docs`` after it). With it, a missing site or a missing browser is a failure, never a skip.
"""

from __future__ import annotations

import importlib
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import numpy as np
import pytest
from PIL import Image

import sloshshaper

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import apipages  # noqa: E402
import docstring_bars  # noqa: E402

SITE_VAR = "SLOSHSHAPER_DOCS_SITE"


# --------------------------------------------------------------------------- sources (make test)
def _names_on_page(text: str, modname: str) -> set[str]:
    """Names a generated reference page documents: autosummary entries and re-export links."""
    names = set()
    in_summary = False
    for line in text.splitlines():
        if line.startswith(".. autosummary::"):
            in_summary = True
            continue
        if in_summary:
            m = re.fullmatch(r"   (\w+)", line)
            if m:
                names.add(m.group(1))
                continue
            if line.strip() and not line.startswith("   :"):
                in_summary = False
        m = re.match(rf"- ``{re.escape(modname)}\.(\w+)`` is :py:\w+:`sloshshaper\.\w+\.(\w+)`", line)
        if m:
            assert m.group(1) == m.group(2), line
            names.add(m.group(1))
    return names


@pytest.mark.parametrize("sub", apipages.SUBPACKAGES)
def test_every_name_of_a_subpackage_all_has_a_reference_entry(sub):
    modname = f"sloshshaper.{sub}"
    page = apipages.subpackage_page(modname)
    assert _names_on_page(page, modname) == set(importlib.import_module(modname).__all__)


def test_every_name_of_sloshshaper_all_is_on_the_top_level_page():
    page = apipages.top_page()
    listed = set(re.findall(r"^   \* - ``ss\.(\w+)``$", page, flags=re.M))
    local = _names_on_page(page, "sloshshaper")
    version = {"__version__"} if ".. py:data:: __version__" in page else set()
    assert listed | local | version == set(sloshshaper.__all__)
    assert not listed & local


def test_a_top_level_name_links_to_the_page_that_documents_it():
    page = apipages.top_page()
    for name, target in re.findall(r"^   \* - ``ss\.(\w+)``\n     - :py:\w+:`([\w.]+)`", page, flags=re.M):
        sub, _, leaf = target.rpartition(".")
        assert leaf == name
        assert getattr(importlib.import_module(sub), name) is getattr(sloshshaper, name), target
        assert apipages.home_of(sub, name) == sub, f"{target} is not documented on {sub}'s page"


def test_every_subpackage_with_an_all_has_a_reference_page():
    subs = {p.name for p in (ROOT / "src" / "sloshshaper").iterdir()
            if (p / "__init__.py").exists() and not p.name.startswith("_") and p.name != "cli"}
    assert subs == set(apipages.SUBPACKAGES)


@pytest.mark.parametrize(("line", "expected"), [
    ("max |η| at the wall", r"max \|η\| at the wall"),
    ("``|a|`` and :math:`|x|` stay", "``|a|`` and :math:`|x|` stay"),
    ("|d_i/fs − t_i| ≤ 1/(2 fs)", r"\|d_i/fs − t_i\| ≤ 1/(2 fs)"),
    ("a | b | c", "a | b | c"),          # bars with spaces inside are not magnitudes
    ("see |ref|_", "see |ref|_"),          # a substitution link is left alone
])
def test_absolute_value_bars_are_escaped_outside_literals(line, expected):
    assert docstring_bars.escape_bars(line) == expected


def test_math_blocks_keep_their_bars():
    lines = ["x", ".. math::", "", "   |x| + 1", "", "after |y|"]
    docstring_bars.process(None, "function", "f", None, {}, lines)
    assert lines[3] == "   |x| + 1"
    assert lines[5] == r"after \|y\|"


def test_readme_keeps_the_two_commands_first_and_links_only_inside_the_repository():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    first_block = re.search(r"```sh\n(.*?)```", text, flags=re.S)
    assert first_block is not None
    commands = [ln.split()[:2] for ln in first_block.group(1).splitlines()]
    assert commands == [["make", "demo"], ["make", "test"]]
    links = re.findall(r"\]\(([^)]+)\)", text)
    assert links, "the README links into the docs"
    for link in links:
        outside = link.startswith(("http:", "https:", "/", ".."))
        assert not outside, f"README points outside the repository: {link}"
        assert (ROOT / link.split("#")[0]).exists(), f"README links to a missing file: {link}"
    assert "../shared" not in text and "DESIGN.md" not in text


def test_ci_and_make_build_and_check_the_docs():
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    makes = [ln.split("#")[0].strip() for ln in ci if ln.strip().startswith("make ")]
    assert makes.index("make docs") > makes.index("make test-slow")
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    recipe = makefile.split("\ndocs:", 1)[1].split("\n\n", 1)[0]
    assert "-W --keep-going" in recipe
    assert f"{SITE_VAR}=" in recipe and "tests/test_docs.py" in recipe


def test_every_example_runs_in_the_gallery_and_has_a_title():
    scripts = sorted((ROOT / "examples").glob("*.py"))
    assert scripts
    for path in scripts:
        assert path.name.startswith("plot_"), f"{path.name} would not be executed (filename_pattern /plot_)"
        text = path.read_text(encoding="utf-8")
        assert re.match(r'"""\n[^\n]+\n=+\n', text), f"{path.name}: no sphinx-gallery title docstring"


def test_the_tutorial_runs_every_step_of_the_pipeline_at_build_time():
    # each step's output comes from a command-output directive (run at build time), none pasted
    text = (DOCS / "tutorial" / "index.rst").read_text(encoding="utf-8")
    commands = []
    for block in re.split(r"^\.\. command-output::\n", text, flags=re.M)[1:]:
        body = re.match(r"((?:   :\w+:.*\n)*\n(?:   .*\n|\n)*)", block).group(1)
        commands += [ln.strip() for ln in body.splitlines() if ln.startswith("   ") and ln[3] != ":"]
    for step in ("rig show", "modes", "simulate", "compare", "fit", "recommend", "export"):
        assert any(c.startswith(f"sloshshaper {step} ") for c in commands), f"no `sloshshaper {step}` step"
    assert not re.search(r"^\.\. code-block:: (console|text)", text, flags=re.M), "pasted output"
    index = (DOCS / "index.rst").read_text(encoding="utf-8")
    assert "   tutorial/index\n" in index


# --------------------------------------------------------------------------- the built site (make docs)
@pytest.fixture(scope="module")
def site() -> Path:
    value = os.environ.get(SITE_VAR)
    if not value:
        pytest.skip(f"the built site is checked by `make docs` (it sets {SITE_VAR}); run `make docs`")
    path = Path(value)
    assert (path / "index.html").is_file(), f"{SITE_VAR}={value} but it holds no index.html: the build failed"
    return path


class _Links(HTMLParser):
    """Every link target (href, src) and every id of one page."""

    def __init__(self):
        super().__init__()
        self.targets: list[str] = []
        self.ids: set[str] = set()
        self.classes: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key) and not (tag == "link" and a.get("rel") in ("preconnect", "dns-prefetch")):
                self.targets.append(a[key])
        self.classes.extend((a.get("class") or "").split())


def _parse(path: Path) -> _Links:
    p = _Links()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def test_no_internal_link_of_the_site_is_broken(site):
    # the pages; _static/ holds the theme's assets (one a Jinja macro file named .html, not a page)
    pages = sorted(p for p in site.rglob("*.html") if "_static" not in p.relative_to(site).parts)
    assert len(pages) > 100
    parsed = {p.resolve(): _parse(p) for p in pages}
    broken = []
    for page, links in parsed.items():
        for target in links.targets:
            parts = urlsplit(target)
            if parts.scheme in ("http", "https", "mailto", "data", "javascript") or target.startswith("//"):
                continue
            assert not parts.scheme, f"{page}: unexpected link {target}"
            dest = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            if dest.is_dir():
                dest = dest / "index.html"
            if not dest.exists():
                broken.append(f"{page.relative_to(site.resolve())}: {target}")
            elif parts.fragment and dest.suffix == ".html":
                ids = parsed[dest].ids if dest in parsed else _parse(dest).ids
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{page.relative_to(site.resolve())}: {target} (no such anchor)")
    assert not broken, f"{len(broken)} broken internal links:\n" + "\n".join(broken[:40])


def test_the_built_reference_documents_every_public_name(site):
    missing = []
    for sub in apipages.SUBPACKAGES:
        modname = f"sloshshaper.{sub}"
        for name in importlib.import_module(modname).__all__:
            home = apipages.home_of(modname, name)
            page = site / "api" / "generated" / f"{home}.{name}.html"
            if not page.is_file() or f"{home}.{name}" not in _parse(page).ids:
                missing.append(f"{modname}.{name}")
    top = _parse(site / "api" / "sloshshaper.html")
    for name in sloshshaper.__all__:
        if name == "__version__":
            ok = "sloshshaper.__version__" in top.ids
        else:
            home = apipages.documented_in(name)
            ok = any(t.split("#")[-1] == f"{home}.{name}" for t in top.targets)
        if not ok:
            missing.append(f"sloshshaper.{name}")
    assert not missing, "public names without a reference entry in the built site: " + ", ".join(missing)


def test_every_gallery_example_was_executed_with_a_notebook(site):
    for script in sorted((ROOT / "examples").glob("plot_*.py")):
        page = site / "gallery" / f"{script.stem}.html"
        assert page.is_file(), page
        html = page.read_text(encoding="utf-8")
        assert "sphx-glr-script-out" in html, f"{script.name}: no captured output (not executed?)"
        assert f"{script.stem}.ipynb" in html, f"{script.name}: no notebook download"
        assert list((site / "_downloads").rglob(f"{script.stem}.ipynb"))


# --------------------------------------------------------------------------- headless browser
def _chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    assert found, "chromium is not installed (apt-get install -y chromium; .ci/run installs it)"
    return found


# no network for the browser: every host name fails to resolve and any proxied request goes nowhere,
# so whatever the pages show comes from site/ itself
OFFLINE = ["--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=http://127.0.0.1:9",
           "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _browser(profile: Path, *args: str) -> list[str]:
    return [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            *OFFLINE, f"--user-data-dir={profile}", *args]


def _screenshot(page: Path, png: Path, profile: Path) -> np.ndarray:
    cmd = _browser(profile, f"--screenshot={png}", "--window-size=1400,2400", "--virtual-time-budget=5000",
                   page.resolve().as_uri())
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    with Image.open(png) as im:
        return np.asarray(im.convert("RGB")).astype(int)


MARK = (255, 0, 255)
MARK_CSS = "{background: rgb(255,0,255) !important; background-color: rgb(255,0,255) !important}"


def _variant(page: Path, tmp: Path, name: str, css: str = "", strip_images: bool = False) -> Path:
    """A copy of ``page`` in ``tmp`` that still loads the site's assets (a <base> tag), with extra CSS."""
    html = page.read_text(encoding="utf-8")
    base = f'<base href="{page.parent.resolve().as_uri()}/">'
    html = html.replace("<head>", f"<head>{base}", 1)
    if css:
        html = html.replace("</head>", f"<style>{css}</style></head>", 1)
    if strip_images:
        html = re.sub(r"<img\b[^>]*>", "", html)
    out = tmp / f"{name}.html"
    out.write_text(html, encoding="utf-8")
    return out


def _marked(shot: np.ndarray) -> int:
    return int(np.all(np.abs(shot - np.array(MARK)) <= 8, axis=2).sum())


def _colourful(shot: np.ndarray) -> np.ndarray:
    return (shot.max(axis=2) - shot.min(axis=2)) > 60


@pytest.mark.parametrize("page_name", ["index.html", "gallery/plot_01_thesis_zv_enumeration.html"])
def test_browser_renders_the_navigation_and_code_blocks(site, tmp_path, page_name):
    page = site / page_name
    plain = _screenshot(page, tmp_path / "plain.png", tmp_path / "p0")
    assert plain.shape[:2] == (2400, 1400)
    assert (plain.min(axis=2) < 128).mean() > 0.005, "the page is blank"
    assert _marked(plain) == 0  # the marker colour is not part of the theme
    # the navigation bar with its links renders (painted in the marker colour, it shows)
    nav = _screenshot(_variant(page, tmp_path, "nav", f".bd-header a.nav-link {MARK_CSS}"),
                      tmp_path / "nav.png", tmp_path / "p1")
    top = nav[:200]
    assert _marked(top) > 2000, "the navigation bar's links do not render at the top of the page"
    linked = {(page.parent / urlsplit(t).path).resolve() for t in _parse(page).targets if urlsplit(t).path}
    for section in ("getting-started.html", "concepts/index.html", "gallery/index.html", "api/index.html"):
        assert (site / section).resolve() in linked, f"no navigation link to {section}"
    # code blocks render as blocks
    code = _screenshot(_variant(page, tmp_path, "code", f"div.highlight pre {MARK_CSS}"),
                       tmp_path / "code.png", tmp_path / "p2")
    assert _marked(code) > 20000, "no code block renders"


def test_browser_renders_the_gallery_figures(site, tmp_path):
    page = site / "gallery" / "plot_01_thesis_zv_enumeration.html"
    images = [t for t in _parse(page).targets if t.endswith(".png")]
    assert len(images) >= 3, images
    # the page with everything but its images hidden (layout kept), and with the images hidden too
    hide = "body * {visibility: hidden !important}"
    show = hide + " img {visibility: visible !important}"
    only_images = _screenshot(_variant(page, tmp_path, "images", show), tmp_path / "i.png", tmp_path / "p3")
    nothing = _screenshot(_variant(page, tmp_path, "nothing", hide), tmp_path / "n.png", tmp_path / "p4")
    only_images, nothing = only_images[:, :-20], nothing[:, :-20]  # without the scroll bar
    ink = only_images.min(axis=2) < 200
    assert (nothing.min(axis=2) < 200).sum() < 100, "the control page (everything hidden) is not blank"
    assert ink.sum() > 20000, "the figures render blank (or as broken-image icons)"
    rows = np.flatnonzero(ink.sum(axis=1) > 5)
    assert rows.size > 300, "the figures do not form image regions"
    assert _colourful(only_images).sum() > 2000, "the figures have no coloured curves or surfaces"


def test_browser_renders_the_maths_offline(site, tmp_path):
    # a page with display and inline maths; MathJax must come from the site, not from a CDN
    page = site / "physics" / "liquid-model.html"
    html = page.read_text(encoding="utf-8")
    formulas = html.count('class="math')
    assert formulas >= 2, "the page has no maths to render"
    scripts = re.findall(r"<script\b[^>]*\bsrc=\"([^\"]+)\"", html)
    remote = [src for src in scripts if urlsplit(src).scheme or src.startswith("//")]
    assert not remote, f"scripts loaded from outside the site: {remote}"
    mathjax = [src for src in scripts if src.endswith("mathjax/tex-chtml.js")]
    assert mathjax, f"no MathJax script on the page: {scripts}"
    assert (page.parent / urlsplit(mathjax[0]).path).resolve().is_file()
    assert list((site / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    cmd = _browser(tmp_path / "p5", "--virtual-time-budget=10000", "--dump-dom", page.resolve().as_uri())
    dom = subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout
    rendered = re.findall(r'<mjx-container\b[^>]*jax="CHTML"', dom)
    assert len(rendered) >= formulas, f"MathJax rendered {len(rendered)} of {formulas} formulas"
    assert "<mjx-c " in dom or "<mjx-c>" in dom, "the formulas have no typeset characters"
    assert "<mjx-merror" not in dom and "<mjx-error" not in dom, "MathJax reported a TeX error"
