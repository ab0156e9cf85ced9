use super::super::thrust::ThrustPoint;
use super::*;

/// Every RASP file of the test data: its name and its text.
const FILES: [(&str, &str); 6] = [
    (
        "AeroTech_K1000T.eng",
        include_str!("../../../tests/data/AeroTech_K1000T.eng"),
    ),
    (
        "AeroTech_L1940X.eng",
        include_str!("../../../tests/data/AeroTech_L1940X.eng"),
    ),
    (
        "AeroTech_M1340W.eng",
        include_str!("../../../tests/data/AeroTech_M1340W.eng"),
    ),
    (
        "AeroTech_M1939W.eng",
        include_str!("../../../tests/data/AeroTech_M1939W.eng"),
    ),
    (
        "Cesaroni_M1670.eng",
        include_str!("../../../tests/data/Cesaroni_M1670.eng"),
    ),
    (
        "Loki_M3464LB.eng",
        include_str!("../../../tests/data/Loki_M3464LB.eng"),
    ),
];

/// Letter and average thrust (N) of a designation such as `M1939W` or `K1000T-P`.
fn designation(name: &str) -> (char, f64) {
    let mut chars = name.chars();
    let letter = chars.next().unwrap();
    let digits: String = chars.take_while(char::is_ascii_digit).collect();
    (letter, digits.parse().unwrap())
}

/// The NAR/TRA impulse class range of a letter, N·s: A is 1.25–2.5, each letter doubles.
fn class_range(letter: char) -> (f64, f64) {
    let steps = i32::from(u8::try_from(letter).unwrap() - b'A');
    let upper = 2.5 * 2f64.powi(steps);
    (upper / 2.0, upper)
}

/// Average thrust over the action time, N: the span between thrust first rising to and
/// last falling to 5 % of peak, the burn time certification designations are based on.
fn action_average_n(curve: &ThrustCurve) -> f64 {
    let summary = curve.integrated();
    let threshold = 0.05 * summary.peak_thrust_lbf;
    let crossing = |a: &ThrustPoint, b: &ThrustPoint| {
        ((a.thrust_lbf < threshold) != (b.thrust_lbf < threshold)).then(|| {
            a.time_s
                + (threshold - a.thrust_lbf) * (b.time_s - a.time_s) / (b.thrust_lbf - a.thrust_lbf)
        })
    };
    let mut crossings = curve
        .points
        .windows(2)
        .filter_map(|w| crossing(&w[0], &w[1]));
    let start = crossings.next().unwrap();
    let end = crossings.next_back().unwrap();
    summary.total_impulse_lbf_s * NEWTONS_PER_LBF / (end - start)
}

#[test]
fn every_motor_converts_within_its_designation() {
    for (file, text) in FILES {
        let curves = parse_eng(text, file).unwrap();
        assert_eq!(curves.len(), 1, "{file}");
        let curve = &curves[0];
        let (letter, average_n) = designation(&curve.motor_name);
        let impulse_n_s = curve.integrated().total_impulse_lbf_s * NEWTONS_PER_LBF;
        let (low, high) = class_range(letter);
        // AeroTech's 1998 test-stand curve of the M1939W integrates to 10 369 N·s, 1.3 %
        // above class M; allow that much beyond the class bounds.
        assert!(
            impulse_n_s > low * 0.98 && impulse_n_s < high * 1.02,
            "{file}: {impulse_n_s:.0} N·s is not class {letter} ({low}–{high})"
        );
        // The same curve's long tail-off stretches its action time to 6.2 s against the
        // 5.3 s AeroTech certified; every other file is within 8 % of its designation.
        let tolerance = if curve.motor_name == "M1939W" {
            0.15
        } else {
            0.08
        };
        let average = action_average_n(curve);
        assert!(
            (average - average_n).abs() < tolerance * average_n,
            "{file}: average thrust {average:.0} N, designation says {average_n} N"
        );
        assert_eq!(curve.points[0].time_s, 0.0, "{file}");
        assert!(curve.points.windows(2).all(|w| w[0].time_s < w[1].time_s));
    }
}

#[test]
fn m1939w_header_and_curve() {
    let curve = &parse_eng(FILES[3].1, FILES[3].0).unwrap()[0];
    let stated = &curve.stated;
    // The manual's value: 5.656 kg of propellant is 12.47 lb.
    assert!((stated.propellant_weight_lb.unwrap() - 12.47).abs() < 0.005);
    assert!((stated.total_weight_lb.unwrap() - 8.98822 / 0.45359237).abs() < 1e-9);
    assert!((stated.diameter_in.unwrap() - 98.0 / 25.4).abs() < 1e-12);
    assert!((stated.length_in.unwrap() - 732.0 / 25.4).abs() < 1e-12);
    assert_eq!(stated.manufacturer.as_deref(), Some("AT"));
    assert_eq!(stated.delays, ["0"]);
    assert_eq!(stated.total_impulse_lbf_s, None);
    // The file starts at 0.134 s; the curve starts from (0, 0) before it.
    assert_eq!(curve.points[0].time_s, 0.0);
    assert_eq!(curve.points[0].thrust_lbf, 0.0);
    assert_eq!(curve.points[1].time_s, 0.134);
    assert!((curve.points[1].thrust_lbf - 1905.185 / NEWTONS_PER_LBF).abs() < 1e-9);
    assert_eq!(curve.points.len(), 27);
    let summary = curve.integrated();
    assert_eq!(summary.burn_time_s, 6.95);
    assert_eq!(summary.last_thrust_time_s, 6.677);
    assert!((summary.peak_thrust_lbf * NEWTONS_PER_LBF - 2229.881).abs() < 1e-6);
    // White Lightning delivers about 187 s.
    let isp = summary.specific_impulse_s.unwrap();
    assert!((isp - 187.0).abs() < 1.0, "{isp}");
    assert!(curve.discrepancies().is_empty());
}

#[test]
fn plugged_and_listed_delays_and_a_trailing_comment() {
    let k = &parse_eng(FILES[0].1, FILES[0].0).unwrap()[0];
    assert_eq!(k.motor_name, "K1000T-P");
    assert_eq!(k.stated.delays, ["P"]);
    let loki = &parse_eng(FILES[5].1, FILES[5].0).unwrap()[0];
    assert_eq!(loki.stated.manufacturer.as_deref(), Some("Loki"));
    let text = "G80 29 124 6-10-14 0.0625 0.1248 AT\n0 80\n1.5 0\n";
    let g = &parse_eng(text, "g.eng").unwrap()[0];
    assert_eq!(g.stated.delays, ["6", "10", "14"]);
    assert_eq!(g.points[0].thrust_lbf, 80.0 / NEWTONS_PER_LBF);
}

#[test]
fn reads_several_motors_from_one_file() {
    let text = "; two motors\nA8 18 70 3-5 0.00312 0.0161 E\n0.1 10\n0.7 0\n\
                ; second\nB6 18 70 0-2-4 0.0062 0.0193 E\n0 5\n0.8 0 ; tail\n";
    let curves = parse_eng(text, "two.eng").unwrap();
    let names: Vec<&str> = curves.iter().map(|c| c.motor_name.as_str()).collect();
    assert_eq!(names, ["A8", "B6"]);
    assert_eq!(curves[0].points.len(), 3);
    assert_eq!(curves[1].points.len(), 2);
}

fn error(text: &str) -> ConvertError {
    parse_eng(text, "bad.eng").unwrap_err()
}

#[test]
fn malformed_files_name_file_and_line() {
    let header = "; c\nX100 29 100 P 0.1 0.2 Z\n";
    let cases: [(String, Option<usize>, &str); 8] = [
        (
            format!("{header}0 5\n0.5\n1 0\n"),
            Some(4),
            "expected a \"time thrust\" pair, found \"0.5\"",
        ),
        (format!("{header}0 5\n-0.5 3\n"), Some(4), "negative"),
        (
            format!("{header}0 5\n0.6 3\n0.5 2\n"),
            Some(5),
            "does not increase",
        ),
        (format!("{header}0 5\n0.5 3\n; x\n0.5\n"), Some(6), "pair"),
        (format!("{header}0 5\n0.5 NaN\n"), Some(4), "finite"),
        (format!("{header}0 5\n0.5 3 4\n"), Some(4), "pair"),
        (
            format!("{header}0 5\n0.5 3x\n"),
            Some(4),
            "expected a number for thrust",
        ),
        (header.to_owned(), Some(2), "has no thrust points"),
    ];
    for (text, line, message) in cases {
        let e = error(&text);
        assert_eq!(e.line(), line, "{e}");
        assert_eq!(e.file(), Some("bad.eng"));
        assert!(e.to_string().contains(message), "{e}");
        assert!(e
            .to_string()
            .starts_with(&format!("bad.eng:{}: ", line.unwrap())));
    }
}

#[test]
fn empty_files_headerless_data_and_short_headers_are_errors() {
    let empty = error("");
    assert_eq!(empty.line(), None);
    assert!(
        empty.to_string().starts_with("bad.eng: no motor found"),
        "{empty}"
    );
    assert_eq!(error("; only a comment\n\n").line(), None);
    let short = error("X100 29 100 P\n0 5\n");
    assert_eq!(short.line(), Some(1));
    assert!(
        short.to_string().contains("expected a motor header"),
        "{short}"
    );
    assert_eq!(error("X100 29 100 P -1 0.2 Z\n0 1\n").line(), Some(1));
    let two_headers = error("X100 29 100 P 0.1 0.2 Z\nY100 29 100 P 0.1 0.2 Z\n0 1\n");
    assert_eq!(two_headers.line(), Some(1));
}

#[test]
fn a_headerless_file_is_one_motor_named_after_the_file() {
    // The Halcyon hot-fire curve with its header line removed, as teams publish such files.
    let text = include_str!("../../../tests/data/halcyon_hotfire_no_header.eng");
    let curves = parse_eng(text, "data/halcyon_hotfire_no_header.eng").unwrap();
    assert_eq!(curves.len(), 1);
    let c = &curves[0];
    assert_eq!(c.motor_name, "halcyon_hotfire_no_header");
    assert_eq!(c.stated, MotorFacts::default());
    assert!(
        c.warnings[0].starts_with("no motor header line"),
        "{:?}",
        c.warnings
    );
    // flights.json: the raw curve integrates to 10 344.3 N·s over 0–9.81 s.
    let s = c.integrated();
    assert!(
        (s.total_impulse_lbf_s * NEWTONS_PER_LBF - 10_344.3).abs() < 1.0,
        "{s:?}"
    );
    assert_eq!(s.burn_time_s, 9.8105);
    // A header after headerless data starts a second motor, as in any RASP file.
    let two = parse_eng("0 5\n1 0\nX100 29 100 P 0.1 0.2 Z\n0 1\n1 0\n", "t.eng").unwrap();
    assert_eq!(two.len(), 2);
    assert_eq!(two[1].motor_name, "X100");
}

#[test]
fn repeated_rows_warn_and_a_late_start_says_what_the_ramp_adds() {
    let text = "X100 29 100 P 0.1 0.2 Z\n0.1 10\n0.5 3\n0.5 3\n1 0\n";
    let c = &parse_eng(text, "r.eng").unwrap()[0];
    assert_eq!(c.points.len(), 4);
    assert_eq!(c.warnings.len(), 2, "{:?}", c.warnings);
    assert!(
        c.warnings[0].contains("dropped (first on line 4)"),
        "{:?}",
        c.warnings
    );
    let added = 0.5 * 0.1 * 10.0 / NEWTONS_PER_LBF;
    assert!(
        c.warnings[1].contains(&format!("adds {added:.3} lbf·s")),
        "{:?}",
        c.warnings
    );
}
