//! Property tests over generated plausible decks: whatever the deck, the engine does not
//! panic, returns within the simulated-time bound, never gains mass, stays above the impact
//! altitude until impact and reports its events in time order; and with no thrust and no drag
//! it conserves the total energy v²/2 − g₀R²/(R+h) of the model's inverse-square gravity
//! (model §3: g(h) = g₀ (R/(R+h))²) to the integrator's tolerance.

use crate::support::fly_deck;
use proptest::prelude::*;
use skyaero::deck::{EventMode, WindPoint};
use skyaero::example::{air_launch, manual_single_stage, rockoon, rx450, two_stage_dart};
use skyaero::WindComponent;
use skyaero::{Deck, Flight, RunError};

/// The knobs a user turns, in plausible ranges.
#[derive(Debug, Clone)]
struct Knobs {
    base: usize,
    temperature_f: f64,
    latitude_deg: f64,
    qe_deg: f64,
    rail_ft: f64,
    wavelength_ft: f64,
    structure: f64,
    payload_lb: f64,
    thrust: f64,
    drag: f64,
    wind_fps: f64,
    wind: WindComponent,
    general_s: f64,
    chute_s: f64,
    vba: bool,
    max_time_s: f64,
}

fn knobs() -> impl Strategy<Value = Knobs> {
    (
        (0usize..5, -20.0..120.0f64, -60.0..60.0f64, 60.0..89.5f64),
        (0.25..30.0f64, 100.0..1000.0f64, 0.6..1.6f64, 0.0..15.0f64),
        (0.9..2.0f64, 0.5..2.0f64, 0.0..40.0f64, 0usize..3),
        (0.01..0.1f64, 0.002..0.05f64, proptest::bool::weighted(0.2)),
        prop_oneof![4 => Just(100_000.0), 1 => 5.0..400.0f64],
    )
        .prop_map(
            |(
                (base, temperature_f, latitude_deg, qe_deg),
                (rail_ft, wavelength_ft, structure, payload_lb),
                (thrust, drag, wind_fps, wind),
                (general_s, chute_s, vba),
                max_time_s,
            )| Knobs {
                base,
                temperature_f,
                latitude_deg,
                qe_deg,
                rail_ft,
                wavelength_ft,
                structure,
                payload_lb,
                thrust,
                drag,
                wind_fps,
                wind: [
                    WindComponent::None,
                    WindComponent::InPlane,
                    WindComponent::CrossPlane,
                ][wind],
                general_s,
                chute_s,
                vba,
                max_time_s,
            },
        )
}

fn deck(k: &Knobs) -> Deck {
    let mut d = [
        manual_single_stage,
        two_stage_dart,
        air_launch,
        rockoon,
        rx450,
    ][k.base]();
    d.site.launch_temperature_f = k.temperature_f;
    d.site.latitude_deg = k.latitude_deg;
    d.initial.quadrant_elevation_deg = k.qe_deg;
    if d.initial.physical_launcher_length_ft > 1.0 {
        d.initial.physical_launcher_length_ft = k.rail_ft;
    }
    d.initial.yaw_wavelength_ft = k.wavelength_ft;
    for s in &mut d.stages {
        s.structure_weight_lb *= k.structure;
        s.payload_weight_lb += k.payload_lb * s.payload_weight_lb.min(1.0);
        for p in &mut s.thrust {
            p.thrust_lbf *= k.thrust;
        }
        for p in &mut s.drag {
            p.cd_power_on *= k.drag;
        }
    }
    d.wind.component = k.wind;
    d.wind.profile = vec![
        WindPoint {
            altitude_agl_ft: 0.0,
            north_fps: k.wind_fps,
            east_fps: 0.5 * k.wind_fps,
        },
        WindPoint {
            altitude_agl_ft: 20_000.0,
            north_fps: 2.0 * k.wind_fps,
            east_fps: -k.wind_fps,
        },
    ];
    d.steps.general_s = k.general_s;
    d.steps.drogue_s = k.chute_s;
    d.steps.main_s = k.chute_s;
    if k.vba {
        d.options.event_mode = EventMode::VbaCompatible;
        // Chute steps throughout: keep the case fast.
        d.steps.drogue_s = d.steps.drogue_s.max(0.02);
        d.steps.main_s = d.steps.main_s.max(0.02);
    }
    d.options.max_time_s = k.max_time_s;
    d
}

fn check_flight(d: &Deck, f: &Flight) -> Result<(), TestCaseError> {
    let rows = &f.rows;
    prop_assert!(rows.len() >= 2, "{} rows", rows.len());
    let last = rows[rows.len() - 1];
    prop_assert!(
        last.talo_s <= d.options.max_time_s + 1e-9,
        "returned at {} s, past the {} s bound",
        last.talo_s,
        d.options.max_time_s
    );
    for w in rows.windows(2) {
        prop_assert!(
            w[1].talo_s >= w[0].talo_s,
            "time went back: {} → {}",
            w[0].talo_s,
            w[1].talo_s
        );
        prop_assert!(
            w[1].mass_slug <= w[0].mass_slug * (1.0 + 1e-12),
            "mass grew at {} s: {} → {} slug",
            w[1].talo_s,
            w[0].mass_slug,
            w[1].mass_slug
        );
    }
    let ground = d.initial.impact_altitude_ft;
    for r in &rows[..rows.len() - 1] {
        prop_assert!(
            r.altitude_ft >= ground - 1e-6,
            "below the impact altitude {ground} ft at {} s ({} ft) before impact",
            r.talo_s,
            r.altitude_ft
        );
    }
    for w in f.events.windows(2) {
        prop_assert!(
            w[1].time_s >= w[0].time_s,
            "events out of order: {} at {} s before {} at {} s",
            w[0].event,
            w[0].time_s,
            w[1].event,
            w[1].time_s
        );
    }
    prop_assert!(f.impact.time_s <= d.options.max_time_s + 1e-9);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// 1,000 decks: every run either flies (and obeys the invariants) or fails with a typed
    /// physical error — never a panic, never past the time bound.
    #[test]
    fn generated_decks_fly_within_the_invariants(k in knobs()) {
        let d = deck(&k);
        match fly_deck(&d) {
            Ok(f) => check_flight(&d, &f)?,
            Err(RunError::NoImpact { max_time_s, .. }) => {
                prop_assert_eq!(max_time_s, d.options.max_time_s);
            }
            Err(RunError::NeverLeftLauncher { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected failure: {e}"),
        }
    }
}

/// With the drag table zeroed and no chute phases, everything after the last burnout is
/// ballistic: the energy per unit mass is constant.
fn ballistic(k: &Knobs) -> Deck {
    let mut d = deck(k);
    d.options.max_time_s = 100_000.0;
    d.wind.component = WindComponent::None;
    for s in &mut d.stages {
        for p in &mut s.drag {
            p.cd_power_on = 0.0;
            p.cp_base = 0.0;
        }
    }
    for (i, p) in d.phases.iter_mut().enumerate() {
        // Phases 1, 2 (pre-ignition chute), 12, 13 (drogue, main) carry chutes.
        if matches!(i + 1, 2 | 12 | 13) {
            p.enabled = false;
        }
    }
    // The last enabled phase runs to impact.
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn with_no_thrust_and_no_drag_energy_is_conserved(k in knobs()) {
        let d = ballistic(&k);
        let f = match fly_deck(&d) {
            Ok(f) => f,
            Err(RunError::NeverLeftLauncher { .. }) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let g0 = f.derived.launch_site_g_fps2;
        let r = f.derived.launch_site_earth_radius_ft;
        let last_thrust = f.rows.iter().rposition(|row| row.thrust_lbf > 0.0).unwrap_or(0);
        let coast = &f.rows[last_thrust + 1..];
        prop_assume!(coast.len() > 10);
        let energy = |row: &skyaero::flight::SolutionRow| {
            0.5 * (row.vz_fps * row.vz_fps + row.vx_fps * row.vx_fps) - g0 * r * r / (r + row.altitude_ft)
        };
        let e0 = energy(&coast[0]);
        let scale = coast
            .iter()
            .map(|row| 0.5 * (row.vz_fps * row.vz_fps + row.vx_fps * row.vx_fps))
            .fold(g0 * 1000.0, f64::max);
        for row in coast {
            prop_assert!(row.drag_lbf == 0.0, "drag {} lbf at {} s", row.drag_lbf, row.talo_s);
            let de = (energy(row) - e0).abs();
            prop_assert!(
                de <= 1e-6 * scale,
                "energy drifted by {de:.3e} ft²/s² (scale {scale:.3e}) at {} s",
                row.talo_s
            );
        }
    }
}

/// The properties above are not vacuous: most generated decks fly to impact, and the energy
/// check sees long ballistic arcs.
#[test]
fn most_generated_decks_fly_to_impact() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut flown, mut ballistic_arcs) = (0, 0);
    for _ in 0..200 {
        let k = knobs().new_tree(&mut runner).unwrap().current();
        if fly_deck(&deck(&k)).is_ok() {
            flown += 1;
        }
        if let Ok(f) = fly_deck(&ballistic(&k)) {
            let last = f.rows.iter().rposition(|r| r.thrust_lbf > 0.0).unwrap_or(0);
            if f.rows.len() - last > 100 {
                ballistic_arcs += 1;
            }
        }
    }
    assert!(flown >= 150, "only {flown} of 200 decks flew");
    assert!(
        ballistic_arcs >= 150,
        "only {ballistic_arcs} of 200 ballistic arcs"
    );
}
