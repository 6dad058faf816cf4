"""The observation's encoding gives back, through the policy's decoders, exactly what the
brain was handed: sensed state, camera frame, traffic, lift features and mission messages
(unit tier: no JSBSim)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from skysurf.agent.messages import (
    FootprintMessage,
    LiftMessage,
    LiftStatusMessage,
    TargetMessage,
)
from skysurf.agent.states import SoarState, Task
from skysurf.envs import brains
from skysurf.envs.actions import command_action, setpoints_space, to_command
from skysurf.envs.config import Padding
from skysurf.envs.inbox import Inbox
from skysurf.envs.observe import Observer, observation_space
from skysurf.interfaces.control import Command, FlightMode, LateralMode, Setpoints
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.maps.lift import LiftFeature
from skysurf.sensors.camera import CameraObservation


def _pilot(traffic):
    lift_map = SimpleNamespace(live=lambda t: [])
    energy = SimpleNamespace(netto_mps=0.4, e_ddot_mps2=-0.01)
    return SimpleNamespace(
        lift_map=lift_map,
        traffic=traffic,
        energy=energy,
        state=SoarState.EXPLOIT,
        task=Task.SWEEP,
    )


def test_what_the_brain_was_handed_comes_back_exactly():
    s = SensedState(12.5, *[0.1 * k + 1e-9 for k in range(20)])
    tracks = [
        Track(1.0, 2.0, 3.0, 0.5, 14.0, 0.2, 0.01, 2, 12.0, True, 7.0),
        Track(5.0, 6.0, 7.0, 1.5, 15.0, -0.2, 0.0, 3, 12.0, False, math.inf),
    ]
    feature = LiftFeature(4, 100.5, 200.25, 1.7, 80.0, 3.0, -math.inf, "2", True, 3, 9.5, None, 4.5)
    status = LiftStatusMessage(101.0, 199.0, 0.4, False, 11.0)
    lift = [(LiftMessage(feature), 12.0, 3), (status, 12.0, 2)]
    mission = [
        (TargetMessage(9, 10.0, 20.0, 11.0), 2),
        (FootprintMessage(1.0, 2.0, 250.0, 12.0), 2),
        (FootprintMessage(3.0, 4.0, 260.0, 12.0), 3),
    ]
    cam = CameraObservation(12.5, 240.0, (5, 8), ((1.0, 2.0), (3.0, 4.0)))
    inbox = Inbox(camera=cam, decided=True, lift=lift, mission=mission)
    obs = Observer(Padding()).observe(_pilot(tracks), s, inbox, cam.radius_m)
    assert observation_space(Padding()).contains(obs)
    assert brains.sensed(obs) == s
    assert brains.camera(obs, s) == cam
    assert brains.traffic(obs) == tracks
    assert brains.lift_messages(obs) == lift
    assert brains.mission_messages(obs) == [(2, [m for m, _ in mission[:2]]), (3, [mission[2][0]])]


def test_padding_cuts_and_marks_rows():
    tracks = [Track(float(k), 0.0, 0.0, 0.0, 14.0, glider_id=k + 2) for k in range(5)]
    obs = Observer(Padding(traffic=3)).observe(
        _pilot(tracks), SensedState(*[0.0] * 21), Inbox(), 200.0
    )
    assert obs["traffic"].shape == (3, 13)
    assert obs["traffic"][:, 0].tolist() == [1.0, 1.0, 1.0]
    assert brains.traffic(obs) == tracks[:3]


def test_a_pilot_command_round_trips_through_the_setpoints_action():
    space = setpoints_space()
    for cmd in (
        Command(FlightMode.GLIDE, LateralMode.BANK, Setpoints(bank_rad=-0.6, airspeed_mps=13.1)),
        Command(
            FlightMode.POWERED_CLIMB,
            LateralMode.HEADING,
            Setpoints(heading_rad=5.9, airspeed_mps=15.0),
        ),
    ):
        action = command_action(cmd)
        assert space.contains({k: np.asarray(v) for k, v in action.items()})
        assert to_command(action) == cmd
