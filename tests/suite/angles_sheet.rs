//! The launcher angles sheet `skyaero angles` writes says which azimuth is which, and agrees
//! with the terminal and the JSON: every azimuth a true bearing 0–360° clockwise from north,
//! the launcher's absolute (the trajectory azimuth plus the tilt's direction, model §11).

use crate::support::{s, skyaero, text};
use skyaero::files::read_range;

const LAUNCHER: &str = "True launcher azimuth, ° clockwise from north (absolute)";
const TRAJECTORY: &str = "Trajectory azimuth aimed along, ° clockwise from north";

/// Every cell whose text is `header`, as (row, column), top to bottom.
fn find(rows: &[Vec<String>], header: &str) -> Vec<(usize, usize)> {
    let mut at = Vec::new();
    for (r, row) in rows.iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            if cell == header {
                at.push((r, c));
            }
        }
    }
    at
}

/// The number below the first cell reading `header`.
fn below(rows: &[Vec<String>], header: &str) -> f64 {
    let (r, c) = *find(rows, header)
        .first()
        .unwrap_or_else(|| panic!("no {header:?} on the sheet"));
    rows[r + 1][c].parse().unwrap()
}

#[test]
fn the_angles_sheet_gives_true_bearings_and_says_the_launcher_azimuth_is_absolute() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("angles.xlsx");
    let json = dir.path().join("angles.json");
    let o = skyaero(&[
        "angles",
        "samples/manual-wind.xlsx",
        "--downrange",
        "1500",
        "-o",
        s(&out),
        "--json",
        s(&json),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let rows = read_range(&out, "'launcher angles'").unwrap();
    let launcher = below(&rows, LAUNCHER);
    let trajectory = below(&rows, TRAJECTORY);
    let t_c = below(&rows, "Cross-Plane Wind Compensatory Tilt Angle T_C, deg");
    let t_i = below(&rows, "In-Plane Wind Compensatory Tilt Angle T_I, deg");
    // The wind leans this launcher left of the trajectory azimuth (T_C < 0, from north):
    // the signed sum is negative, the bearing is not.
    assert!(t_c < 0.0 && trajectory + t_c.atan2(t_i).to_degrees() < 0.0);
    assert!((0.0..360.0).contains(&launcher), "{launcher}");
    let expected = (trajectory + t_c.atan2(t_i).to_degrees()).rem_euclid(360.0);
    assert!(
        (launcher - expected).abs() < 1e-9,
        "{launcher} vs {expected}"
    );
    // The refinement's azimuths are bearings too, under the same header.
    let heads = find(&rows, LAUNCHER);
    assert_eq!(heads.len(), 2, "the sheet's and the refinement's");
    let (r, c) = heads[1];
    let refined: Vec<f64> = rows[r + 1..]
        .iter()
        .map_while(|row| row.get(c).and_then(|v| v.parse().ok()))
        .collect();
    assert!(!refined.is_empty());
    assert!(
        refined.iter().all(|a| (0.0..360.0).contains(a)),
        "{refined:?}"
    );
    // The JSON and the terminal say the same numbers.
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let manual = j["manual_launcher_azimuth_deg"].as_f64().unwrap();
    assert!((manual - launcher).abs() < 1e-9, "{manual} vs {launcher}");
    let last = j["launcher_azimuth_deg"].as_f64().unwrap();
    assert!((last - refined[refined.len() - 1]).abs() < 1e-9);
    let said = text(&o);
    assert!(said.contains(&format!("azimuth {launcher:.4}°")), "{said}");
    assert!(said.contains(&format!("azimuth {last:.4}°")), "{said}");
    // The guidance says which is which.
    assert!(rows[1][0].contains("absolute"), "{}", rows[1][0]);
}
