"""docs/scenarios.md is the scenario schema's own reference, and stays current."""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel

from skysurf.config.reference import COMMAND, _models_in, reference
from skysurf.config.scenario import Scenario

REPO = Path(__file__).resolve().parents[2]


def test_the_committed_scenario_reference_is_current():
    committed = (REPO / "docs" / "scenarios.md").read_text(encoding="utf-8")
    assert committed == reference(), (
        f"docs/scenarios.md is out of date with the scenario schema; regenerate it: {COMMAND}"
    )


def _keys(model: type[BaseModel]) -> int:
    """Every key of a model and of the tables it holds."""
    return sum(
        1 + sum(_keys(m) for m in _models_in(f.annotation)[:1]) for f in model.model_fields.values()
    )


def test_every_key_of_every_table_has_its_row_and_tables_their_sections():
    text = reference()
    rows = [line for line in text.splitlines() if line.startswith("| `")]
    assert len(rows) == _keys(Scenario)
    for title in ("## [soaring]", "## [[gliders.start]]", "## [[thermals.fixed]]", "## [[no_fly]]"):
        assert title in text
    soaring = text.split("## [soaring]")[1].split("\n## ")[0]
    assert "| `z_min_m` | float | `200.0` |" in soaring
    assert "| `radio_range_m` | float | `4000.0` | > 0 |" in soaring
