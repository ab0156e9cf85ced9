//! The manual's single-stage rocket with drogue and main under the measured-style wind, flown
//! by the planar engine (the in-plane run, SKYAERO's one run) and by the three-dimensional
//! model (the whole wind vector and the Earth's rotation in one flight, model §13). The 3-D
//! flight is meant to cost at most twice the planar one.

use criterion::{criterion_group, criterion_main, Criterion};
use skyaero::deck::{FlightModel, WindComponent};
use skyaero::example::manual_with_wind;
use skyaero::Fidelity;

fn planar_and_3d(c: &mut Criterion) {
    let mut planar = manual_with_wind();
    planar.wind.component = WindComponent::InPlane;
    let mut space = manual_with_wind();
    space.options.model = FlightModel::ThreeD;
    let planar = planar.prepare().expect("the manual deck prepares");
    let space = space.prepare().expect("the manual deck prepares");
    c.bench_function("manual with chutes and wind, planar (one run)", |b| {
        b.iter(|| {
            std::hint::black_box(&planar)
                .fly(Fidelity::Full)
                .expect("flies")
        })
    });
    c.bench_function("manual with chutes and wind, 3-D", |b| {
        b.iter(|| {
            std::hint::black_box(&space)
                .fly(Fidelity::Full)
                .expect("flies")
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = planar_and_3d
}
criterion_main!(benches);
