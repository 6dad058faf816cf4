"""A glider's brain never reads the world's truth: no brain module imports skysurf.world.

Checked statically here: every import statement in the brain packages, those only for type
checking included. The dynamic check (importing the brain loads no skysurf.world, nor the FDM
or the simulation) is test_layers.py's, over a wider brain and a longer list.
"""

from __future__ import annotations

import ast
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
