//! Launcher angles for a desired impact point (model §11, manual §3.3, Figure 15): tilt into the
//! cross wind and along the plane so the wind-induced displacements cancel, by linear
//! interpolation in impact-range vs tilt tables.

use super::table::interpolate_clamped;
use serde::Serialize;

/// Inputs of the "launcher angles" sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct LauncherAnglesInput {
    /// Cross-plane wind-induced impact displacement at QE = 90°, D_c, ft.
    pub cross_displacement_ft: f64,
    /// Zero-wind impact range (ft) vs tilt (deg), ascending tilt.
    pub zero_wind: Vec<(f64, f64)>,
    /// In-plane-wind impact range (ft) vs tilt (deg), ascending tilt.
    pub in_plane_wind: Vec<(f64, f64)>,
    /// Desired in-plane impact component, ft.
    pub desired_in_plane_ft: f64,
    /// Desired cross-plane impact component, ft.
    pub desired_cross_plane_ft: f64,
    /// Desired trajectory azimuth Az, deg.
    pub azimuth_deg: f64,
}

/// The settings the sheet computes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LauncherAngles {
    /// Cross-plane compensatory tilt T_C, deg (negative: into the wind).
    pub cross_tilt_deg: f64,
    /// In-plane compensatory tilt T_I, deg.
    pub in_plane_tilt_deg: f64,
    /// Total tilt T_T = √(T_C² + T_I²), deg.
    pub total_tilt_deg: f64,
    /// Quadrant elevation QE = 90° − T_T.
    pub quadrant_elevation_deg: f64,
    /// True launcher azimuth Az + atan2(T_C, T_I), deg.
    pub launcher_azimuth_deg: f64,
}

/// An azimuth as a true bearing in [0, 360) degrees clockwise from north, as launch crews set
/// a launcher (model §11). A value within half a ten-thousandth of a degree below 360 is 0, so
/// a bearing printed to four decimals never reads 360.
pub fn bearing_deg(azimuth_deg: f64) -> f64 {
    let b = azimuth_deg.rem_euclid(360.0);
    if b >= 359.999_95 {
        0.0
    } else {
        b
    }
}

/// Tilt at which a range-vs-tilt table reaches `range_ft` (inverse linear interpolation).
fn tilt_for_range(table: &[(f64, f64)], range_ft: f64) -> f64 {
    let tilts: Vec<f64> = table.iter().map(|p| p.1).collect();
    let ranges: Vec<f64> = table.iter().map(|p| p.0).collect();
    interpolate_clamped(&ranges, &tilts, range_ft)
}

/// The Figure 15 procedure. Tables are (range ft, tilt deg) pairs with range increasing.
/// The cross tilt leans into the wind: against the side the cross wind would carry the rocket
/// to, D_c − desired cross (the manual's sheet has D_c > desired and writes T_C = −tilt; the
/// sign makes the same rule work for a wind from the other side).
pub fn launcher_angles(input: &LauncherAnglesInput) -> LauncherAngles {
    let excess = input.cross_displacement_ft - input.desired_cross_plane_ft;
    let cross = -excess.signum() * tilt_for_range(&input.zero_wind, excess.abs());
    let in_plane = tilt_for_range(&input.in_plane_wind, input.desired_in_plane_ft);
    let total = cross.hypot(in_plane);
    LauncherAngles {
        cross_tilt_deg: cross,
        in_plane_tilt_deg: in_plane,
        total_tilt_deg: total,
        quadrant_elevation_deg: 90.0 - total,
        launcher_azimuth_deg: input.azimuth_deg + cross.atan2(in_plane).to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_15() {
        // ✔ model §11.
        let input = LauncherAnglesInput {
            cross_displacement_ft: 1396.0,
            zero_wind: vec![
                (0.0, 0.0),
                (611.4, 2.0),
                (1217.3, 4.0),
                (1814.6, 6.0),
                (2401.1, 8.0),
            ],
            in_plane_wind: vec![(1270.6, 0.0), (1954.1, 2.0), (2284.1, 3.0), (3508.3, 7.0)],
            desired_in_plane_ft: 2000.0,
            desired_cross_plane_ft: 0.0,
            azimuth_deg: 0.0,
        };
        let a = launcher_angles(&input);
        assert!((a.cross_tilt_deg + 4.598359283).abs() < 1e-8, "{a:?}");
        assert!((a.in_plane_tilt_deg - 2.139090909).abs() < 1e-8);
        assert!((a.total_tilt_deg - 5.071549863).abs() < 1e-8);
        assert!((a.quadrant_elevation_deg - 84.9284501).abs() < 1e-7);
        assert!((a.launcher_azimuth_deg + 65.05282548).abs() < 1e-7);
        // The wind from the other side mirrors the setting.
        let mirrored = launcher_angles(&LauncherAnglesInput {
            cross_displacement_ft: -1396.0,
            ..input
        });
        assert!((mirrored.cross_tilt_deg - 4.598359283).abs() < 1e-8);
        assert!((mirrored.launcher_azimuth_deg - 65.05282548).abs() < 1e-7);
    }
}
