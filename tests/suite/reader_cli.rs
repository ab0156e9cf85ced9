//! The reader at the command line: its warnings reach every machine-readable output (`run
//! --json` carries them in its summary's `warnings`, as `inspect --json` does); a workbook with a
//! table cut by a blank row fails the command (exit 2) instead of flying a shortened table; a
//! label map from `inspect --labels-template` flies a workbook whose labels were changed.

use crate::support::skyaero;
use skyaero::example::manual_single_stage;
use std::path::Path;

/// The manual's rocket with one stage 2 input filled in and nothing else of stage 2: a block the
/// reader ignores, with a warning.
fn stray_stage_two(path: &Path) {
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
    // Stage 2's block starts at AA5; its W_p value cell is AB7.
    wb.worksheet_from_name("Input")
        .unwrap()
        .write_number(6, 27, 5.0)
        .unwrap();
    wb.save(path).unwrap();
}

#[test]
fn run_json_and_inspect_json_carry_the_readers_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("stray.xlsx");
    stray_stage_two(&input);
    let read = skyaero::read_deck(&input).unwrap();
    let warning = read
        .provenance
        .warnings
        .iter()
        .find(|w| w.message.contains("stage 2 is incomplete"))
        .unwrap_or_else(|| panic!("no stage 2 warning in {:?}", read.provenance.warnings))
        .message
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
        warnings.iter().any(|w| w["message"] == warning.as_str()),
        "{summary}"
    );
    let inspect = skyaero(&["inspect", input.to_str().unwrap(), "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&inspect.stdout).unwrap();
    assert!(
        doc["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["message"] == warning.as_str()),
        "{doc}"
    );
}

#[test]
fn a_thrust_table_cut_by_a_blank_row_fails_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("gap.xlsx");
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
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

#[test]
fn a_label_map_from_the_template_flies_a_workbook_with_changed_labels() {
    let dir = tempfile::tempdir().unwrap();
    let original = dir.path().join("original.xlsx");
    skyaero::files::input_workbook(&manual_single_stage())
        .unwrap()
        .save(&original)
        .unwrap();
    let template = skyaero(&["inspect", original.to_str().unwrap(), "--labels-template"]);
    assert_eq!(template.status.code(), Some(0));
    let map_text = String::from_utf8(template.stdout).unwrap();
    assert!(
        map_text.contains("\"stages[0].propellant_weight_lb\" = \"Input!R7\""),
        "{map_text}"
    );
    let map = dir.path().join("map.toml");
    std::fs::write(&map, &map_text).unwrap();
    // The same workbook with W_p's label renamed past recognition.
    let custom = dir.path().join("custom.xlsx");
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
    wb.worksheet_from_name("Input")
        .unwrap()
        .write_string(6, 16, "Grain, total")
        .unwrap();
    wb.save(&custom).unwrap();
    let out = dir.path().join("out.xlsx");
    let (c, o) = (custom.to_str().unwrap(), out.to_str().unwrap());
    let refused = skyaero(&["run", c, "-o", o]);
    assert_eq!(refused.status.code(), Some(2));
    let mapped = skyaero(&[
        "run",
        c,
        "-o",
        o,
        "--labels",
        map.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert_eq!(
        mapped.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&mapped.stderr)
    );
    let flown: serde_json::Value = serde_json::from_slice(&mapped.stdout).unwrap();
    let out2 = dir.path().join("out2.xlsx");
    let plain = skyaero(&[
        "run",
        original.to_str().unwrap(),
        "-o",
        out2.to_str().unwrap(),
        "--json",
        "-",
    ]);
    let reference: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert_eq!(flown["apogee"], reference["apogee"]);
    assert_eq!(flown["impact"], reference["impact"]);
}
