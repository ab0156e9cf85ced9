//! `compare` on workbooks written the way VBA SKYAERO writes them: an Input sheet and a Solution
//! sheet with its own title and header row and the critical-event values at the far right.

use skyaero::compare::compare_workbook;
use skyaero::deck::EventMode;
use skyaero::example::manual_single_stage;
use std::path::Path;

use crate::support::skyaero;
use crate::support::{fly_deck, fly_run};

const HEADERS: [&str; 17] = [
    "TALO (sec)",
    "Vertical Velocity (ft/s)",
    "Inertial Horizontal Velocity (ft/s)",
    "Relative Horizontal Velocity (ft/s)",
    "Range (ft)",
    "Mass (sl)",
    "Altitude (ft)",
    "Wind (ft/s)",
    "Correction Factor",
    "Simulated Wind (ft/s)",
    "Phase",
    "Flight Path Angle (deg)",
    "Acceleration (ft/s^2)",
    "Thrust (lb)",
    "Drag (lb)",
    "Mach Number",
    "Dynamic Pressure (lb/ft^2)",
];

/// A VBA-style workbook of the manual deck's VBA-compatible flight, with `perturb(row, col)`
/// applied to the Solution values.
fn vba_workbook(path: &Path, perturb: impl Fn(usize, usize, f64) -> f64) {
    let mut deck = manual_single_stage();
    deck.options.event_mode = EventMode::VbaCompatible;
    deck.options.print_interval_s = 0.05;
    let f = fly_deck(&deck).unwrap();
    let mut wb = skyaero::files::input_workbook(&manual_single_stage()).unwrap();
    let ws = wb.add_worksheet().set_name("Solution").unwrap();
    ws.write_string(0, 0, "SKYAERO 7.6.1 Solution").unwrap();
    for (c, h) in HEADERS.iter().enumerate() {
        ws.write_string(2, c as u16, *h).unwrap();
    }
    for (i, r) in f.rows.iter().enumerate() {
        let v = [
            r.talo_s,
            r.vz_fps,
            r.vx_fps,
            r.vxr_fps,
            r.range_ft,
            r.mass_slug,
            r.altitude_ft,
            r.wind_physical_fps,
            r.wind_factor,
            r.wind_simulated_fps,
            f64::from(r.phase),
            r.flight_path_deg,
            r.acceleration_fps2,
            r.thrust_lbf,
            r.drag_lbf,
            r.mach,
            r.dynamic_pressure_psf,
        ];
        for (c, x) in v.iter().enumerate() {
            ws.write_number(3 + i as u32, c as u16, perturb(i, c, *x))
                .unwrap();
        }
    }
    let ec = 20u16;
    for (k, h) in ["Critical Event", "TALO", "Altitude", "Range"]
        .iter()
        .enumerate()
    {
        ws.write_string(2, ec + k as u16, *h).unwrap();
    }
    for (i, (label, name)) in [
        ("Launcher Exit", "launcher_exit"),
        ("Burnout", "burnout_1"),
        ("Apogee", "apogee"),
        ("Impact", "impact"),
    ]
    .iter()
    .enumerate()
    {
        let e = f.event(name).unwrap();
        let r = 3 + i as u32;
        ws.write_string(r, ec, *label).unwrap();
        ws.write_number(r, ec + 1, e.time_s).unwrap();
        ws.write_number(r, ec + 2, e.altitude_ft).unwrap();
        ws.write_number(r, ec + 3, e.range_ft).unwrap();
    }
    wb.save(path).unwrap();
}

#[test]
fn an_unperturbed_vba_run_passes() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("vba.xlsx");
    vba_workbook(&p, |_, _, x| x);
    let c = compare_workbook(&p, None, 1e-3).unwrap();
    assert!(c.ok, "{}", c.render());
    assert!(c.columns.len() >= 15, "{}", c.render());
    assert_eq!(c.events.len(), 4, "{}", c.render());
    let o = skyaero(&["compare", p.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn a_planted_difference_is_found_at_its_talo_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("vba.xlsx");
    // Altitude (column 6) of Solution row 300 (sheet row 304) is 2 % high.
    vba_workbook(&p, |i, c, x| if i == 300 && c == 6 { x * 1.02 } else { x });
    let c = compare_workbook(&p, None, 1e-3).unwrap();
    assert!(!c.ok);
    let alt = c
        .columns
        .iter()
        .find(|d| d.column == "altitude_ft")
        .unwrap();
    assert!(!alt.ok, "{}", c.render());
    // The differing cell itself: Altitude is their column G.
    assert_eq!(alt.at_cell, "Solution!G304");
    let mut deck = manual_single_stage();
    deck.options.event_mode = EventMode::VbaCompatible;
    deck.options.print_interval_s = 0.05;
    let f = fly_deck(&deck).unwrap();
    assert_eq!(alt.at_talo_s, f.rows[300].talo_s);
    assert!(
        c.columns
            .iter()
            .filter(|d| d.column != "altitude_ft")
            .all(|d| d.ok),
        "{}",
        c.render()
    );
    let out = dir.path().join("cmp.xlsx");
    let o = skyaero(&["compare", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("OUTSIDE TOLERANCE"));
    assert!(out.exists());
}

#[test]
fn unreadable_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("junk.xlsx");
    std::fs::write(&p, b"not a workbook").unwrap();
    let o = skyaero(&["compare", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn our_own_vba_compatible_output_compares_within_tolerance() {
    // Our output workbook (print interval 0.1 s, so a phase change shows only its new phase's
    // row) against a fresh VBA-compatible run of its own Input sheet: rows meet by TALO and phase.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ours.xlsx");
    let mut deck = manual_single_stage();
    deck.options.event_mode = EventMode::VbaCompatible;
    skyaero::write_output(&out, &[], &fly_run(&deck)).unwrap();
    let c = compare_workbook(&out, None, 1e-6).unwrap();
    assert!(c.ok, "{}", c.render());
    assert!(c.events.len() >= 8, "{}", c.render());
    let c = compare_workbook(&out, Some(&out), 1e-12).unwrap();
    assert!(c.ok, "{}", c.render());
}

#[test]
fn events_are_named_as_everywhere_else_and_no_value_reads_minus_zero() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("vba.xlsx");
    // Their range a hair longer: ours − theirs is −1e-7 ft, which rounds to zero.
    vba_workbook(&p, |_, c, x| if c == 4 { x + 1e-7 } else { x });
    let c = compare_workbook(&p, None, 1e-3).unwrap();
    let names: Vec<&str> = c.events.iter().map(|e| e.event.as_str()).collect();
    assert_eq!(names, ["launcher_exit", "burnout_1", "apogee", "impact"]);
    let text = c.render();
    for word in text.split_whitespace() {
        let digits = word.trim_start_matches('-');
        let zero = !digits.is_empty() && digits.chars().all(|ch| ch == '0' || ch == '.');
        assert!(!(word.starts_with('-') && zero), "{word:?} in\n{text}");
    }
    assert!(text.contains("launcher_exit") && !text.contains("launcherexit"));
}
