"""Bad airframe.toml and gains files, fuzzed (issue 19, item 6): the bundled airframe's
airframe.toml, and a gains file as `skysurf tune` writes it, damaged the same ways as the
scenarios. Each is read into valid metadata or gains, or refused with one line naming the file
(and the key, for a damaged key). Both are read before JSBSim starts, so `skysurf validate`
checks them: through its entry point it exits 0, or 2 with one line, and raises nothing.

Budget: 150 examples per file through the reader, 20 each through the CLI's entry point in
this process (a process per example cost ~0.6 s of start-up; a real process for a bad
scenario is tests/cli/test_scenario_errors.py's); fixed seeds (derandomize).
"""

from __future__ import annotations

import shutil
import subprocess

from hypothesis import given
from hypothesis import strategies as st

from skysurf.config.loader import bundled_scenarios_dir
from skysurf.errors import InputError
from skysurf.fdm.airframe import bundled_aircraft_dir, load_metadata
from skysurf.tuning.gains_io import gains_toml, load_gains
from tests.conftest import cli_in_process
from tests.fuzz.conftest import TALLY
from tests.fuzz.mutations import damage, fuzz_settings, mutated_doc, toml_dump, within
from tests.fuzz.test_fuzz_scenarios import assert_clean

AIRFRAME = bundled_aircraft_dir() / "phoenix2400"
GAINS_TEXT = gains_toml(
    {"ap/roll-kp": 6.4, "ap/roll-ki": 1.8, "ap/heading-kp": 0.61, "ap/pitch-kp": 2.0},
    {"method": "dlnt", "budget": 40, "seed": 1},
)
QUICK = bundled_scenarios_dir() / "quick.toml"


def _damaged_text(draw, text: str) -> tuple[str, bytes]:
    import tomllib

    kind, new = draw(mutated_doc(tomllib.loads(text)))
    return kind, damage(draw, kind, new, text, toml_dump)


def _airframe_copy(tmp, draw) -> tuple[str, object]:
    folder = tmp / "phoenix2400"
    if not folder.exists():
        shutil.copytree(AIRFRAME, folder)
    kind, raw = _damaged_text(draw, (AIRFRAME / "airframe.toml").read_text(encoding="utf-8"))
    (folder / "airframe.toml").write_bytes(raw)
    return kind, folder


def _cli_validate(args: list[str]) -> subprocess.CompletedProcess:
    with within(30):
        r = cli_in_process("validate", *args)
    assert r.returncode in (0, 2), r.stderr
    return r


def _tally_cli(r, target: str, kind: str, path) -> None:
    if r.returncode == 2:
        line = r.stderr.strip()
        assert r.stdout == "" and line.startswith("skysurf: error: ")
        assert_clean(line.removeprefix("skysurf: error: "), path, kind, "named")
        TALLY.add(target, kind, "clean")
    else:
        assert ": ok (" in r.stdout, r.stdout
        TALLY.add(target, kind, "valid")


@fuzz_settings(150)
@given(data=st.data())
def test_a_damaged_airframe_toml_reads_or_gives_one_clean_line(data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-airframe"
    tmp.mkdir(exist_ok=True)
    kind, folder = _airframe_copy(tmp, data.draw)
    path = folder / "airframe.toml"
    try:
        with within(10):
            load_metadata(path)
    except InputError as exc:
        assert_clean(str(exc), path, kind, exc.key)
        TALLY.add("airframe", kind, "clean")
    else:
        TALLY.add("airframe", kind, "valid")


@fuzz_settings(20)
@given(data=st.data())
def test_a_damaged_airframe_toml_through_the_cli_exits_0_or_2(data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-airframe-cli"
    tmp.mkdir(exist_ok=True)
    kind, folder = _airframe_copy(tmp, data.draw)
    r = _cli_validate([str(QUICK), "--aircraft", str(folder)])
    _tally_cli(r, "airframe-cli", kind, folder / "airframe.toml")


def _gains_scenario(tmp, draw) -> tuple[str, object, object]:
    kind, raw = _damaged_text(draw, GAINS_TEXT)
    gains = tmp / "gains.toml"
    gains.write_bytes(raw)
    scenario = tmp / "tuned.toml"
    if not scenario.exists():
        text = QUICK.read_text(encoding="utf-8") + '\n[aircraft]\ngains_file = "gains.toml"\n'
        scenario.write_text(text, encoding="utf-8")
    return kind, gains, scenario


@fuzz_settings(150)
@given(data=st.data())
def test_a_damaged_gains_file_reads_or_gives_one_clean_line(data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-gains"
    tmp.mkdir(exist_ok=True)
    kind, path, _ = _gains_scenario(tmp, data.draw)
    try:
        with within(10):
            load_gains(path)
    except InputError as exc:
        assert_clean(str(exc), path, kind, exc.key)
        TALLY.add("gains", kind, "clean")
    else:
        TALLY.add("gains", kind, "valid")


@fuzz_settings(20)
@given(data=st.data())
def test_a_damaged_gains_file_given_to_a_scenario_through_the_cli_exits_0_or_2(
    data, tmp_path_factory
):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-gains-cli"
    tmp.mkdir(exist_ok=True)
    kind, gains, scenario = _gains_scenario(tmp, data.draw)
    r = _cli_validate([str(scenario)])
    _tally_cli(r, "gains-cli", kind, gains)
