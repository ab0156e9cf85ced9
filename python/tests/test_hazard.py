"""Failure scenarios, dropped stages and hazard figures: the Python study gives what
`skyaero dispersion --json` and its runs file give for the same study, bit for bit, because both
are the library's study statistics over the same runs."""

from __future__ import annotations

import csv
import json
import math
import pickle
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np
import pytest

import skyaero
from support import MANUAL, SAMPLES, UNCERTAINTIES, cli

RUNS = 240
SEED = 13
SCENARIOS = ["nominal", "drogue-fails", "main-fails", "ballistic"]
RADII_FT = [3000.0, 12000.0]
CEILING_FT = 15000.0
DART = SAMPLES / "two-stage-dart.xlsx"
#: The site of a deck given a longitude: White Sands' launch complex, roughly.
LONGITUDE_DEG = -106.47


def cli_study(deck_path: Path, tmp: Path, *args) -> Tuple[dict, Dict[str, List[List[str]]], List[str]]:
    """`skyaero dispersion --json -` of a study: its JSON, its runs file's rows by scenario, and
    the runs file's header."""
    out = tmp / "study.xlsx"
    done = cli("dispersion", deck_path, "--uncertainties", UNCERTAINTIES, "--runs", RUNS, "--seed", SEED,
               "-o", out, "--json", "-", *args, check=False)
    assert done.returncode in (0, 1), done.stderr
    with open(out.with_suffix(".runs.csv"), newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    header, rows = rows[0], rows[1:]
    by: Dict[str, List[List[str]]] = {}
    for r in rows:
        by.setdefault(r[header.index("scenario")], []).append(r)
    return json.loads(done.stdout), by, header


def column(rows: List[List[str]], header: List[str], name: str) -> np.ndarray:
    return np.array([float(r[header.index(name)]) if r[header.index(name)] else math.nan for r in rows])


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, NaN where the other is NaN."""
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


@pytest.fixture(scope="module")
def manual_study(manual):
    return skyaero.dispersion(manual, RUNS, uncertainties=UNCERTAINTIES, seed=SEED, scenario=SCENARIOS,
                              radius_ft=RADII_FT, ceiling_ft=CEILING_FT, containment=0.99)


@pytest.fixture(scope="module")
def manual_cli(tmp_path_factory):
    return cli_study(MANUAL, tmp_path_factory.mktemp("manual"), "--scenario", ",".join(SCENARIOS),
                     "--radius", ",".join(map(str, RADII_FT)), "--ceiling-ft", CEILING_FT,
                     "--containment", 0.99)


def test_every_scenario_and_hazard_figure_is_the_clis(manual_study, manual_cli):
    expected, _, _ = manual_cli
    got = manual_study.summary()
    assert got["study"] == expected["study"]
    assert got["scenarios"] == expected["scenarios"]
    for key, value in manual_study.statistics.items():
        assert value == expected[key], key
    assert [w.code for w in manual_study.uncertainty_warnings] == [w["code"] for w in expected.get("uncertainty_warnings", [])]


def test_every_scenarios_runs_are_the_runs_files(manual_study, manual_cli):
    _, rows, header = manual_cli
    assert manual_study.scenarios == SCENARIOS
    for name in SCENARIOS:
        sc = manual_study.scenario(name)
        assert sc.scenario == name and len(sc) == RUNS
        mine = rows[name]
        assert [int(r[0]) for r in mine] == sc.run.tolist()
        for col, csv_name in (("apogee_ft", "apogee_ft"), ("downrange_ft", "impact_downrange_ft"),
                              ("crossrange_ft", "impact_crossrange_ft"), ("impact_time_s", "impact_time_s"),
                              ("impact_speed_fps", "impact_speed_fps"), ("impact_weight_lb", "impact_weight_lb"),
                              ("impact_energy_ftlbf", "impact_energy_ftlbf")):
            assert same(getattr(sc, col), column(mine, header, csv_name)), (name, col)
        # The same draws in every scenario.
        for i, d in enumerate(manual_study.delta_columns):
            assert same(manual_study.deltas[:, i], column(mine, header, d)), (name, d)


def test_failed_chutes_land_faster_and_the_hazard_figures_follow_from_the_runs(manual_study):
    speed = {n: np.median(manual_study.scenario(n).impact_speed_fps) for n in SCENARIOS}
    # Under the drogue alone faster than under both; with no chute fastest. (Without its drogue
    # the manual rocket reaches the ground before the main's phase starts.)
    assert speed["nominal"] < speed["main-fails"] < speed["ballistic"]
    assert speed["nominal"] < speed["drogue-fails"] <= speed["ballistic"]
    for name in SCENARIOS:
        sc = manual_study.scenario(name)
        h = sc.hazard
        ok = sc.ok
        distance = np.hypot(sc.downrange_ft[ok], sc.crossrange_ft[ok])
        n = int(ok.sum())
        nearest = lambda values, p: np.sort(values)[max(1, math.ceil(p / 100 * len(values))) - 1]
        assert h["containment"]["share"] == 0.99
        assert h["containment"]["radius_ft"] == nearest(distance, 99.0)
        assert h["impact_distance"]["p50_ft"] == nearest(distance, 50.0)
        assert h["impact_distance"]["max_ft"] == distance.max()
        for e, r in zip(h["beyond_radius"], RADII_FT):
            assert e["limit_ft"] == r and e["runs"] == n
            assert e["runs_beyond"] == int((distance > r).sum())
            assert e["lower"] <= e["probability"] <= e["upper"]
        c = h["above_ceiling"]
        assert c["runs_beyond"] == int((sc.apogee_ft[ok] > CEILING_FT).sum())
        # ½(W/g₀)V² of the landing weight, independently of the library.
        g0 = 9.80665 / 0.3048  # standard gravity, ft/s²
        energy = 0.5 * sc.impact_weight_lb / g0 * sc.impact_speed_fps**2
        assert np.allclose(sc.impact_energy_ftlbf, energy, rtol=1e-12)
        assert h["impact_energy"]["p50_ftlbf"] == nearest(sc.impact_energy_ftlbf[ok], 50.0)
        assert h["impact_speed"]["p90_fps"] == nearest(sc.impact_speed_fps[ok], 90.0)
        assert h["impact_speed"]["p90_mps"] == pytest.approx(h["impact_speed"]["p90_fps"] * 0.3048, rel=1e-15)
    # Zero runs beyond: the upper end of the exact interval is 1 − (α/2)^(1/n).
    far = manual_study.scenario("nominal").hazard
    assert far["upper_bound_with_none_beyond"] == pytest.approx(1 - 0.025 ** (1 / RUNS), rel=1e-12)


def test_the_study_is_its_first_scenario(manual_study):
    first = manual_study.scenario(SCENARIOS[0])
    for name in ("ok", *skyaero.RUN_COLUMNS):
        assert same(getattr(manual_study, name).astype(float), getattr(first, name).astype(float)), name
    assert manual_study.statistics == first.statistics
    assert manual_study.errors == first.errors
    with pytest.raises(KeyError, match="ballistic"):
        skyaero.dispersion(skyaero.read(MANUAL), 5, uncertainties=UNCERTAINTIES).scenario("ballistic")


def test_scenarios_by_name_list_or_commas(manual):
    a = skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, seed=2, scenario="ballistic,nominal")
    b = skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, seed=2, scenario=["ballistic", "nominal", "ballistic"])
    assert a.scenarios == b.scenarios == ["ballistic", "nominal"]
    assert same(a.downrange_ft, b.downrange_ft)
    with pytest.raises(ValueError, match="parachute.*nominal, drogue-fails, main-fails, ballistic"):
        skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, scenario="parachute")
    with pytest.raises(ValueError, match="containment"):
        skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, containment=1.5)
    with pytest.raises(ValueError, match="radius_ft"):
        skyaero.dispersion(manual, 20, uncertainties=UNCERTAINTIES, radius_ft=[-1])


@pytest.fixture(scope="module")
def dart_pair(tmp_path_factory):
    deck = skyaero.read(DART)
    study = skyaero.dispersion(deck, RUNS, uncertainties=UNCERTAINTIES, seed=SEED, scenario="nominal,ballistic",
                               radius_ft=5000)
    return study, cli_study(DART, tmp_path_factory.mktemp("dart"), "--scenario", "nominal,ballistic", "--radius", 5000)


def test_boosters_are_the_clis_with_their_failures(dart_pair):
    study, (expected, rows, header) = dart_pair
    assert study.stages == expected["study"]["boosters"] == [1]
    assert study.summary()["scenarios"] == expected["scenarios"]
    # The model varies the dart's propellant about 0 lb, so some runs are refused: the failures
    # are listed as the CLI lists them, for the flight and its booster.
    assert study.statistics["runs"]["failed"] > 0
    assert study.statistics["failures"] == expected["failures"]
    for name in ("nominal", "ballistic"):
        sc = study.scenario(name)
        (b,) = sc.boosters
        assert b.stage == 1 and b.statistics == {k: v for k, v in next(
            s for s in expected["scenarios"] if s["scenario"] == name)["boosters"][0].items() if k != "stage"}
        for col, csv_name in (("downrange_ft", "downrange_ft"), ("crossrange_ft", "crossrange_ft"),
                              ("impact_time_s", "time_s"), ("impact_speed_fps", "speed_fps"),
                              ("impact_weight_lb", "weight_lb"), ("apogee_ft", "apogee_ft")):
            assert same(getattr(b, col), column(rows[name], header, f"stage1_booster_{csv_name}")), (name, col)
        assert set(b.errors) == set(sc.errors) == set(sc.run[~sc.ok].tolist())
        assert b.latitude_deg is None
    # The nominal booster lands short of the dart.
    nominal = study.scenario("nominal")
    assert np.nanmedian(nominal.boosters[0].downrange_ft) < np.nanmedian(nominal.downrange_ft)


def test_booster_shards_merge_into_the_whole(dart_pair):
    study, _ = dart_pair
    deck = skyaero.read(DART)
    parts = [skyaero.dispersion(deck, RUNS, uncertainties=UNCERTAINTIES, seed=SEED, scenario="nominal,ballistic",
                                radius_ft=5000, shard=(k, 3)) for k in (1, 2, 0)]
    whole = skyaero.merge(pickle.loads(pickle.dumps(parts)))
    assert whole.summary() == study.summary()
    for name in ("nominal", "ballistic"):
        a, b = whole.scenario(name), study.scenario(name)
        for col in skyaero.BOOSTER_COLUMNS:
            assert same(getattr(a.boosters[0], col), getattr(b.boosters[0], col)), col
        assert a.errors == b.errors and a.boosters[0].errors == b.boosters[0].errors


def test_merge_asks_for_one_set_of_hazard_figures(manual):
    a = skyaero.dispersion(manual, 30, uncertainties=UNCERTAINTIES, seed=4, shard=(0, 2), radius_ft=1000)
    b = skyaero.dispersion(manual, 30, uncertainties=UNCERTAINTIES, seed=4, shard=(1, 2), radius_ft=2000)
    with pytest.raises(ValueError, match="hazard"):
        skyaero.merge([a, b])
    whole = skyaero.merge([a, b], radius_ft=[1000, 2000], ceiling_ft=12000)
    one = skyaero.dispersion(manual, 30, uncertainties=UNCERTAINTIES, seed=4, radius_ft=[1000, 2000], ceiling_ft=12000)
    assert whole.summary() == one.summary()
    assert whole.hazard_options["radii_ft"] == [1000.0, 2000.0]


def test_impact_positions_are_the_maps(manual, tmp_path):
    placed = manual.replace({"site.longitude_deg": LONGITUDE_DEG})
    assert placed.site.longitude_deg == LONGITUDE_DEG
    deck_file = tmp_path / "placed.json"
    deck_file.write_text(placed.to_json())
    study = skyaero.dispersion(placed, 50, uncertainties=UNCERTAINTIES, seed=5, scenario="ballistic,nominal")
    geojson = tmp_path / "impacts.geojson"
    cli("dispersion", deck_file, "--uncertainties", UNCERTAINTIES, "--runs", 50, "--seed", 5,
        "--scenario", "ballistic,nominal", "-o", tmp_path / "s.xlsx", "--map", geojson)
    features = json.loads(geojson.read_text())["features"]
    # The map holds each scenario's impacts in its own layer, at the study's positions.
    for name in ("ballistic", "nominal"):
        sub = study.scenario(name)
        runs = {
            f["properties"]["run"]: f["properties"]
            for f in features
            if f["properties"].get("run") is not None and f["properties"].get("scenario") == name
        }
        assert sorted(runs) == sub.run[sub.ok].tolist(), name
        for i in np.flatnonzero(sub.ok):
            p = runs[int(sub.run[i])]
            assert (p["latitude_deg"], p["longitude_deg"]) == (sub.latitude_deg[i], sub.longitude_deg[i])
    # Farther downrange is farther from the site; north of a site whose azimuth is north.
    nominal = study.scenario("nominal")
    assert nominal.latitude_deg is not None and np.all(np.isfinite(nominal.latitude_deg[nominal.ok]))
    assert placed.initial.azimuth_deg == 0 and np.all(nominal.latitude_deg[nominal.ok] > placed.site.latitude_deg)
    frame = study.to_pandas("nominal")
    assert {"latitude_deg", "longitude_deg", "impact_energy_ftlbf"} <= set(frame.columns)
    # Without a longitude there is nothing to place.
    assert skyaero.dispersion(manual, 5, uncertainties=UNCERTAINTIES).latitude_deg is None
