//! Reading converter inputs from disk, choosing the parser by the file's extension.

use std::path::Path;

use super::drag::{DragCurve, DragOptions};
use super::drag_csv::parse_drag_csv;
use super::eng::parse_eng;
use super::error::ConvertError;
use super::rse::parse_rse;
use super::thrust::ThrustCurve;
use super::thrust_csv::parse_thrust_csv;
use super::units::{ForceUnit, ThrustUnits, TimeUnit};

/// Reads every motor of a thrust file: `.eng` (RASP), `.rse` (RockSim), or `.csv`/`.txt`
/// (a delimited table, see [`parse_thrust_csv`]); the extension's case does not matter.
///
/// `units` are the units of a table's columns whose header states none. RASP and RockSim fix
/// their units (N and s), so a unit given for them that is not N or s is refused rather than
/// silently ignored.
pub fn read_thrust_file(
    path: &Path,
    units: &ThrustUnits,
) -> Result<Vec<ThrustCurve>, ConvertError> {
    let (text, source) = read_text(path)?;
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let fixed = |format: &str| {
        let time_ok = units.time.is_none_or(|t| t == TimeUnit::Second);
        let thrust_ok = units.thrust.is_none_or(|f| f == ForceUnit::Newton);
        if time_ok && thrust_ok {
            Ok(())
        } else {
            Err(ConvertError::unsupported(
                &source,
                format!("{format} files are in N and s by definition; a different --unit or --time-unit does not apply"),
            ))
        }
    };
    match extension.as_deref() {
        Some("eng") => fixed("RASP .eng").and_then(|()| parse_eng(&text, &source)),
        Some("rse") => fixed("RockSim .rse").and_then(|()| parse_rse(&text, &source)),
        Some("csv" | "txt") => parse_thrust_csv(&text, &source, units).map(|curve| vec![curve]),
        _ => Err(ConvertError::unsupported(
            &source,
            "unknown thrust file type: expected a .eng, .rse, .csv or .txt file",
        )),
    }
}

/// Reads a drag table from a delimited text file, whatever its extension (RASAero II writes
/// `.CSV`, others `.csv` or `.txt`); see [`parse_drag_csv`] for the layouts and `options`.
pub fn read_drag_file(path: &Path, options: &DragOptions) -> Result<DragCurve, ConvertError> {
    let (text, source) = read_text(path)?;
    parse_drag_csv(&text, &source, options)
}

/// The file's text and the name errors should give it. Bytes that are not UTF-8 (a Latin-1
/// degree sign in a comment, say) become U+FFFD rather than failing the whole file.
fn read_text(path: &Path) -> Result<(String, String), ConvertError> {
    let source = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) => Ok((String::from_utf8_lossy(&bytes).into_owned(), source)),
        Err(error) => Err(ConvertError::Io {
            file: source,
            error,
        }),
    }
}

#[cfg(test)]
mod tests;
