//! A planetary-boundary-layer wind profile for studies without measured winds (model §8, S43):
//! the 1/7 power law `W(h) = W_ref·(h/h_ref)^(1/7)` up to the top of the layer, constant above.
//! The slides use a 1000 m layer with 1 m/s at its top; a user usually knows the surface wind,
//! measured at the 10 m anemometer height.

use crate::deck::WindPoint;

/// The exponent of the power law.
pub const POWER_LAW_EXPONENT: f64 = 1.0 / 7.0;

/// A 1/7 power-law boundary layer blowing from one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLawProfile {
    /// Wind speed at the reference height, ft/s.
    pub reference_speed_fps: f64,
    /// Reference height above ground, ft (10 m = 32.8084 ft for a surface anemometer).
    pub reference_height_ft: f64,
    /// Meteorological direction the wind comes from, degrees clockwise from north.
    pub from_deg: f64,
    /// Top of the boundary layer above ground, ft; the wind is constant above it.
    pub top_ft: f64,
}

impl PowerLawProfile {
    /// Wind speed at a height above ground, ft/s.
    pub fn speed_fps(&self, height_agl_ft: f64) -> f64 {
        let h = height_agl_ft.clamp(0.0, self.top_ft);
        self.reference_speed_fps * (h / self.reference_height_ft).powf(POWER_LAW_EXPONENT)
    }

    /// The profile as a wind table of `levels` + 1 rows from the ground to the top. The levels
    /// are spaced so that the speed rises by equal steps (h_k = top·(k/levels)^7), which keeps
    /// the table's linear interpolation within 1/levels of the top speed everywhere, even in
    /// the steep lowest metres. Heights are rounded down to 0.01 ft (so none passes the top) and the speed is computed at the
    /// rounded height, so every row lies exactly on the law.
    pub fn table(&self, levels: usize) -> Vec<WindPoint> {
        let n = levels.max(1);
        let (s, c) = self.from_deg.to_radians().sin_cos();
        let mut points: Vec<WindPoint> = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let frac = k as f64 / n as f64;
            let h = (self.top_ft * frac.powi(7) * 100.0).floor() / 100.0;
            if points.last().is_some_and(|p| p.altitude_agl_ft >= h) {
                continue;
            }
            let w = self.speed_fps(h);
            points.push(WindPoint {
                altitude_agl_ft: h,
                north_fps: -w * c,
                east_fps: -w * s,
            });
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slides_layer() {
        // S43: 1000 m thick, 1 m/s at 1000 m.
        let p = PowerLawProfile {
            reference_speed_fps: 1.0 / 0.3048,
            reference_height_ft: 1000.0 / 0.3048,
            from_deg: 270.0,
            top_ft: 1000.0 / 0.3048,
        };
        // At 100 m: 10^(-1/7) = 0.71969 m/s.
        let w = p.speed_fps(100.0 / 0.3048) * 0.3048;
        assert!((w - 0.719_685_673).abs() < 1e-8, "{w}");
        assert_eq!(p.speed_fps(0.0), 0.0);
        assert_eq!(p.speed_fps(5000.0), p.speed_fps(1000.0 / 0.3048));
        let t = p.table(12);
        assert_eq!(t.first().unwrap().altitude_agl_ft, 0.0);
        assert_eq!(t.last().unwrap().altitude_agl_ft, 3280.83);
        assert!(t
            .windows(2)
            .all(|w| w[0].altitude_agl_ft < w[1].altitude_agl_ft));
        // From the west: all towards the east, and every row on the law.
        for r in &t {
            assert!(r.north_fps.abs() < 1e-12);
            let law =
                p.reference_speed_fps * (r.altitude_agl_ft / p.reference_height_ft).powf(1.0 / 7.0);
            assert!(
                (r.east_fps - law).abs() < 1e-12,
                "{} {} {}",
                r.altitude_agl_ft,
                r.east_fps,
                law
            );
        }
    }
}
