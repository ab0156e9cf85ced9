//! Gravity and geodesy (model §3): the Potsdam sea-level gravity with its latitude correction,
//! the ellipsoid's geodetic tangent radius, and the inverse-square law with altitude. SKYAERO lumps
//! the centripetal acceleration into this apparent gravity (S28).

/// Equatorial Earth radius a, ft (manual Figure 2).
pub const EQUATORIAL_RADIUS_FT: f64 = 20_925_597.9;
/// Polar Earth radius b, ft (manual Figure 2).
pub const POLAR_RADIUS_FT: f64 = 20_855_437.3;

/// Sea-level gravity at geodetic latitude φ, ft/s² (model §3, ✔ 32.1392 at 34°).
pub fn sea_level_gravity_fps2(latitude_deg: f64) -> f64 {
    let phi = latitude_deg.to_radians();
    let s = phi.sin();
    let s2 = (2.0 * phi).sin();
    32.087_622_8 * (1.0 + 0.005_302_24 * s * s - 0.000_058 * s2 * s2)
}

/// Geodetic tangent radius of the ellipsoid at latitude φ, ft (model §3).
/// R² = ((a²cos φ)² + (b²sin φ)²) / ((a cos φ)² + (b sin φ)²).
pub fn earth_radius_ft(latitude_deg: f64) -> f64 {
    let phi = latitude_deg.to_radians();
    let (a, b) = (EQUATORIAL_RADIUS_FT, POLAR_RADIUS_FT);
    let (c, s) = (phi.cos(), phi.sin());
    let num = (a * a * c).powi(2) + (b * b * s).powi(2);
    let den = (a * c).powi(2) + (b * s).powi(2);
    (num / den).sqrt()
}

/// Gravity at the launch latitude as a function of altitude: the per-run constants, so the hot
/// loop does one division.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity {
    /// g(φ, 0), ft/s².
    pub sea_level_fps2: f64,
    /// Earth radius R used in the inverse-square law, ft.
    pub earth_radius_ft: f64,
}

impl Gravity {
    /// Gravity model for a launch at geodetic latitude φ.
    pub fn new(latitude_deg: f64) -> Self {
        Gravity {
            sea_level_fps2: sea_level_gravity_fps2(latitude_deg),
            earth_radius_ft: earth_radius_ft(latitude_deg),
        }
    }

    /// g(φ, h) = g(φ, 0)·R²/(R + h)², h in ft above the ellipsoid (MSL).
    pub fn at(&self, altitude_ft: f64) -> f64 {
        let r = self.earth_radius_ft;
        let k = r / (r + altitude_ft);
        self.sea_level_fps2 * k * k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn potsdam_gravity_at_34_degrees() {
        // ✔ model §3: 32.1392 ft/s² at φ = 34°.
        assert_eq!((sea_level_gravity_fps2(34.0) * 1e4).round() / 1e4, 32.1392);
    }

    #[test]
    fn tangent_radius_at_34_degrees() {
        // model §3: the formula gives 20,903,785.3 ft (the manual prints 20,902,678.394).
        assert!(
            (earth_radius_ft(34.0) - 20_903_785.3).abs() < 0.05,
            "{}",
            earth_radius_ft(34.0)
        );
        assert!((earth_radius_ft(0.0) - EQUATORIAL_RADIUS_FT).abs() < 1e-6);
        // At the pole the tangent radius is b.
        assert!((earth_radius_ft(90.0) - POLAR_RADIUS_FT).abs() < 1e-3);
    }

    #[test]
    fn inverse_square_law() {
        let g = Gravity::new(34.0);
        let h = g.earth_radius_ft; // one radius up: a quarter of the sea-level value
        assert!((g.at(h) - g.sea_level_fps2 / 4.0).abs() < 1e-12);
        assert_eq!(g.at(0.0), g.sea_level_fps2);
    }
}
