"""The package's modules import each other in one direction: no module imports one that imports it.

Module-level imports count, ``if TYPE_CHECKING:`` blocks and class bodies included (a type-only
import is a dependency too); imports inside functions and methods do not: they are how a
convenience method (``tri.voronoi()``, ``tri.plot()``) hands back a higher topic's object.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pydelaunay

PACKAGE = Path(pydelaunay.__file__).parent


def _module_names(root: Path) -> dict[str, Path]:
    """Every module of the package by dotted name: its sources, and the compiled ones (by stub)."""
    names = {}
    for path in sorted(root.rglob("*.py*")):
        if path.suffix not in (".py", ".pyi"):
            continue
        parts = path.relative_to(root.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        names.setdefault(".".join(parts), path)
    return names


def _module_level(body: list[ast.AST]) -> Iterator[ast.Import | ast.ImportFrom]:
    """The import statements run when the module is imported: not those inside functions."""
    for node in body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        else:  # if, try, with, for, match, class: their bodies run at import too
            for field in ("body", "orelse", "finalbody", "handlers", "cases"):
                yield from _module_level(getattr(node, field, []))


def imports_of(source: str, module: str, is_package: bool, known: set[str]) -> set[str]:
    """The modules in ``known`` that ``module`` imports at module level."""
    package = module if is_package else module.rpartition(".")[0]
    found = set()
    for node in _module_level(ast.parse(source).body):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        else:
            origin = node.module or ""
            if node.level:
                base = package.split(".")
                origin = ".".join(base[: len(base) - node.level + 1] + [origin] * bool(origin))
            # `from . import _core` imports the module _core; `from .x import f`, module x.
            targets = [
                f"{origin}.{alias.name}" if f"{origin}.{alias.name}" in known else origin
                for alias in node.names
            ]
        found.update(t for t in targets if t in known and t != module)
    return found


def import_graph(root: Path = PACKAGE) -> dict[str, set[str]]:
    modules = _module_names(root)
    known = set(modules)
    return {
        name: imports_of(path.read_text(), name, path.stem == "__init__", known)
        for name, path in modules.items()
        if path.suffix == ".py"
    }


def entangled(graph: dict[str, set[str]]) -> list[set[str]]:
    """The groups of modules that import each other, directly or not: the strongly connected
    components of the graph with more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    components = []

    def visit(v: str) -> None:  # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
            if len(component) > 1:
                components.append(set(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def _cycle_in(graph: dict[str, set[str]], component: set[str]) -> list[str]:
    """A shortest cycle from the component's first module back to it, within the component."""
    start = min(component)
    paths = {start: [start]}
    frontier = [start]
    while frontier:
        following = []
        for v in frontier:
            for w in sorted(graph[v] & component):
                if w == start:
                    return paths[v] + [start]
                if w not in paths:
                    paths[w] = paths[v] + [w]
                    following.append(w)
        frontier = following
    raise AssertionError(f"{sorted(component)} is not strongly connected")  # pragma: no cover


def test_the_package_import_graph_has_no_cycle() -> None:
    graph = import_graph()
    groups = entangled(graph)
    lines = []
    for group in groups:
        lines.append(" -> ".join(_cycle_in(graph, group)) + ", within these imports:")
        lines += [f"    {v} -> {', '.join(sorted(graph[v] & group))}" for v in sorted(group)]
    assert not groups, "modules that import each other at module level:\n" + "\n".join(lines)


def test_the_graph_is_read_from_the_package() -> None:
    graph = import_graph()
    assert "pydelaunay.batch.delaunay" in graph["pydelaunay.batch"]
    assert "pydelaunay.delaunay" in graph["pydelaunay.batch.delaunay"]
    assert "pydelaunay._core" in graph["pydelaunay.delaunay"]


KNOWN = {"pkg", "pkg._core", "pkg.a", "pkg.b", "pkg.c", "pkg.d", "pkg.e", "pkg.sub", "pkg.sub.f"}


def test_module_level_imports_count_type_checking_ones_and_not_those_in_functions() -> None:
    source = """
from __future__ import annotations
import numpy as np
from typing import TYPE_CHECKING
from .. import _core
from ..a import thing
import pkg.b
from . import helper
if TYPE_CHECKING:
    from ..c import Other
try:
    import pkg
except ImportError:
    pass
class K:
    from pkg import d
def f():
    from ..e import x
    import pkg.e
"""
    assert imports_of(source, "pkg.sub.f", False, KNOWN) == {
        "pkg",
        "pkg._core",
        "pkg.a",
        "pkg.b",
        "pkg.c",
        "pkg.d",
        "pkg.sub",
    }
    assert imports_of("from .f import x\nfrom . import f\n", "pkg.sub", True, KNOWN) == {
        "pkg.sub.f"
    }


def test_cycles_are_found_with_their_path() -> None:
    graph = {"a": {"b"}, "b": {"c", "a"}, "c": {"a"}, "d": {"a"}, "e": {"e"}}
    assert entangled(graph) == [{"a", "b", "c"}]
    assert _cycle_in(graph, {"a", "b", "c"}) == ["a", "b", "a"]
    assert entangled({"a": {"b"}, "b": set()}) == []
