//! A refactoring guard, not a physics check: `skyaero run` on every bundled sample gives the
//! JSON summary, events CSV, Solution CSV and output-workbook cell values recorded in
//! `tests/data/snapshots/`. The physics is checked elsewhere
//! against closed forms, the model document and independent tools; this test only says that a
//! change meant to move code did not move a number.
//!
//! The snapshots were taken with the code before the prepared-run and layering work (fe17977).
//! They hold to the last bit on x86_64 Linux (glibc's libm); elsewhere the test is ignored.
//! A change that is meant to change results re-records them:
//! `SKYAERO_BLESS=1 cargo test --release --test suite snapshots::`, and says so in CHANGELOG.md.

use crate::support::{s, skyaero, text};
use calamine::{open_workbook, Reader, Xlsx};
use std::fmt::Write as _;
use std::path::Path;

/// FNV-1a, 64 bit: a short, stable fingerprint of a text too large to commit.
fn fnv(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Every sheet of an output workbook: its name, size and a fingerprint of its cell values.
fn sheet_fingerprints(path: &Path) -> String {
    let mut wb: Xlsx<_> = open_workbook(path).unwrap();
    let mut out = String::new();
    for name in wb.sheet_names() {
        let range = wb.worksheet_range(&name).unwrap();
        let mut cells = String::new();
        for (r, c, v) in range.used_cells() {
            writeln!(cells, "{r},{c},{v:?}").unwrap();
        }
        let (rows, cols) = range.get_size();
        writeln!(
            out,
            "{name}: {rows} rows, {cols} columns, cells {}",
            fnv(&cells)
        )
        .unwrap();
    }
    out
}

/// What one sample's run gives, as recorded: the summary and events verbatim, the Solution
/// and the workbook's cells as fingerprints.
fn record(stem: &str, dir: &Path) -> (String, String) {
    let input = dir.join(format!("{stem}.xlsx"));
    std::fs::copy(format!("samples/{stem}.xlsx"), &input).unwrap();
    let json = dir.join(format!("{stem}.json"));
    let csv = dir.join(format!("{stem}-csv"));
    let o = skyaero(&["run", s(&input), "--json", s(&json), "--csv", s(&csv)]);
    assert!(o.status.success(), "{stem}: {}", text(&o));
    let read = |p: &Path| std::fs::read_to_string(p).unwrap();
    let summary = format!(
        "{}\n--- events.csv\n{}",
        read(&json).trim_end(),
        read(&csv.join("events.csv"))
    );
    let fingerprints = format!(
        "solution.csv {}\n{}",
        fnv(&read(&csv.join("solution.csv"))),
        sheet_fingerprints(&dir.join(format!("{stem}.skyaero.xlsx")))
    );
    (summary, fingerprints)
}

// The numbers are recorded to the last bit, and `powf`/`exp` come from the platform's libm: on
// another platform they may differ in the last place, so the guard runs where it was recorded.
#[test]
#[cfg_attr(
    not(all(target_os = "linux", target_arch = "x86_64", target_env = "gnu")),
    ignore = "snapshots are recorded with x86_64 Linux glibc's libm"
)]
fn every_sample_runs_to_its_recorded_results() {
    let bless = std::env::var_os("SKYAERO_BLESS").is_some();
    let dir = tempfile::tempdir().unwrap();
    // The bundled samples (not whatever else is in samples/: the quick start writes its output
    // workbook there).
    let stems: Vec<&str> = skyaero::example::samples()
        .iter()
        .map(|(stem, _)| *stem)
        .collect();
    let mut stale = Vec::new();
    for stem in &stems {
        let (summary, fingerprints) = record(stem, dir.path());
        for (suffix, got) in [("summary.txt", summary), ("sheets.txt", fingerprints)] {
            let path = format!("tests/data/snapshots/{stem}.{suffix}");
            if bless {
                std::fs::create_dir_all("tests/data/snapshots").unwrap();
                std::fs::write(&path, &got).unwrap();
            }
            let want = std::fs::read_to_string(&path).unwrap_or_default();
            if want != got {
                stale.push(path);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "results differ from the recorded ones (if meant, re-record with SKYAERO_BLESS=1 \
         cargo test --release --test suite snapshots:: and say so in CHANGELOG.md):\n{}",
        stale.join("\n")
    );
}

#[test]
fn the_fingerprint_tells_texts_apart() {
    // FNV-1a's published test vector, and a one-character change.
    assert_eq!(fnv(""), "cbf29ce484222325");
    assert_eq!(fnv("a"), "af63dc4c8601ec8c");
    assert_ne!(fnv("1.000001"), fnv("1.000002"));
}
