//! The reader against the layout: the template and the reader share one layout, so a deck
//! written to an Input sheet reads back exactly (model §12); the reader finds inputs by their
//! labels wherever they are and however they are typed; missing and mistyped inputs are
//! reported with sheet, cell and label. These rewrite the Input sheet cell by cell where the
//! layout puts things, so they live inside the crate; the integration suite's `workbook_input` has the rest.

use super::{read_deck_file, ReadError};
use crate::deck::example::{manual_single_stage, phase_table};
use crate::deck::{
    AtmosphereModel, Deck, DeployTrigger, DragPoint, EventMode, Stage, ThrustPoint, TimeSteps,
    WindComponent, WindPoint,
};
use crate::layout::{layout, CellRef};
use crate::workbook::template::add_input_sheets;
use calamine::{open_workbook_auto, Data, Reader};
use reading::{bare, read_err, read_ok, repo};
use rust_xlsxwriter::Workbook;
use std::path::{Path, PathBuf};

/// Every deck field away from its default: two stages, wind, deployment times and triggers,
/// engine options, a given simulation launcher length.
pub(super) fn two_stage_deck() -> Deck {
    let mut d = manual_single_stage();
    d.title = "Two stages, wind, dual deploy – «test» ✓".into();
    d.site.launch_temperature_f = 85.25;
    d.site.latitude_deg = 38.4;
    d.initial.altitude_ft = 4320.0;
    d.initial.range_ft = 1.5;
    d.initial.vx_fps = 0.25;
    d.initial.vz_fps = -0.125;
    d.initial.quadrant_elevation_deg = 84.0;
    d.initial.physical_launcher_length_ft = 18.0;
    d.initial.yaw_wavelength_ft = 420.0;
    d.initial.impact_altitude_ft = 4300.5;
    d.initial.azimuth_deg = 37.5;
    d.initial.simulation_launcher_length_ft = Some(30.125);
    d.phases = phase_table(&[
        (3, 0.0),
        (4, 6.95),
        (5, 1.5),
        (7, 3.2),
        (8, 40.0),
        (12, 120.0),
        (13, 9999.0),
    ]);
    d.steps = TimeSteps {
        general_s: 0.02,
        drogue_s: 0.0025,
        main_s: 0.005,
    };
    d.chutes.main.deploy_time_s = Some(150.0);
    d.chutes.main.cd = 0.91;
    d.chutes.pre_ignition.deploy_time_s = Some(0.5);
    d.chutes.drogue.diameter_ft = 2.5;
    d.chutes.inflation_time_constant_s = 1.5;
    d.chutes.drogue_trigger = DeployTrigger::Apogee;
    d.chutes.main_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: 1000.0,
    };
    d.chutes.drogue_trigger_delay_s = Some(1.25);
    d.chutes.main_trigger_delay_s = Some(0.0);
    d.site.longitude_deg = Some(-106.475);
    d.options.chute_opening_limit_psf = 150.0;
    let thrust = [(0.0, 0.0), (0.1, 300.0), (2.9, 280.5), (3.2, 0.0)]
        .map(|(time_s, thrust_lbf)| ThrustPoint { time_s, thrust_lbf });
    let drag = [
        (0.0, 0.5, 0.1),
        (0.9, 0.55, 0.12),
        (1.2, 0.7, 0.2),
        (3.0, 0.45, 0.18),
    ]
    .map(|(mach, cd_power_on, cp_base)| DragPoint {
        mach,
        cd_power_on,
        cp_base,
    });
    d.stages.push(Stage {
        propellant_weight_lb: 3.5,
        structure_weight_lb: 8.0,
        payload_weight_lb: 4.0,
        motor_name: "Cesaroni M1670".into(),
        thrust_is_vacuum: true,
        nozzle_exit_area_ft2: 0.01,
        thrust: thrust.to_vec(),
        drag: drag.to_vec(),
        reference_area_ft2: 0.05,
    });
    d.wind.component = WindComponent::InPlane;
    d.wind.profile = [
        (0.0, 1.0, -2.0),
        (50.0, 2.5, -3.0),
        (500.0, 6.0, -1.0),
        (5000.0, 20.0, 4.0),
    ]
    .map(|(altitude_agl_ft, north_fps, east_fps)| WindPoint {
        altitude_agl_ft,
        north_fps,
        east_fps,
    })
    .to_vec();
    d.options.atmosphere = AtmosphereModel::TwoLayer;
    d.options.event_mode = EventMode::VbaCompatible;
    d.options.print_interval_s = 0.05;
    d.options.max_time_s = 5000.0;
    d.options.chute_fine_step_time_constants = 0.5;
    d.validate().expect("the test deck is valid");
    d
}

/// A workbook with a deck's Input sheets, saved to `path`.
pub(super) fn save_deck(deck: &Deck, path: &Path) {
    let mut wb = Workbook::new();
    add_input_sheets(
        &mut wb,
        &crate::sim::Prepared::unvalidated(deck.clone(), Default::default()),
    )
    .unwrap();
    wb.save(path).unwrap();
}

/// A sheet as (row, column, value) cells, to rewrite in another shape.
pub(super) struct Sheet {
    pub(super) name: String,
    pub(super) cells: Vec<(u32, u16, Data)>,
}

/// The sheets of a workbook file.
pub(super) fn load_sheets(path: &Path) -> Vec<Sheet> {
    let mut wb = open_workbook_auto(path).unwrap();
    let names = wb.sheet_names();
    names
        .into_iter()
        .map(|name| {
            let range = wb.worksheet_range(&name).unwrap();
            let (r0, c0) = range.start().unwrap_or((0, 0));
            let cells = range
                .used_cells()
                .map(|(r, c, d)| (r as u32 + r0, (c as u32 + c0) as u16, d.clone()))
                .collect();
            Sheet { name, cells }
        })
        .collect()
}

/// Write sheets as plain values (numbers, text, booleans).
fn save_sheets(sheets: &[Sheet], path: &Path) {
    let mut wb = Workbook::new();
    for s in sheets {
        let ws = wb.add_worksheet();
        ws.set_name(&s.name).unwrap();
        for (r, c, d) in &s.cells {
            match d {
                Data::Float(v) => ws.write_number(*r, *c, *v).map(|_| ()),
                Data::Int(v) => ws.write_number(*r, *c, *v as f64).map(|_| ()),
                Data::Bool(b) => ws.write_boolean(*r, *c, *b).map(|_| ()),
                Data::String(t) => ws.write_string(*r, *c, t).map(|_| ()),
                _ => Ok(()),
            }
            .unwrap();
        }
    }
    wb.save(path).unwrap();
}

/// The deck's Input sheets as cells, transformed, into a new workbook at `path`.
fn rewrite(deck: &Deck, dir: &Path, name: &str, edit: impl Fn(&mut Vec<Sheet>)) -> PathBuf {
    let original = dir.join(format!("{name}-original.xlsx"));
    save_deck(deck, &original);
    let mut sheets = load_sheets(&original);
    edit(&mut sheets);
    let path = dir.join(format!("{name}.xlsx"));
    save_sheets(&sheets, &path);
    path
}

/// The Input sheet among the sheets.
fn input(sheets: &mut [Sheet]) -> &mut Sheet {
    sheets.iter_mut().find(|s| s.name == "Input").unwrap()
}

/// The value cell of a global layout row.
fn value_cell(key: &str) -> CellRef {
    layout().row(key).unwrap().value_at()
}

fn set(sheet: &mut Sheet, at: CellRef, d: Data) {
    sheet.cells.retain(|(r, c, _)| (*r, *c) != (at.row, at.col));
    sheet.cells.push((at.row, at.col, d));
}

fn remove(sheet: &mut Sheet, at: CellRef) {
    sheet.cells.retain(|(r, c, _)| (*r, *c) != (at.row, at.col));
}

#[test]
fn every_field_round_trips_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_stage_deck();
    let path = dir.path().join("two-stage.xlsx");
    save_deck(&deck, &path);
    let r = read_ok(&path);
    assert_eq!(bare(r.deck), deck);
    assert!(
        r.provenance.warnings.is_empty(),
        "{:?}",
        r.provenance.warnings
    );
}

#[test]
fn tables_moved_blank_rows_notes_and_an_upper_case_sheet_name() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_stage_deck();
    let path = rewrite(&deck, dir.path(), "moved", |sheets| {
        let s = input(sheets);
        for (r, c, _) in &mut s.cells {
            match *c {
                // The stage blocks move down 10 rows and right 3 columns.
                16.. => {
                    *r += 10;
                    *c += 3;
                }
                // The wind block moves down 3 and right 2.
                7..=15 => {
                    *r += 3;
                    *c += 2;
                }
                // Blank rows between the blocks of the first band.
                _ => *r += u32::from(*r >= 27) * 2 + u32::from(*r >= 61) * 3,
            }
        }
        s.name = "INPUT".into();
        s.cells
            .push((28, 1, Data::String("Note: site survey of 3 May".into())));
        s.cells.push((
            31,
            6,
            Data::String("checked against the flight card".into()),
        ));
        s.cells.push((0, 60, Data::String("revision 7".into())));
        sheets.insert(
            0,
            Sheet {
                name: "Notes".into(),
                cells: vec![(
                    0,
                    0,
                    Data::String("Initial Altitude (MSL) is the pad".into()),
                )],
            },
        );
    });
    let r = read_ok(&path);
    assert_eq!(bare(r.deck.clone()), deck);
    assert_eq!(
        r.provenance.origins["initial.altitude_ft"],
        "INPUT!C32 (Initial Altitude (MSL))"
    );
    assert!(r.provenance.origins["stages[1].reference_area_ft2"].starts_with("INPUT!AE28 "));
}

#[test]
fn numbers_and_booleans_typed_as_text() {
    let dir = tempfile::tempdir().unwrap();
    for (component, selector) in [
        (WindComponent::InPlane, "true"),
        (WindComponent::CrossPlane, " FALSE "),
        (WindComponent::None, "None"),
    ] {
        let mut deck = two_stage_deck();
        deck.wind.component = component;
        let path = rewrite(&deck, dir.path(), "text", |sheets| {
            let s = input(sheets);
            for (r, _, d) in &mut s.cells {
                *d = match &*d {
                    Data::Float(v) => Data::String(format!(" {v} ")),
                    Data::Bool(true) => Data::String("true".into()),
                    Data::Bool(false) if *r % 2 == 0 => Data::String("FALSE".into()),
                    Data::Bool(false) => Data::String("False".into()),
                    other => other.clone(),
                };
            }
            set(
                s,
                value_cell("wind.component"),
                Data::String(selector.into()),
            );
            s.name = "input".into();
        });
        let r = read_ok(&path);
        assert_eq!(bare(r.deck.clone()), deck, "selector {selector:?}");
        // The white cells stored as text are cross-checked as numbers.
        assert_eq!(r.provenance.cached.len(), 12);
    }
}

#[test]
fn a_sheet_not_named_input_is_found_by_its_labels() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_single_stage();
    let path = rewrite(&deck, dir.path(), "renamed", |sheets| {
        input(sheets).name = "SKYAERO 7.6.1".into();
        sheets.insert(
            0,
            Sheet {
                name: "Solution".into(),
                cells: vec![
                    (0, 0, Data::String("TALO, s".into())),
                    (1, 0, Data::Float(0.0)),
                ],
            },
        );
    });
    let r = read_ok(&path);
    assert_eq!(bare(r.deck.clone()), deck);
    assert!(r.provenance.origins["site.latitude_deg"].starts_with("SKYAERO 7.6.1!C39"));
}

#[test]
fn old_workbooks_without_the_extension_rows_take_the_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_stage_deck();
    let extensions: Vec<CellRef> = layout()
        .rows
        .iter()
        .filter(|r| r.extension)
        .map(|r| r.at)
        .collect();
    let path = rewrite(&deck, dir.path(), "vba", |sheets| {
        let s = input(sheets);
        s.cells.retain(|(r, c, _)| {
            !extensions
                .iter()
                .any(|at| *r == at.row && (at.col..at.col + 4).contains(c))
        });
    });
    let r = read_ok(&path);
    let mut expected = deck.clone();
    expected.title = "vba".into(); // the file name
    expected.options = Default::default();
    expected.chutes.drogue_trigger = DeployTrigger::Schedule;
    expected.chutes.main_trigger = DeployTrigger::Schedule;
    expected.chutes.drogue_trigger_delay_s = None;
    expected.chutes.main_trigger_delay_s = None;
    expected.initial.simulation_launcher_length_ft = None;
    assert_eq!(bare(r.deck), expected);
}

#[test]
fn blocks_without_value_headers_read_the_first_cell_right_of_the_label() {
    // Hand-made layouts: no "Parameters | Value" header rows, a value one column further right
    // (as in the manual's Figure 2 "Param | | Value"), a blank deployment time followed by its
    // units (read as not given, not as the text "s").
    let dir = tempfile::tempdir().unwrap();
    let mut deck = two_stage_deck();
    let headers: Vec<String> = ["Parameters", "Parameter", "Param"]
        .map(String::from)
        .to_vec();
    let temperature = layout().row("site.launch_temperature_f").unwrap().at;
    let main_deploy = value_cell("chutes.main.deploy_time_s");
    let path = rewrite(&deck, dir.path(), "headerless", |sheets| {
        let s = input(sheets);
        s.cells
            .retain(|(_, _, d)| !matches!(d, Data::String(t) if headers.contains(t)));
        for (r, c, _) in &mut s.cells {
            if *r == temperature.row && *c > temperature.col && *c < temperature.col + 4 {
                *c += 1;
            }
        }
        remove(s, main_deploy);
    });
    deck.chutes.main.deploy_time_s = None;
    let r = read_ok(&path);
    assert_eq!(bare(r.deck.clone()), deck);
    assert_eq!(
        r.provenance.origins["site.launch_temperature_f"],
        "Input!D21 (Launch Site Temperature, deg F (at 6ft AGL))"
    );
}

#[test]
fn a_cached_simulation_launcher_length_is_carried() {
    let dir = tempfile::tempdir().unwrap();
    let at = value_cell("cached.simulation_launcher_length_ft");
    let path = rewrite(&manual_single_stage(), dir.path(), "cached", |sheets| {
        set(input(sheets), at, Data::Float(23.5362));
    });
    let r = read_ok(&path);
    assert_eq!(
        r.provenance.cached["simulation_launcher_length_ft"],
        23.5362
    );
    assert_eq!(
        r.provenance.origins["cached.simulation_launcher_length_ft"],
        "Input!C43 (Simulation Launcher Length)"
    );
}

#[test]
fn missing_and_mistyped_inputs_name_sheet_cell_and_label() {
    let dir = tempfile::tempdir().unwrap();
    let latitude = layout().row("site.latitude_deg").unwrap().at;
    let qe = value_cell("initial.quadrant_elevation_deg");
    let phases = layout().phases.at;
    let flag = CellRef::new(phases.row + 3, phases.col + 1); // phase 3, TRUE/FALSE
    let stage1 = layout().stages.origins[0];
    let drag = stage1.offset(layout().stages.table("drag").unwrap().at);
    let path = rewrite(&manual_single_stage(), dir.path(), "broken", |sheets| {
        let s = input(sheets);
        remove(s, latitude);
        set(s, qe, Data::String("abc".into()));
        set(s, flag, Data::String("maybe".into()));
        s.cells
            .retain(|(r, c, _)| !(*r >= drag.row && (drag.col..drag.col + 4).contains(c)));
    });
    let e = read_err(&path);
    // All four problems at once, each saying where and what.
    assert!(e.contains("4 input problems"), "{e}");
    assert!(
        e.contains("Input: label \"Geodetic Latitude\" (or \"Latitude\""),
        "{e}"
    );
    assert!(e.contains("expected a number (deg)"), "{e}");
    assert!(
        e.contains(
            "Input!C34 (initial Quadrant Elevation Angle (QE)): found the text \"abc\", \
             expected a number (deg)"
        ),
        "{e}"
    );
    assert!(
        e.contains(
            "Input!C49 (TRUE/FALSE of the phase table, row 3): found the text \"maybe\", \
                    expected TRUE or FALSE"
        ),
        "{e}"
    );
    assert!(
        e.contains("Input: stage 1 table with the header row \"Mach | Power-on Cd"),
        "{e}"
    );
}

#[test]
fn validation_errors_carry_the_cells() {
    let dir = tempfile::tempdir().unwrap();
    let sref = layout().stages.origins[0].offset(
        layout()
            .stages
            .rows
            .iter()
            .find(|r| r.key == "reference_area_ft2")
            .unwrap()
            .value_at(),
    );
    let path = rewrite(&manual_single_stage(), dir.path(), "invalid", |sheets| {
        set(input(sheets), sref, Data::Float(-1.0));
    });
    match read_deck_file(&path).and_then(|r| r.prepare()) {
        Err(ReadError::Invalid { source, .. }) => {
            let m = source.to_string();
            assert!(m.contains(&format!("Input!{sref} (S_ref)")), "{m}");
        }
        other => panic!("expected a validation error, got {other:?}"),
    }
}

#[test]
fn a_thousands_comma_is_refused_as_ambiguous() {
    let dir = tempfile::tempdir().unwrap();
    let at = value_cell("initial.altitude_ft");
    let path = rewrite(&manual_single_stage(), dir.path(), "comma", |sheets| {
        set(input(sheets), at, Data::String("1,898".into()));
    });
    let e = read_err(&path);
    assert!(
        e.contains("Input!C30 (Initial Altitude (MSL)): found the text \"1,898\""),
        "{e}"
    );
    assert!(e.contains("ambiguous"), "{e}");
}

#[test]
fn input_problems_say_what_was_found_and_what_was_expected() {
    let dir = tempfile::tempdir().unwrap();
    let altitude = value_cell("initial.altitude_ft");
    let latitude = layout().row("site.latitude_deg").unwrap().at;
    let phases = layout().phases.at;
    // The label of phase 5's row, edited to name phase 4 (as when a row is moved).
    let phase5 = CellRef::new(phases.row + 5, phases.col);
    let path = rewrite(&manual_single_stage(), dir.path(), "fields", |sheets| {
        let s = input(sheets);
        set(s, altitude, Data::String("1,898".into()));
        remove(s, latitude);
        set(s, phase5, Data::String("4 - moved here".into()));
    });
    let problems = match read_deck_file(&path) {
        Err(ReadError::Inputs { problems, .. }) => problems,
        other => panic!("expected input problems, got {other:?}"),
    };
    let by_key = |k: &str| {
        problems
            .iter()
            .find(|p| p.key == k)
            .unwrap_or_else(|| panic!("no problem for {k} in {problems:?}"))
    };
    let comma = by_key("initial.altitude_ft");
    assert_eq!(comma.cell.as_deref(), Some(altitude.to_string().as_str()));
    assert_eq!(comma.found.as_deref(), Some("the text \"1,898\""));
    assert_eq!(comma.expected, "a number (ft)");
    assert!(comma
        .fix
        .as_deref()
        .is_some_and(|f| f.contains("with a decimal point")));
    let missing = by_key("site.latitude_deg");
    assert_eq!(
        (missing.cell.as_deref(), missing.found.as_deref()),
        (None, None)
    );
    assert!(missing.expected.starts_with("a number (deg)"), "{missing}");
    assert!(missing
        .to_string()
        .contains("not found: expected a number (deg)"));
    let moved = by_key("phases[4]");
    assert_eq!(moved.found.as_deref(), Some("phase 4"));
    assert!(moved.expected.starts_with("phase 5"), "{moved}");
    assert!(moved.fix.is_some(), "{moved}");
}

#[test]
fn labels_at_the_edges_of_the_sheet_give_errors_not_crashes() {
    // Cells in the last row and column: no overflow, and no dense 17-billion-cell range.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edges.xlsx");
    let (last_row, last_col) = (1_048_575, 16_383);
    let cells = [
        (last_row, last_col, "Geodetic Latitude"),
        (last_row, last_col - 3, "TRUE/FALSE"),
        (last_row - 1, last_col, "Stage 2"),
        (last_row, last_col - 1, "W_p"),
        (last_row, 0, "Mach"),
        (0, last_col, "Parameters"),
        (1, last_col, "Initial Range"),
    ];
    save_sheets(
        &[Sheet {
            name: "Input".into(),
            cells: cells
                .iter()
                .map(|(r, c, t)| (*r, *c, Data::String(t.to_string())))
                .collect(),
        }],
        &path,
    );
    assert!(matches!(
        read_deck_file(&path),
        Err(ReadError::Inputs { .. })
    ));
}

#[test]
fn a_workbook_without_an_input_sheet_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("other.xlsx");
    save_sheets(
        &[Sheet {
            name: "Budget".into(),
            cells: vec![(0, 0, Data::String("Item".into()))],
        }],
        &path,
    );
    let e = read_err(&path);
    assert!(e.contains("no input sheet") && e.contains("Budget"), "{e}");
}

#[test]
fn json_and_toml_decks_read_too() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_stage_deck();
    let json = dir.path().join("deck.json");
    std::fs::write(&json, deck.to_json()).unwrap();
    assert_eq!(read_ok(&json).deck, deck);
    let toml = dir.path().join("deck.TOML");
    std::fs::write(&toml, deck.to_toml().unwrap()).unwrap();
    assert_eq!(read_ok(&toml).deck, deck);
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{").unwrap();
    assert!(matches!(
        read_deck_file(&bad),
        Err(ReadError::DeckFile { .. })
    ));
}

#[test]
fn an_edited_physical_constant_is_reported_not_applied() {
    let dir = tempfile::tempdir().unwrap();
    let g = value_cell("constant.standard_gravity_fps2");
    let path = rewrite(&manual_single_stage(), dir.path(), "edited-g", |sheets| {
        set(input(sheets), g, Data::Float(32.2));
    });
    let read = read_ok(&path);
    assert!(
        read.provenance
            .warnings
            .iter()
            .any(|w| w.message.contains(&format!("Input!{g}"))
                && w.message.contains("32.2")
                && w.message.contains("32.174")),
        "{:?}",
        read.provenance.warnings
    );
    // The untouched template carries no such warning.
    let clean = read_ok(&repo("templates/skyaero-template.xlsx"));
    assert!(
        clean
            .provenance
            .warnings
            .iter()
            .all(|w| !w.message.contains("constant")),
        "{:?}",
        clean.provenance.warnings
    );
}

#[test]
fn legacy_rows_with_the_description_right_of_the_value_read() {
    // Manual Figure 7: "dt | 0.0500 | s | General Integration Time Step".
    let dir = tempfile::tempdir().unwrap();
    let mut deck = manual_single_stage();
    deck.steps.general_s = 0.04;
    deck.steps.drogue_s = 0.002;
    deck.steps.main_s = 0.003;
    let rows = ["steps.general_s", "steps.drogue_s", "steps.main_s"];
    let path = rewrite(&deck, dir.path(), "legacy-steps", |sheets| {
        let s = input(sheets);
        for key in rows {
            let row = layout().row(key).unwrap();
            let label = row.at;
            set(s, label.right(3), Data::String(row.label.clone()));
            set(s, label.right(2), Data::String("s".into()));
            set(s, label, Data::String("dt".into()));
        }
    });
    let read = read_ok(&path);
    assert_eq!(read.deck.steps, deck.steps);
}

/// Reading a workbook in a test: a path in the repository, a deck without its workbook
/// bookkeeping, a read that must succeed or fail.
mod reading {
    use super::super::{read_deck_file, ReadResult};
    use crate::deck::Deck;
    use std::path::{Path, PathBuf};

    /// A path in the repository, wherever the test runs from.
    pub fn repo(path: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
    }

    /// A deck without the launcher length the workbook carries as a white cell, for
    /// comparisons with a deck built in code.
    pub fn bare(mut d: Deck) -> Deck {
        d.initial.workbook_launcher_length_ft = None;
        d
    }

    /// The read of a workbook that must read.
    pub fn read_ok(path: &Path) -> ReadResult {
        match read_deck_file(path) {
            Ok(r) => r,
            Err(e) => panic!("{} should read: {e}", path.display()),
        }
    }

    /// The error of a workbook that must not read.
    pub fn read_err(path: &Path) -> String {
        match read_deck_file(path) {
            Ok(_) => panic!("{} should not read", path.display()),
            Err(e) => e.to_string(),
        }
    }
}
