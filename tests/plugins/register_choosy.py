"""A strategy registered with `register_strategy()` from a script, which then runs skysurf's
command line with its own arguments: ``python register_choosy.py run scenario.toml
--strategy choosy``.

`choosy` is the non-cooperative baseline with a stricter go / no-go rule: it heads only for
mapped lift expected to give at least w_c_min, whatever its height. The registration sits
at module level, so that a campaign's worker processes (spawned: each imports this script
afresh, without running the ``__main__`` block) know the strategy too.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

from skysurf.cooperation.strategies import PaperStrategy, register_strategy


@dataclass(frozen=True)
class Choosy(PaperStrategy):
    def accepts_lift(self, lift, ctx) -> bool:
        return lift.strength_mps >= ctx.thresholds.w_c_min_mps


register_strategy(Choosy("choosy", "#e377c2"))

if __name__ == "__main__":
    from skysurf.cli import main

    sys.exit(main(sys.argv[1:]))
