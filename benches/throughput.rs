//! Issue 12's benchmarks: one flight of each sample deck, the xlsx write of a full Solution,
//! `run` end to end (read the workbook, fly, write the output workbook), and dispersion
//! throughput (the manual rocket, drogue and main, every uncertainty on, all cores).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use skyaero::dispersion::{Study, Uncertainties};
use std::path::Path;

fn sample_flights(c: &mut Criterion) {
    let mut g = c.benchmark_group("flight");
    for (name, deck) in skyaero::example::samples() {
        g.bench_function(name, |b| {
            b.iter(|| skyaero::run(std::hint::black_box(&deck)).expect("samples fly"))
        });
    }
    g.finish();
}

fn workbook(c: &mut Criterion) {
    let input = Path::new("samples/manual-single-stage.xlsx");
    let dir = tempfile::tempdir().expect("a scratch directory");
    let out = dir.path().join("out.xlsx");
    let deck = skyaero::workbook::read::read_deck_file(input)
        .expect("the sample reads")
        .deck;
    let flight = skyaero::run(&deck).expect("the sample flies");
    c.bench_function("xlsx write of the manual flight's output workbook", |b| {
        b.iter(|| skyaero::workbook::write_output(&out, &[input], &deck, &flight).expect("writes"))
    });
    c.bench_function("run end to end (read, fly, write)", |b| {
        b.iter(|| {
            let deck = skyaero::workbook::read::read_deck_file(input)
                .expect("reads")
                .deck;
            let flight = skyaero::run(&deck).expect("flies");
            skyaero::workbook::write_output(&out, &[input], &deck, &flight).expect("writes")
        })
    });
}

fn dispersion(c: &mut Criterion) {
    let text = std::fs::read_to_string("samples/manual-uncertainties.toml").expect("the file");
    let study = Study {
        nominal: skyaero::workbook::read::read_deck_file(Path::new(
            "samples/manual-single-stage.xlsx",
        ))
        .expect("reads")
        .deck,
        uncertainties: Uncertainties::parse(&text, "manual-uncertainties.toml").expect("parses"),
        seed: 1,
        runs: 1_000_000,
        exact: false,
    };
    let n = 512;
    let mut g = c.benchmark_group("dispersion");
    g.throughput(Throughput::Elements(n));
    g.sample_size(10);
    g.bench_function("manual rocket, every uncertainty, all cores", |b| {
        b.iter(|| {
            let mut apogee = 0.0;
            study
                .fly_range(0..n, |r| -> Result<(), ()> {
                    apogee += r.outcome.map_or(0.0, |o| o.apogee_ft);
                    Ok(())
                })
                .expect("flies");
            apogee
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = sample_flights, workbook, dispersion
}
criterion_main!(benches);
