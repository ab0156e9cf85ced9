//! The manual's single-stage rocket (AeroTech M1939, drogue and main) at the manual's default
//! steps, whole flight (target: median under 2 ms); and the same rocket with a 200,000-row
//! thrust table, prepared and flown.

use criterion::{criterion_group, criterion_main, Criterion};
use skyaero::deck::{EventMode, ThrustPoint};
use skyaero::example::manual_single_stage;
use skyaero::Deck;

fn flights(c: &mut Criterion) {
    let deck = manual_single_stage();
    c.bench_function("manual single stage, precise", |b| {
        b.iter(|| fly_deck(std::hint::black_box(&deck)).expect("the manual deck flies"))
    });
    let mut vba = deck.clone();
    vba.options.event_mode = EventMode::VbaCompatible;
    c.bench_function(
        "manual single stage, VBA-compatible (chute steps throughout)",
        |b| b.iter(|| fly_deck(std::hint::black_box(&vba)).expect("the manual deck flies")),
    );
}

/// The manual deck with its thrust table split into about `rows` rows of the same curve (each
/// segment cut into equal parts), read as vacuum thrust so that rows inside the first and last
/// segments do not lift the curve by p0·A_e.
fn inflated(rows: usize) -> Deck {
    let mut deck = manual_single_stage();
    let s = &mut deck.stages[0];
    let old: Vec<ThrustPoint> = s.thrust.clone();
    let parts = (rows - 1) / (old.len() - 1);
    let mut new = vec![old[0]];
    for w in old.windows(2) {
        for j in 1..=parts {
            let f = j as f64 / parts as f64;
            new.push(ThrustPoint {
                time_s: w[0].time_s + (w[1].time_s - w[0].time_s) * f,
                thrust_lbf: w[0].thrust_lbf + (w[1].thrust_lbf - w[0].thrust_lbf) * f,
            });
        }
    }
    s.thrust = new;
    s.thrust_is_vacuum = true;
    deck
}

/// Preparing and flying a deck whose thrust table has 200,000 rows (precise mode lands a step
/// on every row): the cost grows linearly with the table.
fn large_table(c: &mut Criterion) {
    let deck = inflated(200_000);
    c.bench_function("200,000-row thrust table, prepare and fly", |b| {
        b.iter(|| {
            let p = std::hint::black_box(&deck).prepare().expect("prepares");
            p.fly(skyaero::Fidelity::Full)
                .expect("the inflated deck flies")
        })
    });
}

criterion_group! {
    name = large;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(5));
    targets = large_table
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = flights
}
criterion_main!(benches, large);

/// The primary flight of a deck, flown in full as `skyaero run` flies it.
fn fly_deck(deck: &skyaero::Deck) -> Result<skyaero::Flight, skyaero::RunError> {
    Ok(deck
        .prepare()?
        .fly(skyaero::Fidelity::Full)?
        .primary()
        .clone())
}
