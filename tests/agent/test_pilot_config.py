"""The pilot's configuration comes from the scenario: every [soaring] key it reads is honoured."""

from skysurf.agent.config import PilotConfig
from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.cooperation.strategies import STRATEGIES
from skysurf.fdm.airframe import bundled_aircraft_dir, load_metadata


def _config(**soaring):
    sc = load_scenario(bundled_scenarios_dir() / "quick.toml")
    if soaring:
        data = sc.model_dump()
        data["soaring"].update(soaring)
        sc = parse_scenario(data)
    meta = load_metadata(bundled_aircraft_dir() / "phoenix2400" / "airframe.toml")
    return PilotConfig.from_scenario(
        sc, meta, strategy=STRATEGIES["non-cooperative"], guidance_hz=10
    )


def test_target_monitoring_times_come_from_the_scenario():
    default = _config()
    assert (default.tau_t_s, default.delta_t_s) == (30.0, 10.0)
    cfg = _config(tau_t_s=45.0, delta_t_s=4.0)
    assert (cfg.tau_t_s, cfg.delta_t_s) == (45.0, 4.0)
