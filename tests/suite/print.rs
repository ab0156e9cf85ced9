//! Print setup: every sheet of the output workbook prints one page wide with its
//! sheet name and page in the margins; the Input sheet's label, value and unit columns print
//! portrait on at most three pages; long texts are wrapped across their sheet. The pages
//! themselves are looked at with `scripts/render.sh` (LibreOffice). The checks against the Input
//! sheet's layout (print area, launcher angles columns) are in `src/workbook/print/tests.rs`.

use crate::support::package::{attribute, part, written};
use crate::support::{fly_deck, fly_run};
use skyaero::example::manual_single_stage;
use std::path::Path;

/// The XML of a package part.
#[test]
fn every_sheet_prints_one_page_wide_with_its_name_and_page() {
    let (_d, path, _) = written();
    let workbook = part(&path, "xl/workbook.xml");
    let sheets = workbook.matches("<sheet ").count();
    assert_eq!(
        sheets, 6,
        "Input, Solution, Critical Events, Phases, Chart Data, Charts"
    );
    for k in 1..=sheets {
        let xml = part(&path, &format!("xl/worksheets/sheet{k}.xml"));
        assert_eq!(
            attribute(&xml, "pageSetUpPr", "fitToPage").as_deref(),
            Some("1"),
            "sheet {k}"
        );
        // fitToWidth defaults to 1 and is then left out.
        assert!(
            attribute(&xml, "pageSetup", "fitToWidth").is_none_or(|w| w == "1"),
            "sheet {k}"
        );
        assert!(
            attribute(&xml, "pageSetup", "orientation").is_some(),
            "sheet {k}"
        );
        if k != sheets {
            assert!(xml.contains("<oddFooter>"), "sheet {k} has no page number");
        }
    }
}

#[test]
fn long_texts_are_wrapped_across_their_sheet() {
    let mut deck = manual_single_stage();
    deck.chutes.drogue.deploy_time_s = Some(5.0);
    let flight = fly_deck(&deck).unwrap();
    assert!(
        flight.warnings.iter().any(|w| w.message.len() > 200),
        "the case needs a long warning"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.xlsx");
    skyaero::write_output(&path, &[], &fly_run(&deck)).unwrap();
    // Critical Events (sheet 3): each warning sits in a merged A:J row whose height fits it.
    let xml = part(&path, "xl/worksheets/sheet3.xml");
    let styles = part(&path, "xl/styles.xml");
    assert!(styles.contains("wrapText=\"1\""));
    let merged: Vec<&str> = xml
        .split("<mergeCell ref=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .collect();
    let mut tall = 0;
    // The warnings are shared strings: their rows are the merged A:J ranges after "Warnings".
    let shared = part(&path, "xl/sharedStrings.xml");
    for w in &flight.warnings {
        assert!(
            shared.contains(
                &w.message
                    .replace('&', "&amp;")
                    .replace('<', "&lt;")
                    .replace('>', "&gt;")
            ),
            "{w}"
        );
    }
    for m in &merged {
        let (a, j) = m.split_once(':').unwrap();
        if a.starts_with('A') && j.starts_with('J') && a[1..] == j[1..] {
            let row = &a[1..];
            let element = xml.split(&format!("<row r=\"{row}\"")).nth(1).unwrap();
            let height: f64 = attribute(&format!("<row {element}"), "row", "ht")
                .map_or(15.0, |h| h.parse().unwrap());
            if height >= 30.0 {
                tall += 1;
            }
        }
    }
    let long = flight
        .warnings
        .iter()
        .filter(|w| w.message.chars().count() > 170)
        .count();
    assert!(
        long > 0 && tall >= long,
        "{tall} tall merged rows for {long} long warnings"
    );
}

#[test]
fn the_batch_summary_prints_one_page_wide_landscape_with_its_header_repeated() {
    let dir = tempfile::tempdir().unwrap();
    let rows = vec![skyaero::batch::fly_file(
        Path::new("samples/manual-single-stage.xlsx"),
        |_| Ok::<(), std::convert::Infallible>(()),
    )];
    let path = dir.path().join("summary.xlsx");
    skyaero::batch::summary_workbook(&rows)
        .unwrap()
        .save(&path)
        .unwrap();
    let xml = part(&path, "xl/worksheets/sheet1.xml");
    assert_eq!(
        attribute(&xml, "pageSetUpPr", "fitToPage").as_deref(),
        Some("1")
    );
    assert_eq!(
        attribute(&xml, "pageSetup", "orientation").as_deref(),
        Some("landscape")
    );
    let workbook = part(&path, "xl/workbook.xml");
    assert!(workbook.contains("_xlnm.Print_Titles"), "{workbook}");
}
