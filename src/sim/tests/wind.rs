//! Wind (model §8–§9) and the combined impact point: resolution at several
//! azimuths, zero wind equals no wind, F = 1 on descent, tail and head winds, weathercocking and
//! drift, the combined impact point against direct checks, and `skyaero angles` closing on its
//! targets.

use crate::deck::example::{dart_off_north_with_wind, manual_single_stage, manual_with_wind};
use crate::deck::{Deck, WindComponent, WindPoint};
use crate::physics::wind::resolve;
use crate::sim::{launcher_settings, AnglesError, AnglesRequest};

/// A steady wind of `north`, `east` ft/s at every altitude.
fn steady(deck: &mut Deck, north: f64, east: f64, component: WindComponent) {
    deck.wind.component = component;
    deck.wind.profile = vec![
        WindPoint {
            altitude_agl_ft: 0.0,
            north_fps: north,
            east_fps: east,
        },
        WindPoint {
            altitude_agl_ft: 100_000.0,
            north_fps: north,
            east_fps: east,
        },
    ];
}

#[test]
fn resolution_at_four_azimuths() {
    // A wind towards the north-east at 10·√2 ft/s: N = E = 10.
    let (n, e) = (10.0, 10.0);
    let cases = [
        // azimuth, in-plane, cross (positive to the right of the plane)
        (0.0, 10.0, 10.0),
        (90.0, 10.0, -10.0),
        (45.0, 10.0 * 2f64.sqrt(), 0.0),
        // 200°: x̂ = (sin 200°, cos 200°), ŷ = (cos 200°, −sin 200°) in (E, N).
        (
            200.0,
            n * 200f64.to_radians().cos() + e * 200f64.to_radians().sin(),
            e * 200f64.to_radians().cos() - n * 200f64.to_radians().sin(),
        ),
    ];
    for (az, want_in, want_cross) in cases {
        let (i, c) = resolve(n, e, az);
        assert!((i - want_in).abs() < 1e-12, "az {az}: in {i} vs {want_in}");
        assert!(
            (c - want_cross).abs() < 1e-12,
            "az {az}: cross {c} vs {want_cross}"
        );
    }
    // At 200° the flight heads south-south-west: a wind towards the north-east is a head wind
    // (in < 0) blowing to the flight's left (cross < 0). By hand: in = 10·cos 200° + 10·sin 200°
    // = −12.8171, cross = −10·sin 200° + 10·cos 200° = −5.9767.
    let (i, c) = resolve(n, e, 200.0);
    assert!((i + 12.817_127_641_115_771).abs() < 1e-9, "{i}");
    assert!((c + 5.976_724_774_602_396).abs() < 1e-9, "{c}");
}

#[test]
fn zero_wind_is_no_wind_exactly() {
    let none = crate::sim::fly_primary(&manual_single_stage()).unwrap();
    for component in [WindComponent::InPlane, WindComponent::CrossPlane] {
        let mut d = manual_single_stage();
        steady(&mut d, 0.0, 0.0, component);
        let f = crate::sim::fly_primary(&d).unwrap();
        assert_eq!(f.rows, none.rows);
        assert_eq!(f.impact, none.impact);
    }
}

#[test]
fn the_wind_factor_is_one_on_descent() {
    let mut d = manual_single_stage();
    steady(&mut d, 20.0, 0.0, WindComponent::InPlane);
    let f = crate::sim::fly_primary(&d).unwrap();
    let descending: Vec<_> = f.rows.iter().filter(|r| r.vz_fps < 0.0).collect();
    assert!(descending.len() > 100);
    assert!(descending
        .iter()
        .all(|r| r.wind_factor == 1.0 && r.wind_simulated_fps == 20.0));
    // On the ascent F rises from 0 at the launcher towards 1 (model §8).
    let first = f.rows.iter().find(|r| r.vz_fps > 0.0).unwrap();
    assert!(first.wind_factor < 0.5, "{first:?}");
}

#[test]
fn tail_and_head_winds() {
    // QE 90 (zero tilt) under chutes: a tail wind carries the impact downrange, a head wind
    // up-range (for this rocket the drift under the canopy only just outweighs the
    // weathercocking of the ascent); at QE 85 they lengthen and shorten the no-wind range.
    for qe in [90.0, 85.0] {
        let mut base = manual_single_stage();
        base.initial.quadrant_elevation_deg = qe;
        let r0 = crate::sim::fly_primary(&base).unwrap().impact.range_ft;
        let mut tail = base.clone();
        steady(&mut tail, 15.0, 0.0, WindComponent::InPlane);
        let mut head = base.clone();
        steady(&mut head, -15.0, 0.0, WindComponent::InPlane);
        let rt = crate::sim::fly_primary(&tail).unwrap().impact.range_ft;
        let rh = crate::sim::fly_primary(&head).unwrap().impact.range_ft;
        eprintln!("QE {qe}: head {rh:.1}, none {r0:.1}, tail {rt:.1}");
        assert!(rt > r0 + 10.0 && rh < r0 - 10.0, "QE {qe}: {rh} {r0} {rt}");
        if qe == 90.0 {
            // Symmetric about the vertical (to cos 90° = 6e-17 in floating point).
            assert!((rt + rh).abs() < 1e-6 * rt.abs(), "{rt} {rh}");
        }
    }
}

#[test]
fn a_slow_rocket_weathercocks_into_the_wind_and_drifts_downwind() {
    let mut d = manual_single_stage();
    d.initial.quadrant_elevation_deg = 90.0;
    steady(&mut d, 20.0, 0.0, WindComponent::InPlane);
    let f = crate::sim::fly_primary(&d).unwrap();
    // Into the wind on the way up: apogee up-range of the launcher.
    assert!(f.apogee.range_ft < -100.0, "{:?}", f.apogee);
    // The velocity turned into the relative wind: negative Vx during the ascent.
    let burnout = f.event("burnout_1").unwrap();
    assert!(burnout.range_ft < 0.0);
    // Downwind under the chutes, at about the wind speed.
    assert!(f.impact.range_ft > f.apogee.range_ft + 3000.0);
    let late = f.rows.iter().rev().nth(10).unwrap();
    assert!((late.vx_fps - 20.0).abs() < 0.5, "{late:?}");
}

#[test]
fn a_cross_wind_moves_only_the_crossrange_and_its_sign_mirrors_it() {
    for qe in [90.0, 85.0] {
        let mut base = manual_single_stage();
        base.initial.quadrant_elevation_deg = qe;
        base.initial.azimuth_deg = 30.0;
        let none = *crate::sim::fly_run(&base).unwrap().impact();
        // A wind straight across the trajectory plane (azimuth 30°: towards 120°).
        let (s, c) = 120f64.to_radians().sin_cos();
        let mut right = base.clone();
        steady(&mut right, 15.0 * c, 15.0 * s, WindComponent::Both);
        let mut left = base.clone();
        steady(&mut left, -15.0 * c, -15.0 * s, WindComponent::Both);
        let r = *crate::sim::fly_run(&right).unwrap().impact();
        let l = *crate::sim::fly_run(&left).unwrap().impact();
        // No downrange change from the no-wind run (the in-plane component is zero).
        let resolved = resolve(15.0 * c, 15.0 * s, 30.0);
        assert!(resolved.0.abs() < 1e-12);
        assert!((r.before_coriolis.downrange_ft - none.before_coriolis.downrange_ft).abs() < 1e-9);
        assert!((l.before_coriolis.downrange_ft - none.before_coriolis.downrange_ft).abs() < 1e-9);
        assert!(r.before_coriolis.crossrange_ft > 10.0, "{r:?}");
        let (cr, cl) = (
            r.before_coriolis.crossrange_ft,
            l.before_coriolis.crossrange_ft,
        );
        if qe == 90.0 {
            // Symmetric about the vertical: a mirror (to cos 90° = 6e-17 in floating point).
            assert!((cr + cl).abs() < 1e-6 * cr.abs(), "{cr} {cl}");
        } else {
            // The tilted rocket meets the wind in the plane (SKYAERO's model), so the mirror
            // holds to within the head/tail-wind coupling of the planar runs: a few per cent.
            assert!((cr + cl).abs() < 0.05 * cr.abs(), "{cr} {cl}");
        }
        // North and east are the trajectory frame rotated by the azimuth.
        let p = r.before_coriolis;
        let (sa, ca) = 30f64.to_radians().sin_cos();
        assert!((p.north_ft - (p.downrange_ft * ca - p.crossrange_ft * sa)).abs() < 1e-9);
        assert!((p.east_ft - (p.downrange_ft * sa + p.crossrange_ft * ca)).abs() < 1e-9);
    }
}

#[test]
fn the_impact_point_moves_by_exactly_the_listed_coriolis() {
    for d in [manual_with_wind(), dart_off_north_with_wind()] {
        let i = *crate::sim::fly_run(&d).unwrap().impact();
        let (a, b, c) = (i.point, i.before_coriolis, i.coriolis_applied);
        assert_eq!(a.downrange_ft, b.downrange_ft + c.downrange_change_ft);
        assert_eq!(a.crossrange_ft, b.crossrange_ft + c.crossrange_change_ft);
        assert!((a.north_ft - (b.north_ft + c.north_change_ft)).abs() < 1e-9);
        assert!((a.east_ft - (b.east_ft + c.east_change_ft)).abs() < 1e-9);
        assert!(c.east_change_ft.abs() > 1.0, "{c:?}");
    }
}

#[test]
fn angles_close_on_each_wind_sample() {
    for d in [manual_with_wind(), dart_off_north_with_wind()] {
        for (down, cross) in [(1500.0, 0.0), (1200.0, -400.0)] {
            let req = AnglesRequest {
                downrange_ft: down,
                crossrange_ft: cross,
                ..AnglesRequest::default()
            };
            let s = launcher_settings(&d.prepare().unwrap(), &req).unwrap();
            let last = s.last();
            assert!(last.miss_ft <= 10.0, "{}: {last:?}", d.title);
            // Independently: fly the refined setting and measure where it lands.
            let i = crate::sim::fly_run(s.flights.deck())
                .unwrap()
                .impact()
                .point;
            let (sa, ca) = d.initial.azimuth_deg.to_radians().sin_cos();
            let achieved_down = i.north_ft * ca + i.east_ft * sa;
            let achieved_cross = -i.north_ft * sa + i.east_ft * ca;
            let miss = (achieved_down - down).hypot(achieved_cross - cross);
            assert!(miss <= 10.0, "{}: {miss}", d.title);
            assert!(s.flights.deck().initial.quadrant_elevation_deg < 90.0);
        }
    }
}

#[test]
fn unreachable_targets_say_what_can_be_reached() {
    let d = manual_with_wind();
    let far = AnglesRequest {
        downrange_ft: 200_000.0,
        ..AnglesRequest::default()
    };
    match launcher_settings(&d.prepare().unwrap(), &far) {
        Err(AnglesError::Unreachable(m)) => assert!(m.contains("farthest impact"), "{m}"),
        other => panic!("{other:?}"),
    }
    let behind = AnglesRequest {
        downrange_ft: -2000.0,
        ..AnglesRequest::default()
    };
    match launcher_settings(&d.prepare().unwrap(), &behind) {
        Err(AnglesError::Unreachable(m)) => assert!(m.contains("behind the launcher"), "{m}"),
        other => panic!("{other:?}"),
    }
}
