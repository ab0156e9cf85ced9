//! Nothing non-finite leaves a converter, and a wind faster than any real one is refused: values
//! near the largest double overflow in the unit conversion, and a sounding's 9999 is a
//! missing-value marker, not a 16,000 ft/s wind.

use crate::support::{s, skyaero, text};

use skyaero::convert::{
    parse_drag_csv, parse_thrust_csv, parse_wind_csv, AltitudeDatum, DragOptions, ThrustUnits,
    WindCsvOptions,
};

fn wind_options() -> WindCsvOptions {
    WindCsvOptions {
        speed_unit: None,
        altitude_unit: None,
        datum: AltitudeDatum::Agl,
    }
}

#[test]
fn a_thrust_in_kgf_that_overflows_in_lbf_is_refused_naming_its_line() {
    // 1e308 kgf is finite; in lbf (×2.2) it is not.
    let text = "time (s),thrust (kgf)\n0,0\n0.5,1e308\n1,0\n";
    let e = parse_thrust_csv(text, "big.csv", &ThrustUnits::default()).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
    assert!(e.to_string().contains("not finite"), "{e}");
}

#[test]
fn a_thrust_curve_whose_impulse_overflows_is_refused() {
    // Each thrust is finite in lbf, their integral over 1e300 s is not.
    let text = "time (s),thrust (lbf)\n0,1e300\n1e300,1e300\n";
    let e = parse_thrust_csv(text, "long.csv", &ThrustUnits::default()).unwrap_err();
    assert!(e.to_string().contains("impulse"), "{e}");
}

#[test]
fn a_power_off_cd_near_the_largest_double_is_refused() {
    // RASAero's pair: Cp_base = (Cd_off − Cd_on)·S_ref/A_e = 1e308 × 10 overflows.
    let text = "Mach,Alpha,CD Power-Off,CD Power-On\n0.5,0,1e308,0.4\n";
    let options = DragOptions {
        geometry: Some(skyaero::convert::BaseGeometry {
            exit_area_ft2: 0.02,
            sref_ft2: 0.2,
        }),
        ..DragOptions::default()
    };
    let e = parse_drag_csv(text, "r.csv", &options).unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
    assert!(e.to_string().contains("not finite"), "{e}");
}

#[test]
fn a_wind_near_the_largest_double_is_refused() {
    let text = "altitude_m,speed_kt,direction_deg\n0,1e308,90\n";
    let e = parse_wind_csv(text, "w.csv", &wind_options()).unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
}

#[test]
fn a_missing_value_marker_is_not_a_wind() {
    let text = "altitude_m,speed_kt,direction_deg\n0,10,270\n500,9999,90\n";
    let e = parse_wind_csv(text, "w.csv", &wind_options()).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
    assert!(e.to_string().contains("9999"), "{e}");
    // The fastest jet stream measured, about 230 kt (118 m/s), is a wind.
    let jet = "altitude_m,speed_kt,direction_deg\n0,10,270\n10000,230,270\n";
    let table = parse_wind_csv(jet, "w.csv", &wind_options()).unwrap();
    let east = table.points[1].east_fps;
    let expected = 230.0 * 1852.0 / 3600.0 / 0.3048;
    assert!((east - expected).abs() < 1e-9, "{east} vs {expected}");
}

#[test]
fn convert_wind_refuses_the_marker_and_an_infinite_power_law_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("w.csv");
    std::fs::write(&csv, "altitude_m,speed_kt,direction_deg\n0,9999,90\n").unwrap();
    let o = skyaero(&["convert", "wind", s(&csv)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("w.csv:2:"), "{}", text(&o));
    assert!(!text(&o).contains("inf"), "{}", text(&o));
    let o = skyaero(&[
        "convert",
        "wind",
        "--power-law",
        "--speed",
        "1e308",
        "--from-deg",
        "90",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("inf"));
}

#[test]
fn convert_wind_help_shows_each_default_once() {
    let o = skyaero(&["convert", "wind", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    let line = help
        .lines()
        .find(|l| l.contains("--reference-height-ft"))
        .unwrap();
    assert_eq!(line.matches("default").count(), 1, "{line}");
}
