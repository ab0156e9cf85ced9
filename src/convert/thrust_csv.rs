//! Thrust tables as CSV: a time column and a thrust column, with units in an optional header.

use std::path::Path;

use super::error::ConvertError;
use super::table::{Row, Table};
use super::thrust::{MotorFacts, PointsBuilder, ThrustCurve};
use super::units::NEWTONS_PER_LBF;

/// Reads a thrust table from delimited text; `source` names the file in errors, and its stem
/// names the motor.
///
/// The delimiter (comma, semicolon or tab) is sniffed from the first non-comment line. A first line
/// that does not start with a number is a header: it must name a time column (`time`, `t`) and
/// a thrust column (`thrust`, `force`, `f`), each optionally with a unit in brackets or after an
/// underscore or blank — `Time (s),Thrust (N)`, `time_ms,thrust_lbf`, `t [ms]; F [N]`. Time units
/// are s (`s`, `sec`, `seconds`) or ms (`ms`, `msec`); thrust units are N (`n`, `newton(s)`), kN
/// (`kn`) or lbf (`lbf`, `lb`, `lbs`). Other columns are ignored. A column without a unit, and a
/// table without a header (which must have exactly two columns, time then thrust), is taken to
/// be in seconds and newtons, the units RocketPy's CSV thrust curves use. Lines starting with
/// `#` are comments. A curve whose first point is after t = 0 starts from (0, 0).
pub fn parse_thrust_csv(text: &str, source: &str) -> Result<ThrustCurve, ConvertError> {
    let table = Table::read(text, source)?;
    let motor_name = Path::new(source)
        .file_stem()
        .and_then(|stem| stem.to_str())
        .unwrap_or(source)
        .to_owned();
    let Some(first) = table.rows.first() else {
        return Err(ConvertError::value(
            source,
            None,
            "no thrust data: expected lines of time and thrust",
        ));
    };
    let (columns, data) = if table.starts_with_number(first) {
        (Columns::HEADERLESS, table.rows.as_slice())
    } else {
        (
            Columns::from_header(first, source)?,
            table.rows.get(1..).unwrap_or_default(),
        )
    };
    let mut points = PointsBuilder::new(source, columns.seconds_per_unit, columns.lbf_per_unit);
    for row in data {
        if row.fields.len() != columns.width {
            return Err(ConvertError::syntax(
                source,
                Some(row.line),
                format!(
                    "expected {} fields ({}), found {}: {:?}",
                    columns.width,
                    columns.describe(),
                    row.fields.len(),
                    row.fields.join(",")
                ),
            ));
        }
        let time = table.number(row, columns.time, "time")?;
        let thrust = table.number(row, columns.thrust, "thrust")?;
        points.push(time, thrust, row.line)?;
    }
    Ok(ThrustCurve {
        points: points.finish(&motor_name, Some(first.line))?,
        motor_name,
        stated: MotorFacts::default(),
    })
}

/// Where the time and thrust are in each row and what their units are worth.
struct Columns {
    width: usize,
    time: usize,
    thrust: usize,
    seconds_per_unit: f64,
    lbf_per_unit: f64,
}

/// The two quantities a header can name.
#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    Time,
    Thrust,
}

impl Columns {
    /// Two columns, time in s and thrust in N.
    const HEADERLESS: Self = Self {
        width: 2,
        time: 0,
        thrust: 1,
        seconds_per_unit: 1.0,
        lbf_per_unit: 1.0 / NEWTONS_PER_LBF,
    };

    fn from_header(header: &Row, source: &str) -> Result<Self, ConvertError> {
        let mut time = None;
        let mut thrust = None;
        for (index, cell) in header.fields.iter().enumerate() {
            let parsed = header_cell(cell)
                .map_err(|message| ConvertError::syntax(source, Some(header.line), message))?;
            match parsed {
                Some((Quantity::Time, factor)) if time.is_none() => time = Some((index, factor)),
                Some((Quantity::Thrust, factor)) if thrust.is_none() => {
                    thrust = Some((index, factor));
                }
                _ => {}
            }
        }
        let (Some((time, seconds_per_unit)), Some((thrust, lbf_per_unit))) = (time, thrust) else {
            return Err(ConvertError::syntax(
                source,
                Some(header.line),
                format!(
                    "expected a header naming a time column and a thrust column \
                     (e.g. \"Time (s),Thrust (N)\"), found {:?}",
                    header.fields.join(",")
                ),
            ));
        };
        Ok(Self {
            width: header.fields.len(),
            time,
            thrust,
            seconds_per_unit,
            lbf_per_unit,
        })
    }

    fn describe(&self) -> String {
        if self.width == 2 {
            "time, thrust".to_owned()
        } else {
            format!(
                "time in field {}, thrust in field {}",
                self.time + 1,
                self.thrust + 1
            )
        }
    }
}

/// The quantity a header cell names and the factor to s or lbf of its unit; `None` for a column
/// that is neither; an error for a time or thrust column whose unit is unknown.
fn header_cell(cell: &str) -> Result<Option<(Quantity, f64)>, String> {
    let lower = cell.to_lowercase();
    let mut tokens = lower
        .split(|c: char| !c.is_alphanumeric())
        .filter(|token| !token.is_empty())
        .peekable();
    let names: &[&str] = &["time", "t", "thrust", "force", "f"];
    let quantity = match tokens.next() {
        Some("time" | "t") => Quantity::Time,
        Some("thrust" | "force" | "f") => Quantity::Thrust,
        _ => return Ok(None),
    };
    while tokens.next_if(|token| names.contains(token)).is_some() {}
    let unit: Vec<&str> = tokens.collect();
    let factor = match (quantity, unit.as_slice()) {
        (Quantity::Time, [] | ["s" | "sec" | "secs" | "second" | "seconds"]) => 1.0,
        (Quantity::Time, ["ms" | "msec" | "millisecond" | "milliseconds"]) => 1e-3,
        (Quantity::Thrust, [] | ["n" | "newton" | "newtons"]) => 1.0 / NEWTONS_PER_LBF,
        (Quantity::Thrust, ["kn" | "kilonewton" | "kilonewtons"]) => 1e3 / NEWTONS_PER_LBF,
        (Quantity::Thrust, ["lbf" | "lb" | "lbs"]) => 1.0,
        (Quantity::Time, _) => {
            return Err(format!(
                "unknown time unit in header {cell:?}: expected s or ms"
            ))
        }
        (Quantity::Thrust, _) => {
            return Err(format!(
                "unknown thrust unit in header {cell:?}: expected N, kN or lbf"
            ))
        }
    };
    Ok(Some((quantity, factor)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headerless_keron_curve_is_seconds_and_newtons() {
        let text = include_str!("../../tests/data/keron_thrust_curve.csv");
        let curve = parse_thrust_csv(text, "tests/data/keron_thrust_curve.csv").unwrap();
        assert_eq!(curve.motor_name, "keron_thrust_curve");
        assert_eq!(curve.points.len(), 239);
        assert_eq!(curve.points[0].time_s, 0.0);
        assert!((curve.points[0].thrust_lbf - 3.8 / NEWTONS_PER_LBF).abs() < 1e-12);
        assert_eq!(curve.points[238].time_s, 5.274);
        assert!(curve.discrepancies().is_empty());
    }

    #[test]
    fn milliseconds_and_pounds_in_the_header_convert() {
        let text = include_str!("../../tests/data/convert/thrust_ms_lbf.csv");
        let curve = parse_thrust_csv(text, "thrust_ms_lbf.csv").unwrap();
        let points: Vec<(f64, f64)> = curve
            .points
            .iter()
            .map(|p| (p.time_s, p.thrust_lbf))
            .collect();
        assert_eq!(
            points,
            [
                (0.0, 0.0),
                (0.05, 180.0),
                (0.5, 200.0),
                (1.25, 150.0),
                (1.5, 0.0)
            ]
        );
        assert!((curve.integrated().total_impulse_lbf_s - 240.0).abs() < 1e-9);
    }

    #[test]
    fn recognises_header_spellings_and_delimiters() {
        let seconds_newtons = "Time (s),Thrust (N)\n0,0\n1,4.4482216152605\n2,0\n";
        let c = parse_thrust_csv(seconds_newtons, "a.csv").unwrap();
        assert!((c.points[1].thrust_lbf - 1.0).abs() < 1e-12);
        let semicolons = "t [ms]; F [N]\n0;0\n500;4,4482216152605\n1000;0\n";
        let c = parse_thrust_csv(semicolons, "b.csv").unwrap();
        assert_eq!(c.points[1].time_s, 0.5);
        assert!((c.points[1].thrust_lbf - 1.0).abs() < 1e-12);
        let tabs = "mass (g)\tthrust (kN)\ttime\n9\t0\t0\n8\t1\t0.1\n7\t0\t0.2\n";
        let c = parse_thrust_csv(tabs, "c.csv").unwrap();
        assert!((c.points[1].thrust_lbf - 1000.0 / NEWTONS_PER_LBF).abs() < 1e-9);
        assert_eq!(c.points[1].time_s, 0.1);
        let pounds = "# bench test\ntime_s,force_lbs\n0.2,10\n1,0\n";
        let c = parse_thrust_csv(pounds, "d.csv").unwrap();
        assert_eq!(c.points.len(), 3);
        assert_eq!(c.points[1].thrust_lbf, 10.0);
    }

    fn error(text: &str) -> ConvertError {
        parse_thrust_csv(text, "bad.csv").unwrap_err()
    }

    #[test]
    fn malformed_tables_name_file_and_line() {
        let cases = [
            (
                "0,1\n0.5\n1,0\n",
                Some(2),
                "expected 2 fields (time, thrust), found 1: \"0.5\"",
            ),
            (
                "Time (s),Thrust (N)\n0,1\n-0.5,1\n",
                Some(3),
                "time -0.5 is negative",
            ),
            ("0,1\n0.5,2\n0.5,1\n", Some(3), "does not increase"),
            ("0,1\n0.5,2\n0.4,1\n", Some(3), "does not increase"),
            ("0,1\n0.5,-2\n", Some(2), "thrust -2 is negative"),
            ("0,1\n0.5,NaN\n", Some(2), "not a finite number"),
            (
                "0,1\n0.5,abc\n",
                Some(2),
                "expected a number for thrust, found \"abc\"",
            ),
            ("0,1,2\n0.5,1,2\n", Some(1), "expected 2 fields"),
            ("Time (s),Thrust (N)\n", Some(1), "no thrust points"),
            (
                "\n# nothing\nTime (s),Thrust (N)\n\n",
                Some(3),
                "no thrust points",
            ),
            ("Time (min),Thrust (N)\n0,1\n", Some(1), "unknown time unit"),
            (
                "Time (s),Thrust (kgf)\n0,1\n",
                Some(1),
                "unknown thrust unit",
            ),
            (
                "Mach,Cd\n0.1,0.5\n",
                Some(1),
                "expected a header naming a time column",
            ),
            (
                "time,thrust,mass\n0,1,2\n1,0\n",
                Some(3),
                "expected 3 fields (time in field 1",
            ),
        ];
        for (text, line, message) in cases {
            let e = error(text);
            assert_eq!(e.line(), line, "{e}");
            assert_eq!(e.file(), Some("bad.csv"));
            assert!(e.to_string().contains(message), "{e}");
        }
        let empty = error("");
        assert_eq!(empty.line(), None);
        assert!(
            empty.to_string().starts_with("bad.csv: no thrust data"),
            "{empty}"
        );
    }
}
