"""Honest layers, checked over the import graph (the standard library's ast) and by importing.

- no cycle between skysurf's packages (skysurf.X.Y counts as package skysurf.X; every import
  counts, lazy ones inside functions and those only for type checking included);
- only skysurf/fdm imports jsbsim;
- the leaf modules (errors, units, seeds, geo, registry, atomic, spatial, interfaces) import no
  other layer;
- the scenario schema (skysurf.config) imports neither the brain (but the strategy registry)
  nor the simulation;
- a brain package, imported with all its modules, loads neither jsbsim, the FDM, the
  autopilot, the simulation, the scenario schema nor the world's truth (a fresh interpreter);
- g and the unit conversions are written only in skysurf/units.py.

The brain is BRAIN below: what runs on board (the pilot, cooperation, guidance, maps,
planning, sensors) and the interface types it shares. The older check that the brain never
imports the world stays in test_brain_imports.py.
"""

from __future__ import annotations

import ast
import functools
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "skysurf"
BRAIN = ("agent", "cooperation", "guidance", "maps", "planning", "sensors", "interfaces")
LEAVES = ("errors", "units", "seeds", "geo", "registry", "atomic", "spatial", "interfaces")
# what importing a brain package must not load
NOT_IN_BRAIN = ("jsbsim", "skysurf.fdm", "skysurf.autopilot", "skysurf.sim", "skysurf.world")
NOT_IN_BRAIN += ("skysurf.config", "skysurf.analysis", "skysurf.experiments", "skysurf.tuning")

# Cycles that other parts of issue #15 remove; listed so that this test catches every new
# cycle meanwhile. Delete an entry when its edge is gone (none is left).
PENDING_EDGES: frozenset[tuple[str, str]] = frozenset()


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


@functools.cache
def _tree(path: Path) -> ast.Module:
    """The file's syntax tree, parsed once per test process (several checks walk every file)."""
    return ast.parse(path.read_text(encoding="utf-8"))


@functools.cache
def _imports(path: Path, *, runtime_only: bool = False) -> tuple[tuple[str, int], ...]:
    """(imported module, line) of every import in the file, lazy ones included; relative
    imports resolved; ``from pkg import name`` gives ``pkg.name`` when that is a module."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    tree = _tree(path)
    skip: set[int] = set()
    if runtime_only:
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and _is_type_checking(node):
                skip |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            for a in node.names:
                sub = f"{name}.{a.name}"
                is_module = (ROOT.parent / sub.replace(".", "/")).with_suffix(".py").exists()
                is_package = (ROOT.parent / sub.replace(".", "/")).is_dir()
                out.append((sub if is_module or is_package else name, node.lineno))
    return tuple(out)


def _files() -> list[Path]:
    return sorted(ROOT.rglob("*.py"))


def _layer(module: str) -> str | None:
    """skysurf.X.Y -> X; None for the root package itself (its __init__ holds the version)."""
    parts = module.split(".")
    return parts[1] if parts[0] == "skysurf" and len(parts) > 1 else None


def _package_graph() -> dict[str, dict[str, list[str]]]:
    graph: dict[str, dict[str, list[str]]] = {}
    for path in _files():
        src = _layer(_module_name(path))
        for name, line in _imports(path):
            dst = _layer(name) if name.startswith("skysurf") else None
            if src is None or dst is None or dst == src:
                continue
            graph.setdefault(src, {}).setdefault(dst, []).append(
                f"{path.relative_to(ROOT.parent)}:{line} imports {name}"
            )
    return graph


def _cycles(graph: dict[str, dict[str, list[str]]]) -> list[list[str]]:
    """The strongly connected components with more than one package (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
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
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_is_read():
    graph = _package_graph()
    assert "fdm" in graph["sim"]
    assert "agent" in graph["sim"]
    # lazy imports count: the mission imports the polar flight inside a function
    assert any("skysurf.autopilot.polar" in e for e in graph["sim"]["autopilot"])


def test_no_package_cycles():
    graph = _package_graph()
    for a, b in PENDING_EDGES:
        graph.get(a, {}).pop(b, None)
    cycles = _cycles(graph)
    detail = [
        f"{' <-> '.join(c)}: "
        + "; ".join(e for a in c for b in c if b in graph.get(a, {}) for e in graph[a][b][:2])
        for c in cycles
    ]
    assert cycles == [], "\n".join(detail)


def test_only_fdm_imports_jsbsim():
    bad = [
        f"{p.relative_to(ROOT.parent)}:{line}"
        for p in _files()
        for name, line in _imports(p)
        if name.split(".")[0] == "jsbsim" and _layer(_module_name(p)) != "fdm"
    ]
    assert bad == []


@pytest.mark.parametrize("leaf", LEAVES)
def test_leaf_modules_import_only_leaves(leaf):
    paths = sorted((ROOT / leaf).rglob("*.py")) if (ROOT / leaf).is_dir() else [ROOT / f"{leaf}.py"]
    bad = [
        f"{p.relative_to(ROOT.parent)}:{line} imports {name}"
        for p in paths
        for name, line in _imports(p)
        if name.startswith("skysurf.") and _layer(name) not in LEAVES
    ]
    assert bad == []


def test_the_scenario_schema_imports_no_brain_and_no_simulation():
    """The schema reads only the registries whose names it validates (strategies, tuning
    methods; thermal models, inner loops and fault kinds live outside the brain), the airframe's
    metadata and the path benchmark's section."""
    forbidden = {*BRAIN, "sim", "analysis", "experiments", "tuning", "cli"} - {"interfaces"}
    registries = {"skysurf.cooperation.strategies", "skysurf.tuning.methods"}
    bad = [
        f"{p.relative_to(ROOT.parent)}:{line} imports {name}"
        for p in sorted((ROOT / "config").rglob("*.py"))
        for name, line in _imports(p)
        if _layer(name) in forbidden and name not in registries
    ]
    assert bad == []


def test_loading_the_scenario_schema_loads_no_planning_no_simulation_and_no_jsbsim():
    code = (
        "import sys, skysurf.config\n"
        "bad = ('jsbsim', 'skysurf.planning', 'skysurf.sim', 'skysurf.agent')\n"
        "hit = lambda n: any(n == b or n.startswith(b + '.') for b in bad)\n"
        "print(sorted(n for n in sys.modules if hit(n)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_path_benchmark_imports_neither_the_schema_nor_the_world():
    bad = [
        f"{p.relative_to(ROOT.parent)}:{line} imports {name}"
        for p in sorted((ROOT / "bench").rglob("*.py"))
        for name, line in _imports(p)
        if _layer(name) in {"config", "world", "sim", "fdm"}
    ]
    assert bad == []


@pytest.mark.parametrize("package", BRAIN)
def test_brain_imports_stay_on_board(package):
    """At run time (type-only imports aside) a brain module imports only the brain, leaf
    modules and third-party libraries."""
    allowed = {*BRAIN, *LEAVES}
    bad = [
        f"{p.relative_to(ROOT.parent)}:{line} imports {name}"
        for p in sorted((ROOT / package).rglob("*.py"))
        for name, line in _imports(p, runtime_only=True)
        if (name.startswith("skysurf.") and _layer(name) not in allowed) or name == "jsbsim"
    ]
    assert bad == []


def test_importing_the_brain_packages_loads_no_fdm_sim_or_world():
    """Every brain package with all its modules, imported in one fresh interpreter, one package
    after the other: what any of them loads on its own is a subset of what they load together,
    so an empty result holds for each; a hit is charged to the package whose import loaded it."""
    code = (
        "import importlib, pkgutil, sys\n"
        f"bad = {NOT_IN_BRAIN!r}\n"
        "hit = lambda n: any(n == b or n.startswith(b + '.') for b in bad)\n"
        "out = {}\n"
        f"for package in {BRAIN!r}:\n"
        "    pkg = importlib.import_module('skysurf.' + package)\n"
        "    for m in pkgutil.walk_packages(pkg.__path__, 'skysurf.' + package + '.'):\n"
        "        importlib.import_module(m.name)\n"
        "    seen = set().union(*out.values())\n"
        "    out[package] = sorted(n for n in sys.modules if hit(n) and n not in seen)\n"
        "print({k: v for k, v in out.items() if v})\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "{}"


# g and the conversion factors, as literals (degree/radian factors as Python computes them)
_UNIT_LITERALS = {
    9.80665: "G_MPS2",
    0.3048: "M_PER_FT",
    1.0 / 0.3048: "FT_PER_M",
    1852.0: "nautical mile",
    4.4482216152605: "LBF_PER_N",
    14.593902937: "KG_PER_SLUG",
    0.017453292519943295: "RAD_PER_DEG",
    57.29577951308232: "DEG_PER_RAD",
}


def test_unit_constants_live_only_in_units():
    bad = []
    for p in _files():
        if p == ROOT / "units.py":
            continue
        for node in ast.walk(_tree(p)):
            if isinstance(node, ast.Constant) and type(node.value) is float:
                name = _UNIT_LITERALS.get(node.value)
                if name:
                    bad.append(f"{p.relative_to(ROOT.parent)}:{node.lineno} writes {name}")
    assert bad == []
