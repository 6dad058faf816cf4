"""The run report: figures and pages from a finished run folder (a copy, never the repo's)."""

from __future__ import annotations

import json
import math
import shutil
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from matplotlib.patches import Rectangle

from skysurf.analysis import plots
from skysurf.analysis.plots import FIGURES
from skysurf.analysis.report import REPORT_DIR, write_report
from skysurf.errors import InputError
from skysurf.runfolder import RunFolder

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "runs" / "sample_quick"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _fly_sample(dst: Path) -> Path:
    """quick.toml flown for 30 min, as runs/sample_quick was, written as a run folder (when
    the sample is missing; ~5 s). Shorter flights lack the motor run and the mapped lift that
    the figure checks below look for."""
    from skysurf.config.loader import (
        bundled_scenarios_dir,
        dump_scenario,
        load_scenario,
        scenario_with,
    )
    from skysurf.sim.mission import Mission
    from skysurf.sim.run import write_run

    sc = scenario_with(load_scenario(bundled_scenarios_dir() / "quick.toml"), duration_h=0.5)
    m = Mission(sc)
    r = m.run()
    return write_run(m, r, dst, dump_scenario(sc), pd.Timestamp.now("UTC"))


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    """A finished run folder outside the repo: a copy of the sample, or one flown now."""
    dst = tmp_path_factory.mktemp("sample") / "run"
    if (SAMPLE / "summary.json").is_file():
        shutil.copytree(SAMPLE, dst, ignore=shutil.ignore_patterns(REPORT_DIR))
        return dst
    return _fly_sample(dst)


@pytest.fixture
def run_copy(pristine, tmp_path) -> Path:
    dst = tmp_path / "run"
    shutil.copytree(pristine, dst)
    return dst


@pytest.fixture(scope="module")
def reported(pristine, tmp_path_factory) -> Path:
    """One report written for the whole module (rendering is the slow part)."""
    dst = tmp_path_factory.mktemp("reported") / "run"
    shutil.copytree(pristine, dst)
    write_report(dst)
    return dst


@pytest.fixture(scope="module")
def run(pristine):
    return RunFolder.open(pristine)


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def _span(lo_hi_data, lo_hi_axis) -> float:
    """Fraction of an axis interval covered by a data interval."""
    (a, b), (c, d) = lo_hi_data, lo_hi_axis
    return (min(b, d) - max(a, c)) / (d - c)


def _by_gid(fig: Figure, prefix: str) -> list:
    return [a for a in fig.findobj() if (a.get_gid() or "").startswith(prefix)]


def _ink_fraction(rgb: np.ndarray, background=(1.0, 1.0, 1.0), tol=0.02) -> float:
    diff = np.abs(rgb[..., :3].astype(float) - np.asarray(background)[None, None, :])
    return float(np.mean(np.any(diff > tol, axis=-1)))


def _axes_ink(fig: Figure, ax) -> float:
    """Fraction of the axes' plotting area (frame excluded) drawn in a non-background colour."""
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3] / 255.0
    bb = ax.get_window_extent()
    h = img.shape[0]
    x0, x1 = math.ceil(bb.x0) + 3, math.floor(bb.x1) - 3
    y0, y1 = h - math.floor(bb.y1) + 3, h - math.ceil(bb.y0) - 3
    return _ink_fraction(img[y0:y1, x0:x1], background=ax.get_facecolor()[:3])


# --------------------------------------------------------------------------------------------
# the report folder
# --------------------------------------------------------------------------------------------


def test_every_png_is_written_atomically_as_a_valid_nontrivial_png(reported):
    out = reported / REPORT_DIR
    for spec in FIGURES:
        png = out / f"{spec.stem}.png"
        assert png.is_file(), png
        data = png.read_bytes()
        assert data[:8] == PNG_SIGNATURE
        assert len(data) > 10_000, (png.name, len(data))
        rgb = mpimg.imread(png)
        assert rgb.ndim == 3 and rgb.shape[0] > 300 and rgb.shape[1] > 600
        assert _ink_fraction(rgb) > 0.04, png.name  # not a blank image
    assert not list(out.glob(".*.tmp")), "temporary files left behind"
    assert (out / "report.md").is_file() and (out / "report.html").is_file()


def test_report_md_ties_the_figures_to_the_summary(reported):
    md = (reported / REPORT_DIR / "report.md").read_text(encoding="utf-8")
    s = json.loads((reported / "summary.json").read_text())
    for spec in FIGURES:
        assert f"]({spec.stem}.png)" in md
        assert spec.caption in md
    assert f"{s['F1']:.3f}" in md and f"{s['F2']:.3f}" in md and f"{s['F3']:.1f}" in md
    for key in ("strategy", "status"):
        assert str(s[key]) in md
    for word in ("updrafts spawned", "updrafts exploited", "targets detected", "seed"):
        assert word in md
    # one row per glider, with its unique targets and battery left
    rows = [ln for ln in md.splitlines() if ln.startswith("| ") and ln.count("|") == 14]
    assert len(rows) == 1 + s["n_gliders"]
    for g, row in zip(s["gliders"], rows[1:], strict=True):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[0] == str(g["id"])
        assert cells[-1] == str(g["targets_detected_unique"])
        assert cells[9] == f"{100 * g['battery_remaining_frac']:.1f}"
        assert cells[5] == f"{g['thermal_gain_m']:.0f}"


class _Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags: list[str] = []
        self.imgs: list[str] = []
        self.text: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag == "img":
            self.imgs.append(dict(attrs)["src"])

    def handle_data(self, data):
        self.text.append(data)


def test_report_html_parses_and_links_every_png_relatively(reported):
    page = (reported / REPORT_DIR / "report.html").read_text(encoding="utf-8")
    p = _Collect()
    p.feed(page)
    p.close()
    # the default model draws no field; every run has its learning curve, figure and table
    assert p.imgs == [f"{spec.stem}.png" for spec in FIGURES] + ["learning.png"]
    assert p.tags.count("table") == 3
    s = json.loads((reported / "summary.json").read_text())
    assert f"{s['F1']:.3f}" in "".join(p.text)
    for src in p.imgs:
        assert (reported / REPORT_DIR / src).is_file()


# --------------------------------------------------------------------------------------------
# each figure's data covers its axes
# --------------------------------------------------------------------------------------------


def test_figures_are_drawn_on_an_agg_canvas(run):
    for spec in FIGURES:
        fig = spec.draw(run)
        assert isinstance(fig, Figure)
        assert isinstance(fig.canvas, FigureCanvasAgg), spec.stem


def test_tracks_cover_the_roi_with_equal_aspect(run):
    fig = plots.tracks_figure(run)
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    x0, y0, x1, y1 = run.roi_bounds()
    xl, yl = ax.get_xlim(), ax.get_ylim()
    assert xl[0] <= x0 and xl[1] >= x1 and yl[0] <= y0 and yl[1] >= y1
    tracks = _by_gid(fig, "track-")
    assert {t.get_gid() for t in tracks} == {f"track-{g}" for g in run.glider_ids}
    assert all(isinstance(t, LineCollection) for t in tracks)
    pts = np.concatenate([np.concatenate(t.get_segments()) for t in tracks])
    assert _span((pts[:, 0].min(), pts[:, 0].max()), (x0, x1)) > 0.5
    assert _span((pts[:, 1].min(), pts[:, 1].max()), (y0, y1)) > 0.5
    # one fixed colour per state: every segment's colour is its state's
    tr = run.track(run.glider_ids[0])
    want = [plots.STATE_COLOURS[s] for s in tr["state"].iloc[1:]]
    got = tracks[0].get_colors()
    assert len(got) == len(want)
    from matplotlib.colors import to_rgba_array

    np.testing.assert_allclose(got, to_rgba_array(want))
    assert _axes_ink(fig, ax) > 0.02


def test_altitude_and_energy_lines_span_the_mission(run):
    fig = plots.altitude_energy_figure(run)
    scale = 60.0 if run.duration_s <= 3 * 3600 else 3600.0
    t_axis = (0.0, run.duration_s / scale)
    for g in run.glider_ids:
        for kind in ("alt", "energy"):
            (line,) = _by_gid(fig, f"{kind}-{g}")
            ax = line.axes
            assert ax.get_xlim() == pytest.approx(t_axis)
            x, y = line.get_xdata(), line.get_ydata()
            assert _span((x.min(), x.max()), ax.get_xlim()) > 0.9
            lo, hi = ax.get_ylim()
            assert lo <= y.min() and y.max() <= hi
            assert (y.max() - y.min()) > 0.2 * (hi - lo)  # not a flat line at the edge
        # E = V^2/2g + z lies on or above z
        (alt,) = _by_gid(fig, f"alt-{g}")
        (en,) = _by_gid(fig, f"energy-{g}")
        assert np.all(en.get_ydata() >= alt.get_ydata() - 1e-9)
        assert _axes_ink(fig, alt.axes) > 0.3  # the state shading fills the panel
    so = run.scenario.soaring
    hlines = {
        round(ln.get_ydata()[0], 6)
        for ln in fig.axes[0].get_lines()
        if len(set(ln.get_ydata())) == 1 and not (ln.get_gid() or "")
    }
    assert {so.z_min_m, so.z_m, so.z_max_m} <= hlines


def test_battery_lines_span_the_mission_with_the_reserve_line(run):
    fig = plots.battery_figure(run)
    ax = fig.axes[0]
    for g in run.glider_ids:
        (line,) = _by_gid(fig, f"battery-{g}")
        x = line.get_xdata()
        assert _span((x.min(), x.max()), ax.get_xlim()) > 0.9
    reserve = 100 * run.scenario.soaring.reserve_frac
    assert any(np.allclose(ln.get_ydata(), reserve) for ln in ax.get_lines() if not ln.get_gid())
    lo, hi = ax.get_ylim()
    assert lo <= reserve <= hi
    # the motor strip has a bar for every motor-on span of the telemetry
    motor_ax = fig.axes[1]
    n_spans = sum(len(plots.motor_spans(run.track(g))) for g in run.glider_ids)
    n_bars = sum(len(c.get_paths()) for c in motor_ax.collections)
    assert n_bars == n_spans and n_spans > 0


def test_lift_map_covers_the_roi_and_has_belief_where_lift_was_mapped(run):
    fig = plots.lift_map_figure(run)
    (im,) = _by_gid(fig, "liftmap")
    assert isinstance(im, AxesImage)
    x0, y0, x1, y1 = run.roi_bounds()
    ext = im.get_extent()
    assert ext[0] == pytest.approx(x0) and ext[2] == pytest.approx(y0)
    assert ext[1] >= x1 - 1e-6 and ext[3] >= y1 - 1e-6
    ax = im.axes
    assert ax.get_aspect() == 1.0
    assert _span((ext[0], ext[1]), ax.get_xlim()) > 0.9
    assert _span((ext[2], ext[3]), ax.get_ylim()) > 0.9
    data = np.ma.asarray(im.get_array())
    assert data.count() > 0  # some cells hold belief
    # the hottest cell lies near a mapped feature
    grid, extent = plots.lift_map_grid(run)
    j, i = np.unravel_index(np.argmax(grid), grid.shape)
    cell = (extent[1] - extent[0]) / grid.shape[1]
    hx, hy = extent[0] + (i + 0.5) * cell, extent[2] + (j + 0.5) * cell
    d = np.hypot(run.maps["x_m"] - hx, run.maps["y_m"] - hy).min()
    assert d < 100.0
    assert _axes_ink(fig, ax) > 0.5


def test_thermal_lifecycle_bars_are_the_thermals_alive_in_the_mission(run):
    fig = plots.thermal_lifecycle_figure(run)
    bars = [a for a in _by_gid(fig, "thermal-bars") if isinstance(a, Rectangle)]
    th = run.thermals
    alive = th[(th.birth_s < run.duration_s) & (th.birth_s + th.life_s > 0)]
    assert len(bars) == len(alive) > 0
    ax = bars[0].axes
    left = min(b.get_x() for b in bars)
    right = max(b.get_x() + b.get_width() for b in bars)
    assert _span((left, right), ax.get_xlim()) > 0.9
    scale = 60.0 if run.duration_s <= 3 * 3600 else 3600.0
    assert sorted(b.get_width() * scale for b in bars) == pytest.approx(sorted(alive.life_s))
    # entered thermals are outlined
    ent = run.events[run.events.kind == "thermal_entered"]
    outlined = sum(1 for b in bars if b.get_linewidth() > 0)
    assert outlined == len(set(ent.thermal_id[ent.thermal_id >= 0]))
    assert _axes_ink(fig, ax) > 0.1


def test_coverage_map_covers_the_roi_and_marks_the_detected_targets(run):
    fig = plots.coverage_figure(run)
    (im,) = _by_gid(fig, "coverage")
    ax = im.axes
    assert ax.get_aspect() == 1.0
    ext = im.get_extent()
    x0, y0, x1, y1 = run.roi_bounds()
    assert ext[0] == pytest.approx(x0) and ext[2] == pytest.approx(y0)
    assert ext[1] >= x1 - 1e-6 and ext[3] >= y1 - 1e-6
    assert _span((ext[0], ext[1]), ax.get_xlim()) > 0.9
    counts, _, frac = plots.coverage_grid(run)
    assert 0.3 < frac <= 1.0
    # the camera sees a disc around the glider: the cell under the first fix is covered
    first = run.telemetry.iloc[0]
    i, j = int((first.x_m - x0) // 50.0), int((first.y_m - y0) // 50.0)
    assert counts[j, i] >= 1
    labels = [c.get_label() for c in ax.collections]
    n_det = run.detections.target_id.nunique()
    assert any(lab == f"target detected ({n_det})" for lab in labels)
    assert n_det == run.summary.targets_detected_unique
    assert _axes_ink(fig, ax) > 0.3


# --------------------------------------------------------------------------------------------
# runs that end early or hold little data
# --------------------------------------------------------------------------------------------


def test_a_glider_that_ended_early_still_gets_a_full_report(run_copy):
    """Glider 2's telemetry stops at a third of the mission (diverged)."""
    tel = pd.read_parquet(run_copy / "telemetry.parquet")
    t_end = float(tel.t_s.max()) / 3.0
    tel = tel[(tel.glider_id != 2) | (tel.t_s <= t_end)]
    tel.to_parquet(run_copy / "telemetry.parquet", index=False)
    s = json.loads((run_copy / "summary.json").read_text())
    s["status"] = "degraded"
    for g in s["gliders"]:
        if g["id"] == 2:
            g.update(status="diverged", ended_at_s=t_end, airborne_s=t_end)
    (run_copy / "summary.json").write_text(json.dumps(s))

    md = write_report(run_copy).read_text(encoding="utf-8")
    assert "diverged" in md and "degraded" in md
    for spec in FIGURES:
        assert (run_copy / REPORT_DIR / f"{spec.stem}.png").stat().st_size > 10_000
    r = RunFolder.open(run_copy)
    fig = plots.altitude_energy_figure(r)
    (a1,) = _by_gid(fig, "alt-1")
    (a2,) = _by_gid(fig, "alt-2")
    assert _span((a1.get_xdata().min(), a1.get_xdata().max()), a1.axes.get_xlim()) > 0.9
    frac2 = _span((a2.get_xdata().min(), a2.get_xdata().max()), a2.axes.get_xlim())
    assert 0.25 < frac2 < 0.4
    assert a2.axes.get_xlim() == a1.axes.get_xlim()  # same mission time axis


def test_a_run_without_targets_maps_or_motor_still_reports(run_copy):
    for name in ("detections", "maps"):
        df = pd.read_parquet(run_copy / f"{name}.parquet")
        df.iloc[0:0].to_parquet(run_copy / f"{name}.parquet", index=False)
    w = pd.read_parquet(run_copy / "world.parquet")
    w[w.kind == "thermal"].to_parquet(run_copy / "world.parquet", index=False)
    tel = pd.read_parquet(run_copy / "telemetry.parquet")
    tel["throttle"] = 0.0
    tel.to_parquet(run_copy / "telemetry.parquet", index=False)
    md_path = write_report(run_copy)
    for spec in FIGURES:
        png = run_copy / REPORT_DIR / f"{spec.stem}.png"
        assert png.read_bytes()[:8] == PNG_SIGNATURE
        assert _ink_fraction(mpimg.imread(png)) > 0.03
    assert "coverage.png" in md_path.read_text(encoding="utf-8")


def test_load_run_rejects_an_unfinished_folder(run_copy):
    (run_copy / "summary.json").unlink()
    with pytest.raises(InputError, match=r"summary\.json"):
        RunFolder.open(run_copy)
