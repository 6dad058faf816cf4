"""Shared fixtures: the bundled airframe folder and helpers to copy and alter it."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
AIRCRAFT = REPO / "aircraft" / "phoenix2400"


@pytest.fixture
def airframe_copy(tmp_path):
    """Copy the bundled airframe into tmp_path under a new name (files renamed to match)."""

    def make(name: str = "phoenix2400", edit=None) -> Path:
        dst = tmp_path / "aircraft" / name
        shutil.copytree(AIRCRAFT, dst)
        if name != "phoenix2400":
            (dst / "phoenix2400.xml").rename(dst / f"{name}.xml")
        if edit is not None:
            edit(dst)
        return dst

    return make
