"""The pilot's outside: every state has its guidance, and nothing outside the brain reads
a private attribute of a pilot."""

from __future__ import annotations

import ast
from pathlib import Path

from skysurf.agent.pilot import Pilot
from skysurf.agent.states import SoarState

ROOT = Path(__file__).resolve().parents[2] / "skysurf"


def test_every_state_has_a_guidance_command():
    assert set(Pilot._COMMANDS) == set(SoarState)


def test_no_module_outside_the_agent_reads_a_private_attribute_of_a_pilot():
    """`pilot._x`, `gr.pilot._x`, `p._x` where p is a pilot: the sim uses the public face."""
    found = []
    for path in ROOT.rglob("*.py"):
        if path.is_relative_to(ROOT / "agent"):
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if not (isinstance(node, ast.Attribute) and node.attr.startswith("_")):
                continue
            owner = node.value
            name = owner.attr if isinstance(owner, ast.Attribute) else getattr(owner, "id", "")
            if name == "pilot" and not node.attr.startswith("__"):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: pilot.{node.attr}")
    assert not found, found
