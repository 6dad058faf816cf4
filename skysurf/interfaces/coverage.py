"""The sweep-edge rule of Alg. 2: a scenario option (``[gliders] sweep_edge``) and a planner
parameter (:func:`skysurf.planning.coverage.sweep_edge_angle`)."""

from __future__ import annotations

from typing import Literal, get_args

SweepRule = Literal["min_width", "paper"]
SWEEP_RULES: tuple[str, ...] = get_args(SweepRule)
