"""Write the API reference sources (``docs/api/*.rst``) from the packages' ``__all__`` lists.

One page per public subpackage lists every name of its ``__all__`` in an autosummary table whose
entries get their own generated page (autodoc + numpydoc); the top-level page lists every name of
``sloshshaper.__all__`` and links it to the page of the subpackage it comes from. The pages are
rewritten on every build, so a new public name appears without anyone editing the docs, and
``tests/test_docs.py`` checks the built reference against ``__all__``.
"""

from __future__ import annotations

import importlib
import inspect
from pathlib import Path

SUBPACKAGES = ("rig", "liquid", "shapers", "simulate", "design", "analysis", "io", "report", "sweep", "plotting")
TOP = "sloshshaper"


def _first_line(obj) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def _kind(obj) -> str:
    if inspect.isclass(obj):
        return "class"
    if callable(obj):
        return "function"
    return "data"


def documented_in(name: str) -> str:
    """The subpackage whose reference page documents ``sloshshaper.<name>``.

    Parameters
    ----------
    name : str
        A name of ``sloshshaper.__all__``.

    Returns
    -------
    str
        The dotted subpackage (``"sloshshaper.rig"``), or ``"sloshshaper"`` for a name no
        subpackage's ``__all__`` holds (it is documented on the top-level page itself).
    """
    import sloshshaper

    source = sloshshaper._SOURCES.get(name, "")
    parts = source.split(".")
    if len(parts) >= 2 and parts[1] in SUBPACKAGES:
        sub = importlib.import_module(".".join(parts[:2]))
        if name in getattr(sub, "__all__", ()):
            return sub.__name__
    for s in SUBPACKAGES:
        sub = importlib.import_module(f"{TOP}.{s}")
        if name in getattr(sub, "__all__", ()) and getattr(sub, name) is getattr(sloshshaper, name):
            return sub.__name__
    return TOP


def home_of(modname: str, name: str) -> str:
    """The subpackage that documents ``modname.name``: where the object is defined.

    A subpackage that re-exports another's object (``sloshshaper.rig.Tank`` is
    ``sloshshaper.liquid.Tank``) links to that page instead of documenting it twice.

    Parameters
    ----------
    modname : str
        Dotted name of the subpackage whose ``__all__`` holds ``name``.
    name : str
        The public name.

    Returns
    -------
    str
        ``modname``, or the dotted name of the subpackage the object comes from when that
        subpackage's ``__all__`` holds it too.
    """
    obj = getattr(importlib.import_module(modname), name)
    defined = getattr(obj, "__module__", None) if (inspect.isclass(obj) or inspect.isfunction(obj)) else None
    if not defined or defined.startswith(modname + ".") or defined == modname:
        return modname
    parts = defined.split(".")
    if len(parts) >= 2 and parts[0] == TOP and parts[1] in SUBPACKAGES:
        other = f"{TOP}.{parts[1]}"
        sub = importlib.import_module(other)
        if getattr(sub, name, None) is obj and name in sub.__all__:
            return other
    return modname


def _title(text: str, ch: str = "=") -> str:
    return f"{text}\n{ch * len(text)}\n"


def subpackage_page(modname: str) -> str:
    """The reST of one subpackage's reference page.

    Parameters
    ----------
    modname : str
        Dotted name of the subpackage.

    Returns
    -------
    str
        Title, the module docstring (automodule) and an autosummary of its ``__all__``.
    """
    mod = importlib.import_module(modname)
    names = list(mod.__all__)
    out = [_title(f"``{modname}``"), f".. automodule:: {modname}\n   :no-members:\n"]
    groups = {"class": [], "function": [], "data": []}
    elsewhere = []
    for n in names:
        if home_of(modname, n) != modname:
            elsewhere.append(n)
            continue
        groups[_kind(getattr(mod, n))].append(n)
    heads = {"class": "Classes", "function": "Functions", "data": "Constants and registries"}
    for kind in ("class", "function", "data"):
        if not groups[kind]:
            continue
        out.append(_title(heads[kind], "-"))
        tmpl = {"class": "class.rst", "function": "base.rst", "data": "data.rst"}[kind]
        out.append(f".. currentmodule:: {modname}\n")
        out.append(f".. autosummary::\n   :toctree: generated/\n   :template: {tmpl}\n\n"
                   + "".join(f"   {n}\n" for n in groups[kind]))
    if elsewhere:
        out.append(_title("Re-exported", "-"))
        out.append("Also in this subpackage's ``__all__``, documented where they are defined:\n")
        for n in elsewhere:
            role = {"class": "class", "function": "func", "data": "data"}[_kind(getattr(mod, n))]
            out.append(f"- ``{modname}.{n}`` is :py:{role}:`{home_of(modname, n)}.{n}`")
        out.append("")
    return "\n".join(out)


def top_page() -> str:
    """The reST of the ``sloshshaper`` page: every name of ``sloshshaper.__all__``.

    Returns
    -------
    str
        A table of every public name, each linked to its page in the subpackage's reference.
    """
    import sloshshaper

    rows = []
    local = []
    for name in sloshshaper.__all__:
        if name == "__version__":
            continue
        home = documented_in(name)
        obj = getattr(sloshshaper, name)
        if home == TOP:
            local.append(name)
            continue
        role = {"class": "class", "function": "func", "data": "data"}[_kind(obj)]
        rows.append(f"   * - ``ss.{name}``\n     - :py:{role}:`{home}.{name}`\n     - {_first_line(obj)}\n")
    out = [
        _title("``sloshshaper`` (``import sloshshaper as ss``)"),
        f".. py:module:: {TOP}\n",
        "The names a user needs, imported on first use from their subpackages. Every name of\n"
        "``sloshshaper.__all__`` is listed here and documented on the page of the subpackage it\n"
        "comes from.\n",
        ".. py:data:: __version__\n\n   The package version, ``" + sloshshaper.__version__ + "``.\n",
        ".. list-table::\n   :header-rows: 1\n   :widths: 22 38 40\n\n"
        "   * - name\n     - documented as\n     - summary\n" + "".join(rows),
    ]
    if local:
        out.append(_title("Defined here", "-"))
        out.append(f".. currentmodule:: {TOP}\n")
        out.append(".. autosummary::\n   :toctree: generated/\n   :template: class.rst\n\n"
                   + "".join(f"   {n}\n" for n in local))
    return "\n".join(out)


def index_page() -> str:
    """The reST of the API reference's index.

    Returns
    -------
    str
        A short text and the toctree of the top-level page and every subpackage page.
    """
    lines = [
        _title("API reference"),
        "Generated from the numpydoc docstrings. Start with :doc:`sloshshaper`, the names of\n"
        "``import sloshshaper as ss``; each subpackage's page lists the whole surface it declares\n"
        "in its ``__all__``. Units are SI; a field's name carries its unit (``fill_m``, ``times_s``).\n",
        ".. toctree::\n   :maxdepth: 1\n\n   sloshshaper\n"
        + "".join(f"   {TOP}.{s}\n" for s in SUBPACKAGES),
    ]
    return "\n".join(lines)


def write_pages(app, config=None) -> None:
    """Write ``docs/api/`` before Sphinx lists the sources (hooked on ``config-inited``).

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The running Sphinx application.
    config : sphinx.config.Config, optional
        Its configuration (unused).
    """
    api = Path(app.srcdir) / "api"
    api.mkdir(exist_ok=True)
    pages = {"index.rst": index_page(), "sloshshaper.rst": top_page()}
    for s in SUBPACKAGES:
        pages[f"{TOP}.{s}.rst"] = subpackage_page(f"{TOP}.{s}")
    for fname, text in pages.items():
        path = api / fname
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")


def setup(app):
    """Register the page writer.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The running Sphinx application.

    Returns
    -------
    dict
        Extension metadata.
    """
    app.connect("config-inited", write_pages)  # before the sources are listed and autosummary runs
    return {"parallel_read_safe": True, "version": "1"}
