"""The airframe folder loads on its own and carries everything skysurf needs."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from skysurf.errors import AirframeError
from skysurf.fdm.airframe import resolve_airframe
from skysurf.fdm.catalogue import CATALOGUE
from skysurf.fdm.glider import Glider
from tests.conftest import AIRCRAFT


def test_loads_from_its_folder_and_every_catalogue_property_exists():
    g = Glider(AIRCRAFT)
    pm = g.jsbsim.get_property_manager()
    missing = [p.path for p in CATALOGUE if not pm.hasNode(p.path)]
    assert missing == []
    # the folder carries its own engine and systems: nothing comes from JSBSim's bundled data
    assert g.jsbsim.get_engine_path().endswith("Engines")
    assert g.get("battery_capacity_wh") == pytest.approx(50.0)


def test_motor_voltage_matches_battery_voltage():
    """The battery system's pack voltage must equal the motor's maxvolts (one physical value)."""
    motor = ET.parse(AIRCRAFT / "Engines" / "phoenix2400_motor.xml").getroot()
    maxvolts = float(motor.find("maxvolts").text)
    af = resolve_airframe(AIRCRAFT)
    assert af.metadata.battery.volts == pytest.approx(maxvolts)
    battery = ET.parse(AIRCRAFT / "Systems" / "battery.xml").getroot()
    declared = {p.text.strip(): float(p.get("value")) for p in battery.findall("property")}
    assert declared["electrical/battery/volts"] == pytest.approx(maxvolts)


def test_every_estimate_is_labelled():
    text = (AIRCRAFT / "phoenix2400.xml").read_text()
    assert text.count("[est]") >= 20
    assert "[spec]" in text


@pytest.mark.parametrize(
    ("content", "key"),
    [
        ("[battery]\ncapacity_wh = -5\n", "battery.capacity_wh"),
        ("[battery]\ncapacity = 5\n", "battery.capacity"),
        ('[limits]\nbank_max_deg = "steep"\n', "limits.bank_max_deg"),
        ("[battery]\ncapacity_wh = 40.0\n", "guidance"),
        ("[guidance]\ncircling_bank_deg = 30.0\n", "guidance.climb_airspeed_mps"),
        (
            "[guidance]\ncircling_bank_deg = 50\nclimb_airspeed_mps = 11\n",
            "guidance.circling_bank_deg",
        ),
        (
            "[guidance]\ncircling_bank_deg = 30\nclimb_airspeed_mps = 5\n",
            "guidance.climb_airspeed_mps",
        ),
    ],
)
def test_bad_metadata_names_file_and_key(airframe_copy, content, key):
    folder = airframe_copy(edit=lambda d: (d / "airframe.toml").write_text(content))
    with pytest.raises(AirframeError) as err:
        resolve_airframe(folder)
    assert err.value.key == key
    assert str(err.value).startswith(str(folder / "airframe.toml"))


def test_an_airframe_folder_without_its_toml_is_refused(airframe_copy):
    folder = airframe_copy(edit=lambda d: (d / "airframe.toml").unlink())
    with pytest.raises(AirframeError, match=r"airframe\.toml: not found"):
        resolve_airframe(folder)


def test_guidance_numbers_come_from_the_airframe():
    meta = resolve_airframe(AIRCRAFT).metadata
    assert (meta.guidance.circling_bank_deg, meta.guidance.climb_airspeed_mps) == (30.0, 11.0)
    # the value the mission used to write as airspeed_min + 3.5, bit for bit
    assert meta.guidance.climb_airspeed_mps == meta.limits.airspeed_min_mps + 3.5
