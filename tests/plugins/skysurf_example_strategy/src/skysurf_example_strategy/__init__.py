"""An example skysurf strategy plug-in (the worked example of docs/extending.md).

`best-glide` is the non-cooperative baseline with one rule changed: it searches at the
best-glide speed (MacCready 0, faster only in sink) at every height, instead of flying the
MacCready speed above Z. Only the hook that differs is written; the rest is the paper's.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.cooperation.strategies import PaperStrategy


@dataclass(frozen=True)
class BestGlide(PaperStrategy):
    """Non-cooperative (its own lift map, shares nothing), searching at best glide."""

    def search_airspeed_mps(self, polar, ctx) -> float:
        return polar.speed_to_fly_mps(0.0, netto_mps=min(ctx.netto_mps, 0.0))


BEST_GLIDE = BestGlide("best-glide", "#8c564b")
