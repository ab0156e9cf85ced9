//! A range boundary (`dispersion --boundary range.geojson`): the area impacts must stay in, as
//! GeoJSON polygons in longitude/latitude, and the count of impacts outside it.
//!
//! The polygons' edges are straight lines in longitude/latitude, as GeoJSON defines them
//! (RFC 7946 §3.1.1), and the test is geo's point-in-polygon in that plane. A point on an edge
//! is inside. Holes (inner rings) are outside the range.

use super::GeoPoint;
use geo::{Coord, Intersects, MultiPolygon, Point, Polygon};
use std::path::Path;
use std::str::FromStr;

/// The range's area: one or more polygons (with holes).
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    area: MultiPolygon<f64>,
}

/// Why a boundary file cannot be used. Each message names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BoundaryError {
    /// The file cannot be read.
    #[error("cannot read the boundary {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// Not GeoJSON.
    #[error("the boundary {path} is not GeoJSON: {reason}")]
    NotGeoJson {
        /// The file.
        path: String,
        /// What the parser said.
        reason: String,
    },
    /// GeoJSON without a polygon.
    #[error(
        "the boundary {path} holds no polygon: give the range as a Polygon or MultiPolygon \
         (a geometry, a Feature or a FeatureCollection), longitude first"
    )]
    NoPolygon {
        /// The file.
        path: String,
    },
    /// A coordinate that is no longitude/latitude.
    #[error(
        "the boundary {path} has the point [{x}, {y}], which is no [longitude, latitude] in \
         degrees (GeoJSON gives the longitude first)"
    )]
    NotLonLat {
        /// The file.
        path: String,
        /// The first coordinate.
        x: f64,
        /// The second coordinate.
        y: f64,
    },
}

/// How many impacts landed outside the boundary, of how many.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct OutsideCount {
    /// Impacts outside.
    pub outside: u64,
    /// Impacts tested (the runs that flew).
    pub n: u64,
}

impl OutsideCount {
    /// Count one impact.
    pub fn push(&mut self, outside: bool) {
        self.n += 1;
        self.outside += u64::from(outside);
    }

    /// The share outside (NaN with no impact).
    pub fn share(&self) -> f64 {
        self.outside as f64 / self.n as f64
    }
}

impl Boundary {
    /// Read a GeoJSON file.
    pub fn read(path: &Path) -> Result<Boundary, BoundaryError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| BoundaryError::Read {
            path: shown.clone(),
            source,
        })?;
        Boundary::parse(&text, &shown)
    }

    /// Parse GeoJSON text; `shown` names it in messages.
    pub fn parse(text: &str, shown: &str) -> Result<Boundary, BoundaryError> {
        let not_json = |reason: String| BoundaryError::NotGeoJson {
            path: shown.to_string(),
            reason,
        };
        let json = geojson::GeoJson::from_str(text).map_err(|e| not_json(e.to_string()))?;
        let geometry: geo::Geometry<f64> =
            geo::Geometry::try_from(json).map_err(|e| not_json(e.to_string()))?;
        let mut polygons = Vec::new();
        collect(geometry, &mut polygons);
        if polygons.is_empty() {
            return Err(BoundaryError::NoPolygon {
                path: shown.to_string(),
            });
        }
        for p in &polygons {
            for c in p
                .exterior()
                .coords()
                .chain(p.interiors().iter().flat_map(|r| r.coords()))
            {
                if !(c.x.abs() <= 180.0 && c.y.abs() <= 90.0) {
                    return Err(BoundaryError::NotLonLat {
                        path: shown.to_string(),
                        x: c.x,
                        y: c.y,
                    });
                }
            }
        }
        Ok(Boundary {
            area: MultiPolygon(polygons),
        })
    }

    /// Whether a point is inside the range (on an edge counts as inside).
    pub fn contains(&self, p: GeoPoint) -> bool {
        self.area
            .intersects(&Point::new(p.longitude_deg, p.latitude_deg))
    }

    /// Every ring (outer rings and holes), as the points to draw.
    pub fn rings(&self) -> Vec<Vec<GeoPoint>> {
        let ring = |r: &geo::LineString<f64>| {
            r.coords()
                .map(|c: &Coord<f64>| GeoPoint {
                    latitude_deg: c.y,
                    longitude_deg: c.x,
                })
                .collect()
        };
        self.area
            .iter()
            .flat_map(|p| std::iter::once(ring(p.exterior())).chain(p.interiors().iter().map(ring)))
            .collect()
    }
}

/// The polygons of a geometry, collections opened.
fn collect(g: geo::Geometry<f64>, out: &mut Vec<Polygon<f64>>) {
    match g {
        geo::Geometry::Polygon(p) => out.push(p),
        geo::Geometry::MultiPolygon(m) => out.extend(m.0),
        geo::Geometry::GeometryCollection(c) => {
            for g in c.0 {
                collect(g, out);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: &str = r#"{"type":"Feature","properties":{"name":"range"},"geometry":
        {"type":"Polygon","coordinates":[[[-106.6,33.9],[-106.4,33.9],[-106.4,34.1],[-106.6,34.1],[-106.6,33.9]],
        [[-106.51,33.99],[-106.49,33.99],[-106.49,34.01],[-106.51,34.01],[-106.51,33.99]]]}}"#;

    fn at(lon: f64, lat: f64) -> GeoPoint {
        GeoPoint {
            latitude_deg: lat,
            longitude_deg: lon,
        }
    }

    #[test]
    fn a_point_is_inside_the_outer_ring_and_outside_a_hole() {
        let b = Boundary::parse(SQUARE, "range.geojson").unwrap();
        assert!(b.contains(at(-106.45, 34.05)));
        assert!(!b.contains(at(-106.3, 34.0)), "east of the range");
        assert!(!b.contains(at(-106.5, 34.0)), "in the hole");
        assert!(b.contains(at(-106.4, 34.0)), "on the edge");
        assert_eq!(b.rings().len(), 2);
    }

    #[test]
    fn the_count_gives_the_share_outside() {
        let mut c = OutsideCount::default();
        for i in 0..10 {
            c.push(i < 3);
        }
        assert_eq!((c.outside, c.n), (3, 10));
        assert!((c.share() - 0.3).abs() < 1e-15);
    }

    #[test]
    fn a_file_without_a_polygon_or_with_latitude_first_is_refused_by_name() {
        let line = r#"{"type":"LineString","coordinates":[[0,0],[1,1]]}"#;
        let e = Boundary::parse(line, "r.geojson").unwrap_err().to_string();
        assert!(e.contains("r.geojson") && e.contains("no polygon"), "{e}");
        let swapped = r#"{"type":"Polygon","coordinates":[[[34,-106.6],[34,-106.4],[34.1,-106.4],[34,-106.6]]]}"#;
        let e = Boundary::parse(swapped, "r.geojson")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("[34, -106.6]") && e.contains("longitude first"),
            "{e}"
        );
        let bad = r#"{"type":"Polygon","coordinates":[[[0,0],[0,200],[1,1],[0,0]]]}"#;
        let e = Boundary::parse(bad, "r.geojson").unwrap_err().to_string();
        assert!(e.contains("longitude first"), "{e}");
        let e = Boundary::parse("{", "r.geojson").unwrap_err().to_string();
        assert!(e.contains("not GeoJSON"), "{e}");
    }
}
