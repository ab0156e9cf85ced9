//! Inputs the reader cannot place say where they probably are; labels two cells match equally
//! are refused naming both; a table with data after a blank row is refused as ambiguous; a
//! formula saved without its result is named as such.

use super::tests::{load_sheets, save_deck, two_stage_deck, Sheet};
use crate::layout::{layout, CellRef};
use calamine::Data;
use rust_xlsxwriter::{Formula, Workbook};
use std::path::{Path, PathBuf};

/// The two-stage deck's workbook with its Input sheet edited, saved as plain values; formulas
/// (cell, formula) are written without a saved result.
fn edited(
    dir: &Path,
    name: &str,
    edit: impl Fn(&mut Sheet),
    formulas: &[(CellRef, &str)],
) -> PathBuf {
    let original = dir.join(format!("{name}-original.xlsx"));
    save_deck(&two_stage_deck(), &original);
    let mut sheets = load_sheets(&original);
    let input = sheets.iter_mut().find(|s| s.name == "Input").unwrap();
    edit(input);
    let mut wb = Workbook::new();
    for s in &sheets {
        let ws = wb.add_worksheet();
        ws.set_name(&s.name).unwrap();
        for (r, c, d) in &s.cells {
            if s.name == "Input" && formulas.iter().any(|(at, _)| (at.row, at.col) == (*r, *c)) {
                continue;
            }
            match d {
                Data::Float(v) => ws.write_number(*r, *c, *v).map(|_| ()),
                Data::Int(v) => ws.write_number(*r, *c, *v as f64).map(|_| ()),
                Data::Bool(b) => ws.write_boolean(*r, *c, *b).map(|_| ()),
                Data::String(t) => ws.write_string(*r, *c, t).map(|_| ()),
                _ => Ok(()),
            }
            .unwrap();
        }
        if s.name == "Input" {
            for (at, f) in formulas {
                ws.write_formula(at.row, at.col, Formula::new(*f)).unwrap();
            }
        }
    }
    let path = dir.join(format!("{name}.xlsx"));
    wb.save(&path).unwrap();
    if !formulas.is_empty() {
        drop_formula_results(&path);
    }
    path
}

/// The workbook with every formula's saved result removed, as a script that writes formulas
/// without computing them leaves it.
fn drop_formula_results(path: &Path) {
    use std::io::{Read, Write};
    let bytes = std::fs::read(path).unwrap();
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name.starts_with("xl/worksheets/") {
            let mut text = String::from_utf8(data).unwrap();
            while let Some(start) = text.find("</f><v") {
                let end = text[start..].find("</v>").unwrap() + start + 4;
                text.replace_range(start + 4..end, "");
            }
            data = text.into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&data).unwrap();
    }
    let bytes = out.finish().unwrap().into_inner();
    std::fs::write(path, bytes).unwrap();
}

fn set(s: &mut Sheet, at: CellRef, d: Data) {
    s.cells.retain(|(r, c, _)| (*r, *c) != (at.row, at.col));
    s.cells.push((at.row, at.col, d));
}

/// The absolute label cell of a stage row in stage `n` (1-based).
fn stage_label(key: &str, n: usize) -> CellRef {
    let s = &layout().stages;
    let row = s.rows.iter().find(|r| r.key == key).unwrap();
    s.origins[n - 1].offset(row.at)
}

fn error(path: &Path) -> String {
    match super::read_deck_file(path) {
        Ok(_) => panic!("{} should not read", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_missing_label_names_the_cells_most_like_it() {
    let dir = tempfile::tempdir().unwrap();
    let at = stage_label("nozzle_exit_area_ft2", 1);
    let path = edited(
        dir.path(),
        "noz",
        |s| set(s, at, Data::String("Noz. Exit Ar.".into())),
        &[],
    );
    let e = error(&path);
    assert!(
        e.contains(&format!("did you mean `Input!{at}` \"Noz. Exit Ar.\"")),
        "{e}"
    );
    let r = layout().row("site.latitude_deg").unwrap().at;
    let path = edited(
        dir.path(),
        "lat",
        |s| set(s, r, Data::String("Geodetic Lat.".into())),
        &[],
    );
    let e = error(&path);
    assert!(e.contains(&format!("`Input!{r}` \"Geodetic Lat.\"")), "{e}");
}

#[test]
fn a_label_found_by_its_words_is_read_and_two_equal_ones_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let at = stage_label("nozzle_exit_area_ft2", 1);
    let path = edited(
        dir.path(),
        "engine",
        |s| set(s, at, Data::String("Engine Nozzle Exit Area, ft^2".into())),
        &[],
    );
    let r = super::read_deck_file(&path).unwrap();
    assert_eq!(
        r.deck.stages[0].nozzle_exit_area_ft2,
        two_stage_deck().stages[0].nozzle_exit_area_ft2
    );
    assert_eq!(
        r.provenance.origins["stages[0].nozzle_exit_area_ft2"],
        format!("Input!{} (Engine Nozzle Exit Area, ft^2)", at.right(1))
    );
    // A second cell in the same block with the same words and a number beside it.
    let other = at.down(40);
    let path = edited(
        dir.path(),
        "tie",
        |s| {
            set(s, at, Data::String("Engine Nozzle Exit Area".into()));
            set(s, other, Data::String("Engine Nozzle Exit Area".into()));
            set(s, other.right(1), Data::Float(0.5));
        },
        &[],
    );
    let e = error(&path);
    assert!(e.contains("match it equally"), "{e}");
    assert!(
        e.contains(&format!("Input!{at}")) && e.contains(&format!("Input!{other}")),
        "{e}"
    );
}

#[test]
fn a_thrust_table_with_rows_after_a_blank_row_is_refused_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let s = &layout().stages;
    let table = s.tables.iter().find(|t| t.key == "thrust").unwrap();
    let header = s.origins[0].offset(table.at);
    let path = edited(
        dir.path(),
        "gap",
        |sheet| {
            // Every cell of the stage 1 block from the table's third data row down moves one row
            // down, as a row inserted there would move them.
            for (r, c, _) in &mut sheet.cells {
                if *r >= header.row + 3 && (header.col..header.col + 10).contains(c) {
                    *r += 1;
                }
            }
        },
        &[],
    );
    let e = error(&path);
    let blank = header.row + 3 + 1;
    assert!(
        e.contains(&format!(
            "a blank row {blank} with data after it in rows {}-",
            blank + 1
        )),
        "{e}"
    );
    assert!(e.contains("delete the blank row"), "{e}");
}

#[test]
fn a_formula_with_no_saved_result_is_named_with_how_to_compute_it() {
    let dir = tempfile::tempdir().unwrap();
    let at = stage_label("propellant_weight_lb", 1).right(1);
    let path = edited(dir.path(), "formula", |_| {}, &[(at, "=2+1.5")]);
    let e = error(&path);
    assert!(e.contains(&format!("Input!{at}")), "{e}");
    assert!(e.contains("a formula with no saved result (=2+1.5)"), "{e}");
    assert!(e.contains("LibreOffice"), "{e}");
}

#[test]
fn a_label_map_places_inputs_by_cell_or_by_label_and_a_template_lists_them() {
    use super::{read_deck_file_with_labels, LabelMap};
    let dir = tempfile::tempdir().unwrap();
    let label = layout().row("site.latitude_deg").unwrap().at;
    let path = edited(
        dir.path(),
        "custom",
        |s| set(s, label, Data::String("Pad position (N)".into())),
        &[],
    );
    assert!(error(&path).contains("Geodetic Latitude"));
    let want = two_stage_deck().site.latitude_deg;
    let by_cell = LabelMap::from_toml(&format!(
        "\"site.latitude_deg\" = \"Input!{}\"",
        label.right(1)
    ))
    .unwrap();
    let r = read_deck_file_with_labels(&path, &by_cell).unwrap();
    assert_eq!(r.deck.site.latitude_deg, want);
    assert_eq!(
        r.provenance.origins["site.latitude_deg"],
        format!("Input!{} (from the label map)", label.right(1))
    );
    let by_label = LabelMap::from_toml("\"site.latitude_deg\" = \"pad position (n)\"").unwrap();
    let r = read_deck_file_with_labels(&path, &by_label).unwrap();
    assert_eq!(r.deck.site.latitude_deg, want);
    // A map pointing at a text cell is refused naming the cell, never read as something else.
    let wrong = LabelMap::from_toml(&format!("\"site.latitude_deg\" = \"{label}\"")).unwrap();
    let e = read_deck_file_with_labels(&path, &wrong)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("Input!{label} (from the label map)")),
        "{e}"
    );
    // The template of a read lists every scalar input at its value cell and reads back.
    let original = dir.path().join("custom-original.xlsx");
    let read = super::read_deck_file(&original).unwrap();
    let template = LabelMap::template(&read.found);
    assert!(
        template.contains(&format!(
            "\"site.latitude_deg\" = \"Input!{}\"",
            label.right(1)
        )),
        "{template}"
    );
    let map = LabelMap::from_toml(&template).unwrap();
    let again = read_deck_file_with_labels(&path, &map).unwrap();
    let mut deck = again.deck;
    deck.initial.workbook_launcher_length_ft = None;
    assert_eq!(deck, two_stage_deck());
}

/// The wind table's title and header cells on the Input sheet, and its first data cell.
fn wind_table_cells() -> (Vec<CellRef>, CellRef) {
    let w = &layout().wind;
    let header = w.at;
    let mut texts: Vec<CellRef> = (0..3).map(|k| header.right(k)).collect();
    texts.push(CellRef::new(header.row - 1, header.col));
    (texts, CellRef::new(header.row + 1, header.col))
}

#[test]
fn a_wind_table_no_title_or_header_names_is_refused_when_the_selector_flies_wind() {
    let dir = tempfile::tempdir().unwrap();
    let (texts, first) = wind_table_cells();
    let path = edited(
        dir.path(),
        "wind-unnamed",
        |sheet| {
            sheet
                .cells
                .retain(|(r, c, _)| !texts.contains(&CellRef::new(*r, *c)));
        },
        &[],
    );
    let e = error(&path);
    let last = CellRef::new(first.row + 3, first.col + 2);
    assert!(e.contains(&format!("Input!{first}:{last}")), "{e}");
    assert!(e.contains("\"Wind Table of Input\""), "{e}");
    assert!(e.contains("\"N-S component, ft/s\""), "{e}");
}

#[test]
fn a_wind_table_no_title_or_header_names_is_a_warning_when_the_selector_says_none() {
    let dir = tempfile::tempdir().unwrap();
    let (texts, first) = wind_table_cells();
    let selector = layout()
        .rows
        .iter()
        .find(|r| r.key == "wind.component")
        .unwrap()
        .at
        .right(1);
    let path = edited(
        dir.path(),
        "wind-unnamed-none",
        |sheet| {
            sheet
                .cells
                .retain(|(r, c, _)| !texts.contains(&CellRef::new(*r, *c)));
            for (r, c, d) in &mut sheet.cells {
                if CellRef::new(*r, *c) == selector {
                    *d = Data::String("none".into());
                }
            }
        },
        &[],
    );
    let read = super::read_deck_file(&path).expect("a deck flying no wind reads");
    assert!(read.deck.wind.profile.is_empty());
    let warnings: Vec<String> = read
        .provenance
        .warnings
        .iter()
        .map(|w| w.message.clone())
        .collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains(&format!("Input!{first}:")) && w.contains("it is not read")),
        "{warnings:?}"
    );
}
