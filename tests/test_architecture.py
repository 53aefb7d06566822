"""The code's shape: one-way imports (function-level ones included), lazy imports only of
heavy modules, short functions, and comments that cite what exists."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from .conftest import ROOT

SOURCE = ROOT / "src" / "mmplan"

#: Third-party packages slow enough to import that mmplan loads them only where used
#: (``mmplan validate`` and ``--version`` start without them).
HEAVY = {
    "coal",
    "daqp",
    "dask",
    "distributed",
    "lxml",
    "matplotlib",
    "meshcat",
    "numba",
    "rosbags",
    "scipy",
    "trimesh",
    "yourdfpy",
}

#: mmplan modules imported where used although they load nothing heavy: ``mmplan
#: validate`` needs none of them (the verdict store, hashlib and json, is read only by a
#: plain ``validate FILE``; the integration loop only by a run). tests/test_startup.py
#: checks that a validate loads none of them.
OFF_START_UP = {"mmplan.integrators", "mmplan.verdicts"}

#: Longest function body allowed [lines of code, docstring left out].
MAX_FUNCTION_LINES = 80


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SOURCE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(SOURCE.rglob("*.py"))}


def imports(name: str) -> list[tuple[str, bool, int]]:
    """``(target, in_function, line)`` of every import in module ``name``: mmplan
    targets resolved to a module (``from pkg import submodule`` names the submodule),
    third-party ones as their top-level package."""
    path = MODULES[name]
    tree = ast.parse(path.read_text())
    nested = {
        id(node)
        for function in ast.walk(tree)
        if isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef))
        for node in ast.walk(function)
    }
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = []
    for node in ast.walk(tree):
        lazy = id(node) in nested
        if isinstance(node, ast.Import):
            found += [(alias.name, lazy, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.append((sub if sub in MODULES else target, lazy, node.lineno))
    return [
        (t if t.startswith("mmplan") else t.split(".")[0], lazy, line) for t, lazy, line in found
    ]


GRAPH = {name: imports(name) for name in MODULES}


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components of more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return components


def test_no_import_circle():
    """mmplan's modules import one way: no strongly connected component in the import
    graph, counting the imports inside functions too (which would otherwise hide one)."""
    graph = {
        name: {t for t, _, _ in found if t in MODULES and t != name}
        for name, found in GRAPH.items()
    }
    assert strongly_connected(graph) == []


def heavy_at_import(name: str, seen: set[str] | None = None) -> bool:
    """Whether importing module ``name`` loads a :data:`HEAVY` package (through its
    module-level imports and its packages' ``__init__``, transitively)."""
    seen = set() if seen is None else seen
    seen.add(name)
    parts = name.split(".")
    parents = [".".join(parts[:i]) for i in range(2, len(parts))]
    if any(p not in seen and heavy_at_import(p, seen) for p in parents):
        return True
    for target, lazy, _ in GRAPH[name]:
        if lazy:
            continue
        if target in HEAVY:
            return True
        if target in MODULES and target not in seen and heavy_at_import(target, seen):
            return True
    return False


def test_function_level_imports_are_of_heavy_modules_only():
    """An import inside a function is kept only for what is slow to load: a heavy
    third-party package or an mmplan module that loads one at import (or one of
    :data:`OFF_START_UP`, which start-up does not need)."""
    light = [
        f"{MODULES[name].relative_to(ROOT)}:{line} imports {target}"
        for name, found in GRAPH.items()
        for target, lazy, line in found
        if lazy
        and (target in MODULES and not heavy_at_import(target))
        and target not in OFF_START_UP
        and not target.startswith("mmplan.commands.")
    ]
    assert light == []


def test_no_long_functions():
    """No function body over :data:`MAX_FUNCTION_LINES` lines (its docstring left out)."""
    long = []
    for path in MODULES.values():
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            body = node.body
            first = body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                body = body[1:] or body
            length = node.end_lineno - body[0].lineno + 1
            if length > MAX_FUNCTION_LINES:
                long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({length})")
    assert long == []


def test_comments_cite_no_issue_numbers():
    """Code says what it does and why, not which tracker issue brought it."""
    cited = [
        f"{path.relative_to(ROOT)}:{i}"
        for path in [*MODULES.values(), *sorted((ROOT / "scripts").glob("*.py"))]
        for i, line in enumerate(path.read_text().splitlines(), 1)
        if re.search(r"\bissue\s*#?\d+", line, re.IGNORECASE)
    ]
    assert cited == []


def test_method_sections_cited_in_the_code_exist():
    """Every ``METHOD.md, "Section"`` that a docstring cites is a heading of
    docs/METHOD.md (the page the docs site renders)."""
    headings = {
        line.lstrip("#").strip()
        for line in (ROOT / "docs" / "METHOD.md").read_text().splitlines()
        if line.startswith("#")
    }
    missing = []
    for path in MODULES.values():
        text = re.sub(r"\s+", " ", path.read_text())
        for section in re.findall(r'METHOD\.md,? \(?"([^"]+)"', text):
            if not any(h.startswith(section.rstrip(".")) for h in headings):
                missing.append(f"{path.relative_to(ROOT)}: {section}")
    assert missing == []
