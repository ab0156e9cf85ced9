//! RASP `.eng` motor files, the format ThrustCurve.org, OpenRocket and RocketPy share.
//!
//! ```text
//! ; comment lines start with a semicolon
//! M1939W 98 732 0 5.656 8.98822 AT      <- name diameter_mm length_mm delays propellant_kg total_kg manufacturer
//!    0.134 1905.185                     <- time_s thrust_N, one pair a line
//!    ...
//! ```
//!
//! A file may hold several motors: a header line after data starts the next one.

use super::error::ConvertError;
use super::thrust::{MotorFacts, PointsBuilder, ThrustCurve};
use super::units::{KILOGRAMS_PER_LB, MILLIMETRES_PER_INCH, NEWTONS_PER_LBF};

/// What a header line must look like, quoted in errors.
const HEADER_SHAPE: &str =
    "\"name diameter_mm length_mm delays propellant_kg total_kg manufacturer\"";

/// Reads every motor of a RASP `.eng` file; `source` names the file in errors.
///
/// Thrust is converted from N to lbf and weights from kg to lb; a curve whose first point is
/// after t = 0 starts from (0, 0). The format states no total impulse, burn time or thrust
/// summary, so only the header's weights, dimensions, delays and manufacturer are
/// [`ThrustCurve::stated`]. The delays field is split at `-` (`6-10-14`); `0` and `P` (plugged)
/// are kept as written. Text after a `;` on any line is a comment.
///
/// A file of bare `time thrust` pairs without a header line (as RocketPy and OpenRocket accept)
/// is one motor named after the file's stem, with nothing stated about it; a warning says so,
/// because its propellant weight must then come from elsewhere.
pub fn parse_eng(text: &str, source: &str) -> Result<Vec<ThrustCurve>, ConvertError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut motors = Vec::new();
    let mut current: Option<Motor> = None;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split(';').next().unwrap_or("");
        let tokens: Vec<&str> = content.split_whitespace().collect();
        let Some(first) = tokens.first() else {
            continue;
        };
        if first.parse::<f64>().is_err() {
            if let Some(motor) = current.take() {
                motors.push(motor.finish()?);
            }
            current = Some(Motor::from_header(&tokens, source, line)?);
            continue;
        }
        if current.is_none() && motors.is_empty() {
            current = Some(Motor::headerless(source, line));
        }
        let Some(motor) = current.as_mut() else {
            return Err(ConvertError::syntax(
                source,
                Some(line),
                format!("expected a motor header line {HEADER_SHAPE} before the thrust data"),
            ));
        };
        let [time, thrust] = tokens.as_slice() else {
            return Err(ConvertError::syntax(
                source,
                Some(line),
                format!(
                    "expected a \"time thrust\" pair, found {:?}",
                    content.trim()
                ),
            ));
        };
        let time = number(time, "time", source, line)?;
        let thrust = number(thrust, "thrust", source, line)?;
        motor.points.push(time, thrust, line)?;
    }
    match current {
        Some(motor) => motors.push(motor.finish()?),
        None => {
            return Err(ConvertError::value(
                source,
                None,
                format!("no motor found: expected a header line {HEADER_SHAPE} and thrust data"),
            ))
        }
    }
    Ok(motors)
}

/// A motor whose header has been read and whose points are being collected.
struct Motor<'a> {
    curve: ThrustCurve,
    points: PointsBuilder<'a>,
    line: usize,
}

impl<'a> Motor<'a> {
    fn from_header(tokens: &[&str], source: &'a str, line: usize) -> Result<Self, ConvertError> {
        let [name, diameter, length, delays, propellant, total, manufacturer @ ..] = tokens else {
            return Err(ConvertError::syntax(
                source,
                Some(line),
                format!(
                    "expected a motor header {HEADER_SHAPE}, found {:?}",
                    tokens.join(" ")
                ),
            ));
        };
        let size = |token: &str, what: &str| -> Result<f64, ConvertError> {
            let value = number(token, what, source, line)?;
            if !value.is_finite() || value < 0.0 {
                return Err(ConvertError::value(
                    source,
                    Some(line),
                    format!("{what} is {value}; expected a finite number, not negative"),
                ));
            }
            Ok(value)
        };
        let stated = MotorFacts {
            diameter_in: Some(size(diameter, "diameter (mm)")? / MILLIMETRES_PER_INCH),
            length_in: Some(size(length, "length (mm)")? / MILLIMETRES_PER_INCH),
            propellant_weight_lb: Some(
                size(propellant, "propellant weight (kg)")? / KILOGRAMS_PER_LB,
            ),
            total_weight_lb: Some(size(total, "total weight (kg)")? / KILOGRAMS_PER_LB),
            manufacturer: (!manufacturer.is_empty()).then(|| manufacturer.join(" ")),
            delays: delays.split('-').map(str::to_owned).collect(),
            ..MotorFacts::default()
        };
        Ok(Self {
            curve: ThrustCurve {
                motor_name: (*name).to_owned(),
                points: Vec::new(),
                stated,
                warnings: Vec::new(),
            },
            points: PointsBuilder::new(source, 1.0, 1.0 / NEWTONS_PER_LBF),
            line,
        })
    }

    /// A motor without a header line, its data starting on `line`.
    fn headerless(source: &'a str, line: usize) -> Self {
        let name = std::path::Path::new(source)
            .file_stem()
            .and_then(|stem| stem.to_str())
            .unwrap_or(source)
            .to_owned();
        Self {
            curve: ThrustCurve {
                warnings: vec![format!(
                    "no motor header line: the motor is named {name:?} after the file, and no \
                     propellant weight, size or maker is stated"
                )],
                motor_name: name,
                points: Vec::new(),
                stated: MotorFacts::default(),
            },
            points: PointsBuilder::new(source, 1.0, 1.0 / NEWTONS_PER_LBF),
            line,
        }
    }

    fn finish(self) -> Result<ThrustCurve, ConvertError> {
        let (points, repairs) = self
            .points
            .finish(&self.curve.motor_name, Some(self.line))?;
        let mut warnings = self.curve.warnings;
        warnings.extend(repairs);
        Ok(ThrustCurve {
            points,
            warnings,
            ..self.curve
        })
    }
}

fn number(token: &str, what: &str, source: &str, line: usize) -> Result<f64, ConvertError> {
    token.parse().map_err(|_| {
        ConvertError::syntax(
            source,
            Some(line),
            format!("expected a number for {what}, found {token:?}"),
        )
    })
}

#[cfg(test)]
mod tests;
