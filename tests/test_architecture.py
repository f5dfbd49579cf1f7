"""The architecture as the folder listing promises it: no import cycles, and the layers
carriage ← reduced, models ← validation (the foundation knows neither model; the two models do
not know each other; nothing but the harness knows the harness).

Imports are read from the source (every ``import`` statement, also inside functions), so a
cycle hidden in a function body counts too.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("carriage", "reduced", "models", "validation")
ALLOWED = {"carriage": set(), "reduced": {"carriage"}, "models": {"carriage"},
           "validation": {"carriage", "reduced", "models"}}


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _imports(name: str, path: Path, modules) -> set[str]:
    """Project modules that ``name`` imports explicitly."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")
                up = up[: len(up) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in modules:  # "carriage.frf.track_frf" → "carriage.frf"
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


def _graph():
    modules = _modules()
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def test_the_graph_sees_function_level_imports():
    g = _graph()
    assert "reduced.assembly" in g["reduced.enriched"]
    assert "validation.studies" in g["validation.run_all"]  # imported inside a function


def test_no_import_cycles():
    g = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(u):
        state[u] = 1
        stack.append(u)
        for v in sorted(g[u]):
            if state.get(v) == 1:
                raise AssertionError("import cycle: " + " → ".join(stack[stack.index(v):] + [v]))
            if v not in state:
                visit(v)
        stack.pop()
        state[u] = 2

    for u in sorted(g):
        if u not in state:
            visit(u)


def test_layers():
    for name, deps in _graph().items():
        pkg = name.split(".")[0]
        for d in deps:
            other = d.split(".")[0]
            assert other == pkg or other in ALLOWED[pkg], f"{name} imports {d}: {pkg} may use only {ALLOWED[pkg]}"
