"""The deck and run API: attribute access, plain data both ways, changed copies, typed results,
numpy columns, and the same numbers as `skyaero run --json` for every sample."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import skyaero
from support import MANUAL, MANUAL_WIND, SAMPLES, cli, cli_json, every_sample, with_cell


def test_deck_parts_are_attributes_named_as_the_json_deck(manual):
    assert manual.initial.quadrant_elevation_deg == 85.0
    assert manual.initial.altitude_ft == 1898.0
    assert len(manual.stages) == 1
    assert manual.stages[0].drag[0].mach == 0.01
    assert manual.to_dict()["initial"]["quadrant_elevation_deg"] == 85.0
    assert manual.source.endswith("manual-single-stage.xlsx")
    assert manual.origins["initial.quadrant_elevation_deg"].startswith("Input!")


def test_a_deck_is_read_only(manual):
    with pytest.raises(AttributeError, match="replace"):
        manual.title = "x"
    with pytest.raises(AttributeError, match="replace"):
        manual.initial.quadrant_elevation_deg = 80


def test_to_dict_from_dict_round_trips_and_flies_the_same(manual):
    again = skyaero.Deck.from_dict(manual.to_dict())
    assert again == manual
    assert again.fly().summary()["apogee"] == manual.fly().summary()["apogee"]


def test_replace_changes_only_what_it_names(manual):
    lower = manual.replace({"initial.quadrant_elevation_deg": 80})
    assert lower.initial.quadrant_elevation_deg == 80
    assert manual.initial.quadrant_elevation_deg == 85
    assert lower.to_dict()["stages"] == manual.to_dict()["stages"]
    # A lower launcher flies farther and lower.
    a, b = manual.fly(), lower.fly()
    assert b.predicted_impact.downrange_ft > a.predicted_impact.downrange_ft
    assert b.apogee.altitude_ft < a.apogee.altitude_ft
    # Sections by keyword, numbers from numpy.
    same = manual.replace(initial={"quadrant_elevation_deg": np.float64(80.0)})
    assert same == lower


def test_replace_a_weight_and_a_table_given_as_rows(manual):
    heavier = manual.replace({"stages[0].structure_weight_lb": manual.stages[0].structure_weight_lb + 10})
    assert heavier.fly().apogee.altitude_ft < manual.fly().apogee.altitude_ft
    rows = np.array([[p.mach, p.cd_power_on * 2, p.cp_base] for p in manual.stages[0].drag])
    draggy = manual.replace({"stages.0.drag": rows})
    assert draggy.stages[0].drag[1].cd_power_on == pytest.approx(manual.stages[0].drag[1].cd_power_on * 2)
    assert draggy.fly().apogee.altitude_ft < manual.fly().apogee.altitude_ft


def test_replace_refuses_a_field_the_deck_has_not(manual):
    with pytest.raises(KeyError, match="initial.qe"):
        manual.replace({"initial.qe": 80})
    with pytest.raises(KeyError, match="stages"):
        manual.replace({"stages[3].structure_weight_lb": 1})


def test_a_deck_pickles_with_its_origins(manual):
    again = pickle.loads(pickle.dumps(manual))
    assert again == manual
    assert again.origins == manual.origins
    assert again.source == manual.source


def test_a_pickled_deck_keeps_the_readers_warnings(manual, tmp_path):
    # A blank wind selector is read as no wind, with a warning naming the cell.
    cell = manual.origins["wind.component"].split(" ")[0].removeprefix("Input!")
    blank = tmp_path / "blank-selector.xlsx"
    with_cell(MANUAL, blank, cell, f'<c r="{cell}"/>')
    deck = skyaero.read(blank)
    read = [w for w in deck.fly().warnings if w.code == "workbook"]
    assert read and "wind selector is blank" in read[0].message
    again = pickle.loads(pickle.dumps(deck))
    assert again.fly().warnings == deck.fly().warnings
    # A changed copy keeps them too: they are about the workbook, not the value changed.
    assert [w for w in deck.replace({"initial.quadrant_elevation_deg": 84}).fly().warnings if w.code == "workbook"] == read


def test_replace_sets_an_optional_field_the_deck_leaves_out(manual):
    assert "longitude_deg" not in manual.to_dict()["site"]
    placed = manual.replace({"site.longitude_deg": -106.47})
    assert placed.site.longitude_deg == -106.47
    assert manual.replace(site={"longitude_deg": -106.47}) == placed
    with pytest.raises(KeyError, match="site.longitude"):
        manual.replace({"site.longitude": -106.47})


def test_boosters_and_the_impacts_position_are_run_jsons(tmp_path):
    deck = skyaero.read(SAMPLES / "two-stage-dart.xlsx").replace({"site.longitude_deg": -106.47})
    deck_file = tmp_path / "dart.json"
    deck_file.write_text(deck.to_json())
    expected = cli_json("run", deck_file, "-o", tmp_path / "out.xlsx", "--json", "-")
    run = deck.fly()
    p = run.predicted_impact
    assert (p.latitude_deg, p.longitude_deg) == (expected["impact"]["latitude_deg"], expected["impact"]["longitude_deg"])
    (b,) = run.boosters
    assert isinstance(b, skyaero.Booster) and b.stage == 1 and b.error is None
    mine = b.to_dict()
    # The booster's position is where its north/east offset lies from the site: farther
    # north (the azimuth is north) than the launcher, and short of the dart.
    assert mine.pop("latitude_deg") > deck.site.latitude_deg
    assert math.isfinite(mine.pop("longitude_deg"))
    assert mine == {"error": None, **expected["boosters"][0]}
    assert b.downrange_ft < p.downrange_ft
    # Without a longitude the position is NaN and the boosters are still there.
    plain = skyaero.read(SAMPLES / "two-stage-dart.xlsx").fly()
    assert math.isnan(plain.predicted_impact.latitude_deg) and math.isnan(plain.boosters[0].latitude_deg)
    assert skyaero.read(MANUAL).fly().boosters == []


def test_run_results_are_typed(manual):
    run = manual.fly()
    assert isinstance(run.apogee, skyaero.EventPoint)
    assert isinstance(run.impact, skyaero.EventPoint)
    assert isinstance(run.predicted_impact, skyaero.PredictedImpact)
    assert isinstance(run.predicted_impact.before_coriolis, skyaero.GroundPoint)
    assert run.apogee.altitude_ft > 10_000
    assert run.impact.time_s > run.apogee.time_s
    names = [e.event for e in run.events]
    assert names[0] == "ignition_1" and "liftoff" in names and names[-1] == "impact"
    assert "burnout_1" in names and "apogee" in names
    times = [e.time_s for e in run.events]
    assert times == sorted(times)
    for w in run.warnings:
        assert isinstance(w, skyaero.Warning) and w.code and w.message
    # With no wind the downrange is the impact event's range.
    assert run.predicted_impact.wind == "none"
    assert run.predicted_impact.before_coriolis.downrange_ft == pytest.approx(run.impact.range_ft - manual.initial.range_ft, abs=1e-6)


def test_solution_columns_are_float64_arrays_of_one_length(manual):
    run = manual.fly()
    sol = run.solution
    assert list(sol) == skyaero.SOLUTION_COLUMNS
    assert {"talo_s", "altitude_ft", "range_ft", "velocity_fps", "mach"} <= set(sol)
    n = len(sol["talo_s"])
    assert n > 100
    for name, column in sol.items():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64, name
        assert column.shape == (n,), name
    assert np.all(np.diff(sol["talo_s"]) >= 0)
    # The rows hold the events: the highest row is the apogee, the last the impact.
    assert sol["altitude_ft"].max() == pytest.approx(run.apogee.altitude_ft, rel=1e-12)
    assert sol["talo_s"][-1] == pytest.approx(run.impact.time_s, rel=1e-12)
    frame = run.to_pandas()
    assert list(frame.columns) == skyaero.SOLUTION_COLUMNS and len(frame) == n


def test_fast_runs_have_no_rows_and_agree_with_full(manual):
    full, fast = manual.fly(), manual.fly(fast=True)
    assert fast.fast and not full.fast
    assert len(fast.solution["talo_s"]) == 0
    assert fast.apogee.altitude_ft == pytest.approx(full.apogee.altitude_ft, rel=1e-6)
    assert abs(fast.predicted_impact.downrange_ft - full.predicted_impact.downrange_ft) < 1.0


def test_both_wind_runs_give_the_cross_and_reference_solutions():
    run = skyaero.read(MANUAL_WIND).fly()
    assert run.predicted_impact.wind == "both"
    assert run.cross_plane_impact is not None
    cross = run.solution_of("cross")
    assert cross is not None and cross["talo_s"].dtype == np.float64
    assert abs(run.predicted_impact.crossrange_ft) > 100
    assert skyaero.read(MANUAL).fly().solution_of("cross") is None


def test_write_xlsx_writes_a_result_and_replaces_only_results(manual, tmp_path):
    run = manual.fly()
    out = tmp_path / "manual.skyaero.xlsx"
    run.write_xlsx(out)
    assert out.stat().st_size > 10_000
    run.write_xlsx(out)  # its own result may be replaced
    mine = tmp_path / "mine.xlsx"
    mine.write_bytes(b"not a skyaero result")
    with pytest.raises(skyaero.OutputError, match="refusing to replace"):
        run.write_xlsx(mine)
    assert mine.read_bytes() == b"not a skyaero result"
    run.write_xlsx(mine, force=True)
    assert mine.stat().st_size > 10_000


@pytest.mark.parametrize("sample", every_sample(), ids=lambda p: p.name)
def test_every_sample_flies_as_skyaero_run_json(sample, tmp_path):
    expected = cli_json("run", sample, "-o", tmp_path / "out.xlsx", "--json", "-")
    run = skyaero.read(sample).fly()
    assert run.summary() == expected
    # The typed objects carry the same numbers.
    assert run.apogee.altitude_ft == expected["apogee"]["altitude_ft"]
    assert run.apogee.time_s == expected["apogee"]["time_s"]
    assert run.predicted_impact.downrange_ft == expected["impact"]["downrange_ft"]
    assert run.predicted_impact.crossrange_ft == expected["impact"]["crossrange_ft"]
    assert run.impact.velocity_fps == expected["impact"]["velocity_fps"]
    assert [e.event for e in run.events] == [e["event"] for e in expected["events"]]
    assert [w.code for w in run.warnings] == [w["code"] for w in expected["warnings"]]
    boosters = [{k: v for k, v in b.to_dict().items() if k not in ("latitude_deg", "longitude_deg")}
                for b in run.boosters]
    assert boosters == [{"error": None, **b} for b in expected.get("boosters", [])]


def test_the_skyaero_command_is_installed(tmp_path):
    out = tmp_path / "manual.skyaero.xlsx"
    done = cli("run", MANUAL, "-o", out)
    assert out.exists() and "apogee" in done.stdout.lower()
    missing = cli("run", tmp_path / "missing.xlsx", check=False)
    assert missing.returncode == 2 and "missing.xlsx" in missing.stderr
    assert cli("--version").stdout.startswith("skyaero ")


def test_nan_fields_survive_as_nan():
    # JSON writes non-finite numbers as null; the records give NaN back.
    p = skyaero.EventPoint({"time_s": None, "altitude_ft": 1.0, "range_ft": 0.0, "velocity_fps": 0.0})
    assert math.isnan(p.time_s) and p == skyaero.EventPoint(p.to_dict())
