//! One map file written feature by feature, in KML or GeoJSON.

use crate::geodesy::GeoPoint;
use kml::types::{
    AltitudeMode, Coord, Element, Geometry, IconStyle, LineString, LineStyle, LinearRing,
    Placemark, Point, PolyStyle, Polygon, Style,
};
use kml::{Kml, KmlWriter};
use serde_json::Value as Json;
use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::Path;

/// The id of the `Document` of every KML map skyaero writes: its signature.
pub const KML_DOCUMENT_ID: &str = "skyaero-map";

/// The start of every KML map, up to and including the signed `Document` tag.
const KML_START: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document id=\"skyaero-map\">";

/// The start of every GeoJSON map: the FeatureCollection's type and skyaero's signature.
const GEOJSON_START: &str = "{ \"type\": \"FeatureCollection\", \"generator\": \"skyaero\",";

/// A map file's format, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// `.kml`: Google Earth.
    Kml,
    /// `.geojson`: QGIS, web maps.
    GeoJson,
}

impl MapFormat {
    /// The format an extension (any case) names.
    pub fn of(path: &Path) -> Option<MapFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "kml" => Some(MapFormat::Kml),
            "geojson" => Some(MapFormat::GeoJson),
            _ => None,
        }
    }
}

/// Why a map could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// No launch-site longitude.
    #[error(transparent)]
    NoSite(#[from] crate::geodesy::NoSiteError),
    /// Writing failed.
    #[error("cannot write the map: {0}")]
    Io(#[from] std::io::Error),
    /// The KML writer failed.
    #[error("cannot write the KML map: {0}")]
    Kml(String),
    /// The GeoJSON writer failed.
    #[error("cannot write the GeoJSON map: {0}")]
    GeoJson(String),
    /// The study's runs could not be read back.
    #[error("cannot read the study's runs for the map: {0}")]
    Runs(String),
}

/// What a feature is: its KML style and its GeoJSON `layer` property.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layer {
    /// The launcher.
    Launcher,
    /// The flown trajectory.
    Trajectory,
    /// A flight event (burnout, apogee, a chute).
    Event,
    /// A predicted or run's impact point.
    Impact,
    /// An impact outside the range boundary.
    ImpactOutside,
    /// The mean impact of a study.
    MeanImpact,
    /// A dispersion ellipse.
    Ellipse,
    /// A keep-out circle about the launcher.
    KeepOut,
    /// The range boundary.
    Boundary,
    /// A launcher setting's target impact point.
    Target,
    /// A dropped stage's impact point.
    BoosterImpact,
}

impl Layer {
    /// Its name: the KML style id and the GeoJSON `layer` property.
    pub fn name(self) -> &'static str {
        match self {
            Layer::Launcher => "launcher",
            Layer::Trajectory => "trajectory",
            Layer::Event => "event",
            Layer::Impact => "impact",
            Layer::ImpactOutside => "impact_outside",
            Layer::MeanImpact => "mean_impact",
            Layer::Ellipse => "ellipse",
            Layer::KeepOut => "keep_out",
            Layer::Boundary => "boundary",
            Layer::Target => "target",
            Layer::BoosterImpact => "booster_impact",
        }
    }

    /// KML colour, aabbggrr.
    fn colour(self) -> &'static str {
        match self {
            Layer::Launcher => "ff000000",
            Layer::Trajectory => "ffff6600",
            Layer::Event => "ff00ccff",
            Layer::Impact => "ffcc6633",
            Layer::ImpactOutside => "ff0000ff",
            Layer::MeanImpact => "ff00ffff",
            Layer::Ellipse => "ff00a5ff",
            Layer::KeepOut => "ff0000cc",
            Layer::Boundary => "ff00cc00",
            Layer::Target => "ffff00ff",
            Layer::BoosterImpact => "ff7f00ff",
        }
    }

    const ALL: [Layer; 11] = [
        Layer::Launcher,
        Layer::Trajectory,
        Layer::Event,
        Layer::Impact,
        Layer::ImpactOutside,
        Layer::MeanImpact,
        Layer::Ellipse,
        Layer::KeepOut,
        Layer::Boundary,
        Layer::Target,
        Layer::BoosterImpact,
    ];
}

/// A feature's geometry. Altitudes are metres MSL; `None` lies on the ground.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A point.
    Point(GeoPoint, Option<f64>),
    /// A line in the air (absolute altitudes).
    Line(Vec<(GeoPoint, f64)>),
    /// A closed ring on the ground (the first point is repeated at the end).
    Polygon(Vec<GeoPoint>),
}

/// One feature of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct Feature {
    /// Its name (KML `name`, GeoJSON property `name`).
    pub name: String,
    /// What it is.
    pub layer: Layer,
    /// Where.
    pub shape: Shape,
    /// Values shown with it (KML `ExtendedData`, GeoJSON properties), units in the names.
    pub properties: Vec<(&'static str, Json)>,
}

/// A map being written.
pub struct MapWriter<W: Write> {
    out: Out<W>,
}

enum Out<W: Write> {
    Kml(W),
    GeoJson(geojson::FeatureWriter<W>),
}

impl<W: Write> MapWriter<W> {
    /// Start a map titled `title`.
    pub fn new(format: MapFormat, mut w: W, title: &str) -> Result<MapWriter<W>, MapError> {
        let out = match format {
            MapFormat::Kml => {
                w.write_all(KML_START.as_bytes())?;
                let mut k = KmlWriter::<_, f64>::from_writer(&mut w);
                let kml_err = |e: kml::Error| MapError::Kml(e.to_string());
                k.write(&Kml::Element(text_element("name", title)))
                    .map_err(kml_err)?;
                for layer in Layer::ALL {
                    k.write(&Kml::Style(style(layer))).map_err(kml_err)?;
                }
                Out::Kml(w)
            }
            MapFormat::GeoJson => {
                // The first foreign member is the signature: `FeatureWriter` writes it as the
                // file's fixed first bytes (`GEOJSON_START`).
                let mut f = geojson::FeatureWriter::from_writer(w);
                let err = |e: geojson::Error| MapError::GeoJson(e.to_string());
                f.write_foreign_member("generator", "skyaero")
                    .map_err(err)?;
                f.write_foreign_member("name", title).map_err(err)?;
                Out::GeoJson(f)
            }
        };
        Ok(MapWriter { out })
    }

    /// Write one feature.
    pub fn feature(&mut self, f: &Feature) -> Result<(), MapError> {
        match &mut self.out {
            Out::Kml(w) => KmlWriter::<_, f64>::from_writer(w)
                .write(&Kml::Placemark(placemark(f)))
                .map_err(|e| MapError::Kml(e.to_string())),
            Out::GeoJson(g) => g
                .write_feature(&geojson_feature(f))
                .map_err(|e| MapError::GeoJson(e.to_string())),
        }
    }

    /// Open a folder named `name` (a KML `Folder`, which Google Earth shows as a layer to turn
    /// on and off); GeoJSON has no folders, so there a feature names its layer in its
    /// properties. `id` is a word (letters, digits, `-`).
    pub fn begin_folder(&mut self, id: &str, name: &str) -> Result<(), MapError> {
        if let Out::Kml(w) = &mut self.out {
            write!(w, "<Folder id=\"{id}\">")?;
            KmlWriter::<_, f64>::from_writer(w)
                .write(&Kml::Element(text_element("name", name)))
                .map_err(|e| MapError::Kml(e.to_string()))?;
        }
        Ok(())
    }

    /// Close the folder [`MapWriter::begin_folder`] opened.
    pub fn end_folder(&mut self) -> Result<(), MapError> {
        if let Out::Kml(w) = &mut self.out {
            w.write_all(b"</Folder>")?;
        }
        Ok(())
    }

    /// Close the document and flush it.
    pub fn finish(self) -> Result<(), MapError> {
        match self.out {
            Out::Kml(mut w) => {
                w.write_all(b"</Document>\n</kml>\n")?;
                w.flush()?;
            }
            Out::GeoJson(mut g) => {
                g.finish().map_err(|e| MapError::GeoJson(e.to_string()))?;
                g.flush().map_err(|e| MapError::GeoJson(e.to_string()))?;
            }
        }
        Ok(())
    }
}

fn text_element(name: &str, text: &str) -> Element {
    Element {
        name: name.into(),
        content: Some(text.into()),
        ..Default::default()
    }
}

fn style(layer: Layer) -> Style {
    let colour = layer.colour().to_string();
    let (icon_scale, width) = match layer {
        Layer::Impact | Layer::ImpactOutside => (0.5, 1.0),
        Layer::Launcher | Layer::MeanImpact | Layer::Target | Layer::BoosterImpact => (1.2, 2.0),
        _ => (0.8, 2.0),
    };
    Style {
        id: Some(layer.name().into()),
        icon: Some(IconStyle {
            scale: icon_scale,
            color: colour.clone(),
            icon: kml::types::Icon {
                href: "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png".into(),
                ..Default::default()
            },
            ..Default::default()
        }),
        line: Some(LineStyle {
            color: colour.clone(),
            width,
            ..Default::default()
        }),
        poly: Some(PolyStyle {
            // Outlines only: a filled ellipse would hide the impacts under it.
            color: colour,
            fill: false,
            outline: true,
            ..Default::default()
        }),
        ..Default::default()
    }
}

fn coord(p: GeoPoint, alt_m: Option<f64>) -> Coord {
    Coord {
        x: p.longitude_deg,
        y: p.latitude_deg,
        z: alt_m,
    }
}

fn placemark(f: &Feature) -> Placemark {
    let geometry = match &f.shape {
        Shape::Point(p, alt) => Geometry::Point(Point {
            coord: coord(*p, *alt),
            altitude_mode: if alt.is_some() {
                AltitudeMode::Absolute
            } else {
                AltitudeMode::ClampToGround
            },
            ..Default::default()
        }),
        Shape::Line(points) => Geometry::LineString(LineString {
            coords: points.iter().map(|(p, h)| coord(*p, Some(*h))).collect(),
            altitude_mode: AltitudeMode::Absolute,
            ..Default::default()
        }),
        Shape::Polygon(ring) => Geometry::Polygon(Polygon {
            outer: LinearRing {
                coords: ring.iter().map(|p| coord(*p, None)).collect(),
                tessellate: true,
                ..Default::default()
            },
            tessellate: true,
            altitude_mode: AltitudeMode::ClampToGround,
            ..Default::default()
        }),
    };
    let data: Vec<Element> = f
        .properties
        .iter()
        .map(|(k, v)| Element {
            name: "Data".into(),
            attrs: HashMap::from([("name".to_string(), k.to_string())]),
            children: vec![text_element("value", &json_text(v))],
            ..Default::default()
        })
        .collect();
    Placemark {
        name: Some(f.name.clone()),
        geometry: Some(geometry),
        style_url: Some(format!("#{}", f.layer.name())),
        children: if data.is_empty() {
            Vec::new()
        } else {
            vec![Element {
                name: "ExtendedData".into(),
                children: data,
                ..Default::default()
            }]
        },
        ..Default::default()
    }
}

fn json_text(v: &Json) -> String {
    match v {
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn position(p: GeoPoint, alt_m: Option<f64>) -> geojson::Position {
    match alt_m {
        Some(h) => geojson::Position::from([p.longitude_deg, p.latitude_deg, h]),
        None => geojson::Position::from([p.longitude_deg, p.latitude_deg]),
    }
}

fn geojson_feature(f: &Feature) -> geojson::Feature {
    let value = match &f.shape {
        Shape::Point(p, alt) => geojson::GeometryValue::new_point(position(*p, *alt)),
        Shape::Line(points) => geojson::GeometryValue::new_line_string(
            points.iter().map(|(p, h)| position(*p, Some(*h))),
        ),
        Shape::Polygon(ring) => {
            geojson::GeometryValue::new_polygon([ring.iter().map(|p| position(*p, None))])
        }
    };
    let mut properties = serde_json::Map::new();
    properties.insert("name".into(), Json::from(f.name.clone()));
    properties.insert("layer".into(), Json::from(f.layer.name()));
    for (k, v) in &f.properties {
        properties.insert((*k).into(), v.clone());
    }
    geojson::Feature {
        geometry: Some(geojson::Geometry::new(value)),
        properties: Some(properties),
        ..Default::default()
    }
}

/// The first bytes of a file, at most `n`.
fn head(path: &Path, n: u64) -> Option<Vec<u8>> {
    let mut buf = Vec::new();
    std::fs::File::open(path)
        .ok()?
        .take(n)
        .read_to_end(&mut buf)
        .ok()?;
    Some(buf)
}

/// Whether a file is a KML map skyaero wrote (its signed start).
pub fn is_skyaero_kml(path: &Path) -> bool {
    head(path, KML_START.len() as u64).is_some_and(|h| h == KML_START.as_bytes())
}

/// Whether a file is a GeoJSON map skyaero wrote (its signed start).
pub fn is_skyaero_geojson(path: &Path) -> bool {
    head(path, GEOJSON_START.len() as u64).is_some_and(|h| h == GEOJSON_START.as_bytes())
}
