"""The Python package's import graph has no cycle: no module imports a module that imports it
back, directly or through others.

Every ``python/antipodal/*.py`` is parsed with ``ast`` and every import is an edge: at module
level, inside functions and classes, under ``if TYPE_CHECKING:`` (a typing-only cycle is still a
cycle between two modules that each need the other), relative (``from . import x``,
``from .x import y``) and absolute (``import antipodal.x``, ``from antipodal.x import y``), and
``importlib.import_module("antipodal.x")`` with a literal name. ``from . import name`` is an edge
to the submodule ``name`` when such a module exists (a ``.py`` file, or a ``.pyi`` stub of an
extension module), else to the package itself. The package's
``__init__`` is a node like the others: a module that imports names from the package
(``from . import load``) depends on it.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

PACKAGE = "antipodal"
PACKAGE_DIR = Path(__file__).resolve().parent.parent / "python" / PACKAGE


def module_name(path: Path, package: str = PACKAGE) -> str:
    """``antipodal`` for ``__init__.py``, ``antipodal.cli`` for ``cli.py``."""
    return package if path.stem == "__init__" else f"{package}.{path.stem}"


def _resolve(target: str, known: Iterable[str]) -> str | None:
    """The package module that an import of ``target`` loads, or None if it is outside the
    package. ``antipodal.a.b`` (no such module) resolves to the longest known prefix."""
    known = set(known)
    parts = target.split(".")
    for k in range(len(parts), 0, -1):
        name = ".".join(parts[:k])
        if name in known:
            return name
    return None


def imports_of(source: str, module: str, known: Iterable[str], package: str = PACKAGE) -> set[str]:
    """The package modules that ``module`` (whose source is ``source``) imports, anywhere in it."""
    known = set(known)
    is_package = module == package
    # the package that relative imports start from
    base = module if is_package else module.rsplit(".", 1)[0]
    found: set[str] = set()

    def add(target: str) -> None:
        if target == package or target.startswith(package + "."):
            resolved = _resolve(target, known)
            if resolved is not None and resolved != module:
                found.add(resolved)

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base.split(".")
                if node.level > 1:
                    anchor = anchor[: len(anchor) - (node.level - 1)]
                root = ".".join(anchor + ([node.module] if node.module else []))
            else:
                root = node.module or ""
            if not (root == package or root.startswith(package + ".")):
                continue
            for alias in node.names:
                sub = f"{root}.{alias.name}"
                add(sub if sub in known else root)
        elif isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name == "import_module" and node.args and isinstance(node.args[0], ast.Constant):
                value = node.args[0].value
                if isinstance(value, str):
                    add(value)
    return found


def import_graph(sources: Mapping[str, str], package: str = PACKAGE) -> dict[str, set[str]]:
    """Module name -> the package modules it imports, for modules given by name -> source."""
    return {m: imports_of(src, m, sources, package) for m, src in sources.items()}


def find_cycles(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """Every strongly connected component with more than one module (or a module importing
    itself), each as a closed path ``[a, b, ..., a]`` through the component, sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []
    counter = 0

    def strongconnect(v: str) -> None:  # Tarjan's algorithm
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in graph.get(v, ()):
                components.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strongconnect(v)
    return sorted(_closed_path(c, graph) for c in components)


def _closed_path(component: list[str], graph: Mapping[str, set[str]]) -> list[str]:
    """A shortest cycle through the component's first module (breadth-first inside it)."""
    start = component[0]
    members = set(component)
    parent: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph.get(v, ())):
                if w == start:  # back at the start: unwind v, parent[v], ... to start
                    path = [v]
                    while path[-1] != start:
                        path.append(parent[path[-1]])
                    return [*reversed(path), start]
                if w in members and w not in parent:
                    parent[w] = v
                    nxt.append(w)
        frontier = nxt
    raise AssertionError(f"not a cycle: {component}")


def package_sources(directory: Path = PACKAGE_DIR, package: str = PACKAGE) -> dict[str, str]:
    """Module name -> source of every ``*.py`` of the package, and of every ``*.pyi`` stub without
    a ``.py`` beside it (an extension module such as ``_native``: a node that imports nothing of
    the package at run time, but one that ``from . import _native`` must resolve to)."""
    paths = sorted(directory.glob("*.py"))
    stems = {p.stem for p in paths}
    paths += [p for p in sorted(directory.glob("*.pyi")) if p.stem not in stems]
    return {module_name(p, package): p.read_text(encoding="utf-8") for p in paths}


def test_the_package_has_no_import_cycle() -> None:
    sources = package_sources()
    assert f"{PACKAGE}.cli" in sources and f"{PACKAGE}.feasibility" in sources
    cycles = find_cycles(import_graph(sources))
    assert cycles == [], "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_the_graph_sees_the_known_imports() -> None:
    """The parser finds what it must: relative, in-function and importlib imports."""
    graph = import_graph(package_sources())
    assert f"{PACKAGE}.feasibility" in graph[PACKAGE]  # from .feasibility import ... (module level)
    assert f"{PACKAGE}.surfaces" in graph[f"{PACKAGE}.solve"]  # inside find_grasps, and TYPE_CHECKING
    assert f"{PACKAGE}.tactile_cli" in graph[f"{PACKAGE}.cli"]  # importlib.import_module("antipodal.tactile_cli")
    assert f"{PACKAGE}.cli" in graph[f"{PACKAGE}.__main__"]
    assert f"{PACKAGE}._native" in graph[f"{PACKAGE}._curve"]  # from . import _native: the extension module


def _write_package(root: Path, files: Mapping[str, str]) -> Path:
    pkg = root / PACKAGE
    pkg.mkdir()
    for name, text in files.items():
        (pkg / name).write_text(text)
    return pkg


@pytest.mark.parametrize(
    "files, expected",
    [
        # the cycle this check was written for: a library module importing the CLI back, in a function
        (
            {
                "__init__.py": "",
                "cli.py": "from .feasibility import plan\n",
                "feasibility.py": "def run():\n    from .cli import UserError\n",
            },
            [[f"{PACKAGE}.cli", f"{PACKAGE}.feasibility", f"{PACKAGE}.cli"]],
        ),
        # absolute imports, a typing-only import and three modules
        (
            {
                "__init__.py": "",
                "a.py": "import antipodal.b\n",
                "b.py": "from antipodal import c\n",
                "c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from antipodal.a import X\n",
            },
            [[f"{PACKAGE}.a", f"{PACKAGE}.b", f"{PACKAGE}.c", f"{PACKAGE}.a"]],
        ),
        # through the package: a submodule importing a name from __init__, which imports it
        (
            {"__init__.py": "from .x import f\n", "x.py": "from . import g\n"},
            [[PACKAGE, f"{PACKAGE}.x", PACKAGE]],
        ),
        # importlib with a literal name
        (
            {
                "__init__.py": "",
                "p.py": "import importlib\nq = importlib.import_module('antipodal.q')\n",
                "q.py": "from .p import q\n",
            },
            [[f"{PACKAGE}.p", f"{PACKAGE}.q", f"{PACKAGE}.p"]],
        ),
        # no cycle: a chain, and imports of names from outside the package
        (
            {
                "__init__.py": "from .a import f\n",
                "a.py": "import json\nfrom .b import g\n",
                "b.py": "from numpy import array\n",
            },
            [],
        ),
    ],
)
def test_a_planted_cycle_is_found(tmp_path: Path, files: dict[str, str], expected: list[list[str]]) -> None:
    pkg = _write_package(tmp_path, files)
    assert find_cycles(import_graph(package_sources(pkg))) == expected


def test_the_failure_message_names_the_cycle(tmp_path: Path) -> None:
    pkg = _write_package(tmp_path, {"__init__.py": "", "cli.py": "from . import feasibility\n",
                                    "feasibility.py": "from .cli import format_table\n"})
    cycles = find_cycles(import_graph(package_sources(pkg)))
    message = "; ".join(" -> ".join(c) for c in cycles)
    assert message == "antipodal.cli -> antipodal.feasibility -> antipodal.cli"
