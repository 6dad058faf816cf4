"""What a pilot is told before the mission: its thresholds, strategy and airframe numbers."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from shapely.geometry import Polygon

from skysurf.agent.rules import Thresholds
from skysurf.agent.traffic import StackingRules
from skysurf.cooperation.strategies import STRATEGIES, Strategy
from skysurf.planning.coverage import SweepRule
from skysurf.planning.hwh import HwHConfig, ZoneMap
from skysurf.sensors.thermal_ekf import EkfConfig

if TYPE_CHECKING:  # types only: the brain never loads the schema or the FDM
    from skysurf.config.scenario import Scenario
    from skysurf.fdm.airframe import AirframeMetadata


@dataclass(frozen=True)
class PilotConfig:
    """Everything the pilot is told before the mission (SI)."""

    thresholds: Thresholds = field(default_factory=Thresholds)
    guidance_hz: int = 10
    # what the glider keeps, shares, heads for and how fast it searches
    strategy: Strategy = field(default_factory=lambda: STRATEGIES["non-cooperative"])
    circle_bank_rad: float = math.radians(30.0)
    climb_airspeed_mps: float = 11.0
    macready_mps: float = 0.5
    c_max_s: float = 600.0
    lift_threshold_mps: float = 0.3
    lift_window_s: float = 2.0
    camera_fov_deg: float = 60.0
    sweep_rule: SweepRule = "min_width"  # Alg. 2's sweep edge (planning.sweep_edge_angle)
    q_u_m: float = 1000.0
    grid_cell_m: float = 200.0
    thermal_radius_guess_m: float = 75.0
    # a searching orbit circles the mapped centre at this fraction of the lift's radius (inside
    # the core, where the updraft is; never tighter than a turn at the circling bank)
    searching_radius_frac: float = 0.5
    # lift met in a searching orbit while a glider passes in the stacking band holds the first
    # turn back (the passing rule): the orbit's turn starts again, up to this many times
    searching_holds_max: int = 2
    roi_margin_m: float = 0.0
    roi_safe_margin_m: float = 200.0
    waypoint_inset_m: float = 60.0  # waypoints lie this far inside the RoI (turns stay in)
    explore_points: int = 6
    tau_t_s: float = 30.0  # a target is monitored for tau_t after its first detection
    delta_t_s: float = 10.0  # and its map entry is refreshed at most every delta_t
    stacking: StackingRules = field(default_factory=StackingRules)  # R_safe in thermals
    no_fly: tuple[Polygon, ...] = ()  # known no-fly zones (published airspace)
    zone_margin_m: float = 60.0  # waypoints and circles keep this far from a zone (2 R_safe)
    hwh: HwHConfig | None = None  # the HwH planner between waypoints (None: fly straight)
    zone_map: ZoneMap | None = None  # the same zones for HwH's queries
    fleet_size: int = 1  # gliders at the start (a formation's lanes)
    airspeed_min_mps: float = 0.0  # the airframe's lowest commanded airspeed
    status_period_s: float = 30.0  # a glider climbing reports its thermal this often
    # lift sensing: "paper" (the detector and centring law of the paper) or "ekf" (a filtered
    # netto trigger, and the thermal EKF for centring, go / no-go and what is shared)
    sensing: str = "paper"
    ekf_trigger_mps: float = 0.5
    ekf_trigger_tau_s: float = 3.0
    ekf: EkfConfig = field(default_factory=EkfConfig)

    @classmethod
    def from_scenario(
        cls,
        sc: Scenario,
        airframe: AirframeMetadata,
        *,
        strategy: Strategy,
        guidance_hz: int,
        hwh: HwHConfig | None = None,
        zone_map: ZoneMap | None = None,
    ) -> PilotConfig:
        """A pilot's configuration from its scenario ([soaring], [gliders], [aircraft],
        [[no_fly]]) and its airframe's metadata; the scenario's defaults are the only ones."""
        so = sc.soaring
        return cls(
            thresholds=Thresholds.from_section(so),
            guidance_hz=guidance_hz,
            strategy=strategy,
            c_max_s=so.c_max_s,
            lift_threshold_mps=so.lift_threshold_mps,
            lift_window_s=so.lift_window_s,
            camera_fov_deg=sc.aircraft.camera_fov_deg or airframe.camera.fov_deg,
            sweep_rule=sc.gliders.sweep_edge,
            q_u_m=so.q_u_m,
            tau_t_s=so.tau_t_s,
            delta_t_s=so.delta_t_s,
            grid_cell_m=so.lift_grid_cell_m,
            climb_airspeed_mps=airframe.guidance.climb_airspeed_mps,
            circle_bank_rad=math.radians(airframe.guidance.circling_bank_deg),
            stacking=StackingRules(r_safe_m=so.r_safe_m),
            no_fly=tuple(z.polygon for z in sc.no_fly),
            hwh=hwh,
            zone_map=zone_map,
            fleet_size=sc.gliders.count,
            airspeed_min_mps=airframe.limits.airspeed_min_mps,
            sensing=so.sensing,
            ekf_trigger_mps=so.ekf_trigger_mps,
            ekf_trigger_tau_s=so.ekf_trigger_tau_s,
            ekf=EkfConfig(r_mps=so.ekf_r_mps),
        )
