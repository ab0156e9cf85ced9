//! Off-line Coriolis corrections (model §10): a regular perturbation of a drag-free parabola
//! fixed in inertial space, applied to the nominal apogee and impact after the run, as SKYAERO
//! does them off line (S38).

use serde::Serialize;

/// Earth's rotation rate Ω, rad/s.
pub const EARTH_ROTATION_RAD_PER_S: f64 = 7.292_115_9e-5;

/// The four corrections.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoriolisCorrections {
    /// Apogee altitude change ΔH, ft.
    pub apogee_altitude_change_ft: f64,
    /// Impact time change Δt, s.
    pub impact_time_change_s: f64,
    /// Northward impact displacement ΔN, ft.
    pub impact_north_change_ft: f64,
    /// Eastward impact displacement ΔE, ft.
    pub impact_east_change_ft: f64,
}

/// Corrections for a flight with apogee `h` ft above the launch point and impact range `r` ft,
/// along azimuth Az (deg from north), at latitude φ, with sea-level gravity g (model §10):
///
/// ΔH = Ω·r·cos φ·sin Az·√(h/(2g)),  Δt = 2Ω·r·cos φ·sin Az / g,
/// ΔN = −Ω·r·sin φ·sin Az·√(8h/g),   ΔE = −Ω·[(4/3)cos φ − (r/h)·sin φ·cos Az]·√(8h³/g).
pub fn corrections(
    apogee_above_launch_ft: f64,
    impact_range_ft: f64,
    azimuth_deg: f64,
    latitude_deg: f64,
    gravity_fps2: f64,
) -> CoriolisCorrections {
    let w = EARTH_ROTATION_RAD_PER_S;
    let h = apogee_above_launch_ft.max(0.0);
    let r = impact_range_ft;
    let g = gravity_fps2;
    let (sp, cp) = latitude_deg.to_radians().sin_cos();
    let (sa, ca) = azimuth_deg.to_radians().sin_cos();
    let east = if h > 0.0 {
        -w * ((4.0 / 3.0) * cp - (r / h) * sp * ca) * (8.0 * h * h * h / g).sqrt()
    } else {
        0.0
    };
    CoriolisCorrections {
        apogee_altitude_change_ft: w * r * cp * sa * (h / (2.0 * g)).sqrt(),
        impact_time_change_s: 2.0 * w * r * cp * sa / g,
        impact_north_change_ft: -w * r * sp * sa * (8.0 * h / g).sqrt(),
        impact_east_change_ft: east,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate the Coriolis acceleration −2Ω×v along the parabola numerically (local ENU frame)
    /// and compare with the closed form: an independent check of the slide's formulas.
    fn numeric(h: f64, r: f64, az_deg: f64, lat_deg: f64, g: f64) -> (f64, f64) {
        let t_f = (8.0 * h / g).sqrt();
        let (sa, ca) = az_deg.to_radians().sin_cos();
        let (sp, cp) = lat_deg.to_radians().sin_cos();
        // Ω in ENU: (0, Ω cos φ, Ω sin φ).
        let om = [
            0.0,
            EARTH_ROTATION_RAD_PER_S * cp,
            EARTH_ROTATION_RAD_PER_S * sp,
        ];
        let n = 200_000;
        let dt = t_f / n as f64;
        let (mut de, mut dn) = (0.0, 0.0);
        let (mut ve, mut vn) = (0.0, 0.0);
        for k in 0..n {
            let t = (k as f64 + 0.5) * dt;
            let vh = r / t_f;
            let v = [vh * sa, vh * ca, g * (t_f / 2.0 - t)];
            // a = −2 Ω × v
            let ax = -2.0 * (om[1] * v[2] - om[2] * v[1]);
            let ay = -2.0 * (om[2] * v[0] - om[0] * v[2]);
            ve += ax * dt;
            vn += ay * dt;
            de += ve * dt;
            dn += vn * dt;
        }
        (dn, de)
    }

    #[test]
    fn closed_form_matches_integrated_deflection() {
        let (h, r, az, lat, g) = (30_000.0, 5_000.0, 60.0, 34.0, 32.1392);
        let c = corrections(h, r, az, lat, g);
        let (dn, de) = numeric(h, r, az, lat, g);
        assert!(
            (c.impact_north_change_ft - dn).abs() < 1e-3 * dn.abs().max(1.0),
            "{c:?} {dn}"
        );
        assert!(
            (c.impact_east_change_ft - de).abs() < 1e-3 * de.abs().max(1.0),
            "{c:?} {de}"
        );
        // Northern hemisphere, eastward flight: deflected south (model §10).
        assert!(corrections(h, r, 90.0, lat, g).impact_north_change_ft < 0.0);
    }
}
