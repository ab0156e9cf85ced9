//! Wind (model §9): the N–S/E–W profile resolved into the in-plane and cross-plane components of
//! the trajectory plane, and the component a run flies. The finite-inertia factor F(σ) that turns
//! the physical wind into the simulated one on ascent lives in `inertia` (model §8).

use super::table::interpolate_clamped;
use crate::deck::{Wind, WindComponent};

/// One row of the resolved wind table (manual Figure 3a).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ResolvedWind {
    /// Altitude above ground, ft.
    pub altitude_agl_ft: f64,
    /// In-plane component, ft/s, positive blowing downrange (away from the launcher).
    pub in_plane_fps: f64,
    /// Cross-plane component, ft/s, positive blowing to the right of the trajectory plane.
    pub cross_plane_fps: f64,
    /// ΔW/Δh of the flown component to the next row, 1/s.
    pub gradient_per_s: f64,
}

/// In-plane and cross-plane components of a wind vector (north, east), for a trajectory azimuth
/// measured clockwise from north: in = N·cos Az + E·sin Az, cross = −N·sin Az + E·cos Az.
pub fn resolve(north_fps: f64, east_fps: f64, azimuth_deg: f64) -> (f64, f64) {
    let (s, c) = azimuth_deg.to_radians().sin_cos();
    (north_fps * c + east_fps * s, -north_fps * s + east_fps * c)
}

/// The wind profile a run flies: the selected component vs altitude AGL.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindProfile {
    altitude_agl_ft: Vec<f64>,
    wind_fps: Vec<f64>,
}

impl WindProfile {
    /// Resolve the deck's wind for the trajectory azimuth and keep the selected component.
    pub fn new(wind: &Wind, azimuth_deg: f64) -> WindProfile {
        if wind.component == WindComponent::None {
            return WindProfile::default();
        }
        let (altitude_agl_ft, wind_fps) = wind
            .profile
            .iter()
            .map(|p| {
                let (i, c) = resolve(p.north_fps, p.east_fps, azimuth_deg);
                let w = if wind.component == WindComponent::CrossPlane {
                    c
                } else {
                    i
                };
                (p.altitude_agl_ft, w)
            })
            .unzip();
        WindProfile {
            altitude_agl_ft,
            wind_fps,
        }
    }

    /// The altitudes above ground of the profile's rows: where the wind has its kinks.
    pub fn altitude_nodes_agl_ft(&self) -> &[f64] {
        &self.altitude_agl_ft
    }

    /// Physical wind of the flown component at an altitude above ground, ft/s; the end values
    /// hold outside the table, and no wind is zero.
    pub fn at(&self, altitude_agl_ft: f64) -> f64 {
        interpolate_clamped(&self.altitude_agl_ft, &self.wind_fps, altitude_agl_ft)
    }
}

/// The resolved table with both components and the flown component's gradient (Figure 3a).
pub fn resolved_table(wind: &Wind, azimuth_deg: f64) -> Vec<ResolvedWind> {
    let rows: Vec<(f64, f64, f64)> = wind
        .profile
        .iter()
        .map(|p| {
            let (i, c) = resolve(p.north_fps, p.east_fps, azimuth_deg);
            (p.altitude_agl_ft, i, c)
        })
        .collect();
    let flown = |r: &(f64, f64, f64)| match wind.component {
        WindComponent::CrossPlane => r.2,
        _ => r.1,
    };
    rows.iter()
        .enumerate()
        .map(|(k, r)| {
            let gradient_per_s = match (rows.get(k + 1), k.checked_sub(1).and_then(|j| rows.get(j)))
            {
                (Some(n), _) if n.0 != r.0 => (flown(n) - flown(r)) / (n.0 - r.0),
                (None, Some(p)) if p.0 != r.0 => (flown(r) - flown(p)) / (r.0 - p.0),
                _ => 0.0,
            };
            ResolvedWind {
                altitude_agl_ft: r.0,
                in_plane_fps: r.1,
                cross_plane_fps: r.2,
                gradient_per_s,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::WindPoint;

    #[test]
    fn resolution_follows_the_azimuth() {
        // A wind blowing towards north, flight to the north: all in-plane.
        let (i, c) = resolve(10.0, 0.0, 0.0);
        assert!((i - 10.0).abs() < 1e-12 && c.abs() < 1e-12);
        // Flight to the east: a northward wind blows to the left, i.e. negative cross.
        let (i, c) = resolve(10.0, 0.0, 90.0);
        assert!(i.abs() < 1e-12 && (c + 10.0).abs() < 1e-12);
        // Eastward wind, flight to the north: to the right.
        let (i, c) = resolve(0.0, 5.0, 0.0);
        assert!(i.abs() < 1e-12 && (c - 5.0).abs() < 1e-12);
    }

    #[test]
    fn profile_interpolates_the_selected_component() {
        let wind = Wind {
            component: WindComponent::CrossPlane,
            profile: vec![
                WindPoint {
                    altitude_agl_ft: 0.0,
                    north_fps: 0.0,
                    east_fps: 0.0,
                },
                WindPoint {
                    altitude_agl_ft: 65.0,
                    north_fps: 0.0,
                    east_fps: -6.0,
                },
            ],
        };
        let p = WindProfile::new(&wind, 0.0);
        // Figure 3a: −0.923 ft/s per 10 ft.
        assert!((p.at(10.0) + 0.923_076_923).abs() < 1e-9);
        assert_eq!(p.at(1000.0), -6.0);
        let t = resolved_table(&wind, 0.0);
        assert!((t[0].gradient_per_s + 0.0923).abs() < 1e-4);
        let none = WindProfile::new(&Wind::default(), 0.0);
        assert_eq!(none.at(100.0), 0.0);
    }
}
