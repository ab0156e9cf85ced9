"""Monte Carlo dispersion studies: one machine, one shard of many, and their merge."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._api import Deck, Run
from .errors import UncertaintyError

__all__ = ["Study", "dispersion", "merge", "RUN_COLUMNS"]

#: The per-run arrays of a study, float64 (NaN where a run failed), beside ``run`` (uint64)
#: and ``ok`` (bool).
RUN_COLUMNS: Tuple[str, ...] = (
    "apogee_ft",
    "apogee_time_s",
    "downrange_ft",
    "crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
)

Uncertainties = Union[str, "os.PathLike[str]", Mapping[str, Any], Sequence[Mapping[str, Any]], None]


class Study:
    """The runs of a dispersion study (or of one shard of it) and its statistics.

    Per run, in run-index order: ``run`` (uint64 index), ``ok`` (bool), ``apogee_ft``,
    ``apogee_time_s``, ``downrange_ft``, ``crossrange_ft`` (the impact in the nominal launcher
    frame), ``impact_time_s``, ``impact_speed_fps`` (float64, NaN where the run failed), and
    ``deltas`` (runs × uncertainties, float64, columns :attr:`delta_columns`). ``errors`` maps
    a failed run's index to why it failed. ``statistics`` is what ``skyaero dispersion --json``
    reports (mean impact, covariance, 1σ/2σ/3σ ellipses, extent, farthest impact, apogee
    percentiles, failures), bit for bit for the same deck, uncertainties and seed.
    """

    run: np.ndarray
    ok: np.ndarray
    apogee_ft: np.ndarray
    apogee_time_s: np.ndarray
    downrange_ft: np.ndarray
    crossrange_ft: np.ndarray
    impact_time_s: np.ndarray
    impact_speed_fps: np.ndarray
    deltas: np.ndarray

    def __init__(
        self,
        *,
        columns: Mapping[str, np.ndarray],
        deltas: np.ndarray,
        delta_columns: Sequence[str],
        errors: Mapping[int, str],
        statistics: Dict[str, Any],
        identity: Dict[str, Any],
        shards: List[Tuple[int, int]],
        nominal: Optional[Run],
    ) -> None:
        self.run = np.asarray(columns["run"], dtype=np.uint64)
        self.ok = np.asarray(columns["ok"], dtype=bool)
        for name in RUN_COLUMNS:
            setattr(self, name, np.asarray(columns[name], dtype=np.float64))
        self.deltas = np.asarray(deltas, dtype=np.float64).reshape(len(self.run), len(delta_columns))
        self.delta_columns: List[str] = list(delta_columns)
        self.errors: Dict[int, str] = {int(k): str(v) for k, v in errors.items()}
        self.statistics: Dict[str, Any] = statistics
        self._identity = identity
        self._shards = sorted(shards)
        self.nominal: Optional[Run] = nominal

    # The study's identity: what must agree for shards to be one study.
    @property
    def seed(self) -> int:
        """The seed of every run's draws."""
        return int(self._identity["seed"])

    @property
    def runs(self) -> int:
        """Runs of the whole study (every shard)."""
        return int(self._identity["runs"])

    @property
    def exact(self) -> bool:
        """Whether every run was flown in full (else fast, as the CLI's default)."""
        return bool(self._identity["exact"])

    @property
    def wind(self) -> str:
        """The wind runs each run flies (the deck's selector)."""
        return str(self._identity["wind"])

    @property
    def flights_per_run(self) -> int:
        """Flights per run (three when both wind components and the reference are flown)."""
        return int(self._identity["flights_per_run"])

    @property
    def uncertainties(self) -> Dict[str, Any]:
        """The uncertainty model, as JSON data (``{"uncertainty": [...]}``)."""
        return dict(json.loads(self._identity["uncertainties_json"]))

    @property
    def shards(self) -> List[Tuple[int, int]]:
        """The shards (k, m) these runs are: [(0, 1)] for a whole study."""
        return list(self._shards)

    @property
    def complete(self) -> bool:
        """Whether these are all the study's runs."""
        return len(self.run) == self.runs

    def __len__(self) -> int:
        return len(self.run)

    def to_pandas(self) -> Any:
        """The runs as a pandas DataFrame: the per-run columns and one column per δ."""
        import pandas as pd

        frame = pd.DataFrame({"run": self.run, "ok": self.ok, **{c: getattr(self, c) for c in RUN_COLUMNS}})
        for i, name in enumerate(self.delta_columns):
            frame[name] = self.deltas[:, i]
        return frame

    def summary(self) -> Dict[str, Any]:
        """The study (seed, runs, shards) and its statistics, as ``dispersion --json`` keys."""
        k, m = self._shards[0] if len(self._shards) == 1 else (0, 1)
        return {
            "study": {"seed": self.seed, "runs": self.runs, "shard": k, "shards": m, "wind": self.wind},
            **self.statistics,
        }

    @staticmethod
    def merge(studies: Iterable["Study"]) -> "Study":
        """The shards of one study merged into the whole: the runs concatenated in index order
        and the statistics computed again over them in that order, so the result is bit for bit
        the study flown in one piece. Raises ValueError when they are not shards of one study
        (another deck, seed, model or run count) or a shard is given twice."""
        parts = sorted(studies, key=lambda s: (s._shards[0], int(s.run[0]) if len(s.run) else 0))
        if not parts:
            raise ValueError("merge needs at least one study")
        first = parts[0]
        for s in parts[1:]:
            if s._identity != first._identity:
                differs = [k for k in first._identity if first._identity[k] != s._identity.get(k)]
                raise ValueError(
                    f"cannot merge: these are not shards of one study ({', '.join(differs)} differ)"
                )
        shards = [sh for s in parts for sh in s._shards]
        if len(set(shards)) != len(shards):
            raise ValueError(f"cannot merge: a shard is given twice ({shards})")
        run = np.concatenate([s.run for s in parts])
        if np.any(np.diff(run.astype(np.int64)) <= 0):
            raise ValueError("cannot merge: the shards' runs overlap")
        columns: Dict[str, np.ndarray] = {"run": run, "ok": np.concatenate([s.ok for s in parts])}
        for name in RUN_COLUMNS:
            columns[name] = np.ascontiguousarray(np.concatenate([getattr(s, name) for s in parts]))
        errors: Dict[int, str] = {}
        for s in parts:
            errors.update(s.errors)
        stats = json.loads(
            _native.merged_statistics(
                np.ascontiguousarray(run),
                np.ascontiguousarray(columns["ok"]),
                *(columns[name] for name in RUN_COLUMNS),
                errors,
            )
        )
        return Study(
            columns=columns,
            deltas=np.concatenate([s.deltas for s in parts]),
            delta_columns=first.delta_columns,
            errors=errors,
            statistics=stats,
            identity=first._identity,
            shards=_whole(shards),
            nominal=first.nominal,
        )

    def __getstate__(self) -> Dict[str, Any]:
        state = dict(self.__dict__)
        # The nominal run is the caller's to fly again; a shard sent back from a worker
        # carries its numbers only.
        state["nominal"] = None
        return state

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__dict__.update(state)

    def __repr__(self) -> str:
        s = self.statistics
        mean = s.get("mean_impact", {})
        return (
            f"<skyaero.Study {len(self.run)} of {self.runs} runs (seed {self.seed}), "
            f"{s.get('runs', {}).get('failed', 0)} failed, mean impact "
            f"{mean.get('downrange_ft', float('nan')):.0f} ft downrange>"
        )


def _whole(shards: List[Tuple[int, int]]) -> List[Tuple[int, int]]:
    """All m shards of m merge into the whole study, (0, 1)."""
    ms = {m for _, m in shards}
    if len(ms) == 1:
        m = ms.pop()
        if sorted(k for k, _ in shards) == list(range(m)):
            return [(0, 1)]
    return sorted(shards)


def _uncertainties(u: Uncertainties) -> Tuple[Optional[str], str]:
    """The model as text for the library, and its name in messages."""
    if u is None:
        return None, "the deck's Dispersion table"
    if isinstance(u, (str, os.PathLike)):
        path = os.fspath(u)
        try:
            with open(path, encoding="utf-8") as f:
                return f.read(), path
        except OSError as e:
            raise UncertaintyError(f"cannot read {path}: {e.strerror or e}") from None
    if isinstance(u, Mapping):
        return json.dumps(dict(u)), "uncertainties="
    if isinstance(u, Sequence):
        return json.dumps({"uncertainty": [dict(x) for x in u]}), "uncertainties="
    raise TypeError(
        "uncertainties: expected a TOML/JSON file, a dict {'uncertainty': [...]} or a list of "
        f"entries, found {type(u).__name__}"
    )


def dispersion(
    deck: Deck,
    runs: int,
    uncertainties: Uncertainties = None,
    seed: int = 1,
    shard: Tuple[int, int] = (0, 1),
    exact: bool = False,
) -> Study:
    """Fly a Monte Carlo dispersion study of ``deck``, as ``skyaero dispersion`` does.

    ``uncertainties``: a TOML or JSON file (``samples/manual-uncertainties.toml``), a dict
    ``{"uncertainty": [...]}``, a list of entries (``{"parameter": "cd_scale", "sigma":
    0.05}``), or None for the Dispersion table of the workbook the deck was read from.
    ``shard=(k, m)`` flies only the k-th of m contiguous blocks of the runs (merge them with
    :func:`merge`); the runs are the same whatever the sharding or the thread count.
    ``exact=True`` flies every run in full instead of fast. The GIL is released while flying.
    """
    if not isinstance(deck, Deck):
        raise TypeError(f"deck: expected a skyaero.Deck, found {type(deck).__name__}")
    text, name = _uncertainties(uncertainties)
    return _fly(deck, runs, text, name, seed, shard, exact)


def _model(deck: Deck, uncertainties: Uncertainties) -> str:
    """The uncertainty model resolved and checked against the deck, as JSON text."""
    text, name = _uncertainties(uncertainties)
    return str(_native.uncertainties_json(deck._native, text, name))


def _fly(
    deck: Deck,
    runs: int,
    text: Optional[str],
    name: str,
    seed: int,
    shard: Tuple[int, int],
    exact: bool,
) -> Study:
    k, m = shard
    out = _native.dispersion(deck._native, int(runs), text, name, int(seed), int(k), int(m), bool(exact))
    identity = {
        "seed": int(seed),
        "runs": int(runs),
        "exact": bool(exact),
        "deck_hash": out["deck_hash"],
        "wind": out["wind"],
        "flights_per_run": int(out["flights_per_run"]),
        "uncertainties_json": out["uncertainties_json"],
    }
    return Study(
        columns=out,
        deltas=out["deltas"],
        delta_columns=out["delta_columns"],
        errors=out["errors"],
        statistics=json.loads(out["statistics_json"]),
        identity=identity,
        shards=[(int(k), int(m))],
        nominal=Run(out["nominal"]),
    )


def merge(studies: Iterable[Study]) -> Study:
    """The shards of one study merged into the whole (see :meth:`Study.merge`)."""
    return Study.merge(studies)
