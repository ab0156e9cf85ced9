//! Print setup: the Input sheet's print area against the layout, and the written output
//! workbook's print settings where they follow the layout (the rest is in the integration suite's `print`).

use super::*;
use crate::layout::layout;
use package::{attribute, part, written};

#[test]
fn the_input_print_area_ends_with_the_acknowledgement_table() {
    let l = layout();
    let last = input_last_row(l);
    // Every global row in the main block lies inside the print area.
    for r in &l.rows {
        let at = r.value_at();
        if (INPUT_FIRST_COL..=INPUT_LAST_COL).contains(&at.col) {
            assert!(at.row <= last, "{} at row {}", r.key, at.row);
        }
    }
    // Figure 12's 13 phase rows lie inside it, and the acknowledged-warnings table under them,
    // with its spare rows, ends it.
    assert!(last >= l.weights.at.row + 13);
    let a = &l.acknowledgements;
    assert_eq!(
        last,
        a.at.row + a.rows.unwrap_or(1) as RowNum + a.spare_rows
    );
}

#[test]
fn the_input_sheet_prints_label_value_and_unit_on_at_most_three_portrait_pages() {
    let (_d, path, _) = written();
    let workbook = part(&path, "xl/workbook.xml");
    let l = layout();
    // The main block ends with the acknowledged-warnings table (1-based in the XML).
    let last = input_last_row(l) + 1;
    assert!(
        workbook.contains(&format!("Input!$B$1:$D${last}</definedName>")),
        "{workbook}"
    );
    let xml = part(&path, "xl/worksheets/sheet1.xml");
    assert_eq!(
        attribute(&xml, "pageSetup", "orientation").as_deref(),
        Some("portrait")
    );
    assert_eq!(
        attribute(&xml, "pageSetup", "fitToHeight").as_deref(),
        Some("3")
    );
    // Labels in B, values in C, units in D: every scalar row's three cells are in the area.
    for r in &l.rows {
        let v = r.value_at();
        if v.col == 2 {
            assert!(v.row < last, "{}", r.key);
        }
    }
}

#[test]
fn the_launcher_angles_guidance_is_wrapped_across_the_sheet() {
    // The template carries the sheet (a run's output does not).
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("template.xlsx");
    crate::workbook::template::write_template(&path).unwrap();
    // Sheet 2: the guidance paragraph (row 2) was cut off at column A's edge.
    let xml = part(&path, "xl/worksheets/sheet2.xml");
    let widths = &layout().launcher_angles.widths;
    let last = rust_xlsxwriter::utility::column_number_to_name(widths.len() as u16 - 1);
    assert!(
        xml.contains(&format!("<mergeCell ref=\"A2:{last}2\"/>")),
        "{xml}"
    );
    let row = xml.split("<row r=\"2\"").nth(1).unwrap();
    let height: f64 = attribute(&format!("<row {row}"), "row", "ht")
        .unwrap()
        .parse()
        .unwrap();
    assert!(height >= 30.0, "{height}");
}

/// The manual rocket's output workbook, and reading its package: one part's XML and one
/// attribute of it.
mod package {
    use crate::deck::example::manual_single_stage;
    use crate::sim::{fly_run, Flight};
    use crate::workbook::write_output;
    use std::io::Read;
    use std::path::{Path, PathBuf};

    /// The manual deck's output workbook, written as `skyaero run` writes it (in a temporary
    /// folder, kept while the first value lives), and its flight.
    pub fn written() -> (tempfile::TempDir, PathBuf, Flight) {
        let deck = manual_single_stage();
        let run = fly_run(&deck).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.xlsx");
        write_output(&path, &[], &run).unwrap();
        (dir, path, run.primary().clone())
    }

    /// The text of the part `name` (`xl/worksheets/sheet1.xml`) of the package at `path`.
    pub fn part(path: &Path, name: &str) -> String {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
        let mut xml = String::new();
        zip.by_name(name).unwrap().read_to_string(&mut xml).unwrap();
        xml
    }

    /// The attribute `name` of the first `<tag …>` in `xml`.
    pub fn attribute(xml: &str, tag: &str, name: &str) -> Option<String> {
        let start = xml.find(&format!("<{tag} "))?;
        let element = &xml[start..start + xml[start..].find('>')?];
        let at = element.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(element[at..at + element[at..].find('"')?].to_string())
    }
}
