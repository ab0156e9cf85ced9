//! `skyaero convert` on files as they come and on our own template's tables: what a user
//! types, what they get.

use crate::support::skyaero;

use std::process::Output;

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The rows of a converter's CSV output, header dropped.
fn rows(o: &Output) -> Vec<Vec<f64>> {
    stdout(o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect()
}

#[test]
fn a_headerless_thrust_csv_is_refused_until_its_units_are_given() {
    let file = "tests/data/mandioca_thrust_curve.csv";
    let o = skyaero(&["convert", "thrust", file]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--unit N|kN|lbf|kgf") && e.contains("--time-unit s|ms"),
        "{e}"
    );
    let n = skyaero(&["convert", "thrust", file, "--unit", "N", "--time-unit", "s"]);
    assert!(n.status.success(), "{}", stderr(&n));
    assert!(
        stderr(&n).contains("5 negative thrust value(s) set to 0"),
        "{}",
        stderr(&n)
    );
    let kgf = skyaero(&[
        "convert",
        "thrust",
        file,
        "--unit",
        "kgf",
        "--time-unit",
        "s",
    ]);
    // The same numbers in kgf are 9.80665 times the thrust in N.
    for (a, b) in rows(&n).iter().zip(rows(&kgf)) {
        assert_eq!(a[0], b[0]);
        assert!(
            (b[1] - 9.80665 * a[1]).abs() < 1e-9 * b[1].max(1.0),
            "{a:?} {b:?}"
        );
    }
    let bad = skyaero(&["convert", "thrust", file, "--unit", "stone"]);
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("unknown thrust unit \"stone\""),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn a_headerless_rasp_file_converts_with_a_warning() {
    let o = skyaero(&[
        "convert",
        "thrust",
        "tests/data/halcyon_hotfire_no_header.eng",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no motor header line"),
        "{}",
        stderr(&o)
    );
    let o = skyaero(&[
        "convert",
        "thrust",
        "tests/data/halcyon_hotfire_no_header.eng",
        "--unit",
        "lbf",
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("in N and s by definition"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn power_on_and_power_off_files_combine_and_the_error_names_the_flags() {
    let on = "tests/data/valetudo_Cd_PowerOn_RASAero.csv";
    let off = "tests/data/valetudo_Cd_PowerOff_RASAero.csv";
    let o = skyaero(&["convert", "drag", "--power-on", on, "--power-off", off]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("--exit-area-ft2 A_E --sref-ft2 S_REF"),
        "{}",
        stderr(&o)
    );
    let (ae, sref) = (0.0159, 0.0553);
    let o = skyaero(&[
        "convert",
        "drag",
        "--power-on",
        on,
        "--power-off",
        off,
        "--exit-area-ft2",
        "0.0159",
        "--sref-ft2",
        "0.0553",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = rows(&o);
    // Both files share one Mach grid of 153 rows; model §6 gives back each power-off Cd.
    assert_eq!(table.len(), 153);
    let off_text = std::fs::read_to_string(off).unwrap();
    for (row, line) in table.iter().zip(off_text.lines()) {
        let (mach, cd_off) = line.split_once(',').unwrap();
        assert_eq!(row[0], mach.parse::<f64>().unwrap());
        let back = row[1] + row[2] * ae / sref;
        assert!(
            (back - cd_off.parse::<f64>().unwrap()).abs() < 1e-12,
            "{row:?} {line}"
        );
    }
    // A power-off file alone, without Cp_base, is refused naming what would convert it.
    let o = skyaero(&[
        "convert",
        "drag",
        "--power-off",
        off,
        "--exit-area-ft2",
        "0.0159",
        "--sref-ft2",
        "0.0553",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--cp-base CP"), "{}", stderr(&o));
    // The old spelling, FILE --power-off, still reads FILE as power-off Cd.
    let o = skyaero(&[
        "convert",
        "drag",
        off,
        "--power-off",
        "--cp-base",
        "0.1",
        "--exit-area-ft2",
        "0.0159",
        "--sref-ft2",
        "0.0553",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!((rows(&o)[0][1] - (0.949 - 0.1 * ae / sref)).abs() < 1e-12);
}

#[test]
fn an_unsorted_flight_log_drag_export_converts_with_warnings() {
    let o = skyaero(&["convert", "drag", "tests/data/astra_drag_coefficient.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("sorted by Mach") && e.contains("exactly repeating"),
        "{e}"
    );
    let table = rows(&o);
    assert!(table.windows(2).all(|w| w[0][0] < w[1][0]));
}

#[test]
fn our_own_template_tables_round_trip_with_from() {
    // The template's own headers ("Time+ignition") are time columns, not unknown units.
    let o = skyaero(&[
        "convert",
        "thrust",
        "samples/manual-single-stage.xlsx",
        "--from",
        "Input!Q21:S48",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = skyaero::example::m1939_thrust();
    let got = rows(&o);
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!((g[0], g[1]), (w.time_s, w.thrust_lbf));
    }
    let o = skyaero(&[
        "convert",
        "drag",
        "samples/manual-single-stage.xlsx",
        "--from",
        "Input!V21:Y41",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = skyaero::example::calisto_drag();
    let got = rows(&o);
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!((g[0], g[1], g[2]), (w.mach, w.cd_power_on, w.cp_base));
    }
}
