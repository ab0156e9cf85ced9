//! `convert wind` on a CSV and a sounding with components hand-computed from direction and
//! speed (the meteorological "from" convention: from 270° blows towards the east).

use skyaero::convert::{parse_sounding, parse_wind_csv, AltitudeDatum, WindCsvOptions};
use std::process::Command;

/// One knot in ft/s: 1852 m / 3600 s / 0.3048 m.
const KT: f64 = 1.687_809_857_101_195_7;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9 * b.abs().max(1.0)
}

#[test]
fn a_csv_in_metres_and_knots() {
    let text = std::fs::read_to_string("tests/data/convert/wind_speed_direction.csv").unwrap();
    let o = WindCsvOptions {
        speed_unit: None,
        altitude_unit: None,
        datum: AltitudeDatum::Agl,
    };
    let t = parse_wind_csv(&text, "wind.csv", &o).unwrap();
    let p = &t.points;
    assert_eq!(p.len(), 4);
    // Sorted: 0, 150, 500, 1000 m.
    let alt: Vec<f64> = p.iter().map(|p| p.altitude_agl_ft).collect();
    for (a, m) in alt.iter().zip([0.0, 150.0, 500.0, 1000.0]) {
        assert!(close(*a, m / 0.3048), "{alt:?}");
    }
    // 10 kt from the west: towards the east.
    assert!(p[0].north_fps.abs() < 1e-9 && close(p[0].east_fps, 10.0 * KT));
    // 20 kt from the east: towards the west.
    assert!(p[1].north_fps.abs() < 1e-9 && close(p[1].east_fps, -20.0 * KT));
    // 8.5 kt from the north-east: towards the south-west, 8.5·cos 45° each.
    let c = 8.5 * KT * std::f64::consts::FRAC_1_SQRT_2;
    assert!(close(p[2].north_fps, -c) && close(p[2].east_fps, -c));
    // 15 kt from the south: towards the north.
    assert!(close(p[3].north_fps, 15.0 * KT) && p[3].east_fps.abs() < 1e-9);
}

#[test]
fn msl_altitudes_lose_the_site_and_levels_below_ground() {
    let text = "height (ft),speed (mph),dir\n1000,10,0\n1898,10,90\n2898,20,180\n";
    let o = WindCsvOptions {
        speed_unit: None,
        altitude_unit: None,
        datum: AltitudeDatum::Msl {
            site_altitude_ft: 1898.0,
        },
    };
    let t = parse_wind_csv(text, "w.csv", &o).unwrap();
    assert_eq!(t.points.len(), 2);
    assert_eq!(t.points[0].altitude_agl_ft, 0.0);
    assert_eq!(t.points[1].altitude_agl_ft, 1000.0);
    // 10 mph = 14.6667 ft/s from the east; 20 mph from the south.
    assert!(close(t.points[0].east_fps, -44.0 / 3.0));
    assert!(close(t.points[1].north_fps, 88.0 / 3.0));
    assert!(
        t.warnings[0].contains("below the ground"),
        "{:?}",
        t.warnings
    );
}

#[test]
fn a_wyoming_sounding() {
    let text = std::fs::read_to_string("tests/data/convert/uwyo_sounding.txt").unwrap();
    let t = parse_sounding(&text, "uwyo.txt", None).unwrap();
    // Station at 350 m; the 1000 hPa level (110 m, no wind) and 925 hPa (no wind) are skipped.
    let p = &t.points;
    assert_eq!(p.len(), 5, "{p:?}");
    assert_eq!(p[0].altitude_agl_ft, 0.0);
    assert!(p[0].north_fps.abs() < 1e-9 && close(p[0].east_fps, 8.0 * KT));
    // 560 m: 210 m AGL, 15 kt from 280°: towards 100°.
    assert!(close(p[1].altitude_agl_ft, 210.0 / 0.3048));
    let (s, c) = 280f64.to_radians().sin_cos();
    assert!(close(p[1].north_fps, -15.0 * KT * c) && close(p[1].east_fps, -15.0 * KT * s));
    // 3100 m: 2750 m AGL, 35 kt from the north-west.
    let last = p.last().unwrap();
    assert!(close(last.altitude_agl_ft, 2750.0 / 0.3048));
    let k = 35.0 * KT * std::f64::consts::FRAC_1_SQRT_2;
    assert!(close(last.north_fps, -k) && close(last.east_fps, k));
    // A given site altitude wins over the station elevation.
    let t = parse_sounding(&text, "uwyo.txt", Some(560.0 / 0.3048)).unwrap();
    assert_eq!(t.points[0].altitude_agl_ft, 0.0);
    assert_eq!(t.points.len(), 4);
}

#[test]
fn the_command_prints_the_table_and_fills_a_workbook() {
    let exe = env!("CARGO_BIN_EXE_skyaero");
    let out = Command::new(exe)
        .args(["convert", "wind", "tests/data/convert/uwyo_sounding.txt"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    assert!(
        csv.starts_with("altitude_agl_ft,north_fps,east_fps\n0,0,13.502479"),
        "{csv}"
    );
    let dir = std::env::temp_dir().join(format!("skyaero-wind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let wb = dir.join("with-wind.xlsx");
    let out = Command::new(exe)
        .args([
            "convert",
            "wind",
            "--power-law",
            "--speed",
            "12",
            "--from-deg",
            "270",
        ])
        .arg("--into")
        .arg("samples/manual-single-stage.xlsx")
        .arg("-o")
        .arg(&wb)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let deck = skyaero::read_deck(&wb).unwrap().deck;
    assert_eq!(deck.wind.component, skyaero::WindComponent::Both);
    // 12 mph = 17.6 ft/s at 10 m, from the west.
    let p = &deck.wind.profile;
    let at_ref = 17.6 * ((p[5].altitude_agl_ft * 0.3048) / 10.0).powf(1.0 / 7.0);
    assert!((p[5].east_fps - at_ref).abs() < 1e-6 && p[5].north_fps.abs() < 1e-9);
    let bad = Command::new(exe)
        .args([
            "convert",
            "wind",
            "tests/data/convert/wind_speed_direction.csv",
            "--msl",
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    std::fs::remove_dir_all(&dir).ok();
}
