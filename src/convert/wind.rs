//! Wind profiles from the sources users have (model §9, manual §2.2): a CSV table of altitude,
//! speed and meteorological direction, and a radiosonde sounding in the University of Wyoming
//! TEXT:LIST layout. Both become SKYAERO's wind table: altitude above ground (ft) against the
//! N–S and E–W components (ft/s) of the velocity the air moves *towards* (manual Figure 3b).
//!
//! Meteorological directions say where the wind comes *from*: a 270° wind blows from the west,
//! towards the east, so its E–W component is positive. The conversion is
//! `north = −speed·cos(from)`, `east = −speed·sin(from)`.

use super::error::ConvertError;
use super::table::{Row, Table};
use crate::deck::WindPoint;
use crate::label::squash_name;

/// Metres in one foot (exact by definition).
pub const METRES_PER_FOOT: f64 = 0.3048;
/// Metres per second in one knot (1852 m per hour, exact).
pub const MPS_PER_KNOT: f64 = 1852.0 / 3600.0;
/// Metres per second in one statute mile per hour (exact).
pub const MPS_PER_MPH: f64 = 0.447_04;

/// A speed unit of a wind source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedUnit {
    /// Knots (radiosondes, aviation reports).
    Kt,
    /// Metres per second.
    Mps,
    /// Feet per second (SKYAERO's own unit).
    Fps,
    /// Statute miles per hour.
    Mph,
}

impl SpeedUnit {
    /// The factor that turns a speed in this unit into ft/s.
    pub fn to_fps(self) -> f64 {
        match self {
            SpeedUnit::Kt => MPS_PER_KNOT / METRES_PER_FOOT,
            SpeedUnit::Mps => 1.0 / METRES_PER_FOOT,
            SpeedUnit::Fps => 1.0,
            SpeedUnit::Mph => MPS_PER_MPH / METRES_PER_FOOT,
        }
    }
}

/// An altitude unit of a wind source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AltitudeUnit {
    /// Metres.
    M,
    /// Feet.
    Ft,
}

impl AltitudeUnit {
    /// The factor that turns an altitude in this unit into ft.
    pub fn to_ft(self) -> f64 {
        match self {
            AltitudeUnit::M => 1.0 / METRES_PER_FOOT,
            AltitudeUnit::Ft => 1.0,
        }
    }
}

impl std::str::FromStr for SpeedUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "kt" | "kts" | "knot" | "knots" => Ok(SpeedUnit::Kt),
            "mps" | "m/s" => Ok(SpeedUnit::Mps),
            "fps" | "ft/s" => Ok(SpeedUnit::Fps),
            "mph" => Ok(SpeedUnit::Mph),
            _ => Err(format!(
                "unknown speed unit {s:?}: expected kt, mps, fps or mph"
            )),
        }
    }
}

impl std::str::FromStr for AltitudeUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "m" | "metres" | "meters" => Ok(AltitudeUnit::M),
            "ft" | "feet" => Ok(AltitudeUnit::Ft),
            _ => Err(format!("unknown altitude unit {s:?}: expected m or ft")),
        }
    }
}

/// What the altitudes of a source are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AltitudeDatum {
    /// Above ground level at the launch site: SKYAERO's wind table is AGL (model §9).
    Agl,
    /// Above mean sea level; the site altitude (ft MSL) is subtracted.
    Msl {
        /// The ground altitude the wind table is measured from, ft MSL (the desired impact
        /// altitude of the deck).
        site_altitude_ft: f64,
    },
}

/// How to read a wind CSV whose header does not state its units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindCsvOptions {
    /// Speed unit when the speed column's header names none (a header unit wins otherwise).
    pub speed_unit: Option<SpeedUnit>,
    /// Altitude unit when the altitude column's header names none.
    pub altitude_unit: Option<AltitudeUnit>,
    /// Altitude datum.
    pub datum: AltitudeDatum,
}

/// A converted wind table and what the user should know about it.
#[derive(Debug, Clone, PartialEq)]
pub struct WindTable {
    /// The table, ascending altitude AGL, no repeated altitude.
    pub points: Vec<WindPoint>,
    /// Rows dropped (below ground, missing values, repeated altitudes) and assumptions made.
    pub warnings: Vec<String>,
}

/// N–S and E–W components (ft/s) of a wind of `speed_fps` coming from `from_deg` (clockwise
/// from north, meteorological convention).
pub fn components_from(speed_fps: f64, from_deg: f64) -> (f64, f64) {
    let (s, c) = from_deg.to_radians().sin_cos();
    (-speed_fps * c, -speed_fps * s)
}

/// A unit named in a header cell: "(m)", "[kt]", "_ft", " m/s", "knots".
fn header_unit(cell: &str) -> Option<&'static str> {
    let lower = cell.to_ascii_lowercase();
    let tokens: Vec<&str> = lower
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '/'))
        .filter(|t| !t.is_empty())
        .collect();
    // The last token that names a unit: "wind speed (knots)", "altitude_m".
    tokens.iter().rev().find_map(|t| {
        Some(match *t {
            "kt" | "kts" | "knot" | "knots" | "sknt" => "kt",
            "m/s" | "ms" | "mps" => "mps",
            "ft/s" | "fps" => "fps",
            "mph" => "mph",
            "m" | "meter" | "meters" | "metre" | "metres" => "m",
            "ft" | "feet" | "foot" => "ft",
            _ => return None,
        })
    })
}

/// Column roles of a wind CSV found by header names.
struct Columns {
    altitude: usize,
    speed: usize,
    direction: usize,
}

fn find_columns(header: &Row, source: &str) -> Result<Columns, ConvertError> {
    let names: Vec<String> = header
        .fields
        .iter()
        .map(|f| {
            // "altitude_m" → "altitude": drop a trailing unit after an underscore.
            let base = f.split('_').next().unwrap_or(f);
            squash_name(base)
        })
        .collect();
    let find = |keys: &[&str]| {
        names
            .iter()
            .position(|n| keys.iter().any(|k| n == k || n.starts_with(k)))
    };
    let altitude = find(&["altitude", "height", "alt", "hght", "z"]);
    let speed = find(&["speed", "windspeed", "wspd", "sknt", "spd", "ws"]);
    let direction = find(&["direction", "winddirection", "dir", "drct", "wdir", "wd"]);
    match (altitude, speed, direction) {
        (Some(altitude), Some(speed), Some(direction)) => Ok(Columns {
            altitude,
            speed,
            direction,
        }),
        _ => Err(ConvertError::syntax(
            source,
            Some(header.line),
            format!(
                "expected a header with altitude, speed and direction columns (e.g. \
                 `altitude_m,speed_kt,direction_deg`), found {:?}",
                header.fields
            ),
        )),
    }
}

/// Reads a wind CSV: a header naming altitude (or height), speed and direction columns (any
/// order, comma, semicolon or tab separated), then one row per level. Units come from the
/// header (`altitude_m`, `Height (ft)`, `speed (kt)`, `m/s`, `mph`) or else from `options`;
/// direction is the meteorological "from" direction in degrees. Levels below ground are
/// dropped with a warning; the rest are sorted by altitude.
pub fn parse_wind_csv(
    text: &str,
    source: &str,
    options: &WindCsvOptions,
) -> Result<WindTable, ConvertError> {
    let table = Table::read(text, source)?;
    let header = table
        .rows
        .first()
        .filter(|r| !table.starts_with_number(r))
        .ok_or_else(|| {
            ConvertError::syntax(
                source,
                table.rows.first().map(|r| r.line),
                "expected a header line naming the altitude, speed and direction columns",
            )
        })?;
    let cols = find_columns(header, source)?;
    let unit_of = |i: usize| header.fields.get(i).and_then(|c| header_unit(c));
    let altitude_unit = match (unit_of(cols.altitude), options.altitude_unit) {
        (Some("m"), _) => AltitudeUnit::M,
        (Some("ft"), _) => AltitudeUnit::Ft,
        (_, Some(u)) => u,
        _ => {
            return Err(ConvertError::unsupported(
                source,
                "the altitude column does not name its unit: write it in the header \
                 (altitude_m, altitude_ft) or give --altitude-unit m|ft",
            ))
        }
    };
    let speed_unit = match (unit_of(cols.speed), options.speed_unit) {
        (Some("kt"), _) => SpeedUnit::Kt,
        (Some("mps"), _) => SpeedUnit::Mps,
        (Some("fps"), _) => SpeedUnit::Fps,
        (Some("mph"), _) => SpeedUnit::Mph,
        (_, Some(u)) => u,
        _ => {
            return Err(ConvertError::unsupported(
                source,
                "the speed column does not name its unit: write it in the header (speed_kt, \
                 speed_mps, speed_fps, speed_mph) or give --speed-unit kt|mps|fps|mph",
            ))
        }
    };
    let mut levels = Vec::new();
    for row in table.rows.iter().skip(1) {
        let altitude = table.number(row, cols.altitude, "altitude")?;
        let speed = table.number(row, cols.speed, "speed")?;
        let direction = table.number(row, cols.direction, "direction")?;
        check_level(source, row.line, speed, direction)?;
        levels.push(Level {
            line: row.line,
            altitude_ft: altitude * altitude_unit.to_ft(),
            speed_fps: speed * speed_unit.to_fps(),
            from_deg: direction,
        });
    }
    finish(source, levels, options.datum, Vec::new())
}

/// One level of a source, in ft and ft/s, altitude still in the source's datum.
struct Level {
    line: usize,
    altitude_ft: f64,
    speed_fps: f64,
    from_deg: f64,
}

fn check_level(source: &str, line: usize, speed: f64, direction: f64) -> Result<(), ConvertError> {
    if speed < 0.0 {
        return Err(ConvertError::value(
            source,
            Some(line),
            format!("wind speed {speed} is negative"),
        ));
    }
    if !(0.0..=360.0).contains(&direction) {
        return Err(ConvertError::value(
            source,
            Some(line),
            format!("wind direction {direction}° is outside 0–360°"),
        ));
    }
    Ok(())
}

/// The fastest wind a level may have, m/s: faster than any jet stream a sounding has measured
/// (about 110 m/s), so a faster one is a missing-value marker (9999) or a unit mistake.
pub const MAX_WIND_MPS: f64 = 300.0;

/// A level in ft and ft/s must be finite (a speed near 1e308 kt overflows) and no faster than
/// [`MAX_WIND_MPS`].
fn check_converted(source: &str, l: &Level) -> Result<(), ConvertError> {
    if !l.altitude_ft.is_finite() || !l.speed_fps.is_finite() {
        return Err(ConvertError::value(
            source,
            Some(l.line),
            format!(
                "the level becomes {:?} ft at {:?} ft/s, not finite numbers: its values are \
                 far beyond any sounding",
                l.altitude_ft, l.speed_fps
            ),
        ));
    }
    let mps = l.speed_fps * METRES_PER_FOOT;
    if mps > MAX_WIND_MPS {
        return Err(ConvertError::value(
            source,
            Some(l.line),
            format!(
                "wind speed {:.0} ft/s ({mps:.0} m/s) is faster than any real wind ({MAX_WIND_MPS} \
                 m/s): a missing-value marker such as 9999, or a wrong speed unit? Delete the \
                 row or correct it",
                l.speed_fps
            ),
        ));
    }
    Ok(())
}

/// AGL altitudes, components, sorted, repeated altitudes dropped.
fn finish(
    source: &str,
    mut levels: Vec<Level>,
    datum: AltitudeDatum,
    mut warnings: Vec<String>,
) -> Result<WindTable, ConvertError> {
    let ground = match datum {
        AltitudeDatum::Agl => 0.0,
        AltitudeDatum::Msl { site_altitude_ft } => site_altitude_ft,
    };
    for l in &levels {
        check_converted(source, l)?;
    }
    let below: Vec<usize> = levels
        .iter()
        .filter(|l| l.altitude_ft - ground < -1e-9)
        .map(|l| l.line)
        .collect();
    if !below.is_empty() {
        warnings.push(format!(
            "dropped {} level(s) below the ground at {ground:.1} ft MSL (lines {below:?})",
            below.len()
        ));
    }
    levels.retain(|l| l.altitude_ft - ground >= -1e-9);
    levels.sort_by(|a, b| a.altitude_ft.total_cmp(&b.altitude_ft));
    let mut points: Vec<WindPoint> = Vec::with_capacity(levels.len());
    for l in &levels {
        let (north_fps, east_fps) = components_from(l.speed_fps, l.from_deg);
        let altitude_agl_ft = (l.altitude_ft - ground).max(0.0);
        if points
            .last()
            .is_some_and(|p| p.altitude_agl_ft == altitude_agl_ft)
        {
            warnings.push(format!(
                "line {}: altitude {altitude_agl_ft:.1} ft AGL repeats the level before; kept the first",
                l.line
            ));
            continue;
        }
        points.push(WindPoint {
            altitude_agl_ft,
            north_fps,
            east_fps,
        });
    }
    if points.is_empty() {
        return Err(ConvertError::value(
            source,
            None,
            "no wind level at or above the ground",
        ));
    }
    Ok(WindTable { points, warnings })
}

/// Reads a University of Wyoming sounding in the TEXT:LIST layout (as saved from the web page,
/// with or without its HTML): fixed columns of seven characters under a header
/// `PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT ...` and a units line (`hPa m C C % g/kg deg knot`).
/// HGHT is geopotential metres MSL, DRCT the "from" direction, SKNT knots. The ground is
/// `site_altitude_ft` if given, else the sounding's `Station elevation` (m); levels without a
/// direction or speed are skipped.
pub fn parse_sounding(
    text: &str,
    source: &str,
    site_altitude_ft: Option<f64>,
) -> Result<WindTable, ConvertError> {
    let lines: Vec<&str> = text.lines().collect();
    let header_at = lines
        .iter()
        .position(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            w.contains(&"HGHT") && w.contains(&"DRCT") && w.contains(&"SKNT")
        })
        .ok_or_else(|| {
            ConvertError::syntax(
                source,
                None,
                "not a University of Wyoming TEXT:LIST sounding: no `PRES HGHT ... DRCT SKNT` header",
            )
        })?;
    let header = lines[header_at];
    // Each header word is right-aligned in a 7-character column; its column ends where it does.
    let column_end = |name: &str| -> Option<usize> {
        let start = header
            .find(&format!(" {name}"))
            .map(|i| i + 1)
            .or_else(|| header.starts_with(name).then_some(0))?;
        Some(start + name.len())
    };
    let (Some(h_end), Some(d_end), Some(s_end)) =
        (column_end("HGHT"), column_end("DRCT"), column_end("SKNT"))
    else {
        return Err(ConvertError::syntax(
            source,
            Some(header_at + 1),
            "the sounding header lacks HGHT, DRCT or SKNT",
        ));
    };
    let field = |line: &str, end: usize| -> Option<String> {
        let start = end.saturating_sub(7);
        let s: String = line
            .chars()
            .skip(start)
            .take(end - start)
            .collect::<String>();
        let s = s.trim().to_string();
        (!s.is_empty()).then_some(s)
    };
    let station_elevation_m = lines.iter().find_map(|l| {
        let (label, value) = l.split_once(':')?;
        (label.trim() == "Station elevation")
            .then(|| value.trim().parse::<f64>().ok())
            .flatten()
    });
    let ground_ft = match (site_altitude_ft, station_elevation_m) {
        (Some(s), _) => s,
        (None, Some(m)) => m / METRES_PER_FOOT,
        (None, None) => {
            return Err(ConvertError::unsupported(
                source,
                "the sounding states no `Station elevation`: give the site altitude \
                 (--site-altitude-ft) so its MSL heights can be made AGL",
            ))
        }
    };
    let mut levels = Vec::new();
    let mut skipped = 0usize;
    for (k, line) in lines.iter().enumerate().skip(header_at + 1) {
        let trimmed = line.trim();
        if trimmed.starts_with('-') || trimmed.is_empty() {
            continue;
        }
        if trimmed.starts_with('<') || trimmed.starts_with("Station") {
            // The end of the table: HTML or the indices block.
            if !levels.is_empty() {
                break;
            }
            continue;
        }
        let first = trimmed.split_whitespace().next().unwrap_or("");
        if first.parse::<f64>().is_err() {
            // The units line (hPa m C ...) or text.
            continue;
        }
        let parse = |end: usize, what: &str| -> Result<Option<f64>, ConvertError> {
            match field(line, end) {
                None => Ok(None),
                Some(s) => s.parse::<f64>().map(Some).map_err(|_| {
                    ConvertError::syntax(
                        source,
                        Some(k + 1),
                        format!("expected a number for {what}, found {s:?}"),
                    )
                }),
            }
        };
        let (Some(h), Some(d), Some(s)) = (
            parse(h_end, "HGHT")?,
            parse(d_end, "DRCT")?,
            parse(s_end, "SKNT")?,
        ) else {
            skipped += 1;
            continue;
        };
        check_level(source, k + 1, s, d)?;
        levels.push(Level {
            line: k + 1,
            altitude_ft: h / METRES_PER_FOOT,
            speed_fps: s * SpeedUnit::Kt.to_fps(),
            from_deg: d,
        });
    }
    let mut warnings = Vec::new();
    if skipped > 0 {
        warnings.push(format!(
            "skipped {skipped} level(s) without height, direction or speed"
        ));
    }
    finish(
        source,
        levels,
        AltitudeDatum::Msl {
            site_altitude_ft: ground_ft,
        },
        warnings,
    )
}

/// Whether a text looks like a University of Wyoming sounding rather than a CSV table.
pub fn is_sounding(text: &str) -> bool {
    text.lines().any(|l| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.first() == Some(&"PRES") && w.contains(&"SKNT")
    })
}

/// The wind table as CSV in SKYAERO's columns (manual Figure 3b).
pub fn wind_table_csv(points: &[WindPoint]) -> String {
    let mut out = String::from("altitude_agl_ft,north_fps,east_fps\n");
    for p in points {
        out.push_str(&format!(
            "{},{},{}\n",
            round6(p.altitude_agl_ft),
            round6(p.north_fps),
            round6(p.east_fps)
        ));
    }
    out
}

/// Six decimals, and no "-0".
fn round6(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_convention() {
        // From the west: blows towards the east.
        let (n, e) = components_from(10.0, 270.0);
        assert!(n.abs() < 1e-12 && (e - 10.0).abs() < 1e-12);
        // From the north-east: towards the south-west.
        let (n, e) = components_from(2f64.sqrt(), 45.0);
        assert!((n + 1.0).abs() < 1e-12 && (e + 1.0).abs() < 1e-12);
    }

    #[test]
    fn header_units_are_found() {
        assert_eq!(header_unit("altitude_m"), Some("m"));
        assert_eq!(header_unit("Height (ft)"), Some("ft"));
        assert_eq!(header_unit("Wind speed [knots]"), Some("kt"));
        assert_eq!(header_unit("speed m/s"), Some("mps"));
        assert_eq!(header_unit("direction"), None);
    }

    #[test]
    fn missing_units_are_an_error_that_says_what_to_do() {
        let o = WindCsvOptions {
            speed_unit: None,
            altitude_unit: None,
            datum: AltitudeDatum::Agl,
        };
        let e = parse_wind_csv("altitude,speed,direction\n0,5,270\n", "w.csv", &o).unwrap_err();
        assert!(e.to_string().contains("--altitude-unit"), "{e}");
        let e = parse_wind_csv("altitude_ft,speed,direction\n0,5,270\n", "w.csv", &o).unwrap_err();
        assert!(e.to_string().contains("--speed-unit"), "{e}");
        let e =
            parse_wind_csv("altitude_ft,speed_kt,direction\n0,5,400\n", "w.csv", &o).unwrap_err();
        assert!(e.to_string().starts_with("w.csv:2:"), "{e}");
    }
}
