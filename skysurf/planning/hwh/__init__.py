"""HwH, the paper's hop-by-hop path planner (Alg. 3, Eqs. path1 and path2, eq_const5).

One call of :meth:`HwHPlanner.next_hop` is one step of Alg. 3 from the glider's current state:

1. Visibility: the no-fly zones within the visibility range (default H_L) are perceived, whole;
   the destination is "visible" when the straight leg to it is clear of them by the margin.
2. Predicted occupancy: every other glider's broadcast state is propagated over the horizon
   with constant airspeed, turn rate and climb rate (:func:`predict`: a circling glider is
   predicted on its circle). Recorded occupancy: the others' recent tracks, as static points.
3. If the destination is visible and no other glider can come within reach over the horizon,
   the glider hops straight at cruise airspeed (turn-rate limited).
4. Otherwise the search space is built: the corners of the perceived zones (inflated by the
   margin) with the shortest remaining length from each to the destination over the visibility
   graph among them (Eq. path2 beyond the horizon). The tree of candidate trajectories has as
   first level the first legs (the best few corners or the destination) and evasions (heading
   offsets held for a while) at each airspeed in [V_min, V_max], and as second level the
   geometric continuation to the destination; every candidate is flown forward over the
   horizon with the turn-rate limit of eq_const5 (pure pursuit, ``step_s`` steps). Candidates
   that enter a perceived zone's margin or come closer than R_safe (+ a buffer, 3-D, checked
   continuously between steps) to a predicted or recorded occupant are infeasible; the rest are
   scored by length (travelled + remaining, Eq. path2) plus Eq. path1's sigmoid safety term
   summed over the horizon. The best one gives the next sub-destination, heading and airspeed.

Horizons: the look-ahead lasts min(H_T, H_L / V) seconds, "a delimited space-time of length H_L
and duration H_T". Headings are true headings (0 = north, clockwise), as everywhere in skysurf;
a positive turn rate turns right. The planner is planar with respect to the zones (they are
columns); separation to other gliders is 3-D.

:meth:`HwHPlanner.plan_path` repeats hops from a start to a destination region and avoids the
timed paths of gliders planned before (prioritised planning), for the path benchmark.

Brain-side code: this module never imports ``skysurf.world``; the zones are handed in by the
caller as any object with :class:`ZoneMap`'s methods (``skysurf.world.nofly.NoFlyZones``).
"""

from __future__ import annotations

from skysurf.planning.hwh.config import HwHConfig, ZoneMap
from skysurf.planning.hwh.paths import Hop, TimedPath, predict
from skysurf.planning.hwh.planner import HwHPlanner

__all__ = [
    "Hop",
    "HwHConfig",
    "HwHPlanner",
    "TimedPath",
    "ZoneMap",
    "predict",
]
