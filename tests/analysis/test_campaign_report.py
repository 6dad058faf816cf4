"""The campaign report: box plots against fleet size per strategy, the paper's tables, a page.

The campaign folder is written by the campaign runner's own writers (campaign.json,
runs.parquet, gliders.parquet, per-run summary.json) from made-up but valid summaries, so the
tests need no flight; one run of the grid failed, as runs sometimes do.
"""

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
from matplotlib.patches import PathPatch

from skysurf.analysis import campaign_report as cr
from skysurf.analysis.report import REPORT_DIR, write_report
from skysurf.config.loader import bundled_scenarios_dir, dump_scenario, load_scenario
from skysurf.experiments.campaign import (
    CampaignSpec,
    RunRecord,
    _prepare_folder,
    _write_results,
)
from skysurf.experiments.tables import TABLES
from skysurf.runfolder import Summary, write_json
from tests.analysis.test_report import PNG_SIGNATURE, _axes_ink, _by_gid, _ink_fraction, _span
from tests.conftest import cli_in_process

QUICK = bundled_scenarios_dir() / "quick.toml"
STRATEGIES = ("non-cooperative", "proposed-rho1", "oracle")
FLEET = (2, 3, 4)
SEEDS = (1, 2, 3, 4)
FAILED = "s-proposed-rho1_g4_seed3"
DURATION_S = 3600.0


def _summary(strategy: str, n: int, seed: int, rng: np.random.Generator) -> dict:
    """A summary.json as a mission writes it (constraints nested), with plausible figures."""
    skill = {"non-cooperative": 1.0, "proposed-rho1": 1.6, "oracle": 2.0}[strategy]
    gliders = []
    for gid in range(1, n + 1):
        climb = float(rng.uniform(0.0, 600.0) * skill)
        engine = float(rng.uniform(30.0, 400.0) / skill)
        left = float(rng.uniform(0.25, 0.9))
        gliders.append(
            {
                "id": gid,
                "status": "ok",
                "ended_at_s": None,
                "airborne_s": DURATION_S,
                "thermal_climb_s": round(climb),
                "engine_s": round(engine),
                "battery_used_wh": 50.0 * (1.0 - left),
                "battery_remaining_frac": left,
                "updrafts_detected": int(rng.integers(0, 4)),
                "updrafts_exploited": int(rng.integers(0, 2)),
                "targets_detected_unique": int(rng.integers(3, 12)),
                "thermal_gain_m": round(0.8 * climb),
                "strong_climb_s": round(0.5 * climb),
            }
        )
    detected = int(rng.integers(1, 6))
    return {
        "status": "ok",
        "scenario": "quick",
        "strategy": strategy,
        "reads_truth": strategy == "oracle",
        "seed": seed,
        "n_gliders": n,
        "duration_s": DURATION_S,
        "fdm_hz": 120,
        "fdm_steps": int(n * DURATION_S * 120),
        "wall_s": float(rng.uniform(5.0, 20.0)),
        "updrafts_spawned": 10,
        "targets_spawned": 30,
        "F1": float(rng.uniform(10.0, 40.0) * skill),
        "F2": 1.0,  # every glider above its reserve all along: a constant panel
        "F3": float(rng.uniform(-20.0, 300.0) * skill),
        "targets_detected_unique": int(rng.integers(5, 25) * skill),
        "updrafts_detected": detected,
        "updrafts_exploited": int(rng.integers(0, detected + 1)),
        "constraints": {
            "network_connected_frac": float(rng.uniform(0.6, 1.0)),
            "fov_overlap_frac": float(rng.uniform(0.0, 0.5)),
            "min_separation_m": float(10.0 ** rng.uniform(0.3, 3.0)),
            "separation_violations": 0,
            "no_fly_glider_s": 0.0,
            "turn_rate_violation_glider_s": 0,
            "lift_messages_delivered": 0,
        },
        "gliders": gliders,
    }


def _make_campaign(out: Path) -> Path:
    spec = CampaignSpec(QUICK, FLEET, STRATEGIES, SEEDS, DURATION_S / 3600.0, out)
    _prepare_folder(spec, resume=False, executor="process")
    scenario_text = dump_scenario(load_scenario(QUICK))
    rng = np.random.default_rng(20240611)
    records = []
    for task in spec.tasks():
        task.run_dir.mkdir(parents=True)
        if task.run_id == FAILED:
            write_json(task.run_dir / "error.json", {"run_id": task.run_id, "error": "boom"})
            records.append(RunRecord.failed(task, "RuntimeError: boom", 1.0))
            continue
        s = _summary(task.strategy, task.n_gliders, task.seed, rng)
        write_json(task.run_dir / "summary.json", s)
        (task.run_dir / "scenario.toml").write_text(scenario_text, encoding="utf-8")
        several = int(rng.integers(0, 4))
        records.append(
            RunRecord.from_summary(task, Summary.from_dict(s), targets_seen_by_several=several)
        )
    _write_results(out, records)
    return out


@pytest.fixture(scope="module")
def campaign(tmp_path_factory) -> Path:
    return _make_campaign(tmp_path_factory.mktemp("campaign") / "camp")


@pytest.fixture(scope="module")
def reported(campaign) -> Path:
    """The campaign reported through `skysurf report` (its entry point, in this process): the
    tests below read the figures and the page the command wrote."""
    r = cli_in_process("report", str(campaign))
    assert r.returncode == 0, r.stderr
    assert str(campaign / REPORT_DIR / "report.md") in r.stdout
    return campaign


@pytest.fixture(scope="module")
def data(campaign) -> cr.CampaignData:
    return cr.load_campaign_data(campaign)


def _expected(campaign: Path, metric: cr.MetricSpec) -> pd.DataFrame:
    """strategy, n_gliders, value of a metric straight from the run folders' summaries."""
    rows = []
    for path in sorted((campaign / "runs").glob("*/summary.json")):
        s = json.loads(path.read_text())
        flat = {k: v for k, v in s.items() if not isinstance(v, dict | list)}
        flat.update(s["constraints"])
        items = [flat] if metric.level is cr.Level.RUN else [dict(flat, **g) for g in s["gliders"]]
        for item in items:
            frame = pd.DataFrame([item])
            rows.append((s["strategy"], s["n_gliders"], float(metric.value(frame).iloc[0])))
    return pd.DataFrame(rows, columns=["strategy", "n_gliders", "value"])


def _box_x(patch: PathPatch) -> tuple[float, float]:
    xs = patch.get_path().vertices[:, 0]
    return float(xs.min()), float(xs.max())


def _yspan(ax, lo: float, hi: float) -> float:
    y0, y1 = ax.get_ylim()
    if ax.get_yscale() == "log":
        lo, hi, y0, y1 = (math.log10(v) for v in (lo, hi, y0, y1))
    return _span((lo, hi), (y0, y1))


# --------------------------------------------------------------------------------------------
# the report folder and its page
# --------------------------------------------------------------------------------------------


def test_every_figure_is_a_nontrivial_png_and_the_tables_are_refreshed(reported):
    out = reported / REPORT_DIR
    for spec in cr.CAMPAIGN_FIGURES:
        png = out / f"{spec.stem}.png"
        data = png.read_bytes()
        assert data[:8] == PNG_SIGNATURE, png.name
        assert len(data) > 20_000, (png.name, len(data))
        rgb = mpimg.imread(png)
        assert rgb.shape[0] > 300 and rgb.shape[1] > 800
        assert _ink_fraction(rgb) > 0.04, png.name
    assert not list(out.glob(".*.tmp"))
    for name in TABLES:
        assert (reported / "tables" / f"{name}.csv").is_file()
        assert (reported / "tables" / f"{name}.md").is_file()


def test_every_metric_of_the_brief_has_a_panel():
    panels = [k for spec in cr.CAMPAIGN_FIGURES for k in spec.metrics]
    assert len(panels) == len(set(panels)) and set(panels) == set(cr.METRICS)
    for key in (
        "targets_detected_unique",
        "thermal_climb_min",
        "motor_min",
        "updrafts_detected",
        "updrafts_exploited",
        "battery_remaining_pct",
        "F1",
        "F2",
        "F3",
        "network_connected_pct",
        "min_separation_m",
    ):
        assert key in panels


class _Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs: list[str] = []
        self.tables = 0
        self.text: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.imgs.append(dict(attrs)["src"])
        self.tables += tag == "table"

    def handle_data(self, data):
        self.text.append(data)


def test_the_page_links_every_figure_and_holds_the_papers_tables(reported):
    out = reported / REPORT_DIR
    md = (out / "report.md").read_text(encoding="utf-8")
    for spec in cr.CAMPAIGN_FIGURES:
        assert f"]({spec.stem}.png)" in md and spec.caption in md
    p = _Collect()
    p.feed((out / "report.html").read_text(encoding="utf-8"))
    p.close()
    assert p.imgs == [f"{spec.stem}.png" for spec in cr.CAMPAIGN_FIGURES]
    assert all((out / src).is_file() for src in p.imgs)
    text = "".join(p.text)
    # the paper's tables, section by section, with the same cells as tables/<name>.md
    for name in TABLES:
        table_md = (reported / "tables" / f"{name}.md").read_text(encoding="utf-8")
        for line in table_md.splitlines():
            if line.startswith("### "):
                assert line[4:] in md and line[4:] in text, line
            elif line.startswith("| ") and not line.startswith("| gliders"):
                # same cells; the oracle's column is relabelled, not moved
                assert line in md, line
    from skysurf.experiments.tables import SECTIONS

    assert p.tables == 1 + sum(len(v) for v in SECTIONS.values())  # summary + the paper's
    # the failed run is named and left out
    assert FAILED in md and "1 failed" in md and "35 of 36 runs finished" in md
    row = next(ln for ln in md.splitlines() if ln.startswith("| proposed-rho1 | 4 |"))
    assert row.split("|")[3].strip() == "3" and row.split("|")[4].strip() == "1"


def test_the_summary_row_carries_the_campaign_means(reported, campaign):
    md = (reported / REPORT_DIR / "report.md").read_text(encoding="utf-8")
    runs = pd.read_parquet(campaign / "runs.parquet")
    cell = runs[(runs.strategy == "oracle") & (runs.n_gliders == 3)]
    row = next(ln for ln in md.splitlines() if ln.startswith("| oracle (upper bound) | 3 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert (
        cells[4] == f"{cell.F1.mean():.2f}"
        and cells[7] == f"{cell.targets_detected_unique.mean():.1f}"
    )
    exp = _expected(campaign, cr.METRICS["min_separation_m"])
    sep = exp[(exp.strategy == "oracle") & (exp.n_gliders == 3)].value.min()
    assert cells[-1] == f"{sep:.1f}"


# --------------------------------------------------------------------------------------------
# the figures: each box is its cell's data; the data cover the axes
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("spec", cr.CAMPAIGN_FIGURES, ids=lambda s: s.stem)
def test_every_box_is_its_cells_data_and_the_boxes_cover_the_axes(spec, data, campaign):
    fig = cr.box_figure(data, spec)
    for key in spec.metrics:
        metric = cr.METRICS[key]
        exp = _expected(campaign, metric)
        (ax,) = [a for a in fig.axes if a.get_gid() == f"panel-{key}"]
        assert ax.get_xlim() == pytest.approx((-0.5, len(FLEET) - 0.5))
        xs: list[float] = []
        for s in STRATEGIES:
            for n in FLEET:
                want = np.sort(exp[(exp.strategy == s) & (exp.n_gliders == n)].value.to_numpy())
                tag = f"{key}-{s}-{n}"
                (box,) = _by_gid(fig, f"box-{tag}")
                (median,) = _by_gid(fig, f"median-{tag}")
                (points,) = _by_gid(fig, f"points-{tag}")
                got = np.sort(np.asarray(points.get_offsets())[:, 1])
                np.testing.assert_allclose(got, want, rtol=1e-12)
                np.testing.assert_allclose(median.get_ydata(), np.median(want), rtol=1e-12)
                n_per_cell = (3 if (s, n) == ("proposed-rho1", 4) else 4) * (
                    n if metric.level is cr.Level.GLIDER else 1
                )
                assert len(want) == n_per_cell  # the failed run is left out
                xs += _box_x(box)
        assert _span((min(xs), max(xs)), ax.get_xlim()) > 0.8
        v = exp.value
        if v.max() > v.min():
            assert _yspan(ax, v.min(), v.max()) > 0.75, key
        else:  # a constant sits inside the axis and the title says so
            y0, y1 = ax.get_ylim()
            assert y0 < v.iloc[0] < y1 and "in every run" in ax.get_title(loc="left")
        assert ax.get_ylim()[0] >= (metric.lo_bound or -np.inf) - 0.05 * np.ptp(ax.get_ylim())
        assert _axes_ink(fig, ax) > 0.02, key
    assert fig.axes[-1].get_xlabel() == "fleet size (gliders)"
    assert [t.get_text() for t in fig.axes[-1].get_xticklabels()] == [str(n) for n in FLEET]


def test_the_oracle_stands_beside_the_others_marked_as_the_bound(data):
    spec = cr.CAMPAIGN_FIGURES[0]
    fig = cr.box_figure(data, spec)
    key = spec.metrics[0]
    for n in FLEET:
        centres = {s: np.mean(_box_x(_by_gid(fig, f"box-{key}-{s}-{n}")[0])) for s in STRATEGIES}
        assert max(centres, key=centres.get) == "oracle"  # at the end of its fleet group
        (oracle,) = _by_gid(fig, f"box-{key}-oracle-{n}")
        (other,) = _by_gid(fig, f"box-{key}-proposed-rho1-{n}")
        assert oracle.get_hatch() and not other.get_hatch()
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert labels == ["proposed-rho1", "non-cooperative", "oracle (upper bound)"]


def test_the_battery_panel_draws_the_reserve(data):
    spec = next(s for s in cr.CAMPAIGN_FIGURES if s.stem == "box_battery")
    fig = cr.box_figure(data, spec)
    ax = fig.axes[0]
    reserve = 100.0 * load_scenario(QUICK).soaring.reserve_frac
    assert data.reserve_pct == pytest.approx(reserve)
    assert any(np.allclose(ln.get_ydata(), reserve) for ln in ax.get_lines() if not ln.get_gid())
    assert ax.get_ylim()[0] < reserve


def test_the_separation_panel_draws_r_safe(data):
    spec = next(s for s in cr.CAMPAIGN_FIGURES if s.stem == "box_constraints")
    fig = cr.box_figure(data, spec)
    (ax,) = [a for a in fig.axes if a.get_gid() == "panel-min_separation_m"]
    r_safe = load_scenario(QUICK).soaring.r_safe_m
    assert data.r_safe_m == pytest.approx(r_safe)
    lines = [ln for ln in ax.get_lines() if not ln.get_gid()]
    texts = [t.get_text() for t in ax.texts]
    drawn = any(np.allclose(ln.get_ydata(), r_safe) for ln in lines)
    assert drawn or any("R_safe" in t and "below" in t for t in texts)
    assert any(f"R_safe {r_safe:g} m" in t for t in texts)


# --------------------------------------------------------------------------------------------
# where the constraints come from; folders that are not campaigns
# --------------------------------------------------------------------------------------------


def test_constraints_come_from_the_run_summaries_unless_the_aggregate_has_them(campaign, tmp_path):
    # the campaign writes them flattened into runs.parquet; without the columns (an older
    # campaign), the report reads each run's summary.json
    older = tmp_path / "older"
    shutil.copytree(campaign, older, ignore=shutil.ignore_patterns(REPORT_DIR))
    runs = pd.read_parquet(older / "runs.parquet")
    assert "min_separation_m" in runs and "network_connected_frac" in runs
    cols = ["network_connected_frac", "fov_overlap_frac", "min_separation_m"]
    runs.drop(columns=[c for c in cols if c in runs]).to_parquet(older / "runs.parquet")
    d = cr.load_campaign_data(older)
    exp = _expected(campaign, cr.METRICS["network_connected_pct"])
    got = d.values(cr.METRICS["network_connected_pct"])
    np.testing.assert_allclose(np.sort(got.value), np.sort(exp.value))
    # a flattened column in runs.parquet wins over the run folder
    copy = tmp_path / "camp"
    shutil.copytree(campaign, copy)
    runs = pd.read_parquet(copy / "runs.parquet")
    runs["min_separation_m"] = 123.0
    runs.to_parquet(copy / "runs.parquet", index=False)
    vals = cr.load_campaign_data(copy).values(cr.METRICS["min_separation_m"])
    assert (vals.value == 123.0).all()


def test_a_campaign_without_constraints_says_so_in_the_panel(campaign, tmp_path):
    copy = tmp_path / "camp"
    shutil.copytree(campaign, copy, ignore=shutil.ignore_patterns(REPORT_DIR))
    for path in (copy / "runs").glob("*/summary.json"):
        s = json.loads(path.read_text())
        s.pop("constraints")
        path.write_text(json.dumps(s))
    runs = pd.read_parquet(copy / "runs.parquet")
    cols = ["network_connected_frac", "fov_overlap_frac", "min_separation_m"]
    runs.drop(columns=[c for c in cols if c in runs]).to_parquet(copy / "runs.parquet")
    spec = next(s for s in cr.CAMPAIGN_FIGURES if s.stem == "box_constraints")
    fig = cr.box_figure(cr.load_campaign_data(copy), spec)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert sum("not recorded" in t for t in texts) == 3
    assert not _by_gid(fig, "box-")


def test_write_report_refuses_a_folder_that_is_neither(tmp_path):
    from skysurf.errors import InputError

    with pytest.raises(InputError, match=r"campaign\.json.*") as info:
        write_report(tmp_path)
    assert "summary.json" in str(info.value) and str(tmp_path) in str(info.value)


def test_the_cli_reports_a_campaign_and_rejects_other_folders_in_one_line(reported, tmp_path):
    """The report of the module's campaign came through the CLI (the `reported` fixture); a
    folder that is neither a run nor a campaign is one line, exit 2."""
    assert len(list((reported / REPORT_DIR).glob("box_*.png"))) == len(cr.CAMPAIGN_FIGURES)
    r = cli_in_process("report", str(tmp_path / "nothing"))
    assert r.returncode == 2 and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and "campaign folder" in r.stderr
