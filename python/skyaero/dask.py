"""Dispersion studies on a Dask cluster: the study's shards flown on the workers, merged here.

The runs are a pure function of (deck, uncertainties, seed, run index), so a study split into
shards over any number of workers merges into exactly the study flown on one machine.
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

from ._api import Deck
from ._study import Study, Uncertainties, _fly, _model

__all__ = ["dispersion"]


def _shard(deck: Deck, runs: int, model: str, seed: int, shard: Tuple[int, int], exact: bool) -> Study:
    # On a worker: the model travels as text, so the worker needs none of the client's files.
    return _fly(deck, runs, model, "uncertainties=", seed, shard, exact)


def dispersion(
    deck: Deck,
    runs: int,
    client: Any,
    shards: Optional[int] = None,
    uncertainties: Uncertainties = None,
    seed: int = 1,
    exact: bool = False,
) -> Study:
    """Fly a dispersion study on the ``dask.distributed`` cluster of ``client``.

    The study is cut into ``shards`` contiguous blocks of runs (default: one per worker
    thread), each flown by :func:`skyaero.dispersion` on a worker with ``shard=(k, shards)``,
    and the results merged in run order: bit for bit the study of one local call with the same
    deck, uncertainties and seed. The nominal run is flown here.
    """
    if shards is None:
        shards = max(1, sum(client.nthreads().values()))
    if not isinstance(deck, Deck):
        raise TypeError(f"deck: expected a skyaero.Deck, found {type(deck).__name__}")
    # Read here (a Dispersion table from the client's workbook, a file of the client's).
    model = _model(deck, uncertainties)
    futures = [
        client.submit(_shard, deck, int(runs), model, int(seed), (k, shards), bool(exact), pure=False)
        for k in range(shards)
    ]
    parts = client.gather(futures)
    study = Study.merge(parts)
    study.nominal = deck.fly()
    return study
