//! Preparing and flying a deck costs time in proportion to its tables: a thrust curve given at
//! ten times the points takes about ten times as long, not a hundred (each table lookup is a
//! binary search, and the step lands on each point once).

use skyaero::deck::ThrustPoint;
use skyaero::example::manual_single_stage;
use skyaero::{Deck, Fidelity};
use std::time::{Duration, Instant};

/// The manual rocket with its thrust curve resampled, linearly, to `n` points over its burn.
fn resampled(n: usize) -> Deck {
    let mut deck = manual_single_stage();
    let curve = deck.stages[0].thrust.clone();
    let end = curve.last().unwrap().time_s;
    let at = |t: f64| {
        let k = curve
            .partition_point(|p| p.time_s <= t)
            .clamp(1, curve.len() - 1);
        let (a, b) = (curve[k - 1], curve[k]);
        a.thrust_lbf + (b.thrust_lbf - a.thrust_lbf) * (t - a.time_s) / (b.time_s - a.time_s)
    };
    deck.stages[0].thrust = (0..n)
        .map(|i| {
            let time_s = end * i as f64 / (n - 1) as f64;
            ThrustPoint {
                time_s,
                thrust_lbf: at(time_s).max(0.0),
            }
        })
        .collect();
    deck
}

/// The shortest of `times` preparations and flights of a deck.
fn prepare_and_fly(deck: &Deck, times: usize) -> Duration {
    (0..times)
        .map(|_| {
            let start = Instant::now();
            let run = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
            assert!(run.primary().impact.time_s > 200.0);
            start.elapsed()
        })
        .min()
        .unwrap()
}

#[test]
fn preparing_and_flying_grow_in_proportion_to_the_thrust_table() {
    let small = prepare_and_fly(&resampled(20_000), 3);
    let large = prepare_and_fly(&resampled(200_000), 2);
    let ratio = large.as_secs_f64() / small.as_secs_f64();
    // Linear (or n log n) gives about 10-12; quadratic would give about 100. The bound leaves
    // room for a machine under load.
    assert!(
        ratio < 40.0,
        "10x the rows took {ratio:.1}x as long ({small:?} vs {large:?})"
    );
}
