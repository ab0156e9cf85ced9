//! The workbook input side end to end, through the public API: the committed template is what
//! `write_template` writes and reads back as the manual deck; a deck written to an Input sheet
//! reads back; files that are no workbook give errors; .xls and .ods files (converted by
//! LibreOffice, which recalculated every formula) read to the same deck and carry the same white
//! cells. How the reader finds inputs wherever they are and however they are typed, and how it
//! reports missing and mistyped ones, is tested against the layout inside the crate
//! (`src/workbook/read/tests.rs`).
//!
//! `SKYAERO_BLESS=1 cargo test --test suite workbook_input::` rewrites the committed template
//! `templates/skyaero-template.xlsx`; the .xls/.ods fixtures are regenerated as
//! `tests/data/workbooks/README.md` describes.

use crate::support::reading::{bare, read_err, read_ok, repo};
use serde_json::Value as Json;
use skyaero::example::manual_single_stage;
use skyaero::files::{write_input_workbook, write_template};
use skyaero::{read_deck, Deck, ReadError, ReadResult};
use std::path::Path;

const TEMPLATE: &str = "templates/skyaero-template.xlsx";

const FIXTURES: &str = "tests/data/workbooks";

/// A workbook with a deck's Input sheets, saved to `path`.
fn save_deck(deck: &Deck, path: &Path) {
    write_input_workbook(path, &[], deck).unwrap();
}

#[test]
fn the_committed_template_is_what_write_template_produces() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("template.xlsx");
    write_template(&fresh).unwrap();
    let committed = repo(TEMPLATE);
    if std::env::var_os("SKYAERO_BLESS").is_some() {
        write_template(&committed).unwrap();
    }
    let a = std::fs::read(&fresh).unwrap();
    let b = std::fs::read(&committed).expect("templates/skyaero-template.xlsx is committed");
    assert!(
        a == b,
        "{TEMPLATE} differs from write_template's output: run SKYAERO_BLESS=1 cargo test --test suite \
         workbook_input:: to regenerate it"
    );
}

#[test]
fn the_template_is_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.xlsx"), dir.path().join("b.xlsx"));
    write_template(&a).unwrap();
    write_template(&b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn the_template_reads_back_as_the_manual_deck() {
    let r = read_ok(&repo(TEMPLATE));
    assert_eq!(bare(r.deck.clone()), manual_single_stage());
    assert!(
        r.provenance.warnings.is_empty(),
        "{:?}",
        r.provenance.warnings
    );
    // Every computed cell the engine cross-checks is carried, with its origin.
    assert_eq!(r.provenance.cached.len(), 12, "{:?}", r.provenance.cached);
    assert_eq!(
        r.provenance.origins["initial.altitude_ft"],
        "Input!C30 (Initial Altitude (MSL))"
    );
    assert_eq!(
        r.provenance.origins["site.launch_temperature_f"],
        "Input!C21 (Launch Site Temperature, deg F (at 6ft AGL))"
    );
    assert!(r
        .provenance
        .origins
        .contains_key("stages[0].thrust[26].thrust_lbf"));
    assert!(r
        .found
        .iter()
        .any(|f| f.key == "chutes.main.deploy_time_s" && f.value == "FALSE"));
}

#[test]
fn a_macro_workbook_reads_like_an_xlsx() {
    let dir = tempfile::tempdir().unwrap();
    let xlsm = dir.path().join("SKYAERO v7.6.1.XLSM");
    std::fs::copy(repo(TEMPLATE), &xlsm).unwrap();
    assert_eq!(bare(read_ok(&xlsm).deck), manual_single_stage());
}

#[test]
fn the_template_flies_without_cached_cell_warnings() {
    // The white cells the template caches are the engine's own values, so a run of the read
    // deck has nothing to warn about them.
    let r = read_ok(&repo(TEMPLATE));
    // Flown with the workbook's provenance, so its carried white cells are compared.
    assert!(!r.provenance.cached.is_empty());
    let run = r.prepare().unwrap().fly(skyaero::Fidelity::Full).unwrap();
    let cached: Vec<_> = run
        .warnings()
        .iter()
        .filter(|w| w.message.contains("the workbook carries"))
        .collect();
    assert!(cached.is_empty(), "{cached:?}");
}

#[test]
fn blank_texts_stay_blank() {
    // A blank value under its block's "Value" header is blank, not the note beside it.
    let dir = tempfile::tempdir().unwrap();
    let mut deck = manual_single_stage();
    deck.title = String::new();
    deck.stages[0].motor_name = String::new();
    let path = dir.path().join("blank.xlsx");
    save_deck(&deck, &path);
    assert_eq!(bare(read_ok(&path).deck), deck);
}

#[test]
fn files_that_are_not_workbooks_give_errors() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.xlsx");
    let bytes: Vec<u8> = (0u32..4096)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(&junk, bytes).unwrap();
    assert!(matches!(read_deck(&junk), Err(ReadError::Workbook(_))));
    let zip_junk = dir.path().join("zip.xlsx");
    std::fs::write(&zip_junk, b"PK\x03\x04 not really a zip").unwrap();
    assert!(read_deck(&zip_junk).is_err());
    let txt = dir.path().join("deck.txt");
    std::fs::write(&txt, "hello").unwrap();
    assert!(read_err(&txt).contains("unknown file type"));
    let missing = dir.path().join("absent.ods");
    assert!(matches!(read_deck(&missing), Err(ReadError::Workbook(_))));
}

/// Two JSON values equal, numbers to a relative tolerance.
fn close(a: &Json, b: &Json, rel: f64, path: &str) -> Result<(), String> {
    match (a, b) {
        (Json::Number(x), Json::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let scale = x.abs().max(y.abs()).max(f64::MIN_POSITIVE);
            if (x - y).abs() / scale <= rel {
                Ok(())
            } else {
                Err(format!("{path}: {x} vs {y}"))
            }
        }
        (Json::Array(x), Json::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .try_for_each(|(i, (x, y))| close(x, y, rel, &format!("{path}[{i}]"))),
        (Json::Object(x), Json::Object(y)) if x.len() == y.len() => {
            x.iter().try_for_each(|(k, v)| {
                let w = y.get(k).ok_or_else(|| format!("{path}.{k} missing"))?;
                close(v, w, rel, &format!("{path}.{k}"))
            })
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} vs {b}")),
    }
}

/// The fixture's cached white cells, which LibreOffice recalculated from the formulas, agree with
/// the engine's values that the template caches.
fn assert_same_white_cells(r: &ReadResult, rel: f64) {
    let template = read_ok(&repo(TEMPLATE));
    assert_eq!(r.provenance.cached.len(), 12);
    for (k, v) in &template.provenance.cached {
        let w = r.provenance.cached[k];
        assert!((v - w).abs() <= rel * v.abs(), "{k}: {v} vs {w}");
    }
}

#[test]
fn the_xls_fixture_reads_to_the_same_deck() {
    let r = read_ok(&repo(&format!("{FIXTURES}/skyaero-template.xls")));
    assert_eq!(bare(r.deck.clone()), manual_single_stage());
    assert_same_white_cells(&r, 1e-14);
}

#[test]
fn the_ods_fixture_reads_to_the_same_deck() {
    // LibreOffice writes ODS numbers with 15 significant digits, so values like the nozzle exit
    // area 35.341/2116.229 come back rounded there; everything else is exact.
    let r = read_ok(&repo(&format!("{FIXTURES}/skyaero-template.ods")));
    let got = serde_json::to_value(bare(r.deck.clone())).unwrap();
    let want = serde_json::to_value(manual_single_stage()).unwrap();
    close(&got, &want, 1e-14, "deck").unwrap();
    assert_same_white_cells(&r, 1e-14);
    assert_eq!(
        r.provenance.origins["initial.altitude_ft"],
        "Input!C30 (Initial Altitude (MSL))"
    );
}
