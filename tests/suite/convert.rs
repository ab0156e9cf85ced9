//! Converter integration: the real motor and drag files of `samples/` convert, and the manual
//! example's embedded M1939 table is exactly what the RASP file converts to.

use skyaero::convert::{read_drag_file, read_thrust_file, DragOptions, ThrustUnits};
use skyaero::example::m1939_thrust;
use std::path::Path;

#[test]
fn the_manual_example_flies_the_rasp_m1939_curve() {
    let curves = read_thrust_file(
        Path::new("samples/motors/AeroTech_M1939W.eng"),
        &ThrustUnits::default(),
    )
    .unwrap();
    assert_eq!(curves.len(), 1);
    let ours = m1939_thrust();
    assert_eq!(curves[0].points.len(), ours.len());
    for (a, b) in curves[0].points.iter().zip(&ours) {
        assert_eq!(a.time_s, b.time_s);
        assert!((a.thrust_lbf - b.thrust_lbf).abs() < 5e-5, "{a:?} vs {b:?}");
    }
}

#[test]
fn every_sample_motor_and_drag_file_converts() {
    for entry in std::fs::read_dir("samples/motors").unwrap() {
        let path = entry.unwrap().path();
        let curves = read_thrust_file(&path, &ThrustUnits::SECONDS_NEWTONS)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for c in curves {
            let s = c.integrated();
            assert!(
                s.total_impulse_lbf_s > 0.0 && s.burn_time_s > 0.0,
                "{}",
                path.display()
            );
            assert_eq!(c.points[0].time_s, 0.0);
        }
    }
    for entry in std::fs::read_dir("samples/drag").unwrap() {
        let path = entry.unwrap().path();
        let d = read_drag_file(&path, &DragOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            d.points.windows(2).all(|w| w[0].mach < w[1].mach),
            "{}",
            path.display()
        );
    }
}
