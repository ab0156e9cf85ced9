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
        include_str!("../../../tests/data/AeroTech_L1940X.eng"),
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
        include_str!("../../../tests/data/rse_motor_example_file.rse"),
    );
    assert_eq!(
        read_thrust_file(&rse.0, &none).unwrap()[0].motor_name,
        "E18"
    );
    let csv = TempFile::new(
        "keron.txt",
        include_str!("../../../tests/data/keron_thrust_curve.csv"),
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
        include_str!("../../../tests/data/calisto_powerOnDragCurve.csv"),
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
