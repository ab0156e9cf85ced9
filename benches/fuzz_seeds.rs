//! The fuzz targets' committed seeds (`fuzz/corpus/TARGET/`), each target's whole corpus replayed
//! through the same entry point as its fuzz target: how long the inputs the fuzzers found take.
//! The integration suite checks that every seed is handled without a panic; this is where its
//! time is measured, so a slow input shows as a figure instead of a test that fails under load.

use criterion::{criterion_group, criterion_main, Criterion};
use skyaero::convert::{BaseGeometry, CdKind, DragOptions, ThrustUnits};
use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().map(|f| std::fs::read(f).unwrap()).collect()
}

fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

fn workbook(dir: &Path, data: &[u8]) {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let ext = ["xlsx", "xlsm", "xls", "ods"][usize::from(pick) % 4];
    let path = dir.join(format!("seed.{ext}"));
    std::fs::write(&path, bytes).unwrap();
    let _ = skyaero::read_deck(&path);
}

fn drag_csv(data: &[u8]) {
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
}

fn deck(data: &[u8]) {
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
}

/// A fuzz target's entry point: its input bytes in, anything but a panic out.
type Entry<'a> = Box<dyn Fn(&[u8]) + 'a>;

fn seeds(c: &mut Criterion) {
    // The reader catches a panic inside calamine; keep its message off the bench's output.
    skyaero::files::install_quiet_hook();
    let dir = tempfile::tempdir().unwrap();
    let targets: [(&str, Entry); 6] = [
        ("workbook", Box::new(|d| workbook(dir.path(), d))),
        (
            "eng",
            Box::new(|d| drop(skyaero::convert::parse_eng(&text(d), "seed.eng"))),
        ),
        (
            "rse",
            Box::new(|d| drop(skyaero::convert::parse_rse(&text(d), "seed.rse"))),
        ),
        (
            "thrust_csv",
            Box::new(|d| {
                drop(skyaero::convert::parse_thrust_csv(
                    &text(d),
                    "seed.csv",
                    &ThrustUnits::SECONDS_NEWTONS,
                ))
            }),
        ),
        ("drag_csv", Box::new(drag_csv)),
        ("deck", Box::new(deck)),
    ];
    for (target, entry) in &targets {
        let inputs = corpus(target);
        c.bench_function(
            &format!("fuzz seeds: {target}, all {} once", inputs.len()),
            |b| {
                b.iter(|| {
                    for data in &inputs {
                        entry(std::hint::black_box(data));
                    }
                })
            },
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = seeds
}
criterion_main!(benches);
