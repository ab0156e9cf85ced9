//! The three-dimensional model (model §13) against what it must reduce to and conserve:
//! without rotation and without a wind across the plane it is the planar flight, and without
//! drag or thrust its energy in the rotating frame (kinetic, gravity's inverse-square potential,
//! the centrifugal potential of the displacement) is constant.

use crate::deck::example::{self, phase_table};
use crate::deck::{Deck, DragPoint, FlightModel, Wind, WindComponent, WindPoint};
use crate::physics::coriolis::EARTH_ROTATION_RAD_PER_S;
use crate::physics::gravity::Gravity;
use crate::sim::{Fidelity, Run};

/// A deck flown by the 3-D model with the Earth's rotation switched off.
fn fly_3d_without_rotation(deck: &Deck) -> Run {
    let mut d = deck.clone();
    d.options.model = FlightModel::ThreeD;
    let mut p = d.prepare().unwrap();
    let space = p.model_mut().space.as_mut().expect("a 3-D model");
    space.minus_two_omega_enu = [0.0; 3];
    space.omega_enu = [0.0; 3];
    p.fly(Fidelity::Full).unwrap()
}

fn close(a: f64, b: f64, what: &str) {
    let tol = 1e-9 * a.abs().max(b.abs()).max(1.0);
    assert!((a - b).abs() <= tol, "{what}: 3-D {a} vs planar {b}");
}

/// Every Solution row and event of the two flights agree to 1e-9 relative.
fn same_flight(space: &Run, planar: &Run, name: &str) {
    let (s, p) = (space.primary(), planar.primary());
    assert_eq!(s.rows.len(), p.rows.len(), "{name}: rows");
    for (a, b) in s.rows.iter().zip(&p.rows) {
        close(a.talo_s, b.talo_s, name);
        close(a.altitude_ft, b.altitude_ft, name);
        close(a.range_ft, b.range_ft, name);
        close(a.vx_fps, b.vx_fps, name);
        close(a.vz_fps, b.vz_fps, name);
        close(a.velocity_fps, b.velocity_fps, name);
        close(a.drag_lbf, b.drag_lbf, name);
        // Nothing acts across the plane (a wind along the azimuth resolves to a cross component
        // of a rounding error).
        let y = a.crossrange_ft.expect("a 3-D row");
        assert!(y.abs() < 1e-9, "{name}: crossrange {y}");
    }
    assert_eq!(s.events.len(), p.events.len(), "{name}: events");
    for (a, b) in s.events.iter().zip(&p.events) {
        assert_eq!(a.event, b.event, "{name}");
        close(a.time_s, b.time_s, name);
        close(a.altitude_ft, b.altitude_ft, name);
        close(a.range_ft, b.range_ft, name);
    }
    // The planar impact point adds the on-line Coriolis correction; before it they agree.
    let (si, pi) = (space.impact(), planar.impact());
    close(si.point.downrange_ft, pi.before_coriolis.downrange_ft, name);
    close(
        si.point.crossrange_ft,
        pi.before_coriolis.crossrange_ft,
        name,
    );
}

#[test]
fn without_rotation_or_wind_the_3d_flight_is_the_planar_one() {
    for (name, deck) in example::samples() {
        let mut deck = deck;
        deck.wind.component = WindComponent::None;
        let planar = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
        same_flight(&fly_3d_without_rotation(&deck), &planar, name);
    }
}

#[test]
fn a_wind_along_the_azimuth_flies_as_the_in_plane_run() {
    // The manual rocket launched at 65° under a wind blowing along 65° (and the same in both
    // timing modes): nothing acts across the plane.
    for vba in [false, true] {
        let mut deck = example::manual_single_stage();
        deck.initial.azimuth_deg = 65.0;
        if vba {
            deck.options.event_mode = crate::deck::EventMode::VbaCompatible;
        }
        let (s, c) = 65f64.to_radians().sin_cos();
        deck.wind = Wind {
            component: WindComponent::InPlane,
            profile: [(0.0, 8.0), (2_000.0, 20.0), (10_000.0, 35.0)]
                .iter()
                .map(|&(h, w)| WindPoint {
                    altitude_agl_ft: h,
                    north_fps: w * c,
                    east_fps: w * s,
                })
                .collect(),
        };
        let planar = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
        let space = fly_3d_without_rotation(&deck);
        same_flight(&space, &planar, if vba { "vba" } else { "precise" });
        assert!(planar.impact().before_coriolis.downrange_ft > 1_000.0);
    }
}

#[test]
fn without_drag_or_thrust_the_energy_in_the_rotating_frame_is_constant() {
    // A body released at 3,000 ft moving north-east at 600 ft/s and climbing at 400 ft/s, no
    // drag and no motor burning, with the Earth turning: gravity and the centrifugal term are
    // conservative, and the Coriolis force does no work.
    let mut deck = example::manual_single_stage();
    deck.phases = phase_table(&[(1, 9999.0)]);
    deck.initial.altitude_ft = 3_000.0;
    deck.initial.impact_altitude_ft = 1_000.0;
    deck.initial.vx_fps = 600.0;
    deck.initial.vz_fps = 400.0;
    deck.initial.azimuth_deg = 45.0;
    deck.site.latitude_deg = 50.0;
    deck.stages[0].drag = [0.0, 5.0]
        .map(|mach| DragPoint {
            mach,
            cd_power_on: 0.0,
            cp_base: 0.0,
        })
        .to_vec();
    deck.options.model = FlightModel::ThreeD;
    deck.options.print_interval_s = 0.0;
    let run = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
    let g = Gravity::new(deck.site.latitude_deg);
    let (g0, r_e) = (g.sea_level_fps2, g.earth_radius_ft);
    let w = EARTH_ROTATION_RAD_PER_S;
    let (sp, cp) = deck.site.latitude_deg.to_radians().sin_cos();
    let omega = [0.0, w * cp, w * sp];
    let energy = |r: &crate::sim::SolutionRow| {
        let (e, n, h) = (r.east_ft.unwrap(), r.north_ft.unwrap(), r.altitude_ft);
        // |Ω×r|² for r = (e, n, h) from the point below the launcher.
        let c = [
            omega[1] * h - omega[2] * n,
            omega[2] * e - omega[0] * h,
            omega[0] * n - omega[1] * e,
        ];
        let v2 = r.vx_fps.powi(2) + r.vy_fps.unwrap().powi(2) + r.vz_fps.powi(2);
        0.5 * v2 - g0 * r_e * r_e / (r_e + h) - 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
    };
    let rows = &run.primary().rows;
    assert!(rows.len() > 500, "{} rows", rows.len());
    let e0 = energy(&rows[0]);
    let scale = 0.5 * (600f64.powi(2) + 400f64.powi(2));
    let worst = rows
        .iter()
        .map(|r| (energy(r) - e0).abs() / scale)
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-10,
        "energy drifts by {worst:e} of the kinetic energy"
    );
    // The rotation did act: the body was deflected across its plane.
    let impact = run.impact();
    assert!(impact.point.crossrange_ft.abs() > 1.0, "{:?}", impact.point);
}
