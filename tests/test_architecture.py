"""Architecture rules checked from the source tree (issue 12, "What must be shown").

- the import graph of ``src/sloshshaper`` (built from the AST, lazy imports inside functions
  included, ``if TYPE_CHECKING:`` imports excluded) has no cycle;
- no library module imports the command layer ``sloshshaper.cli``;
- no module imports a private name (``_x``, not a dunder) from another module;
- no function outside the compiled engine is longer than 120 lines and no module outside it is
  longer than 600 lines;
- ``matplotlib.use`` appears nowhere in ``src/`` (plotting never switches the user's backend).

The import-graph checker started from the lead's prototype ``/work/tools/importgraph.py`` and keeps
its edge rules: ``import a.b`` is an edge to ``a.b``; ``from a.b import c`` is an edge to ``a.b.c``
when that is a module, else to ``a.b``; relative imports are resolved; importing ``a.b`` adds no
implicit edge to its parent package ``a``. The checker is itself tested on a synthetic tree, so
these tests cannot pass because the checker sees nothing.
"""

from __future__ import annotations

import ast
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "sloshshaper"
ENGINE = Path(PACKAGE, "simulate", "engine.py")
MAX_FUNCTION_LINES = 120
MAX_MODULE_LINES = 600
COMPILING_DECORATORS = frozenset({"njit", "jit"})


# --------------------------------------------------------------------------- import graph


@dataclass(frozen=True)
class Import:
    """One runtime import statement resolved to a module of the tree."""

    source: str
    target: str
    names: tuple[str, ...]
    path: Path  # relative to the src directory
    lineno: int

    def where(self) -> str:
        return f"{self.path.as_posix()}:{self.lineno}"


def module_paths(src: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file under ``src``."""
    out: dict[str, Path] = {}
    for path in sorted(src.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    if isinstance(test, ast.Name):
        return test.id == "TYPE_CHECKING"
    return isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"


def _import_nodes(node: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement below ``node`` that runs at some point (not under TYPE_CHECKING)."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.If) and _is_type_checking(child.test):
            for stmt in child.orelse:
                yield from _import_nodes_of(stmt)
            continue
        yield from _import_nodes_of(child)


def _import_nodes_of(node: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    if isinstance(node, ast.Import | ast.ImportFrom):
        yield node
    else:
        yield from _import_nodes(node)


def _from_base(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute module named by ``from <node.module> import ...`` inside ``module``."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def runtime_imports(module: str, path: Path, modules: dict[str, Path], src: Path) -> Iterator[Import]:
    """The imports of ``module`` (file ``path`` under ``src``) whose target is a module of the tree."""
    where = path.relative_to(src)
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    is_package = path.name == "__init__.py"
    for node in _import_nodes(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in modules:
                    yield Import(module, alias.name, (), where, node.lineno)
            continue
        base = _from_base(module, is_package, node)
        for alias in node.names:
            submodule = f"{base}.{alias.name}"
            if submodule in modules:
                yield Import(module, submodule, (), where, node.lineno)
            elif base in modules:
                yield Import(module, base, (alias.name,), where, node.lineno)


def all_imports(src: Path) -> list[Import]:
    modules = module_paths(src)
    return [imp for name, path in modules.items() for imp in runtime_imports(name, path, modules, src)]


def import_edges(src: Path) -> dict[str, set[str]]:
    """Module -> the modules it imports (self-imports dropped)."""
    edges: dict[str, set[str]] = {name: set() for name in module_paths(src)}
    for imp in all_imports(src):
        if imp.target != imp.source:
            edges[imp.source].add(imp.target)
    return edges


def strongly_connected(edges: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components of more than one module (iterative), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(edges[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    components.append(sorted(component))
    return sorted(components)


def shortest_cycle(edges: dict[str, set[str]], start: str) -> list[str]:
    """A shortest import path from ``start`` back to itself (breadth first), as a module list."""
    parent: dict[str, str] = {}
    queue = deque([start])
    while queue:
        node = queue.popleft()
        for child in sorted(edges[node]):
            if child == start:
                path = [node]
                while path[-1] != start:
                    path.append(parent[path[-1]])
                return [*reversed(path), start]
            if child not in parent:
                parent[child] = node
                queue.append(child)
    return []


def cycle_report(src: Path) -> list[str]:
    """One line per import cycle: its modules and one concrete loop through them."""
    edges = import_edges(src)
    lines = []
    for component in strongly_connected(edges):
        inside = {m: edges[m] & set(component) for m in component}
        loop = " -> ".join(shortest_cycle(inside, component[0]))
        lines.append(f"cycle among {', '.join(component)}  (e.g. {loop})")
    return lines


def _within(module: str, package: str) -> bool:
    return module == package or module.startswith(f"{package}.")


def cli_import_report(src: Path, package: str = PACKAGE) -> list[str]:
    """Library modules (anything but ``<package>.cli`` and ``<package>.__main__``) importing the CLI."""
    cli, main = f"{package}.cli", f"{package}.__main__"
    return [
        f"{imp.where()}: library module {imp.source} imports {imp.target}"
        for imp in all_imports(src)
        if _within(imp.target, cli) and not _within(imp.source, cli) and imp.source != main
    ]


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_import_report(src: Path) -> list[str]:
    """Private names (``_x``, not dunder) imported from another module of the tree."""
    return [
        f"{imp.where()}: {imp.source} imports private {name!r} from {imp.target}"
        for imp in all_imports(src)
        if imp.target != imp.source
        for name in imp.names
        if _is_private(name)
    ]


def _fail_listing(what: str, offenders: list[str]) -> None:
    if offenders:
        pytest.fail(f"{len(offenders)} {what}:\n  " + "\n  ".join(offenders), pytrace=False)


def test_no_import_cycles():
    _fail_listing("import cycle(s) in src/sloshshaper (lazy imports count)", cycle_report(SRC))


def test_library_never_imports_the_cli():
    _fail_listing("import(s) of sloshshaper.cli from library modules", cli_import_report(SRC))


def test_no_private_names_imported_across_modules():
    _fail_listing("private name(s) imported from another module", private_import_report(SRC))


#: The packages in the order data flows (README "Architecture"): a package imports only packages
#: before it in this list, plus ``plotting`` (which results' ``.plot()`` reach lazily, and which
#: itself reads only the shapers' style table) and the private helpers (``_errors``, ``_files``, …).
LAYERS = ("liquid", "shapers", "rig", "io", "simulate", "analysis", "design", "sweep", "report", "cli")


def _package_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def layer_report(src: Path) -> list[str]:
    """Imports from a package to one at or after it in LAYERS (shapers/liquid: none)."""
    rank = {name: i for i, name in enumerate(LAYERS)}
    out = []
    for imp in all_imports(src):
        a, b = _package_of(imp.source), _package_of(imp.target)
        if a == b or b == "plotting" or b.startswith("_") or b in ("", "__main__"):
            continue
        if a == "plotting":
            bad = b != "shapers"
        elif a in rank and b in rank:
            bad = rank[b] >= rank[a]
        else:
            bad = False
        if bad:
            out.append(f"{imp.source} imports {imp.target}")
    return sorted(set(out))


def test_packages_import_only_the_layers_before_them():
    _fail_listing("import(s) against the data flow of README 'Architecture'", layer_report(SRC))


def test_layer_check_sees_a_back_edge(tmp_path):
    pkg = tmp_path / PACKAGE
    for sub in ("rig", "simulate"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "rig" / "r.py").write_text("def f():\n    from sloshshaper.simulate import s\n")
    (pkg / "simulate" / "s.py").write_text("from sloshshaper.rig import r\n")
    assert layer_report(tmp_path) == ["sloshshaper.rig.r imports sloshshaper.simulate.s"]


# --------------------------------------------------------------------------- sizes


def _decorator_name(node: ast.expr) -> str:
    if isinstance(node, ast.Call):
        node = node.func
    if isinstance(node, ast.Attribute):
        return node.attr
    return node.id if isinstance(node, ast.Name) else ""


def long_functions(src: Path, limit: int = MAX_FUNCTION_LINES) -> list[str]:
    """Functions longer than ``limit`` lines, except numba-compiled ones and the engine module."""
    offenders = []
    for path in sorted(src.rglob("*.py")):
        relative = path.relative_to(src)
        if relative == ENGINE or "__pycache__" in relative.parts:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            if any(_decorator_name(d) in COMPILING_DECORATORS for d in node.decorator_list):
                continue
            length = node.end_lineno - node.lineno + 1
            if length > limit:
                offenders.append(f"{relative.as_posix()}:{node.lineno}: {node.name} has {length} lines")
    return offenders


def long_modules(src: Path, limit: int = MAX_MODULE_LINES) -> list[str]:
    """Modules longer than ``limit`` lines, except the compiled engine."""
    offenders = []
    for path in sorted(src.rglob("*.py")):
        relative = path.relative_to(src)
        if relative == ENGINE or "__pycache__" in relative.parts:
            continue
        length = len(path.read_text(encoding="utf-8").splitlines())
        if length > limit:
            offenders.append(f"{relative.as_posix()} has {length} lines")
    return offenders


def test_no_function_longer_than_limit():
    _fail_listing(f"function(s) longer than {MAX_FUNCTION_LINES} lines", long_functions(SRC))


def test_no_module_longer_than_limit():
    _fail_listing(f"module(s) longer than {MAX_MODULE_LINES} lines", long_modules(SRC))


# --------------------------------------------------------------------------- matplotlib backend


def backend_switches(src: Path) -> list[str]:
    """Lines of any text file under ``src`` that mention ``matplotlib.use`` (as ``grep -rn`` would)."""
    hits = []
    for path in sorted(p for p in src.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
        text = path.read_text(encoding="utf-8", errors="replace")
        for lineno, line in enumerate(text.splitlines(), start=1):
            if "matplotlib.use" in line:
                hits.append(f"{path.relative_to(src).as_posix()}:{lineno}: {line.strip()}")
    return hits


def test_matplotlib_use_nowhere_in_src():
    what = "mention(s) of matplotlib.use in src/ (never switch the user's backend)"
    _fail_listing(what, backend_switches(SRC))


# --------------------------------------------------------------------------- the checker itself


def _write_tree(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


@pytest.fixture
def synthetic(tmp_path):
    """A tiny package: a top-level cycle, a lazy cycle, a TYPE_CHECKING non-cycle, private imports."""
    return _write_tree(
        tmp_path,
        {
            "pkg/__init__.py": "",
            "pkg/__main__.py": "from pkg.cli import main\n",
            # a <-> b at module level, through `from . import` of a module
            "pkg/a.py": "from . import b\n",
            "pkg/b.py": "import pkg.a\n",
            # c -> d at module level, d -> c only inside a function: still a cycle
            "pkg/c.py": "from pkg.d import helper\n",
            "pkg/d.py": "def helper():\n    from pkg.c import thing\n    return thing\n",
            # e -> f at module level, f -> e only for type checking: not a cycle
            "pkg/e.py": "from pkg.f import F\n",
            "pkg/f.py": (
                "from typing import TYPE_CHECKING\n"
                "import typing\n"
                "if TYPE_CHECKING:\n    from pkg.e import E\n"
                "if typing.TYPE_CHECKING:\n    import pkg.e\n"
                "else:\n    import pkg.g\n"
                "class F:\n    pass\n"
            ),
            # private name across modules (and a dunder, which is fine)
            "pkg/g.py": "from pkg.sub.h import _secret, __version__\n",
            "pkg/sub/__init__.py": "from .h import public\n",
            # importing pkg.sub.h adds no edge to pkg.sub (else h <-> sub would be a cycle)
            "pkg/sub/h.py": "_secret = 1\n__version__ = '0'\npublic = 2\n",
            # library modules importing the command layer, lazily and not
            "pkg/cli/__init__.py": "from pkg.cli.run import main\nfrom pkg import a\n",
            "pkg/cli/run.py": "from .. import e\ndef main():\n    return 0\n",
            "pkg/lib.py": "def go():\n    from pkg import cli\n    return cli\nimport pkg.cli.run\n",
        },
    )


def test_checker_sees_edges_and_resolves_relative_imports(synthetic):
    edges = import_edges(synthetic)
    assert edges["pkg.a"] == {"pkg.b"}
    assert edges["pkg.b"] == {"pkg.a"}
    assert edges["pkg.f"] == {"pkg.g"}  # TYPE_CHECKING branch skipped, its else branch kept
    assert edges["pkg.sub"] == {"pkg.sub.h"}
    assert edges["pkg.sub.h"] == set()
    assert edges["pkg.cli.run"] == {"pkg.e"}
    assert edges["pkg.lib"] == {"pkg.cli", "pkg.cli.run"}


def test_checker_finds_module_level_and_lazy_cycles_only(synthetic):
    assert strongly_connected(import_edges(synthetic)) == [["pkg.a", "pkg.b"], ["pkg.c", "pkg.d"]]
    report = cycle_report(synthetic)
    assert len(report) == 2
    assert "pkg.a -> pkg.b -> pkg.a" in report[0]
    assert "pkg.c -> pkg.d -> pkg.c" in report[1]


def test_checker_finds_private_imports(synthetic):
    (line,) = private_import_report(synthetic)
    assert "pkg.g imports private '_secret' from pkg.sub.h" in line
    assert line.startswith("pkg/g.py:1: ")


def test_checker_finds_library_imports_of_the_cli(synthetic):
    report = cli_import_report(synthetic, package="pkg")
    assert [r.split(": ", 1)[1] for r in report] == [
        "library module pkg.lib imports pkg.cli",
        "library module pkg.lib imports pkg.cli.run",
    ]


def test_size_checker_reports_offenders_and_exempts_the_engine(tmp_path):
    body = "".join(f"    x{i} = {i}\n" for i in range(6))
    _write_tree(
        tmp_path,
        {
            "sloshshaper/long.py": f"def long():\n{body}\n\n" + "\n" * 3,
            "sloshshaper/compiled.py": f"from numba import njit\n@njit(cache=True)\ndef fast():\n{body}",
            "sloshshaper/simulate/engine.py": f"def kernel():\n{body}" + "\n" * 20,
        },
    )
    assert long_functions(tmp_path, limit=6) == ["sloshshaper/long.py:1: long has 7 lines"]
    assert long_modules(tmp_path, limit=10) == ["sloshshaper/long.py has 12 lines"]


def test_backend_checker_finds_a_switch(tmp_path):
    _write_tree(tmp_path, {"sloshshaper/p.py": "import matplotlib\n\nmatplotlib.use('Agg')\n"})
    assert backend_switches(tmp_path) == ["sloshshaper/p.py:3: matplotlib.use('Agg')"]
