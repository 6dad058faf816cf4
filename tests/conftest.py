"""Shared fixtures, and the test tiers.

Every test is in exactly one tier (markers registered in pyproject.toml):

- ``unit``: no JSBSim, the fast tier (``pytest -m unit``, about 50 s on two cores);
- ``flight``: closed-loop JSBSim (a mission, an autopilot episode, a ``skysurf`` command that
  flies), seconds to a minute each;
- ``campaign``: several runs (campaigns, benchmarks over seeds).

An explicit ``@pytest.mark.flight`` (or campaign, or unit) on a test or module wins;
otherwise the tables below place it by path and name, and what is left is ``unit``. The
tier is checked, not trusted: a ``unit`` test that builds a JSBSim FDM in this process fails
with a message saying to mark it ``flight`` (a test that starts a flying ``skysurf`` command
in a subprocess is placed by the tables). ``pytest -q`` runs every tier.

A test marked ``long`` as well (a whole bundled scenario flown to its end, many CPU-minutes)
is skipped unless pytest is given ``--long``: CI does not run it, anyone can
(``python -m pytest -q --long tests/sim/test_faults_scenario.py``).
"""

from __future__ import annotations

import fnmatch
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
AIRCRAFT = REPO / "aircraft" / "phoenix2400"

TIERS = ("unit", "flight", "campaign")

# Where a test's tier comes from when it carries no tier marker, first match wins:
# - a fixture that flies, by the module that defines it (the module's tests that use it);
# - a pattern over node ids (parameters stripped) for tests that fly in their own body;
# - else ``unit``. Measured with `pytest --durations=0`.
CAMPAIGN_FIXTURES = {
    "tests/experiments/test_campaign.py": {"campaign"},
    "tests/experiments/test_campaign_vs_paper.py": {"campaign"},
}
FLIGHT_FIXTURES = {
    "tests/analysis/test_replay.py": {"sample_sources"},
    "tests/analysis/test_report.py": {"pristine"},
    "tests/autopilot/test_polar.py": {"polar"},
    "tests/tuning/test_dlnt.py": {"twice"},
}
CAMPAIGN = (
    "tests/experiments/test_campaign.py::test_a_failing_run*",
    "tests/experiments/test_campaign.py::test_a_killed_campaign*",
    "tests/experiments/test_oracle_bound.py::*",
    "tests/cli/test_cli_commands.py::test_campaign_and_resume",
    "tests/cli/test_convention.py::test_campaign_takes_aircraft_like_run",
    "tests/bench/test_bench_paths.py::test_tiny_benchmark_through_the_cli",
    "tests/plugins/test_plugins.py::test_*_flies",
)
FLIGHT = (
    "tests/autopilot/test_climbs.py::*",
    "tests/autopilot/test_steps.py::*",
    "tests/autopilot/test_polar.py::test_deep_stall*",
    "tests/fdm/test_flight.py::*",
    "tests/fdm/test_airframe.py::test_loads_from*",
    "tests/fdm/test_airframe.py::test_motor_voltage*",
    "tests/sim/*",
    "tests/tuning/test_baselines.py::*",
    "tests/tuning/test_periodic.py::*",
    "tests/tuning/test_problem.py::*",
    "tests/tuning/test_cli_tune.py::test_tune_writes_its_folder",
    "tests/tuning/test_dlnt.py::test_same_seed_same_result*",
    "tests/tuning/test_methods.py::test_every_registered_method_conforms_and_tunes",
    "tests/tuning/test_methods.py::test_a_registered_method_tunes*",
    "tests/cli/test_cli_commands.py::test_run_report_replay",
    "tests/cli/test_cli_errors.py::test_run_prints*",
    "tests/cli/test_cli_errors.py::test_demo*",
    "tests/cli/test_cli_errors.py::test_renamed_airframe*",
    "tests/cli/test_cli_errors.py::test_heavier_copy*",
    "tests/cli/test_installed_run.py::*",
)


def tier_of(item: pytest.Item) -> str:
    """The tier of a test: its explicit marker, else a flying fixture it uses, else the first
    table pattern it matches, else unit."""
    explicit = {m.name for m in item.iter_markers() if m.name in TIERS}
    if len(explicit) > 1:
        raise pytest.UsageError(f"{item.nodeid}: in more than one tier {sorted(explicit)}")
    if explicit:
        return explicit.pop()
    node = item.nodeid.split("[", 1)[0]
    module = node.split("::", 1)[0]
    used = set(getattr(item, "fixturenames", ()))
    for tier, flying in (("campaign", CAMPAIGN_FIXTURES), ("flight", FLIGHT_FIXTURES)):
        if used & flying.get(module, set()):
            return tier
    for tier, patterns in (("campaign", CAMPAIGN), ("flight", FLIGHT)):
        if any(fnmatch.fnmatchcase(node, p) for p in patterns):
            return tier
    return "unit"


def _shares_a_module_fixture(item) -> bool:
    """Whether the test uses a module-scoped fixture of its own module (a flight or a
    report that its neighbours reuse)."""
    info = getattr(item, "_fixtureinfo", None)
    defs = info.name2fixturedefs.values() if info is not None else ()
    return any(d[-1].scope == "module" for d in defs if d)


def pytest_collection_modifyitems(config, items):
    # under xdist (--dist loadgroup), the tests of a module that share a module-scoped
    # fixture run on one worker, so that the fixture (a mission, a campaign, a rendered
    # report) is built once, not once per worker
    grouped = config.pluginmanager.hasplugin("xdist")
    skip_long = pytest.mark.skip(reason="a long flight: run it with --long")
    for item in items:
        if item.get_closest_marker("long") and not config.getoption("--long"):
            item.add_marker(skip_long)
        tier = tier_of(item)
        item.stash[_TIER] = tier
        if not item.get_closest_marker(tier):
            item.add_marker(tier)
        if grouped and _shares_a_module_fixture(item):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::", 1)[0]))


# ---- the check that a unit test flies nothing -----------------------------------------------

_TIER = pytest.StashKey[str]()
_START = pytest.StashKey[tuple]()
_FDMS = [0]  # JSBSim FDMs built in this process so far
_SLOW_UNIT_S = 1.0  # CPU seconds (this process and its subprocesses), whatever the load
_slow_units: list[tuple[float, str]] = []


def _cpu_s() -> float:
    """CPU time so far of this process and of the subprocesses it waited for."""
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + kids.ru_utime + kids.ru_stime


def _count_fdms() -> None:
    """Wrap jsbsim.FGFDMExec (only skysurf/fdm builds one) to count the FDMs built."""
    import jsbsim

    real = jsbsim.FGFDMExec

    def counted(*args, **kwargs):
        _FDMS[0] += 1
        return real(*args, **kwargs)

    jsbsim.FGFDMExec = counted


_cpu_by_test: dict[str, float] = {}  # --cpu-top: CPU seconds of setup + call, by test


def pytest_addoption(parser):
    parser.addoption(
        "--cpu-top",
        type=int,
        default=0,
        metavar="N",
        help="list the N tests that used the most CPU (setup and call, subprocesses and"
        " campaign workers included): the CI budget, whatever the machine's load",
    )
    parser.addoption(
        "--long",
        action="store_true",
        help="also run the tests marked long (a bundled scenario flown to its end, many"
        " CPU-minutes; CI skips them)",
    )


def pytest_configure(config):
    _count_fdms()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_setup(item):
    fdms0, t0 = _FDMS[0], _cpu_s()
    try:
        return (yield)
    finally:
        item.user_properties.append(("cpu_setup_s", _cpu_s() - t0))
        item.stash[_START] = (fdms0, t0)  # what the fixtures build and use counts too


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    t_call = _cpu_s()
    try:
        result = yield
    finally:
        item.user_properties.append(("cpu_call_s", _cpu_s() - t_call))
    if item.stash.get(_TIER, "unit") != "unit":
        return result
    fdms0, t0 = item.stash[_START]
    built = _FDMS[0] - fdms0
    if built:
        pytest.fail(
            f"a unit test built {built} JSBSim FDM(s): mark it @pytest.mark.flight (or"
            " campaign for several runs), or add it to FLIGHT in tests/conftest.py",
            pytrace=False,
        )
    cpu_s = _cpu_s() - t0
    if cpu_s > _SLOW_UNIT_S:
        _slow_units.append((cpu_s, item.nodeid))
    return result


def pytest_runtest_logreport(report):
    """Collect the CPU of each test (reports reach the controller under xdist too)."""
    if report.when == "call":
        props = dict(report.user_properties)
        _cpu_by_test[report.nodeid] = props.get("cpu_setup_s", 0.0) + props.get("cpu_call_s", 0.0)


def pytest_terminal_summary(terminalreporter, config):
    top = config.getoption("--cpu-top")
    if top and _cpu_by_test:
        total = sum(_cpu_by_test.values())
        terminalreporter.section(f"the {top} tests that used the most CPU (of {total:.0f} s)")
        for node, cpu_s in sorted(_cpu_by_test.items(), key=lambda kv: -kv[1])[:top]:
            terminalreporter.write_line(f"{cpu_s:7.1f} s  {node}")
    if _slow_units:
        terminalreporter.section(f"unit tests using more than {_SLOW_UNIT_S:g} s of CPU")
        for cpu_s, node in sorted(_slow_units, reverse=True):
            terminalreporter.write_line(f"{cpu_s:6.1f} s  {node}")


# ---- fixtures -------------------------------------------------------------------------------


@pytest.fixture(autouse=True)
def _console_reset():
    """`skysurf.cli.main` run in the test process diverts native stdout and keeps the real
    one as the console for the rest of the process, as a command should. pytest's capture
    puts stdout and fd 1 back between tests, but the console would stay the first test's
    capture file: forget it after the test, so that later tests capture what they print."""
    yield
    quiet = sys.modules.get("skysurf.fdm.quiet")
    if quiet is not None and quiet._console is not None:
        quiet._console.close()
        quiet._console = None


@pytest.fixture(scope="session", autouse=True)
def polar_cache_dir(tmp_path_factory):
    """One polar cache for the whole session (xdist workers share it), never the user's:
    every mission and subprocess of the session flies each polar once."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent  # the session's folder, above each worker's
    folder = base / "skysurf-cache"
    old = os.environ.get("SKYSURF_CACHE_DIR")
    os.environ["SKYSURF_CACHE_DIR"] = str(folder)
    yield folder
    if old is None:
        os.environ.pop("SKYSURF_CACHE_DIR", None)
    else:
        os.environ["SKYSURF_CACHE_DIR"] = old


@pytest.fixture
def airframe_copy(tmp_path):
    """Copy the bundled airframe into tmp_path under a new name (files renamed to match)."""

    def make(name: str = "phoenix2400", edit=None) -> Path:
        dst = tmp_path / "aircraft" / name
        shutil.copytree(AIRCRAFT, dst)
        if name != "phoenix2400":
            (dst / "phoenix2400.xml").rename(dst / f"{name}.xml")
        if edit is not None:
            edit(dst)
        return dst

    return make


def cli_in_process(*args: str) -> subprocess.CompletedProcess:
    """`skysurf ARGS` through `skysurf.cli.main` in this process, answered like a finished
    subprocess. Native stdout is left alone (no fd is diverted, whatever an earlier test did)
    and no signal handler is installed; an exception other than the exit codes escapes, so a
    traceback fails the test where a real process would print it. One real process per command
    is kept elsewhere (tests/cli) for what only a process shows."""
    import contextlib
    import io
    from unittest import mock

    import skysurf.cli
    import skysurf.fdm.quiet

    out, err = io.StringIO(), io.StringIO()
    with (
        mock.patch.object(skysurf.cli, "divert_native_stdout", lambda: None),
        mock.patch.object(skysurf.cli.signal, "signal", lambda *a: None),
        mock.patch.object(skysurf.fdm.quiet, "_console", None),
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
    ):
        try:
            code = skysurf.cli.main(list(args))
        except SystemExit as exc:  # argparse
            code = exc.code
    return subprocess.CompletedProcess(list(args), code, out.getvalue(), err.getvalue())


@pytest.fixture
def inproc(monkeypatch):
    """cli_in_process, optionally in another working directory (restored after the test)."""

    def run(*args: str, cwd=None) -> subprocess.CompletedProcess:
        if cwd is not None:
            monkeypatch.chdir(cwd)
        return cli_in_process(*args)

    return run
