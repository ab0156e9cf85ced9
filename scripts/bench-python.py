#!/usr/bin/env python3
"""The Python binding's speed, measured (not a test: the figures depend on the machine).

1. One flight of the manual rocket from Python (`deck.fly()`) against the same flight in a
   Rust loop in the same process (`Prepared::fly`, no Python between flights): the binding's
   overhead, full and fast. The aim is at most 1.5x.
2. A 20,000-run study from Python (`skyaero.dispersion`), in flights per second. The aim is at
   least 4,500 flights/s on two cores.

    python scripts/bench-python.py [--runs 20000] [--flights 200]

Run it on an otherwise idle machine: another build on the same cores halves the figures.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import skyaero

ROOT = Path(__file__).resolve().parents[1]


def per_flight(fly, n: int) -> float:
    """Median over five batches of the seconds per call."""
    batches = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(n):
            fly()
        batches.append((time.perf_counter() - t) / n)
    return statistics.median(batches)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=20_000)
    p.add_argument("--flights", type=int, default=200)
    a = p.parse_args()
    deck = skyaero.read(ROOT / "samples" / "manual-single-stage.xlsx")
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.2f}")
    for fast in (False, True):
        n = a.flights * (10 if fast else 1)
        deck.fly(fast)  # warm
        rust = statistics.median(deck._time_flights(n, fast) for _ in range(5))
        python = per_flight(lambda: deck.fly(fast), n)
        kind = "fast" if fast else "full"
        print(f"one {kind} flight: Python {python * 1e3:.3f} ms, Rust in-process {rust * 1e3:.3f} ms, "
              f"ratio {python / rust:.2f}x")
    python_with_results = per_flight(lambda: deck.fly().solution, a.flights)
    print(f"one full flight with its Solution as numpy arrays: {python_with_results * 1e3:.3f} ms")

    uncertainties = ROOT / "samples" / "manual-uncertainties.toml"
    skyaero.dispersion(deck, 500, uncertainties=uncertainties, seed=1)  # warm
    t = time.perf_counter()
    study = skyaero.dispersion(deck, a.runs, uncertainties=uncertainties, seed=1)
    took = time.perf_counter() - t
    flights = len(study) * study.flights_per_run
    print(f"{a.runs:,}-run study from Python: {took:.2f} s, {flights / took:,.0f} flights/s "
          f"({study.statistics['runs']['failed']} failed)")


if __name__ == "__main__":
    main()
