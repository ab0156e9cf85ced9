//! The output sheets: the thinning and cell helpers, and the output workbook read back by an
//! independent reader (calamine): every sheet, the Solution values, the critical events, the
//! thinned chart data, and the charts in the package. These call `add_flight_sheets` behind a
//! placeholder Input sheet, so they live inside the crate.

use super::*;
use crate::deck::example::manual_single_stage;
use crate::workbook::atomic::save_workbook;
use calamine::{open_workbook, Data, Range, Reader, Xlsx};
use std::path::{Path, PathBuf};

fn row(t: f64) -> SolutionRow {
    SolutionRow {
        talo_s: t,
        phase: 4,
        vz_fps: 0.0,
        vx_fps: 0.0,
        vxr_fps: 0.0,
        range_ft: 0.0,
        mass_slug: 1.0,
        altitude_ft: 0.0,
        wind_physical_fps: 0.0,
        wind_factor: 1.0,
        wind_simulated_fps: 0.0,
        flight_path_deg: 90.0,
        acceleration_fps2: 0.0,
        thrust_lbf: 0.0,
        drag_lbf: 0.0,
        velocity_fps: 0.0,
        mach: 0.0,
        dynamic_pressure_psf: 0.0,
        crossrange_ft: None,
        vy_fps: None,
        east_ft: None,
        north_ft: None,
        up_ft: None,
    }
}

fn event(t: f64) -> CriticalEvent {
    CriticalEvent {
        event: Event::MaxQ,
        time_s: t,
        altitude_ft: 0.0,
        range_ft: 0.0,
        velocity_fps: 0.0,
        mach: 0.0,
        flight_path_deg: 0.0,
        dynamic_pressure_psf: 0.0,
        phase: 4,
        crossrange_ft: None,
    }
}

#[test]
fn short_flights_keep_every_row() {
    let rows: Vec<_> = (0..10).map(|k| row(k as f64)).collect();
    assert_eq!(chart_rows(&rows, &[], 2000), (0..10).collect::<Vec<_>>());
}

#[test]
fn thinning_keeps_ends_events_and_duplicated_boundaries() {
    let mut rows: Vec<_> = (0..1000).map(|k| row(k as f64 * 0.1)).collect();
    rows.insert(500, row(rows[500].talo_s)); // a phase boundary: two rows at one TALO
    let events = [event(50.0), event(33.349), event(f64::NAN)];
    let kept = chart_rows(&rows, &events, 100);
    assert!(kept.len() <= 100 + 3, "{}", kept.len());
    assert_eq!(kept.first(), Some(&0));
    assert_eq!(kept.last(), Some(&(rows.len() - 1)));
    assert!(kept.windows(2).all(|w| w[0] < w[1]));
    assert!(kept.contains(&500) && kept.contains(&501));
    assert!(kept.iter().any(|&i| (rows[i].talo_s - 33.3).abs() < 1e-9));
}

#[test]
fn events_are_described_for_every_stage() {
    assert_eq!(describe_event(Event::Ignition(2)), "Stage 2 ignition");
    assert!(describe_event(Event::Apogee).starts_with("Apogee"));
}

#[test]
fn non_finite_values_become_empty_cells() {
    let mut wb = Workbook::new();
    let ws = wb.add_worksheet();
    put(ws, 0, 0, f64::NAN).unwrap();
    put(ws, 0, 1, f64::INFINITY).unwrap();
    put_fmt(ws, 0, 2, f64::NEG_INFINITY, &num("0.00")).unwrap();
    put_or_na(ws, 0, 3, Some(f64::NAN), &num("0.00")).unwrap();
    assert!(wb.save_to_buffer().is_ok());
}

#[test]
fn every_white_cell_has_a_label() {
    let f = crate::sim::fly_primary(&crate::deck::example::manual_single_stage()).unwrap();
    for (key, _) in f.derived.entries() {
        assert!(!derived_label(key).0.is_empty(), "{key} has no label");
    }
}

/// The manual deck's flight, written with a placeholder Input sheet first, as the CLI does.
fn written() -> (tempfile::TempDir, PathBuf, Flight) {
    let deck = manual_single_stage();
    let run = crate::sim::fly_run(&deck).expect("the manual deck flies");
    let flight = run.primary().clone();
    let mut wb = Workbook::new();
    wb.add_worksheet().set_name("Input").unwrap();
    add_run_sheets(&mut wb, &run).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("manual.xlsx");
    save_workbook(&mut wb, &path, &[]).unwrap();
    (dir, path, flight)
}

fn sheet(path: &Path, name: &str) -> Range<Data> {
    let mut xlsx: Xlsx<_> = open_workbook(path).unwrap();
    xlsx.worksheet_range(name).unwrap()
}

fn number(range: &Range<Data>, row: usize, col: usize) -> f64 {
    match range.get((row, col)) {
        Some(Data::Float(v)) => *v,
        other => panic!("expected a number at ({row}, {col}), found {other:?}"),
    }
}

fn text(range: &Range<Data>, row: usize, col: usize) -> String {
    range
        .get((row, col))
        .map(|d| d.to_string())
        .unwrap_or_default()
}

/// Column of a header in row `row`.
fn header_col(range: &Range<Data>, row: usize, header: &str) -> usize {
    (0..range.width())
        .find(|&c| text(range, row, c) == header)
        .unwrap_or_else(|| panic!("no header {header:?}"))
}

/// Row whose column A reads `label`.
fn row_labelled(range: &Range<Data>, label: &str) -> usize {
    (0..range.height())
        .find(|&r| text(range, r, 0) == label)
        .unwrap_or_else(|| panic!("no row {label:?}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn every_sheet_is_there_in_order() {
    let (_dir, path, _) = written();
    let xlsx: Xlsx<_> = open_workbook(&path).unwrap();
    assert_eq!(
        xlsx.sheet_names(),
        [
            "Input",
            "Solution",
            "Critical Events",
            "Phases",
            "Chart Data",
            "Charts"
        ]
    );
}

#[test]
fn solution_has_every_row_with_unit_headers_and_the_flights_values() {
    let (_dir, path, flight) = written();
    let s = sheet(&path, "Solution");
    for (c, q) in SOLUTION_COLUMNS.iter().enumerate() {
        assert_eq!(text(&s, 0, c), q.header());
    }
    for h in [
        "TALO, s",
        "Vx (relative), ft/s",
        "Wind correction factor F",
        "Mach",
    ] {
        header_col(&s, 0, h);
    }
    let talo = header_col(&s, 0, "TALO, s");
    let rows = (1..s.height())
        .take_while(|&r| matches!(s.get((r, talo)), Some(Data::Float(_))))
        .count();
    assert_eq!(rows, flight.rows.len());
    let last = flight.rows.len();
    assert!(close(number(&s, 1, talo), flight.rows[0].talo_s));
    assert!(close(number(&s, last, talo), flight.rows[last - 1].talo_s));

    let altitude = header_col(&s, 0, "Altitude, ft");
    let (k, top) = flight
        .rows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.altitude_ft.total_cmp(&b.1.altitude_ft))
        .unwrap();
    assert!(close(number(&s, k + 1, altitude), top.altitude_ft));
    assert!(close(top.altitude_ft, flight.apogee.altitude_ft));
    let q = header_col(&s, 0, "Dynamic pressure, lbf/ft²");
    assert!(close(number(&s, k + 1, q), top.dynamic_pressure_psf));
}

#[test]
fn solution_shows_values_at_critical_events_at_the_far_right() {
    let (_dir, path, flight) = written();
    let s = sheet(&path, "Solution");
    let event = header_col(&s, 0, "Critical event");
    assert!(event > SOLUTION_COLUMNS.len());
    let apogee_row = (1..s.height())
        .find(|&r| text(&s, r, event) == "apogee")
        .expect("apogee in the events table");
    let apogee = flight.event("apogee").unwrap();
    assert!(close(number(&s, apogee_row, event + 1), apogee.time_s));
    assert!(close(number(&s, apogee_row, event + 2), apogee.altitude_ft));
}

#[test]
fn critical_events_list_apogee_and_impact_with_the_flights_values() {
    let (_dir, path, flight) = written();
    let s = sheet(&path, "Critical Events");
    let header = row_labelled(&s, "Event");
    let talo = header_col(&s, header, "TALO, s");
    let altitude = header_col(&s, header, "Altitude, ft");
    let range = header_col(&s, header, "Range, ft");
    for e in &flight.events {
        let r = row_labelled(&s, e.event.name());
        assert!(close(number(&s, r, talo), e.time_s), "{}", e.event);
        assert!(close(number(&s, r, altitude), e.altitude_ft), "{}", e.event);
        assert!(!text(&s, r, 1).is_empty(), "{} has a description", e.event);
    }
    let apogee = row_labelled(&s, "Apogee");
    assert!(close(
        number(&s, apogee, altitude),
        flight.apogee.altitude_ft
    ));
    let impact = row_labelled(&s, "Impact");
    assert!(close(number(&s, impact, talo), flight.impact.time_s));
    assert!(close(number(&s, impact, range), flight.impact.range_ft));

    let east = row_labelled(&s, "Eastward impact change ΔE, ft");
    assert!(close(
        number(&s, east, talo),
        flight.coriolis.impact_east_change_ft
    ));
    let lsim = row_labelled(&s, "Simulation Launcher Length, ft");
    assert!(close(
        number(&s, lsim, talo),
        flight.derived.simulation_launcher_length_ft
    ));
    let stage = row_labelled(&s, "Stage") + 1;
    assert!(close(
        number(&s, stage, talo),
        flight.stages[0].total_impulse_lbf_s
    ));
    row_labelled(&s, "Warnings");
}

#[test]
fn phases_reproduce_figure_12_with_na() {
    let (_dir, path, flight) = written();
    let s = sheet(&path, "Phases");
    let header = row_labelled(&s, "Phase");
    let weight = header_col(&s, header, "Initial weight, lb");
    let mass = header_col(&s, header, "Initial mass, sl");
    let enabled = header_col(&s, header, "Enabled");
    // Manual Figure 12: phase 3 starts at 61 lb = 1.8959 sl, phase 5 at 51 lb; phase 1 is #N/A.
    let row = |n: u8| header + usize::from(n);
    assert_eq!(number(&s, row(3), 0), 3.0);
    assert!(close(number(&s, row(3), weight), 61.0));
    assert!((number(&s, row(3), mass) - 1.8959).abs() < 5e-5);
    assert!(close(number(&s, row(5), weight), 51.0));
    assert_eq!(s.get((row(3), enabled)), Some(&Data::Bool(true)));
    assert_eq!(s.get((row(1), enabled)), Some(&Data::Bool(false)));
    assert_eq!(text(&s, row(1), weight), "#N/A");
    let end = header_col(&s, header, "End TALO, s");
    let last = &flight.phases[12];
    assert!(close(number(&s, row(13), end), last.end_s.unwrap()));
}

#[test]
fn chart_data_is_thinned_but_keeps_every_event() {
    let (_dir, path, flight) = written();
    let s = sheet(&path, "Chart Data");
    let talo = header_col(&s, 0, "TALO, s");
    let times: Vec<f64> = (1..s.height())
        .filter_map(|r| match s.get((r, talo)) {
            Some(Data::Float(v)) => Some(*v),
            _ => None,
        })
        .collect();
    assert!(
        flight.rows.len() > CHART_DATA_MAX_ROWS,
        "the test must thin"
    );
    assert!(times.len() <= CHART_DATA_MAX_ROWS + 2 * flight.events.len());
    assert!(times.len() >= CHART_DATA_MAX_ROWS);
    assert_eq!(times.first(), flight.rows.first().map(|r| &r.talo_s));
    assert_eq!(times.last(), flight.rows.last().map(|r| &r.talo_s));
    // Every event's row is kept: the row at its TALO, or, for the events the engine tracks
    // between printed rows (max q, max Mach), the Solution row nearest to it.
    for e in &flight.events {
        let nearest = flight
            .rows
            .iter()
            .map(|r| r.talo_s)
            .min_by(|a, b| (a - e.time_s).abs().total_cmp(&(b - e.time_s).abs()))
            .unwrap();
        assert!(times.contains(&nearest), "{} at {} s", e.event, e.time_s);
    }
    for h in [
        "Altitude, ft",
        "Mach",
        "Thrust, lbf",
        "Wind (simulated), ft/s",
    ] {
        header_col(&s, 0, h);
    }
}

#[test]
fn the_package_holds_eight_native_charts() {
    // Altitude, velocity, Mach, acceleration and the other histories, and the ground track.
    let (_dir, path, _) = written();
    // Zip entry names are stored uncompressed in the local headers and central directory.
    let bytes = std::fs::read(&path).unwrap();
    let has = |name: &str| bytes.windows(name.len()).any(|w| w == name.as_bytes());
    for k in 1..=8 {
        assert!(has(&format!("xl/charts/chart{k}.xml")), "chart {k}");
    }
    assert!(!has("xl/charts/chart9.xml"));
    assert!(has("xl/drawings/drawing1.xml"));
}

#[test]
fn the_run_sheets_make_a_workbook() {
    let run = crate::sim::fly_run(&manual_single_stage()).unwrap();
    let mut wb = Workbook::new();
    add_run_sheets(&mut wb, &run).unwrap();
    let bytes = wb.save_to_buffer().unwrap();
    assert!(bytes.starts_with(b"PK") && bytes.len() > 10_000);
}

#[test]
fn non_finite_values_are_written_as_empty_cells() {
    let mut run = crate::sim::fly_run(&manual_single_stage()).unwrap();
    let flight = run.primary_mut();
    let nan = f64::NAN;
    flight.apogee = EventPoint {
        time_s: nan,
        altitude_ft: nan,
        range_ft: nan,
        velocity_fps: f64::INFINITY,
        crossrange_ft: None,
    };
    flight.rows[1].mach = nan;
    flight.events[0].dynamic_pressure_psf = f64::NEG_INFINITY;
    flight.coriolis.impact_east_change_ft = nan;
    let mut wb = Workbook::new();
    add_run_sheets(&mut wb, &run).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.xlsx");
    save_workbook(&mut wb, &path, &[]).unwrap();

    let s = sheet(&path, "Solution");
    let mach = header_col(&s, 0, "Mach");
    assert!(matches!(s.get((2, mach)), None | Some(Data::Empty)));
    let e = sheet(&path, "Critical Events");
    let apogee = row_labelled(&e, "Apogee");
    let talo = header_col(&e, row_labelled(&e, "Event"), "TALO, s");
    assert!(matches!(e.get((apogee, talo)), None | Some(Data::Empty)));
    let east = row_labelled(&e, "Eastward impact change ΔE, ft");
    assert!(matches!(e.get((east, talo)), None | Some(Data::Empty)));
}
