"""One bare FDM of a variant of the airframe, stepped N times: to count instructions per step.

Meant to run under callgrind, collecting inside JSBSim's step only, so that imports and
loading do not count and the count does not depend on the machine's load:

    valgrind --tool=callgrind --toggle-collect='JSBSim::FGFDMExec::Run()' \\
        python tools/ir_step.py VARIANT [--hz 120] [--steps 3000]

Variants of a copy of the bundled airframe folder:

- ``full``: as bundled (every channel every frame);
- ``execN``: the outer loops' channels (heading-hold, altitude-hold, airspeed-on-pitch,
  airspeed-on-throttle) with ``execrate="N"``;
- ``no_ap``: without its ``ap_*`` systems (the aerodynamic floor).

callgrind's "Collected" line divided by the steps is the instructions per step.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_mission import floor_fdm, stripped_copy

from skysurf.fdm.airframe import resolve_airframe

OUTER = {
    "ap_heading": ("heading-hold",),
    "ap_altitude": ("altitude-hold",),
    "ap_airspeed": ("airspeed-on-pitch", "airspeed-on-throttle"),
}


def variant_folder(variant: str, into: Path) -> Path:
    src = resolve_airframe(None).folder
    if variant == "no_ap":
        return stripped_copy(src, into)
    dst = into / src.name
    shutil.copytree(src, dst)
    if variant.startswith("exec"):
        n = int(variant[4:])
        for stem, channels in OUTER.items():
            path = dst / "Systems" / f"{stem}.xml"
            text = path.read_text()
            for ch in channels:
                text, k = re.subn(
                    f'<channel name="{ch}">', f'<channel name="{ch}" execrate="{n}">', text
                )
                if k != 1:
                    raise SystemExit(f"{path}: channel {ch} not found")
            path.write_text(text)
    elif variant != "full":
        raise SystemExit(f"unknown variant {variant!r}: full, execN or no_ap")
    return dst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("variant")
    ap.add_argument("--hz", type=int, default=120)
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        fdm = floor_fdm(variant_folder(args.variant, Path(tmp)), args.hz)
        for _ in range(args.steps):
            fdm.run()
        t_s, alt_m = fdm["simulation/sim-time-sec"], fdm["position/h-sl-meters"]
        print(f"{args.variant}: t {t_s:.3f} s, alt {alt_m:.2f} m")


if __name__ == "__main__":
    main()
