//! One vocabulary: event names identical in the JSON, the sheets and `compare`;
//! totals that say which thrust they integrate; `inspect --json` values typed.

use calamine::{open_workbook, Data, Reader, Xlsx};
use skyaero::example::two_stage_dart;

use crate::support::skyaero;

#[test]
fn inspect_json_values_are_numbers_booleans_and_text_as_typed() {
    let o = skyaero(&["inspect", "samples/manual-single-stage.xlsx", "--json"]);
    assert!(o.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let deck = skyaero::read_deck("samples/manual-single-stage.xlsx".as_ref())
        .unwrap()
        .deck;
    let value = |key: &str| {
        doc["inputs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|i| i["key"] == key)
            .unwrap_or_else(|| panic!("no input {key}"))["value"]
            .clone()
    };
    assert_eq!(value("initial.altitude_ft"), deck.initial.altitude_ft);
    assert_eq!(
        value("stages[0].propellant_weight_lb"),
        deck.stages[0].propellant_weight_lb
    );
    assert_eq!(value("title"), deck.title.as_str());
    assert_eq!(value("stages[0].thrust_is_vacuum"), false);
    // DT_DC is FALSE in the workbook: the chute opens when its phase starts.
    assert_eq!(value("chutes.drogue.deploy_time_s"), false);
    assert_eq!(value("options.event_mode"), "precise");
    // No number hides in a string any more.
    for i in doc["inputs"].as_array().unwrap() {
        if let Some(s) = i["value"].as_str() {
            assert!(s.parse::<f64>().is_err(), "{}: {s:?}", i["key"]);
        }
    }
}

#[test]
fn event_names_are_the_same_in_json_sheets_and_compare() {
    let dir = tempfile::tempdir().unwrap();
    let deck_path = dir.path().join("dart.json");
    std::fs::write(&deck_path, two_stage_dart().to_json()).unwrap();
    let out = dir.path().join("dart.skyaero.xlsx");
    let json = dir.path().join("dart.summary.json");
    let o = skyaero(&[
        "run",
        deck_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let mut json_names: Vec<String> = summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["event"].as_str().unwrap().to_string())
        .collect();
    json_names.sort();
    // The Critical Events sheet's "Event" column.
    let mut xlsx: Xlsx<_> = open_workbook(&out).unwrap();
    let sheet = xlsx.worksheet_range("Critical Events").unwrap();
    let header = (0..sheet.height())
        .find(|&r| matches!(sheet.get((r, 0)), Some(Data::String(s)) if s == "Event"))
        .unwrap();
    let mut sheet_names: Vec<String> = (header + 1..sheet.height())
        .map_while(|r| match sheet.get((r, 0)) {
            Some(Data::String(s)) if !s.is_empty() => Some(s.clone()),
            _ => None,
        })
        .collect();
    sheet_names.sort();
    assert_eq!(sheet_names, json_names);
    // compare of our output with itself: the same names.
    let c = skyaero::compare::compare_workbook(&out, Some(&out), 1e-9).unwrap();
    let mut compared: Vec<String> = c.events.iter().map(|e| e.event.clone()).collect();
    compared.sort();
    for name in [
        "ignition_1",
        "burnout_1",
        "separation_1",
        "launcher_exit",
        "max_q",
    ] {
        assert!(
            json_names.iter().any(|n| n == name),
            "{name} in {json_names:?}"
        );
        assert!(compared.iter().any(|n| n == name), "{name} in {compared:?}");
    }
    assert!(
        compared.iter().all(|n| json_names.contains(n)),
        "{compared:?}"
    );
}

#[test]
fn impulse_totals_say_vacuum_or_sea_level() {
    // The Critical Events sheet integrates the vacuum thrust; `convert` the table as given.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.xlsx");
    let o = skyaero(&[
        "run",
        "samples/manual-single-stage.xlsx",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let mut xlsx: Xlsx<_> = open_workbook(&out).unwrap();
    let sheet = xlsx.worksheet_range("Critical Events").unwrap();
    let headers: Vec<String> = sheet
        .rows()
        .flat_map(|r| r.iter().map(|c| c.to_string()))
        .filter(|t| t.to_lowercase().contains("impulse"))
        .collect();
    assert_eq!(headers, ["Total vacuum impulse, lbf·s"]);
    let o = skyaero(&["convert", "thrust", "samples/motors/AeroTech_K1000T.eng"]);
    let report = String::from_utf8_lossy(&o.stderr).to_lowercase();
    // Totals only: a converter warning may mention impulse too (the prepended (0, 0) point).
    let lines: Vec<&str> = report
        .lines()
        .filter(|l| l.contains("total impulse"))
        .collect();
    assert!(!lines.is_empty(), "{report}");
    assert!(lines.iter().all(|l| l.contains("sea-level")), "{lines:?}");
    let o = skyaero(&[
        "convert",
        "thrust",
        "samples/motors/AeroTech_K1000T.eng",
        "--vacuum",
    ]);
    let report = String::from_utf8_lossy(&o.stderr).to_lowercase();
    assert!(report
        .lines()
        .filter(|l| l.contains("total impulse"))
        .all(|l| l.contains("vacuum")));
}
