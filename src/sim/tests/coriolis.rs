//! Coriolis, checked against independent integrations:
//!
//! - the off-line corrections (model §10) against a direct integration of −2Ω×v along the
//!   drag-free parabola, for launches north, east and west at 30° and 60° latitude;
//! - the on-line correction the engine applies against a direct 3-D point-mass integration of
//!   the manual rocket (test-only, below) with −2Ω×v and thrust and drag along the air-relative
//!   velocity, with and without chutes, launched north and east.
//!
//! The 3-D integrator shares only the environment and vehicle tables with the engine
//! (atmosphere, gravity, motor, drag tables: each tested on its own); its equations of motion,
//! rail, chute schedule, stepping and impact location are its own.

use crate::deck::example::{manual_single_stage, phase_table};
use crate::deck::Deck;
use crate::physics::aero::{inflation_fraction, DragModel};
use crate::physics::atmosphere::{Atmosphere, AtmosphereSite, STANDARD_GRAVITY_FPS2};
use crate::physics::coriolis::{corrections, EARTH_ROTATION_RAD_PER_S};
use crate::physics::gravity::Gravity;
use crate::physics::inertia::simulation_launcher_length_ft;
use crate::physics::propulsion::Motor;

type V3 = [f64; 3];

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Ω in east-north-up at latitude φ.
fn omega(lat_deg: f64, on: bool) -> V3 {
    let w = if on { EARTH_ROTATION_RAD_PER_S } else { 0.0 };
    let (s, c) = lat_deg.to_radians().sin_cos();
    [0.0, w * c, w * s]
}

/// (ΔN, ΔE) of the parabola's landing point at the nominal flight time, by integrating
/// a = −2Ω×v along it with small steps (east-north-up).
fn parabola_deflection(h: f64, r: f64, az_deg: f64, lat_deg: f64, g: f64) -> (f64, f64) {
    let t_f = (8.0 * h / g).sqrt();
    let (sa, ca) = az_deg.to_radians().sin_cos();
    let om = omega(lat_deg, true);
    let n = 100_000;
    let dt = t_f / n as f64;
    let (mut d, mut v) = ([0.0; 3], [0.0; 3]);
    for k in 0..n {
        let t = (k as f64 + 0.5) * dt;
        let vh = r / t_f;
        let nominal = [vh * sa, vh * ca, g * (t_f / 2.0 - t)];
        let a = cross(om, nominal);
        for i in 0..3 {
            v[i] -= 2.0 * a[i] * dt;
            d[i] += v[i] * dt;
        }
    }
    (d[1], d[0])
}

#[test]
fn off_line_corrections_match_an_integration_along_the_parabola() {
    let (h, r) = (25_000.0, 8_000.0);
    for lat in [30.0, 60.0] {
        let g = crate::physics::gravity::sea_level_gravity_fps2(lat);
        for az in [0.0, 90.0, 270.0] {
            let c = corrections(h, r, az, lat, g);
            let (dn, de) = parabola_deflection(h, r, az, lat, g);
            let tol = |x: f64| 1e-3 * x.abs().max(1.0);
            assert!(
                (c.impact_north_change_ft - dn).abs() < tol(dn),
                "az {az} lat {lat}: ΔN {} vs {dn}",
                c.impact_north_change_ft
            );
            assert!(
                (c.impact_east_change_ft - de).abs() < tol(de),
                "az {az} lat {lat}: ΔE {} vs {de}",
                c.impact_east_change_ft
            );
        }
    }
}

/// The manual rocket in 3-D (east-north-up, from the launcher): its tables and schedule.
struct Rocket3d {
    motor: Motor,
    drag: DragModel,
    air: Atmosphere,
    gravity: Gravity,
    /// Ω, rad/s (zero without Coriolis).
    omega: V3,
    /// Unit vector along the rail, and sin QE.
    rail_dir: V3,
    sin_qe: f64,
    rail_len_ft: f64,
    /// Drogue and main deployment TALO, s (`None` flies without chutes).
    chutes_at: Option<(f64, f64)>,
    /// Cd·S of the open drogue and main, ft², and their inflation time constant, s.
    chute_cd_area_ft2: (f64, f64),
    tau_s: f64,
    gross_weight_lb: f64,
    launch_altitude_ft: f64,
}

impl Rocket3d {
    fn new(deck: &Deck, coriolis: bool, chutes: bool) -> Rocket3d {
        let stage = &deck.stages[0];
        let lat = deck.site.latitude_deg;
        let (sq, cq) = deck.initial.quadrant_elevation_deg.to_radians().sin_cos();
        let (sa, ca) = deck.initial.azimuth_deg.to_radians().sin_cos();
        // The phase schedule: burnout at 6.95 s, drogue 23.4 s later, main 135 s after that.
        let drogue_at = deck.phases[3].duration_s + deck.phases[4].duration_s;
        let main_at = drogue_at + deck.phases[11].duration_s;
        let c = &deck.chutes;
        Rocket3d {
            motor: Motor::from_stage(stage).unwrap(),
            drag: DragModel::from_stage(stage),
            air: Atmosphere::new(
                deck.options.atmosphere,
                AtmosphereSite {
                    launch_temperature_f: deck.site.launch_temperature_f,
                    site_altitude_ft: deck.initial.altitude_ft,
                    latitude_deg: lat,
                },
            ),
            gravity: Gravity::new(lat),
            omega: omega(lat, coriolis),
            rail_dir: [cq * sa, cq * ca, sq],
            sin_qe: sq,
            rail_len_ft: simulation_launcher_length_ft(
                deck.initial.physical_launcher_length_ft,
                deck.wavenumber_rad_per_ft(),
            ),
            chutes_at: chutes.then_some((drogue_at, main_at)),
            chute_cd_area_ft2: (
                c.drogue.cd * c.drogue.area_ft2(),
                c.main.cd * c.main.area_ft2(),
            ),
            tau_s: c.inflation_time_constant_s,
            gross_weight_lb: stage.gross_weight_lb(),
            launch_altitude_ft: deck.initial.altitude_ft,
        }
    }

    /// Cd·S of body and open chutes at TALO `t` and Mach `mach`, ft².
    fn cd_area_ft2(&self, t: f64, mach: f64, burning: bool) -> f64 {
        let mut cd_s = self.drag.cd(mach, burning) * self.drag.reference_area_ft2;
        if let Some((drogue_at, main_at)) = self.chutes_at {
            let (drogue, main) = self.chute_cd_area_ft2;
            if t >= drogue_at {
                cd_s += drogue * inflation_fraction(t - drogue_at, self.tau_s);
            }
            if t >= main_at {
                cd_s += main * inflation_fraction(t - main_at, self.tau_s);
            }
        }
        cd_s
    }

    /// The acceleration at (t, r, v): along the rail while on it, else thrust and drag along
    /// the velocity, gravity and −2Ω×v.
    fn accel(&self, t: f64, r: &V3, v: &V3, on_rail: bool) -> V3 {
        let h = self.launch_altitude_ft + r[2];
        let a = self.air.at(h);
        let g = self.gravity.at(h);
        let burning = t < self.motor.burn_time_s();
        let thrust = if burning {
            self.motor.thrust_at(t, a.pressure_psf)
        } else {
            0.0
        };
        let mass = (self.gross_weight_lb - self.motor.burned_weight_lb(t)) / STANDARD_GRAVITY_FPS2;
        let speed = norm(*v);
        let cd_s = self.cd_area_ft2(t, speed / a.speed_of_sound_fps, burning);
        let d = 0.5 * a.density_slug_ft3 * speed * speed * cd_s;
        let rail = self.rail_dir;
        if on_rail {
            let along = ((thrust - d) / mass - g * self.sin_qe).max(0.0);
            return [along * rail[0], along * rail[1], along * rail[2]];
        }
        let u = if speed > 0.0 {
            [v[0] / speed, v[1] / speed, v[2] / speed]
        } else {
            rail
        };
        let f = (thrust - d) / mass;
        let cor = cross(self.omega, *v);
        [
            f * u[0] - 2.0 * cor[0],
            f * u[1] - 2.0 * cor[1],
            f * u[2] - g - 2.0 * cor[2],
        ]
    }

    /// One RK4 step of `dt` of (r, v) from TALO `t`.
    fn step(&self, r: &V3, v: &V3, t: f64, dt: f64, on_rail: bool) -> (V3, V3) {
        let f = |rr: &V3, vv: &V3, tt: f64| (*vv, self.accel(tt, rr, vv, on_rail));
        let add = |a: &V3, b: &V3, s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
        let (k1r, k1v) = f(r, v, t);
        let (k2r, k2v) = f(
            &add(r, &k1r, dt / 2.0),
            &add(v, &k1v, dt / 2.0),
            t + dt / 2.0,
        );
        let (k3r, k3v) = f(
            &add(r, &k2r, dt / 2.0),
            &add(v, &k2v, dt / 2.0),
            t + dt / 2.0,
        );
        let (k4r, k4v) = f(&add(r, &k3r, dt), &add(v, &k3v, dt), t + dt);
        let (mut rn, mut vn) = (*r, *v);
        for i in 0..3 {
            rn[i] += dt / 6.0 * (k1r[i] + 2.0 * k2r[i] + 2.0 * k3r[i] + k4r[i]);
            vn[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        (rn, vn)
    }
}

/// The manual rocket flown in 3-D: impact (north, east) relative to the launcher, ft.
fn fly_3d(deck: &Deck, coriolis: bool, chutes: bool) -> (f64, f64) {
    let rocket = Rocket3d::new(deck, coriolis, chutes);
    let rail = rocket.rail_dir;
    let dt = 0.005;
    let (mut r, mut v) = ([0.0; 3], [0.0; 3]);
    let mut t: f64 = 0.0;
    let mut on_rail = true;
    let mut k: u64 = 0;
    loop {
        let (rn, vn) = rocket.step(&r, &v, t, dt, on_rail);
        k += 1;
        let tn = k as f64 * dt;
        if on_rail && rn[0] * rail[0] + rn[1] * rail[1] + rn[2] * rail[2] >= rocket.rail_len_ft {
            on_rail = false;
        }
        if tn > 1.0 && rn[2] <= 0.0 {
            let s = r[2] / (r[2] - rn[2]);
            return (r[1] + s * (rn[1] - r[1]), r[0] + s * (rn[0] - r[0]));
        }
        r = rn;
        v = vn;
        t = tn;
        assert!(t < 2000.0, "no impact");
    }
}

fn ballistic(mut d: Deck) -> Deck {
    d.phases = phase_table(&[(3, 0.0), (4, 6.95), (5, 9999.0)]);
    d
}

#[test]
fn the_applied_correction_matches_a_3d_integration() {
    for az in [0.0, 90.0] {
        for chutes in [false, true] {
            let mut deck = manual_single_stage();
            deck.initial.azimuth_deg = az;
            if !chutes {
                deck = ballistic(deck);
            }
            let (n1, e1) = fly_3d(&deck, true, chutes);
            let (n0, e0) = fly_3d(&deck, false, chutes);
            let (dn, de) = (n1 - n0, e1 - e0);
            let f = crate::sim::fly_primary(&deck).unwrap();
            let c = f.coriolis_online;
            eprintln!(
                "az {az} chutes {chutes}: 3-D ΔN {dn:.2} ΔE {de:.2}; applied ΔN {:.2} ΔE {:.2}; parabola ΔN {:.2} ΔE {:.2}",
                c.impact_north_change_ft,
                c.impact_east_change_ft,
                f.coriolis.impact_north_change_ft,
                f.coriolis.impact_east_change_ft
            );
            let ok =
                |ours: f64, theirs: f64| (ours - theirs).abs() <= (0.05 * theirs.abs()).max(2.0);
            assert!(
                ok(c.impact_north_change_ft, dn),
                "az {az} chutes {chutes}: ΔN {} vs {dn}",
                c.impact_north_change_ft
            );
            assert!(
                ok(c.impact_east_change_ft, de),
                "az {az} chutes {chutes}: ΔE {} vs {de}",
                c.impact_east_change_ft
            );
        }
    }
}
