#!/usr/bin/env python3
"""The findings of docs/headland.md: headland width and turn time of the U-turn and the
three-point turn for 2WS and 4WS (in phase: steering.phaseChangeAngle above the lock; opposite
phase beyond the default 200 deg), on a firm soil, the default soil and two soft soils of the
library, at two speeds; the table as Markdown on stdout, every row as CSV and the plot of
docs/figures/headland.png into --out.

    .venv/bin/python scripts/headland_findings.py --out out/headland_findings
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from t4ws import headland

SOILS = (headland.FIRM_SOIL, "clayey_soil_38", "clayey_soil_55", "dry_sand")
SPEEDS = (0.5, 1.0)
#: label -> (mode, tractor overrides)
STEERING = {
    "2WS": ("2WS", {}),
    "4WS in phase": ("4WS", {"steering.phaseChangeAngle": math.radians(500.0)}),
    "4WS opposite phase": ("4WS", {}),
}
MANOEUVRES = ("uTurn", "threePoint")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out") / "headland_findings")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    results = []
    print("| soil | speed [m/s] | steering | turn radius [m] | U-turn width [m] (kinematic) "
          "| U-turn time [s] | three-point width [m] | three-point time [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for soil in SOILS:
        for speed in SPEEDS:
            for label, (mode, over) in STEERING.items():
                rs = {m: headland.headland_turn(soil=soil, mode=mode, manoeuvre=m, speed=speed,
                                                tractor=over) for m in MANOEUVRES}
                for r in rs.values():
                    r.mode = label if label != "2WS" else r.mode
                    results.append(r)
                u, t = rs["uTurn"], rs["threePoint"]
                flag = lambda r: "" if r.completed else " (not completed)"   # noqa: E731
                print(f"| {soil} | {speed:g} | {label} | {u.turn_radius:.2f} | "
                      f"{u.headland_width:.2f} ({u.kinematic_width:.2f}){flag(u)} | "
                      f"{u.turn_time:.1f} | {t.headland_width:.2f}{flag(t)} | {t.turn_time:.1f} |")
    headland.write_csv(args.out / "headland_findings.csv", results)
    # the plot of the README and docs/headland.md: the U-turns on the default soil at 1 m/s
    pick = [r for r in results if r.soil == "clayey_soil_38" and r.speed == 1.0
            and r.manoeuvre == "uTurn" and r.mode in ("2WS", "4WS opposite phase")]
    for r in pick:
        r.mode = "4WS" if r.mode.startswith("4WS") else r.mode
    png = args.out / "headland.png"
    headland.plot(png, pick, 3.0, title="U-turn on the default soil (clayey_soil_38), 1 m/s, "
                                          "working width 1.5 m")
    print(f"\nwrote {args.out / 'headland_findings.csv'}, {png}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
