//! Acknowledged warnings: the quick start prints no warning, only the one line of what the
//! manual sample acknowledges; the Input sheet's table is read by its words, and a code no
//! warning has is refused naming its cell.

use crate::support::reading::read_err;
use crate::support::{skyaero, text};
use skyaero::example::manual_single_stage;

#[test]
fn the_quick_start_prints_no_warning_only_the_acknowledgement_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.xlsx");
    let o = skyaero(&[
        "run",
        "samples/manual-single-stage.xlsx",
        "-o",
        out.to_str().unwrap(),
    ]);
    let said = text(&o);
    assert!(o.status.success(), "{said}");
    assert!(!said.contains("warning:"), "{said}");
    assert!(
        said.lines()
            .any(|l| l.contains("1 warning acknowledged in the deck: motor-mismatch")),
        "{said}"
    );
}

#[test]
fn an_unknown_code_in_the_acknowledgement_table_is_refused_naming_its_cell() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ack.xlsx");
    let deck = manual_single_stage();
    assert_eq!(deck.acknowledged_warnings.len(), 1);
    let mut wb = skyaero::files::input_workbook(&deck).unwrap();
    // The table's first row (B121, under its header row B120) holds the sample's code.
    wb.worksheet_from_name("Input")
        .unwrap()
        .write_string(120, 1, "no-such-code")
        .unwrap();
    wb.save(&path).unwrap();
    let err = read_err(&path);
    assert!(
        err.contains("Input!B121")
            && err.contains("no-such-code")
            && err.contains("motor-mismatch"),
        "{err}"
    );
}

#[test]
fn a_motor_warning_names_the_motor_file_by_its_catalogue_name() {
    let run = crate::support::fly_run(&manual_single_stage());
    let w = run
        .warnings()
        .iter()
        .find(|w| w.code == skyaero::WarningCode::MotorMismatch)
        .expect("the manual's W_p warning");
    // The user has the catalogue's name, not the repository's path to the file.
    assert!(
        w.message
            .contains("AeroTech_M1939W.eng in skyaero's motor catalogue")
            && !w.message.contains("samples/"),
        "{}",
        w.message
    );
}
