"""Dispersion studies on a Dask cluster: the study's shards flown on the workers, merged here.

The runs are a pure function of (deck, uncertainties, seed, run index), so a study split into
shards over any number of workers merges into exactly the study flown on one machine.
"""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple, Union

from ._api import Deck
from ._study import ScenarioNames, Study, Uncertainties, _fly, _model, _radii, _scenario_names

__all__ = ["dispersion"]


def _shard(
    deck: Deck,
    runs: int,
    model: str,
    seed: int,
    shard: Tuple[int, int],
    exact: bool,
    scenarios: List[str],
    containment: float,
    radius_ft: List[float],
    ceiling_ft: Optional[float],
) -> Study:
    # On a worker: the model travels as text, so the worker needs none of the client's files.
    return _fly(deck, runs, model, "uncertainties=", seed, shard, exact, scenarios, containment, radius_ft, ceiling_ft)


def dispersion(
    deck: Deck,
    runs: int,
    client: Any,
    shards: Optional[int] = None,
    uncertainties: Uncertainties = None,
    seed: int = 1,
    exact: bool = False,
    scenario: ScenarioNames = "nominal",
    containment: float = 0.997,
    radius_ft: Union[float, Sequence[float], None] = None,
    ceiling_ft: Optional[float] = None,
) -> Study:
    """Fly a dispersion study on the ``dask.distributed`` cluster of ``client``.

    The study is cut into ``shards`` contiguous blocks of runs (default: one per worker
    thread), each flown by :func:`skyaero.dispersion` on a worker with ``shard=(k, shards)``,
    and the results merged in run order: bit for bit the study of one local call with the same
    deck, uncertainties, seed, scenarios and hazard options (which mean what they mean to
    :func:`skyaero.dispersion`). The nominal run is flown here.
    """
    if shards is None:
        shards = max(1, sum(client.nthreads().values()))
    if not isinstance(deck, Deck):
        raise TypeError(f"deck: expected a skyaero.Deck, found {type(deck).__name__}")
    # Read here (a Dispersion table from the client's workbook, a file of the client's).
    model = _model(deck, uncertainties)
    names = _scenario_names(scenario)
    radii = _radii(radius_ft)
    futures = [
        client.submit(
            _shard,
            deck,
            int(runs),
            model,
            int(seed),
            (k, shards),
            bool(exact),
            names,
            float(containment),
            radii,
            None if ceiling_ft is None else float(ceiling_ft),
            pure=False,
        )
        for k in range(shards)
    ]
    parts = client.gather(futures)
    study = Study.merge(parts)
    study.nominal = deck.fly()
    return study
