//! Thrust curves: the one form every motor file format is converted to, the facts a file states
//! about its motor, and the checks of those facts against the curve itself.

use serde::Serialize;

use super::error::ConvertError;

/// One point of a thrust table, in SKYAERO's units: the deck's own type, so a converted curve
/// drops straight into a stage.
pub use crate::deck::ThrustPoint;

/// What a motor file says about its motor besides the curve, converted to English units.
///
/// Each field is `None` (or empty) when the format has no place for it or the file leaves it
/// out, so that a check never compares against a number nobody stated.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MotorFacts {
    /// Total impulse, lbf·s.
    pub total_impulse_lbf_s: Option<f64>,
    /// Burn time, s.
    pub burn_time_s: Option<f64>,
    /// Average thrust, lbf.
    pub average_thrust_lbf: Option<f64>,
    /// Peak thrust, lbf.
    pub peak_thrust_lbf: Option<f64>,
    /// Specific impulse, s (lbf·s of impulse per lb of propellant).
    pub specific_impulse_s: Option<f64>,
    /// Propellant weight, lb: SKYAERO's W_p, which the table burns exactly (model §5).
    pub propellant_weight_lb: Option<f64>,
    /// Loaded motor weight, lb.
    pub total_weight_lb: Option<f64>,
    /// Motor diameter, in.
    pub diameter_in: Option<f64>,
    /// Motor length, in.
    pub length_in: Option<f64>,
    /// Manufacturer as the file spells it.
    pub manufacturer: Option<String>,
    /// Available ejection delays as the file lists them, e.g. `["6", "10", "14"]`; `"P"` means
    /// plugged (no ejection charge).
    pub delays: Vec<String>,
}

/// A motor's thrust table with the facts its file states.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustCurve {
    /// Motor name as the file gives it (for a CSV table, the file's stem).
    pub motor_name: String,
    /// Points with strictly increasing times, the first at t = 0.
    pub points: Vec<ThrustPoint>,
    /// What the file states about the motor.
    pub stated: MotorFacts,
    /// Repairs made while reading (rows dropped, a ramp from t = 0 added) that a user should
    /// see; empty for a clean file.
    pub warnings: Vec<String>,
}

/// What the points themselves imply, to set beside [`MotorFacts`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurveSummary {
    /// Trapezoidal integral of thrust over time, lbf·s (what linear interpolation of the table,
    /// as SKYAERO does it, delivers).
    pub total_impulse_lbf_s: f64,
    /// Time of the last point, s: SKYAERO's thrust ends there.
    pub burn_time_s: f64,
    /// Time of the last point with nonzero thrust, s.
    pub last_thrust_time_s: f64,
    /// Total impulse over burn time, lbf.
    pub average_thrust_lbf: f64,
    /// Largest thrust of the table, lbf.
    pub peak_thrust_lbf: f64,
    /// Total impulse over the stated propellant weight, s; `None` without a stated weight.
    pub specific_impulse_s: Option<f64>,
}

/// Stated and integrated values further apart than this fraction are reported.
const DISCREPANCY_TOLERANCE: f64 = 0.01;

impl ThrustCurve {
    /// Integrates the table, so that what a file states can be checked against what SKYAERO
    /// will actually fly.
    pub fn integrated(&self) -> CurveSummary {
        let total_impulse_lbf_s: f64 = self
            .points
            .windows(2)
            .map(|pair| match pair {
                [a, b] => 0.5 * (a.thrust_lbf + b.thrust_lbf) * (b.time_s - a.time_s),
                _ => 0.0,
            })
            .sum();
        let burn_time_s = self.points.last().map_or(0.0, |p| p.time_s);
        let last_thrust_time_s = self
            .points
            .iter()
            .rev()
            .find(|p| p.thrust_lbf > 0.0)
            .map_or(0.0, |p| p.time_s);
        let average_thrust_lbf = if burn_time_s > 0.0 {
            total_impulse_lbf_s / burn_time_s
        } else {
            0.0
        };
        let peak_thrust_lbf = self.points.iter().map(|p| p.thrust_lbf).fold(0.0, f64::max);
        let specific_impulse_s = self
            .stated
            .propellant_weight_lb
            .filter(|w| *w > 0.0)
            .map(|w| total_impulse_lbf_s / w);
        CurveSummary {
            total_impulse_lbf_s,
            burn_time_s,
            last_thrust_time_s,
            average_thrust_lbf,
            peak_thrust_lbf,
            specific_impulse_s,
        }
    }

    /// One message for every stated quantity that differs from the integrated one by more than
    /// 1 %, giving both values with units: a file whose header disagrees with its own curve has
    /// an error in one of them, and the user should know which numbers SKYAERO will use.
    pub fn discrepancies(&self) -> Vec<String> {
        let curve = self.integrated();
        let stated = &self.stated;
        let pairs = [
            (
                "total impulse",
                stated.total_impulse_lbf_s,
                Some(curve.total_impulse_lbf_s),
                "lbf·s",
            ),
            (
                "burn time",
                stated.burn_time_s,
                Some(curve.burn_time_s),
                "s",
            ),
            (
                "average thrust",
                stated.average_thrust_lbf,
                Some(curve.average_thrust_lbf),
                "lbf",
            ),
            (
                "peak thrust",
                stated.peak_thrust_lbf,
                Some(curve.peak_thrust_lbf),
                "lbf",
            ),
            (
                "specific impulse",
                stated.specific_impulse_s,
                curve.specific_impulse_s,
                "s",
            ),
        ];
        pairs
            .into_iter()
            .filter_map(|(what, stated, integrated, unit)| {
                let (stated, integrated) = (stated?, integrated?);
                let scale = stated.abs().max(integrated.abs());
                let apart = if scale > 0.0 {
                    (stated - integrated).abs() / scale
                } else {
                    0.0
                };
                (apart > DISCREPANCY_TOLERANCE).then(|| {
                    format!(
                        "{}: {what} stated as {stated:.3} {unit}, but the curve gives \
                         {integrated:.3} {unit} ({:.1} % apart)",
                        self.motor_name,
                        apart * 100.0
                    )
                })
            })
            .collect()
    }
}

/// Collects a file's points in its own units, validating each as it comes so that the error can
/// name its line, and converts them to seconds and lbf.
///
/// Real test-stand and logger files are repaired where the intent is plain, each repair reported
/// once in the curve's warnings: an exact repeat of the previous row is dropped; a repeated time
/// with a different thrust keeps its first row, because SKYAERO's table needs strictly
/// increasing times (model §5: linear interpolation in time); a negative thrust (a load-cell
/// offset in the tail-off) becomes zero. A time that goes backwards is an error: the file is
/// out of order and no repair is obvious.
pub(super) struct PointsBuilder<'a> {
    source: &'a str,
    seconds_per_time_unit: f64,
    lbf_per_thrust_unit: f64,
    points: Vec<ThrustPoint>,
    previous: Option<(f64, f64, usize)>,
    exact_repeats: Vec<usize>,
    warnings: Vec<String>,
    negative: Vec<(usize, f64)>,
}

impl<'a> PointsBuilder<'a> {
    /// A builder for `source` whose times and thrusts are in the given units.
    pub fn new(source: &'a str, seconds_per_time_unit: f64, lbf_per_thrust_unit: f64) -> Self {
        Self {
            source,
            seconds_per_time_unit,
            lbf_per_thrust_unit,
            points: Vec::new(),
            previous: None,
            exact_repeats: Vec::new(),
            warnings: Vec::new(),
            negative: Vec::new(),
        }
    }

    /// Adds one point read on `line`, in the file's units.
    pub fn push(&mut self, time: f64, thrust: f64, line: usize) -> Result<(), ConvertError> {
        let fail = |message: String| Err(ConvertError::value(self.source, Some(line), message));
        if !time.is_finite() || !thrust.is_finite() {
            return fail(format!(
                "expected finite time and thrust, found {time} and {thrust}"
            ));
        }
        if time < 0.0 {
            return fail(format!("time {time} is negative"));
        }
        if let Some((previous, previous_thrust, previous_line)) = self.previous {
            if time == previous && thrust == previous_thrust {
                self.exact_repeats.push(line);
                return Ok(());
            }
            if time == previous {
                self.warnings.push(format!(
                    "line {line}: time {time} repeats line {previous_line} with thrust {thrust} \
                     instead of {previous_thrust}; line {previous_line} kept (SKYAERO's thrust \
                     table needs increasing times)"
                ));
                return Ok(());
            }
            if time < previous {
                return fail(format!(
                    "time {time} does not increase past {previous} (line {previous_line}); \
                     times must increase"
                ));
            }
        }
        self.previous = Some((time, thrust, line));
        if thrust < 0.0 {
            self.negative.push((line, thrust));
        }
        let point = ThrustPoint {
            time_s: time * self.seconds_per_time_unit,
            thrust_lbf: thrust.max(0.0) * self.lbf_per_thrust_unit,
        };
        if !point.time_s.is_finite() || !point.thrust_lbf.is_finite() {
            return fail(format!(
                "time {time:?} and thrust {thrust:?} become {:?} s and {:?} lbf, not finite \
                 numbers: the file's values are far beyond any real motor",
                point.time_s, point.thrust_lbf
            ));
        }
        self.points.push(point);
        Ok(())
    }

    /// The finished table of `motor`, whose header (or first line) is `line`, and the repairs
    /// made to it.
    ///
    /// A table whose first point comes after t = 0 gets a point (0, 0) in front: thrust rises
    /// from zero at ignition, as RASP files are read by OpenRocket and RocketPy. That ramp adds
    /// impulse the file does not hold, so the warnings say how much.
    pub fn finish(
        self,
        motor: &str,
        line: Option<usize>,
    ) -> Result<(Vec<ThrustPoint>, Vec<String>), ConvertError> {
        let fail = |message: String| Err(ConvertError::value(self.source, line, message));
        let mut points = self.points;
        let mut warnings = self.warnings;
        if let Some(first) = self.exact_repeats.first() {
            warnings.push(format!(
                "{} row(s) exactly repeating the row before them dropped (first on line {first})",
                self.exact_repeats.len()
            ));
        }
        if let Some(&(first, _)) = self.negative.first() {
            let lowest = self.negative.iter().map(|n| n.1).fold(0.0, f64::min);
            warnings.push(format!(
                "{} negative thrust value(s) set to 0 (first on line {first}, lowest {lowest} in \
                 the file's unit)",
                self.negative.len()
            ));
        }
        let Some(&first) = points.first() else {
            return fail(format!("motor {motor} has no thrust points"));
        };
        if first.time_s > 0.0 {
            points.insert(
                0,
                ThrustPoint {
                    time_s: 0.0,
                    thrust_lbf: 0.0,
                },
            );
            if first.thrust_lbf > 0.0 {
                warnings.push(format!(
                    "the curve starts at {} s; a point (0 s, 0 lbf) was put in front, which adds \
                     {:.3} lbf·s of impulse the file does not hold",
                    first.time_s,
                    0.5 * first.time_s * first.thrust_lbf
                ));
            }
        }
        if points.len() < 2 {
            return fail(format!(
                "motor {motor} has a single point at t = 0, which spans no time"
            ));
        }
        if points.iter().all(|p| p.thrust_lbf == 0.0) {
            return fail(format!("motor {motor} has zero thrust at every point"));
        }
        let impulse = points
            .windows(2)
            .map(|w| 0.5 * (w[1].time_s - w[0].time_s) * (w[0].thrust_lbf + w[1].thrust_lbf))
            .sum::<f64>();
        if !impulse.is_finite() {
            return fail(format!(
                "motor {motor}'s total impulse is not a finite number: its thrusts are far \
                 beyond any real motor"
            ));
        }
        Ok((points, warnings))
    }
}

/// Picks one motor from a file's curves.
///
/// Without a name the file must hold exactly one motor. With a name, an exact case-insensitive
/// match wins; failing that, a unique case-insensitive prefix (`"K1000T"` finds `"K1000T-P"`).
/// The error lists the available motors, so the user can correct the name.
pub fn select_motor(
    curves: Vec<ThrustCurve>,
    name: Option<&str>,
) -> Result<ThrustCurve, ConvertError> {
    let names: Vec<String> = curves.iter().map(|c| c.motor_name.clone()).collect();
    let mut chosen = match name {
        None => curves,
        Some(wanted) => {
            let wanted = wanted.to_lowercase();
            let (exact, others): (Vec<_>, Vec<_>) = curves
                .into_iter()
                .partition(|c| c.motor_name.to_lowercase() == wanted);
            if exact.is_empty() {
                others
                    .into_iter()
                    .filter(|c| c.motor_name.to_lowercase().starts_with(&wanted))
                    .collect()
            } else {
                exact
            }
        }
    };
    let count = chosen.len();
    match chosen.pop() {
        Some(curve) if count == 1 => Ok(curve),
        _ => Err(ConvertError::Selection {
            message: match name {
                None => format!("the file holds {count} motors; name one"),
                Some(wanted) if count == 0 => format!("no motor is named {wanted:?}"),
                Some(wanted) => format!("{wanted:?} matches {count} motors"),
            },
            available: names,
        }),
    }
}

/// The table as CSV with header `time_s,thrust_lbf`, for pasting into or checking against a
/// workbook's thrust table.
pub fn thrust_table_csv(curve: &ThrustCurve) -> String {
    let mut out = String::from("time_s,thrust_lbf\n");
    for p in &curve.points {
        out.push_str(&format!(
            "{},{}\n",
            super::table::shortest(p.time_s),
            super::table::shortest(p.thrust_lbf)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(name: &str, points: &[(f64, f64)]) -> ThrustCurve {
        ThrustCurve {
            motor_name: name.to_owned(),
            points: points
                .iter()
                .map(|&(time_s, thrust_lbf)| ThrustPoint { time_s, thrust_lbf })
                .collect(),
            stated: MotorFacts::default(),
            warnings: Vec::new(),
        }
    }

    #[test]
    fn integrates_a_triangle() {
        let mut c = curve("T", &[(0.0, 0.0), (1.0, 10.0), (2.0, 0.0), (3.0, 0.0)]);
        c.stated.propellant_weight_lb = Some(0.05);
        let s = c.integrated();
        assert_eq!(s.total_impulse_lbf_s, 10.0);
        assert_eq!(s.burn_time_s, 3.0);
        assert_eq!(s.last_thrust_time_s, 1.0);
        assert!((s.average_thrust_lbf - 10.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.peak_thrust_lbf, 10.0);
        assert!((s.specific_impulse_s.unwrap() - 200.0).abs() < 1e-9);
    }

    #[test]
    fn reports_only_disagreements_beyond_one_percent() {
        let mut c = curve("T", &[(0.0, 0.0), (1.0, 10.0), (2.0, 0.0)]);
        c.stated.total_impulse_lbf_s = Some(10.05);
        c.stated.peak_thrust_lbf = Some(11.0);
        let found = c.discrepancies();
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].contains("peak thrust stated as 11.000 lbf"),
            "{}",
            found[0]
        );
        assert!(found[0].contains("10.000 lbf"), "{}", found[0]);
    }

    #[test]
    fn empty_curves_summarise_without_panicking() {
        let s = curve("E", &[]).integrated();
        assert_eq!(s.total_impulse_lbf_s, 0.0);
        assert_eq!(s.average_thrust_lbf, 0.0);
    }

    #[test]
    fn builder_rejects_bad_points_with_their_line() {
        let mut b = PointsBuilder::new("f.csv", 1.0, 1.0);
        b.push(0.5, 1.0, 3).unwrap();
        let e = b.push(0.4, 1.0, 4).unwrap_err();
        assert_eq!(e.line(), Some(4));
        assert!(
            e.to_string()
                .starts_with("f.csv:4: time 0.4 does not increase past 0.5 (line 3)"),
            "{e}"
        );
        assert!(b.push(-1.0, 1.0, 5).is_err());
        assert!(b.push(f64::NAN, 1.0, 7).is_err());
        let (points, warnings) = b.finish("M", Some(1)).unwrap();
        assert_eq!(points[0].time_s, 0.0);
        // The ramp (0, 0) → (0.5 s, 1 lbf) adds ½·0.5·1 lbf·s.
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("adds 0.250 lbf·s"), "{warnings:?}");
    }

    #[test]
    fn builder_repairs_repeats_and_negative_tails_and_says_so() {
        let mut b = PointsBuilder::new("f.csv", 1.0, 2.0);
        b.push(0.0, 1.0, 1).unwrap();
        b.push(1.0, 3.0, 2).unwrap();
        b.push(1.0, 3.0, 3).unwrap();
        b.push(1.0, 3.0, 4).unwrap();
        b.push(2.0, 5.0, 5).unwrap();
        b.push(2.0, 4.0, 6).unwrap();
        b.push(3.0, -0.5, 7).unwrap();
        let (points, warnings) = b.finish("M", None).unwrap();
        let got: Vec<(f64, f64)> = points.iter().map(|p| (p.time_s, p.thrust_lbf)).collect();
        assert_eq!(got, [(0.0, 2.0), (1.0, 6.0), (2.0, 10.0), (3.0, 0.0)]);
        assert_eq!(warnings.len(), 3, "{warnings:?}");
        assert!(
            warnings[0].starts_with("line 6: time 2 repeats line 5"),
            "{warnings:?}"
        );
        assert!(warnings[0].contains("line 5 kept"), "{warnings:?}");
        assert!(
            warnings[1].starts_with(
                "2 row(s) exactly repeating the row before them dropped (first on line 3)"
            ),
            "{warnings:?}"
        );
        assert!(
            warnings[2].contains("1 negative thrust value(s) set to 0"),
            "{warnings:?}"
        );
    }

    #[test]
    fn builder_rejects_empty_and_degenerate_tables() {
        let empty = PointsBuilder::new("f", 1.0, 1.0).finish("M", Some(2));
        assert_eq!(empty.unwrap_err().line(), Some(2));
        let mut single = PointsBuilder::new("f", 1.0, 1.0);
        single.push(0.0, 5.0, 1).unwrap();
        assert!(single.finish("M", None).is_err());
        let mut zero = PointsBuilder::new("f", 1.0, 1.0);
        zero.push(1.0, 0.0, 1).unwrap();
        assert!(zero.finish("M", None).is_err());
    }

    #[test]
    fn selects_by_exact_name_then_unique_prefix() {
        let curves = || {
            vec![
                curve("K1000T-P", &[]),
                curve("K1000T", &[]),
                curve("L1940X", &[]),
            ]
        };
        assert_eq!(
            select_motor(curves(), Some("k1000t")).unwrap().motor_name,
            "K1000T"
        );
        assert_eq!(
            select_motor(curves(), Some("l19")).unwrap().motor_name,
            "L1940X"
        );
        let e = select_motor(curves(), Some("M")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "no motor is named \"M\"; available motors: K1000T-P, K1000T, L1940X"
        );
        let e = select_motor(curves(), Some("K1")).unwrap_err();
        assert!(e.to_string().starts_with("\"K1\" matches 2 motors"), "{e}");
        assert!(select_motor(curves(), None).is_err());
        assert_eq!(
            select_motor(vec![curve("X", &[])], None)
                .unwrap()
                .motor_name,
            "X"
        );
    }

    #[test]
    fn writes_the_table_with_its_header() {
        let c = curve("T", &[(0.0, 0.0), (0.5, 12.25)]);
        assert_eq!(thrust_table_csv(&c), "time_s,thrust_lbf\n0,0\n0.5,12.25\n");
    }
}
