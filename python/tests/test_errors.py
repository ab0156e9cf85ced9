"""Errors are exceptions of a small hierarchy whose text names the sheet and cell."""

from __future__ import annotations

import re

import pytest

import skyaero
from support import MANUAL, UNCERTAINTIES, with_cell


def qe_cell(manual) -> str:
    origin = manual.origins["initial.quadrant_elevation_deg"]
    return re.match(r"Input!([A-Z]+[0-9]+)", origin).group(1)


def test_the_hierarchy():
    assert issubclass(skyaero.ReadError, skyaero.InputError)
    assert issubclass(skyaero.DeckError, skyaero.InputError)
    assert issubclass(skyaero.UncertaintyError, skyaero.InputError)
    assert issubclass(skyaero.InputError, skyaero.SkyaeroError)
    assert issubclass(skyaero.FlightError, skyaero.SkyaeroError)
    assert issubclass(skyaero.OutputError, skyaero.SkyaeroError)
    assert not issubclass(skyaero.FlightError, skyaero.InputError)


def test_a_missing_file_is_a_read_error(tmp_path):
    with pytest.raises(skyaero.ReadError, match=r"cannot read .*nope\.xlsx"):
        skyaero.read(tmp_path / "nope.xlsx")


def test_an_unknown_file_type_says_what_is_expected(tmp_path):
    p = tmp_path / "rocket.txt"
    p.write_text("x")
    with pytest.raises(skyaero.ReadError, match=r"expected a workbook"):
        skyaero.read(p)


def test_text_in_a_number_cell_names_the_sheet_and_cell(manual, tmp_path):
    cell = qe_cell(manual)
    bad = tmp_path / "bad.xlsx"
    with_cell(MANUAL, bad, cell, f'<c r="{cell}" t="inlineStr"><is><t>about 85</t></is></c>')
    with pytest.raises(skyaero.ReadError) as e:
        skyaero.read(bad)
    text = str(e.value)
    assert f"Input!{cell}" in text and "about 85" in text and "expected a number" in text
    assert (e.value.sheet, e.value.cell) == ("Input", cell)


def test_an_invalid_value_is_a_deck_error_naming_its_cell(manual, tmp_path):
    cell = qe_cell(manual)
    bad = tmp_path / "steep.xlsx"
    with_cell(MANUAL, bad, cell, f'<c r="{cell}"><v>120</v></c>')
    with pytest.raises(skyaero.DeckError) as e:
        skyaero.read(bad)
    assert f"Input!{cell}" in str(e.value) and "120" in str(e.value)
    assert (e.value.sheet, e.value.cell) == ("Input", cell)


def test_a_changed_value_is_named_by_its_field(manual):
    with pytest.raises(skyaero.DeckError, match=r"initial\.quadrant_elevation_deg.*120"):
        manual.replace({"initial.quadrant_elevation_deg": 120})
    with pytest.raises(skyaero.DeckError, match="not a deck"):
        skyaero.Deck.from_dict({"title": "nothing else"})


def test_a_flight_that_fails_physically_is_a_flight_error(manual):
    stage = manual.to_dict()["stages"][0]
    weak = [dict(p, thrust_lbf=p["thrust_lbf"] * 0.01) for p in stage["thrust"]]
    deck = manual.replace({"stages[0].thrust": weak})
    with pytest.raises(skyaero.FlightError, match="never left the launcher"):
        deck.fly()


def test_an_output_over_the_input_is_refused(manual):
    before = MANUAL.read_bytes()
    with pytest.raises(skyaero.OutputError, match="input"):
        manual.fly().write_xlsx(MANUAL, force=True)
    assert MANUAL.read_bytes() == before


def test_uncertainties_that_cannot_vary_the_deck(manual, tmp_path):
    with pytest.raises(skyaero.UncertaintyError, match="no uncertainty"):
        skyaero.dispersion(manual, 10, uncertainties=[])
    with pytest.raises(skyaero.UncertaintyError, match="stage"):
        skyaero.dispersion(manual, 10, uncertainties=[{"parameter": "cd_scale", "sigma": 0.1, "stage": 3}])
    bad = tmp_path / "u.toml"
    bad.write_text("[[uncertainty]]\nparameter = 'wobble'\nsigma = 1\n")
    with pytest.raises(skyaero.UncertaintyError, match="u.toml"):
        skyaero.dispersion(manual, 10, uncertainties=bad)
    with pytest.raises(skyaero.UncertaintyError, match="Dispersion table"):
        skyaero.dispersion(manual, 10)
    with pytest.raises(ValueError, match="shard"):
        skyaero.dispersion(manual, 10, uncertainties=UNCERTAINTIES, shard=(2, 2))
