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


# --- the models build models; the harness asks the questions -----------------------------------
def test_reduced_and_models_hold_models_only():
    """reduced/ and models/ import nothing of the harness (test_layers) and hold no study: none of
    their modules compares two models (carriage.pairing) or is a study or convergence module."""
    for name, deps in _graph().items():
        if name.split(".")[0] in ("reduced", "models"):
            assert "carriage.pairing" not in deps, f"{name} compares models: that is validation's"
            assert not any(w in name.rsplit(".", 1)[-1] for w in ("convergence", "stud")), name


# --- no module-level mutable state in the harness ---------------------------------------------
MUTATORS = {"append", "extend", "insert", "pop", "popitem", "remove", "clear", "update", "setdefault", "add",
            "discard", "__setitem__"}
MUTABLE_CALLS = {"dict", "list", "set", "defaultdict", "OrderedDict", "Counter", "deque"}


def _module_state(tree) -> set[str]:
    """Names bound at module level to a mutable container (a literal or a container call)."""
    out = set()
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
            node, ast.AnnAssign) and node.value is not None else []
        value = getattr(node, "value", None)
        mutable = isinstance(value, (ast.Dict, ast.List, ast.Set, ast.DictComp, ast.ListComp, ast.SetComp)) or (
            isinstance(value, ast.Call) and getattr(value.func, "id", getattr(value.func, "attr", None)) in MUTABLE_CALLS)
        if mutable:
            out |= {t.id for t in targets if isinstance(t, ast.Name)}
    return out


def state_changes(source: str) -> list[str]:
    """Where functions assign module globals (``global``) or change a module-level container."""
    tree = ast.parse(source)
    state = _module_state(tree)
    found = []
    for fn in (n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))):
        for node in ast.walk(fn):
            if isinstance(node, ast.Global):
                found.append(f"line {node.lineno}: global {', '.join(node.names)}")
            elif isinstance(node, (ast.Assign, ast.AugAssign, ast.Delete)):
                for t in getattr(node, "targets", None) or [node.target]:
                    if isinstance(t, ast.Subscript) and isinstance(t.value, ast.Name) and t.value.id in state:
                        found.append(f"line {node.lineno}: {t.value.id}[…] changed")
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in MUTATORS \
                    and isinstance(node.func.value, ast.Name) and node.func.value.id in state:
                found.append(f"line {node.lineno}: {node.func.value.id}.{node.func.attr}(…)")
    return found


def test_the_state_finder_finds_what_it_is_meant_to():
    src = ("X = {}\nY = []\nZ = 1\n"
           "def f():\n    global Z\n    Z = 2\n"
           "def g(k):\n    X[k] = 1\n    Y.append(k)\n"
           "def h(d):\n    d[1] = 2\n    local = {}\n    local['a'] = 1\n")
    assert state_changes(src) == ["line 5: global Z", "line 8: X[…] changed", "line 9: Y.append(…)"]


def test_no_module_level_mutable_state_in_the_harness():
    """Nothing in validation/ keeps state between calls in module globals: the catalogue, models
    and caches travel in arguments (validation.study.Context, validation.registry.ModelCache)."""
    found = {str(p.relative_to(ROOT)): state_changes(p.read_text(encoding="utf-8"))
             for p in (ROOT / "validation").rglob("*.py")}
    assert not {k: v for k, v in found.items() if v}


def test_caches_in_the_harness_memoise_constants_only():
    """A functools cache in validation/ holds a derived constant (a function of no argument: the
    shipped thresholds' MAC limit, the code's version), never results keyed by a case."""
    for p in (ROOT / "validation").rglob("*.py"):
        for fn in (n for n in ast.walk(ast.parse(p.read_text(encoding="utf-8"))) if isinstance(n, ast.FunctionDef)):
            names = {ast.unparse(d).split("(")[0].split(".")[-1] for d in fn.decorator_list}
            if names & {"cache", "lru_cache", "cached_property"}:
                assert not fn.args.args, f"{p.name}:{fn.lineno} {fn.name} caches results by argument"


# --- code style the folder listing promises -----------------------------------------------------
MAX_FUNCTION_LINES = 80


def test_functions_are_one_screen_long():
    long = []
    for pkg in PACKAGES + ("benchmarks", "scripts"):
        for p in (ROOT / pkg).rglob("*.py"):
            for fn in (n for n in ast.walk(ast.parse(p.read_text(encoding="utf-8")))
                       if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))):
                if fn.end_lineno - fn.lineno + 1 > MAX_FUNCTION_LINES:
                    long.append(f"{p.relative_to(ROOT)}:{fn.lineno} {fn.name} ({fn.end_lineno - fn.lineno + 1} lines)")
    assert not long, long


def test_no_private_names_cross_modules():
    """``from x import _name`` of the project, or ``module._name`` of a project module: a name
    another module needs is public."""
    modules = _modules()
    found = []
    for name, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        imported = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").split(".")[0] in PACKAGES):
                found += [f"{name}: from {node.module or '.'} import {a.name}" for a in node.names
                          if a.name.startswith("_") and not a.name.startswith("__")]
                imported.update({a.asname or a.name: a.name for a in node.names})
            elif isinstance(node, ast.Import):
                imported.update({(a.asname or a.name).split(".")[0]: a.name for a in node.names
                                 if a.name.split(".")[0] in PACKAGES})
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__") \
                    and isinstance(node.value, ast.Name) and node.value.id in imported:
                found.append(f"{name}: {node.value.id}.{node.attr}")
    assert not found, found


IMPORT_EFFECTS = """
import hashlib, os, sys
calls = []
real = hashlib.sha256
hashlib.sha256 = lambda *a, **k: (calls.append(1), real(*a, **k))[1]
before = dict(os.environ)
import pkgutil, importlib
for pkg in ("carriage", "reduced", "models", "validation"):
    mod = importlib.import_module(pkg)
    for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
        if not info.name.endswith("__main__"):
            importlib.import_module(info.name)
changed = sorted(k for k in set(before) | set(os.environ) if before.get(k) != os.environ.get(k))
print(changed, len(calls), "matplotlib.pyplot" in sys.modules)
"""


def test_importing_the_project_has_no_side_effects():
    """Importing every module sets no environment variable (BLAS threads are the commands'
    business), hashes no source (the sweep's code version is computed when asked for), and loads
    no pyplot (figures draw on their own canvas; no backend is chosen for the user)."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND",) and "NUM_THREADS" not in k}
    p = subprocess.run([sys.executable, "-c", IMPORT_EFFECTS], cwd=ROOT, env=env, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.split("\n")[-2] == "[] 0 False", p.stdout
