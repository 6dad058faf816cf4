"""The README and docs/ speak for the repository: links resolve inside it, no commit hashes
in the README, the README's first code block is the two set-up commands, and no file of the
repository points at notes or paths outside it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)#\s]+)(#[^)]*)?\)")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_relative_link_resolves_inside_the_repository(page):
    for target, _ in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+://", target):
            continue
        path = (page.parent / target).resolve()
        assert path.is_relative_to(REPO), f"{page.name} links outside the repository: {target}"
        assert path.exists(), f"{page.name} links to a missing file: {target}"


def test_the_readme_has_no_commit_hash_and_starts_with_the_two_commands():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    hashes = [w for w in re.findall(r"\b[0-9a-f]{7,40}\b", text) if re.search(r"[a-f]", w)]
    assert hashes == [], hashes
    first = text.split("```bash\n", 1)[1].split("```", 1)[0].splitlines()
    assert first == [
        "pip install . && skysurf run",
        'pip install ".[test,dask,remo,envs]" && pip install --no-deps ddmtolab==1.0.10'
        " && python -m pytest -q",
    ]


OUTSIDE = ("paper-notes", "DESIGN.md", "../shared", "/work/")
TEXT = {".py", ".md", ".toml", ".xml", ".cfg", ".txt", ".yml", ".yaml"}
SKIP = {"runs", "build", "dist", "node_modules"}


def _text_files():
    for path in sorted(REPO.rglob("*")):
        rel = path.relative_to(REPO)
        if (
            path.is_file()
            and path.suffix in TEXT
            and not any(
                part.startswith(".") or part in SKIP or part.endswith(".egg-info")
                for part in rel.parts[:-1]
            )
        ):
            yield rel, path


def test_no_file_refers_to_notes_or_paths_outside_the_repository():
    hits = []
    for rel, path in _text_files():
        if rel == Path("tests/test_docs.py"):
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        hits += [f"{rel}: {word}" for word in OUTSIDE if word in text]
    assert hits == [], hits
