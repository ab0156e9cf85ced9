//! The fuzz targets' inputs, replayed under `cargo test`: every file of the committed seed
//! corpora (`fuzz/corpus/TARGET/`) goes through the same entry point as its fuzz target without
//! a panic. An input the fuzzer finds crashing is fixed and its file added there, so it stays a
//! regression test. How long the seeds take is measured by `cargo bench --bench fuzz_seeds`,
//! not asserted here, where it would depend on the machine's load.

use skyaero::convert::{BaseGeometry, CdKind, DragOptions};
use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{target}: no seeds");
    files
}

/// Feed every seed of `target` to `f`, which must not panic.
fn replay(target: &str, f: impl Fn(&[u8])) {
    for file in corpus(target) {
        let data = std::fs::read(&file).unwrap();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(&data)));
        assert!(outcome.is_ok(), "{} panicked", file.display());
    }
}

fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

#[test]
fn workbook_seeds() {
    let dir = tempfile::tempdir().unwrap();
    replay("workbook", |data| {
        let Some((&pick, bytes)) = data.split_first() else {
            return;
        };
        let ext = ["xlsx", "xlsm", "xls", "ods"][usize::from(pick) % 4];
        let path = dir.path().join(format!("seed.{ext}"));
        std::fs::write(&path, bytes).unwrap();
        let _ = skyaero::read_deck(&path);
    });
}

#[test]
fn motor_seeds() {
    replay("eng", |d| {
        drop(skyaero::convert::parse_eng(&text(d), "seed.eng"))
    });
    replay("rse", |d| {
        drop(skyaero::convert::parse_rse(&text(d), "seed.rse"))
    });
    replay("thrust_csv", |d| {
        drop(skyaero::convert::parse_thrust_csv(
            &text(d),
            "seed.csv",
            &skyaero::convert::ThrustUnits::SECONDS_NEWTONS,
        ))
    });
}

#[test]
fn drag_seeds() {
    replay("drag_csv", |data| {
        let Some((&pick, bytes)) = data.split_first() else {
            return;
        };
        let options = DragOptions {
            kind: if pick & 1 == 0 {
                CdKind::PowerOn
            } else {
                CdKind::PowerOff
            },
            cp_base: (pick & 2 != 0).then_some(0.15),
            geometry: (pick & 4 != 0).then_some(BaseGeometry {
                exit_area_ft2: 0.05,
                sref_ft2: 0.2,
            }),
        };
        drop(skyaero::convert::parse_drag_csv(
            &text(bytes),
            "seed.csv",
            &options,
        ));
    });
}

#[test]
fn deck_seeds() {
    replay("deck", |data| {
        let Some((&pick, bytes)) = data.split_first() else {
            return;
        };
        let Ok(t) = std::str::from_utf8(bytes) else {
            return;
        };
        let deck = if pick & 1 == 0 {
            skyaero::Deck::from_json(t).ok()
        } else {
            skyaero::Deck::from_toml(t).ok()
        };
        if let Some(d) = deck {
            drop(d.validate());
        }
    });
}

/// The seeds are real inputs: each format's seeds parse.
#[test]
fn the_seeds_are_valid_inputs() {
    for f in corpus("eng") {
        let t = text(&std::fs::read(&f).unwrap());
        assert!(
            skyaero::convert::parse_eng(&t, "seed").is_ok(),
            "{}",
            f.display()
        );
    }
    for f in corpus("deck") {
        let d = std::fs::read(&f).unwrap();
        let t = std::str::from_utf8(&d[1..]).unwrap();
        let deck = if d[0] & 1 == 0 {
            skyaero::Deck::from_json(t).unwrap()
        } else {
            skyaero::Deck::from_toml(t).unwrap()
        };
        deck.validate().unwrap();
    }
}

/// Found by the workbook fuzzer: an .xls whose formula record makes calamine 0.32 index past
/// its data (xls.rs parse_formula). The guard turns the panic into an error, and the user sees
/// the error alone — no panic message, no backtrace.
#[test]
fn a_corrupted_xls_that_panics_calamine_is_one_clean_error() {
    let seed = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fuzz/corpus/workbook/regression-calamine-xls-formula-panic"),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let xls = dir.path().join("corrupted.xls");
    std::fs::write(&xls, &seed[1..]).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["run", xls.to_str().unwrap()])
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.starts_with("error: cannot read"), "{stderr}");
    assert!(stderr.contains("corrupted.xls"), "{stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{stderr}"
    );
}
