//! Where the flight is on the Earth: the launch site's geodetic position and the latitude and
//! longitude of a point given as a north/east offset from the launcher, on the WGS-84 ellipsoid
//! by Karney's geodesics (geographiclib-rs; no geodesy is written here).
//!
//! A flight's ground offsets (downrange, crossrange, north, east) are distances over the ground
//! from the launcher, and an offset is placed on the ellipsoid as the **geodesic from the site
//! along the bearing atan2(east, north) for the distance hypot(north, east)** (the direct
//! problem). The inverse problem turns a point back into that distance and bearing, so the two
//! agree to the solver's precision (well under a millimetre). Near the launcher a local flat
//! frame and the geodesic differ by about d³/R² (25 mm at 10 km), far below the dispersion of
//! any flight. The distance is measured on the ellipsoid's surface, not at the site's altitude.

pub mod boundary;

use crate::deck::Deck;
use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};
use serde::Serialize;

/// Metres in a foot (international foot, exact).
pub const M_PER_FT: f64 = 0.3048;

/// A geodetic position on WGS-84, degrees (latitude north positive, longitude east positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GeoPoint {
    /// Geodetic latitude, degrees north.
    pub latitude_deg: f64,
    /// Longitude, degrees east, in [-180, 180].
    pub longitude_deg: f64,
}

/// The launcher's position: the origin of every north/east offset of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchSite {
    /// The launcher.
    pub at: GeoPoint,
}

/// A point's distance and bearing from the site, the inverse problem's answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearing {
    /// Geodesic distance from the launcher, ft.
    pub distance_ft: f64,
    /// True bearing at the launcher, degrees clockwise from north, in (-180, 180].
    pub azimuth_deg: f64,
}

impl LaunchSite {
    /// The site at a latitude and longitude (degrees).
    pub fn new(latitude_deg: f64, longitude_deg: f64) -> LaunchSite {
        LaunchSite {
            at: GeoPoint {
                latitude_deg,
                longitude_deg,
            },
        }
    }

    /// The deck's launch site, when it gives a longitude (`site.longitude_deg`).
    pub fn of(deck: &Deck) -> Option<LaunchSite> {
        deck.site
            .longitude_deg
            .map(|lon| LaunchSite::new(deck.site.latitude_deg, lon))
    }

    /// The point `north_ft` north and `east_ft` east of the launcher: the geodesic from the site
    /// along the bearing atan2(east, north) for hypot(north, east) (see the module doc).
    pub fn place(&self, north_ft: f64, east_ft: f64) -> GeoPoint {
        let distance_m = north_ft.hypot(east_ft) * M_PER_FT;
        let azimuth_deg = east_ft.atan2(north_ft).to_degrees();
        self.direct(azimuth_deg, distance_m)
    }

    /// The point `distance_m` metres from the launcher along the true bearing `azimuth_deg`.
    pub fn direct(&self, azimuth_deg: f64, distance_m: f64) -> GeoPoint {
        let (lat, lon): (f64, f64) = Geodesic::wgs84().direct(
            self.at.latitude_deg,
            self.at.longitude_deg,
            azimuth_deg,
            distance_m,
        );
        GeoPoint {
            latitude_deg: lat,
            longitude_deg: lon,
        }
    }

    /// The distance and bearing of a point from the launcher (the inverse problem).
    pub fn bearing_to(&self, p: GeoPoint) -> Bearing {
        let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) = Geodesic::wgs84().inverse(
            self.at.latitude_deg,
            self.at.longitude_deg,
            p.latitude_deg,
            p.longitude_deg,
        );
        Bearing {
            distance_ft: s12 / M_PER_FT,
            azimuth_deg: azi1,
        }
    }

    /// A point as a north/east offset from the launcher, ft: the inverse of [`LaunchSite::place`].
    pub fn offset_of(&self, p: GeoPoint) -> (f64, f64) {
        let b = self.bearing_to(p);
        let (s, c) = b.azimuth_deg.to_radians().sin_cos();
        (b.distance_ft * c, b.distance_ft * s)
    }
}

/// Where a deck's launch-site longitude is given: the Input sheet's cell (from the layout), for
/// the message that refuses a map output without it.
pub fn longitude_cell() -> String {
    match crate::layout::layout().row("site.longitude_deg") {
        Some(r) => {
            let value = crate::layout::CellRef::new(r.at.row, r.at.col + 1);
            format!(
                "the Input sheet's cell {value} (\"{}\", degrees east)",
                r.label
            )
        }
        None => "the launch site's longitude".into(),
    }
}

/// Why a map output cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NoSiteError {
    /// The deck gives no longitude.
    #[error(
        "a map needs the launch site's longitude: fill {cell}, or set site.longitude_deg \
         (east positive) in a deck file"
    )]
    NoLongitude {
        /// Where to give it.
        cell: String,
    },
}

/// The deck's launch site, or the error that names the cell to fill.
pub fn site_of(deck: &Deck) -> Result<LaunchSite, NoSiteError> {
    LaunchSite::of(deck).ok_or_else(|| NoSiteError::NoLongitude {
        cell: longitude_cell(),
    })
}

#[cfg(test)]
mod tests;
