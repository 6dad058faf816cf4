"""A glider's brain never reads the world's truth: no brain module imports skysurf.world.

Checked two ways: statically (every import statement in the brain packages) and
dynamically (importing each brain package in a fresh interpreter loads no skysurf.world).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "skysurf"
BRAIN = ("agent", "maps", "planning", "guidance", "cooperation")


def _imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
    return names


@pytest.mark.parametrize("package", BRAIN)
def test_no_static_world_import(package):
    bad = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for name in _imports(path):
            if name == "skysurf.world" or name.startswith("skysurf.world."):
                bad.append(f"{path.relative_to(ROOT)}: {name}")
    assert bad == []


@pytest.mark.parametrize("package", BRAIN)
def test_importing_a_brain_package_loads_no_world(package):
    code = (
        f"import importlib, sys, pkgutil\n"
        f"pkg = importlib.import_module('skysurf.{package}')\n"
        f"for m in pkgutil.walk_packages(pkg.__path__, 'skysurf.{package}.'):\n"
        f"    importlib.import_module(m.name)\n"
        f"print(sorted(n for n in sys.modules if n.startswith('skysurf.world')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
