//! On-line Coriolis correction: the first-order effect of the Coriolis acceleration −2Ω×v along
//! the trajectory actually flown, with thrust and drag acting on the perturbation
//! (compare the off-line parabola formulas of model §10).
//!
//! The planar flight is the nominal solution; the perturbation δr, δv (downrange x, crossrange
//! y to the right of the trajectory plane, up z) obeys the 3-D zero-lift point-mass equations
//! linearised about it:
//!
//! `δv' = −2Ω×v + J·δv`,  `δr' = δv`,
//!
//! where v is the planar velocity relative to the rotating Earth and J the Jacobian of the
//! specific force `F = (T − D)/m · û` (û along the air-relative velocity, D ∝ V²) with respect
//! to the velocity: across û it is `(T − D)/(m·V)` (the velocity turns into the relative wind,
//! model §1), along û it is `−2D/(m·V)`. Under a canopy both damp the perturbation, which is why
//! the parabola formula, which keeps adding drift, overestimates the correction of a flight on
//! chutes. −2Ω×δv (second order in Ω), the gravity and density gradients acting on δz (a few
//! parts per million of the correction) are left out. On a rail the perturbation is held at
//! zero: the launcher resists it.
//!
//! The engine samples the nominal flight at every step; between samples the linear system is
//! advanced by the implicit trapezoidal rule (second order, and stable for the stiff damping of
//! an inflating canopy at any step). Everything is fixed-size: nothing allocates.

use super::coriolis::EARTH_ROTATION_RAD_PER_S;
use serde::Serialize;

/// The nominal flight at one instant, as the perturbation needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalSample {
    /// TALO, s.
    pub time_s: f64,
    /// Inertial (Earth-relative) horizontal velocity Vx, ft/s.
    pub vx_fps: f64,
    /// Vertical velocity Vz, ft/s.
    pub vz_fps: f64,
    /// Thrust at altitude, lbf.
    pub thrust_lbf: f64,
    /// Drag, lbf.
    pub drag_lbf: f64,
    /// Mass, slug.
    pub mass_slug: f64,
    /// Air-relative speed V, ft/s.
    pub velocity_fps: f64,
    /// cos γ of the air-relative velocity.
    pub cos_gamma: f64,
    /// sin γ of the air-relative velocity.
    pub sin_gamma: f64,
    /// Constrained to a (real or virtual) launcher.
    pub on_rail: bool,
}

/// The correction the engine applies to the impact point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct OnlineCoriolis {
    /// Downrange impact change, ft.
    pub impact_downrange_change_ft: f64,
    /// Crossrange impact change (positive to the right of the trajectory plane), ft.
    pub impact_crossrange_change_ft: f64,
    /// Northward impact change ΔN, ft.
    pub impact_north_change_ft: f64,
    /// Eastward impact change ΔE, ft.
    pub impact_east_change_ft: f64,
    /// Impact time change Δt, s.
    pub impact_time_change_s: f64,
}

/// The perturbation state carried with a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoriolisPerturbation {
    /// −2Ω in the trajectory frame (x downrange, y right, z up).
    minus_two_omega: [f64; 3],
    /// Trajectory azimuth, sin and cos.
    sin_az: f64,
    cos_az: f64,
    /// δr, ft, and δv, ft/s, in the trajectory frame.
    dr: [f64; 3],
    dv: [f64; 3],
    /// The last sample.
    last: Option<NominalSample>,
    /// The linear system at the last sample, the start of the next interval.
    last_linear: Option<Linear>,
}

/// The linear system at one sample: δv' = A·δv + b, A acting on (x, z) in the plane and on y
/// across it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Linear {
    a_xz: [[f64; 2]; 2],
    a_y: f64,
    b: [f64; 3],
}

impl CoriolisPerturbation {
    /// A perturbation at rest, for a flight along `azimuth_deg` (clockwise from north) at
    /// geodetic latitude `latitude_deg`.
    pub fn new(latitude_deg: f64, azimuth_deg: f64) -> CoriolisPerturbation {
        let (sp, cp) = latitude_deg.to_radians().sin_cos();
        let (sin_az, cos_az) = azimuth_deg.to_radians().sin_cos();
        // Ω in east-north-up is Ω(0, cos φ, sin φ); x̂ = (sin Az, cos Az, 0), ŷ = (cos Az, −sin Az, 0).
        let w = EARTH_ROTATION_RAD_PER_S;
        let omega_enu = [0.0, w * cp, w * sp];
        let x = [sin_az, cos_az, 0.0];
        let y = [cos_az, -sin_az, 0.0];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        CoriolisPerturbation {
            minus_two_omega: [
                -2.0 * dot(omega_enu, x),
                -2.0 * dot(omega_enu, y),
                -2.0 * omega_enu[2],
            ],
            sin_az,
            cos_az,
            dr: [0.0; 3],
            dv: [0.0; 3],
            last: None,
            last_linear: None,
        }
    }

    /// −2Ω×v for the planar velocity (Vx along x, Vz along z), in the trajectory frame. The
    /// frame (x, y, z) is left-handed (y points right), so the cross product is taken in
    /// east-north-up and projected.
    fn coriolis(&self, vx: f64, vz: f64) -> [f64; 3] {
        // In ENU: v = Vx·x̂ + Vz·ẑ; a = −2Ω×v. Write m = −2Ω (ENU) from its projections.
        let (s, c) = (self.sin_az, self.cos_az);
        let [mx, my, mz] = self.minus_two_omega;
        // m_ENU = mx·x̂ + my·ŷ + mz·ẑ.
        let m = [mx * s + my * c, mx * c - my * s, mz];
        let v = [vx * s, vx * c, vz];
        let a = [
            m[1] * v[2] - m[2] * v[1],
            m[2] * v[0] - m[0] * v[2],
            m[0] * v[1] - m[1] * v[0],
        ];
        [a[0] * s + a[1] * c, a[0] * c - a[1] * s, a[2]]
    }

    fn linear(&self, n: &NominalSample) -> Linear {
        let (across, along) = if n.velocity_fps > 1e-6 && n.mass_slug > 0.0 {
            (
                (n.thrust_lbf - n.drag_lbf) / (n.mass_slug * n.velocity_fps),
                -2.0 * n.drag_lbf / (n.mass_slug * n.velocity_fps),
            )
        } else {
            (0.0, 0.0)
        };
        let (c, s) = (n.cos_gamma, n.sin_gamma);
        // A = across·(I − ûûᵀ) + along·ûûᵀ, û = (cos γ, sin γ) in (x, z).
        let d = along - across;
        Linear {
            a_xz: [
                [across + d * c * c, d * c * s],
                [d * c * s, across + d * s * s],
            ],
            a_y: across,
            b: self.coriolis(n.vx_fps, n.vz_fps),
        }
    }

    /// Advance the perturbation to a new sample of the nominal flight (samples in time order;
    /// a repeated time, as at a phase switch, only replaces the coefficients).
    pub fn sample(&mut self, now: NominalSample) {
        // The system at `now` ends this interval and starts the next: computed once.
        let l1 = self.linear(&now);
        let l0 = self.last_linear.replace(l1);
        let Some(prev) = self.last.replace(now) else {
            return;
        };
        if prev.on_rail || now.on_rail {
            self.dr = [0.0; 3];
            self.dv = [0.0; 3];
            return;
        }
        let h = now.time_s - prev.time_s;
        if h <= 0.0 {
            return;
        }
        let l0 = l0.unwrap_or_else(|| self.linear(&prev));
        let v0 = self.dv;
        let half = 0.5 * h;
        // (I − h/2·A1)·v1 = (I + h/2·A0)·v0 + h/2·(b0 + b1), in the plane and across it.
        let rhs_x = v0[0]
            + half * (l0.a_xz[0][0] * v0[0] + l0.a_xz[0][1] * v0[2])
            + half * (l0.b[0] + l1.b[0]);
        let rhs_z = v0[2]
            + half * (l0.a_xz[1][0] * v0[0] + l0.a_xz[1][1] * v0[2])
            + half * (l0.b[2] + l1.b[2]);
        let m = [
            [1.0 - half * l1.a_xz[0][0], -half * l1.a_xz[0][1]],
            [-half * l1.a_xz[1][0], 1.0 - half * l1.a_xz[1][1]],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let (vx1, vz1) = if det.abs() > 1e-12 {
            (
                (rhs_x * m[1][1] - m[0][1] * rhs_z) / det,
                (m[0][0] * rhs_z - m[1][0] * rhs_x) / det,
            )
        } else {
            (rhs_x, rhs_z)
        };
        let vy1 =
            (v0[1] * (1.0 + half * l0.a_y) + half * (l0.b[1] + l1.b[1])) / (1.0 - half * l1.a_y);
        let v1 = [vx1, vy1, vz1];
        for k in 0..3 {
            self.dr[k] += half * (v0[k] + v1[k]);
        }
        self.dv = v1;
    }

    /// The impact correction, given the nominal velocity at impact: the perturbed flight
    /// reaches the impact altitude Δt = −δz/Vz later, having moved Vx·Δt further downrange.
    pub fn impact_correction(&self) -> OnlineCoriolis {
        let Some(n) = self.last else {
            return OnlineCoriolis::default();
        };
        let dt = if n.vz_fps < -1e-9 {
            -self.dr[2] / n.vz_fps
        } else {
            0.0
        };
        let dx = self.dr[0] + n.vx_fps * dt;
        let dy = self.dr[1];
        OnlineCoriolis {
            impact_downrange_change_ft: dx,
            impact_crossrange_change_ft: dy,
            impact_north_change_ft: dx * self.cos_az - dy * self.sin_az,
            impact_east_change_ft: dx * self.sin_az + dy * self.cos_az,
            impact_time_change_s: dt,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drag-free, thrust-free flight along a parabola: the perturbation must reproduce the
    /// closed-form corrections of model §10, which integrate the same −2Ω×v along it to the
    /// nominal impact time; the impact point then moves on by Vx·Δt along the azimuth.
    #[test]
    fn a_ballistic_parabola_matches_the_off_line_formulas() {
        let (h, r, g): (f64, f64, f64) = (20_000.0, 6_000.0, 32.14);
        for (az, lat) in [(0.0, 34.0), (90.0, 34.0), (270.0, -30.0), (45.0, 60.0)] {
            let t_f = (8.0 * h / g).sqrt();
            let mut p = CoriolisPerturbation::new(lat, az);
            let n = 4000;
            for k in 0..=n {
                let t = t_f * k as f64 / n as f64;
                let vz = g * (t_f / 2.0 - t);
                let vx = r / t_f;
                let v = vx.hypot(vz);
                p.sample(NominalSample {
                    time_s: t,
                    vx_fps: vx,
                    vz_fps: vz,
                    thrust_lbf: 0.0,
                    drag_lbf: 0.0,
                    mass_slug: 1.0,
                    velocity_fps: v,
                    cos_gamma: vx / v,
                    sin_gamma: vz / v,
                    on_rail: false,
                });
            }
            let c = super::super::coriolis::corrections(h, r, az, lat, g);
            let o = p.impact_correction();
            let late = r / t_f * c.impact_time_change_s;
            let (sa, ca) = az.to_radians().sin_cos();
            assert!(
                (o.impact_north_change_ft - c.impact_north_change_ft - late * ca).abs() < 0.01,
                "{az} {lat}: {o:?} {c:?}"
            );
            assert!(
                (o.impact_east_change_ft - c.impact_east_change_ft - late * sa).abs() < 0.01,
                "{az} {lat}: {o:?} {c:?}"
            );
            assert!((o.impact_time_change_s - c.impact_time_change_s).abs() < 1e-5);
        }
    }
}
