//! The right-hand side of the equations of motion (model §2) for one segment of flight: the
//! vehicle in the current phase, the environment, and the forces. Everything here is prepared
//! once per run; `evaluate` is the hot loop and allocates nothing.

use crate::deck::{AtmosphereModel, Deck, FlightModel, PhaseId, WindComponent};
use crate::physics::aero::{inflation_fraction, DragModel};
use crate::physics::atmosphere::{Atmosphere, AtmosphereSite, STANDARD_GRAVITY_FPS2};
use crate::physics::coriolis::EARTH_ROTATION_RAD_PER_S;
use crate::physics::gravity::Gravity;
use crate::physics::inertia::wind_factor;
use crate::physics::propulsion::Motor;
use crate::physics::wind::WindProfile;

/// State vector: altitude h (ft), vertical velocity Vz (ft/s), range x (ft), inertial horizontal
/// velocity Vx (ft/s), and across the trajectory plane the crossrange y (ft, to the right) and
/// its velocity Vy (ft/s), which stay exactly zero in the planar model (model §1, §13). Mass is
/// an exact function of time (see `propulsion`), not a state.
pub type State = [f64; 6];
/// Index of h in `State`.
pub const H: usize = 0;
/// Index of Vz.
pub const VZ: usize = 1;
/// Index of x.
pub const X: usize = 2;
/// Index of Vx.
pub const VX: usize = 3;
/// Index of the crossrange y.
pub const Y: usize = 4;
/// Index of Vy.
pub const VY: usize = 5;

/// The environment and vehicle tables of one run.
#[derive(Debug, Clone)]
pub struct Model {
    /// Atmosphere (model §4).
    pub atmosphere: Atmosphere,
    /// Gravity (model §3).
    pub gravity: Gravity,
    /// Motor of each stage (index 0 = stage 1); `None` without a motor.
    pub motors: Vec<Option<Motor>>,
    /// Drag of each stage.
    pub drags: Vec<DragModel>,
    /// The flown wind component.
    pub wind: WindProfile,
    /// Pitch/yaw wave number λ, rad/ft.
    pub wavenumber_rad_per_ft: f64,
    /// sin QE of the launcher, for σ = λ·(h − h0)/sin QE.
    pub sin_qe: f64,
    /// Initial altitude h0, ft.
    pub launch_altitude_ft: f64,
    /// Ground (desired impact) altitude, ft: wind altitudes are above it.
    pub ground_altitude_ft: f64,
    /// The three-dimensional model's extra terms; `None` flies the planar equations.
    pub space: Option<Space>,
}

/// What the three-dimensional point mass adds to the planar one (model §13): the cross-plane
/// wind flown together with the in-plane one (`Model::wind`), and the Earth's rotation in the
/// trajectory frame (x downrange, y to the right, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// The cross-plane wind component, positive blowing to the right of the plane.
    pub cross_wind: WindProfile,
    /// −2Ω in east-north-up, rad/s: the Coriolis acceleration is this × v.
    pub minus_two_omega_enu: [f64; 3],
    /// Ω in east-north-up, rad/s, for the centrifugal term.
    pub omega_enu: [f64; 3],
    /// sin and cos of the trajectory azimuth (x̂ = (sin Az, cos Az, 0) in east-north-up).
    pub sin_az: f64,
    /// cos of the trajectory azimuth.
    pub cos_az: f64,
    /// Range of the point on the ground below which the site's own centrifugal acceleration is
    /// lumped into g(φ) (model §3): the launcher's, ft.
    pub origin_range_ft: f64,
}

impl Space {
    /// The terms of a deck flown in three dimensions at Earth rate `omega_rad_per_s`.
    pub fn new(deck: &Deck, omega_rad_per_s: f64) -> Space {
        let az = deck.initial.azimuth_deg;
        let (sin_az, cos_az) = az.to_radians().sin_cos();
        let (sp, cp) = deck.site.latitude_deg.to_radians().sin_cos();
        let omega_enu = [0.0, omega_rad_per_s * cp, omega_rad_per_s * sp];
        let mut cross = deck.wind.clone();
        cross.component = match deck.wind.component {
            WindComponent::None => WindComponent::None,
            _ => WindComponent::CrossPlane,
        };
        Space {
            cross_wind: WindProfile::new(&cross, az),
            minus_two_omega_enu: omega_enu.map(|w| -2.0 * w),
            omega_enu,
            sin_az,
            cos_az,
            origin_range_ft: deck.initial.range_ft,
        }
    }

    /// A trajectory-frame vector (x, y, z) in east-north-up.
    #[inline]
    fn frame_to_enu(&self, v: [f64; 3]) -> [f64; 3] {
        let (s, c) = (self.sin_az, self.cos_az);
        [v[0] * s + v[1] * c, v[0] * c - v[1] * s, v[2]]
    }

    /// An east-north-up vector in the trajectory frame.
    #[inline]
    fn enu_to_frame(&self, a: [f64; 3]) -> [f64; 3] {
        let (s, c) = (self.sin_az, self.cos_az);
        [a[0] * s + a[1] * c, a[0] * c - a[1] * s, a[2]]
    }

    /// The rotating frame's apparent acceleration at state y, in the trajectory frame: the
    /// Coriolis term −2Ω×v and the change of the centrifugal term −Ω×(Ω×r) with the
    /// displacement r from the point below the launcher (the site's own is in g, model §3).
    /// The trajectory frame is left-handed (y to the right), so the products are taken in
    /// east-north-up.
    #[inline]
    pub fn apparent_fps2(&self, y: &State) -> [f64; 3] {
        let v = self.frame_to_enu([y[VX], y[VY], y[VZ]]);
        let r = self.frame_to_enu([y[X] - self.origin_range_ft, y[Y], y[H]]);
        let m = self.minus_two_omega_enu;
        let w = self.omega_enu;
        let cor = cross(m, v);
        let cf = cross(w, cross(w, r));
        self.enu_to_frame([cor[0] - cf[0], cor[1] - cf[1], cor[2] - cf[2]])
    }
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A rail: the real launcher or the virtual one at an air-launch ignition (model §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// Where the rail starts: (x, h), ft.
    pub origin_ft: (f64, f64),
    /// cos QE.
    pub cos: f64,
    /// sin QE.
    pub sin: f64,
    /// Simulation launcher length, ft.
    pub length_ft: f64,
}

impl Rail {
    /// Distance travelled along the rail, ft.
    pub fn travelled_ft(&self, y: &State) -> f64 {
        (y[X] - self.origin_ft.0) * self.cos + (y[H] - self.origin_ft.1) * self.sin
    }

    /// The motion constrained to the rail (model §2) under the acceleration `drive_fps2` along
    /// it: the rocket sits until the drive is positive, and never slides back.
    #[inline]
    fn constrain(&self, e: &mut Eval, drive_fps2: f64, vx: f64, vz: f64) {
        let speed = vx * self.cos + vz * self.sin;
        let a = if drive_fps2 <= 0.0 && speed <= 0.0 {
            0.0
        } else {
            drive_fps2
        };
        e.rail_drive_fps2 = drive_fps2;
        e.deriv = [vz, a * self.sin, vx, a * self.cos, 0.0, 0.0];
        e.acceleration_fps2 = a;
        e.sin_gamma = self.sin;
        e.cos_gamma = self.cos;
    }
}

/// A motor burning: whose, and since when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Burn {
    /// 0-based index of the stage whose motor burns.
    pub stage_index: usize,
    /// Ignition TALO, s: the motor's thrust table time is TALO − this.
    pub ignition_s: f64,
}

/// An open (or opening) parachute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenChute {
    /// Cd·S of the fully open canopy, ft².
    pub cd_area_ft2: f64,
    /// Deployment TALO, s.
    pub deployed_s: f64,
}

/// The vehicle's configuration during one segment of one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// The phase being flown.
    pub phase: PhaseId,
    /// Lowest attached stage, 0-based index.
    pub stage_index: usize,
    /// Stack weight before this phase's burn, lb.
    pub weight_lb: f64,
    /// The burning motor, while the phase is powered.
    pub burn: Option<Burn>,
    /// Constrained to a rail.
    pub rail: Option<Rail>,
    /// Up to two open chutes (the drogue stays on when the main opens, model §6).
    pub chutes: [Option<OpenChute>; 2],
    /// Chute inflation time constant τ, s.
    pub inflation_time_constant_s: f64,
}

/// Everything the equations of motion compute at one (t, y): the derivative and the Solution
/// columns.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Eval {
    /// dy/dt.
    pub deriv: State,
    /// Thrust at altitude, lbf.
    pub thrust_lbf: f64,
    /// Total drag, lbf.
    pub drag_lbf: f64,
    /// Mass, slug.
    pub mass_slug: f64,
    /// Air-relative speed, ft/s.
    pub velocity_fps: f64,
    /// Air-relative horizontal velocity, ft/s.
    pub vxr_fps: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, lbf/ft².
    pub dynamic_pressure_psf: f64,
    /// Physical wind, ft/s.
    pub wind_physical_fps: f64,
    /// Wind factor F(σ).
    pub wind_factor: f64,
    /// Simulated wind, ft/s.
    pub wind_simulated_fps: f64,
    /// Acceleration along the path, ft/s².
    pub acceleration_fps2: f64,
    /// sin γ of the direction thrust and drag act along (the rail's QE on a rail).
    pub sin_gamma: f64,
    /// cos γ of that direction.
    pub cos_gamma: f64,
    /// Local gravity, ft/s².
    pub gravity_fps2: f64,
    /// Rail acceleration before clamping (positive: the rocket moves), ft/s².
    pub rail_drive_fps2: f64,
}

impl Eval {
    /// Flight path angle γ above horizontal, rad (computed on demand: the hot loop needs only
    /// its sine and cosine).
    pub fn flight_path_rad(&self) -> f64 {
        self.sin_gamma.atan2(self.cos_gamma)
    }
}

impl Model {
    /// Prepare the tables of a validated deck.
    pub fn new(deck: &Deck, atmosphere: AtmosphereModel) -> Model {
        let site = AtmosphereSite {
            launch_temperature_f: deck.site.launch_temperature_f,
            site_altitude_ft: deck.initial.altitude_ft,
            latitude_deg: deck.site.latitude_deg,
        };
        let space = (deck.options.model == FlightModel::ThreeD)
            .then(|| Space::new(deck, EARTH_ROTATION_RAD_PER_S));
        // The three-dimensional model flies the in-plane component here and the cross-plane
        // one in `space`, together, whichever component the selector names (model §13).
        let mut in_plane = deck.wind.clone();
        if space.is_some() && in_plane.component != WindComponent::None {
            in_plane.component = WindComponent::InPlane;
        }
        Model {
            atmosphere: Atmosphere::new(atmosphere, site),
            gravity: Gravity::new(deck.site.latitude_deg),
            motors: deck.stages.iter().map(Motor::from_stage).collect(),
            drags: deck.stages.iter().map(DragModel::from_stage).collect(),
            wind: WindProfile::new(&in_plane, deck.initial.azimuth_deg),
            wavenumber_rad_per_ft: deck.wavenumber_rad_per_ft(),
            sin_qe: deck.initial.quadrant_elevation_deg.to_radians().sin(),
            launch_altitude_ft: deck.initial.altitude_ft,
            ground_altitude_ft: deck.initial.impact_altitude_ft,
            space,
        }
    }

    /// True when the three-dimensional equations fly (model §13).
    #[inline]
    pub fn is_space(&self) -> bool {
        self.space.is_some()
    }

    /// The motor of a burn (a stage without a motor never burns).
    pub fn motor(&self, burn: Burn) -> Option<&Motor> {
        self.motors.get(burn.stage_index).and_then(Option::as_ref)
    }

    /// Propellant burned by the configuration's motor at TALO `t`, lb.
    pub fn burned_lb(&self, cfg: &Config, t: f64) -> f64 {
        cfg.burn
            .and_then(|b| Some(self.motor(b)?.burned_weight_lb(t - b.ignition_s)))
            .unwrap_or(0.0)
    }

    /// Tvac − p(h)·A_e of the configuration's burning motor at TALO `t` and altitude `h`, if a
    /// motor burns: positive exactly while it thrusts (model §5).
    pub fn thrust_margin_lbf(&self, cfg: &Config, t: f64, h: f64) -> Option<f64> {
        let b = cfg.burn?;
        let motor = self.motor(b)?;
        let p = self.atmosphere.at(h).pressure_psf;
        Some(motor.thrust_margin_lbf(t - b.ignition_s, p))
    }

    /// The equations of motion at (t, y) (model §2, §5, §6, §8).
    pub fn evaluate(&self, cfg: &Config, t: f64, y: &State) -> Eval {
        if let Some(space) = &self.space {
            return self.evaluate_space(space, cfg, t, y);
        }
        let h = y[H];
        let (vz, vx) = (y[VZ], y[VX]);
        let air = self.atmosphere.at(h);
        let g = self.gravity.at(h);

        // Wind: the finite-inertia factor applies on the ascending leg only (model §8).
        let w_phys = self.wind.at(h - self.ground_altitude_ft);
        let factor = if vz > 0.0 && w_phys != 0.0 {
            let s = (h - self.launch_altitude_ft).max(0.0) / self.sin_qe;
            wind_factor(self.wavenumber_rad_per_ft * s)
        } else {
            1.0
        };
        let w_sim = factor * w_phys;
        let vxr = vx - w_sim;
        let v = (vxr * vxr + vz * vz).sqrt();
        let mach = v / air.speed_of_sound_fps;
        let q = 0.5 * air.density_slug_ft3 * v * v;

        let (thrust, mass) = self.thrust_and_mass(cfg, t, air.pressure_psf);
        let drag_model = &self.drags[cfg.stage_index];
        let mut cd_area = drag_model.cd(mach, thrust > 0.0) * drag_model.reference_area_ft2;
        for chute in cfg.chutes.iter().flatten() {
            cd_area += chute.cd_area_ft2
                * inflation_fraction(t - chute.deployed_s, cfg.inflation_time_constant_s);
        }
        let drag = q * cd_area;

        let mut e = Eval {
            thrust_lbf: thrust,
            drag_lbf: drag,
            mass_slug: mass,
            velocity_fps: v,
            vxr_fps: vxr,
            mach,
            dynamic_pressure_psf: q,
            wind_physical_fps: w_phys,
            wind_factor: factor,
            wind_simulated_fps: w_sim,
            gravity_fps2: g,
            ..Eval::default()
        };
        match cfg.rail {
            Some(rail) => {
                // Constrained motion along the rail (model §2): the rocket sits until the drive
                // exceeds gravity's component along the rail, and never slides back.
                rail.constrain(&mut e, (thrust - drag) / mass - g * rail.sin, vx, vz);
            }
            None => {
                // Free flight: thrust and drag along the air-relative velocity (zero lift).
                let (sin_g, cos_g) = if v > 1e-9 {
                    (vz / v, vxr / v)
                } else {
                    (1.0, 0.0)
                };
                let f = (thrust - drag) / mass;
                e.deriv = [vz, f * sin_g - g, vx, f * cos_g, 0.0, 0.0];
                e.acceleration_fps2 = f - g * sin_g;
                e.sin_gamma = sin_g;
                e.cos_gamma = cos_g;
            }
        }
        e
    }

    /// The three-dimensional equations of motion at (t, y) (model §13): the planar ones with
    /// the whole wind vector (the finite-inertia factor on both components on the way up), thrust
    /// and drag along the three-dimensional air-relative velocity, and the rotating frame's
    /// apparent acceleration. On a rail the rocket moves along it (at QE in the trajectory
    /// plane): the rail resists the part of the apparent acceleration across it.
    // Kept out of line: inlined, it would double the size of `evaluate`, which the planar
    // engine's stepper inlines four times a step.
    #[inline(never)]
    fn evaluate_space(&self, space: &Space, cfg: &Config, t: f64, y: &State) -> Eval {
        let h = y[H];
        let (vz, vx, vy) = (y[VZ], y[VX], y[VY]);
        let air = self.atmosphere.at(h);
        let g = self.gravity.at(h);

        let agl = h - self.ground_altitude_ft;
        let (w_in, w_cross) = (self.wind.at(agl), space.cross_wind.at(agl));
        let factor = if vz > 0.0 && (w_in != 0.0 || w_cross != 0.0) {
            let s = (h - self.launch_altitude_ft).max(0.0) / self.sin_qe;
            wind_factor(self.wavenumber_rad_per_ft * s)
        } else {
            1.0
        };
        let (w_sim, c_sim) = (factor * w_in, factor * w_cross);
        let (vxr, vyr) = (vx - w_sim, vy - c_sim);
        let horizontal = vxr * vxr + vyr * vyr;
        let v = (horizontal + vz * vz).sqrt();
        let mach = v / air.speed_of_sound_fps;
        let q = 0.5 * air.density_slug_ft3 * v * v;

        let (thrust, mass) = self.thrust_and_mass(cfg, t, air.pressure_psf);
        let drag_model = &self.drags[cfg.stage_index];
        let mut cd_area = drag_model.cd(mach, thrust > 0.0) * drag_model.reference_area_ft2;
        for chute in cfg.chutes.iter().flatten() {
            cd_area += chute.cd_area_ft2
                * inflation_fraction(t - chute.deployed_s, cfg.inflation_time_constant_s);
        }
        let drag = q * cd_area;
        let apparent = space.apparent_fps2(y);

        let mut e = Eval {
            thrust_lbf: thrust,
            drag_lbf: drag,
            mass_slug: mass,
            velocity_fps: v,
            vxr_fps: vxr,
            mach,
            dynamic_pressure_psf: q,
            wind_physical_fps: w_in,
            wind_factor: factor,
            wind_simulated_fps: w_sim,
            gravity_fps2: g,
            ..Eval::default()
        };
        match cfg.rail {
            Some(rail) => {
                let along = apparent[0] * rail.cos + apparent[2] * rail.sin;
                let drive = (thrust - drag) / mass - g * rail.sin + along;
                rail.constrain(&mut e, drive, vx, vz);
            }
            None => {
                let (ux, uy, uz) = if v > 1e-9 {
                    (vxr / v, vyr / v, vz / v)
                } else {
                    (0.0, 0.0, 1.0)
                };
                let f = (thrust - drag) / mass;
                e.deriv = [
                    vz,
                    f * uz - g + apparent[2],
                    vx,
                    f * ux + apparent[0],
                    vy,
                    f * uy + apparent[1],
                ];
                e.acceleration_fps2 = f - g * uz;
                e.sin_gamma = uz;
                e.cos_gamma = if v > 1e-9 { horizontal.sqrt() / v } else { 0.0 };
            }
        }
        e
    }

    /// Thrust at altitude (lbf) and mass (slug) of the configuration at TALO `t`.
    fn thrust_and_mass(&self, cfg: &Config, t: f64, pressure_psf: f64) -> (f64, f64) {
        match cfg
            .burn
            .and_then(|b| Some((self.motor(b)?, t - b.ignition_s)))
        {
            Some((m, tau)) => {
                let (thrust, burned) = m.thrust_and_burned_lb(tau, pressure_psf);
                (thrust, (cfg.weight_lb - burned) / STANDARD_GRAVITY_FPS2)
            }
            None => (0.0, cfg.weight_lb / STANDARD_GRAVITY_FPS2),
        }
    }
}
