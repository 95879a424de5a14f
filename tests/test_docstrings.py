"""numpydoc sections on the public API (issue 12, Build 6; python-control's ``docstrings_test.py``).

Every function and class in ``sloshshaper.__all__`` and in the ``__all__`` of every public
subpackage (``sloshshaper.shapers``, ``.liquid``, … — the surface each package declares), and every
public method of those classes, has a docstring that numpydoc's ``docscrape`` parses, with

- a ``Parameters`` (or ``Other Parameters``) entry for every parameter of the signature (not
  ``self``/``cls``; ``*args``/``**kwargs`` by their name; ``a, b : float`` documents both); for
  a class, the parameters of its constructor;
- a ``Returns`` (or ``Yields``) section when the body returns a value (or yields);
- a ``Raises`` section when the body raises or calls a ``check_*`` validator (for a class: its
  ``__init__``/``__post_init__``/``__new__``).

Properties and private names are not checked. ``/work/tools/docstring_todo.py`` prints the same
findings grouped by source file.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import textwrap
import warnings
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc, NumpyDocString

import sloshshaper

CONSTRUCTION_METHODS = ("__new__", "__init__", "__post_init__")


@dataclass(frozen=True)
class Finding:
    """What one public object's docstring is missing."""

    qualname: str
    source: str
    lineno: int
    missing: tuple[str, ...]

    def line(self) -> str:
        return f"{self.source}:{self.lineno}: {self.qualname}: " + "; ".join(self.missing)


# --------------------------------------------------------------------------- what the body does


def _function_node(func: Callable) -> ast.FunctionDef | ast.AsyncFunctionDef | None:
    try:
        source = textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return None
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            return node
    return None


_NESTED = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)


def _own_nodes(nodes: Iterable[ast.AST]) -> Iterator[ast.AST]:
    """Every node below ``nodes`` (a function body), skipping nested functions, lambdas and classes."""
    for node in nodes:
        if isinstance(node, _NESTED):
            continue
        yield node
        yield from _own_nodes(ast.iter_child_nodes(node))


def _called_name(call: ast.Call) -> str:
    func = call.func
    if isinstance(func, ast.Attribute):
        return func.attr
    return func.id if isinstance(func, ast.Name) else ""


@dataclass(frozen=True)
class Behaviour:
    """What a function body does that its docstring must say."""

    returns: bool
    yields: bool
    raises: bool


def behaviour(func: Callable) -> Behaviour | None:
    """From the source: does ``func`` return a value, yield, raise or call ``check_*``?"""
    node = _function_node(func)
    if node is None:
        return None
    body = list(_own_nodes(node.body))
    returns = any(
        isinstance(n, ast.Return)
        and n.value is not None
        and not (isinstance(n.value, ast.Constant) and n.value.value is None)
        for n in body
    )
    yields = any(isinstance(n, ast.Yield | ast.YieldFrom) for n in body)
    raises = any(
        isinstance(n, ast.Raise) or (isinstance(n, ast.Call) and _called_name(n).startswith("check_"))
        for n in body
    )
    return Behaviour(returns=returns, yields=yields, raises=raises)


# --------------------------------------------------------------------------- what the docstring says


def _documented(doc: NumpyDocString) -> set[str]:
    names: set[str] = set()
    for section in ("Parameters", "Other Parameters"):
        for param in doc[section]:
            names.update(part.strip().lstrip("*") for part in param.name.split(","))
    return names


def _signature_names(obj: Callable, *, is_method: bool) -> list[str]:
    try:
        params = list(inspect.signature(obj).parameters.values())
    except (TypeError, ValueError):
        return []
    if is_method and params and params[0].name in ("self", "cls"):
        params = params[1:]
    return [p.name for p in params]


def _parse(obj: object, *, is_class: bool) -> NumpyDocString:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numpydoc warns on sections it does not know
        if is_class:
            return ClassDoc(obj, config={"show_class_members": False})
        return FunctionDoc(obj)


def missing_sections(obj: object, *, is_method: bool = False) -> list[str]:
    """What the numpydoc docstring of a function, method or class lacks (empty when complete)."""
    is_class = inspect.isclass(obj)
    target = obj if is_class else inspect.unwrap(obj)  # type: ignore[arg-type]
    if not inspect.getdoc(target):
        return ["no docstring"]
    try:
        doc = _parse(target, is_class=is_class)
    except Exception as exc:  # numpydoc raises plain exceptions on malformed sections
        return [f"docstring does not parse: {exc}"]
    missing = []
    documented = _documented(doc)
    undocumented = [n for n in _signature_names(target, is_method=is_method) if n not in documented]
    if undocumented:
        label = "Parameters" if doc["Parameters"] or doc["Other Parameters"] else "Parameters section"
        missing.append(f"{label}: {', '.join(undocumented)}")
    if is_class:
        own = vars(target)
        bodies = [own[m] for m in CONSTRUCTION_METHODS if inspect.isfunction(own.get(m))]
        found = [b for b in (behaviour(f) for f in bodies) if b is not None]
        raises = any(b.raises for b in found)
    else:
        found_one = behaviour(target)
        if found_one is None:
            return missing
        if found_one.yields and not doc["Yields"]:
            missing.append("Yields section")
        elif found_one.returns and not found_one.yields and not doc["Returns"]:
            missing.append("Returns section")
        raises = found_one.raises
    if raises and not doc["Raises"]:
        missing.append("Raises section")
    return missing


# --------------------------------------------------------------------------- the public API


def public_methods(cls: type) -> Iterator[tuple[str, Callable]]:
    """Public functions, static and class methods defined in ``cls`` itself (not properties)."""
    for name, member in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(member, staticmethod | classmethod):
            member = member.__func__
        if inspect.isfunction(member):
            yield name, member


def public_objects(namespace: object = sloshshaper) -> Iterator[tuple[str, object, bool]]:
    """``(qualified name, object, is_method)`` for every function/class in ``namespace.__all__``
    and every public method of those classes (names that do not resolve are left out)."""
    for name in namespace.__all__:
        try:
            obj = getattr(namespace, name)
        except AttributeError:
            continue
        if inspect.isclass(obj):
            yield name, obj, False
            for method_name, method in public_methods(obj):
                yield f"{name}.{method_name}", method, True
        elif callable(obj) and not isinstance(obj, type):
            yield name, obj, False


def _where(obj: object) -> tuple[str, int]:
    target = obj if inspect.isclass(obj) else inspect.unwrap(obj)  # type: ignore[arg-type]
    try:
        path = inspect.getsourcefile(target) or "?"  # type: ignore[arg-type]
        lineno = inspect.getsourcelines(target)[1]  # type: ignore[arg-type]
    except (OSError, TypeError):
        return "?", 0
    marker = "/src/"
    return (path.split(marker, 1)[1] if marker in path else path), lineno


def findings(namespace: object = sloshshaper) -> list[Finding]:
    """Every public object of ``namespace`` whose docstring lacks a section, in source order."""
    out = []
    for qualname, obj, is_method in public_objects(namespace):
        missing = missing_sections(obj, is_method=is_method)
        if missing:
            source, lineno = _where(obj)
            out.append(Finding(qualname, source, lineno, tuple(missing)))
    return sorted(out, key=lambda f: (f.source, f.lineno, f.qualname))


#: the public subpackages whose ``__all__`` is checked beside ``sloshshaper.__all__``
SUBPACKAGES = ("shapers", "liquid", "rig", "simulate", "design", "analysis", "io", "report", "plotting")


def _public_everywhere() -> dict[str, tuple[object, bool]]:
    """Every public object once (the first name it is exported under), top level first."""
    out: dict[str, tuple[object, bool]] = {}
    seen: set[int] = set()
    spaces = [("", sloshshaper)]
    spaces += [(f"{p}.", importlib.import_module(f"sloshshaper.{p}")) for p in SUBPACKAGES]
    for prefix, namespace in spaces:
        for qualname, obj, is_method in public_objects(namespace):
            if id(obj) not in seen:
                seen.add(id(obj))
                out[prefix + qualname] = (obj, is_method)
    return out


PUBLIC = sorted(_public_everywhere().items())


@pytest.mark.parametrize(("qualname", "entry"), PUBLIC, ids=[q for q, _ in PUBLIC])
def test_public_docstring_has_numpydoc_sections(qualname, entry):
    obj, is_method = entry
    missing = missing_sections(obj, is_method=is_method)
    if missing:
        source, lineno = _where(obj)
        pytest.fail(f"{source}:{lineno}: {qualname}: " + "; ".join(missing), pytrace=False)


def test_the_api_walked_is_not_empty():
    names = {q for q, _ in PUBLIC}
    assert {"simulate", "Shaper", "Shaper.convolved", "design", "Rig", "robustness"} <= names


# --------------------------------------------------------------------------- the checker itself


def _complete(a, b=1.0, *extra, scale, **options):
    """Complete.

    Parameters
    ----------
    a, b : float
        Two numbers.
    *extra : float
        More.
    scale : float
        Factor.
    **options
        Ignored.

    Returns
    -------
    float
        The sum.

    Raises
    ------
    ValueError
        When ``a`` is negative.
    """
    if a < 0:
        raise ValueError(a)
    return (a + b) * scale


def _bare(a, b, *extra, **options):
    """Nothing but a summary.

    Parameters
    ----------
    a : float
        One.
    """
    check_positive("a", a)  # noqa: F821 (never called)

    def inner():
        return 1  # a nested function's return is not this function's

    return a


def _procedure(a):
    """Returns nothing, raises nothing (a nested raise is not its own).

    Parameters
    ----------
    a : list
        Appended to.
    """

    def inner():
        raise ValueError

    a.append(inner)
    return None


def _generator(n):
    """Counts.

    Parameters
    ----------
    n : int
        How far.
    """
    yield from range(n)


class _Valid:
    """A class checks its constructor's parameters and raises.

    Parameters
    ----------
    x : float
        Positive.
    """

    def __init__(self, x, y=0):
        if x <= 0:
            raise ValueError(x)

    def method(self, z):
        """Undocumented parameter, no Returns."""
        return z


def test_checker_accepts_a_complete_docstring():
    assert missing_sections(_complete) == []
    assert missing_sections(_procedure) == []


def test_checker_reports_each_missing_section():
    assert missing_sections(_bare) == ["Parameters: b, extra, options", "Returns section", "Raises section"]
    assert missing_sections(_generator) == ["Yields section"]
    assert missing_sections(lambda: None) == ["no docstring"]


def test_checker_reads_classes_and_methods():
    assert missing_sections(_Valid) == ["Parameters: y", "Raises section"]
    assert missing_sections(_Valid.method, is_method=True) == ["Parameters section: z", "Returns section"]
    assert [name for name, _ in public_methods(_Valid)] == ["method"]
