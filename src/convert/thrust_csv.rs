//! Thrust tables as CSV: a time column and a thrust column, with units in an optional header.

use std::path::Path;

use super::error::ConvertError;
use super::table::{Row, Table};
use super::template::{template_header, TemplateColumn};
use super::thrust::{MotorFacts, PointsBuilder, ThrustCurve};
use super::units::{ForceUnit, ThrustUnits, TimeUnit};

/// Reads a thrust table from delimited text; `source` names the file in errors, and its stem
/// names the motor.
///
/// The delimiter (comma, semicolon or tab) is sniffed from the first non-comment line. A first
/// line that does not start with a number is a header. It names a time column (`time`, `t`) and
/// a thrust column (`thrust`, `force`, `f`), each optionally with a unit in brackets or after an
/// underscore, comma or blank — `Time (s),Thrust (N)`, `time_ms,thrust_lbf`, `t [ms]; F [N]`;
/// other columns are ignored. The template's own headers (`Time, s`, `Sea Level/Vacuum Thrust
/// Input, lbs`; its computed columns skipped) are read too, so a table taken from a workbook
/// with `--from` round-trips. Header words are hints, not requirements: a two-column header
/// that does not name both quantities (`date,thrust`) is time, then thrust, like a table
/// without a header (which must have exactly two columns).
///
/// Units are never guessed. Time units are s or ms; thrust units N, kN, lbf or kgf (see
/// [`ForceUnit::from_word`]). A column whose header states no unit, and every column of a
/// table without a header, takes its unit from `units` (the CLI's `--unit` and `--time-unit`);
/// without one the table is refused, naming the options. A unit in `units` that contradicts the
/// header's is an error. Lines starting with `#` are comments. Rows are repaired and reported
/// as [`ThrustCurve::warnings`] (see the builder's rules: exact repeats dropped, a repeated time
/// keeps its first row, negative thrust set to 0, a ramp from (0, 0) when the curve starts late).
pub fn parse_thrust_csv(
    text: &str,
    source: &str,
    units: &ThrustUnits,
) -> Result<ThrustCurve, ConvertError> {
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
    let (header, data) = if table.starts_with_number(first) {
        (None, table.rows.as_slice())
    } else {
        (Some(first), table.rows.get(1..).unwrap_or_default())
    };
    let columns = Columns::find(header, first, units, source)?;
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
    let (points, warnings) = points.finish(&motor_name, Some(first.line))?;
    Ok(ThrustCurve {
        points,
        motor_name,
        stated: MotorFacts::default(),
        warnings,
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

/// What one header cell names.
#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    Time(Option<TimeUnit>),
    Thrust(Option<ForceUnit>),
}

impl Columns {
    /// The columns of a table whose header row is `header` (`None`: no header, `first` is the
    /// first data row).
    fn find(
        header: Option<&Row>,
        first: &Row,
        units: &ThrustUnits,
        source: &str,
    ) -> Result<Self, ConvertError> {
        let (width, time, thrust) = match header {
            None => {
                if first.fields.len() != 2 {
                    return Err(ConvertError::syntax(
                        source,
                        Some(first.line),
                        format!(
                            "expected 2 fields (time, thrust) in a table without a header, \
                             found {}: {:?}",
                            first.fields.len(),
                            first.fields.join(",")
                        ),
                    ));
                }
                (2, (0, None), (1, None))
            }
            Some(header) => Self::from_header(header, source)?,
        };
        let line = header.map_or(first.line, |h| h.line);
        let time_unit = resolve(time.1, units.time, "time", "--time-unit", source, line)?;
        let thrust_unit = resolve(thrust.1, units.thrust, "thrust", "--unit", source, line)?;
        match (time_unit, thrust_unit) {
            (Some(t), Some(f)) => Ok(Self {
                width,
                time: time.0,
                thrust: thrust.0,
                seconds_per_unit: t.seconds_per_unit(),
                lbf_per_unit: f.lbf_per_unit(),
            }),
            (t, f) => {
                let mut missing = Vec::new();
                if f.is_none() {
                    missing.push("the thrust unit with --unit N|kN|lbf|kgf");
                }
                if t.is_none() {
                    missing.push("the time unit with --time-unit s|ms");
                }
                let what = match header {
                    Some(h) => format!("the header {:?} states no unit", h.fields.join(",")),
                    None => "the table has no header stating units".to_owned(),
                };
                Err(ConvertError::syntax(
                    source,
                    Some(line),
                    format!(
                        "{what}, and units are never guessed: give {}",
                        missing.join(" and ")
                    ),
                ))
            }
        }
    }

    /// Width, (time column, unit) and (thrust column, unit) from a header row.
    #[allow(clippy::type_complexity)]
    fn from_header(
        header: &Row,
        source: &str,
    ) -> Result<(usize, (usize, Option<TimeUnit>), (usize, Option<ForceUnit>)), ConvertError> {
        let mut time = None;
        let mut thrust = None;
        let template = template_header("thrust", &header.fields);
        for (index, cell) in header.fields.iter().enumerate() {
            let parsed = match template.as_ref().map(|t| t[index]) {
                Some(Some(TemplateColumn::Input("time_s"))) => {
                    Some(Quantity::Time(Some(TimeUnit::Second)))
                }
                Some(Some(TemplateColumn::Input(_))) => {
                    Some(Quantity::Thrust(Some(ForceUnit::PoundForce)))
                }
                Some(_) => None,
                None => header_cell(cell)
                    .map_err(|message| ConvertError::syntax(source, Some(header.line), message))?,
            };
            match parsed {
                Some(Quantity::Time(unit)) if time.is_none() => time = Some((index, unit)),
                Some(Quantity::Thrust(unit)) if thrust.is_none() => thrust = Some((index, unit)),
                _ => {}
            }
        }
        let width = header.fields.len();
        match (time, thrust) {
            (Some(time), Some(thrust)) => Ok((width, time, thrust)),
            // Header words are hints: two columns are time, then thrust, whatever their names.
            _ if width == 2 => {
                let unit = |index: usize| header.fields.get(index).and_then(|c| bracketed_unit(c));
                let time_unit = time.map_or_else(|| unit(0).and_then(TimeUnit::from_word), |t| t.1);
                let thrust_unit =
                    thrust.map_or_else(|| unit(1).and_then(ForceUnit::from_word), |t| t.1);
                Ok((2, (0, time_unit), (1, thrust_unit)))
            }
            _ => Err(ConvertError::syntax(
                source,
                Some(header.line),
                format!(
                    "expected a header naming a time column and a thrust column \
                     (e.g. \"Time (s),Thrust (N)\"), found {:?}",
                    header.fields.join(",")
                ),
            )),
        }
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

/// The unit of one quantity: the header's, else the one given; both given and different is an
/// error, since one of them is wrong.
fn resolve<U: Copy + PartialEq + std::fmt::Debug>(
    from_header: Option<U>,
    given: Option<U>,
    what: &str,
    option: &str,
    source: &str,
    line: usize,
) -> Result<Option<U>, ConvertError> {
    match (from_header, given) {
        (Some(h), Some(g)) if h != g => Err(ConvertError::syntax(
            source,
            Some(line),
            format!("the header states the {what} unit {h:?} but {option} gives {g:?}"),
        )),
        (h, g) => Ok(h.or(g)),
    }
}

/// The word inside the last brackets of a cell (`"Zeit [s]"` → `"s"`).
fn bracketed_unit(cell: &str) -> Option<&str> {
    let close = cell.rfind([')', ']'])?;
    let open = cell[..close].rfind(['(', '['])?;
    Some(cell[open + 1..close].trim())
}

/// The quantity a header cell names and its unit, if it states one; `None` for a column that is
/// neither; an error for a time or thrust column whose unit is unknown.
fn header_cell(cell: &str) -> Result<Option<Quantity>, String> {
    let lower = cell.to_lowercase();
    let mut tokens = lower
        .split(|c: char| !c.is_alphanumeric())
        .filter(|token| !token.is_empty())
        .peekable();
    let names: &[&str] = &["time", "t", "thrust", "force", "f"];
    let is_time = match tokens.next() {
        Some("time" | "t") => true,
        Some("thrust" | "force" | "f") => false,
        _ => return Ok(None),
    };
    while tokens.next_if(|token| names.contains(token)).is_some() {}
    let unit: Vec<&str> = tokens.collect();
    match (is_time, unit.as_slice()) {
        (true, []) => Ok(Some(Quantity::Time(None))),
        (false, []) => Ok(Some(Quantity::Thrust(None))),
        (true, [word]) if TimeUnit::from_word(word).is_some() => {
            Ok(Some(Quantity::Time(TimeUnit::from_word(word))))
        }
        (false, [word]) if ForceUnit::from_word(word).is_some() => {
            Ok(Some(Quantity::Thrust(ForceUnit::from_word(word))))
        }
        (true, _) => Err(format!(
            "unknown time unit in header {cell:?}: expected s or ms"
        )),
        (false, _) => Err(format!(
            "unknown thrust unit in header {cell:?}: expected N, kN, lbf or kgf"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::super::units::NEWTONS_PER_LBF;
    use super::*;

    const NONE: ThrustUnits = ThrustUnits {
        time: None,
        thrust: None,
    };

    fn parse(text: &str, units: &ThrustUnits) -> ThrustCurve {
        parse_thrust_csv(text, "t.csv", units).unwrap()
    }

    #[test]
    fn headerless_keron_curve_needs_its_units_and_converts_with_them() {
        let text = include_str!("../../tests/data/keron_thrust_curve.csv");
        let e = parse_thrust_csv(text, "keron.csv", &NONE).unwrap_err();
        assert_eq!(e.line(), Some(1));
        assert!(e.to_string().contains("--unit N|kN|lbf|kgf"), "{e}");
        assert!(e.to_string().contains("--time-unit s|ms"), "{e}");
        let curve = parse_thrust_csv(
            text,
            "tests/data/keron_thrust_curve.csv",
            &ThrustUnits::SECONDS_NEWTONS,
        )
        .unwrap();
        assert_eq!(curve.motor_name, "keron_thrust_curve");
        assert_eq!(curve.points.len(), 239);
        assert_eq!(curve.points[0].time_s, 0.0);
        assert!((curve.points[0].thrust_lbf - 3.8 / NEWTONS_PER_LBF).abs() < 1e-12);
        assert_eq!(curve.points[238].time_s, 5.274);
        assert!(curve.discrepancies().is_empty());
        assert!(curve.warnings.is_empty(), "{:?}", curve.warnings);
        // flights.json: RocketPy integrates the same file to 1415.154 N·s.
        let impulse_n_s = curve.integrated().total_impulse_lbf_s * NEWTONS_PER_LBF;
        assert!((impulse_n_s - 1415.154).abs() < 0.01, "{impulse_n_s}");
    }

    #[test]
    fn the_mandioca_curve_has_a_negative_tail_set_to_zero() {
        // Projeto Jupiter's Mandioca static fire: five negative samples in the tail-off.
        let text = include_str!("../../tests/data/mandioca_thrust_curve.csv");
        let curve = parse(text, &ThrustUnits::SECONDS_NEWTONS);
        assert_eq!(curve.points.len(), 262);
        assert!(curve.points.iter().all(|p| p.thrust_lbf >= 0.0));
        assert_eq!(curve.warnings.len(), 1, "{:?}", curve.warnings);
        assert!(
            curve.warnings[0].starts_with("5 negative thrust value(s) set to 0"),
            "{:?}",
            curve.warnings
        );
    }

    #[test]
    fn a_kilogram_force_unit_is_exact() {
        let c = parse(
            "0,0\n1,10\n2,0\n",
            &ThrustUnits {
                time: Some(TimeUnit::Second),
                thrust: Some(ForceUnit::KilogramForce),
            },
        );
        // 10 kgf = 98.0665 N.
        assert!((c.points[1].thrust_lbf - 98.0665 / NEWTONS_PER_LBF).abs() < 1e-12);
    }

    #[test]
    fn milliseconds_and_pounds_in_the_header_convert() {
        let text = include_str!("../../tests/data/convert/thrust_ms_lbf.csv");
        let curve = parse_thrust_csv(text, "thrust_ms_lbf.csv", &NONE).unwrap();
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
        let c = parse(seconds_newtons, &NONE);
        assert!((c.points[1].thrust_lbf - 1.0).abs() < 1e-12);
        let semicolons = "t [ms]; F [N]\n0;0\n500;4,4482216152605\n1000;0\n";
        let c = parse(semicolons, &NONE);
        assert_eq!(c.points[1].time_s, 0.5);
        assert!((c.points[1].thrust_lbf - 1.0).abs() < 1e-12);
        let tabs = "mass (g)\tthrust (kN)\ttime (s)\n9\t0\t0\n8\t1\t0.1\n7\t0\t0.2\n";
        let c = parse(tabs, &NONE);
        assert!((c.points[1].thrust_lbf - 1000.0 / NEWTONS_PER_LBF).abs() < 1e-9);
        assert_eq!(c.points[1].time_s, 0.1);
        let pounds = "# bench test\ntime_s,force_lbs\n0.2,10\n1,0\n";
        let c = parse(pounds, &NONE);
        assert_eq!(c.points.len(), 3);
        assert_eq!(c.points[1].thrust_lbf, 10.0);
    }

    #[test]
    fn header_words_are_hints_and_a_missing_unit_names_the_options() {
        // A `date,thrust` header: the first column is time whatever its name.
        let text = "date,thrust\n0,0\n1,100\n2,0\n";
        let e = parse_thrust_csv(text, "d.csv", &NONE).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("d.csv:1: the header \"date,thrust\" states no unit"),
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("--unit N|kN|lbf|kgf and the time unit with --time-unit s|ms"),
            "{e}"
        );
        let c = parse(
            text,
            &ThrustUnits {
                time: Some(TimeUnit::Second),
                thrust: Some(ForceUnit::PoundForce),
            },
        );
        assert_eq!(c.points[1].thrust_lbf, 100.0);
        // `time,thrust` without units: refused too (it was read as newtons).
        let e = parse_thrust_csv("time,thrust\n0,100\n1,0\n", "u.csv", &NONE).unwrap_err();
        assert!(e.to_string().contains("units are never guessed"), "{e}");
        // Only the missing unit is asked for.
        let e = parse_thrust_csv("time (s),thrust\n0,100\n1,0\n", "u.csv", &NONE).unwrap_err();
        assert!(e.to_string().contains("--unit"), "{e}");
        assert!(!e.to_string().contains("--time-unit"), "{e}");
        // Units in brackets of unnamed columns count.
        let c = parse("Zeit [ms],Schub [N]\n0,0\n500,4.4482216152605\n", &NONE);
        assert_eq!(c.points[1].time_s, 0.5);
        // A given unit that contradicts the header is an error.
        let e = parse_thrust_csv(
            "Time (s),Thrust (N)\n0,1\n1,0\n",
            "c.csv",
            &ThrustUnits {
                time: None,
                thrust: Some(ForceUnit::PoundForce),
            },
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("states the thrust unit Newton but --unit gives PoundForce"),
            "{e}"
        );
    }

    #[test]
    fn the_templates_own_thrust_table_round_trips() {
        // What `--from 'Input!Q21:S48'` gives: the computed Time+ignition column between the
        // inputs, and blank spare rows below.
        let text = "\"Time, s\",Time+ignition,\"Sea Level/Vacuum Thrust Input, lbs\"\n\
                    0,0,0\n0.134,0.134,428.3026\n6.95,6.95,0\n,,\n,,\n";
        let c = parse(text, &NONE);
        let got: Vec<(f64, f64)> = c.points.iter().map(|p| (p.time_s, p.thrust_lbf)).collect();
        assert_eq!(got, [(0.0, 0.0), (0.134, 428.3026), (6.95, 0.0)]);
    }

    #[test]
    fn an_exact_repeated_row_is_dropped_with_one_warning() {
        // A logger that wrote one sample twice: the copy is dropped, not an increasing-time error.
        let c = parse("Time (s),Thrust (N)\n0,0\n1.015,20\n1.015,20\n2,0\n", &NONE);
        assert_eq!(c.points.len(), 3);
        assert_eq!(c.warnings.len(), 1);
        assert!(
            c.warnings[0].contains("first on line 4"),
            "{:?}",
            c.warnings
        );
    }

    fn error(text: &str) -> ConvertError {
        parse_thrust_csv(text, "bad.csv", &ThrustUnits::SECONDS_NEWTONS).unwrap_err()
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
            ("0,1\n0.5,2\n0.4,1\n", Some(3), "does not increase"),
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
                "Time (s),Thrust (kgs)\n0,1\n",
                Some(1),
                "unknown thrust unit",
            ),
            (
                "Mach,Cd,Cp\n0.1,0.5,0\n",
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
