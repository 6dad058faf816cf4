"""The recurrence log: sightings make sites and releases, a period is estimated from the
gaps, and a recurring site is due around its next expected release."""

from __future__ import annotations

import pytest

from skysurf.maps.recurrence import RecurrenceLog, RecurrenceRules

pytestmark = pytest.mark.unit


def test_sightings_of_one_thermal_are_one_release_and_a_later_thermal_is_another():
    log = RecurrenceLog()
    log.record(1000.0, 1000.0, 100.0, 1.5, 80.0)
    log.record(1060.0, 1020.0, 250.0, 2.5, 60.0)  # the climb's end: the same thermal
    site = log.sites[0]
    assert len(log.sites) == 1 and site.releases_s == [100.0] and not site.recurring
    assert site.strength_mps == pytest.approx(2.0) and site.radius_m == pytest.approx(70.0)
    assert (site.x_m, site.y_m) == pytest.approx((1030.0, 1010.0))
    log.record(1000.0, 1000.0, 1100.0, 1.0, 70.0)  # 850 s after the last sighting
    assert site.releases_s == [100.0, 1100.0] and site.recurring
    log.record(1400.0, 1000.0, 1100.0, 1.0, 70.0)  # 370 m away: another place
    assert len(log.sites) == 2


def test_a_sighting_soon_after_a_release_is_the_same_thermal():
    rules = RecurrenceRules()
    log = RecurrenceLog(rules)
    log.record(0.0, 0.0, 0.0, 1.0, 50.0)
    # past same_release_gap_s since the last sighting, but within min_period_s of the release
    log.record(0.0, 0.0, rules.min_period_s - 10.0, 1.0, 50.0)
    assert log.sites[0].releases_s == [0.0]


def test_the_period_is_the_gap_and_a_missed_release_counts_as_two_periods():
    log = RecurrenceLog()
    for t in (0.0, 1000.0, 3040.0):  # the release at about 2000 s was not met
        log.record(0.0, 0.0, t, 1.0, 50.0)
    period = log.sites[0].period_s(log.rules.min_period_s)
    assert period == pytest.approx((1000.0 + 2040.0 / 2) / 2)


def test_due_around_the_next_expected_release_only():
    rules = RecurrenceRules(window_s=240.0, lead_frac=0.1)
    log = RecurrenceLog(rules)
    log.record(0.0, 0.0, 0.0, 2.0, 50.0)
    log.record(0.0, 0.0, 1000.0, 2.0, 50.0)
    site = log.sites[0]
    assert log.due(site, 1500.0) is None  # mid-cycle
    assert log.due(site, 1899.0) is None  # before the lead
    assert log.due(site, 1900.0) == pytest.approx(340.0)  # 100 s early: the visit lasts 340 s
    assert log.due(site, 2240.0) == pytest.approx(0.0)
    assert log.due(site, 2300.0) is None
    assert log.due(site, 3100.0) == pytest.approx(140.0)  # two cycles on


def test_due_sites_are_judged_at_arrival_within_the_radius():
    log = RecurrenceLog()
    for t in (0.0, 1000.0):
        log.record(2000.0, 0.0, t, 2.0, 50.0)  # 2 km from the glider
        log.record(500.0, 0.0, t, 2.0, 50.0)  # 500 m
    log.record(0.0, 500.0, 0.0, 2.0, 50.0)  # met once: not recurring
    # at 1800 s flying 10 m/s: the near site is reached at 1850 (not yet due), the far one
    # at 2000 s (due)
    due = log.due_sites(0.0, 0.0, 1800.0, 3000.0, 10.0)
    assert [c.site_id for c in due] == [0]
    assert due[0].distance_m == pytest.approx(2000.0)
    assert due[0].window_left_s == pytest.approx(240.0)
    assert log.due_sites(0.0, 0.0, 1800.0, 1500.0, 10.0) == []  # beyond the radius
    due = log.due_sites(0.0, 0.0, 1950.0, 3000.0, 10.0)
    assert [c.site_id for c in due] == [1, 0]  # nearest first


@pytest.mark.parametrize(
    ("key", "value"),
    [("merge_radius_m", 0.0), ("window_s", float("nan")), ("lead_frac", 1.0)],
)
def test_bad_rules_are_refused(key, value):
    with pytest.raises(ValueError, match=key):
        RecurrenceRules(**{key: value})
