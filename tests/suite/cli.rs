//! The `skyaero` binary end to end: what a user types, what they get, and what happens when the
//! input is wrong.

use crate::support::{skyaero, text};

use calamine::{open_workbook_auto, Data, Reader};
use std::path::{Path, PathBuf};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn run_the_manual_sample_writes_every_sheet_json_and_csv() {
    let dir = tmp();
    let out = dir.path().join("out.xlsx");
    let json = dir.path().join("s.json");
    let csv = dir.path().join("csv");
    let o = skyaero(&[
        "run",
        "samples/manual-single-stage.xlsx",
        "-o",
        path_str(&out),
        "--json",
        path_str(&json),
        "--csv",
        path_str(&csv),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let mut wb = open_workbook_auto(&out).unwrap();
    let names = wb.sheet_names();
    // No launcher angles sheet: the run flew no angles procedure.
    assert!(!names.iter().any(|n| n == "launcher angles"), "{names:?}");
    for s in [
        "Input",
        "Solution",
        "Critical Events",
        "Phases",
        "Chart Data",
        "Charts",
    ] {
        assert!(
            names.iter().any(|n| n == s),
            "missing sheet {s} in {names:?}"
        );
    }
    let chart_data = wb.worksheet_range("Chart Data").unwrap();
    assert!(chart_data.height() > 100);
    assert!(matches!(chart_data.get((1, 0)), Some(Data::Float(_))));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(summary["apogee"]["altitude_ft"].as_f64().unwrap() > 10_000.0);
    assert!(csv.join("solution.csv").exists() && csv.join("events.csv").exists());
}

#[test]
fn the_output_input_sheet_runs_again_to_the_same_events() {
    let dir = tmp();
    let first = dir.path().join("first.xlsx");
    let second = dir.path().join("second.xlsx");
    let (j1, j2) = (dir.path().join("1.json"), dir.path().join("2.json"));
    let o = skyaero(&[
        "run",
        "samples/manual-single-stage.xlsx",
        "-o",
        path_str(&first),
        "--json",
        path_str(&j1),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let o = skyaero(&[
        "run",
        path_str(&first),
        "-o",
        path_str(&second),
        "--json",
        path_str(&j2),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&j1).unwrap()).unwrap();
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&j2).unwrap()).unwrap();
    assert_eq!(a["events"], b["events"]);
}

#[test]
fn json_to_stdout_and_the_default_output_beside_the_input() {
    let dir = tmp();
    let input = dir.path().join("rocket.json");
    let deck = skyaero::example::manual_single_stage();
    std::fs::write(&input, deck.to_json()).unwrap();
    let o = skyaero(&["run", path_str(&input), "--json", "-"]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is pure JSON");
    assert!(v["impact"]["time_s"].is_number());
    assert!(dir.path().join("rocket.skyaero.xlsx").exists());
}

#[test]
fn never_writes_over_the_input() {
    let dir = tmp();
    let input = dir.path().join("in.xlsx");
    std::fs::copy("samples/manual-single-stage.xlsx", &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let o = skyaero(&["run", path_str(&input), "-o", path_str(&input)]);
    assert!(!o.status.success());
    assert!(text(&o).contains("input"), "{}", text(&o));
    assert_eq!(std::fs::read(&input).unwrap(), before);
    let leftovers: Vec<PathBuf> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

#[test]
fn bad_inputs_fail_clearly_without_panicking() {
    let dir = tmp();
    let o = skyaero(&["run", "no/such/file.xlsx"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("file.xlsx"), "{}", text(&o));
    let junk = dir.path().join("junk.xlsx");
    std::fs::write(&junk, b"PK\x03\x04 this is not a workbook").unwrap();
    let o = skyaero(&["run", path_str(&junk)]);
    assert!(!o.status.success());
    assert!(!text(&o).contains("panicked"), "{}", text(&o));
    let bad = dir.path().join("bad.json");
    let mut deck = skyaero::example::manual_single_stage();
    deck.initial.quadrant_elevation_deg = 120.0;
    std::fs::write(&bad, deck.to_json()).unwrap();
    let o = skyaero(&["run", path_str(&bad)]);
    assert!(!o.status.success());
    assert!(text(&o).contains("quadrant_elevation_deg"), "{}", text(&o));
}

#[test]
fn inspect_lists_inputs_with_cells_and_prints_a_runnable_deck() {
    let o = skyaero(&["inspect", "samples/manual-single-stage.xlsx"]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("Input!") && t.contains("Geodetic Latitude"),
        "{t}"
    );
    assert!(t.contains("simulation_launcher_length_ft"), "{t}");
    let o = skyaero(&["inspect", "samples/manual-single-stage.xlsx", "--deck"]);
    assert!(o.status.success());
    // The deck with its provenance beside it: every input's cell and the carried white cells.
    let mut file: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let origins = file.as_object_mut().unwrap().remove("origins").unwrap();
    let cached = file.as_object_mut().unwrap().remove("cached").unwrap();
    assert!(origins["initial.quadrant_elevation_deg"]
        .as_str()
        .unwrap()
        .starts_with("Input!"));
    assert!(cached["simulation_launcher_length_ft"].is_number());
    let deck: skyaero::Deck = serde_json::from_value(file).unwrap();
    let mut expected = skyaero::example::manual_single_stage();
    expected.initial.workbook_launcher_length_ft = deck.initial.workbook_launcher_length_ft;
    assert_eq!(deck, expected);
}

#[test]
fn convert_thrust_prints_the_table_and_fills_a_stage() {
    let o = skyaero(&["convert", "thrust", "samples/motors/AeroTech_M1939W.eng"]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with("time_s,thrust_lbf"), "{out}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("total impulse"));
    let dir = tmp();
    let wb = dir.path().join("k1000.xlsx");
    let o = skyaero(&[
        "convert",
        "thrust",
        "samples/motors/AeroTech_K1000T.eng",
        "--into",
        "samples/manual-single-stage.xlsx",
        "--stage",
        "1",
        "-o",
        path_str(&wb),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let read = skyaero::read_deck(&wb).unwrap();
    let k = skyaero::convert::read_thrust_file(
        Path::new("samples/motors/AeroTech_K1000T.eng"),
        &skyaero::convert::ThrustUnits::default(),
    )
    .unwrap();
    assert_eq!(read.deck.stages[0].thrust, k[0].points);
    // The motor name and the powered phase follow the new motor (its burn ends at its last
    // point, 2.5 s), and the acknowledgement of the old motor's W_p is dropped, saying so;
    // everything else is preserved.
    assert!(
        text(&o).contains("dropped the acknowledgement of motor-mismatch"),
        "{}",
        text(&o)
    );
    let mut expected = skyaero::example::manual_single_stage();
    assert!(!expected.acknowledged_warnings.is_empty());
    expected.acknowledged_warnings.clear();
    expected.stages[0].thrust = k[0].points.clone();
    expected.stages[0].motor_name = k[0].motor_name.clone();
    expected.phases[3].duration_s = k[0].points.last().unwrap().time_s;
    let mut got = read.deck.clone();
    got.initial.workbook_launcher_length_ft = None;
    assert_eq!(got, expected);
}

#[test]
fn convert_reports_malformed_files_with_file_and_line() {
    let dir = tmp();
    let bad = dir.path().join("bad.eng");
    std::fs::write(&bad, "; c\nX 98 732 0 5.6 8.9 AT\n0.1 100\n0.05 200\n").unwrap();
    let o = skyaero(&["convert", "thrust", path_str(&bad)]);
    assert!(!o.status.success());
    assert!(text(&o).contains("bad.eng:4"), "{}", text(&o));
}

#[test]
fn help_shows_examples() {
    for sub in ["run", "inspect", "template", "compare"] {
        let o = skyaero(&[sub, "--help"]);
        assert!(o.status.success());
        assert!(text(&o).contains("Example"), "{sub}: {}", text(&o));
    }
    let o = skyaero(&["convert", "thrust", "--help"]);
    assert!(text(&o).contains("Example"));
}

#[test]
fn tables_inside_old_workbooks_convert_with_from() {
    let dir = tmp();
    let old = dir.path().join("old.xlsx");
    let mut wb = rust_xlsxwriter::Workbook::new();
    let ws = wb.add_worksheet().set_name("Motor Data").unwrap();
    ws.write_string(0, 0, "a title the range leaves out")
        .unwrap();
    ws.write_string(2, 1, "Time (s)").unwrap();
    ws.write_string(2, 2, "Thrust (lbf)").unwrap();
    for (i, (t, f)) in [(0.0, 0.0), (0.1, 100.0), (1.0, 100.0), (1.2, 0.0)]
        .iter()
        .enumerate()
    {
        ws.write_number(3 + i as u32, 1, *t).unwrap();
        ws.write_number(3 + i as u32, 2, *f).unwrap();
    }
    let ws = wb.add_worksheet().set_name("DRAG").unwrap();
    ws.write_string(0, 0, "Mach").unwrap();
    ws.write_string(0, 1, "Cd").unwrap();
    for (i, (m, cd)) in [(0.1, 0.5), (0.9, 0.55), (1.2, 0.7)].iter().enumerate() {
        ws.write_number(1 + i as u32, 0, *m).unwrap();
        ws.write_number(1 + i as u32, 1, *cd).unwrap();
    }
    wb.save(&old).unwrap();
    let o = skyaero(&[
        "convert",
        "thrust",
        path_str(&old),
        "--from",
        "'Motor Data'!B3:C20",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 5, "{out}");
    assert!(rows[2].starts_with("0.1,100"), "{out}");
    // Total impulse 0.5·0.1·100 + 0.9·100 + 0.5·0.2·100 = 105 lbf·s.
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("105.000"),
        "{}",
        text(&o)
    );
    let o = skyaero(&["convert", "drag", path_str(&old), "--from", "drag"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("0.9,0.55,0"),
        "{}",
        text(&o)
    );
    let o = skyaero(&["convert", "drag", path_str(&old), "--from", "Nope!A1:B2"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("no sheet 'Nope'"), "{}", text(&o));
}

#[test]
fn convert_drag_into_a_stage_round_trips() {
    let dir = tmp();
    let out = dir.path().join("new-drag.xlsx");
    let o = skyaero(&[
        "convert",
        "drag",
        "samples/drag/calisto_powerOnDragCurve.csv",
        "--into",
        "samples/manual-single-stage.xlsx",
        "--stage",
        "1",
        "-o",
        path_str(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let read = skyaero::read_deck(&out).unwrap();
    let curve = skyaero::convert::read_drag_file(
        Path::new("samples/drag/calisto_powerOnDragCurve.csv"),
        &skyaero::convert::DragOptions::default(),
    )
    .unwrap();
    assert_eq!(read.deck.stages[0].drag, curve.points);
    let o = skyaero(&[
        "run",
        path_str(&out),
        "-o",
        path_str(&dir.path().join("flown.xlsx")),
    ]);
    assert!(o.status.success(), "{}", text(&o));
}
