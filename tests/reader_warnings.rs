//! The reader's warnings reach every machine-readable output: `run --json` carries them in its
//! summary's `warnings`, as `inspect --json` does; and a workbook with a table cut by a blank row
//! fails the command (exit 2) instead of flying a shortened table.

use skyaero::example::manual_single_stage;
use std::path::Path;
use std::process::Command;

/// The manual's rocket with one stage 2 input filled in and nothing else of stage 2: a block the
/// reader ignores, with a warning.
fn stray_stage_two(path: &Path) {
    let mut wb = skyaero::input_workbook(&manual_single_stage()).unwrap();
    // Stage 2's block starts at AA5; its W_p value cell is AB7.
    wb.worksheet_from_name("Input")
        .unwrap()
        .write_number(6, 27, 5.0)
        .unwrap();
    wb.save(path).unwrap();
}

fn skyaero(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn run_json_and_inspect_json_carry_the_readers_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("stray.xlsx");
    stray_stage_two(&input);
    let read = skyaero::read_deck(&input).unwrap();
    let warning = read
        .warnings
        .iter()
        .find(|w| w.contains("stage 2 is incomplete"))
        .unwrap_or_else(|| panic!("no stage 2 warning in {:?}", read.warnings))
        .clone();
    let out = dir.path().join("out.xlsx");
    let run = skyaero(&[
        "run",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w == &serde_json::Value::from(warning.clone())),
        "{summary}"
    );
    let inspect = skyaero(&["inspect", input.to_str().unwrap(), "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&inspect.stdout).unwrap();
    assert!(
        doc["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w == &serde_json::Value::from(warning.clone())),
        "{doc}"
    );
}

#[test]
fn a_thrust_table_cut_by_a_blank_row_fails_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("gap.xlsx");
    let mut wb = skyaero::input_workbook(&manual_single_stage()).unwrap();
    // Stage 1's thrust table: header row 21, time in column Q, thrust in column S; row 24
    // emptied, as a row inserted across the sheet leaves it.
    let ws = wb.worksheet_from_name("Input").unwrap();
    ws.clear_cell(23, 16);
    ws.clear_cell(23, 18);
    wb.save(&input).unwrap();
    let out = dir.path().join("out.xlsx");
    let run = skyaero(&["run", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("a blank row 24 with data after it in rows 25-"),
        "{stderr}"
    );
    assert!(!out.exists());
}
