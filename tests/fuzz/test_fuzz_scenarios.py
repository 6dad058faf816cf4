"""Bad scenario files, fuzzed (issue 19, item 6): every bundled scenario, damaged (keys removed,
renamed, retyped, out of range, nested wrongly, huge numbers, NaN and inf, non-UTF-8 bytes,
truncation), either loads into a valid scenario or is refused with one line naming the file
and, for a damaged key, the key. Never another exception.

Budget: 60 examples per bundled scenario through the loader (load_scenario, then what
`skysurf run` derives from a scenario before JSBSim starts), and 30 through the entry point of
`skysurf validate` in this process (exit 0, or exit 2 with one line on stderr, and no
exception; a process per example cost ~0.6 s of start-up, and a real process for a bad
scenario is tests/cli/test_scenario_errors.py's). Seeds are fixed (derandomize), so CI replays
the same inputs.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skysurf.config.loader import (
    bundled_scenarios_dir,
    dump_scenario,
    load_scenario,
    parse_scenario,
    resolve_aircraft_folder,
    resolve_gains_file,
)
from skysurf.config.scenario import (
    glider_starts,
    thermal_field_options,
    thermal_spawn_config,
)
from skysurf.errors import InputError
from tests.conftest import cli_in_process
from tests.fuzz.conftest import TALLY
from tests.fuzz.mutations import (
    damage,
    fuzz_settings,
    load_toml,
    mutated_doc,
    toml_dump,
    within,
)

BUNDLED = sorted(bundled_scenarios_dir().glob("*.toml"))
FILE_LEVEL = ("non_utf8", "truncate")  # damage to the file, not to one key


def _damaged(draw, path, tmp):
    text, doc = load_toml(path)
    kind, new = draw(mutated_doc(doc))
    out = tmp / path.name
    out.write_bytes(damage(draw, kind, new, text, toml_dump))
    return kind, out


def assert_clean(message: str, path, kind: str, key: str | None) -> None:
    """One line, naming the file; a damaged key is named too."""
    assert "\n" not in message, message
    assert message.startswith(f"{path}: "), message
    if kind not in FILE_LEVEL and "malformed TOML" not in message:
        assert key, message


def _use(scenario, path) -> None:
    """What a run derives from a scenario before JSBSim: none of it may raise but InputError."""
    again = parse_scenario(__import__("tomllib").loads(dump_scenario(scenario)), path)
    assert again == scenario
    glider_starts(scenario)
    thermal_spawn_config(scenario)
    thermal_field_options(scenario)
    resolve_aircraft_folder(scenario, path)
    resolve_gains_file(scenario, path)


@pytest.mark.parametrize("bundled", BUNDLED, ids=lambda p: p.stem)
@fuzz_settings(60)
@given(data=st.data())
def test_a_damaged_scenario_loads_or_gives_one_clean_line(bundled, data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-scenarios"
    tmp.mkdir(exist_ok=True)
    kind, path = _damaged(data.draw, bundled, tmp)
    try:
        with within(10):
            scenario = load_scenario(path)
            _use(scenario, path)
    except InputError as exc:
        assert_clean(str(exc), path, kind, exc.key)
        TALLY.add("scenario", kind, "clean")
    else:
        TALLY.add("scenario", kind, "valid")


@fuzz_settings(30)
@given(data=st.data())
def test_a_damaged_scenario_through_the_cli_exits_0_or_2_with_one_line(data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-scenarios-cli"
    tmp.mkdir(exist_ok=True)
    bundled = data.draw(st.sampled_from(BUNDLED))
    kind, path = _damaged(data.draw, bundled, tmp)
    with within(30):
        r = cli_in_process("validate", str(path))
    assert r.returncode in (0, 2), r.stderr
    if r.returncode == 2:
        assert r.stdout == ""
        line = r.stderr.strip()
        assert line.startswith("skysurf: error: ")
        assert_clean(line.removeprefix("skysurf: error: "), path, kind, "named")
        TALLY.add("scenario-cli", kind, "clean")
    else:
        assert r.stdout.startswith(f"{path}: ok"), r.stdout
        TALLY.add("scenario-cli", kind, "valid")
