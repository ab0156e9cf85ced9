//! No panic on any file: deterministic mutations of real inputs through every parser must give
//! `Ok` or an error, never a panic (a seed for the fuzzing the roadmap asks for).

use crate::support::fly_deck;
use skyaero::convert::{
    parse_drag_csv, parse_eng, parse_rse, parse_thrust_csv, DragOptions, ThrustUnits,
};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A small deterministic generator (64-bit LCG) so failures reproduce.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Mutate `base`: overwrite, delete or duplicate a few bytes.
fn mutate(base: &[u8], rng: &mut Lcg) -> Vec<u8> {
    let mut v = base.to_vec();
    for _ in 0..1 + rng.below(4) {
        if v.is_empty() {
            break;
        }
        let i = rng.below(v.len());
        match rng.below(3) {
            0 => v[i] = rng.next() as u8,
            1 => {
                v.remove(i);
            }
            _ => {
                let j = (i + rng.below(16)).min(v.len());
                let chunk = v[i..j].to_vec();
                v.splice(i..i, chunk);
            }
        }
    }
    v
}

fn no_panic(what: &str, case: usize, f: impl FnOnce()) {
    assert!(
        catch_unwind(AssertUnwindSafe(f)).is_ok(),
        "{what}: case {case} panicked"
    );
}

#[test]
fn text_parsers_never_panic_on_mutated_files() {
    let inputs: [(&str, &[u8]); 5] = [
        (
            "eng",
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/samples/motors/AeroTech_M1939W.eng"
            )),
        ),
        (
            "rse",
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/samples/motors/rse_motor_example_file.rse"
            )),
        ),
        (
            "thrust csv",
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/samples/motors/keron_thrust_curve.csv"
            )),
        ),
        (
            "drag csv",
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/samples/drag/valetudo_Cd_PowerOn_RASAero.csv"
            )),
        ),
        (
            "deck json",
            br#"{"site":{"launch_temperature_f":100,"latitude_deg":34}}"#,
        ),
    ];
    let mut rng = Lcg(7);
    for (what, base) in inputs {
        for case in 0..2_000 {
            let bytes = mutate(base, &mut rng);
            let text = String::from_utf8_lossy(&bytes).into_owned();
            no_panic(what, case, || match what {
                "eng" => drop(parse_eng(&text, "x.eng")),
                "rse" => drop(parse_rse(&text, "x.rse")),
                "thrust csv" => {
                    drop(parse_thrust_csv(&text, "x.csv", &ThrustUnits::default()));
                    drop(parse_thrust_csv(
                        &text,
                        "x.csv",
                        &ThrustUnits::SECONDS_NEWTONS,
                    ));
                }
                "drag csv" => drop(parse_drag_csv(&text, "x.csv", &DragOptions::default())),
                _ => drop(skyaero::Deck::from_json(&text)),
            });
        }
    }
}

#[test]
fn the_workbook_reader_never_panics_on_mutated_workbooks() {
    let base = std::fs::read("samples/manual-single-stage.xlsx").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Lcg(11);
    for case in 0..150 {
        let path = dir.path().join(format!("m{case}.xlsx"));
        std::fs::write(&path, mutate(&base, &mut rng)).unwrap();
        no_panic("xlsx", case, || {
            if let Ok(read) = skyaero::read_deck(&path) {
                // Whatever reads must also fly or fail cleanly.
                drop(fly_deck(&read.deck));
            }
        });
    }
}

#[test]
fn the_engine_never_panics_on_extreme_decks() {
    let base = skyaero::example::manual_single_stage();
    let mut rng = Lcg(3);
    let extremes = [0.0, -1.0, 1e-9, 1e9, f64::NAN, f64::INFINITY, -1e300, 0.5];
    for case in 0..400 {
        let mut d = base.clone();
        let x = extremes[rng.below(extremes.len())];
        match rng.below(10) {
            0 => d.initial.quadrant_elevation_deg = x,
            1 => d.stages[0].reference_area_ft2 = x,
            2 => d.stages[0].propellant_weight_lb = x,
            3 => d.steps.general_s = x,
            4 => d.initial.yaw_wavelength_ft = x,
            5 => d.chutes.inflation_time_constant_s = x,
            6 => d.phases[3].duration_s = x,
            7 => d.site.launch_temperature_f = x,
            8 => d.initial.altitude_ft = x,
            _ => d.stages[0].thrust[5].thrust_lbf = x,
        }
        d.options.max_time_s = 2_000.0;
        no_panic("deck", case, || drop(fly_deck(&d)));
    }
}
