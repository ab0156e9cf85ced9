//! Engine acceptance tests: closed-form solutions, the model document's check values, mass
//! bookkeeping, event timing in both modes, and bounded failure on impossible decks.

use crate::deck::example::{manual_single_stage, phase_table};
use crate::deck::Deck;
use crate::deck::{DragPoint, EventMode, Stage, ThrustPoint};
use crate::physics::atmosphere::{Atmosphere, AtmosphereSite, STANDARD_GRAVITY_FPS2};
use crate::physics::gravity::Gravity;
use crate::sim::{fly_primary as run, RunError};

/// A stage with no drag at any Mach.
fn dragless_stage(structure_lb: f64, propellant_lb: f64, thrust: Vec<ThrustPoint>) -> Stage {
    Stage {
        propellant_weight_lb: propellant_lb,
        structure_weight_lb: structure_lb,
        payload_weight_lb: 0.0,
        motor_name: String::new(),
        thrust_is_vacuum: true,
        nozzle_exit_area_ft2: 0.0,
        thrust,
        drag: vec![DragPoint {
            mach: 0.0,
            cd_power_on: 0.0,
            cp_base: 0.0,
        }],
        reference_area_ft2: 0.1,
    }
}

/// A drag-free coast from the ground with the given velocity components (phase 1 only).
fn ballistic_deck(vx: f64, vz: f64) -> Deck {
    let mut d = manual_single_stage();
    d.phases = phase_table(&[(1, 9999.0)]);
    d.stages = vec![dragless_stage(10.0, 0.0, vec![])];
    d.initial.vx_fps = vx;
    d.initial.vz_fps = vz;
    d.initial.altitude_ft = 0.0;
    d.initial.impact_altitude_ft = 0.0;
    d
}

#[test]
fn drag_free_parabola() {
    let (vx, vz) = (50.0, 100.0);
    let d = ballistic_deck(vx, vz);
    let f = run(&d).unwrap();
    // g varies by 2h/R ≈ 1.5e-5 over the 155 ft apogee: take it at the launch latitude, h = 0.
    let g = Gravity::new(d.site.latitude_deg).sea_level_fps2;
    let t_apogee = vz / g;
    let h_apogee = vz * vz / (2.0 * g);
    let apogee = f.event("apogee").unwrap();
    let impact = f.event("impact").unwrap();
    assert!(
        (apogee.time_s - t_apogee).abs() < 1e-3,
        "{} vs {t_apogee}",
        apogee.time_s
    );
    assert!(
        (apogee.altitude_ft - h_apogee).abs() < 0.01,
        "{} vs {h_apogee}",
        apogee.altitude_ft
    );
    assert!(
        (impact.time_s - 2.0 * t_apogee).abs() < 1e-3,
        "{}",
        impact.time_s
    );
    assert!(
        (impact.range_ft - vx * 2.0 * t_apogee).abs() < 0.05,
        "{}",
        impact.range_ft
    );
    // The apogee is located inside the step, not at a step end (dt = 0.05 s).
    let frac = (apogee.time_s / d.steps.general_s).fract();
    assert!(
        frac > 1e-3 && frac < 0.999,
        "apogee at a step boundary: {}",
        apogee.time_s
    );
}

#[test]
fn vertical_burn_follows_the_rocket_equation() {
    let (thrust, tb, wp, ws) = (300.0, 4.0, 10.0, 40.0);
    let mut d = manual_single_stage();
    d.phases = phase_table(&[(3, 0.0), (4, tb), (5, 9999.0)]);
    d.stages = vec![dragless_stage(
        ws,
        wp,
        vec![
            ThrustPoint {
                time_s: 0.0,
                thrust_lbf: thrust,
            },
            ThrustPoint {
                time_s: tb,
                thrust_lbf: thrust,
            },
        ],
    )];
    d.initial.quadrant_elevation_deg = 90.0;
    d.initial.simulation_launcher_length_ft = Some(0.0);
    d.initial.altitude_ft = 0.0;
    d.initial.impact_altitude_ft = 0.0;
    let f = run(&d).unwrap();
    let bo = f.event("burnout_1").unwrap();
    assert_eq!(bo.time_s, tb);
    let isp = thrust * tb / wp;
    let c = isp * STANDARD_GRAVITY_FPS2;
    let (m0, m1) = (wp + ws, ws); // in lb; ratios only
    let mdot = (m0 - m1) / tb;
    let grav = Gravity::new(d.site.latitude_deg);
    // Gravity falls by 2h/R over the burn; use the mean over the path (h ≈ 4,000 ft).
    let g_mean = 0.5 * (grav.at(0.0) + grav.at(bo.altitude_ft));
    let v = c * (m0 / m1).ln() - g_mean * tb;
    let h = c * tb - c * m1 / mdot * (m0 / m1).ln() - 0.5 * g_mean * tb * tb;
    assert!(
        (bo.velocity_fps - v).abs() < 0.05,
        "{} vs {v}",
        bo.velocity_fps
    );
    assert!(
        (bo.altitude_ft - h).abs() < 0.5,
        "{} vs {h}",
        bo.altitude_ft
    );
}

#[test]
fn terminal_descent_under_an_open_chute() {
    let mut d = manual_single_stage();
    d.phases = phase_table(&[(13, 9999.0)]);
    d.stages = vec![dragless_stage(30.0, 0.0, vec![])];
    d.initial.altitude_ft = 12_000.0;
    d.initial.impact_altitude_ft = 1000.0;
    d.chutes.inflation_time_constant_s = 0.2;
    d.options.print_interval_s = 0.0;
    let f = run(&d).unwrap();
    let atm = Atmosphere::new(
        d.options.atmosphere,
        AtmosphereSite {
            launch_temperature_f: d.site.launch_temperature_f,
            site_altitude_ft: d.initial.altitude_ft,
            latitude_deg: d.site.latitude_deg,
        },
    );
    let grav = Gravity::new(d.site.latitude_deg);
    let cd_s = d.chutes.main.cd * d.chutes.main.area_ft2();
    for target in [9000.0, 3000.0] {
        let row = f.rows.iter().find(|r| r.altitude_ft <= target).unwrap();
        let rho = atm.at(row.altitude_ft).density_slug_ft3;
        let w = row.mass_slug * grav.at(row.altitude_ft);
        let vt = (2.0 * w / (rho * cd_s)).sqrt();
        assert!(
            (row.velocity_fps - vt).abs() / vt < 2e-3,
            "at {} ft: {} vs {vt}",
            row.altitude_ft,
            row.velocity_fps
        );
    }
}

#[test]
fn propellant_is_used_up_and_separation_drops_the_stage() {
    let d = manual_single_stage();
    let f = run(&d).unwrap();
    let bo = f.event("burnout_1").unwrap();
    let row = f
        .rows
        .iter()
        .find(|r| r.talo_s == bo.time_s && r.phase == 5)
        .unwrap();
    let ws = d.stages[0].structure_weight_lb + d.stages[0].payload_weight_lb;
    assert!(
        (row.mass_slug - ws / STANDARD_GRAVITY_FPS2).abs() < 1e-12,
        "{}",
        row.mass_slug
    );

    // Two stages: stage 1 burns, coasts, separates; stage 2 is a dart.
    let mut two = d.clone();
    let mut dart = dragless_stage(8.0, 0.0, vec![]);
    dart.drag = d.stages[0].drag.clone();
    two.stages.push(dart);
    two.phases = phase_table(&[(3, 0.0), (4, 6.95), (5, 1.0), (8, 9999.0)]);
    let f = run(&two).unwrap();
    let sep = f.event("separation_1").unwrap();
    assert!((sep.time_s - 7.95).abs() < 1e-12);
    let before = f
        .rows
        .iter()
        .find(|r| r.talo_s == sep.time_s && r.phase == 5)
        .unwrap();
    let after = f
        .rows
        .iter()
        .find(|r| r.talo_s == sep.time_s && r.phase == 8)
        .unwrap();
    let dropped = (before.mass_slug - after.mass_slug) * STANDARD_GRAVITY_FPS2;
    assert!(
        (dropped - ws).abs() < 1e-9,
        "dropped {dropped} lb, expected {ws}"
    );
    assert!((after.mass_slug * STANDARD_GRAVITY_FPS2 - 8.0).abs() < 1e-9);
}

#[test]
fn organic_events_fall_exactly_on_their_times() {
    let d = manual_single_stage();
    let f = run(&d).unwrap();
    assert_eq!(f.event("burnout_1").unwrap().time_s, 6.95);
    assert_eq!(f.event("drogue_deploy").unwrap().time_s, 6.95 + 23.4);
    assert_eq!(f.event("main_deploy").unwrap().time_s, 6.95 + 23.4 + 135.0);
    // Launcher exit at the simulation launcher length, to the root finder's precision.
    let exit = f.event("launcher_exit").unwrap();
    let travelled = (exit.altitude_ft - d.initial.altitude_ft)
        / d.initial.quadrant_elevation_deg.to_radians().sin();
    assert!(
        (travelled - f.derived.simulation_launcher_length_ft).abs() < 1e-6,
        "{travelled}"
    );
}

#[test]
fn apogee_and_impact_are_located_to_a_millisecond() {
    let d = manual_single_stage();
    let f = run(&d).unwrap();
    // The event rows sit on the crossing: Vz = 0 at apogee and h = impact altitude at impact,
    // to far better than what 1 ms of flight changes (g·1 ms and V·1 ms).
    let at = |name: &str| {
        let t = f.event(name).unwrap().time_s;
        *f.rows.iter().find(|r| r.talo_s == t).unwrap()
    };
    let apogee = at("apogee");
    assert!(
        apogee.vz_fps.abs() < 32.2 * 1e-3 * 1e-3,
        "Vz at apogee {}",
        apogee.vz_fps
    );
    let impact = at("impact");
    let miss = (impact.altitude_ft - d.initial.impact_altitude_ft).abs();
    assert!(
        miss < impact.velocity_fps * 1e-3 * 1e-3,
        "impact altitude off by {miss} ft"
    );
    let row_max = f
        .rows
        .iter()
        .map(|r| r.altitude_ft)
        .fold(f64::MIN, f64::max);
    assert!(f.event("apogee").unwrap().altitude_ft >= row_max - 1e-9);
    // A ten times smaller step moves the events by integration error only (a few ms).
    let mut fine = d.clone();
    fine.steps.general_s /= 10.0;
    let g = run(&fine).unwrap();
    for name in ["apogee", "impact", "launcher_exit", "liftoff"] {
        let (a, b) = (f.event(name).unwrap(), g.event(name).unwrap());
        assert!(
            (a.time_s - b.time_s).abs() < 5e-3,
            "{name}: {} vs {}",
            a.time_s,
            b.time_s
        );
    }
}

#[test]
fn vba_mode_times_events_to_the_end_of_the_step() {
    let mut d = manual_single_stage();
    d.options.event_mode = EventMode::VbaCompatible;
    d.options.print_interval_s = 0.0;
    let f = run(&d).unwrap();
    let dt = d.steps.general_s;
    let exit = f.event("launcher_exit").unwrap();
    let k = exit.time_s / dt;
    assert!(
        (k - k.round()).abs() < 1e-9,
        "launcher exit {} is not a step end",
        exit.time_s
    );
    // Impact range is the mean of the two rows around the crossing (S10).
    let n = f.rows.len();
    let (a, b) = (&f.rows[n - 2], &f.rows[n - 1]);
    let impact = f.event("impact").unwrap();
    assert!(
        a.altitude_ft > d.initial.impact_altitude_ft
            && b.altitude_ft <= d.initial.impact_altitude_ft
    );
    assert_eq!(impact.range_ft, 0.5 * (a.range_ft + b.range_ft));
    assert_eq!(impact.time_s, b.talo_s);
    // Apogee by the slides' estimate from the last row with Vz > 0: H = H_i + Vz_i²/(2g).
    let apogee = f.event("apogee").unwrap();
    let i = f
        .rows
        .windows(2)
        .position(|w| w[0].vz_fps > 0.0 && w[1].vz_fps <= 0.0)
        .unwrap();
    let r = &f.rows[i];
    let g = Gravity::new(d.site.latitude_deg).at(r.altitude_ft);
    assert!((apogee.altitude_ft - (r.altitude_ft + r.vz_fps * r.vz_fps / (2.0 * g))).abs() < 1e-9);
    assert!((apogee.time_s - (r.talo_s + r.vz_fps / g)).abs() < 1e-12);
}

#[test]
fn precise_chute_step_window_stays_within_tolerance() {
    // The precise mode returns to the general step 0.25τ after a chute opens; impact must agree
    // with the chute step flown throughout to 1 ms and 0.01 ft (the stated tolerance).
    let d = manual_single_stage();
    let f = run(&d).unwrap();
    let mut all_fine = d.clone();
    all_fine.options.chute_fine_step_time_constants = 1e6;
    let g = run(&all_fine).unwrap();
    let (a, b) = (f.event("impact").unwrap(), g.event("impact").unwrap());
    assert!(
        (a.time_s - b.time_s).abs() < 1e-3,
        "{} vs {}",
        a.time_s,
        b.time_s
    );
    assert!(
        (a.range_ft - b.range_ft).abs() < 0.01,
        "{} vs {}",
        a.range_ft,
        b.range_ft
    );
}

#[test]
fn a_rocket_too_heavy_for_its_motor_never_leaves_the_launcher() {
    let mut d = manual_single_stage();
    d.stages[0].structure_weight_lb = 2000.0;
    match run(&d) {
        Err(RunError::NeverLeftLauncher { travelled_ft, .. }) => assert_eq!(travelled_ft, 0.0),
        other => panic!("expected NeverLeftLauncher, got {other:?}"),
    }
}

#[test]
fn a_flight_that_cannot_reach_impact_stops_at_the_time_bound() {
    let mut d = manual_single_stage();
    d.options.max_time_s = 60.0;
    match run(&d) {
        Err(e @ RunError::NoImpact { .. }) => assert!(e.to_string().contains("60")),
        other => panic!("expected NoImpact, got {other:?}"),
    }
    // A balloon that floats: a chute phase from altitude with an impact altitude above it is
    // rejected... and a coast upward forever is bounded by the time limit.
    let mut up = ballistic_deck(0.0, 50_000.0);
    up.options.max_time_s = 500.0;
    assert!(matches!(run(&up), Err(RunError::NoImpact { .. })));
}

#[test]
fn no_enabled_phase_is_a_clear_error() {
    let mut d = manual_single_stage();
    d.phases = phase_table(&[]);
    let e = run(&d).unwrap_err();
    assert!(e.to_string().contains("no phase is enabled"), "{e}");
}

#[test]
fn runs_are_deterministic_and_parallel_safe() {
    use rayon::prelude::*;
    let d = manual_single_stage();
    let reference = run(&d).unwrap();
    let flights: Vec<_> = (0..8).into_par_iter().map(|_| run(&d).unwrap()).collect();
    for f in flights {
        assert_eq!(f, reference);
    }
}

#[test]
fn ascent_flies_the_finite_inertia_wind_and_descent_the_physical_wind() {
    use crate::deck::{Wind, WindComponent, WindPoint};
    use crate::physics::inertia::wind_factor;
    let mut d = manual_single_stage();
    d.wind = Wind {
        component: WindComponent::InPlane,
        profile: vec![
            WindPoint {
                altitude_agl_ft: 0.0,
                north_fps: 10.0,
                east_fps: 0.0,
            },
            WindPoint {
                altitude_agl_ft: 20_000.0,
                north_fps: 30.0,
                east_fps: 0.0,
            },
        ],
    };
    d.options.print_interval_s = 0.0;
    let f = run(&d).unwrap();
    let lambda = d.wavenumber_rad_per_ft();
    let sin_qe = d.initial.quadrant_elevation_deg.to_radians().sin();
    let mut ascent = 0;
    let mut descent = 0;
    for r in f.rows.iter().filter(|r| r.phase != 3) {
        let w = 10.0 + 20.0 * (r.altitude_ft - d.initial.impact_altitude_ft) / 20_000.0;
        assert!((r.wind_physical_fps - w).abs() < 1e-9, "{r:?}");
        if r.vz_fps > 0.0 {
            let sigma = lambda * (r.altitude_ft - d.initial.altitude_ft) / sin_qe;
            assert!((r.wind_factor - wind_factor(sigma)).abs() < 1e-12);
            assert!((r.wind_simulated_fps - r.wind_factor * w).abs() < 1e-9);
            ascent += 1;
        } else {
            assert_eq!(r.wind_simulated_fps, r.wind_physical_fps);
            descent += 1;
        }
    }
    assert!(ascent > 100 && descent > 100);
    // The rocket weathercocks into the wind on ascent and drifts with it under the chutes:
    // compared with no wind, apogee range is smaller and the impact is further downwind.
    let calm = run(&manual_single_stage()).unwrap();
    assert!(f.apogee.range_ft < calm.apogee.range_ft);
    assert!(f.impact.range_ft > calm.impact.range_ft + 1000.0);
}

#[test]
fn every_event_has_a_solution_row() {
    for (name, deck) in crate::example::samples() {
        let f = run(&deck).unwrap();
        assert!(
            f.rows.windows(2).all(|w| w[0].talo_s <= w[1].talo_s),
            "{name}: rows out of order"
        );
        for e in &f.events {
            assert!(
                f.rows.iter().any(|r| r.talo_s == e.time_s),
                "{name}: no Solution row at {} ({} s)",
                e.event,
                e.time_s
            );
        }
    }
}

#[test]
fn three_stages_fly_all_thirteen_phases() {
    let mut d = manual_single_stage();
    let motor = d.stages[0].clone();
    d.stages = vec![motor.clone(), motor.clone(), motor];
    d.stages[0].structure_weight_lb = 60.0;
    d.stages[1].structure_weight_lb = 20.0;
    d.stages[2].structure_weight_lb = 8.0;
    d.stages[2].payload_weight_lb = 2.0;
    // 1–2: drop and hang on the pre-ignition chute; 4: first burn on a virtual launcher; then
    // every coast, ignition and burn of stages 2 and 3, drogue and main.
    d.phases = phase_table(&[
        (1, 1.0),
        (2, 3.0),
        (4, 6.95),
        (5, 1.0),
        (6, 0.5),
        (7, 6.95),
        (8, 1.0),
        (9, 0.5),
        (10, 6.95),
        (11, 60.0),
        (12, 120.0),
        (13, 9999.0),
    ]);
    d.initial.altitude_ft = 20_000.0;
    d.initial.impact_altitude_ft = 1000.0;
    d.initial.physical_launcher_length_ft = 0.25;
    d.options.max_time_s = 20_000.0;
    let f = run(&d).unwrap();
    for name in [
        "liftoff",
        "pre_ignition_chute",
        "ignition_1",
        "launcher_exit",
        "burnout_1",
        "separation_1",
        "ignition_2",
        "burnout_2",
        "separation_2",
        "ignition_3",
        "burnout_3",
        "apogee",
        "drogue_deploy",
        "main_deploy",
        "impact",
    ] {
        assert!(f.event(name).is_some(), "missing {name}");
    }
    let flown: Vec<u8> = f
        .phases
        .iter()
        .filter(|p| p.start_s.is_some())
        .map(|p| p.number)
        .collect();
    assert_eq!(flown, vec![1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]);
    // Stage 3 alone after the second separation: 10 lb propellant, 8 lb structure, 2 lb payload.
    let sep2 = f.event("separation_2").unwrap().time_s;
    let after = f
        .rows
        .iter()
        .find(|r| r.talo_s == sep2 && r.phase == 9)
        .unwrap();
    assert!((after.mass_slug * STANDARD_GRAVITY_FPS2 - 20.0).abs() < 1e-9);
    let last = f.rows.last().unwrap();
    assert!((last.mass_slug * STANDARD_GRAVITY_FPS2 - 10.0).abs() < 1e-9);
}

#[test]
fn decks_round_trip_through_json_and_toml() {
    for (name, deck) in crate::example::samples() {
        let json = Deck::from_json(&deck.to_json()).unwrap();
        assert_eq!(json, deck, "{name} via JSON");
        let toml = Deck::from_toml(&deck.to_toml().unwrap()).unwrap();
        assert_eq!(toml, deck, "{name} via TOML");
    }
}

/// The manual rocket flown with a Solution row at every step.
fn manual_every_step() -> Deck {
    let mut d = manual_single_stage();
    d.options.print_interval_s = 0.0;
    d
}

#[test]
fn a_step_ends_at_the_back_pressure_cut_off_between_thrust_points() {
    let d = manual_every_step();
    let f = run(&d).unwrap();
    // The first row without thrust after thrust began: where the step landed.
    let first_on = f.rows.iter().position(|r| r.thrust_lbf > 0.0).unwrap();
    let off = first_on
        + f.rows[first_on..]
            .iter()
            .position(|r| r.thrust_lbf == 0.0)
            .unwrap();
    let row = &f.rows[off];
    // Independently: the sea-level table's vacuum thrust is T + p0·A_e where T > 0 (model §5);
    // on the segment holding the cut-off, Tvac(t) is linear, and the cut-off is where it
    // equals p(h)·A_e with h the flight's altitude there (ignition at TALO 0).
    let stage = &d.stages[0];
    let ae = stage.nozzle_exit_area_ft2;
    let p0 = crate::physics::atmosphere::SEA_LEVEL_PRESSURE_PSF;
    let tvac = |t: f64| if t > 0.0 { t + p0 * ae } else { 0.0 };
    let site = AtmosphereSite {
        launch_temperature_f: d.site.launch_temperature_f,
        site_altitude_ft: d.initial.altitude_ft,
        latitude_deg: d.site.latitude_deg,
    };
    let p = Atmosphere::new(d.options.atmosphere, site)
        .at(row.altitude_ft)
        .pressure_psf;
    let target = p * ae;
    let seg = stage
        .thrust
        .windows(2)
        .find(|w| tvac(w[0].thrust_lbf) > target && tvac(w[1].thrust_lbf) <= target)
        .unwrap();
    let (t0, v0) = (seg[0].time_s, tvac(seg[0].thrust_lbf));
    let (t1, v1) = (seg[1].time_s, tvac(seg[1].thrust_lbf));
    let crossing = t0 + (v0 - target) / (v0 - v1) * (t1 - t0);
    assert!(
        crossing - t0 > 0.01 && t1 - crossing > 0.01,
        "the cut-off {crossing} s is not between table points {t0}..{t1}"
    );
    assert!(
        (row.talo_s - crossing).abs() < 1e-6,
        "the step landed at {} s, the cut-off is at {crossing} s",
        row.talo_s
    );
    // The row before still thrusts: the step did not land early either.
    assert!(f.rows[off - 1].thrust_lbf > 0.0);
    assert!(f.rows[off - 1].talo_s < crossing);
}

#[test]
fn the_apogee_converges_at_fourth_order_across_the_back_pressure_cut_off() {
    // One Cd at every Mach (no drag-table kinks) and no chutes: the cut-off, where Cd jumps
    // from power-on to power-off, is the only kink of the right-hand side in free flight that
    // no step already lands on. Straddling it costs RK4 its order (an error of O(h) per
    // straddle); landing on it keeps the apogee's error falling about 16-fold per halving.
    let apogee = |dt: f64| {
        let mut d = manual_single_stage();
        d.phases = phase_table(&[(3, 0.0), (4, 6.95), (5, 9999.0)]);
        d.stages[0].drag = vec![DragPoint {
            mach: 0.0,
            cd_power_on: 0.45,
            cp_base: 0.5,
        }];
        d.steps.general_s = dt;
        run(&d).unwrap().event("apogee").unwrap().altitude_ft
    };
    let (a1, a2, a3) = (apogee(0.05), apogee(0.025), apogee(0.0125));
    let (d1, d2) = ((a1 - a2).abs(), (a2 - a3).abs());
    assert!(d1 < 1e-3, "halving 0.05 s moved the apogee {d1} ft");
    assert!(
        d1 > 8.0 * d2 || d1 < 1e-9,
        "the apogee's change fell only {:.2}-fold per halving ({d1} ft, then {d2} ft)",
        d1 / d2
    );
}
