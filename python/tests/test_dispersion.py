"""Dispersion studies: numpy arrays of every run, the CLI's statistics bit for bit, shards that
merge into the whole, and flights that release the GIL."""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import pytest

import skyaero
from support import MANUAL, UNCERTAINTIES, cli

RUNS = 300
SEED = 7


@pytest.fixture(scope="module")
def study(manual):
    return skyaero.dispersion(manual, RUNS, uncertainties=UNCERTAINTIES, seed=SEED)


def test_every_run_is_a_float64_array_entry(study):
    assert len(study) == RUNS and study.complete
    assert study.run.dtype == np.uint64 and np.array_equal(study.run, np.arange(RUNS))
    assert study.ok.dtype == np.bool_ and study.ok.all()
    for name in skyaero.RUN_COLUMNS:
        column = getattr(study, name)
        assert column.dtype == np.float64 and column.shape == (RUNS,), name
        assert np.isfinite(column).all(), name
    assert study.deltas.shape == (RUNS, len(study.delta_columns)) and study.deltas.dtype == np.float64
    assert "cd_scale" in study.delta_columns
    # The draws are N(0, σ): thrust_scale has σ 0.02.
    i = study.delta_columns.index("thrust_scale")
    assert 0.015 < study.deltas[:, i].std() < 0.025
    assert study.errors == {}
    assert study.shards == [(0, 1)]
    assert study.nominal is not None and study.nominal.apogee.altitude_ft > 10_000


def test_statistics_are_those_of_the_arrays(study):
    s = study.statistics
    assert s["runs"] == {"total": RUNS, "ok": RUNS, "failed": 0}
    assert s["mean_impact"]["downrange_ft"] == pytest.approx(study.downrange_ft.mean(), rel=1e-9)
    assert s["mean_impact"]["crossrange_ft"] == pytest.approx(study.crossrange_ft.mean(), rel=1e-9)
    cov = np.cov(study.downrange_ft, study.crossrange_ft)
    assert s["covariance_ft2"]["downrange_downrange"] == pytest.approx(cov[0, 0], rel=1e-9)
    assert s["covariance_ft2"]["downrange_crossrange"] == pytest.approx(cov[0, 1], rel=1e-9)
    # Nearest-rank percentiles: the ⌈p·n/100⌉-th smallest apogee.
    ordered = np.sort(study.apogee_ft)
    assert s["apogee_percentiles"]["p50_ft"] == ordered[int(np.ceil(0.5 * RUNS)) - 1]
    assert s["apogee_percentiles"]["p99_ft"] == ordered[int(np.ceil(0.99 * RUNS)) - 1]
    assert s["apogee_percentiles"]["min_ft"] == ordered[0]
    assert [e["sigma"] for e in s["ellipses"]] == [1.0, 2.0, 3.0]
    frame = study.to_pandas()
    assert len(frame) == RUNS and "cd_scale" in frame.columns


def test_the_same_as_skyaero_dispersion_bit_for_bit(study, tmp_path):
    out = tmp_path / "study.xlsx"
    done = cli("dispersion", MANUAL, "--uncertainties", UNCERTAINTIES, "--runs", RUNS,
               "--seed", SEED, "-o", out, "--json", "-")
    expected = json.loads(done.stdout)
    for key in ("runs", "mean_impact", "covariance_ft2", "ellipses", "impact_extent",
                "farthest_impact", "apogee_mean_ft", "apogee_percentiles", "failures", "hazard"):
        assert study.statistics[key] == expected[key], key
    assert set(study.statistics) == {k for k in expected if k not in (
        "study", "nominal", "uncertainty_warnings", "scenarios", "workbook", "runs_csv")}
    # The impact energy is that of the weight that lands.
    assert study.statistics["hazard"]["impact_energy"]["p50_ftlbf"] > 0
    # And every run: the runs file's columns.
    import csv

    with open(out.with_suffix(".runs.csv"), newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, rows = rows[0], rows[1:]
    assert len(rows) == RUNS
    column = lambda name: np.array([float(r[header.index(name)]) for r in rows])
    for name, csv_name in (("apogee_ft", "apogee_ft"), ("apogee_time_s", "apogee_time_s"),
                           ("downrange_ft", "impact_downrange_ft"),
                           ("crossrange_ft", "impact_crossrange_ft"),
                           ("impact_time_s", "impact_time_s"), ("impact_speed_fps", "impact_speed_fps")):
        assert np.array_equal(column(csv_name), getattr(study, name)), name
    for i, name in enumerate(study.delta_columns):
        assert np.array_equal(column(name), study.deltas[:, i]), name


def test_shards_merge_into_the_whole_study(manual, study):
    parts = [skyaero.dispersion(manual, RUNS, uncertainties=UNCERTAINTIES, seed=SEED, shard=(k, 3)) for k in (2, 0, 1)]
    assert [len(p) for p in sorted(parts, key=lambda p: p.shards)] == [100, 100, 100]
    assert not parts[0].complete and parts[0].shards == [(2, 3)]
    whole = skyaero.merge(parts)
    assert whole.complete and whole.shards == [(0, 1)]
    assert whole.statistics == study.statistics
    for name in ("run", "ok", *skyaero.RUN_COLUMNS, "deltas"):
        assert np.array_equal(getattr(whole, name), getattr(study, name)), name


def test_merge_refuses_shards_of_other_studies(manual):
    a = skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, seed=1, shard=(0, 2))
    b = skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, seed=2, shard=(1, 2))
    with pytest.raises(ValueError, match="seed"):
        skyaero.merge([a, b])
    with pytest.raises(ValueError, match="twice"):
        skyaero.merge([a, a])


def test_another_seed_gives_other_runs(manual, study):
    other = skyaero.dispersion(manual, RUNS, uncertainties=UNCERTAINTIES, seed=SEED + 1)
    assert not np.array_equal(other.downrange_ft, study.downrange_ft)


def test_uncertainties_as_data(manual):
    model = [{"parameter": "quadrant_elevation", "sigma": 0.5}]
    a = skyaero.dispersion(manual, 50, uncertainties=model, seed=3)
    b = skyaero.dispersion(manual, 50, uncertainties={"uncertainty": model}, seed=3)
    assert a.delta_columns == ["quadrant_elevation_deg"] or len(a.delta_columns) == 1
    assert np.array_equal(a.downrange_ft, b.downrange_ft)
    assert a.downrange_ft.std() > 0


def test_failed_runs_are_nan_and_listed(manual):
    # A QE spread this wide sends some runs past the vertical, which the deck refuses.
    s = skyaero.dispersion(manual, 200, uncertainties=[{"parameter": "quadrant_elevation", "sigma": 10}], seed=1)
    failed = ~s.ok
    assert failed.any() and s.ok.any()
    assert np.isnan(s.apogee_ft[failed]).all() and np.isfinite(s.apogee_ft[s.ok]).all()
    assert set(s.errors) == set(s.run[failed].tolist())
    assert s.statistics["runs"]["failed"] == int(failed.sum())


def test_flying_releases_the_gil(manual):
    # While another thread flies a study, this thread keeps running Python.
    span = {}

    def fly():
        span["start"] = time.perf_counter()
        skyaero.dispersion(manual, 3000, uncertainties=UNCERTAINTIES, seed=1)
        span["end"] = time.perf_counter()

    t = threading.Thread(target=fly)
    ticks = []
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    during = [x for x in ticks if span["start"] + 0.01 < x < span["end"] - 0.01]
    assert span["end"] - span["start"] > 0.05
    assert len(during) > 10
