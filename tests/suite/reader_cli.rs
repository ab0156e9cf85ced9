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

/// The manual's input workbook with stage 1's W_p label (Input!Q7, its value R7) renamed past
/// recognition.
fn renamed_workbook() -> rust_xlsxwriter::Workbook {
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
    wb.worksheet_from_name("Input")
        .unwrap()
        .write_string(6, 16, "Grain, total")
        .unwrap();
    wb
}

/// `args` refused (exit 2, naming W_p) without the label map, and succeeding with it: the
/// successful run's output.
fn refused_then_mapped(args: &[&str], map: &Path) -> std::process::Output {
    let refused = skyaero(args);
    assert_eq!(
        refused.status.code(),
        Some(2),
        "{}",
        crate::support::text(&refused)
    );
    assert!(crate::support::text(&refused).contains("W_p"));
    let mut mapped_args = args.to_vec();
    mapped_args.extend(["--labels", map.to_str().unwrap()]);
    let mapped = skyaero(&mapped_args);
    assert_eq!(
        mapped.status.code(),
        Some(0),
        "{}",
        crate::support::text(&mapped)
    );
    mapped
}

/// The manual's workbook with W_p's label renamed past recognition, and a map placing W_p.
fn renamed_propellant_weight(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let custom = dir.join("custom.xlsx");
    renamed_workbook().save(&custom).unwrap();
    let map = dir.join("map.toml");
    std::fs::write(&map, "\"stages[0].propellant_weight_lb\" = \"Input!R7\"\n").unwrap();
    (custom, map)
}

#[test]
fn batch_applies_a_label_map_to_every_workbook() {
    let dir = tempfile::tempdir().unwrap();
    let (custom, map) = renamed_propellant_weight(dir.path());
    let c = custom.to_str().unwrap();
    let refused = skyaero(&["batch", c, "--json", "-"]);
    assert_eq!(
        refused.status.code(),
        Some(1),
        "{}",
        crate::support::text(&refused)
    );
    let mapped = skyaero(&["batch", c, "--labels", map.to_str().unwrap(), "--json", "-"]);
    assert_eq!(
        mapped.status.code(),
        Some(0),
        "{}",
        crate::support::text(&mapped)
    );
    let rows: serde_json::Value = serde_json::from_slice(&mapped.stdout).unwrap();
    // The same rocket as the unchanged workbook: the map put W_p back.
    let original = dir.path().join("original.xlsx");
    skyaero::files::input_workbook(&manual_single_stage())
        .unwrap()
        .save(&original)
        .unwrap();
    let plain = skyaero(&["batch", original.to_str().unwrap(), "--json", "-"]);
    let reference: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    let apogee = |v: &serde_json::Value| v[0]["apogee_agl_ft"].as_f64();
    assert!(apogee(&rows).is_some(), "{rows}");
    assert_eq!(apogee(&rows), apogee(&reference));
    let missing = skyaero(&["batch", c, "--labels", "no-such-map.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(crate::support::text(&missing).contains("no-such-map.toml"));
}

#[test]
fn dispersion_applies_a_label_map() {
    let dir = tempfile::tempdir().unwrap();
    let (custom, map) = renamed_propellant_weight(dir.path());
    let uncertainties = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/samples/manual-uncertainties.toml"
    );
    let out = dir.path().join("study.xlsx");
    let args = |labels: bool| {
        let mut a = vec![
            "dispersion",
            custom.to_str().unwrap(),
            "--runs",
            "4",
            "--uncertainties",
            uncertainties,
            "-o",
            out.to_str().unwrap(),
            "--json",
            "-",
        ];
        if labels {
            a.extend(["--labels", map.to_str().unwrap()]);
        }
        a
    };
    let refused = skyaero(&args(false));
    assert_eq!(
        refused.status.code(),
        Some(2),
        "{}",
        crate::support::text(&refused)
    );
    assert!(crate::support::text(&refused).contains("W_p"));
    let mapped = skyaero(&args(true));
    assert_eq!(
        mapped.status.code(),
        Some(0),
        "{}",
        crate::support::text(&mapped)
    );
    let report: serde_json::Value = serde_json::from_slice(&mapped.stdout).unwrap();
    assert!(report.is_object(), "{report}");
    assert!(out.exists());
}

#[test]
fn angles_applies_a_label_map() {
    let dir = tempfile::tempdir().unwrap();
    let (custom, map) = renamed_propellant_weight(dir.path());
    let c = custom.to_str().unwrap();
    let mapped = refused_then_mapped(&["angles", c, "--downrange", "2000", "--json", "-"], &map);
    let report: serde_json::Value = serde_json::from_slice(&mapped.stdout).unwrap();
    assert!(report.is_object(), "{report}");
}

#[test]
fn validate_applies_a_label_map_to_every_case() {
    use skyaero::validation::{add_case_sheet, Case, CaseKind};
    let dir = tempfile::tempdir().unwrap();
    let (_, map) = renamed_propellant_weight(dir.path());
    // The customised workbook as a validation case: its input sheet and a Validation sheet.
    let cases = dir.path().join("cases");
    std::fs::create_dir(&cases).unwrap();
    let mut wb = renamed_workbook();
    let case = Case {
        name: "Renamed".into(),
        kind: CaseKind::Published,
        source: "the manual's rocket".into(),
        measured_apogee_agl_m: None,
        rocketpy_apogee_agl_m: None,
        reference_apogee_agl_m: Some(1000.0),
        reference: "a made-up reference".into(),
        notes: vec![],
        log: vec![],
    };
    add_case_sheet(&mut wb, &case).unwrap();
    wb.save(cases.join("renamed.xlsx")).unwrap();
    let mapped = refused_then_mapped(&["validate", cases.to_str().unwrap()], &map);
    assert!(String::from_utf8_lossy(&mapped.stdout).contains("Renamed"));
}
