//! Map files of a run, a dispersion study and a launcher setting: KML for Google Earth (the
//! `kml` crate) and GeoJSON for QGIS and web maps (the `geojson` crate), the format named by
//! the output's extension.
//!
//! Both are written feature by feature to a `Write`, so a study's impacts stream from its runs
//! file and memory does not grow with the number of runs. Positions come from the launch site
//! and the flight's north/east offsets by [`crate::geodesy::LaunchSite::place`]. Altitudes are
//! metres above mean sea level: KML's `absolute` altitude mode, GeoJSON's third coordinate.
//!
//! Each file carries skyaero's signature, by which the output policy recognises an earlier
//! result it may replace: a KML `Document` with the id [`KML_DOCUMENT_ID`], a GeoJSON
//! FeatureCollection whose first member is `"generator": "skyaero"` (a foreign member,
//! RFC 7946 §6.1).

mod content;
#[cfg(feature = "cli")]
pub mod plot;
mod writer;

pub use content::{
    chart_outlines, write_angles_map, write_dispersion_map, write_run_map, BoundaryTest,
    DispersionMap,
};
pub use writer::{
    is_skyaero_geojson, is_skyaero_kml, Feature, Layer, MapError, MapFormat, MapWriter, Shape,
    KML_DOCUMENT_ID,
};
