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
mod tests {
    use std::path::PathBuf;

    use super::*;

    /// A file in the system's temporary folder holding `text`, removed when dropped.
    struct TempFile(PathBuf);

    impl TempFile {
        fn new(name: &str, text: &str) -> Self {
            let path =
                std::env::temp_dir().join(format!("skyaero-convert-{}-{name}", std::process::id()));
            std::fs::write(&path, text).unwrap();
            Self(path)
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    #[test]
    fn dispatches_on_the_extension() {
        let eng = TempFile::new(
            "m.eng",
            include_str!("../../tests/data/AeroTech_L1940X.eng"),
        );
        let none = ThrustUnits::default();
        assert_eq!(
            read_thrust_file(&eng.0, &none).unwrap()[0].motor_name,
            "L1940X"
        );
        let pounds = ThrustUnits {
            time: None,
            thrust: Some(ForceUnit::PoundForce),
        };
        let e = read_thrust_file(&eng.0, &pounds).unwrap_err();
        assert!(e.to_string().contains("in N and s by definition"), "{e}");
        let rse = TempFile::new(
            "m.RSE",
            include_str!("../../tests/data/rse_motor_example_file.rse"),
        );
        assert_eq!(
            read_thrust_file(&rse.0, &none).unwrap()[0].motor_name,
            "E18"
        );
        let csv = TempFile::new(
            "keron.txt",
            include_str!("../../tests/data/keron_thrust_curve.csv"),
        );
        let curves = read_thrust_file(&csv.0, &ThrustUnits::SECONDS_NEWTONS).unwrap();
        assert_eq!(curves.len(), 1);
        assert!(curves[0].motor_name.ends_with("keron"));
        let other = TempFile::new("m.xml", "<x/>");
        let e = read_thrust_file(&other.0, &none).unwrap_err();
        assert!(matches!(e, ConvertError::Unsupported { .. }), "{e}");
        assert!(
            e.to_string()
                .contains("expected a .eng, .rse, .csv or .txt file"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_path() {
        let bad = TempFile::new("bad.eng", "X100 29 100 P 0.1 0.2 Z\n0 5\n0.5\n");
        let e = read_thrust_file(&bad.0, &ThrustUnits::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}:3: expected a \"time thrust\" pair, found \"0.5\"",
                bad.0.display()
            )
        );
        let missing = std::env::temp_dir().join("skyaero-convert-does-not-exist.eng");
        let e = read_thrust_file(&missing, &ThrustUnits::default()).unwrap_err();
        assert!(matches!(e, ConvertError::Io { .. }), "{e}");
        assert_eq!(e.file(), Some(missing.display().to_string().as_str()));
    }

    #[test]
    fn reads_drag_files_and_tolerates_latin_1() {
        let drag = TempFile::new(
            "cd.CSV",
            include_str!("../../tests/data/calisto_powerOnDragCurve.csv"),
        );
        let curve = read_drag_file(&drag.0, &DragOptions::default()).unwrap();
        assert_eq!(curve.points.len(), 200);
        let path =
            std::env::temp_dir().join(format!("skyaero-convert-{}-latin1.csv", std::process::id()));
        std::fs::write(&path, b"# Temperature 20 \xb0C\nMach,Cd\n0.1,0.5\n").unwrap();
        let _cleanup = TempFile(path.clone());
        assert_eq!(
            read_drag_file(&path, &DragOptions::default())
                .unwrap()
                .points
                .len(),
            1
        );
    }
}
