"""The autopilot's channels and the step tests each one's gains act on.

A leaf module (no imports), so that the command line can list the channels without loading
JSBSim; `skysurf.autopilot.autopilot.GAINS` and `skysurf.autopilot.steps.SPECS` are checked
against it by the tests.
"""

from __future__ import annotations

# every channel with gains, in the order of autopilot.GAINS, and "all" of them at once
CHANNELS: tuple[str, ...] = ("roll", "heading", "pitch", "altitude", "airspeed", "yaw", "all")

# channels with a step test of their own (autopilot.steps.SPECS), in the order they are flown
STEPPED: tuple[str, ...] = ("roll", "pitch", "heading", "altitude", "airspeed")

# The step tests a channel's gains act on (the heading loop commands the roll loop, the
# altitude and airspeed loops command the pitch loop, the yaw damper acts on both turns).
STEP_TESTS: dict[str, tuple[str, ...]] = {
    "roll": ("roll", "heading"),
    "heading": ("heading",),
    "pitch": ("pitch", "altitude", "airspeed"),
    "altitude": ("altitude",),
    "airspeed": ("airspeed",),
    "yaw": ("roll", "heading"),
    "all": STEPPED,
}


def steps_of(channel: str) -> tuple[str, ...]:
    """The step tests that show `channel`: its own test, or, for a channel without one (yaw,
    all), the tests its gains act on."""
    return (channel,) if channel in STEPPED else STEP_TESTS[channel]
