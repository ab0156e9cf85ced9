//! Throughput benchmarks: one flight of each sample deck, the xlsx write of a full Solution,
//! `run` end to end (read the workbook, fly, write the output workbook), and dispersion
//! throughput (the manual rocket, drogue and main, every uncertainty on, all cores).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use skyaero::dispersion::{Study, Uncertainties};
use std::path::Path;
use std::time::Duration;

fn sample_flights(c: &mut Criterion) {
    let mut g = c.benchmark_group("flight");
    for (name, deck) in skyaero::example::samples() {
        g.bench_function(name, |b| {
            b.iter(|| fly_deck(std::hint::black_box(&deck)).expect("samples fly"))
        });
    }
    g.finish();
}

fn workbook(c: &mut Criterion) {
    let input = Path::new("samples/manual-single-stage.xlsx");
    let dir = tempfile::tempdir().expect("a scratch directory");
    let out = dir.path().join("out.xlsx");
    let deck = skyaero::read_deck(input).expect("the sample reads").deck;
    let run = fly_run(&deck);
    c.bench_function("xlsx write of the manual flight's output workbook", |b| {
        b.iter(|| skyaero::write_output(&out, &[input], &run).expect("writes"))
    });
    c.bench_function("run end to end (read, fly, write)", |b| {
        b.iter(|| {
            let read = skyaero::read_deck(input).expect("reads");
            let run = read
                .prepare()
                .expect("prepares")
                .fly(skyaero::Fidelity::Full)
                .expect("flies");
            skyaero::write_output(&out, &[input], &run).expect("writes")
        })
    });
}

/// A study of `input` under the sample uncertainties (fast path, as `skyaero dispersion` flies).
fn study(input: &str) -> Study {
    let text = std::fs::read_to_string("samples/manual-uncertainties.toml").expect("the file");
    Study {
        nominal: skyaero::read_deck(Path::new(input)).expect("reads").deck,
        provenance: Default::default(),
        uncertainties: Uncertainties::parse(&text, "manual-uncertainties.toml").expect("parses"),
        seed: 1,
        runs: 1_000_000,
        exact: false,
        scenarios: Vec::new(),
        boosters: Vec::new(),
    }
}

fn dispersion(c: &mut Criterion) {
    let n = 512;
    let mut g = c.benchmark_group("dispersion");
    g.sample_size(10);
    for (name, input) in [
        (
            "manual rocket, no wind (1 flight per run), every uncertainty, all cores",
            "samples/manual-single-stage.xlsx",
        ),
        (
            "manual rocket, both wind components (3 flights per run), every uncertainty, all cores",
            "samples/manual-wind.xlsx",
        ),
    ] {
        let study = study(input);
        // Elements are runs: criterion's "elem/s" is runs/s (× flights per run for flights/s).
        g.throughput(Throughput::Elements(n));
        g.bench_function(name, |b| {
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
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // Short enough for `cargo bench` to finish in a few minutes on 2 cores.
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = sample_flights, workbook, dispersion
}
criterion_main!(benches);

/// The primary flight of a deck, flown in full as `skyaero run` flies it.
fn fly_deck(deck: &skyaero::Deck) -> Result<skyaero::Flight, skyaero::RunError> {
    Ok(deck
        .prepare()?
        .fly(skyaero::Fidelity::Full)?
        .primary()
        .clone())
}

/// A deck's run, flown in full as `skyaero run` flies it.
fn fly_run(deck: &skyaero::Deck) -> skyaero::Run {
    deck.prepare()
        .unwrap()
        .fly(skyaero::Fidelity::Full)
        .unwrap()
}
