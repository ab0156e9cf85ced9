"""Decks and runs: the library's one way through (read, prepare, fly) as Python objects."""

from __future__ import annotations

import copy
import json
import os
import re
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native
from .errors import DeckError

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "Record",
    "EventPoint",
    "GroundPoint",
    "CoriolisApplied",
    "PredictedImpact",
    "Booster",
    "Event",
    "Warning",
    "Deck",
    "Run",
    "read",
    "SOLUTION_COLUMNS",
]

#: The Solution sheet's columns, in its order: the keys of :attr:`Run.solution`.
SOLUTION_COLUMNS: List[str] = list(_native.Run.solution_columns())


class Record:
    """A small read-only object whose attributes are the fields of one of skyaero's JSON
    documents (the names ``run --json`` uses, units in the names). A field the library adds
    appears as an attribute without a change here; :meth:`to_dict` gives the fields back."""

    _nested: Dict[str, type] = {}

    def __init__(self, fields: Mapping[str, Any]) -> None:
        for key, value in fields.items():
            kind = self._nested.get(key)
            if kind is not None and isinstance(value, Mapping):
                value = kind(value)
            object.__setattr__(self, key, _none_to_nan(value))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def to_dict(self) -> Dict[str, Any]:
        """The fields as a plain dict (nested records as dicts)."""
        return {
            k: v.to_dict() if isinstance(v, Record) else copy.deepcopy(v)
            for k, v in self.__dict__.items()
        }

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and _same(self.to_dict(), other.to_dict())  # type: ignore[attr-defined]

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"{type(self).__name__}({body})"


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and a != a and b != b:
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return bool(a == b)


def _none_to_nan(value: Any) -> Any:
    # JSON has no NaN: the library writes a non-finite number as null.
    return float("nan") if value is None else value


class EventPoint(Record):
    """The state at apogee or impact: ``time_s`` (TALO), ``altitude_ft`` (MSL), ``range_ft``,
    ``velocity_fps`` (air-relative)."""

    time_s: float
    altitude_ft: float
    range_ft: float
    velocity_fps: float


class GroundPoint(Record):
    """A point of the ground: ``downrange_ft`` and ``crossrange_ft`` in the trajectory frame,
    ``north_ft`` and ``east_ft`` of the launcher."""

    downrange_ft: float
    crossrange_ft: float
    north_ft: float
    east_ft: float


class CoriolisApplied(Record):
    """The Coriolis correction applied to the predicted impact (its changes, ft and s)."""

    method: str
    downrange_change_ft: float
    crossrange_change_ft: float
    north_change_ft: float
    east_change_ft: float
    time_change_s: float


class PredictedImpact(GroundPoint):
    """The predicted impact point of the wind runs the deck asks for, Coriolis applied:
    ``downrange_ft``, ``crossrange_ft``, ``north_ft``, ``east_ft``, ``predicted_time_s``,
    the ``wind`` flown, the trajectory ``azimuth_deg``, the point ``before_coriolis`` and the
    correction (``coriolis_applied``). ``latitude_deg`` and ``longitude_deg`` (WGS-84) place
    it on the Earth, as ``run --json``'s impact does; they are NaN when the deck gives no
    launch-site longitude (``site.longitude_deg``)."""

    _nested = {"before_coriolis": GroundPoint, "coriolis_applied": CoriolisApplied}
    wind: str
    azimuth_deg: float
    predicted_time_s: float
    before_coriolis: GroundPoint
    coriolis_applied: CoriolisApplied
    latitude_deg: float
    longitude_deg: float

    def __init__(self, fields: Mapping[str, Any]) -> None:
        super().__init__({"latitude_deg": None, "longitude_deg": None, **fields})


class Booster(Record):
    """A stage the flight drops, flown to the ground as its own body (``run --json``'s
    ``boosters``): the ``stage`` (1-based), ``separation_time_s``, its ``weight_lb``, where it
    lands (``downrange_ft``, ``crossrange_ft``, ``north_ft``, ``east_ft``, and
    ``latitude_deg``/``longitude_deg``, NaN without a launch-site longitude), when
    (``time_s``) and how fast (``impact_speed_fps``); ``error`` says why a body has no impact
    (None when it landed)."""

    stage: int
    separation_time_s: float
    weight_lb: float
    downrange_ft: float
    crossrange_ft: float
    north_ft: float
    east_ft: float
    latitude_deg: float
    longitude_deg: float
    time_s: float
    impact_speed_fps: float
    error: Optional[str]

    def __init__(self, fields: Mapping[str, Any]) -> None:
        super().__init__({"latitude_deg": None, "longitude_deg": None, **fields})
        # A body that landed has no error: None, not the NaN of a missing number.
        object.__setattr__(self, "error", fields.get("error"))


class Event(Record):
    """A critical event (``event`` is its stable name: ``liftoff``, ``burnout_1``, ``apogee``,
    ``max_q``, ``impact``…) and the flight's state then."""

    event: str
    time_s: float
    altitude_ft: float
    range_ft: float
    velocity_fps: float
    mach: float
    flight_path_deg: float
    dynamic_pressure_psf: float
    phase: int


class Warning(Record):
    """A warning: its stable ``code`` (e.g. ``beyond_drag_table``), the ``cells`` it concerns
    and the ``message``, which says what to change."""

    code: str
    cells: List[str]
    message: str

    def __init__(self, fields: Mapping[str, Any]) -> None:
        super().__init__({"cells": [], **fields})

    def __str__(self) -> str:
        return f"{self.code}: {self.message}"


class _View:
    """Attribute access to a part of a deck (``deck.initial.quadrant_elevation_deg``)."""

    __slots__ = ("_data", "_path")

    def __init__(self, data: Any, path: str) -> None:
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_path", path)

    def __getattr__(self, name: str) -> Any:
        data = object.__getattribute__(self, "_data")
        if name.startswith("_") or name not in data:
            raise AttributeError(f"{object.__getattribute__(self, '_path')} has no field {name!r}")
        return _wrap(data[name], f"{self._path}.{name}")

    def __getitem__(self, key: Any) -> Any:
        return _wrap(self._data[key], f"{self._path}[{key}]")

    def __len__(self) -> int:
        return len(self._data)

    def __iter__(self) -> Iterator[Any]:
        if isinstance(self._data, dict):
            return iter(self._data)
        return (_wrap(v, f"{self._path}[{i}]") for i, v in enumerate(self._data))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(
            f"a deck is read-only: deck.replace({{'{self._path}.{name}': ...}}) makes a changed copy"
        )

    def __dir__(self) -> List[str]:
        return list(self._data) if isinstance(self._data, dict) else []

    def to_dict(self) -> Any:
        return copy.deepcopy(self._data)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _View) and self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"<{self._path}: {json.dumps(self._data)[:200]}>"


def _wrap(value: Any, path: str) -> Any:
    if isinstance(value, (dict, list)):
        return _View(value, path)
    return value


_STEP = re.compile(r"\[(\d+)\]|\.?([A-Za-z_][A-Za-z0-9_]*)|\.(\d+)")


def _steps(path: str) -> List[Union[str, int]]:
    """``stages[0].drag`` or ``stages.0.drag`` → ["stages", 0, "drag"]."""
    out: List[Union[str, int]] = []
    pos = 0
    while pos < len(path):
        m = _STEP.match(path, pos)
        if m is None or m.end() == pos:
            raise KeyError(f"{path!r}: not a deck field path (e.g. 'initial.quadrant_elevation_deg', 'stages[0].structure_weight_lb')")
        index = m.group(1) or m.group(3)
        out.append(int(index) if index is not None else m.group(2))
        pos = m.end()
    return out


def _canonical(steps: Sequence[Union[str, int]]) -> str:
    text = ""
    for s in steps:
        text += f"[{s}]" if isinstance(s, int) else (f".{s}" if text else s)
    return text


def _plain(value: Any) -> Any:
    """Numbers and tables as JSON takes them: numpy scalars and arrays become Python's."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, _View):
        return value.to_dict()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _table(value: Any, like: Any) -> Any:
    """A table given as rows of numbers (a 2-D array, a DataFrame's values) takes the keys of
    the table it replaces, in their JSON order."""
    if (
        isinstance(like, list)
        and like
        and isinstance(like[0], dict)
        and isinstance(value, list)
        and value
        and isinstance(value[0], (list, tuple))
    ):
        keys = list(like[0])
        return [dict(zip(keys, row)) for row in value]
    return value


class Deck:
    """A rocket, its launch and its options: the deck a workbook holds, validated.

    Read one with :func:`read`; its parts are attributes (``deck.initial.quadrant_elevation_deg``,
    ``deck.stages[0].thrust``), in the names of ``skyaero inspect --deck``. A deck is read-only:
    :meth:`replace` makes a changed copy, :meth:`to_dict` and :meth:`from_dict` go to and from
    plain data. Errors name the sheet and cell each value came from.
    """

    __slots__ = ("_native", "_dict")

    def __init__(self, native: Any) -> None:
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_dict", None)

    def _data(self) -> Dict[str, Any]:
        if self._dict is None:
            object.__setattr__(self, "_dict", json.loads(self._native.to_json()))
        return self._dict  # type: ignore[return-value]

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        data = self._data()
        if name not in data:
            raise AttributeError(f"a deck has no field {name!r} (fields: {', '.join(data)})")
        return _wrap(data[name], name)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a deck is read-only: deck.replace({{'{name}': ...}}) makes a changed copy")

    def __dir__(self) -> List[str]:
        return sorted(set(self._data()) | {"fly", "replace", "to_dict", "from_dict", "source", "origins"})

    @property
    def source(self) -> Optional[str]:
        """The workbook or deck file it was read from, or None."""
        s = self._native.source
        return None if s is None else str(s)

    @property
    def origins(self) -> Dict[str, str]:
        """Where each value came from, by field path: ``{'initial.quadrant_elevation_deg':
        'Input!C12 (…)'}``."""
        return dict(self._native.origins())

    def to_dict(self) -> Dict[str, Any]:
        """The deck as plain data (a copy): the JSON deck format."""
        return copy.deepcopy(self._data())

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Deck":
        """A deck from plain data (the JSON deck format); raises DeckError naming the field."""
        return cls(_native.deck_from_json(json.dumps(_plain(data))))

    def to_json(self) -> str:
        """The deck as JSON text, as ``skyaero inspect --deck`` prints it."""
        return str(self._native.to_json())

    def replace(self, changes: Optional[Mapping[str, Any]] = None, /, **fields: Any) -> "Deck":
        """A copy with some values changed, validated.

        ``changes`` maps field paths to new values, ``fields`` top-level parts (merged into
        the part when both are dicts)::

            deck.replace({"initial.quadrant_elevation_deg": 80})
            deck.replace({"stages[0].structure_weight_lb": 30.5})
            deck.replace({"stages[0].thrust": [[0, 0], [0.1, 2000], [5, 0]]})  # rows
            deck.replace(title="QE 80", initial={"quadrant_elevation_deg": 80})

        A table may be given as rows (lists or a 2-D array) in its columns' order. The changed
        values lose their cell origins (their errors name the deck field instead).
        """
        data = self.to_dict()
        changed: List[str] = []
        # Fields the deck leaves out (an optional one such as site.longitude_deg, or a name
        # that is no field): the library's parser says which.
        added: List[str] = []
        for name, value in fields.items():
            value = _plain(value)
            if name in data and isinstance(data[name], dict) and isinstance(value, dict):
                for k, v in value.items():
                    if k not in data[name]:
                        added.append(f"{name}.{k}")
                    data[name][k] = _table(v, data[name].get(k))
                    changed.append(f"{name}.{k}")
            else:
                if name not in data:
                    added.append(name)
                data[name] = _table(value, data.get(name))
                changed.append(name)
        for path, value in (changes or {}).items():
            steps = _steps(path)
            parent: Any = data
            for s in steps[:-1]:
                parent = _step(parent, s, path)
            last = steps[-1]
            if isinstance(parent, dict) and isinstance(last, str) and last not in parent:
                added.append(_canonical(steps))
            else:
                _step(parent, last, path)
            parent[last] = _table(_plain(value), parent.get(last) if isinstance(parent, dict) else parent[last])
            changed.append(_canonical(steps))
        try:
            return Deck(self._native.with_json(json.dumps(data), changed))
        except DeckError as e:
            if added and "unknown field" in str(e):
                raise KeyError(f"{', '.join(added)}: no such field of the deck ({e})") from None
            raise

    def fly(self, fast: bool = False) -> "Run":
        """Fly every wind run the deck's selector asks for, with the GIL released.

        ``fast=True`` flies for apogee, impact and events only (no Solution rows, no warnings),
        as a dispersion study does: within 1e-6 relative on apogee and 1 ft on impact.
        Raises FlightError when the flight fails physically.
        """
        return Run(self._native.fly(bool(fast)))

    def _time_flights(self, n: int, fast: bool = False) -> float:
        """Seconds per flight of ``n`` flights in a loop inside Rust (for the overhead figure)."""
        return float(self._native.time_flights(int(n), bool(fast)))

    def __reduce__(self) -> Any:
        # Pickled as its JSON and provenance (a Dask worker gets the same deck, same messages).
        native = self._native
        return (
            _deck_from_parts,
            (
                native.to_json(),
                dict(native.origins()),
                dict(native.cached()),
                self.source,
                [list(w) for w in native.reader_warnings()],
            ),
        )

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Deck) and self._data() == other._data()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        title = self._data().get("title", "")
        where = f" from {self.source}" if self.source else ""
        return f"<skyaero.Deck {title!r}{where}>"


def _step(parent: Any, step: Union[str, int], path: str) -> Any:
    try:
        if isinstance(step, int):
            if not isinstance(parent, list):
                raise KeyError(step)
            return parent[step]
        if not isinstance(parent, dict) or step not in parent:
            raise KeyError(step)
        return parent[step]
    except (KeyError, IndexError):
        raise KeyError(f"{path}: no such field of the deck (at {step!r})") from None


def _deck_from_parts(
    text: str,
    origins: Dict[str, str],
    cached: Dict[str, float],
    source: Optional[str],
    warnings: Optional[List[List[Any]]] = None,
) -> Deck:
    found = [(str(code), list(cells), str(message)) for code, cells, message in warnings or []]
    return Deck(_native.deck_from_json(text, origins, cached, source, found))


def read(path: PathLike) -> Deck:
    """Read a workbook (``.xlsx``, ``.xlsm``, ``.xls``, ``.ods``) or a deck file (``.json``,
    ``.toml``) and validate it. Raises ReadError or DeckError naming the sheet and cell."""
    return Deck(_native.read(os.fspath(path)))


class Run:
    """One run of a deck: the flights its wind selector asks for and what they give.

    ``apogee`` and ``impact`` are the primary flight's (the in-plane run where winds are
    flown), ``predicted_impact`` the impact point of all the runs with Coriolis applied;
    ``solution`` the Solution sheet's columns as numpy arrays.
    """

    __slots__ = ("_native", "_parts", "_solution")

    def __init__(self, native: Any) -> None:
        self._native = native
        self._parts: Dict[str, Any] = {}
        self._solution: Optional[Dict[str, np.ndarray]] = None

    def _part(self, name: str) -> Any:
        if name not in self._parts:
            self._parts[name] = json.loads(self._native.part_json(name))
        return self._parts[name]

    @property
    def fast(self) -> bool:
        """Whether it was flown fast (no Solution rows, no warnings)."""
        return bool(self._native.fast)

    @property
    def apogee(self) -> EventPoint:
        """The apogee of the primary flight."""
        return EventPoint(self._part("apogee"))

    @property
    def impact(self) -> EventPoint:
        """The impact event of the primary flight (its own range, before the wind runs are
        combined)."""
        return EventPoint(self._part("impact"))

    @property
    def predicted_impact(self) -> PredictedImpact:
        """The predicted impact point of the wind runs, Coriolis applied."""
        return PredictedImpact(self._part("predicted_impact"))

    @property
    def cross_plane_impact(self) -> Optional[EventPoint]:
        """The cross-plane run's impact event, when both wind components were flown."""
        part = self._part("cross_plane_impact")
        return None if part is None else EventPoint(part)

    @property
    def events(self) -> List[Event]:
        """The critical events of the primary flight, in time order."""
        return [Event(e) for e in self._part("events")]

    @property
    def warnings(self) -> List[Warning]:
        """What the user should know about the run, each with its stable code."""
        return [Warning(w) for w in self._part("warnings")]

    @property
    def boosters(self) -> List[Booster]:
        """Every stage the flight drops, flown to the ground from its separation (empty for a
        flight that drops none), as ``run --json`` reports them."""
        return [Booster(b) for b in self._part("boosters")]

    @property
    def solution(self) -> Dict[str, np.ndarray]:
        """The primary flight's Solution rows: one float64 array per column of the Solution
        sheet (:data:`SOLUTION_COLUMNS`: ``talo_s``, ``altitude_ft``, ``range_ft``…), one value
        per row. Empty arrays for a fast run."""
        if self._solution is None:
            self._solution = dict(self._native.solution("primary"))
        return self._solution

    def solution_of(self, flight: str) -> Optional[Dict[str, np.ndarray]]:
        """The Solution columns of ``"primary"``, ``"cross"`` or ``"reference"`` (None when
        that flight was not flown)."""
        s = self._native.solution(flight)
        return None if s is None else dict(s)

    def to_pandas(self) -> Any:
        """The Solution as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Run.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self.solution, columns=SOLUTION_COLUMNS)

    def summary(self) -> Dict[str, Any]:
        """The ``skyaero run --json`` document as a dict."""
        return dict(json.loads(self._native.summary_json()))

    def write_xlsx(self, path: PathLike, force: bool = False) -> None:
        """Write the output workbook (Input, Solution, Critical Events, Phases, charts).

        An existing file is replaced only when it is a skyaero result (or with ``force``); the
        input is never replaced. Raises OutputError.
        """
        self._native.write_xlsx(os.fspath(path), bool(force))

    def __repr__(self) -> str:
        a = self.apogee
        p = self.predicted_impact
        return (
            f"<skyaero.Run apogee {a.altitude_ft:.0f} ft at {a.time_s:.1f} s, impact "
            f"{p.downrange_ft:.0f} ft downrange, {p.crossrange_ft:.0f} ft crossrange>"
        )
