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
    ],
)
def test_bad_metadata_names_file_and_key(airframe_copy, content, key):
    folder = airframe_copy(edit=lambda d: (d / "airframe.toml").write_text(content))
    with pytest.raises(AirframeError) as err:
        resolve_airframe(folder)
    assert err.value.key == key
    assert str(err.value).startswith(str(folder / "airframe.toml"))
