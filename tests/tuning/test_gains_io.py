"""The gains file: written atomically, read back, bad content named by file and key."""

from __future__ import annotations

import pytest

from skysurf.errors import InputError
from skysurf.tuning.gains_io import load_gains, write_gains


def test_round_trip(tmp_path):
    gains = {"ap/roll-kp": 6.5, "ap/roll-ki": 1.75}
    p = write_gains(tmp_path / "gains.toml", gains, {"method": "dlnt", "seed": 1})
    assert load_gains(p) == gains
    assert not list(tmp_path.glob(".*tmp"))


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ('[autopilot.gains]\n"ap/roll-kq" = 1.0\n', "autopilot.gains.ap/roll-kq"),
        ('[autopilot.gains]\n"ap/roll-kp" = "fast"\n', "autopilot.gains.ap/roll-kp"),
        ('[autopilot.gains]\n"ap/roll-kp" = -1.0\n', "autopilot.gains.ap/roll-kp"),
        ('[autopilot.gainz]\n"ap/roll-kp" = 1.0\n', "autopilot.gainz"),
        ("[extras]\nx = 1\n", "extras"),
    ],
)
def test_bad_files_name_the_key(tmp_path, text, key):
    p = tmp_path / "g.toml"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        load_gains(p)
    assert err.value.key == key and str(p) in str(err.value)


def test_missing_and_malformed(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_gains(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[autopilot.gains\n")
    with pytest.raises(InputError, match="malformed TOML"):
        load_gains(bad)
