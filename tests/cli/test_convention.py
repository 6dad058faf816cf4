"""One CLI convention, through the CLI: ranges, the overwrite rule, deprecations, unknown
names, one-line errors (exit 2). Most cases stop before anything flies, so they call the
`skysurf` entry point in this process (`inproc`, tests/cli/conftest.py); the ones that fly
start the command."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest

from skysurf.cli import options as opt
from skysurf.config.loader import bundled_scenarios_dir
from skysurf.errors import InputError

QUICK = str(bundled_scenarios_dir() / "quick.toml")
BENCH = str(bundled_scenarios_dir() / "bench_paths.toml")
ONE_START = str(bundled_scenarios_dir() / "one_thermal.toml")  # one explicit start: 1 glider


def cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
    )


def one_error_line(r: subprocess.CompletedProcess, *words: str) -> str:
    """The run failed with exit 2 and one line on stderr holding `words`; returns it."""
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


# -- lists and ranges ------------------------------------------------------------------------


def ns(**kw) -> argparse.Namespace:
    return argparse.Namespace(**{"seed": None, "seeds": None, "gliders": None, **kw})


@pytest.mark.parametrize(
    ("text", "expected"),
    [("1-5", (1, 2, 3, 4, 5)), ("3,7", (3, 7)), ("0-1,4", (0, 1, 4)), ("7,3,3", (3, 7))],
)
def test_seed_lists_and_ranges(text, expected, capsys):
    assert opt.seed_list(ns(seeds=text), (1,)) == expected
    assert capsys.readouterr().err == ""  # no deprecation for the new syntax


def test_one_seed_and_the_default():
    assert opt.seed_list(ns(seed=4), (1,)) == (4,)
    assert opt.seed_list(ns(), (1,)) == (1,)
    with pytest.raises(InputError, match="not both"):
        opt.seed_list(ns(seed=4, seeds="1-2"), (1,))


def test_fleet_sizes_take_the_same_syntax():
    assert opt.fleet_sizes(ns(gliders="2-4,6"), "2-6") == (2, 3, 4, 6)
    assert opt.fleet_sizes(ns(), "2-6") == (2, 3, 4, 5, 6)
    assert opt.one_fleet_size(ns(gliders="3")) == 3
    with pytest.raises(InputError, match=r"--gliders.*one fleet size"):
        opt.one_fleet_size(ns(gliders="2,4"))


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (("campaign", QUICK, "--seeds", "1-x"), "--seeds"),
        (("campaign", QUICK, "--seeds", "5-2"), "--seeds"),
        (("campaign", QUICK, "--seeds", "1,,2"), "--seeds"),
        (("campaign", QUICK, "--gliders", "2-a"), "--gliders"),
        (("campaign", QUICK, "--gliders", "0-2"), "--gliders"),
        (("run", QUICK, "--gliders", "2-4"), "--gliders"),
        (("run", QUICK, "--seed", "x"), "--seed"),
        (("tune", "--budget", "many"), "--budget"),
    ],
)
def test_bad_syntax_is_one_line_naming_the_option(args, option, tmp_path, inproc):
    one_error_line(inproc(*args, "--out", str(tmp_path / "o")), option)


def test_bare_seeds_keeps_its_meaning_with_a_deprecation_line(tmp_path, inproc):
    """`--seeds 3` still means seeds 1..3 and says so once; the bad fleet size stops the
    campaign before anything flies."""
    out = str(tmp_path / "c")
    r = inproc("campaign", ONE_START, "--seeds", "3", "--gliders", "2", "--out", out)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 2, r.stderr
    assert lines[0].startswith("skysurf: deprecated: --seeds 3 (seeds 1..3)")
    assert "--seeds 1-3" in lines[0] and "--gliders" in lines[1]


# -- unknown names ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "kind", "known"),
    [
        (("run", QUICK, "--strategy", "bogus"), "strategy", "zero-knowledge"),
        (("campaign", QUICK, "--strategies", "oracle,bogus"), "strategy", "zero-knowledge"),
        (("validate", QUICK, "--thermal-model", "bogus"), "thermal model", "gedeon"),
        (("bench-paths", BENCH, "--planners", "HwH,bogus"), "planner", "RRTstar"),
        (("tune", "--method", "bogus"), "tuning method", "dlnt"),
        (("tune", "--channel", "bogus"), "channel", "yaw"),
        (("step-response", "--channel", "bogus"), "channel", "yaw"),
    ],
)
def test_unknown_names_list_the_registered_ones(args, kind, known, inproc):
    line = one_error_line(inproc(*args), f"unknown {kind} 'bogus'", "registered:", known)
    assert "--" in line or "bench_paths.planners" in line  # names the option or the key


def test_the_channels_are_one_list_for_tune_and_step_response():
    from skysurf.autopilot.autopilot import GAINS
    from skysurf.autopilot.channels import CHANNELS, STEP_TESTS, STEPPED
    from skysurf.autopilot.steps import SPECS
    from skysurf.cli import names
    from skysurf.tuning.space import CHANNELS as TUNED

    assert names.channels().names() == CHANNELS == TUNED == (*GAINS, "all")
    assert set(STEPPED) == set(SPECS) and set(STEP_TESTS) == set(CHANNELS)


# -- the overwrite rule ----------------------------------------------------------------------


@pytest.fixture
def full(tmp_path):
    d = tmp_path / "full"
    d.mkdir()
    (d / "keep.txt").write_text("mine")
    return d


@pytest.mark.parametrize(
    "args",
    [
        ("run", QUICK),
        ("campaign", QUICK, "--gliders", "1", "--strategies", "oracle"),
        ("tune", "--budget", "1"),
        ("bench-paths", BENCH),
    ],
)
def test_an_output_that_is_not_empty_is_refused_without_force(args, full, inproc):
    one_error_line(inproc(*args, "--out", str(full)), str(full), "--out", "--force")
    assert (full / "keep.txt").read_text() == "mine"


def test_report_and_replay_refuse_to_overwrite(full, inproc):
    (full / "summary.json").write_text("{}")
    (full / "replay.acmi").write_text("old")
    (full / "report").mkdir()
    (full / "report" / "report.md").write_text("old")
    one_error_line(inproc("replay", str(full)), "replay.acmi", "--force")
    one_error_line(inproc("report", str(full)), "report", "--force")
    assert (full / "replay.acmi").read_text() == "old"


def test_force_never_removes_the_working_folder(tmp_path, inproc):
    (tmp_path / "x").write_text("")
    r = inproc("run", QUICK, "--duration-h", "0.001", "--out", ".", "--force", cwd=tmp_path)
    one_error_line(r, "working folder")
    assert (tmp_path / "x").exists()


def test_campaign_force_and_resume_exclude_each_other(full, inproc):
    one_error_line(inproc("campaign", QUICK, "--out", str(full), "--force", "--resume"), "--force")


# -- flights (short) -------------------------------------------------------------------------


@pytest.mark.flight
def test_run_force_replaces_the_folder_and_json_prints_the_summary(full):
    r = cli("run", QUICK, "--duration-h", "0.01", "--out", str(full), "--force", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["run_dir"] == str(full) and doc["summary"]["status"]
    assert not (full / "keep.txt").exists() and (full / "summary.json").is_file()


@pytest.mark.flight
def test_demo_duration_convention_and_its_old_spelling():
    new = cli("demo", "--duration-h", str(20 / 3600), "--json")
    old = cli("demo", "--duration-s", "20", "--json")
    assert new.returncode == old.returncode == 0, old.stderr
    assert new.stderr == ""
    assert old.stderr.strip() == "skysurf: deprecated: --duration-s S; use --duration-h H"
    assert json.loads(new.stdout) == json.loads(old.stdout)
    assert json.loads(new.stdout)[-1]["t_s"] == pytest.approx(20.0)


@pytest.mark.flight
def test_step_response_takes_every_channel_tune_takes(tmp_path):
    """yaw has no setpoint of its own: its gains show in the roll and heading steps."""
    r = cli("step-response", "--channel", "yaw", "--json")
    assert r.returncode == 0, r.stderr
    assert [d["channel"] for d in json.loads(r.stdout)] == ["roll", "heading"]


@pytest.mark.campaign
def test_campaign_takes_aircraft_like_run(airframe_copy, tmp_path):
    folder = airframe_copy("mycopy2400")
    out = tmp_path / "camp"
    args = ["campaign", QUICK, "--gliders", "1", "--strategies", "non-cooperative", "--seed", "2"]
    r = cli(*args, "--duration-h", "0.01", "--aircraft", str(folder), "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["runs"] == 1 and not doc["failed"]
    flown = (out / "runs" / "s-non-cooperative_g1_seed2" / "scenario.toml").read_text()
    assert str(folder) in flown
    assert json.loads((out / "campaign.json").read_text())["aircraft"] == str(folder)
    bad = cli(*args, "--aircraft", str(tmp_path / "none"), "--out", str(tmp_path / "c2"))
    one_error_line(bad, "--aircraft")
