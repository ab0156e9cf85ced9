"""Fly the manual's rocket and plot its trajectory with matplotlib.

    python examples/python/fly_and_plot.py [WORKBOOK] [-o trajectory.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import skyaero

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("workbook", nargs="?", default=ROOT / "samples" / "manual-single-stage.xlsx")
    p.add_argument("-o", "--output", default="trajectory.png")
    a = p.parse_args()

    deck = skyaero.read(a.workbook)
    run = deck.fly()
    s = run.solution
    print(f"apogee {run.apogee.altitude_ft:,.0f} ft MSL at {run.apogee.time_s:.1f} s")
    print(f"impact {run.predicted_impact.downrange_ft:,.0f} ft downrange at {run.predicted_impact.predicted_time_s:.1f} s")
    for w in run.warnings:
        print(f"warning [{w.code}]: {w.message}")

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
    left.plot(s["range_ft"], s["altitude_ft"], color="tab:blue")
    for e in run.events:
        if e.event in ("burnout_1", "apogee", "main_deploy", "max_q"):
            left.plot(e.range_ft, e.altitude_ft, "o", color="tab:red")
            left.annotate(e.event, (e.range_ft, e.altitude_ft), textcoords="offset points", xytext=(5, 5))
    left.set_xlabel("range (ft)")
    left.set_ylabel("altitude (ft MSL)")
    left.set_title("altitude vs range")
    left.grid(True)

    right.plot(s["talo_s"], s["altitude_ft"], color="tab:blue", label="altitude (ft)")
    right.set_xlabel("time after lift-off (s)")
    right.set_ylabel("altitude (ft MSL)")
    twin = right.twinx()
    twin.plot(s["talo_s"], s["velocity_fps"], color="tab:orange", label="velocity (ft/s)")
    twin.set_ylabel("air-relative velocity (ft/s)")
    right.set_xscale("log")
    right.set_title("altitude and velocity vs time")
    right.grid(True)
    fig.suptitle(deck.title or Path(a.workbook).stem)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
