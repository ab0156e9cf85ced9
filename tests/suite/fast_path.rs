//! The dispersion fast path (`Prepared::fly_fast`) against `run`: on every sample deck, and on
//! windy and VBA-compatible variants, apogee within 1e-6 relative and impact within 1 ft (range)
//! and 0.05 s (time); the events it keeps are the same ones, and it carries the on-line Coriolis
//! perturbation to the same impact correction within 1 ft + 1 %.

use crate::support::fly_deck;
use skyaero::deck::{EventMode, WindPoint};
use skyaero::example::samples;
use skyaero::WindComponent;

fn check(name: &str, deck: &skyaero::Deck) {
    let exact = fly_deck(deck).unwrap();
    let fast = deck
        .prepare()
        .unwrap()
        .fly(skyaero::Fidelity::Fast)
        .unwrap()
        .primary()
        .clone();
    let rel = |a: f64, b: f64| ((a - b) / a).abs();
    let (a, b) = (exact.apogee, fast.apogee);
    eprintln!(
        "{name}: apogee {:e} rel, impact {:.4} ft {:.4} s, rows {} → {}",
        rel(a.altitude_ft, b.altitude_ft),
        exact.impact.range_ft - fast.impact.range_ft,
        exact.impact.time_s - fast.impact.time_s,
        exact.rows.len(),
        fast.rows.len()
    );
    assert!(rel(a.altitude_ft, b.altitude_ft) < 1e-6, "{name} apogee");
    assert!((a.time_s - b.time_s).abs() < 1e-3, "{name} apogee time");
    assert!(
        (exact.impact.range_ft - fast.impact.range_ft).abs() < 1.0,
        "{name} impact"
    );
    assert!(
        (exact.impact.time_s - fast.impact.time_s).abs() < 0.05,
        "{name} impact time"
    );
    let (ca, cb) = (exact.coriolis_online, fast.coriolis_online);
    eprintln!(
        "{name}: Coriolis downrange {:.3} / {:.3} ft, crossrange {:.3} / {:.3} ft",
        ca.impact_downrange_change_ft,
        cb.impact_downrange_change_ft,
        ca.impact_crossrange_change_ft,
        cb.impact_crossrange_change_ft
    );
    let close = |a: f64, b: f64| (a - b).abs() <= 1.0 + 1e-2 * a.abs();
    assert!(
        close(ca.impact_downrange_change_ft, cb.impact_downrange_change_ft),
        "{name} Coriolis downrange"
    );
    assert!(
        close(
            ca.impact_crossrange_change_ft,
            cb.impact_crossrange_change_ft
        ),
        "{name} Coriolis crossrange"
    );
    assert!(
        (ca.impact_time_change_s - cb.impact_time_change_s).abs() < 0.05,
        "{name} Coriolis time"
    );
    assert!(
        fast.rows.is_empty(),
        "{name}: the fast path records no rows"
    );
    let names = |f: &skyaero::Flight| f.events.iter().map(|e| e.event).collect::<Vec<_>>();
    assert_eq!(names(&exact), names(&fast), "{name}");
}

#[test]
fn the_fast_path_agrees_with_run_on_every_sample() {
    for (name, deck) in samples() {
        check(name, &deck);
        let mut windy = deck.clone();
        windy.wind.component = WindComponent::InPlane;
        windy.wind.profile = [(0.0, 10.0), (3_000.0, 25.0), (30_000.0, 60.0)]
            .iter()
            .map(|&(h, n)| WindPoint {
                altitude_agl_ft: h,
                north_fps: n,
                east_fps: 5.0,
            })
            .collect();
        check(&format!("{name} windy"), &windy);
        let mut vba = deck.clone();
        vba.options.event_mode = EventMode::VbaCompatible;
        check(&format!("{name} vba"), &vba);
    }
}

/// The bound holds for perturbed decks too: every uncertainty of the bundled study on, each run
/// flown both ways with the same draws.
#[test]
fn the_fast_path_agrees_with_run_on_perturbed_runs() {
    use skyaero::dispersion::{apply, draw, Uncertainties};
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/samples/manual-uncertainties.toml"
    ))
    .unwrap();
    let model = Uncertainties::parse(&text, "manual-uncertainties.toml").unwrap();
    for (name, nominal) in samples() {
        if !name.starts_with("manual") {
            continue;
        }
        for index in 0..24 {
            let deck = apply(&nominal, &model, &draw(&model, 5, index)).unwrap();
            let exact = deck
                .prepare()
                .unwrap()
                .fly(skyaero::Fidelity::Full)
                .unwrap();
            let fast = deck
                .prepare()
                .unwrap()
                .fly(skyaero::Fidelity::Fast)
                .unwrap();
            let (a, b) = (
                exact.primary().apogee.altitude_ft,
                fast.primary().apogee.altitude_ft,
            );
            assert!(
                ((a - b) / a).abs() < 1e-6,
                "{name} run {index}: apogee {a} / {b}"
            );
            let (p, q) = (exact.impact().point, fast.impact().point);
            let miss = (p.downrange_ft - q.downrange_ft).hypot(p.crossrange_ft - q.crossrange_ft);
            assert!(miss < 1.0, "{name} run {index}: impact {miss} ft apart");
        }
    }
}
