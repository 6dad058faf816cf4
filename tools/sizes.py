"""List the modules and functions of skysurf/ above a size, largest first.

The project aims for modules under about 400 lines and functions under about 60; this is
the check a maintainer runs before a review (it reports, it does not fail).

    python tools/sizes.py                    # modules > 400 lines, functions > 60
    python tools/sizes.py --module 300 --function 40 --root skysurf/agent
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path


def module_sizes(root: Path) -> list[tuple[int, str]]:
    """(lines, path) of every Python module under root."""
    return [(len(p.read_text().splitlines()), str(p)) for p in sorted(root.rglob("*.py"))]


def function_sizes(root: Path) -> list[tuple[int, str]]:
    """(lines, module:qualified name) of every function and method under root."""
    out: list[tuple[int, str]] = []
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))

        def walk(node: ast.AST, prefix: str, path: Path = path) -> None:
            for child in ast.iter_child_nodes(node):
                if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                    name = f"{prefix}{child.name}"
                    out.append((child.end_lineno - child.lineno + 1, f"{path}:{name}"))
                    walk(child, f"{name}.")
                elif isinstance(child, ast.ClassDef):
                    walk(child, f"{prefix}{child.name}.")

        walk(tree, "")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[1] / "skysurf")
    p.add_argument("--module", type=int, default=400, help="module line limit")
    p.add_argument("--function", type=int, default=60, help="function line limit")
    a = p.parse_args(argv)
    big_m = sorted((s for s in module_sizes(a.root) if s[0] > a.module), reverse=True)
    big_f = sorted((s for s in function_sizes(a.root) if s[0] > a.function), reverse=True)
    print(f"modules over {a.module} lines: {len(big_m)}")
    for n, where in big_m:
        print(f"  {n:5d}  {where}")
    print(f"functions over {a.function} lines: {len(big_f)}")
    for n, where in big_f:
        print(f"  {n:5d}  {where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
