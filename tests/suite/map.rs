//! On the map: the launch-site longitude, the impact's latitude and longitude, and the KML and
//! GeoJSON files of `run`, `dispersion` and `angles`, read back with the crates that wrote them
//! and with Python's standard library.

use crate::support::reading::repo;
use crate::support::{s, skyaero, text};
use geographiclib_rs::{Geodesic, InverseGeodesic};
use std::path::{Path, PathBuf};

/// A longitude made up for the manual rocket's 34° N site.
const LONGITUDE: f64 = -106.5;

/// The manual rocket with its wind table, given a launch-site longitude, as a deck file.
fn manual_with_longitude(dir: &Path) -> PathBuf {
    let mut deck = skyaero::read_deck(&repo("samples/manual-wind.xlsx"))
        .unwrap()
        .deck;
    assert_eq!(deck.site.latitude_deg, 34.0);
    deck.site.longitude_deg = Some(LONGITUDE);
    let path = dir.join("manual.json");
    std::fs::write(&path, deck.to_json()).unwrap();
    path
}

fn kml_placemarks(path: &Path) -> Vec<kml::types::Placemark> {
    let text = std::fs::read_to_string(path).unwrap();
    let k: kml::Kml = text.parse().unwrap();
    let mut out = Vec::new();
    fn walk(k: &kml::Kml, out: &mut Vec<kml::types::Placemark>) {
        match k {
            kml::Kml::KmlDocument(d) => d.elements.iter().for_each(|e| walk(e, out)),
            kml::Kml::Document { elements, .. } => elements.iter().for_each(|e| walk(e, out)),
            kml::Kml::Folder(f) => f.elements.iter().for_each(|e| walk(e, out)),
            kml::Kml::Placemark(p) => out.push(p.clone()),
            _ => {}
        }
    }
    walk(&k, &mut out);
    out
}

fn geojson_features(path: &Path) -> geojson::FeatureCollection {
    let text = std::fs::read_to_string(path).unwrap();
    match text.parse::<geojson::GeoJson>().unwrap() {
        geojson::GeoJson::FeatureCollection(fc) => fc,
        other => panic!("not a FeatureCollection: {other:?}"),
    }
}

fn layer(f: &geojson::Feature) -> &str {
    f.property("layer").and_then(|v| v.as_str()).unwrap_or("")
}

#[test]
fn the_manual_rocket_lands_where_its_north_east_offsets_say() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    let json = dir.path().join("summary.json");
    let o = skyaero(&[
        "run",
        s(&deck),
        "-o",
        s(&dir.path().join("out.xlsx")),
        "--json",
        s(&json),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let i = &v["impact"];
    let (north, east) = (
        i["north_ft"].as_f64().unwrap(),
        i["east_ft"].as_f64().unwrap(),
    );
    let (lat, lon) = (
        i["latitude_deg"].as_f64().unwrap(),
        i["longitude_deg"].as_f64().unwrap(),
    );
    // The inverse problem from the site, by GeographicLib itself.
    let (s12, azi1, _, _): (f64, f64, f64, f64) =
        Geodesic::wgs84().inverse(34.0, LONGITUDE, lat, lon);
    let distance_ft = s12 / 0.3048;
    let offset_ft = north.hypot(east);
    assert!(
        offset_ft > 1000.0,
        "the wind carries it well away: {offset_ft}"
    );
    assert!(
        (distance_ft - offset_ft).abs() < 0.1,
        "{distance_ft} vs {offset_ft}"
    );
    // The bearing, as a distance across the line of sight at the impact.
    let bearing = east.atan2(north).to_degrees();
    let across_ft = (azi1 - bearing).to_radians().sin().abs() * offset_ft;
    assert!(across_ft < 0.1, "{azi1}° vs {bearing}°: {across_ft} ft");
}

#[test]
fn a_deck_without_a_longitude_has_no_position_and_its_map_is_refused_naming_the_cell() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("s.json");
    let out = dir.path().join("out.xlsx");
    let map = dir.path().join("flight.kml");
    let o = skyaero(&[
        "run",
        s(&repo("samples/manual-wind.xlsx")),
        "-o",
        s(&out),
        "--json",
        s(&json),
        "--map",
        s(&map),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("C44") && t.contains("Geodetic Longitude"), "{t}");
    assert!(
        !map.exists() && !out.exists() && !json.exists(),
        "nothing is written"
    );
    let o = skyaero(&[
        "run",
        s(&repo("samples/manual-wind.xlsx")),
        "-o",
        s(&out),
        "--json",
        s(&json),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!(v["impact"].get("latitude_deg").is_none());
    assert!(v["impact"].get("longitude_deg").is_none());
}

#[test]
fn a_run_map_holds_the_trajectory_in_the_air_the_events_and_the_impact() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    let (k, g) = (
        dir.path().join("flight.kml"),
        dir.path().join("flight.geojson"),
    );
    let json = dir.path().join("summary.json");
    let o = skyaero(&[
        "run",
        s(&deck),
        "-o",
        s(&dir.path().join("out.xlsx")),
        "--json",
        s(&json),
        "--map",
        s(&k),
        "--map",
        s(&g),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let apogee_m = v["apogee"]["altitude_ft"].as_f64().unwrap() * 0.3048;
    let (lat, lon) = (
        v["impact"]["latitude_deg"].as_f64().unwrap(),
        v["impact"]["longitude_deg"].as_f64().unwrap(),
    );

    let fc = geojson_features(&g);
    assert_eq!(fc.foreign_members.as_ref().unwrap()["generator"], "skyaero");
    let line = fc
        .features
        .iter()
        .find(|f| layer(f) == "trajectory")
        .unwrap();
    let geojson::GeometryValue::LineString { coordinates } = &line.geometry.as_ref().unwrap().value
    else {
        panic!("the trajectory is a line");
    };
    let top = coordinates
        .iter()
        .map(|p| p.as_slice()[2])
        .fold(f64::MIN, f64::max);
    assert!(
        (top - apogee_m).abs() < 1.0,
        "{top} m vs apogee {apogee_m} m"
    );
    let first = coordinates[0].as_slice();
    assert!((first[0] - LONGITUDE).abs() < 1e-9 && (first[1] - 34.0).abs() < 1e-9);
    let impact = fc.features.iter().find(|f| layer(f) == "impact").unwrap();
    let geojson::GeometryValue::Point { coordinates: p } = &impact.geometry.as_ref().unwrap().value
    else {
        panic!("the impact is a point");
    };
    assert_eq!((p.as_slice()[0], p.as_slice()[1]), (lon, lat));
    let events: Vec<&str> = fc
        .features
        .iter()
        .filter(|f| layer(f) == "event")
        .filter_map(|f| f.property("event").and_then(|e| e.as_str()))
        .collect();
    assert!(
        events.contains(&"apogee") && events.contains(&"burnout_1"),
        "{events:?}"
    );
    assert!(fc.features.iter().any(|f| layer(f) == "launcher"));

    let placemarks = kml_placemarks(&k);
    assert_eq!(placemarks.len(), fc.features.len());
    let trajectory = placemarks
        .iter()
        .find_map(|p| match &p.geometry {
            Some(kml::types::Geometry::LineString(l)) => Some(l.clone()),
            _ => None,
        })
        .unwrap();
    assert_eq!(trajectory.altitude_mode, kml::types::AltitudeMode::Absolute);
    let top = trajectory
        .coords
        .iter()
        .filter_map(|c| c.z)
        .fold(f64::MIN, f64::max);
    assert!(
        (top - apogee_m).abs() < 1.0,
        "{top} m vs apogee {apogee_m} m"
    );
    assert!(placemarks
        .iter()
        .any(|p| p.name.as_deref() == Some("Predicted impact")));
}

#[test]
fn a_study_map_streams_every_impact_and_flags_those_outside_the_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    // A box around the launcher that cuts through the cloud of impacts east of it.
    let boundary = dir.path().join("range.geojson");
    std::fs::write(
        &boundary,
        r#"{"type":"Polygon","coordinates":[[[-106.52,33.98],[-106.486,33.98],[-106.486,34.02],[-106.52,34.02],[-106.52,33.98]]]}"#,
    )
    .unwrap();
    let (k, g) = (
        dir.path().join("study.kml"),
        dir.path().join("study.geojson"),
    );
    let json = dir.path().join("study.json");
    let png = dir.path().join("study.png");
    let o = skyaero(&[
        "dispersion",
        s(&deck),
        "--uncertainties",
        s(&repo("samples/manual-uncertainties.toml")),
        "--runs",
        "60",
        "-o",
        s(&dir.path().join("study.xlsx")),
        "--json",
        s(&json),
        "--map",
        s(&k),
        "--map",
        s(&g),
        "--boundary",
        s(&boundary),
        "--plot",
        s(&png),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let ok = v["runs"]["ok"].as_u64().unwrap();
    let outside = v["boundary"]["outside"].as_u64().unwrap();
    assert_eq!(v["boundary"]["runs"].as_u64(), Some(ok));
    let fc = geojson_features(&g);
    let impacts: Vec<&geojson::Feature> = fc
        .features
        .iter()
        .filter(|f| layer(f).starts_with("impact"))
        .collect();
    assert_eq!(impacts.len() as u64, ok);
    let flagged = impacts
        .iter()
        .filter(|f| f.property("outside_boundary") == Some(&serde_json::json!(true)))
        .count() as u64;
    assert_eq!(flagged, outside);
    assert!(
        outside > 0 && outside < ok,
        "the box cuts the cloud: {outside} of {ok}"
    );
    // Each flag agrees with geo's own test of the point against the box.
    for f in &impacts {
        let geojson::GeometryValue::Point { coordinates: p } = &f.geometry.as_ref().unwrap().value
        else {
            panic!("an impact is a point");
        };
        let (x, y) = (p.as_slice()[0], p.as_slice()[1]);
        let inside = (-106.52..=-106.486).contains(&x) && (33.98..=34.02).contains(&y);
        assert_eq!(
            f.property("outside_boundary"),
            Some(&serde_json::json!(!inside))
        );
    }
    let ellipses = fc.features.iter().filter(|f| layer(f) == "ellipse").count();
    assert_eq!(ellipses, 3);
    // The ellipses and the mean come after the impacts, so they are drawn above them.
    let last_impact = fc
        .features
        .iter()
        .rposition(|f| layer(f).starts_with("impact"))
        .unwrap();
    let first_ellipse = fc
        .features
        .iter()
        .position(|f| layer(f) == "ellipse")
        .unwrap();
    assert!(first_ellipse > last_impact);
    assert_eq!(layer(fc.features.last().unwrap()), "mean_impact");
    assert!(fc.features.iter().any(|f| layer(f) == "boundary"));
    assert_eq!(kml_placemarks(&k).len(), fc.features.len());
    let head = std::fs::read(&png).unwrap();
    assert_eq!(&head[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn an_angles_map_shows_the_target_and_the_launcher_setting() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    let g = dir.path().join("angles.geojson");
    let json = dir.path().join("angles.json");
    let o = skyaero(&[
        "angles",
        s(&deck),
        "--downrange",
        "1500",
        "--json",
        s(&json),
        "--map",
        s(&g),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let fc = geojson_features(&g);
    let target = fc.features.iter().find(|f| layer(f) == "target").unwrap();
    // 1500 ft downrange along the azimuth (north here): GeographicLib's inverse gives it back.
    let geojson::GeometryValue::Point { coordinates: p } = &target.geometry.as_ref().unwrap().value
    else {
        panic!("the target is a point");
    };
    let (s12, azi1, _, _): (f64, f64, f64, f64) =
        Geodesic::wgs84().inverse(34.0, LONGITUDE, p.as_slice()[1], p.as_slice()[0]);
    assert!(
        (s12 / 0.3048 - 1500.0).abs() < 0.01 && azi1.abs() < 1e-6,
        "{s12} m at {azi1}°"
    );
    let launcher = fc.features.iter().find(|f| layer(f) == "launcher").unwrap();
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let qe = launcher
        .property("setting_qe_deg")
        .and_then(|q| q.as_f64())
        .unwrap();
    assert!(qe > 45.0 && qe <= 90.0, "{qe}");
    assert!(v.is_object());
}

#[test]
fn a_map_replaces_an_earlier_map_but_never_a_file_of_the_user() {
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    let out = dir.path().join("out.xlsx");
    for name in ["mine.kml", "mine.geojson"] {
        let mine = dir.path().join(name);
        std::fs::write(&mine, "my own notes").unwrap();
        let o = skyaero(&["run", s(&deck), "-o", s(&out), "--map", s(&mine)]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert_eq!(std::fs::read_to_string(&mine).unwrap(), "my own notes");
        std::fs::remove_file(&mine).unwrap();
        for _ in 0..2 {
            let o = skyaero(&["run", s(&deck), "-o", s(&out), "--map", s(&mine)]);
            assert!(
                o.status.success(),
                "a re-run replaces its map: {}",
                text(&o)
            );
        }
    }
    let o = skyaero(&[
        "run",
        s(&deck),
        "-o",
        s(&out),
        "--map",
        s(&dir.path().join("m.kmz")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains(".kml or .geojson"), "{}", text(&o));
}

#[test]
fn python_reads_the_maps_with_its_standard_library() {
    let Ok(probe) = std::process::Command::new("python3")
        .arg("--version")
        .output()
    else {
        eprintln!("python3 is not installed: skipped");
        return;
    };
    if !probe.status.success() {
        eprintln!("python3 does not run: skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let deck = manual_with_longitude(dir.path());
    let (k, g) = (
        dir.path().join("flight.kml"),
        dir.path().join("flight.geojson"),
    );
    let o = skyaero(&[
        "run",
        s(&deck),
        "-o",
        s(&dir.path().join("out.xlsx")),
        "--map",
        s(&k),
        "--map",
        s(&g),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let script = r#"
import json, sys, xml.etree.ElementTree as ET
g = json.load(open(sys.argv[2]))
assert g["type"] == "FeatureCollection" and g["generator"] == "skyaero"
ns = {"k": "http://www.opengis.net/kml/2.2"}
root = ET.parse(sys.argv[1]).getroot()
marks = root.findall(".//k:Placemark", ns)
line = root.find(".//k:LineString/k:coordinates", ns).text.split()
top = max(float(c.split(",")[2]) for c in line)
print(len(marks), len(g["features"]), top)
"#;
    let out = std::process::Command::new("python3")
        .args(["-c", script, s(&k), s(&g)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = String::from_utf8_lossy(&out.stdout);
    let fields: Vec<&str> = printed.split_whitespace().collect();
    assert_eq!(fields[0], fields[1], "as many placemarks as features");
    let top: f64 = fields[2].parse().unwrap();
    assert!(top > 5000.0, "the line is in the air, metres MSL: {top}");
}

#[test]
fn the_input_sheet_carries_the_longitude_and_reads_it_back() {
    let dir = tempfile::tempdir().unwrap();
    for longitude in [Some(-106.5), Some(0.0), None] {
        let mut deck = skyaero::example::manual_single_stage();
        deck.site.longitude_deg = longitude;
        let path = dir.path().join("deck.xlsx");
        skyaero::files::input_workbook(&deck)
            .unwrap()
            .save(&path)
            .unwrap();
        let read = skyaero::read_deck(&path).unwrap();
        assert_eq!(read.deck.site.longitude_deg, longitude);
        if longitude.is_some() {
            assert!(read.provenance.origins["site.longitude_deg"].contains("C44"));
        }
    }
}

#[test]
fn a_longitude_out_of_range_is_refused_naming_its_cell() {
    let mut deck = skyaero::example::manual_single_stage();
    deck.site.longitude_deg = Some(190.0);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deck.xlsx");
    skyaero::files::input_workbook(&deck)
        .unwrap()
        .save(&path)
        .unwrap();
    let e = skyaero::read_deck(&path)
        .unwrap()
        .prepare()
        .map(|_| ())
        .unwrap_err();
    let m = skyaero::files::error_with_causes(&e);
    assert!(m.contains("C44") && m.contains("-180"), "{m}");
}
