"""The dynamic-inversion inner loop against wrong derivatives: every derivative the Phoenix's
moment functions read, scaled by +20 % and by -20 % in the plant only (the loop's model keeps
the nominal value), on the five step tests and the three rate doublets.

    python tools/sdre_robustness.py              # markdown table on stdout
    python tools/sdre_robustness.py --factor 1.5 --derivatives Cmde,Clda

Exit 0 when every case meets the step bounds, 1 otherwise.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from skysurf.autopilot.doublet import measure_doublet
from skysurf.autopilot.perturb import perturbed_airframe
from skysurf.autopilot.steps import SPECS, measure_step

MOMENT_DERIVATIVES = (
    "Clbeta",
    "Clp",
    "Clr",
    "Clda",
    "Cm0",
    "Cmalpha",
    "Cmq",
    "Cmalphadot",
    "Cmde",
    "Cnbeta",
    "Cnp",
    "Cnr",
    "Cnda",
    "Cndr",
)


def row(folder: Path | None, label: str) -> tuple[str, bool]:
    cells, ok = [label], True
    for channel in SPECS:
        r = measure_step(channel, folder, inner_loop="sdre")
        ok &= r.ok and abs(r.steady_state_error) <= 0.02 * abs(r.step)
        mark = "" if r.ok else " **out**"
        cells.append(f"{r.settling_time_s:.1f} s / {r.overshoot_pct:.1f} %{mark}")
    for axis in ("p", "q", "r"):
        d = measure_doublet(axis, folder).to_dict()
        cells.append(f"{d['tau_error_pct']:+.0f} % / {d['peak_error_pct']:.0f} %")
    return "| " + " | ".join(cells) + " |", ok


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factor", type=float, default=1.2, help="scale up by this, down by 2 - it")
    ap.add_argument("--derivatives", default=",".join(MOMENT_DERIVATIVES))
    args = ap.parse_args(argv)
    heads = [f"{c} settle / overshoot" for c in SPECS]
    heads += [f"{a} doublet tau / peak error" for a in "pqr"]
    print("| plant | " + " | ".join(heads) + " |")
    print("|---" * (len(heads) + 1) + "|")
    line, all_ok = row(None, "nominal")
    print(line, flush=True)
    for name in args.derivatives.split(","):
        for factor in (args.factor, 2.0 - args.factor):
            with tempfile.TemporaryDirectory() as tmp:
                folder = perturbed_airframe(Path(tmp), name, factor)
                line, ok = row(folder, f"{name} x{factor:g}")
            all_ok &= ok
            print(line, flush=True)
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
