"""What the separation guard saw and decided, tick by tick, in a window of one mission.

Flies the mission from its start (a 6-h scenario flown only to the window's end: the world is
drawn for the full duration, so the trajectory is the full run's) and prints, for the chosen
gliders and each decision tick in the window, the own state, the gliders it heard within
300 m (relative position, height, heading, turn rate, circling, report time) and the guard's
outcome (HwH's hop, the evasion and whether it was safe, the motor pause). Used to diagnose
the flock's close encounters (docs/results.md, "Keeping R_safe").

    python tools/guard_trace.py SCENARIO --strategy S --gliders N --seed K \\
        --from T0 --to T1 --ids 1,3
"""

from __future__ import annotations

import argparse
import math
import sys

from skysurf.agent import separation
from skysurf.config.loader import load_scenario, scenario_with
from skysurf.sim.mission import Mission


def _deg(rad: float) -> float:
    return math.degrees(rad) % 360.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--strategy", default=None)
    ap.add_argument("--gliders", type=int, default=None)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--from", dest="t0", type=float, required=True)
    ap.add_argument("--to", dest="t1", type=float, required=True)
    ap.add_argument("--ids", default="", help="comma-separated glider ids (default: all)")
    a = ap.parse_args(argv)
    ids = {int(i) for i in a.ids.split(",") if i}
    sc = scenario_with(
        load_scenario(a.scenario), gliders=a.gliders, strategy=a.strategy, seed=a.seed
    )
    plan = separation.SeparationGuard.plan

    def traced(self, s, on_heading, traffic, destination_xy):
        out = plan(self, s, on_heading, traffic, destination_xy)
        if a.t0 <= s.t_s <= a.t1 and (not ids or self.id in ids):
            dx, dy = destination_xy()
            near = [
                f"g{r.glider_id} ({r.x_m - s.x_m:+.0f}, {r.y_m - s.y_m:+.0f}, "
                f"{r.z_m - s.alt_m:+.0f}) {_deg(r.heading_rad):.0f} deg "
                f"{r.turn_rate_rad_s:+.2f} rad/s{' circling' if r.circling else ''} @{r.t_s:.0f}"
                for r in traffic
                if math.hypot(r.x_m - s.x_m, r.y_m - s.y_m) < 300.0
            ]
            ev, hop = self.evasion, self.hop
            print(
                f"{s.t_s:8.1f} g{self.id} heading {_deg(s.heading_rad):3.0f} deg, bank "
                f"{math.degrees(s.roll_rad):+3.0f} deg, {s.tas_mps:4.1f} m/s, to "
                f"({dx - s.x_m:+.0f}, {dy - s.y_m:+.0f}) m; heard: {'; '.join(near) or '-'}"
            )
            print(
                "           hop "
                + ("-" if hop is None else f"{_deg(hop.heading_rad):.0f} deg {hop.reason}")
                + ", evasion "
                + (
                    "-"
                    if ev is None
                    else f"{_deg(ev.heading_rad):.0f} deg {ev.airspeed_mps:.1f} m/s, "
                    f"closest {ev.min_distance_m:.0f} m{'' if ev.safe else ' (none safe)'}"
                )
                + (", motor paused" if self.motor_paused else "")
            )
        return out

    separation.SeparationGuard.plan = traced
    m = Mission(sc)
    while m.step() and m.t_s < a.t1:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
