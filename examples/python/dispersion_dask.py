"""A dispersion study on a Dask LocalCluster (100,000 runs by default) and a map of the impacts
with the 1σ, 2σ and 3σ ellipses.

    python examples/python/dispersion_dask.py [--runs 100000] [--workers 2] [-o impacts.png]

On a real cluster, give the scheduler's address instead: --scheduler tcp://host:8786.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from dask.distributed import Client, LocalCluster

import skyaero
import skyaero.dask

ROOT = Path(__file__).resolve().parents[2]


def ellipse_outline(e: dict, centre: dict, n: int = 200) -> "tuple[np.ndarray, np.ndarray]":
    t = np.linspace(0, 2 * np.pi, n)
    a, b = e["semi_major_ft"] * np.cos(t), e["semi_minor_ft"] * np.sin(t)
    th = np.radians(e["orientation_deg"])
    x = centre["downrange_ft"] + a * np.cos(th) - b * np.sin(th)
    y = centre["crossrange_ft"] + a * np.sin(th) + b * np.cos(th)
    return x, y


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("workbook", nargs="?", default=ROOT / "samples" / "manual-single-stage.xlsx")
    p.add_argument("--uncertainties", default=ROOT / "samples" / "manual-uncertainties.toml")
    p.add_argument("--runs", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--shards", type=int, default=8)
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("-o", "--output", default="impacts.png")
    a = p.parse_args()

    deck = skyaero.read(a.workbook)
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        started = time.perf_counter()
        study = skyaero.dask.dispersion(
            deck, a.runs, client, shards=a.shards, uncertainties=a.uncertainties, seed=a.seed
        )
        took = time.perf_counter() - started
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    s = study.statistics
    flights = len(study) * study.flights_per_run
    print(f"{len(study):,} runs in {took:.1f} s ({flights / took:,.0f} flights/s), {s['runs']['failed']} failed")
    print(f"mean impact {s['mean_impact']['downrange_ft']:,.0f} ft downrange, {s['mean_impact']['crossrange_ft']:,.0f} ft crossrange")
    for e in s["ellipses"]:
        print(f"{e['sigma']:.0f}σ ellipse: {e['semi_major_ft']:,.0f} × {e['semi_minor_ft']:,.0f} ft")
    print(f"apogee median {s['apogee_percentiles']['p50_ft']:,.0f} ft")
    h = study.hazard
    print(f"keep-out radius ({h['containment']['share']:.1%} of the impacts): {h['containment']['radius_ft']:,.0f} ft")
    print(f"impact speed p99 {h['impact_speed']['p99_fps']:,.1f} ft/s, energy p99 {h['impact_energy']['p99_j']:,.0f} J")

    fig, ax = plt.subplots(figsize=(8, 8))
    ok = study.ok
    ax.scatter(study.crossrange_ft[ok], study.downrange_ft[ok], s=1, alpha=0.3, color="tab:blue", label="impacts")
    for e, colour in zip(s["ellipses"], ("tab:green", "tab:orange", "tab:red")):
        x, y = ellipse_outline(e, s["mean_impact"])
        ax.plot(y, x, color=colour, label=f"{e['sigma']:.0f}σ ({e['probability']:.0%})")
    ax.plot(0, 0, "k^", label="launcher")
    ax.set_xlabel("crossrange (ft, right of the azimuth)")
    ax.set_ylabel("downrange (ft)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True)
    ax.legend(loc="best")
    ax.set_title(f"{len(study):,} impacts, seed {study.seed}")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
