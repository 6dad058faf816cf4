"""The polar's disk cache: bit for bit the flown polar, keyed by everything it depends on,
safe when several workers miss it at once."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import asdict

import pytest

from skysurf.autopilot.polar import fly_polar
from skysurf.autopilot.polar_cache import (
    ENV,
    airframe_hash,
    cache_dir,
    cached_polar,
    polar_from_dict,
    polar_key,
)
from skysurf.fdm.airframe import resolve_airframe

SHORT = {"settle_s": 10.0, "measure_s": 5.0}  # a cheap polar: the cache does not care


def test_cache_folder_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(ENV, str(tmp_path))
    assert cache_dir() == tmp_path / "polars"
    monkeypatch.setenv(ENV, "off")
    assert cache_dir() is None
    monkeypatch.delenv(ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "skysurf" / "polars"


def test_key_changes_with_the_airframe_the_rate_and_the_parameters(airframe_copy):
    a = resolve_airframe(airframe_copy())
    key = polar_key(a, 120, SHORT)
    assert polar_key(a, 120, dict(SHORT)) == key
    assert polar_key(a, 240, SHORT) != key
    assert polar_key(a, 120, {**SHORT, "settle_s": 11.0}) != key
    h = airframe_hash(a.folder)
    toml = a.folder / "airframe.toml"
    toml.write_text(toml.read_text() + "\n")  # one byte more in any file
    assert airframe_hash(a.folder) != h
    assert polar_key(a, 120, SHORT) != key
    edited = airframe_hash(a.folder)
    (a.folder / ".swap").write_text("editor litter")  # hidden files do not count
    assert airframe_hash(a.folder) == edited


@pytest.mark.flight
def test_cached_polar_is_the_flown_one_bit_for_bit(monkeypatch, tmp_path):
    monkeypatch.setenv(ENV, str(tmp_path))
    af = resolve_airframe(None)
    first, hit1 = cached_polar(af, fdm_hz=120, **SHORT)
    again, hit2 = cached_polar(af, fdm_hz=120, **SHORT)
    assert (hit1, hit2) == (False, True)
    flown = fly_polar(af, fdm_hz=120, **SHORT)
    assert json.dumps(asdict(again)) == json.dumps(asdict(flown)) == json.dumps(asdict(first))
    assert polar_from_dict(json.loads(json.dumps(asdict(flown)))) == again
    entry = next((tmp_path / "polars").glob("*.json"))
    entry.write_text('{"samples": [')  # damaged (a disk full, a foreign file): flown again
    mended, hit3 = cached_polar(af, fdm_hz=120, **SHORT)
    assert not hit3 and asdict(mended) == asdict(flown)
    assert polar_from_dict(json.loads(entry.read_text())) == mended


_WORKER = """
import sys
from skysurf.autopilot.polar_cache import cached_polar
from skysurf.fdm.airframe import resolve_airframe
polar, hit = cached_polar(resolve_airframe(None), fdm_hz=60, settle_s=10.0, measure_s=5.0)
print(int(hit), repr(polar.best_ld))
"""


@pytest.mark.flight
def test_concurrent_workers_fly_it_once(monkeypatch, tmp_path):
    monkeypatch.setenv(ENV, str(tmp_path))
    procs = [
        subprocess.Popen([sys.executable, "-c", _WORKER], stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300)[0].split() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert sorted(o[0] for o in outs) == ["0", "1"]  # one flew it, the other read it
    assert outs[0][1] == outs[1][1]
    assert len(list((tmp_path / "polars").glob("*.json"))) == 1
