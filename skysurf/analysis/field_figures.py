"""Pictures of the updraft field: a map over the region at one time and altitude, with each
live thermal's id and phase, and a vertical section through one thermal for the models whose
updraft depends on altitude (Allen's). Both from a scenario and its thermals: the world a run
flew (its folder's world table) or the world a scenario would build (``skysurf field``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from skysurf.analysis.figure_kit import new_figure
from skysurf.world.thermals import Thermal, ThermalField, thermal_phase

__all__ = [
    "FIELD_FIGURES_FOR",
    "altitude_dependent",
    "field_figure",
    "field_of",
    "run_field_figures",
    "scenario_thermals",
    "section_figure",
]

_GRID_N = 220


def scenario_thermals(scenario) -> list[Thermal]:
    """The thermals a scenario's mission would fly with (same seed, same world)."""
    from skysurf.config.scenario import thermal_spawn_config
    from skysurf.sim.build import build_thermals

    return build_thermals(
        scenario, thermal_spawn_config(scenario), scenario.duration_s, scenario.wind_en_mps
    )


def field_of(scenario, thermals: Sequence[Thermal]) -> ThermalField:
    """The scenario's field (its configured model and wind) over these thermals."""
    from skysurf.config.scenario import thermal_field_options, thermal_model_of

    return ThermalField(
        thermals,
        scenario.wind_en_mps,
        thermal_model_of(scenario),
        **thermal_field_options(scenario),
    )


def altitude_dependent(field: ThermalField) -> bool:
    """Whether the model's profile changes with altitude (probed at the core, 300 and 800 m)."""
    s = np.zeros((2, 1))
    try:
        prof = field.model.profile(s, np.array([[300.0], [800.0]]))
    except ValueError:
        return True
    return not np.allclose(prof[0], prof[1])


def _w_norm(w: np.ndarray) -> TwoSlopeNorm:
    top = max(float(np.nanmax(np.abs(w))), 1e-3)
    return TwoSlopeNorm(vcenter=0.0, vmin=-top, vmax=top)


def field_figure(scenario, field: ThermalField, t_s: float, z_m: float) -> Figure:
    """The vertical wind over the region's box at ``t_s`` and altitude ``z_m``; each live
    thermal marked at its drifted core with ``id`` and phase."""
    x0, y0, x1, y1 = scenario.region.bounds_m
    xs = np.linspace(x0, x1, _GRID_N)
    ys = np.linspace(y0, y1, _GRID_N)
    gx, gy = np.meshgrid(xs, ys)
    w = field.updraft_mps(gx, gy, t_s, np.full_like(gx, z_m))
    fig = new_figure((7.2, 6.2))
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(xs, ys, w, cmap="RdBu_r", norm=_w_norm(w), shading="auto", gid="field")
    fig.colorbar(mesh, ax=ax, label="vertical wind (m/s)")
    ring = np.asarray((*scenario.region.polygon_m, scenario.region.polygon_m[0]))
    ax.plot(ring[:, 0], ring[:, 1], "k-", lw=1)
    for th in field.live(t_s):
        cx, cy = th.centre_at(t_s, field.wind_en_mps)
        phase = thermal_phase(t_s - th.birth_s, th.life_s).value
        ax.plot(cx, cy, "k+", ms=5)
        ax.annotate(
            f"{th.id} {phase}", (cx, cy), fontsize=6, xytext=(3, 3), textcoords="offset points"
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.set_title(
        f"{scenario.name}: {field.model.name} updrafts at t = {t_s:g} s, z = {z_m:g} m",
        fontsize=9,
    )
    return fig


def section_figure(scenario, field: ThermalField, t_s: float) -> Figure | None:
    """A vertical section west-east through the strongest live thermal's core at ``t_s``
    (None if no thermal is alive)."""
    live = field.live(t_s)
    if not live:
        return None
    th = max(live, key=lambda t: t.tau_at(t_s) * t.core_mps)
    cx, cy = th.centre_at(t_s, field.wind_en_mps)
    ground = scenario.region.ground_alt_m
    top = ground + 1.1 * float(getattr(field.model, "zi_m", scenario.soaring.z_max_m))
    half = 3.0 * th.radius_m
    xs = np.linspace(cx - half, cx + half, 241)
    zs = np.linspace(ground + 1.0, top, 160)
    gx, gz = np.meshgrid(xs, zs)
    w = field.updraft_mps(gx, np.full_like(gx, cy), t_s, gz)
    fig = new_figure((7.2, 4.2))
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(
        xs - cx, zs, w, cmap="RdBu_r", norm=_w_norm(w), shading="auto", gid="section"
    )
    fig.colorbar(mesh, ax=ax, label="vertical wind (m/s)")
    ax.axhline(scenario.soaring.z_max_m, color="k", ls=":", lw=0.8)
    ax.set_xlabel(f"x from thermal {th.id}'s core (m, west-east)")
    ax.set_ylabel("altitude (m)")
    ax.set_title(f"{scenario.name}: section through thermal {th.id} at t = {t_s:g} s", fontsize=9)
    return fig


FIELD_FIGURES_FOR = "a thermal model other than the default (gedeon)"
"""When a run report carries the field figures."""


def run_field_figures(run) -> list:
    """The field figures of a run (``(FigureSpec, Figure)`` pairs) at mid-mission at the
    start altitude, drawn from the world the run flew; none for the default model."""
    from skysurf.analysis.plots import FigureSpec

    sc = run.scenario
    if sc.thermals.model == "gedeon":
        return []
    thermals = [
        Thermal(
            int(r.id),
            float(r.x_m),
            float(r.y_m),
            float(r.radius_m),
            float(r.strength_mps),
            float(r.birth_s),
            float(r.life_s),
        )
        for r in run.thermals.itertuples(index=False)
    ]
    field = field_of(sc, thermals)
    t_s = round(0.5 * sc.duration_s)
    z_m = sc.gliders.start_alt_m
    out = [
        (
            FigureSpec(
                "field",
                "Updraft field",
                lambda _run: None,
                f"The {sc.thermals.model}"
                f" field at t = {t_s} s and z = {z_m:g} m, live thermals by id and phase.",
            ),
            field_figure(sc, field, t_s, z_m),
        )
    ]
    if altitude_dependent(field):
        fig = section_figure(sc, field, t_s)
        if fig is not None:
            spec = FigureSpec(
                "field-section",
                "Updraft section",
                lambda _run: None,
                f"A west-east section through the strongest thermal at t = {t_s} s.",
            )
            out.append((spec, fig))
    return out
