"""skyaero: SKYAERO sounding-rocket trajectory workbooks, flown natively, from Python.

The one way through::

    import skyaero
    deck = skyaero.read("samples/manual-single-stage.xlsx")   # Deck
    run = deck.fly()                                          # Run
    run.apogee.altitude_ft, run.predicted_impact.downrange_ft
    run.solution["altitude_ft"]                               # numpy float64, one per row
    study = skyaero.dispersion(deck, 20_000, uncertainties="samples/manual-uncertainties.toml", seed=7)
    study.downrange_ft, study.statistics["ellipses"]
    skyaero.dispersion(deck, 20_000, uncertainties=..., scenario=["nominal", "ballistic"],
                       radius_ft=[5000], ceiling_ft=49_000).scenario("ballistic").hazard

Errors are :mod:`skyaero.errors` exceptions whose text names the sheet and cell.
:func:`skyaero.dask.dispersion` spreads a study over a Dask cluster.
"""

from . import errors
from ._api import (
    SOLUTION_COLUMNS,
    Booster,
    CoriolisApplied,
    Deck,
    Event,
    EventPoint,
    GroundPoint,
    PredictedImpact,
    Record,
    Run,
    Warning,
    read,
)
from ._native import __version__
from ._study import (
    BOOSTER_COLUMNS,
    RUN_COLUMNS,
    SCENARIOS,
    BoosterRuns,
    ScenarioRuns,
    Study,
    dispersion,
    merge,
)
from .errors import (
    DeckError,
    FlightError,
    InputError,
    OutputError,
    ReadError,
    SkyaeroError,
    UncertaintyError,
)

__all__ = [
    "__version__",
    "read",
    "Deck",
    "Run",
    "Study",
    "ScenarioRuns",
    "BoosterRuns",
    "dispersion",
    "merge",
    "Record",
    "EventPoint",
    "GroundPoint",
    "CoriolisApplied",
    "PredictedImpact",
    "Booster",
    "Event",
    "Warning",
    "SOLUTION_COLUMNS",
    "RUN_COLUMNS",
    "BOOSTER_COLUMNS",
    "SCENARIOS",
    "errors",
    "SkyaeroError",
    "InputError",
    "ReadError",
    "DeckError",
    "UncertaintyError",
    "FlightError",
    "OutputError",
]
