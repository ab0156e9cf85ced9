//! Large tables: a thrust curve given by many rows flies like the same curve given by few. The
//! engine's cost per step must not grow with a table's length (precise mode lands a step on
//! every thrust row, so a lookup that scanned the table made flying quadratic in it).

use crate::deck::{Deck, EventMode, ThrustPoint};
use crate::example::manual_single_stage;
use crate::physics::propulsion::{vacuum_thrust_lbf, Motor};

/// Rows of the inflated table.
const LARGE_ROWS: usize = 200_000;

/// The manual deck with its thrust table written as vacuum thrust: the same motor, but a table
/// whose rows can be split without moving the curve (a sea-level table gains p0·A_e only where
/// the input is positive, so a new row inside its first or last segment would lift the curve).
fn vacuum_deck() -> Deck {
    let mut deck = manual_single_stage();
    let s = &mut deck.stages[0];
    for p in &mut s.thrust {
        p.thrust_lbf = vacuum_thrust_lbf(p.thrust_lbf, s.thrust_is_vacuum, s.nozzle_exit_area_ft2);
    }
    s.thrust_is_vacuum = true;
    deck
}

/// `deck` with stage 1's thrust table split into about `rows` rows of the same piecewise-linear
/// curve: each segment cut into equal parts, every original row kept.
fn inflated(deck: &Deck, rows: usize) -> Deck {
    let mut big = deck.clone();
    let old = &deck.stages[0].thrust;
    let parts = (rows - 1) / (old.len() - 1);
    let mut new = Vec::with_capacity(rows);
    new.push(old[0]);
    for w in old.windows(2) {
        let (a, b) = (w[0], w[1]);
        for j in 1..parts {
            let f = j as f64 / parts as f64;
            new.push(ThrustPoint {
                time_s: a.time_s + (b.time_s - a.time_s) * f,
                thrust_lbf: a.thrust_lbf + (b.thrust_lbf - a.thrust_lbf) * f,
            });
        }
        new.push(b);
    }
    big.stages[0].thrust = new;
    big
}

#[test]
fn the_inflated_table_is_the_same_curve() {
    let deck = vacuum_deck();
    let big = inflated(&deck, LARGE_ROWS);
    assert!(big.stages[0].thrust.len() > LARGE_ROWS * 9 / 10);
    let small = Motor::from_stage(&deck.stages[0]).unwrap();
    let large = Motor::from_stage(&big.stages[0]).unwrap();
    assert_eq!(small.burn_time_s(), large.burn_time_s());
    let total = small.total_impulse_lbf_s();
    assert!((large.total_impulse_lbf_s() - total).abs() < 1e-9 * total);
    for k in 0..=1000 {
        let t = small.burn_time_s() * k as f64 / 1000.0;
        let (a, b) = (small.vacuum_thrust_at(t), large.vacuum_thrust_at(t));
        assert!((a - b).abs() < 1e-9 * a.abs().max(1.0), "{t}: {a} vs {b}");
    }
}

#[test]
fn a_thrust_table_of_200k_rows_flies_to_the_same_apogee() {
    let deck = vacuum_deck();
    let big = inflated(&deck, LARGE_ROWS);
    let small = deck
        .prepare()
        .unwrap()
        .fly(crate::sim::Fidelity::Full)
        .unwrap()
        .primary()
        .clone();
    let large = big
        .prepare()
        .unwrap()
        .fly(crate::sim::Fidelity::Full)
        .unwrap()
        .primary()
        .clone();
    // Precise mode lands a step on every row of the large table, so its burn is integrated
    // with far finer steps than the 0.05 s steps of the small one; RK4 at 0.05 s between the
    // curve's kinks is accurate within this (both land on the back-pressure cut-in and
    // cut-off as well).
    let (a, b) = (small.apogee.altitude_ft, large.apogee.altitude_ft);
    assert!((a - b).abs() < 5e-6 * a, "apogee {a} vs {b} ft");
    let (a, b) = (small.impact.range_ft, large.impact.range_ft);
    assert!((a - b).abs() < 0.05, "impact range {a} vs {b} ft");
}

#[test]
fn a_thrust_table_of_200k_rows_flies_the_vba_steps_alike() {
    // VBA-compatible mode steps on its own grid whatever the table: the two flights take the
    // same steps, and differ only by the rounding of the interpolated rows.
    let mut deck = vacuum_deck();
    deck.options.event_mode = EventMode::VbaCompatible;
    let big = inflated(&deck, LARGE_ROWS);
    let small = deck
        .prepare()
        .unwrap()
        .fly(crate::sim::Fidelity::Full)
        .unwrap()
        .primary()
        .clone();
    let large = big
        .prepare()
        .unwrap()
        .fly(crate::sim::Fidelity::Full)
        .unwrap()
        .primary()
        .clone();
    let (a, b) = (small.apogee.altitude_ft, large.apogee.altitude_ft);
    assert!((a - b).abs() < 1e-9 * a, "apogee {a} vs {b} ft");
    assert_eq!(small.rows.len(), large.rows.len());
}
