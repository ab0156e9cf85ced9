"""Monte Carlo dispersion studies: one machine, one shard of many, and their merge."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._api import Deck, Run, Warning
from .errors import UncertaintyError

__all__ = [
    "Study",
    "ScenarioRuns",
    "BoosterRuns",
    "dispersion",
    "merge",
    "RUN_COLUMNS",
    "BOOSTER_COLUMNS",
    "SCENARIOS",
]

#: The per-run arrays of a study's flight, float64 (NaN where a run failed), beside ``run``
#: (uint64) and ``ok`` (bool). ``downrange_ft`` and ``crossrange_ft`` are in the nominal
#: launcher frame; ``impact_energy_ftlbf`` is ½(W/g₀)V² of the weight that lands.
RUN_COLUMNS: Tuple[str, ...] = (
    "apogee_ft",
    "apogee_time_s",
    "downrange_ft",
    "crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
    "impact_weight_lb",
    "impact_energy_ftlbf",
)

#: The per-run arrays of a dropped stage flown to the ground, float64 (NaN where it did not
#: land): ``apogee_ft`` is its highest point after separation.
BOOSTER_COLUMNS: Tuple[str, ...] = (
    "downrange_ft",
    "crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
    "impact_weight_lb",
    "impact_energy_ftlbf",
    "apogee_ft",
)

#: The failure cases a study can fly, as ``skyaero dispersion --scenario`` names them.
SCENARIOS: Tuple[str, ...] = ("nominal", "drogue-fails", "main-fails", "ballistic")

#: The numbers the library's statistics take, per body (the native module's columns).
_OUTCOME: Tuple[str, ...] = (
    "apogee_ft",
    "apogee_time_s",
    "downrange_ft",
    "crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
    "impact_weight_lb",
)

Uncertainties = Union[str, "os.PathLike[str]", Mapping[str, Any], Sequence[Mapping[str, Any]], None]
ScenarioNames = Union[str, Sequence[str], None]


def _strip(stats: Mapping[str, Any], *keys: str) -> Dict[str, Any]:
    return {k: v for k, v in stats.items() if k not in keys}


class BoosterRuns:
    """One dropped stage's impacts over a study's runs in one scenario.

    ``stage`` (1-based), ``ok`` (bool, it landed), the :data:`BOOSTER_COLUMNS` arrays,
    ``latitude_deg`` and ``longitude_deg`` (None when the deck gives no launch-site longitude),
    ``errors`` (run → why it has no impact) and ``statistics`` (the ``boosters`` entry of
    ``skyaero dispersion --json``: impact statistics and hazard figures).
    """

    stage: int
    run: np.ndarray
    ok: np.ndarray
    downrange_ft: np.ndarray
    crossrange_ft: np.ndarray
    impact_time_s: np.ndarray
    impact_speed_fps: np.ndarray
    impact_weight_lb: np.ndarray
    impact_energy_ftlbf: np.ndarray
    apogee_ft: np.ndarray
    latitude_deg: Optional[np.ndarray]
    longitude_deg: Optional[np.ndarray]
    errors: Dict[int, str]
    statistics: Dict[str, Any]

    def __init__(self, study: "Study", s: int, j: int) -> None:
        b = study._booster
        self.stage = study.stages[j]
        self.run = study.run
        self.ok = b["ok"][s, j]
        for name in BOOSTER_COLUMNS:
            setattr(self, name, b[name][s, j])
        self.latitude_deg = b["latitude_deg"][s, j] if "latitude_deg" in b else None
        self.longitude_deg = b["longitude_deg"][s, j] if "longitude_deg" in b else None
        self.errors = dict(study._errors.get((s, 1 + j), {}))
        self.statistics = _strip(study._statistics["scenarios"][s]["boosters"][j], "stage")

    def __len__(self) -> int:
        return len(self.run)

    def __repr__(self) -> str:
        return f"<skyaero.BoosterRuns stage {self.stage}: {int(self.ok.sum())} of {len(self.run)} landed>"


class ScenarioRuns:
    """A study's runs in one failure case (``scenario``: nominal, drogue-fails, main-fails or
    ballistic), each run with the study's draws.

    ``run`` and ``ok``, the :data:`RUN_COLUMNS` arrays, ``latitude_deg`` and ``longitude_deg``
    of each impact (None when the deck gives no launch-site longitude), ``errors`` (run → why
    it failed), ``statistics`` (the scenario's entry of ``skyaero dispersion --json``: impact
    statistics, apogee percentiles and the ``hazard`` figures) and ``boosters`` (one
    :class:`BoosterRuns` per dropped stage).
    """

    scenario: str
    run: np.ndarray
    ok: np.ndarray
    apogee_ft: np.ndarray
    apogee_time_s: np.ndarray
    downrange_ft: np.ndarray
    crossrange_ft: np.ndarray
    impact_time_s: np.ndarray
    impact_speed_fps: np.ndarray
    impact_weight_lb: np.ndarray
    impact_energy_ftlbf: np.ndarray
    latitude_deg: Optional[np.ndarray]
    longitude_deg: Optional[np.ndarray]
    errors: Dict[int, str]
    statistics: Dict[str, Any]
    boosters: List[BoosterRuns]

    def __init__(self, study: "Study", s: int) -> None:
        f = study._flight
        self.scenario = study.scenarios[s]
        self.run = study.run
        self.ok = f["ok"][s]
        for name in RUN_COLUMNS:
            setattr(self, name, f[name][s])
        self.latitude_deg = f["latitude_deg"][s] if "latitude_deg" in f else None
        self.longitude_deg = f["longitude_deg"][s] if "longitude_deg" in f else None
        self.errors = dict(study._errors.get((s, 0), {}))
        self.statistics = _strip(study._statistics["scenarios"][s], "scenario", "boosters")
        self.boosters = [BoosterRuns(study, s, j) for j in range(len(study.stages))]

    @property
    def hazard(self) -> Dict[str, Any]:
        """The hazard figures: impact-distance percentiles, the keep-out radius
        (``containment``), P(beyond R) for each radius and P(apogee above the ceiling) with
        their Clopper–Pearson intervals, impact speed and energy percentiles."""
        return dict(self.statistics["hazard"])

    def __len__(self) -> int:
        return len(self.run)

    def __repr__(self) -> str:
        return f"<skyaero.ScenarioRuns {self.scenario}: {int(self.ok.sum())} of {len(self.run)} flew>"


class Study:
    """The runs of a dispersion study (or of one shard of it) and its statistics.

    A study flies every run in each of its :attr:`scenarios` with the same draws;
    :meth:`scenario` gives one scenario's runs (:class:`ScenarioRuns`). The study's own
    attributes are its first scenario's, as ``skyaero dispersion --json`` puts the first
    scenario's statistics at its top level: per run, in run-index order, ``run`` (uint64
    index), ``ok`` (bool), the :data:`RUN_COLUMNS` (float64, NaN where the run failed),
    ``latitude_deg`` and ``longitude_deg`` (None without a launch-site longitude), and
    ``deltas`` (runs × uncertainties, float64, columns :attr:`delta_columns`, the same in
    every scenario). ``errors`` maps a failed run's index to why it failed. ``statistics`` is
    what ``skyaero dispersion --json`` reports at its top level (mean impact, covariance,
    1σ/2σ/3σ ellipses, extent, farthest impact, apogee percentiles, failures, hazard figures),
    and :meth:`summary` the whole document's study and statistics, bit for bit for the same
    deck, uncertainties, seed, scenarios and hazard options: both are the library's own study
    statistics over the same runs.
    """

    run: np.ndarray
    apogee_ft: np.ndarray
    apogee_time_s: np.ndarray
    downrange_ft: np.ndarray
    crossrange_ft: np.ndarray
    impact_time_s: np.ndarray
    impact_speed_fps: np.ndarray
    impact_weight_lb: np.ndarray
    impact_energy_ftlbf: np.ndarray
    deltas: np.ndarray

    def __init__(
        self,
        *,
        run: np.ndarray,
        flight: Mapping[str, np.ndarray],
        booster: Mapping[str, np.ndarray],
        errors: Iterable[Tuple[int, int, int, str]],
        deltas: np.ndarray,
        delta_columns: Sequence[str],
        statistics: Dict[str, Any],
        identity: Dict[str, Any],
        hazard: Dict[str, Any],
        shards: List[Tuple[int, int]],
        nominal: Optional[Run],
        uncertainty_warnings: Sequence[Mapping[str, Any]],
    ) -> None:
        self.run = np.asarray(run, dtype=np.uint64)
        self._flight: Dict[str, np.ndarray] = {k: np.ascontiguousarray(v) for k, v in flight.items()}
        self._booster: Dict[str, np.ndarray] = {k: np.ascontiguousarray(v) for k, v in booster.items()}
        grouped: Dict[Tuple[int, int], Dict[int, str]] = {}
        for s, body, r, e in errors:
            grouped.setdefault((int(s), int(body)), {})[int(r)] = str(e)
        self._errors = grouped
        self.deltas = np.asarray(deltas, dtype=np.float64).reshape(len(self.run), len(delta_columns))
        self.delta_columns: List[str] = list(delta_columns)
        self._statistics = statistics
        self._identity = identity
        self._hazard = hazard
        self._shards = sorted(shards)
        self._uncertainty_warnings = [dict(w) for w in uncertainty_warnings]
        self.nominal: Optional[Run] = nominal

    # The first scenario's arrays, as the study's own.
    @property
    def ok(self) -> np.ndarray:
        """Whether each run of the first scenario flew to an impact."""
        return self._flight["ok"][0]

    @property
    def latitude_deg(self) -> Optional[np.ndarray]:
        """Each impact's latitude (WGS-84, degrees north), or None when the deck gives no
        launch-site longitude (``site.longitude_deg``, the Input sheet's longitude cell)."""
        f = self._flight.get("latitude_deg")
        return None if f is None else f[0]

    @property
    def longitude_deg(self) -> Optional[np.ndarray]:
        """Each impact's longitude (degrees east), or None without a launch-site longitude."""
        f = self._flight.get("longitude_deg")
        return None if f is None else f[0]

    @property
    def errors(self) -> Dict[int, str]:
        """The first scenario's failed runs: index → why."""
        return dict(self._errors.get((0, 0), {}))

    @property
    def statistics(self) -> Dict[str, Any]:
        """The first scenario's flight statistics: the top level of ``skyaero dispersion --json``."""
        return _strip(self._statistics["scenarios"][0], "scenario", "boosters")

    @property
    def hazard(self) -> Dict[str, Any]:
        """The first scenario's hazard figures (``statistics["hazard"]``)."""
        return dict(self.statistics["hazard"])

    @property
    def scenarios(self) -> List[str]:
        """The failure cases each run flew, in the study's order."""
        return list(self._identity["scenarios"])

    def scenario(self, name: str) -> ScenarioRuns:
        """The runs and statistics of one scenario (``"nominal"``, ``"ballistic"``…)."""
        if name not in self._identity["scenarios"]:
            raise KeyError(f"scenario {name!r}: this study flew {', '.join(self.scenarios)}")
        return ScenarioRuns(self, self._identity["scenarios"].index(name))

    @property
    def stages(self) -> List[int]:
        """The stages (1-based) the nominal flight drops, each flown to the ground in every run."""
        return list(self._identity["boosters"])

    @property
    def boosters(self) -> List[BoosterRuns]:
        """The first scenario's dropped stages, one :class:`BoosterRuns` per stage."""
        return [BoosterRuns(self, 0, j) for j in range(len(self.stages))]

    @property
    def hazard_options(self) -> Dict[str, Any]:
        """What the hazard figures were asked for: ``containment``, ``radii_ft``,
        ``ceiling_ft``, ``confidence``."""
        return dict(self._hazard)

    @property
    def uncertainty_warnings(self) -> List[Warning]:
        """The uncertainties that change nothing in the nominal deck (every run flies them at
        their nominal value), as ``skyaero dispersion`` warns."""
        return [Warning(w) for w in self._uncertainty_warnings]

    # The study's identity: what must agree for shards to be one study.
    @property
    def title(self) -> str:
        """The deck's title."""
        return str(self._identity["title"])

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
        """Flights per run: the wind runs, for each scenario and for the vehicle and each
        booster (three for both wind components and the reference, one scenario, no booster)."""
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

    def to_pandas(self, scenario: Optional[str] = None) -> Any:
        """The runs of a scenario (default: the first) as a pandas DataFrame: the per-run
        columns, the latitude and longitude where known, one column per δ, and each booster's
        columns as ``stageN_booster_<column>``."""
        import pandas as pd

        sc = self.scenario(scenario or self.scenarios[0])
        data: Dict[str, Any] = {"run": sc.run, "ok": sc.ok, **{c: getattr(sc, c) for c in RUN_COLUMNS}}
        if sc.latitude_deg is not None:
            data["latitude_deg"], data["longitude_deg"] = sc.latitude_deg, sc.longitude_deg
        frame = pd.DataFrame(data)
        for i, name in enumerate(self.delta_columns):
            frame[name] = self.deltas[:, i]
        for b in sc.boosters:
            for c in BOOSTER_COLUMNS:
                frame[f"stage{b.stage}_booster_{c}"] = getattr(b, c)
        return frame

    def summary(self) -> Dict[str, Any]:
        """The study and its statistics as ``skyaero dispersion --json`` gives them: ``study``
        (title, seed, runs, shard, shards, wind, scenarios, boosters, hazard), the
        ``uncertainty_warnings`` when there are any, the first scenario's statistics at the
        top level and every scenario's in ``scenarios``."""
        k, m = self._shards[0] if len(self._shards) == 1 else (0, 1)
        out: Dict[str, Any] = {
            "study": {
                "title": self.title,
                "seed": self.seed,
                "runs": self.runs,
                "shard": k,
                "shards": m,
                "wind": self.wind,
                "scenarios": self.scenarios,
                "boosters": self.stages,
                "hazard": self.hazard_options,
            }
        }
        if self._uncertainty_warnings:
            out["uncertainty_warnings"] = [dict(w) for w in self._uncertainty_warnings]
        out.update(self.statistics)
        out["scenarios"] = json.loads(json.dumps(self._statistics["scenarios"]))
        return out

    @staticmethod
    def merge(
        studies: Iterable["Study"],
        *,
        containment: Optional[float] = None,
        radius_ft: Union[float, Sequence[float], None] = None,
        ceiling_ft: Optional[float] = None,
    ) -> "Study":
        """The shards of one study merged into the whole: the runs concatenated in index order
        and the statistics computed again over them by the library, in that order, so the
        result is bit for bit the study flown in one piece. Raises ValueError when they are
        not shards of one study (another deck, seed, model, scenarios or run count), a shard is
        given twice, or the shards asked for other hazard figures and none are given here
        (``containment``, ``radius_ft``, ``ceiling_ft``, as :func:`dispersion` takes them)."""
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
        run = np.ascontiguousarray(np.concatenate([s.run for s in parts]))
        if np.any(np.diff(run.astype(np.int64)) <= 0):
            raise ValueError("cannot merge: the shards' runs overlap")
        hazard = dict(first._hazard)
        asked = containment is not None or radius_ft is not None or ceiling_ft is not None
        if asked:
            if containment is not None:
                hazard["containment"] = float(containment)
            if radius_ft is not None:
                hazard["radii_ft"] = _radii(radius_ft)
            if ceiling_ft is not None:
                hazard["ceiling_ft"] = float(ceiling_ft)
        elif any(s._hazard != first._hazard for s in parts[1:]):
            raise ValueError(
                "cannot merge: the shards asked for other hazard figures; give containment=, "
                "radius_ft= and ceiling_ft= for the whole study"
            )
        flight = {k: np.concatenate([s._flight[k] for s in parts], axis=-1) for k in first._flight}
        booster = {k: np.concatenate([s._booster[k] for s in parts], axis=-1) for k in first._booster}
        errors = [(sc, body, r, e) for s in parts for (sc, body), runs in s._errors.items() for r, e in runs.items()]
        stats = _statistics(run, flight, booster, errors, first._identity, hazard)
        return Study(
            run=run,
            flight=flight,
            booster=booster,
            errors=errors,
            deltas=np.concatenate([s.deltas for s in parts]),
            delta_columns=first.delta_columns,
            statistics=stats,
            identity=first._identity,
            hazard=hazard,
            shards=_whole(shards),
            nominal=first.nominal,
            uncertainty_warnings=first._uncertainty_warnings,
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
        several = f" in {len(self.scenarios)} scenarios" if len(self.scenarios) > 1 else ""
        return (
            f"<skyaero.Study {len(self.run)} of {self.runs} runs{several} (seed {self.seed}), "
            f"{s.get('runs', {}).get('failed', 0)} failed, mean impact "
            f"{_number(mean.get('downrange_ft')):.0f} ft downrange>"
        )


# The first scenario's per-run arrays, as properties of the study.
def _first(name: str) -> property:
    return property(lambda self: self._flight[name][0], doc=f"The first scenario's ``{name}`` of every run.")


for _name in RUN_COLUMNS:
    setattr(Study, _name, _first(_name))


def _number(v: Any) -> float:
    return float("nan") if v is None else float(v)


def _statistics(
    run: np.ndarray,
    flight: Mapping[str, np.ndarray],
    booster: Mapping[str, np.ndarray],
    errors: Sequence[Tuple[int, int, int, str]],
    identity: Mapping[str, Any],
    hazard: Mapping[str, Any],
) -> Dict[str, Any]:
    """The library's study statistics over the runs' columns."""
    return dict(
        json.loads(
            _native.study_statistics(
                run,
                {k: np.ascontiguousarray(flight[k]) for k in (*_OUTCOME, "ok")},
                {k: np.ascontiguousarray(booster[k]) for k in (*_OUTCOME, "ok")},
                [(int(s), int(b), int(r), str(e)) for s, b, r, e in errors],
                list(identity["scenarios"]),
                [int(b) for b in identity["boosters"]],
                float(hazard["containment"]),
                [float(r) for r in hazard["radii_ft"]],
                None if hazard.get("ceiling_ft") is None else float(hazard["ceiling_ft"]),
            )
        )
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


def _scenario_names(scenario: ScenarioNames) -> List[str]:
    """``"nominal"``, ``"nominal,ballistic"`` or ``["nominal", "ballistic"]`` as a list."""
    if scenario is None:
        return ["nominal"]
    names = scenario.split(",") if isinstance(scenario, str) else list(scenario)
    for n in names:
        if not isinstance(n, str):
            raise TypeError(f"scenario: expected names such as {', '.join(SCENARIOS)}, found {n!r}")
    return [n.strip() for n in names if n.strip()] or ["nominal"]


def _radii(radius_ft: Union[float, Sequence[float], None]) -> List[float]:
    if radius_ft is None:
        return []
    if isinstance(radius_ft, (int, float, np.number)):
        return [float(radius_ft)]
    return [float(r) for r in radius_ft]


def dispersion(
    deck: Deck,
    runs: int,
    uncertainties: Uncertainties = None,
    seed: int = 1,
    shard: Tuple[int, int] = (0, 1),
    exact: bool = False,
    scenario: ScenarioNames = "nominal",
    containment: float = 0.997,
    radius_ft: Union[float, Sequence[float], None] = None,
    ceiling_ft: Optional[float] = None,
) -> Study:
    """Fly a Monte Carlo dispersion study of ``deck``, as ``skyaero dispersion`` does.

    ``uncertainties``: a TOML or JSON file (``samples/manual-uncertainties.toml``), a dict
    ``{"uncertainty": [...]}``, a list of entries (``{"parameter": "cd_scale", "sigma":
    0.05}``), or None for the Dispersion table of the workbook the deck was read from.
    ``shard=(k, m)`` flies only the k-th of m contiguous blocks of the runs (merge them with
    :func:`merge`); the runs are the same whatever the sharding or the thread count.
    ``exact=True`` flies every run in full instead of fast.

    ``scenario``: the failure cases each run flies with the same draws, each with its own
    statistics (``--scenario``): ``"nominal"``, ``"drogue-fails"``, ``"main-fails"``,
    ``"ballistic"`` (no chute opens), a list of them, or names separated by commas.
    Every stage the nominal flight drops is flown to the ground in every run
    (:attr:`Study.boosters`).

    The hazard figures (``--containment``, ``--radius``, ``--ceiling-ft``): the keep-out
    radius holding ``containment`` of the impacts, P(landing beyond R) for each radius of
    ``radius_ft`` (feet from the launcher), and P(apogee above ``ceiling_ft``, ft MSL), each
    with its exact 95 % Clopper–Pearson interval. The GIL is released while flying.
    """
    if not isinstance(deck, Deck):
        raise TypeError(f"deck: expected a skyaero.Deck, found {type(deck).__name__}")
    text, name = _uncertainties(uncertainties)
    return _fly(deck, runs, text, name, seed, shard, exact, _scenario_names(scenario), containment, _radii(radius_ft), ceiling_ft)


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
    scenarios: List[str],
    containment: float,
    radius_ft: List[float],
    ceiling_ft: Optional[float],
) -> Study:
    k, m = shard
    out = _native.dispersion(
        deck._native,
        int(runs),
        text,
        name,
        int(seed),
        int(k),
        int(m),
        bool(exact),
        scenarios,
        float(containment),
        radius_ft,
        None if ceiling_ft is None else float(ceiling_ft),
    )
    identity = {
        "title": out["title"],
        "seed": int(seed),
        "runs": int(runs),
        "exact": bool(exact),
        "deck_hash": out["deck_hash"],
        "wind": out["wind"],
        "flights_per_run": int(out["flights_per_run"]),
        "uncertainties_json": out["uncertainties_json"],
        "scenarios": list(out["scenarios"]),
        "boosters": [int(b) for b in out["boosters"]],
    }
    return Study(
        run=out["run"],
        flight=out["flight"],
        booster=out["booster"],
        errors=out["errors"],
        deltas=out["deltas"],
        delta_columns=out["delta_columns"],
        statistics=json.loads(out["statistics_json"]),
        identity=identity,
        hazard=json.loads(out["hazard_json"]),
        shards=[(int(k), int(m))],
        nominal=Run(out["nominal"]),
        uncertainty_warnings=json.loads(out["uncertainty_warnings_json"]),
    )


def merge(
    studies: Iterable[Study],
    *,
    containment: Optional[float] = None,
    radius_ft: Union[float, Sequence[float], None] = None,
    ceiling_ft: Optional[float] = None,
) -> Study:
    """The shards of one study merged into the whole (see :meth:`Study.merge`)."""
    return Study.merge(studies, containment=containment, radius_ft=radius_ft, ceiling_ft=ceiling_ft)
