//! The manual's single-stage rocket (AeroTech M1939, drogue and main) at the manual's default
//! steps, whole flight. Target: median under 2 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use skyaero::deck::EventMode;
use skyaero::example::manual_single_stage;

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

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = flights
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
