"""ekf sensing flown: one mature 3 m/s, 80 m thermal (mature_thermal.toml in calm air with the
ideal vario), measured with the detection tool; and the tool's definitions on the run."""

from __future__ import annotations

import tomllib

import tomli_w

from skysurf.analysis.lift_detection import detection_counts, encounters, firings
from skysurf.cli import main
from skysurf.config.loader import bundled_scenarios_dir
from skysurf.runfolder import RunFolder


def _fly(tmp_path, sensing: str) -> RunFolder:
    data = tomllib.loads((bundled_scenarios_dir() / "mature_thermal.toml").read_text())
    data["atmosphere"]["turbulence"] = "none"
    data["vario"]["instrument"] = False
    data["duration_h"] = 0.05
    path = tmp_path / f"{sensing}.toml"
    path.write_text(tomli_w.dumps(data))
    out = tmp_path / sensing
    args = ["run", str(path), "--sensing", sensing, "--out", str(out), "--quiet"]
    assert main(args) == 0
    return RunFolder.open(out)


def test_ekf_detects_centres_within_45_s_and_climbs_at_least_as_the_papers_law(tmp_path):
    runs = {s: _fly(tmp_path, s) for s in ("paper", "ekf")}
    counts = {s: detection_counts(r) for s, r in runs.items()}
    ekf, paper = counts["ekf"], counts["paper"]
    assert runs["ekf"].scenario.soaring.sensing == "ekf"
    assert ekf.encounters == 1 and ekf.detected == 1 and ekf.false_alarms == 0
    assert paper.encounters == 1 and paper.detected == 1 and paper.false_alarms == 0
    assert ekf.centring_s and ekf.centring_s[0] <= 45.0
    assert ekf.climbs_mps[0] >= paper.climbs_mps[0]
    tel = runs["ekf"].telemetry
    (start, end), fired = encounters(tel, 1.0)[0], firings(runs["ekf"].events, 1)
    assert start <= fired[0] <= start + 10.0 and end > start + 5.0
