//! `skyaero batch` end to end: a hundred workbooks with three broken ones finish, the three are
//! reported with their errors, the summary has a row per file, and the exit status is non-zero.

use crate::support::fly_deck;
use std::process::Command;

#[test]
fn a_batch_of_100_with_3_broken_reports_them_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sample = std::fs::read("samples/manual-single-stage.xlsx").unwrap();
    for i in 0..97 {
        std::fs::write(d.join(format!("good-{i:03}.xlsx")), &sample).unwrap();
    }
    // Three ways to be broken: not a workbook, a deck that fails validation, one that never
    // leaves the launcher (weight far above thrust).
    std::fs::write(d.join("broken-zip.xlsx"), b"this is not a zip file").unwrap();
    let mut deck = skyaero::example::manual_single_stage();
    deck.initial.yaw_wavelength_ft = -1.0;
    std::fs::write(d.join("broken-invalid.json"), deck.to_json()).unwrap();
    let mut heavy = skyaero::example::manual_single_stage();
    heavy.stages[0].structure_weight_lb = 5_000.0;
    std::fs::write(d.join("broken-heavy.json"), heavy.to_json()).unwrap();

    let summary = d.join("summary.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["batch", d.to_str().unwrap(), "-j", "2", "--summary"])
        .arg(&summary)
        .args(["--json", "-"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("100 files: 97 flew, 3 failed"), "{stderr}");
    for name in [
        "broken-zip.xlsx",
        "broken-invalid.json",
        "broken-heavy.json",
    ] {
        assert!(
            stderr
                .lines()
                .any(|l| l.starts_with("failed: ") && l.contains(name)),
            "{name} not reported: {stderr}"
        );
    }
    assert!(stderr.contains("never left the launcher"), "{stderr}");

    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 100);
    let failed: Vec<&serde_json::Value> = rows.iter().filter(|r| r["status"] == "failed").collect();
    assert_eq!(failed.len(), 3);
    assert!(failed
        .iter()
        .all(|r| !r["error"].as_str().unwrap().is_empty() && r["apogee_msl_ft"].is_null()));
    // Every good copy flies the same deck: one apogee, and the same as `run` gives.
    let nominal = fly_deck(
        &skyaero::read_deck(std::path::Path::new("samples/manual-single-stage.xlsx"))
            .unwrap()
            .deck,
    )
    .unwrap();
    for r in rows.iter().filter(|r| r["status"] == "ok") {
        assert_eq!(
            r["apogee_msl_ft"].as_f64().unwrap(),
            nominal.apogee.altitude_ft
        );
        assert!(r["max_mach"].as_f64().unwrap() > 0.5);
    }

    let mut csv = csv::Reader::from_path(&summary).unwrap();
    assert_eq!(&csv.headers().unwrap()[4], "apogee_msl_ft");
    let records: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 100);
    assert_eq!(records.iter().filter(|r| &r[1] == "failed").count(), 3);
}

#[test]
fn a_batch_where_everything_flies_exits_zero_and_writes_an_xlsx_summary() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("s.xlsx");
    let o = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args([
            "batch",
            "samples/manual-single-stage.xlsx",
            "samples/rockoon.xlsx",
            "--summary",
        ])
        .arg(&summary)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    use calamine::{open_workbook_auto, Reader};
    let mut wb = open_workbook_auto(&summary).unwrap();
    let range = wb.worksheet_range("Batch").unwrap();
    assert_eq!(range.height(), 3);
}

#[test]
fn a_bad_summary_extension_is_an_error_before_flying() {
    let o = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["batch", "samples", "--summary", "x.txt"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".xlsx or .csv"));
}
