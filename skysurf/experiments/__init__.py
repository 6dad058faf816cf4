"""skysurf.experiments: campaigns over many runs (one executor code path) and their tables.

Importing this package loads neither numpy nor pandas (spawned workers import it before
their thread limits are set); the table functions load on first use.
"""

from skysurf.experiments.campaign import (
    CampaignResult,
    CampaignSpec,
    RunRecord,
    RunTask,
    parse_fleet,
    parse_seeds,
    parse_strategies,
    run_campaign,
    run_id,
    run_one,
)

__all__ = [
    "CampaignResult",
    "CampaignSpec",
    "RunRecord",
    "RunTask",
    "campaign_tables",
    "parse_fleet",
    "parse_seeds",
    "parse_strategies",
    "run_campaign",
    "run_id",
    "run_one",
    "write_tables",
]

_LAZY = {"campaign_tables", "write_tables"}


def __getattr__(name: str):
    if name in _LAZY:
        from skysurf.experiments import tables

        return getattr(tables, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
