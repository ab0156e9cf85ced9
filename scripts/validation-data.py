#!/usr/bin/env python3
"""Copies the validation flights' source data into samples/validation/data/ (run once; the
output is committed, so builds and tests never read the shared data folder).

    scripts/validation-data.py /path/to/flights   # the folder holding flights.json and data/

flights.json (extracted from RocketPy's docs/examples notebooks) and every small motor and drag
file it names are copied unchanged, at the same relative paths. Flight logs are reduced to two
columns, time_s and altitude_agl_m, at most one sample every 0.5 s, so that no file exceeds
1 MB (two raw logs are 1.9 and 2.6 MB). What is dropped from each log is said below.
"""
import csv
import json
import os
import shutil
import sys

SPACING_S = 0.5


def decimate(samples):
    out, last = [], None
    for t, h in samples:
        if last is None or t - last >= SPACING_S - 1e-9:
            out.append((t, h))
            last = t
    return out


def rows(path, skip_header=True):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        if skip_header:
            next(reader)
        for r in reader:
            if r:
                yield [c.strip() for c in r]


def logs(src):
    r = os.path.join(src, "data", "rockets")
    # Bella Lui: notebook uses columns 2 and 3 (time aprox (s), z (m)) of the first 573 rows.
    bella = [(float(x[2]), float(x[3])) for i, x in enumerate(rows(f"{r}/EPFL_Bella_Lui/bella_lui_flight_data_filtered.csv")) if i < 573]
    yield "bella_lui", bella
    # Andromeda: t(s), alt(m).
    yield "andromeda", [(float(x[0]), float(x[3])) for x in rows(f"{r}/andromeda/flight_data.csv")]
    # Astra: GNSS at 1 Hz with repeated times; the first sample of each time is kept.
    astra, seen = [], set()
    for x in rows(f"{r}/astra/flight_data.csv"):
        t = float(x[0])
        if t not in seen:
            seen.add(t)
            astra.append((t, float(x[1])))
    yield "astra", astra
    # Prometheus: AltusMetrum TeleMetrum; 'height' is AGL; samples before lift-off dropped.
    with open(f"{r}/prometheus/2022-06-24-serial-5115-flight-0001-TeleMetrum.csv", newline="") as f:
        reader = csv.reader(f)
        header = [h.strip().lstrip("#") for h in next(reader)]
        ti, hi = header.index("time"), header.index("height")
        prom = [(float(x[ti]), float(x[hi])) for x in reader if x and float(x[ti]) >= 0]
    yield "prometheus", prom
    # Juno III: COTS altimeter; from the glitch row at 30.45 s ('Drogue': 10700.59 m) on the
    # log is garbage, so it is cut there (after apogee at 26.30 s).
    yield "juno_iii", [(float(x[0]), float(x[1])) for x in rows(f"{r}/juno3/cots_altimeter.csv") if float(x[0]) < 30.45]
    # Halcyon: ts, filtered_altitude_AGL; samples before lift-off dropped.
    yield "halcyon", [(float(x[0]), float(x[1])) for x in rows(f"{r}/astg/altimeter_halcyon.csv") if float(x[0]) >= 0]


def main():
    src = sys.argv[1]
    dst = os.path.join(os.path.dirname(__file__), "..", "samples", "validation", "data")
    os.makedirs(dst, exist_ok=True)
    shutil.copy(os.path.join(src, "flights.json"), dst)
    flights = json.load(open(os.path.join(src, "flights.json")))["flights"]
    for flight in flights:
        paths = [flight["motor"]["thrust_source"]]
        for kind in ("power_on", "power_off"):
            if "path" in flight["drag"][kind]:
                paths.append(flight["drag"][kind]["path"])
        for p in paths:
            os.makedirs(os.path.join(dst, os.path.dirname(p)), exist_ok=True)
            shutil.copy(os.path.join(src, p), os.path.join(dst, p))
    os.makedirs(os.path.join(dst, "logs"), exist_ok=True)
    for name, samples in logs(src):
        with open(os.path.join(dst, "logs", f"{name}.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time_s", "altitude_agl_m"])
            for t, h in decimate(samples):
                w.writerow([f"{t:g}", f"{h:.2f}"])


if __name__ == "__main__":
    main()
