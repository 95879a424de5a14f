"""Sphinx configuration of the sloshshaper documentation (``make docs`` builds it into ``site/``).

Everything is built from the repository, offline: the API reference pages are written here from
the ``__all__`` lists (``docs/_ext/apipages.py``), the gallery scripts in ``examples/`` run during
the build (sphinx-gallery), and command output on the pages comes from running the command at
build time (``docs/_ext/cli_output.py``). No intersphinx, no fetched assets.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "_ext"))

import sloshshaper  # noqa: E402

project = "sloshshaper"
author = "the sloshshaper developers"
copyright = "the sloshshaper developers, MIT licence"
release = version = sloshshaper.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 shipped in the package, copied into site/_static/mathjax/
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "apipages",
    "cli_output",
    "docstring_bars",
]

exclude_patterns = ["_build", "_cli_output"]
templates_path = ["_templates"]
root_doc = "index"

# ---------------------------------------------------------------------------- API reference
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": False}
autodoc_typehints = "none"  # the numpydoc "Parameters" sections carry the types
numpydoc_show_class_members = False  # one page per class, its methods listed by autosummary
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()  # tests/test_docstrings.py checks the sections

# ---------------------------------------------------------------------------- gallery
from figure_scraper import LibraryFigureScraper  # noqa: E402

sphinx_gallery_conf = {
    "examples_dirs": [str(ROOT / "examples")],
    "gallery_dirs": ["gallery"],
    "filename_pattern": r"/plot_",  # every example runs
    "only_warn_on_example_error": False,  # a failing example fails the build
    "abort_on_example_error": False,
    "image_scrapers": (LibraryFigureScraper(), "matplotlib"),
    "download_all_examples": True,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "backreferences_dir": None,
    "show_memory": False,
    "plot_gallery": "True",
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "min_reported_time": 1,
}

# ---------------------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"sloshshaper {release}"
html_static_path: list[str] = []
html_show_sourcelink = False
html_copy_source = False
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_align": "left",
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": ["page-toc"],
    "icon_links": [],
}
html_sidebars = {"index": []}
html_last_updated_fmt = None
# maths: MathJax 3 (CommonHTML output) from the sphinx-mathjax-offline package, served from the site
# itself (_static/mathjax/), so formulas render with no network; tests/test_docs.py checks it
mathjax_path = "mathjax/tex-chtml.js"
