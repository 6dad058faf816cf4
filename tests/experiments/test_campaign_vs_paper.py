"""skysurf.experiments.vs_paper and lift_use on a tiny campaign: every section, the verdict,
the legs."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from skysurf.experiments import CampaignSpec, lift_use, parse_fleet, parse_seeds, run_campaign
from skysurf.experiments import vs_paper as cvp
from skysurf.experiments.tables import load_campaign

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    out = tmp_path_factory.mktemp("cvp") / "c"
    spec = CampaignSpec(
        REPO / "scenarios" / "quick.toml",
        parse_fleet("2"),
        ("proposed-rho1", "non-cooperative"),
        parse_seeds(1),
        0.05,
        out,
    )
    assert run_campaign(spec, executor="process", workers=2, progress=False).ok
    return out


def test_the_comparison_has_every_section_and_a_verdict(campaign):
    text = cvp.report(str(campaign))
    for title in (
        "Unique targets detected by the fleet",
        "Thermal climb per glider, minutes",
        "Motor per glider, minutes",
        "Gliders that ended at the battery reserve",
        "Against the paper",
        "Acceptance comparisons",
        "Unique targets in the same worlds",
        "Differences beside the seed noise",
        "Lift met at all",
        "Targets seen twice",
        "New targets per hour by activity",
        "Others within Delta_map",
    ):
        assert title in text
    # the acceptance row and verdict come from this campaign's own runs, worked out here
    runs, gliders = load_campaign(campaign)
    targets = runs.set_index("strategy").targets_detected_unique
    mine, base = targets["proposed-rho1"], targets["non-cooperative"]
    assert base > 0
    assert f"| proposed-rho1 | 2 | {mine / base:.2f} |" in text
    more = "yes" if mine > base else "NO"
    assert f"Holds at every fleet size: more unique targets {more};" in text
    table = cvp.per_fleet(runs, gliders)
    assert set(table.index) == {("proposed-rho1", 2), ("non-cooperative", 2)}
    assert (table.seeds == 1).all() and (table.airborne_h > 0.0).all()


def test_every_flight_to_a_mapped_lift_gets_one_outcome():
    to = [
        "go_to_mapped_lift",
        "searching_orbit",
        "first_turn",
        "exploit",
        "go_to_mapped_lift",
        "searching_orbit",
        "follow_coverage",
        "go_to_mapped_lift",
        "engine",
    ]
    why = ["", "not found", "lift met", "w_c ok", "", "not found", "no lift", "", "Z_min"]
    got = [lift_use._outcome(to, why, i) for i, s in enumerate(to) if s == "go_to_mapped_lift"]
    assert got == ["climbed", "not found at its position", "Z_min reached on the way"]


def test_fresh_encounters_count_entries_into_lift_and_what_followed():
    t = [float(i) for i in range(12)]
    lift = [0, 1, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0]
    state = [
        "follow_coverage",
        "follow_coverage",  # enters lift, a first turn follows: detected
        "first_turn",
        "exploit",
        "follow_coverage",
        "engine",  # enters lift on the motor, nothing follows
        "engine",
        "follow_coverage",
        "exploit",  # already circling: not a fresh encounter
        "exploit",
        "follow_coverage",
        "follow_coverage",
    ]
    tel = pd.DataFrame(
        {
            "t_s": t,
            "glider_id": 1,
            "airborne": True,
            "lift_true_mps": [1.2 * x for x in lift],
            "state": state,
        }
    )
    got = lift_use.fresh_encounters(tel, 0.5, window_s=2.0)
    assert got == {"encounters": 2, "detected": 1, "on_motor": 1}
    assert lift_use.fresh_encounters(tel, 2.0)["encounters"] == 0


def test_neighbours_at_lift_count_the_others_within_the_radius():
    ev = pd.DataFrame(
        {
            "t_s": [5.0, 7.0],
            "glider_id": [1, 2],
            "kind": ["state", "state"],
            "to_state": ["first_turn", "exploit"],  # only the first is a lift met
        }
    )
    tel = pd.DataFrame(
        {
            "t_s": [5.0, 5.0, 5.0, 5.0],
            "glider_id": [1, 2, 3, 4],
            "x_m": [0.0, 1000.0, 2000.0, 100.0],
            "y_m": [0.0, 0.0, 0.0, 0.0],
            "airborne": [True, True, True, False],  # glider 4 has landed: not counted
        }
    )
    assert lift_use.neighbours_at_lift(ev, tel, 1500.0) == (1, 2)
    assert lift_use.neighbours_at_lift(ev, tel, 2500.0) == (2, 2)


def _synthetic(climb_a_s, climb_b_s, seeds=3, fleets=(2, 3)):
    """runs and gliders frames of two strategies whose gliders climb the given seconds."""
    runs, gl = [], []
    for s, climb in (("proposed-rho1", climb_a_s), ("non-cooperative", climb_b_s)):
        for n in fleets:
            for k in range(seeds):
                rid = f"{s}_g{n}_seed{k + 1}"
                runs.append({"run_id": rid, "status": "ok"})
                for i in range(n):
                    c = climb(k, i)
                    gl.append({"run_id": rid, "strategy": s, "n_gliders": n, "thermal_climb_s": c})
    return pd.DataFrame(runs), pd.DataFrame(gl)


def test_the_difference_interval_separates_real_differences_from_seed_noise():
    noise = [0.0, 240.0, 120.0]  # per seed, shared by both strategies' gliders in that seed
    runs, gl = _synthetic(lambda k, i: 600.0 + noise[k], lambda k, i: 300.0 + noise[k])
    d, lo, hi = cvp.difference_ci(runs, gl, "proposed-rho1", "non-cooperative")
    assert d == pytest.approx(5.0) and 0.0 < lo <= d <= hi  # 5 min more: outside the noise
    runs, gl = _synthetic(lambda k, i: 300.0 + noise[k], lambda k, i: 300.0 + noise[2 - k])
    d, lo, hi = cvp.difference_ci(runs, gl, "proposed-rho1", "non-cooperative")
    assert d == pytest.approx(0.0) and lo < 0.0 < hi  # the same climb: the interval spans 0
    assert cvp.difference_ci(runs, gl, "proposed-rho1", "non-cooperative", seed=0) == (d, lo, hi)


def test_a_mapped_lift_not_found_is_told_apart_by_the_truth():
    """At the arrival: a thermal still alive there (its life left), one that died nearby
    shortly before, or none near."""
    world = pd.DataFrame(
        {
            "id": [1, 2, 3],
            "kind": ["thermal", "thermal", "target"],
            "x_m": [0.0, 1000.0, 2000.0],
            "y_m": [0.0, 0.0, 0.0],
            "radius_m": [60.0, 80.0, 0.0],
            "strength_mps": [2.0, 2.0, 0.0],
            "birth_s": [0.0, 0.0, 0.0],
            "life_s": [500.0, 300.0, 9000.0],
        }
    )
    assert lift_use.thermal_at_arrival(world, 400.0, 120.0, 0.0) == ("alive there", 100.0)
    assert lift_use.thermal_at_arrival(world, 400.0, 170.0, 0.0)[0] == "none near"  # 110 m > 60+100
    assert lift_use.thermal_at_arrival(world, 600.0, 1200.0, 0.0)[0] == "died first"
    assert lift_use.thermal_at_arrival(world, 1300.0, 1200.0, 0.0)[0] == "none near"  # 1000 s ago
    assert lift_use.thermal_at_arrival(world, 400.0, 2000.0, 0.0)[0] == "none near"  # a target


def test_lift_use_finds_the_telemetry_row_at_any_telemetry_rate():
    from skysurf.experiments.lift_use import _frame_time

    assert _frame_time(12.7, 1.0) == 12.0 == float(int(12.7))
    assert _frame_time(12.7, 0.5) == 12.5
    assert _frame_time(12.5, 0.5) == 12.5
    assert _frame_time(0.3, 0.2) == 0.2
