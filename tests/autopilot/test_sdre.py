"""The dynamic-inversion inner loop ("sdre"): its model against JSBSim, the five step tests,
the rate doublets, robustness to wrong derivatives, another airframe, and its guards."""

from __future__ import annotations

import math
import re
import subprocess
import sys

import numpy as np
import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.doublet import measure_doublet
from skysurf.autopilot.inner_loops import OPTIONAL_DERIVATIVES, REQUIRED_DERIVATIVES, SDRE
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.autopilot.perturb import perturbed_airframe
from skysurf.autopilot.steps import SPECS, measure_step
from skysurf.fdm.airframe import resolve_airframe
from skysurf.fdm.glider import Glider, InitialState

flight = pytest.mark.flight


def _assert_meets_bounds(r) -> None:
    """The bounds the PID channels meet (tests/autopilot/test_steps.py)."""
    assert r.settling_time_s <= SPECS[r.channel].settle_bound_s, r.to_dict()
    assert r.overshoot_pct <= 20.0, r.to_dict()
    assert r.actuators_at_limit == (), r.to_dict()
    assert abs(r.steady_state_error) <= 0.02 * abs(r.step), r.to_dict()
    assert r.rise_time_s > 0.0


def _glide(inner_loop: str = "sdre", aircraft=None) -> tuple[Glider, Autopilot]:
    g = Glider(aircraft)
    ap = Autopilot(g, inner_loop)
    g.reset(InitialState(alt_m=800.0, tas_mps=11.0))
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    g.step(10 * g.fdm_hz)
    return g, ap


@flight
def test_f_and_g_predict_jsbsim_s_angular_accelerations():
    """F(X) + G(X) U, as the XML computes them, against the accelerations JSBSim integrates,
    through a 20 deg roll step (the surfaces the aerodynamics saw that step)."""
    g, ap = _glide()
    ap.command(Setpoints(bank_rad=math.radians(20.0)))
    err, peak = {a: [] for a in "pqr"}, {a: 0.0 for a in "pqr"}
    for _ in range(240):
        g.step(1)
        de, da, dr = (g.get(f"fcs/{s}-pos-rad") for s in ("elevator", "left-aileron", "rudder"))
        model = {
            "p": g.get("ap/sdre/F-p") + g.get("ap/sdre/G-pa") * da + g.get("ap/sdre/G-pr") * dr,
            "q": g.get("ap/sdre/F-q") + g.get("ap/sdre/G-qe") * de,
            "r": g.get("ap/sdre/F-r") + g.get("ap/sdre/G-ra") * da + g.get("ap/sdre/G-rr") * dr,
        }
        for a in "pqr":
            measured = g.get(f"accelerations/{a}dot-rad_sec2")
            err[a].append(model[a] - measured)
            peak[a] = max(peak[a], abs(measured))
    assert peak["p"] > 0.5  # a real manoeuvre
    for a in "pqr":
        # what is left is the one-step-old alpha, beta and qbar the systems see
        assert np.max(np.abs(err[a])) <= 0.03 + 0.03 * peak[a], (a, np.max(np.abs(err[a])))


@flight
@pytest.mark.parametrize("channel", list(SPECS))
def test_sdre_step_meets_the_pid_bounds(channel):
    _assert_meets_bounds(measure_step(channel, inner_loop="sdre"))


@flight
@pytest.mark.parametrize("axis", ["p", "q", "r"])
def test_rate_doublet_follows_the_designed_first_order_response(axis):
    d = measure_doublet(axis)
    assert abs(d.tau_error_frac) <= 0.20, d.to_dict()
    assert d.peak_error_frac <= 0.10, d.to_dict()


@flight
@pytest.mark.parametrize(
    ("derivative", "factor", "channel"),
    [("Cmde", 0.8, "pitch"), ("Cm0", 1.2, "pitch"), ("Clda", 0.8, "roll"), ("Clp", 1.2, "roll")],
)
def test_a_derivative_20_percent_off_still_meets_the_bounds(tmp_path, derivative, factor, channel):
    """The plant's derivative scaled, the inversion's model not (the whole sweep, every
    derivative +-20 % on every step and doublet: tools/sdre_robustness.py)."""
    folder = perturbed_airframe(tmp_path, derivative, factor)
    text = (folder / "phoenix2400.xml").read_text()
    assert f"<value> {factor!r} </value> <property> aero/coefficient/{derivative}" in text
    _assert_meets_bounds(measure_step(channel, folder, inner_loop="sdre"))


@flight
def test_the_heavier_copy_flies_sdre_with_no_edits(airframe_copy):
    def heavier(folder):
        p = folder / "heavy2400.xml"
        text = p.read_text()
        p.write_text(re.sub(r'(<emptywt unit="KG">\s*)1\.35', r"\g<1>1.62", text))

    folder = airframe_copy("heavy2400", edit=heavier)
    assert "1.62" in (folder / "heavy2400.xml").read_text()
    for channel in SPECS:
        _assert_meets_bounds(measure_step(channel, folder, inner_loop="sdre"))


@flight
def test_pid_stays_the_default_and_the_inversion_idles():
    g, ap = _glide("pid")
    assert ap.inner_loop.name == "pid"
    assert g.get("ap/sdre/engaged") == 0.0 and g.get("ap/sdre/in-control") == 0.0
    assert g.get("ap/sdre/G-qe") == 0.0  # its channels never ran


@flight
def test_below_the_dynamic_pressure_floor_the_pid_channels_fly():
    g, _ = _glide()
    assert g.get("ap/sdre/in-control") == 1.0
    qbar = g.get("ap/sdre/qbar-pa")
    g.set("ap/sdre/qbar-off-pa", qbar + 10.0)  # the floor moved above today's qbar
    g.set("ap/sdre/qbar-on-pa", qbar + 20.0)
    g.step(1)
    assert g.get("ap/sdre/in-control") == 0.0
    pid_elevator = g.get("ap/elevator-cmd-norm")
    assert pid_elevator == pytest.approx(
        -g.get("ap/pitch-pid-out") + g.get("ap/alpha-protection-norm")
    )
    g.step(5 * g.fdm_hz)  # the PID channels hold the glide
    g.check()
    assert abs(g.state().roll_rad) < math.radians(3.0)


def test_required_and_optional_derivatives_of_the_bundled_airframe():
    assert not set(REQUIRED_DERIVATIVES) & set(OPTIONAL_DERIVATIVES)
    assert SDRE.missing(resolve_airframe(None).folder) is None


def _drop(name):
    """An airframe written the old way for one derivative: its aerodynamics take the number
    inline and it declares no property for it."""

    def edit(folder):
        p = next(folder.glob("*.xml"))
        text = p.read_text()
        line = re.compile(rf'\s*<property value="([^"]*)"> aero/coefficient/{name} </property>')
        value = line.search(text).group(1)
        text = line.sub("", text)
        text = text.replace(
            f"<property> aero/coefficient/{name} </property>", f"<value> {value} </value>"
        )
        p.write_text(text)

    return edit


@pytest.mark.parametrize("name", REQUIRED_DERIVATIVES)
def test_a_missing_required_derivative_is_named(airframe_copy, name):
    folder = airframe_copy("lacking", edit=_drop(name))
    line = SDRE.missing(folder)
    assert line == (
        f"{folder / 'lacking.xml'}: property aero/coefficient/{name} is not declared "
        "(the sdre inner loop needs it)"
    )


def test_a_missing_optional_derivative_is_taken_as_zero(airframe_copy):
    assert SDRE.missing(airframe_copy("lacking", edit=_drop("Cnda"))) is None


@flight  # a skysurf process (JSBSim imported), not a unit test's CPU
def test_the_cli_names_the_missing_derivative_in_one_line(airframe_copy):
    folder = airframe_copy("lacking", edit=_drop("Cmde"))
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "skysurf",
            "step-response",
            *("--channel", "roll"),
            *("--inner-loop", "sdre", "--aircraft", str(folder)),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert str(folder / "lacking.xml") in lines[0] and "aero/coefficient/Cmde" in lines[0]


@flight
def test_a_tuning_episode_flies_under_either_inner_loop():
    """DLnT and the other tuners score outer gains under the inner loop they are given."""
    from skysurf.tuning.episode import EpisodeConfig, fly_episode
    from skysurf.tuning.reference import TRAIN

    pid = fly_episode(TRAIN, config=EpisodeConfig())
    sdre = fly_episode(TRAIN, config=EpisodeConfig(inner_loop="sdre"))
    assert not pid.diverged and not sdre.diverged
    assert np.all(np.isfinite(sdre.objectives)) and sdre.scores != pid.scores


@flight
def test_engaged_after_the_reset_the_inversion_flies_from_the_first_step():
    """A mission builds its gliders reset first and engages the loop after (build_glider):
    the inertia terms must be there on the first step (with them computed once a second,
    G was zero for the first second and every mission glider diverged at t = 0.03 s)."""
    g = Glider()
    g.reset(InitialState(alt_m=800.0, tas_mps=11.0))
    ap = Autopilot(g, "sdre")
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=math.radians(15.0)))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    g.step(1)
    assert g.get("ap/sdre/in-control") == 1.0
    assert g.get("ap/sdre/G-pa") > 0.0 and g.get("ap/sdre/G-qe") < 0.0
    g.step(2 * g.fdm_hz)
    assert math.isfinite(g.get("fcs/left-aileron-pos-rad")) and g.state().alt_m > 700.0


@flight
def test_paper_sdre_flies_a_short_mission():
    from pathlib import Path

    from skysurf.config.loader import load_scenario
    from skysurf.sim.mission import Mission

    path = Path(__file__).parents[2] / "scenarios" / "paper_sdre.toml"
    sc = load_scenario(path)
    sc = sc.model_copy(update={"duration_h": 30.0 / 3600.0})
    result = Mission(sc, path).run()
    assert result.summary.status == "ok"
    assert [g.status for g in result.summary.gliders] == ["ok"] * sc.gliders.count
