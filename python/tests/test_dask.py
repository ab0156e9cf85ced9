"""A study on a Dask cluster of two worker processes is the local study, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import skyaero
import skyaero.dask
from support import UNCERTAINTIES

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
