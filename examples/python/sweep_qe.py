"""Sweep the launcher's quadrant elevation and plot impact range and apogee against it.

    python examples/python/sweep_qe.py [WORKBOOK] [--from 70 --to 89 --step 1] [-o sweep.png]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import skyaero

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("workbook", nargs="?", default=ROOT / "samples" / "manual-single-stage.xlsx")
    p.add_argument("--from", dest="lo", type=float, default=70.0)
    p.add_argument("--to", dest="hi", type=float, default=89.0)
    p.add_argument("--step", type=float, default=1.0)
    p.add_argument("-o", "--output", default="sweep.png")
    a = p.parse_args()

    deck = skyaero.read(a.workbook)
    qes = np.arange(a.lo, a.hi + a.step / 2, a.step)
    decks = [deck.replace({"initial.quadrant_elevation_deg": float(qe)}) for qe in qes]
    # Each flight releases the GIL, so threads fly in parallel.
    with ThreadPoolExecutor() as pool:
        runs = list(pool.map(lambda d: d.fly(fast=True), decks))
    downrange = np.array([r.predicted_impact.downrange_ft for r in runs])
    apogee = np.array([r.apogee.altitude_ft for r in runs])
    print(" QE (deg)   impact downrange (ft)   apogee (ft MSL)")
    for qe, x, h in zip(qes, downrange, apogee):
        print(f"{qe:9.1f} {x:23,.0f} {h:17,.0f}")

    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(qes, downrange, "o-", color="tab:blue")
    ax.set_xlabel("quadrant elevation (deg)")
    ax.set_ylabel("impact downrange (ft)", color="tab:blue")
    twin = ax.twinx()
    twin.plot(qes, apogee, "s--", color="tab:green")
    twin.set_ylabel("apogee (ft MSL)", color="tab:green")
    ax.grid(True)
    ax.set_title("QE sweep")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
