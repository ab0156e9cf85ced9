"""A study on a Dask cluster of two worker processes is the local study and `skyaero
dispersion`'s, bit for bit: the same runs and the same statistics."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

import skyaero
import skyaero.dask
from support import SAMPLES, UNCERTAINTIES, cli

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_study_is_the_local_study(client, manual):
    local = skyaero.dispersion(manual, 500, uncertainties=UNCERTAINTIES, seed=11)
    remote = skyaero.dask.dispersion(manual, 500, client, shards=4, uncertainties=UNCERTAINTIES, seed=11)
    assert remote.complete and remote.shards == [(0, 1)]
    assert remote.statistics == local.statistics
    for name in ("run", "ok", *skyaero.RUN_COLUMNS, "deltas"):
        assert np.array_equal(getattr(remote, name), getattr(local, name)), name
    assert remote.summary() == local.summary()
    assert remote.nominal is not None
    assert remote.nominal.apogee == local.nominal.apogee


def test_the_shards_ran_on_the_workers(client, manual):
    def where(_):
        import os

        return os.getpid()

    import os

    pids = set(client.gather(client.map(where, range(8), pure=False)))
    assert os.getpid() not in pids
    study = skyaero.dask.dispersion(manual, 40, client, uncertainties=UNCERTAINTIES, seed=2)
    assert study.complete and len(study) == 40


def test_dask_study_is_skyaero_dispersions(client, tmp_path):
    # Two scenarios, a booster, hazard figures and failed runs (the model varies the dart's
    # propellant about 0 lb): everything `dispersion --json` and its runs file give.
    dart = SAMPLES / "two-stage-dart.xlsx"
    runs, seed = 300, 21
    remote = skyaero.dask.dispersion(skyaero.read(dart), runs, client, shards=5, uncertainties=UNCERTAINTIES,
                                     seed=seed, scenario=["ballistic", "nominal"], radius_ft=[4000, 8000],
                                     ceiling_ft=9000)
    out = tmp_path / "study.xlsx"
    done = cli("dispersion", dart, "--uncertainties", UNCERTAINTIES, "--runs", runs, "--seed", seed,
               "--scenario", "ballistic,nominal", "--radius", "4000,8000", "--ceiling-ft", 9000,
               "-o", out, "--json", "-", check=False)
    assert done.returncode == 1, done.stderr  # some runs failed
    expected = json.loads(done.stdout)
    got = remote.summary()
    assert got["scenarios"] == expected["scenarios"]
    assert got["study"] == expected["study"]
    for key, value in remote.statistics.items():
        assert value == expected[key], key
    assert expected["runs"]["failed"] > 0
    with open(out.with_suffix(".runs.csv"), newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    header, rows = rows[0], rows[1:]
    value = lambda r, name: float(r[header.index(name)]) if r[header.index(name)] else math.nan
    for name in remote.scenarios:
        sc = remote.scenario(name)
        mine = [r for r in rows if r[header.index("scenario")] == name]
        assert [int(r[0]) for r in mine] == sc.run.tolist()
        for col, csv_name in (("apogee_ft", "apogee_ft"), ("downrange_ft", "impact_downrange_ft"),
                              ("crossrange_ft", "impact_crossrange_ft"), ("impact_speed_fps", "impact_speed_fps"),
                              ("impact_energy_ftlbf", "impact_energy_ftlbf")):
            column = np.array([value(r, csv_name) for r in mine])
            assert np.array_equal(column, getattr(sc, col), equal_nan=True), (name, col)
        booster = np.array([value(r, "stage1_booster_downrange_ft") for r in mine])
        assert np.array_equal(booster, sc.boosters[0].downrange_ft, equal_nan=True), name
        for i, d in enumerate(remote.delta_columns):
            assert np.array_equal(np.array([value(r, d) for r in mine]), remote.deltas[:, i]), d
